# Paper III.B: the best 2-sine controller with its frequencies rounded to one
# common value (as the paper did for the prototype; evolved frequencies need
# not be similar, so each term's rounded frequency is tried and the one that
# goes farthest in 7.5 s is kept), run for 60 s: speed, path
# curvature and the direction it holds; then the three rotations of the base
# motors (the paper: three directions 120 degrees apart).
format: tetrabot-experiment
version: 1
name: prototype-gait
kind: prototype-gait
title: The prototype's gait, in simulation (paper III.B)
robot: default
settings:
  controller: {best_of: optimisers, sines: 2}
  duration: 60              # s
  frequency_step_hz: 0.05   # candidates: each term's frequency rounded to this; the farthest in 7.5 s is taken
  window_s: 5               # s, windows of the path whose headings give the curvature
  power_duration: 20        # s
scales:
  paper: {}
  quick: {}
  tiny:
    duration: 3
    window_s: 1
    power_duration: 2
