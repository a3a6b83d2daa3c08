# Shared by the module's tests: the CLI to compare with (TETRABOT_CLI, set by
# CTest) and the source tree (TETRABOT_SOURCE_DIR).
import json
import os
import subprocess
import sys
import threading
import time

import pytest

CLI = os.environ.get("TETRABOT_CLI", "")
SOURCE = os.environ.get("TETRABOT_SOURCE_DIR",
                        os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def run_cli(*args, cwd=None):
    """The CLI's exit code, stdout and stderr."""
    assert CLI, "TETRABOT_CLI is not set (run through ctest)"
    p = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    return p.returncode, p.stdout, p.stderr


def cli_json(*args, cwd=None):
    """The JSON the CLI prints (a command run with --json)."""
    code, out, err = run_cli(*args, cwd=cwd)
    assert code == 0, err
    return json.loads(out)


def cli_error(*args, cwd=None):
    """The CLI's one-line message for bad input (exit 2), without 'tetrabot: error: '."""
    code, out, err = run_cli(*args, cwd=cwd)
    assert code == 2, (code, out, err)
    lines = err.splitlines()
    assert len(lines) == 1, err
    prefix = "tetrabot: error: "
    assert lines[0].startswith(prefix), err
    return lines[0][len(prefix):]


# a small evolve config: the CLI tests' (tests/apps/cli_fixture.h), 1 sine per motor
def small_config(generations, engine="ode", duration=1.0):
    return {"format": "tetrabot-evolve", "version": 4, "extends": "default", "engine": engine,
            "sines_per_motor": 1, "duration": duration, "cache_capacity": 16,
            "ga": {"population": 8, "survivors": 4}, "stop": {"max_generations": generations}}


@pytest.fixture
def python():
    """The interpreter running the tests (Debian's python3 under CTest)."""
    return sys.executable


def runs_without_the_gil(call):
    """Whether another Python thread runs while call() runs: this thread wakes
    from a short sleep before call() returns in a worker thread (with the
    GIL held throughout, it would wake only after)."""
    started, times = threading.Event(), {}

    def work():
        started.set()
        call()
        times["end"] = time.monotonic()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    time.sleep(0.01)
    woke = time.monotonic()
    worker.join()
    return woke < times["end"]
