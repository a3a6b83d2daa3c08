# Issue 16: the optimisers of the library at an equal number of simulations:
# the paper's GA, the hill climber and pagmo2's CMA-ES, xNES, DE and PSO
# (sade may be added), five seeds each, for controllers of 2, 4 and 8 sines
# per motor. Every run stops at `budget` simulations (cache hits are free; a
# generation-based algorithm's last generation may pass it, and each run is
# read at its last generation within it); each algorithm's bests are
# compared with the GA's by a Mann-Whitney U test over the seeds. The
# algorithms keep their own stopping criteria (the GA's convergence, CMA-ES's
# and xNES's tolerances); the hill climber climbs past local maxima to the
# budget.
format: tetrabot-experiment
version: 1
name: optimisers-library
kind: optimisers-library
title: The library's optimisers at equal simulations (issue 16)
description: >-
  Does an evolution strategy (CMA-ES) beat the paper's genetic algorithm when
  both are given the same number of simulated episodes? Every optimiser of the
  library from the same five seeds at 2, 4 and 8 sines per motor.
robot: default
settings:                 # the paper's scale
  algorithms: [ga, hillclimb, cmaes, xnes, de, pso_gen]
  sines: [2, 4, 8]
  seeds: [1, 2, 3, 4, 5]
  budget: 30000           # simulations per run: the paper's GA at its 600-generation cap
  duration: 7.5           # s, the fitness episode
  ga.population: 100      # the paper's GA; the others at their own defaults (README)
  ga.survivors: 50
  cache: 200              # fitness cache of every run (survivors are not simulated again)
scales:
  paper: {}
  quick:
    budget: 500
    duration: 3.0
    ga.population: 30
    ga.survivors: 16
  tiny:                   # for the test suite only
    sines: [2, 4]
    seeds: [1, 2, 3]
    budget: 40
    duration: 1.0
    ga.population: 6
    ga.survivors: 4
