// analysis/power (in progress)
