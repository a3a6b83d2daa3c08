# Specs: a robot from a built-in name, a dict or a YAML file, compiled, its
# fields read back; controllers from a name, a dict, a file or a genome.
import math

import numpy as np
import pytest

import tetrabot


def test_builtin_robots_and_engines():
    names = tetrabot.robot_names()
    assert names[0] == "default"
    assert "paper-literal-servo" in names and "dx117" in names
    assert "ode" in tetrabot.ENGINES and "native" in tetrabot.ENGINES
    assert tetrabot.__version__


def test_spec_fields_with_units():
    spec = tetrabot.load_robot("default")
    assert spec.name == "tetrabot-prototype"
    assert spec.fields["frame.mass"] == 0.776  # Table II
    assert spec.units["frame.mass"] == "kg"
    assert spec.fields["spring.stiffness"] == 360.0
    assert spec.units["spring.stiffness"] == "N/m"
    assert spec.units.keys() == spec.fields.keys()


def test_spec_from_a_dict_extends_a_builtin():
    spec = tetrabot.load_robot({"format": "tetrabot-robot", "version": 2, "extends": "default",
                                "name": "slippery", "contact": {"mu": 0.5, "mu2": 0.5}})
    default = tetrabot.load_robot()
    assert spec.name == "slippery"
    assert spec.fields["contact.mu"] == 0.5
    changed = {k for k in spec.fields if spec.fields[k] != default.fields[k]}
    assert changed == {"contact.mu", "contact.mu2"}


def test_spec_from_a_yaml_file_round_trips(tmp_path):
    spec = tetrabot.load_robot("dx117")
    path = tmp_path / "robot.yaml"
    path.write_text(spec.to_yaml())
    again = tetrabot.load_robot(path)  # os.PathLike
    assert again.fields == spec.fields
    assert again.to_yaml() == spec.to_yaml()
    assert tetrabot.load_robot(str(path)).name == "dx117"


def test_compiled_model_fields():
    model = tetrabot.compile("default")
    spec = model.spec
    assert model.frame_mass == spec.fields["frame.mass"]
    assert model.sphere_mass == spec.fields["sphere.mass"]
    assert model.spring_stiffness == spec.fields["spring.stiffness"]
    assert model.vertices.shape == (4, 3)
    # vertex 0 on top, the others at the centroid-to-vertex distance
    assert model.vertices[0][2] > 0
    assert np.allclose(np.linalg.norm(model.vertices, axis=1), model.centroid_to_vertex)
    a = spec.fields["frame.side_length"]
    assert math.isclose(model.centroid_to_vertex, a * math.sqrt(6) / 4)
    assert model.frame_inertia.shape == (3, 3)
    assert len(model.edges) == 6 and len(model.mounts) == 4
    eq = model.equilibrium
    assert eq["spring_tension"].shape == (4,)
    assert eq["sag"] > 0 and eq["frequencies_hz"].shape == (3,)
    # the paper's equation (4)
    assert math.isclose(model.eq4_sphere_hz,
                        math.sqrt(4 * model.spring_stiffness / model.sphere_mass) / (2 * math.pi))


def test_compile_a_dict():
    model = tetrabot.compile({"format": "tetrabot-robot", "version": 2, "extends": "default",
                              "sphere": {"mass": 2.0}})
    assert model.sphere_mass == 2.0


def test_controllers(tmp_path):
    demo = tetrabot.load_controller("demo")
    assert demo.sines_per_motor == 2
    assert demo.genome.shape == (32,)
    assert tuple(demo.permutation) == (0, 1, 2, 3)
    # a genome, and the JSON it writes, give the same genes
    again = tetrabot.load_controller(demo.genome)
    assert np.array_equal(again.genome, demo.genome)
    path = tmp_path / "c.json"
    path.write_text(demo.to_json())
    assert np.array_equal(tetrabot.load_controller(path).genome, demo.genome)
    import json
    assert np.array_equal(tetrabot.load_controller(json.loads(demo.to_json())).genome, demo.genome)


def test_genome_bounds():
    lower, upper = tetrabot.genome_bounds("default", sines_per_motor=1)
    assert lower.shape == upper.shape == (16,)
    assert np.all(lower <= upper)
    spec = tetrabot.load_robot()
    # gene order A, B, C, D
    assert upper[2] == spec.fields["genome.frequency_max"]
    assert tetrabot.genome_bounds()[0].shape == (32,)  # the spec's 2 sines


def test_a_wrong_type_is_a_type_error():
    with pytest.raises(TypeError):
        tetrabot.load_robot(3)
    with pytest.raises(TypeError):
        tetrabot.load_robot({"format": object()})
