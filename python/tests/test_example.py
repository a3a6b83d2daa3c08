# examples/python/cmaes_gait.py at tiny scale: Debian's python3-cmaes on
# evaluate_batch; its best controller replays to the distance it printed.
import os
import re
import subprocess

import tetrabot
from conftest import SOURCE


def test_cmaes_gait(tmp_path, python):
    best = tmp_path / "best.json"
    p = subprocess.run([python, os.path.join(SOURCE, "examples/python/cmaes_gait.py"),
                        "--generations", "3", "--population", "6", "--duration", "1",
                        "--threads", "2", "--out", str(best)],
                       capture_output=True, text=True, env=os.environ, timeout=120)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert sum(line.startswith("generation ") for line in lines) == 3
    m = re.fullmatch(r"best distance (-?[0-9.]+) cm in 1 s \(native\)", lines[-2])
    assert m, p.stdout
    replay = tetrabot.simulate(best, engine="native", duration=1.0)
    assert f"{replay.distance_cm:.2f}" == m.group(1)
