"""Projects and airframes: files and dicts round trip, edits are validated, the actuation matrix
equals the paper's formula built from the rotors' own attributes."""

import copy
import json

import numpy as np
import pytest

import mavrisk
from conftest import PROJECTS_DIR, cli_json, load, same


def test_to_dict_is_the_file_and_round_trips(project_path, tmp_path):
    project = mavrisk.Project.load(project_path)
    d = project.to_dict()
    assert d["format"] == "mavrisk-project"
    assert d == json.loads(json.dumps(d))  # plain JSON types only
    again = mavrisk.Project.from_dict(d)
    assert again.to_dict() == d
    assert again.airframe == project.airframe
    target = tmp_path / "copy.json"
    again.save(target)
    assert mavrisk.Project.load(target).to_dict() == d
    assert json.loads(target.read_text()) == d
    # The file on disk holds the same project as the dict (the loader's normal form of it).
    assert mavrisk.Project.from_dict(json.loads(project_path.read_text())).to_dict() == d


def test_a_project_edited_as_a_dict():
    d = load("quad-pnpn").to_dict()
    d["airframe"]["mass"] = 1.2
    d["airframe"]["rotors"][1]["omega_max"] = 700.0
    p = mavrisk.Project.from_dict(d)
    assert p.airframe.mass == 1.2
    assert p.airframe.rotors[1].omega_max == 700.0
    assert p.airframe.omega_max.tolist() == [d["airframe"]["rotors"][i]["omega_max"] for i in range(4)]


def test_the_actuation_matrix_is_the_papers_formula(project_path):
    airframe = mavrisk.Project.load(project_path).airframe
    a = airframe.actuation_matrix()
    assert a.shape == (4, airframe.rotor_count)
    for k, r in enumerate(airframe.rotors):
        s = 1.0 if r.spin == "CW" else -1.0
        axis = r.axis / np.linalg.norm(r.axis)
        torque = r.b * np.cross(r.position, axis) + s * r.d * axis
        np.testing.assert_allclose(a[:, k], [r.b * axis[2], *torque], rtol=1e-12, atol=1e-18)
    same(a, cli_json("analyze", project_path, "--max-order", "0")["actuation_matrix"])


def test_rotors_are_live_views_and_edits_are_validated():
    project = load("hexa-pnpnpn")
    airframe = project.airframe
    rotor = airframe.rotors[2]
    assert rotor.attached
    rotor.omega_max = 900.0
    assert project.airframe.omega_max[2] == 900.0  # the project's own airframe changed
    assert project.to_dict()["airframe"]["rotors"][2]["omega_max"] == 900.0
    rotor.spin = "P"
    assert airframe.spins[2] == "CCW"
    with pytest.raises(mavrisk.ValidationError) as e:
        airframe.rotors[2].omega_max = -1.0
    assert e.value.field == "airframe.rotors[2].omega_max"
    assert "airframe.rotors[2].omega_max" in str(e.value)
    assert isinstance(e.value, ValueError)
    assert airframe.rotors[2].omega_max == 900.0  # a refused edit changes nothing
    with pytest.raises(mavrisk.ValidationError) as e:
        airframe.rotors[1].position = airframe.rotors[0].position  # coincident rotors
    assert e.value.field == "airframe.rotors[1].position"
    with pytest.raises(mavrisk.ValidationError) as e:
        airframe.capacity = [1, 1, 1, 1, 1, float("nan")]
    assert e.value.field.startswith("capacity")
    airframe.capacity = [1, 1, 1, 1, 1, 0.5]
    assert airframe.rotors[5].capacity == 0.5
    # A copy is a value of its own.
    own = airframe.rotors[0].copy()
    assert not own.attached and own == airframe.rotors[0]
    own.b = 2 * own.b
    assert own != airframe.rotors[0]


def test_an_airframe_built_from_rotors_equals_the_preset():
    d = load("quad-pnpn").to_dict()
    del d["airframe"]["aerodynamics"]  # the constructor's airframe has none (it is set through the dict)
    quad = mavrisk.Project.from_dict(d).airframe
    rotors = [mavrisk.Rotor(r.position, r.spin, r.b, r.d, r.omega_max, axis=r.axis) for r in quad.rotors]
    built = mavrisk.Airframe(quad.name, quad.mass, quad.inertia, rotors, gravity=quad.gravity,
                             rotor_inertia=quad.rotor_inertia)
    assert built == quad
    same(built.actuation_matrix(), quad.actuation_matrix())
    sym = mavrisk.Airframe.symmetric(4, "PNPN", arm_length=0.211, mass=quad.mass)
    same(sym.positions, quad.positions)
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.Rotor([0, 0, 0], "CW", 1e-5, 1e-7, float("nan"))
    assert e.value.field == "rotor.omega_max"
    with pytest.raises(mavrisk.ValidationError):
        mavrisk.Rotor([0, 0, 0], "up", 1e-5, 1e-7, 800)


def test_copies_are_independent():
    project = load("octo-ppnnppnn")
    other = copy.deepcopy(project)
    other.airframe.mass = 2.5
    assert project.airframe.mass == 1.8 and other.airframe.mass == 2.5
    presets = {p.stem for p in PROJECTS_DIR.glob("*.json")}
    assert "octo-ppnnppnn" in presets
    preset = mavrisk.Project.preset("octo-ppnnppnn").airframe
    same(preset.actuation_matrix(), project.airframe.actuation_matrix())
