// analysis/rolling (in progress)
