# Tetrabot evolution config. Every field: value  # unit; meaning.
format: tetrabot-evolve
version: 3
algorithm: ga                     # one of ga, hillclimb; paper II.C: GA, hill climber to compare
engine: ode                       # one of ode, mujoco, native; physics engine; the paper's is ODE (a run never mixes two)
sines_per_motor: 2                # 1; paper: n = 2 (2, 4, 8 in the optimiser comparison)
seed: 1                           # 1; random generator seed
duration: 7.5                     # s; paper II.C: 7.5 s from rest
cache_capacity: 200               # 1; genomes whose fitness is remembered (survivors, repeated children)

# genetic algorithm, paper II.C
ga:
  population: 100                 # 1; paper: 100
  survivors: 50                   # 1; paper: the best 50 survive and mate
  mutation_rate: 0.05             # 1; paper: 5 % per gene
  mutation: uniform               # one of uniform, gaussian; uniform: a new value within the bounds (paper: random mutation)
  gaussian_sigma: 0.1             # 1; step size as a share of the gene's range (gaussian mutation only)
  convergence_share: 0.95         # 1; paper: converged when 95 % share one value at every gene

# hill climber, paper II.C comparison
hillclimb:
  patience: 500                   # 1; tries without improvement that count as a local maximum
  batch: 1                        # 1; mutants per step, the best taken; 1 is the classic climber
  at_local_maximum: stop          # one of stop, continue; stop the run at the first local maximum, or continue to a budget or cap
  mutation_rate: 0.05             # 1; per gene of a mutant (at least one gene is mutated)
  mutation: uniform               # one of uniform, gaussian; uniform: a new value within the bounds, as the GA's
  gaussian_sigma: 0.1             # 1; step size as a share of the gene's range (gaussian mutation only)

# caps besides convergence
stop:
  max_generations: 1              # 1; 0 = none; the default keeps the main job under 15 min on 2 cores
  eval_budget: 0                  # 1; simulations; 0 = none
  time_budget: 0                  # s; wall time; 0 = none (a time cap makes the end point depend on the machine)
