# Bad input raises ValueError with the one-line message the CLI prints for
# the same input (after "tetrabot: error: "); an argument is named as
# Python names it (duration, not --duration).
import json

import pytest

import tetrabot
from conftest import cli_error, small_config

BAD_ROBOT = "format: tetrabot-robot\nversion: 2\nextends: default\ncontact:\n  mu: -1\n"
BAD_YAML = "format: tetrabot-robot\nversion: 2\nextends: [default\n"
BAD_CONTROLLER = json.dumps({"format": "tetrabot-controller", "version": 1, "type": "sine-sum",
                             "motors": 4, "sines_per_motor": 1, "genome": [0.0] * 15})
FAST_CONTROLLER = json.dumps({"format": "tetrabot-controller", "version": 1, "type": "sine-sum",
                              "motors": 4, "sines_per_motor": 1,
                              "genome": [0.0, 0.1, 900.0, 0.0] * 4})


def message(call, *args, **kwargs):
    with pytest.raises(ValueError) as e:
        call(*args, **kwargs)
    text = str(e.value)
    assert "\n" not in text
    return text


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_robot_files(tmp_path):
    for name, text in (("bad.yaml", BAD_ROBOT), ("broken.yaml", BAD_YAML)):
        path = write(tmp_path, name, text)
        cli = cli_error("simulate", "--robot", path, "--controller", "demo")
        assert path in cli
        assert message(tetrabot.load_robot, path) == cli
        assert message(tetrabot.compile, path) == cli
        assert message(tetrabot.simulate, "demo", robot=path) == cli
    missing = str(tmp_path / "none.yaml")
    assert message(tetrabot.load_robot, missing) == cli_error("simulate", "--robot", missing,
                                                              "--controller", "demo")


def test_controller_files(tmp_path):
    for name, text in (("short.json", BAD_CONTROLLER), ("fast.json", FAST_CONTROLLER),
                       ("broken.json", "{")):
        path = write(tmp_path, name, text)
        cli = cli_error("simulate", "--controller", path)
        assert path in cli
        assert message(tetrabot.simulate, path) == cli
    # the reader's own refusals (the too-fast sine is simulate's check)
    path = write(tmp_path, "short.json", BAD_CONTROLLER)
    assert message(tetrabot.load_controller, path) == cli_error("simulate", "--controller", path)
    assert message(tetrabot.load_controller, "nosuch") == cli_error("simulate", "--controller",
                                                                    "nosuch")


def test_arguments_named_as_python_names_them():
    cases = [({"duration": 0.0}, ["--duration", "0"]),
             ({"duration": 1e6}, ["--duration", "1e6"]),
             ({"dt": 0.5}, ["--dt", "0.5"]),
             ({"engine": "bullet"}, ["--engine", "bullet"]),
             ({"permutation": [0, 1, 1, 2]}, ["--permute", "0,1,1,2"])]
    for kwargs, args in cases:
        cli = cli_error("simulate", "--controller", "demo", *args)
        python = cli.replace(args[0], list(kwargs)[0], 1)
        assert message(tetrabot.simulate, "demo", **kwargs) == python, cli


def test_evolve_configs_and_run_directories(tmp_path):
    config = write(tmp_path, "evolve.yaml",
                   "format: tetrabot-evolve\nversion: 4\nextends: default\nga:\n"
                   "  population: 8\n  survivors: 5\n")
    out = str(tmp_path / "run")
    cli = cli_error("evolve", "--config", config, "--out", out, "--quiet")
    assert config in cli
    assert message(tetrabot.evolve, out, config=config) == cli
    # a run directory that is not empty; a resume of what is not a run
    (tmp_path / "full").mkdir()
    write(tmp_path, "full/x", "x")
    full = str(tmp_path / "full")
    assert message(tetrabot.evolve, full, config=small_config(1)) == cli_error(
        "evolve", "--out", full, "--quiet")
    assert message(tetrabot.resume, full) == cli_error("evolve", "--resume", full, "--quiet")


def test_dicts_are_named_by_their_argument():
    text = message(tetrabot.load_robot, {"format": "tetrabot-robot", "version": 2,
                                         "extends": "default", "contact": {"mu": -1}})
    assert text.startswith("robot") and "contact.mu" in text
    bad = small_config(1)
    bad["ga"]["survivors"] = 5
    text = message(tetrabot.evolve, "unused", config=bad)
    assert text.startswith("config") and "survivors" in text
    text = message(tetrabot.simulate, {"format": "tetrabot-controller"})
    assert text.startswith("controller")
