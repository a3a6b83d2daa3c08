# Paper II.C: the genetic algorithm against a hill climber, three seeds each,
# for controllers of 2, 4 and 8 superimposed sines per motor. Each hill
# climber is given the simulations its GA run (same seed and sines) used, and
# is also read at its first local maximum (`patience` tries without gain).
format: tetrabot-experiment
version: 1
name: optimisers
kind: optimisers
title: Genetic algorithm versus hill climber (paper II.C)
description: >-
  The paper claims that the GA ends better than the hill climber in every case
  and that the difference grows with the number of superimposed sines.
robot: default
settings:                 # the paper's setting
  sines: [2, 4, 8]
  seeds: [1, 2, 3]
  population: 100         # chromosomes per generation
  survivors: 50           # elitism: the best half survive and mate
  mutation_rate: 0.05     # per gene of a child
  convergence_share: 0.95 # a gene has converged when 95 % share one value
  max_generations: 600    # cap, if a run neither converges nor runs out of disparate parents
  patience: 500           # hill climber: tries without improvement = a local maximum
  duration: 7.5           # s, the fitness episode
  cache: 200              # fitness cache (survivors are not simulated again)
scales:
  paper: {}
  quick:
    population: 30
    survivors: 16
    max_generations: 30
    patience: 150
  tiny:                   # for the test suite only
    sines: [2, 4, 8]
    seeds: [1]
    population: 6
    survivors: 4
    max_generations: 2
    patience: 4
    duration: 1.0
