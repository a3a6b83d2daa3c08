#!/usr/bin/env python3
"""CMA-ES (Debian's python3-cmaes) over Tetrabot's sine-sum controllers.

Each generation's candidates go to tetrabot.evaluate_batch as one 2-D array:
the library scores them on its thread pool, without the GIL, with the same
fitness `tetrabot evolve` uses (the distance of one episode from rest, m).
CMA-ES searches the unit cube; each gene is mapped onto its bounds from the
robot's genome section (tetrabot.genome_bounds). Prints the best distance
and writes the best controller, which `tetrabot simulate --controller FILE
--engine ENGINE` replays.

    PYTHONPATH=build/python python3 examples/python/cmaes_gait.py --engine ode --generations 100
"""
import argparse

import numpy as np
from cmaes import CMA

import tetrabot


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="default", help="a YAML file or a built-in robot")
    ap.add_argument("--engine", default="native", help="ode (the paper's), mujoco or native")
    ap.add_argument("--sines", type=int, default=2, help="sines per motor")
    ap.add_argument("--duration", type=float, default=7.5, help="episode, s")
    ap.add_argument("--generations", type=int, default=300)
    ap.add_argument("--population", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0, help="0: every core")
    ap.add_argument("--out", help="write the best controller (JSON) here")
    a = ap.parse_args()

    lower, upper = tetrabot.genome_bounds(a.robot, sines_per_motor=a.sines)
    cma = CMA(mean=np.full(lower.size, 0.5), sigma=0.3, bounds=np.array([[0.0, 1.0]] * lower.size),
              seed=a.seed, population_size=a.population)
    best, best_genome = -np.inf, None
    for generation in range(a.generations):
        units = np.array([cma.ask() for _ in range(cma.population_size)])
        genomes = lower + units * (upper - lower)
        fitness = tetrabot.evaluate_batch(genomes, robot=a.robot, engine=a.engine,
                                          duration=a.duration, threads=a.threads)
        cma.tell(list(zip(units, -fitness)))  # CMA-ES minimises
        i = int(np.argmax(fitness))
        if fitness[i] > best:
            best, best_genome = fitness[i], genomes[i]
        print(f"generation {generation + 1}: best {100 * fitness[i]:.2f} cm, "
              f"mean {100 * np.mean(fitness):.2f} cm")
    print(f"best distance {100 * best:.2f} cm in {a.duration:g} s ({a.engine})")
    if a.out:
        with open(a.out, "w") as f:
            f.write(tetrabot.load_controller(best_genome).to_json())
        print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
