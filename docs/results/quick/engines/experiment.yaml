# How much do the results depend on the engine (issue 13): the fittest gait
# of every run of experiments/optimisers.yaml, re-evaluated on the run's own
# robot and episode in every engine (ODE, the paper's, and MuJoCo). The
# evolving engine must give every recorded fitness exactly; each other engine
# is compared with it: the rank correlation of distance over the gaits, and
# the ratio of their distances.
format: tetrabot-experiment
version: 1
name: engines
kind: engines
title: How much do the results depend on the engine
robot: default
settings:
  run_controllers: {best_of: optimisers}   # every run's fittest controller, in its episode
scales:
  paper: {}
  quick: {}
  tiny: {}
