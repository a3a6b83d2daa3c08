# The robot's own numbers the paper states: natural frequencies (II.B, eq. 4),
# the sphere speed that tips the frame over an edge (III.D: 1.4 m/s), power
# at rest (III.C: 0.77 W) and the battery life (III.C: 22 h at 3.00 W).
format: tetrabot-experiment
version: 1
name: robot
kind: robot
title: The robot's frequencies, tipping speed and power at rest
robot: default
settings:
  rolling_directions: 36     # directions of the sphere's push tried over the full circle
  power_duration: 20         # s, at rest
  paper_gait_power_w: 3.00   # W, the paper's average (III.C), for the battery life
scales:
  paper: {}
  quick: {}
  tiny:
    rolling_directions: 8
    power_duration: 2
