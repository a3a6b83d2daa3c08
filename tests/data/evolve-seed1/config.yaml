# Tetrabot evolution config. Every field: value  # unit; meaning.
format: tetrabot-evolve
version: 6
algorithm: ga                     # one of ga, hillclimb, cmaes, xnes, de, sade, pso_gen, nsga2; paper II.C: GA, hill climber to compare
engine: ode                       # one of ode, mujoco, native; physics engine; the paper's is ODE (a run never mixes two)
sines_per_motor: 2                # 1; paper: n = 2 (2, 4, 8 in the optimiser comparison)
seed: 1                           # 1; random generator seed
duration: 7.5                     # s; paper II.C: 7.5 s from rest
cache_capacity: 200               # 1; genomes whose fitness is remembered (survivors, repeated children)
symmetric: false                  # one of false, true; true: the top motor idle (A = B = 0), gaits turn 120 deg by permutation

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

# pagmo2's CMA-ES (Hansen); -1: pagmo computes it from the genome's length
cmaes:
  population: 0                   # 1; lambda; 0: 4 + floor(3 ln L), Hansen's default
  cc: -1                          # 1; cumulation for C; -1 or [0, 1]
  cs: -1                          # 1; cumulation for sigma; -1 or [0, 1]
  c1: -1                          # 1; rank-one learning rate; -1 or [0, 1]
  cmu: -1                         # 1; rank-mu learning rate; -1 or [0, 1]
  sigma0: 0.5                     # 1; initial step, a share of each gene's range; pagmo: 0.5
  ftol: 1e-06                     # m; converged when the generation's distances differ by less; pagmo: 1e-6
  xtol: 1e-06                     # 1; converged when a sampled step is shorter; pagmo: 1e-6
  force_bounds: false             # one of false, true; clamp samples to the bounds; pagmo: false (the simulated genome is clamped)

# pagmo2's xNES (Glasmachers et al.); -1: pagmo computes it
xnes:
  population: 0                   # 1; 0: 4 + floor(3 ln L), as CMA-ES
  eta_mu: -1                      # 1; learning rate of the mean; -1 or (0, 1]
  eta_sigma: -1                   # 1; learning rate of the step; -1 or (0, 1]
  eta_b: -1                       # 1; learning rate of the covariance; -1 or (0, 1]
  sigma0: -1                      # 1; initial step, a share of each gene's range; -1 or (0, 1]
  ftol: 1e-06                     # m; pagmo: 1e-6
  xtol: 1e-06                     # 1; pagmo: 1e-6
  force_bounds: false             # one of false, true; clamp samples to the bounds; pagmo: false (the simulated genome is clamped)

# pagmo2's differential evolution (Storn and Price)
de:
  population: 20                  # 1; NP; pagmo needs >= 5
  F: 0.8                          # 1; weight; pagmo: 0.8
  CR: 0.9                         # 1; crossover probability; pagmo: 0.9
  variant: 2                      # 1; mutation variant; pagmo: 2, best/1/exp
  ftol: 1e-06                     # m; pagmo: 1e-6
  xtol: 1e-06                     # 1; pagmo: 1e-6

# pagmo2's self-adaptive differential evolution
sade:
  population: 20                  # 1; NP; pagmo needs >= 7
  variant: 2                      # 1; mutation variant; pagmo: 2
  variant_adptv: 1                # 1; self-adaptation: 1 jDE, 2 iDE; pagmo: 1
  ftol: 1e-06                     # m; pagmo: 1e-6
  xtol: 1e-06                     # 1; pagmo: 1e-6

# pagmo2's generational particle swarm (evaluated as one batch)
pso_gen:
  population: 20                  # 1; particles
  omega: 0.7298                   # 1; inertia weight or constriction factor; pagmo: 0.7298
  eta1: 2.05                      # 1; social component; pagmo: 2.05
  eta2: 2.05                      # 1; cognitive component; pagmo: 2.05
  max_vel: 0.5                    # 1; maximum velocity, a share of each gene's range; pagmo: 0.5
  variant: 5                      # 1; algorithmic variant; pagmo: 5
  neighb_type: 2                  # 1; 1 gbest, 2 lbest, 3 von Neumann, 4 adaptive random; pagmo: 2
  neighb_param: 4                 # 1; neighbourhood size; pagmo: 4

# pagmo2's NSGA-II: a Pareto front of the distance against a second objective
nsga2:
  population: 32                  # 1; a multiple of 4 (pagmo); the front is its non-dominated members
  cr: 0.95                        # 1; crossover probability, below 1; pagmo: 0.95
  eta_c: 10                       # 1; crossover distribution index; pagmo: 10
  m: 0.01                         # 1; mutation probability; pagmo: 0.01
  eta_m: 50                       # 1; mutation distribution index; pagmo: 50
  objective: power                # one of none, power, robustness; power: mean electrical power (W); robustness: the conditions' aggregate (needs conditions)

# caps besides convergence
stop:
  max_generations: 1              # 1; 0 = none; the default keeps the main job under 15 min on 2 cores
  eval_budget: 0                  # 1; simulations; 0 = none
  time_budget: 0                  # s; wall time; 0 = none (a time cap makes the end point depend on the machine)

# firmware in the loop: the servos commanded as the firmware will (all 0: a set point every step, the paper's)
firmware:
  update_rate_hz: 0               # Hz; goals sent per second, sampled at j / rate; 0 = every step
  position_steps: 0               # 1; goal positions over position_range_deg (DX-117: 1024); 0 = continuous, else >= 2
  position_range_deg: 300         # deg; the span of the goal positions (DX-117: 300)
  latency_ms: 0                   # ms; from sampling a goal to its effect
