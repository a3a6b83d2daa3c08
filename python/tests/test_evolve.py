# evolve and resume: run directories, the per-generation callback, resume
# bit for bit, and Ctrl-C: the run stops after the generation in hand
# (result.json: interrupted), KeyboardInterrupt is raised, a resume finishes.
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import tetrabot
from conftest import run_cli, small_config


def read_json(path):
    with open(path) as f:
        return json.load(f)


def test_a_run_directory_and_its_result(tmp_path):
    seen = []
    r = tetrabot.evolve(tmp_path / "run", config=small_config(2), threads=2,
                        callback=lambda p: seen.append(p))
    run = tmp_path / "run"
    for f in ("config.yaml", "robot.yaml", "history.csv", "best.json", "checkpoint.json",
              "population.json", "result.json"):
        assert (run / f).is_file(), f
    # the callback after every generation (0: the initial population)
    assert [p["generation"] for p in seen] == [0, 1, 2]
    assert seen[-1]["max_generations"] == 2 and seen[-1]["evaluations"] > 0
    assert seen[-1]["best_cm"] >= seen[0]["best_cm"]
    # the result is result.json's record, with units
    result = read_json(run / "result.json")
    assert r.reason == result["reason"] == "generation-cap"
    assert r.finished and r.generations == 2 and r.engine == "ode"
    assert r.best_fitness_cm == result["best_fitness_cm"] == seen[-1]["best_cm"]
    assert r.counts == result["counts"]
    assert r.units["best_fitness_cm"] == "cm"
    assert r.dir == str(run)
    best = read_json(run / "best.json")
    assert np.array_equal(r.best_genome, tetrabot.load_controller(run / "best.json").genome)
    assert best["fitness_cm"] == r.best_fitness_cm
    # the run's best replays to its fitness
    assert tetrabot.simulate(run / "best.json", robot=run / "robot.yaml",
                             duration=1.0).distance_cm == r.best_fitness_cm


def test_resume_goes_on_bit_for_bit(tmp_path):
    straight = tetrabot.evolve(tmp_path / "straight", config=small_config(3), threads=1)
    tetrabot.evolve(tmp_path / "resumed", config=small_config(1), threads=2)
    r = tetrabot.resume(tmp_path / "resumed", max_generations=3, threads=3)
    assert r.generations == 3 and r.reason == "generation-cap"
    assert ((tmp_path / "resumed/history.csv").read_text() ==
            (tmp_path / "straight/history.csv").read_text())
    assert np.array_equal(r.best_genome, straight.best_genome)


def test_the_cli_resumes_a_python_run(tmp_path):
    tetrabot.evolve(tmp_path / "run", config=small_config(1))
    code, out, err = run_cli("evolve", "--resume", tmp_path / "run", "--max-generations", "2",
                             "--quiet")
    assert code == 0, err
    assert read_json(tmp_path / "run/result.json")["generations"] == 2


def interrupted_then_resumed(tmp_path, stop):
    """A run whose callback calls stop() after generation 1, then its resume to 3."""
    def callback(p):
        if p["generation"] == 1:
            stop()
    with pytest.raises(KeyboardInterrupt):
        tetrabot.evolve(tmp_path / "run", config=small_config(3), callback=callback)
    result = read_json(tmp_path / "run/result.json")
    assert result["reason"] == "interrupted" and not result["finished"]
    assert result["generations"] == 1  # after the generation in hand
    r = tetrabot.resume(tmp_path / "run")
    assert r.reason == "generation-cap" and r.generations == 3
    straight = tetrabot.evolve(tmp_path / "straight", config=small_config(3))
    assert ((tmp_path / "run/history.csv").read_text() ==
            (tmp_path / "straight/history.csv").read_text())
    assert np.array_equal(r.best_genome, straight.best_genome)


def test_keyboard_interrupt_in_the_callback(tmp_path):
    def stop():
        raise KeyboardInterrupt
    interrupted_then_resumed(tmp_path, stop)


def test_sigint_in_the_callback(tmp_path):
    interrupted_then_resumed(tmp_path, lambda: os.kill(os.getpid(), signal.SIGINT))


def test_another_exception_stops_the_run_and_is_raised(tmp_path):
    def callback(p):
        raise RuntimeError("enough")
    with pytest.raises(RuntimeError, match="enough"):
        tetrabot.evolve(tmp_path / "run", config=small_config(3), callback=callback)
    assert read_json(tmp_path / "run/result.json")["reason"] == "interrupted"


CHILD = """
import sys, tetrabot
try:
    tetrabot.evolve(sys.argv[1], config=%r, threads=1)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(130)
"""


def test_ctrl_c_from_outside_while_a_generation_runs(tmp_path, python):
    # SIGINT sent by another process while the child is inside the run loop
    # (in C++, the GIL released) and no Python code of its own runs: only the
    # binding's check for signals after each generation sees it. The run
    # stops after the generation in hand, then KeyboardInterrupt is raised.
    config = small_config(200, duration=4.0)
    run = tmp_path / "run"
    child = subprocess.Popen([python, "-c", CHILD % config, str(run)],
                             stdout=subprocess.PIPE, text=True, env=os.environ)
    # generation 0 is written (the checkpoint after every generation)
    deadline = time.monotonic() + 60
    while not (run / "checkpoint.json").exists():
        assert child.poll() is None and time.monotonic() < deadline
        time.sleep(0.005)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=60)
    assert child.returncode == 130, out
    assert out.splitlines() == ["KeyboardInterrupt"]
    result = read_json(run / "result.json")
    assert result["reason"] == "interrupted" and not result["finished"]
    # stopped after the generation in hand (0 when the signal came before
    # its progress was reported, else 1, or a little later where this
    # process was slow to send it), far from its cap of 200
    assert result["generations"] < 5
    r = tetrabot.resume(run, max_generations=result["generations"] + 1)
    assert r.finished and r.generations == result["generations"] + 1
