# evaluate_batch: a 2-D array of genomes in, fitness out, bit-identical to
# the CLI's `simulate` of each genome and to simulate(), whatever the thread
# count; the GIL released while it runs.
import json

import numpy as np
import pytest

import tetrabot
from conftest import cli_json, runs_without_the_gil

DURATION = 0.5


def random_genomes(count, sines=1, seed=7):
    lower, upper = tetrabot.genome_bounds("default", sines_per_motor=sines)
    rng = np.random.default_rng(seed)
    return lower + rng.random((count, lower.size)) * (upper - lower)


@pytest.mark.parametrize("engine", ["ode", "native"])
def test_bit_identical_to_the_cli(tmp_path, engine):
    genomes = random_genomes(6)
    genomes[0] = 0.0  # every motor held at 0
    fitness = tetrabot.evaluate_batch(genomes, engine=engine, duration=DURATION, threads=2)
    assert fitness.shape == (6,) and fitness.dtype == np.float64
    for i, g in enumerate(genomes):
        # the genome as a controller file (the shortest exact decimals)
        path = tmp_path / f"g{i}.json"
        path.write_text(json.dumps({"format": "tetrabot-controller", "version": 1,
                                    "type": "sine-sum", "motors": 4, "sines_per_motor": 1,
                                    "genome": g.tolist()}))
        cli = cli_json("simulate", "--controller", path, "--engine", engine, "--duration",
                       DURATION, "--json")
        if cli["healthy"]:
            # distance_cm is the fitness (m) times 100, as the CLI computes it
            assert fitness[i] * 100.0 == cli["distance_cm"], i
        else:
            assert fitness[i] == tetrabot.UNHEALTHY_FITNESS
        one = tetrabot.simulate(g, engine=engine, duration=DURATION)
        assert one.distance_cm == cli["distance_cm"]


def test_the_same_bits_whatever_the_thread_count():
    genomes = random_genomes(10, sines=2, seed=3)
    runs = [tetrabot.evaluate_batch(genomes, duration=DURATION, threads=t) for t in (1, 2, 3, 0)]
    for r in runs[1:]:
        assert np.array_equal(r, runs[0])
    native = [tetrabot.evaluate_batch(genomes, engine="native", duration=DURATION, threads=t)
              for t in (1, 2)]
    assert np.array_equal(native[0], native[1])
    # a list of lists reads as the array does; no genomes, no fitness
    assert np.array_equal(tetrabot.evaluate_batch(genomes.tolist(), duration=DURATION), runs[0])
    assert tetrabot.evaluate_batch(np.empty((0, 16)), duration=DURATION).shape == (0,)


def test_evaluate_batch_releases_the_gil():
    genomes = random_genomes(8)
    assert runs_without_the_gil(
        lambda: tetrabot.evaluate_batch(genomes, duration=5.0, threads=1))


def test_bad_genomes():
    with pytest.raises(ValueError, match=r"^genomes: expected a 2-D array"):
        tetrabot.evaluate_batch(np.zeros(16))
    with pytest.raises(ValueError, match=r"^genomes\[0\]: length 17, expected a positive multiple"):
        tetrabot.evaluate_batch(np.zeros((2, 17)))
    g = np.zeros((3, 16))
    g[2, 2] = -1.0  # a negative frequency
    with pytest.raises(ValueError, match=r"^genomes\[2\]: field 'genome\[2\]' \(frequency\)"):
        tetrabot.evaluate_batch(g)
    g[2, 2] = np.nan
    with pytest.raises(ValueError, match=r"^genomes\[2\]: field 'genome\[2\]': not a finite"):
        tetrabot.evaluate_batch(g)
    with pytest.raises(TypeError):
        tetrabot.evaluate_batch([["a"] * 16])
