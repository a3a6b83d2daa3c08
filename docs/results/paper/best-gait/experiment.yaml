# Paper III.A: the fittest controller found by the optimisers experiment:
# distance in 7.5 s and speed, its gait (hopping, sliding, mixed, rolling) with
# the share of time in each, the highest hop, its drive frequency against the
# robot's natural frequencies, and its power.
format: tetrabot-experiment
version: 1
name: best-gait
kind: best-gait
title: The fittest simulated gait (paper III.A)
robot: default
settings:
  controller: {best_of: optimisers}   # the fittest run of experiments/optimisers.yaml
  duration: 7.5                       # s, the paper's episode
  power_duration: 20                  # s, the paper's power averaging period (III.C)
scales:
  paper: {}
  quick: {}
  tiny:
    duration: 3.5
    power_duration: 2.0
