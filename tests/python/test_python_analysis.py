"""analyze, margins and hull: the module against the CLI's JSON on every sample project, and
against each other (margins by the fault table, by the admissible set's facets)."""

import itertools

import numpy as np
import pytest

import mavrisk
from conftest import cli_json, load, rows, same


def test_analyze_equals_the_cli_on_every_project(project_path):
    project = mavrisk.Project.load(project_path)
    got = mavrisk.analyze(project)
    want = cli_json("analyze", project_path)
    cases = want["cases"]
    assert len(cases) > 1
    assert list(got["fault"]) == [c["fault"] for c in cases]
    assert list(got["class"]) == [c["class"] for c in cases]
    assert list(got["paper_class"]) == [c["paper_class"] for c in cases]
    same(got["order"], [c["order"] for c in cases])
    same(got["margin"], [c["margin"] for c in cases])
    same(got["e_p"], rows(c["e_p"] for c in cases))
    same(got["e_p_yaw_free"], rows(c["e_p_yaw_free"] for c in cases))
    same(got["facets"], [c["facets"] for c in cases])
    same(got["set_dimension"], [c["set_dimension"] for c in cases])
    same(got["capacity"], rows(c["capacity"] for c in cases))
    same(got["omega"], rows(c["omega"] for c in cases))
    assert list(got["converged"]) == [c["converged"] for c in cases]
    for i, c in enumerate(cases):
        if c["weak_directions"]:
            same(got["weak_direction"][i], c["weak_directions"][0]["normal"])
            same(got["weak_slack"][i], c["weak_directions"][0]["slack"])
        else:
            assert np.isnan(got["weak_direction"][i]).all() and np.isnan(got["weak_slack"][i])
    assert got["summary"] == want["summary"]
    assert got["actuation_matrix"] == want["actuation_matrix"]
    assert got["wrench"] == want["wrench"]
    # One row per case in every array.
    for key, value in got.items():
        if isinstance(value, np.ndarray):
            assert value.shape[0] == len(cases), key


def test_analyze_of_named_faults_and_orders():
    airframe = load("hexa-pnpnpn").airframe
    named = mavrisk.analyze(airframe, faults=["M14", "3:40%"])
    assert list(named["fault"]) == ["M14", "M3:40%"]
    full = mavrisk.analyze(airframe, max_order=3)
    assert len(full["fault"]) == 1 + 6 + 15 + 20
    index = list(full["fault"]).index("M14")
    same(named["margin"][0], full["margin"][index])
    assert mavrisk.analyze(airframe, max_order=0)["fault"].tolist() == ["healthy"]


def all_masks(m, max_order):
    return np.array(
        [[0.0 if i in failed else 1.0 for i in range(m)] for k in range(max_order + 1)
         for failed in itertools.combinations(range(m), k)])


def test_margins_equal_the_fault_table_and_the_facets(project_path):
    airframe = mavrisk.Project.load(project_path).airframe
    masks = all_masks(airframe.rotor_count, 2)
    margins = mavrisk.margins(airframe, masks)
    assert margins.shape == (len(masks),)
    table = mavrisk.analyze(airframe, max_order=2)
    same(margins, table["margin"])  # the same cases in the same (enumeration) order
    same(table["capacity"], masks)
    # Independently: the signed distance of hover to the facets of each set (inside: min slack).
    u = airframe.hover_wrench()
    for theta, margin in zip(masks[:8], margins[:8]):
        h = mavrisk.hull(airframe, theta)
        assert h["margin"] == pytest.approx(margin, abs=1e-9)
        if h["dimension"] == 4 and margin > 0:
            assert np.min(h["b"] - h["A"] @ u) == pytest.approx(margin, rel=1e-9)


def test_margins_of_partial_capacities_are_monotone():
    airframe = load("octo-ppnnppnn").airframe
    theta = np.ones((5, 8))
    theta[:, 2] = [1.0, 0.8, 0.6, 0.4, 0.2]
    m = mavrisk.margins(airframe, theta)
    assert np.all(np.diff(m) <= 0) and m[-1] < m[0]  # less of rotor 3, never more margin
    same(m[0], mavrisk.analyze(airframe, max_order=0)["margin"][0])
    same(m[3], mavrisk.analyze(airframe, faults=["3:0.4"])["margin"][0])


@pytest.mark.parametrize("fault", ["healthy", "M1", "M13"])
def test_hull_equals_the_cli_on_every_project(project_path, fault):
    project = mavrisk.Project.load(project_path)
    got = mavrisk.hull(project.airframe, fault=fault, wrench=project.wrench)
    want = cli_json("hull", project_path, "--fault", fault)
    inequalities = want["set"]["inequalities"]
    same(got["A"], rows(f["normal"] for f in inequalities))
    same(got["b"], [f["offset"] for f in inequalities])
    assert got["dimension"] == want["set"]["dimension"]
    assert got["facets"] == want["set"]["facet_count"]
    same(got["margin"], want["hover"]["margin"])
    assert got["set"] == want["set"]
    # The vertices satisfy every inequality and each inequality of a set with interior holds as an
    # equality at (at least) 4 of them: the H- and V-representations describe the same polytope.
    vertices = got["vertices"]
    scale = np.abs(got["b"]).max() + 1
    slack = got["b"][:, None] - got["A"] @ vertices.T
    assert slack.min() > -1e-9 * scale
    if got["dimension"] == 4:
        assert ((np.abs(slack) < 1e-9 * scale).sum(axis=1) >= 4).all()
        assert vertices.shape[0] >= 5


def test_hull_of_theta_equals_the_hull_of_the_fault():
    airframe = load("hexa-pnpnpn").airframe
    a = mavrisk.hull(airframe, [0, 1, 1, 1, 1, 0])
    b = mavrisk.hull(airframe, fault="M16")
    same(a["A"], b["A"])
    same(a["b"], b["b"])
    same(a["vertices"], b["vertices"])


def test_the_6d_wrench():
    airframe = load("hexa-pnpnpn").airframe
    airframe.axes = [[0.2 * np.cos(k), 0.2 * np.sin(k), 1.0] for k in range(6)]  # canted
    table = mavrisk.analyze(airframe, max_order=1, wrench="6d")
    assert table["e_p"].shape == (7, 6) and table["weak_direction"].shape == (7, 6)
    assert airframe.actuation_matrix("6d").shape == (6, 6)
    h = mavrisk.hull(airframe, wrench="6d")
    assert h["A"].shape[1] == 6
    same(h["margin"], table["margin"][0])
