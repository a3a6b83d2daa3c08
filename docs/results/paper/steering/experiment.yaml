# Steering by gait switches: the built-in symmetric gait (top motor idle)
# has six permutations that head six ways; the planner visits three
# waypoints 1 m apart by switching between them, re-planning from the
# simulated pose at each switch, in one continuous simulation (tetrabot
# steer, steer/steer.h). The same mission runs on the default robot and on
# the first held-out conditions of the robustness issue's set (issue 15:
# seed 2011, what a builder's robot may differ by), each its own robot,
# start heading and latency. Deterministic: every mission is a pure
# function of the file.
format: tetrabot-experiment
version: 1
name: steering
kind: steering
title: Steering by gait switches, on the default robot and on held-out conditions
description: >-
  Every waypoint should be reached within 15 cm on the default robot; the
  held-out conditions show how far that carries to robots that differ.
robot: default
conditions:                 # experiments/robust.yaml's held-out set
  samples: 1                # K: no training draw here
  held_out_seed: 2011
  held_out_samples: 10
  vary:
    contact.mu: {share: 0.5}
    contact.stiffness: {log_uniform: [1000, 4000]}
    spring.stiffness: {share: 0.1}
    spring.rest_length: {share: 0.05}
    frame.mass: {share: 0.1}
    sphere.mass: {share: 0.1}
    actuator.max_speed: {share: 0.2}
    start_yaw: {uniform: [-3.14159, 3.14159]}
    latency: {uniform: [0, 0.02]}
settings:                 # tetrabot steer's defaults
  controller: symmetric
  waypoints_x: [1, 1, 0]  # m from the start: (1, 0), (1, 1), (0, 1), as examples/waypoints-1m.yaml
  waypoints_y: [0, 1, 1]
  tolerance: 0.15         # m
  measure: 7.5            # s, each gait measured from rest
  max_segment: 2.5        # s between re-plans at most
  max_time: 600           # s, a mission gives up after this long
  adapt: 0.5              # share each segment moves its gait's model
  switch_cost: 0          # m
  held_out_samples: 10    # the first 10 of the set
scales:
  paper: {}
  quick:
    held_out_samples: 3   # the paper scale's first 3
    max_time: 400         # s: the nominal mission takes about 320
  tiny:                   # for the test suite only
    held_out_samples: 1
    measure: 1.0
    max_time: 4
