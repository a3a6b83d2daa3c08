// tests of analysis/rolling (in progress)
