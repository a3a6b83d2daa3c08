# simulate: one episode, every metric of `tetrabot simulate --json` with its
# unit, the trajectory as NumPy arrays equal to the CLI's CSV.
import csv

import numpy as np
import pytest

import tetrabot
from conftest import cli_json, runs_without_the_gil


def test_every_metric_of_the_cli_with_its_unit():
    r = tetrabot.simulate("demo", duration=0.5)
    cli = cli_json("simulate", "--controller", "demo", "--duration", "0.5", "--json")
    for key in ("robot", "controller", "engine", "permutation", "sines_per_motor"):
        cli.pop(key)
    assert list(r.keys()) == list(cli.keys())
    assert r.as_dict() == cli  # bit for bit: the CLI prints the shortest exact decimals
    assert r.units["distance_cm"] == "cm"
    assert r.units["speed_m_per_min"] == "m/min"
    assert r.units["heading_deg"] == "deg"
    assert set(r.units) == set(r.meanings) == set(r.keys())
    assert r.healthy and r.status == "ok"
    assert r.distance_cm == r["distance_cm"] > 0
    assert r.engine == "ode"
    assert r.controller.sines_per_motor == 2
    assert r.trajectory is None
    with pytest.raises(AttributeError):
        r.distance_m


def test_trajectory_arrays_equal_the_cli_csv(tmp_path):
    r = tetrabot.simulate("demo", duration=0.2, trajectory=True, stride=10)
    t = r.trajectory
    csv_path = tmp_path / "t.csv"
    cli_json("simulate", "--controller", "demo", "--duration", "0.2", "--trajectory", csv_path,
             "--trajectory-stride", "10", "--json")
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    n = len(rows)
    assert n == 21 and t.t.shape == (n,)
    assert t.frame_position.shape == (n, 3) and t.units["frame_position"] == "m"
    assert t.frame_orientation.shape == (n, 4)
    assert t.motor_angle.shape == (n, 4) and t.units["motor_angle"] == "rad"
    assert t.units["spring_force"] == "N"
    # the CSV's columns, bit for bit
    col = lambda name: np.array([float(row[name]) for row in rows])
    assert np.array_equal(t.t, col("t"))
    for i, axis in enumerate("xyz"):
        assert np.array_equal(t.frame_position[:, i], col("frame_" + axis))
        assert np.array_equal(t.sphere_position[:, i], col("sphere_" + axis))
    for i in range(4):
        assert np.array_equal(t.motor_setpoint[:, i], col(f"motor{i}_setpoint"))
        assert np.array_equal(t.spring_length[:, i], col(f"spring{i}_length"))
    assert np.array_equal(t.frame_contacts, col("frame_contacts"))
    # channels beyond the CSV
    assert t.motor_torque.shape == (n, 4) and t.units["motor_torque"] == "N*m"
    assert t.sphere_angular_velocity.shape == (n, 3)


def test_controller_as_dict_file_and_genome_give_the_same_episode(tmp_path):
    demo = tetrabot.load_controller("demo")
    path = tmp_path / "demo.json"
    path.write_text(demo.to_json())
    import json
    results = [tetrabot.simulate(c, duration=0.3).distance_cm
               for c in ("demo", demo, path, json.loads(demo.to_json()), demo.genome,
                         list(demo.genome))]
    assert len(set(results)) == 1


def test_engines_dt_and_permutation():
    ode = tetrabot.simulate("demo", duration=0.3)
    native = tetrabot.simulate("demo", engine="native", duration=0.3)
    assert native.engine == "native" and native.healthy
    assert native.distance_cm != ode.distance_cm
    r = tetrabot.simulate("demo", duration=0.3, dt=0.0005)
    assert r.dt_s == 0.0005 and r.steps == 600
    p = tetrabot.simulate("demo", duration=0.3, permutation=[0, 2, 3, 1])
    assert tuple(p.controller.permutation) == (0, 2, 3, 1)
    cli = cli_json("simulate", "--controller", "demo", "--duration", "0.3", "--permute",
                   "0,2,3,1", "--json")
    assert p.distance_cm == cli["distance_cm"]


def test_a_best_json_brings_its_engine(tmp_path):
    # as the CLI: an evolve run's best.json names the engine its fitness came from
    best = tmp_path / "best.json"
    import json
    c = json.loads(tetrabot.load_controller("demo").to_json())
    c["episode"] = {"engine": "native"}
    best.write_text(json.dumps(c))
    assert tetrabot.simulate(best, duration=0.2).engine == "native"
    assert tetrabot.simulate(best, duration=0.2, engine="ode").engine == "ode"


def test_simulate_releases_the_gil():
    assert runs_without_the_gil(lambda: tetrabot.simulate("demo", duration=40.0))


def test_firmware_in_the_loop_as_the_cli(tmp_path):
    # the servos commanded as firmware does: the CLI's episode bit for bit,
    # a best.json's episode.link replayed, and out-of-range values refused
    r = tetrabot.simulate("demo", duration=1.0, update_rate=30, position_resolution=1024,
                          latency_ms=10)
    cli = cli_json("simulate", "--controller", "demo", "--duration", "1", "--update-rate", "30",
                   "--position-resolution", "1024", "--latency", "10", "--json")
    assert r.distance_cm == cli["distance_cm"]
    assert r.distance_cm != tetrabot.simulate("demo", duration=1.0).distance_cm
    import json
    c = json.loads(tetrabot.load_controller("demo").to_json())
    c["episode"] = {"engine": "ode", "link": {"update_rate_hz": 30, "position_steps": 1024,
                                              "position_range_deg": 300, "latency_ms": 10}}
    best = tmp_path / "best.json"
    best.write_text(json.dumps(c))
    assert tetrabot.simulate(best, duration=1.0).distance_cm == r.distance_cm
    with pytest.raises(ValueError, match=r"^update_rate: 0 is out of range, allowed \(0, 1000\] Hz$"):
        tetrabot.simulate("demo", update_rate=0)
    with pytest.raises(ValueError, match=r"^position_resolution: 1 is out of range"):
        tetrabot.simulate("demo", position_resolution=1)
    genomes = np.array([tetrabot.load_controller("demo").genome])
    linked = tetrabot.evaluate_batch(genomes, duration=1.0, update_rate=30,
                                     position_resolution=1024, latency_ms=10)
    assert linked[0] * 100 == pytest.approx(r.distance_cm, rel=1e-12)
