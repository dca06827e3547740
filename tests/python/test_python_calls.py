"""How calls behave: bad input raises ValueError / TypeError naming the argument or field, a
progress callback that raises (or Ctrl-C) stops a long call, and long calls release the GIL."""

import itertools
import math
import os
import signal
import threading
import time

import numpy as np
import pytest

import mavrisk
from conftest import load


@pytest.fixture
def hexa():
    return load("hexa-pnpnpn").airframe


def test_the_exception_types():
    assert issubclass(mavrisk.ValidationError, ValueError)
    assert issubclass(mavrisk.FileError, OSError)
    assert issubclass(mavrisk.CancelledError, mavrisk.Error)
    assert issubclass(mavrisk.SolverError, mavrisk.Error)


def test_bad_arrays_name_the_argument(hexa):
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.margins(hexa, np.ones((4, 3)))  # 3 columns for 6 rotors
    assert e.value.field == "capacities" and "(k, 6)" in str(e.value) and "(4, 3)" in str(e.value)
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.margins(hexa, np.ones(6))  # one-dimensional
    assert e.value.field == "capacities"
    bad = np.ones((3, 6))
    bad[1, 2] = np.nan
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.margins(hexa, bad)
    assert e.value.field == "capacities[1][2]"
    bad[1, 2] = 1.5
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.margins(hexa, bad)
    assert e.value.field == "capacities[1][2]" and "[0, 1]" in e.value.message
    with pytest.raises(TypeError, match="capacities"):
        mavrisk.margins(hexa, np.array([["a"] * 6]))
    with pytest.raises(TypeError, match="capacities"):
        mavrisk.margins(hexa, "111111")
    with pytest.raises(TypeError):
        mavrisk.margins("hexa", np.ones((1, 6)))
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.hull(hexa, [1, 1])
    assert e.value.field == "theta"
    # Integer and list input is taken as numbers, and an empty batch gives no margins.
    assert mavrisk.margins(hexa, [[1] * 6]).shape == (1,)
    assert mavrisk.margins(hexa, np.ones((0, 6))).shape == (0,)


def test_bad_arguments_name_the_argument(hexa):
    with pytest.raises(TypeError, match="max_order"):
        mavrisk.analyze(hexa, max_order="2")
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.analyze(hexa, max_order=7)
    assert e.value.field == "max_order"
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.analyze(hexa, faults=["M1", "M9"])
    assert e.value.field == "faults[1]"
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.analyze(hexa, wrench="5d")
    assert e.value.field == "wrench"
    with pytest.raises(TypeError, match="progress"):
        mavrisk.analyze(hexa, progress=3)
    project = load("hexa-pnpnpn")
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.plan(project, planners=["rip", "fastest"])
    assert e.value.field == "planners"
    with pytest.raises(TypeError, match="fixed_time"):
        mavrisk.plan(project, fixed_time="20")
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.plan(project, fixed_time=math.nan)
    assert e.value.field == "fixed_time"
    with pytest.raises(TypeError, match="faults"):
        mavrisk.simulate(project, faults=[3])
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.simulate(project, faults=["1@1", "9@1"])
    assert e.value.field == "faults[1]" and "rotor 9" in e.value.message
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.simulate(project, duration=-1.0)
    assert e.value.field == "duration"
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.campaign(project, times=0)
    assert e.value.field == "times"
    with pytest.raises(TypeError, match="times"):
        mavrisk.campaign(project, times=2.5)
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.search(3)
    assert e.value.field == "rotors"
    with pytest.raises(TypeError, match="cants"):
        mavrisk.search(6, cants="ten")
    with pytest.raises(TypeError):
        hexa.mass = "heavy"
    with pytest.raises(mavrisk.ValidationError) as e:
        hexa.mass = math.nan
    assert e.value.field == "airframe.mass"
    with pytest.raises(mavrisk.ValidationError) as e:
        hexa.spins = "PNPN"
    assert e.value.field == "spins"


def test_bad_projects_name_the_field(tmp_path):
    d = load("quad-pnpn").to_dict()
    d["airframe"]["rotors"][2]["omega_max"] = -5
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.Project.from_dict(d)
    assert e.value.field == "airframe.rotors[2].omega_max"
    assert "airframe.rotors[2].omega_max" in e.value.message
    d = load("quad-pnpn").to_dict()
    d["airframe"]["colour"] = "red"
    with pytest.raises(mavrisk.ValidationError, match="colour"):
        mavrisk.Project.from_dict(d)
    d = load("quad-pnpn").to_dict()
    d["airframe"]["mass"] = math.nan
    with pytest.raises(mavrisk.ValidationError) as e:
        mavrisk.Project.from_dict(d)
    assert e.value.field == "airframe.mass"
    d["airframe"]["mass"] = object()
    with pytest.raises(TypeError, match="airframe.mass"):
        mavrisk.Project.from_dict(d)
    with pytest.raises(TypeError):
        mavrisk.Project.from_dict([1, 2])
    with pytest.raises(mavrisk.FileError):
        mavrisk.Project.load(tmp_path / "missing.json")
    (tmp_path / "broken.json").write_text("{\"format\": ")
    with pytest.raises(mavrisk.FileError):
        mavrisk.Project.load(tmp_path / "broken.json")
    with pytest.raises(TypeError, match="path"):
        mavrisk.Project.load(42)


def long_batch(airframe, repeats):
    masks = [[0.0 if i in f else 1.0 for i in range(6)] for k in range(3) for f in itertools.combinations(range(6), k)]
    return np.array(masks * repeats)


def test_a_progress_callback_sees_the_job_and_can_stop_it(hexa):
    batch = long_batch(hexa, 4000)  # 88000 cases: about a second of work, stopped after its second report
    seen = []

    def stop_early(fraction, stage):
        seen.append(fraction)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mavrisk.margins(hexa, batch, progress=stop_early)
    assert len(seen) == 2  # not called again once it raised
    assert 0 < seen[-1] < 0.5  # stopped long before the end (a finished call reports 1)

    reported = []
    mavrisk.margins(hexa, long_batch(hexa, 50), progress=lambda f, s: reported.append((f, s)))
    assert reported and reported[-1][0] == 1.0 and "fault table" in reported[-1][1]
    assert all(b >= a for (a, _), (b, _) in zip(reported, reported[1:]))

    with pytest.raises(ZeroDivisionError):
        mavrisk.margins(hexa, batch, progress=lambda f, s: 1 / 0)


def test_ctrl_c_stops_a_long_call(hexa):
    batch = long_batch(hexa, 2000)  # 44000 cases: seconds of work
    seen = []
    timer = threading.Timer(0.2, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            mavrisk.margins(hexa, batch, progress=lambda f, s: seen.append(f))
    finally:
        timer.cancel()
    assert not seen or seen[-1] < 1.0  # interrupted, not finished and then interrupted


def test_other_python_threads_run_during_a_call(hexa):
    batch = long_batch(hexa, 400)
    running, count = threading.Event(), [0]

    def other():
        running.wait()
        while running.is_set():
            count[0] += 1

    thread = threading.Thread(target=other)
    thread.start()
    running.set()
    before = count[0]
    mavrisk.margins(hexa, batch)  # holding the GIL, the other thread could not count meanwhile
    during = count[0] - before
    running.clear()
    thread.join()
    assert during > 1000


def test_the_gil_is_released(hexa):
    batch = long_batch(hexa, 400)  # 8800 cases
    spans = []

    def one():
        start = time.perf_counter()
        mavrisk.margins(hexa, batch)
        spans.append((start, time.perf_counter()))

    def two():
        threads = [threading.Thread(target=one) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()

    one()  # warm up
    spans.clear()
    # Holding the GIL, the second call would start only when the first ended: the two calls overlap
    # in time only when it is released (whatever else the machine runs).
    two()
    (a0, a1), (b0, b1) = spans
    overlap = min(a1, b1) - max(a0, b0)
    assert overlap > 0.5 * min(a1 - a0, b1 - b0), spans

