// tests of analysis/power (in progress)
