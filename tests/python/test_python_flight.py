"""plan, simulate, campaign and search: the module against the CLI's JSON (small settings), the
arrays against the JSON's rows and the CLI's CSV."""

import csv
import io
import os
import subprocess

import numpy as np
import pytest

import mavrisk
from conftest import PROJECTS_DIR, cli_json, load, rows, same

PLAN_PROJECT = "octo-moderate"  # a project with a mission block (campaigns fly its plans)
PLAN_ARGS = dict(modes=["M1"], fixed_time=20.0, planners="rsp")
PLAN_CLI = ["--modes", "M1", "--time", "20", "--planner", "rsp"]


@pytest.fixture(scope="module")
def planned():
    """plan() once for the module's tests, and the CLI's JSON of the same design."""
    got = mavrisk.plan(load(PLAN_PROJECT), **PLAN_ARGS)
    want = cli_json("plan", PROJECTS_DIR / f"{PLAN_PROJECT}.json", *PLAN_CLI)
    return got, want


@pytest.fixture(scope="module")
def planned_file(planned, tmp_path_factory):
    """The project with its design stored, as a file the CLI reads."""
    path = tmp_path_factory.mktemp("planned") / "planned.json"
    planned[0]["project"].save(path)
    return path


def test_plan_equals_the_cli(planned):
    got, want = planned
    assert got["result"] == want
    assert set(got["plans"]) == {p["name"] for p in want["planners"]}
    for run in want["planners"]:
        arrays = got["plans"][run["name"]]
        samples = run["samples"]
        assert len(samples) > 10
        same(arrays["t"], [s["t"] for s in samples])
        same(arrays["q"], rows(s["q"] for s in samples))
        same(arrays["wrench"], rows(s["wrench"] for s in samples))
        same(arrays["linearised_wrench"], rows(s["wrench_linearised"] for s in samples))
        same(arrays["exact_wrench"], rows(s["wrench_exact"] for s in samples))
        same(arrays["margins"], rows(s["readiness"] for s in samples))
        same(arrays["violations"], [run["violations"][m]["pairs"] for m in got["modes"]])
        same(arrays["violated_samples"], [run["violations"][m]["samples"] for m in got["modes"]])
        assert arrays["duration"] == run["time"] == got["comparison_time"]
        assert arrays["feasible"] == run["feasible"]
        # The derivatives are those of q: integrating dq over the samples gives q's change.
        dt = np.diff(arrays["t"])
        integral = np.sum(0.5 * (arrays["dq"][1:] + arrays["dq"][:-1]) * dt[:, None], axis=0)
        np.testing.assert_allclose(integral, arrays["q"][-1] - arrays["q"][0], atol=2e-2 * np.ptp(arrays["q"]))
    assert got["modes"] == [m["name"] for m in want["modes"]]
    assert got["minimum_times"] == {}  # a fixed time: nothing searched
    assert got["project"].has_design and got["project"].design_is_current


def test_minimum_times_equal_the_cli():
    got = mavrisk.plan(load(PLAN_PROJECT), planners="rip", modes="M1")
    want = cli_json("plan", PROJECTS_DIR / f"{PLAN_PROJECT}.json", "--planner", "rip", "--modes", "M1")
    assert got["result"] == want
    searched = {r["name"]: r["t_min"] for r in want["at_minimum_time"]}
    assert got["minimum_times"] == searched and searched["RIP"] > 0


def simulation_csv(*args):
    done = subprocess.run([os.environ["MAVRISK_CLI"], "simulate", *map(str, args), "--csv", "-"],
                          capture_output=True, text=True, check=True)
    table = list(csv.reader(io.StringIO(done.stdout)))
    header = [h.split(" [")[0] for h in table[0]]
    values = np.array(table[1:], dtype=float)
    return {name: values[:, i] for i, name in enumerate(header)}


def test_simulate_equals_the_cli():
    path = PROJECTS_DIR / "octo-ppnnppnn.json"
    got = mavrisk.simulate(mavrisk.Project.load(path), faults=["3@2", "5:0.5@3"], duration=4.0)
    args = [path, "--fault", "3@2", "--fault", "5:0.5@3", "--duration", "4"]
    assert got["summary"] == cli_json("simulate", *args)
    assert got["metrics"] == got["summary"]["metrics"] and got["metrics"]["simulated_time"] == 4.0
    assert got["crashed"] == got["summary"]["crash"]["crashed"]
    series = simulation_csv(*args)
    t = got["t"]
    assert t.shape[0] == series["t"].shape[0] > 100
    np.testing.assert_allclose(t, series["t"], rtol=1e-6, atol=1e-9)
    for i, axis in enumerate("xyz"):
        np.testing.assert_allclose(got["position"][:, i], series[axis], rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(got["reference_position"][:, i], series[axis + "_ref"], rtol=1e-6, atol=1e-9)
    for k in range(8):
        np.testing.assert_allclose(got["theta_hat"][:, k], series[f"theta_hat_{k + 1}"], rtol=1e-6, atol=1e-9)
        np.testing.assert_allclose(got["speed"][:, k], series[f"omega_{k + 1}"], rtol=1e-6, atol=1e-9)
    # The fault is in the true capacities from its time on.
    assert got["theta_true"][t < 2, 2].min() == 1 and got["theta_true"][t > 2.01, 2].max() == 0
    assert got["theta_true"][t > 3.01, 4].max() == 0.5


def test_simulate_a_plan_equals_the_cli(planned, planned_file):
    project = planned[0]["project"]
    got = mavrisk.simulate(project, plan="RSP", worst_fault=True)
    want = cli_json("simulate", planned_file, "--plan", "RSP", "--worst-fault")
    assert got["summary"] == want
    assert got["summary"]["plan"]["source"] == "the project's stored design"
    assert got["t"][-1] == pytest.approx(want["plan"]["duration"], abs=0.02)
    assert got["crash_time"] is None or got["crash_time"] == want["crash"]["time"]


def test_campaign_equals_the_cli(planned, planned_file):
    project = planned[0]["project"]
    got = mavrisk.campaign(project, modes=["M1", "M2"], times=2, planners=["RSP"])
    want = cli_json("campaign", planned_file, "--modes", "M1,M2", "--times", "2", "--planners", "RSP")
    assert got["result"] == want
    flights = want["flights"]
    assert len(flights) == 4 == got["flights"]["index"].shape[0]
    same(got["flights"]["index"], [f["index"] for f in flights])
    same(got["flights"]["fault_time"], [f["time"] for f in flights])
    assert list(got["flights"]["outcome"]) == [f["outcome"] for f in flights]
    same(got["flights"]["margin"], [f["margin"] for f in flights])
    same(got["flights"]["rms_error_after"], [f["rms_error_after"] for f in flights])
    same(got["flights"]["crash_time"], [np.nan if f["crash_time"] is None else f["crash_time"] for f in flights])
    same(got["flights"]["noise_seed"], [f["noise_seed"] for f in flights])
    assert [got["plans"][p] for p in got["flights"]["plan"]] == [f["planner"] for f in flights]
    assert [got["modes"][m] for m in got["flights"]["mode"]] == [f["mode"] for f in flights]
    # Deterministic: a second run with two threads gives the same flights.
    again = mavrisk.campaign(project, modes=["M1", "M2"], times=2, planners=["RSP"], threads=2)
    assert again["result"] == got["result"]


def test_search_equals_the_cli():
    got = mavrisk.search(4, cants=[0, 10])
    want = cli_json("search", "--rotors", "4", "--cant", "0,10")
    assert got["result"] == want
    assert len(got["ranked"]) >= 2
    best = got["ranked"][0]
    assert best["rank"] == 1
    assert isinstance(best["airframe"], mavrisk.Airframe)
    # The ranked airframe's own analysis gives its score.
    table = mavrisk.analyze(best["airframe"], max_order=1)
    assert table["margin"][1:].min() == pytest.approx(best["worst_single_margin"], abs=1e-9)
