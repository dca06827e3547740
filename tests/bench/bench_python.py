#!/usr/bin/env python3
"""The mavrisk module's overhead against the same engine calls in C++ (docs/benchmarks.md).

- margins: mavrisk.margins(hexacopter, all 64 capacity masks) against bench_python's MarginsHexa64
  (the fault table of the same 64 cases). Target: < 5 % more.
- simulate: mavrisk.simulate(octocopter, faults=["3@5"], duration=20) (the time series returned as
  arrays, the summary as a dict) against bench_python's Simulate20s (the flight alone). Target:
  < 2 ms more.

    PYTHONPATH=build/release/python /usr/bin/python3 tests/bench/bench_python.py build/release/tests/bench/bench_python

Wall and CPU time; each figure is the best of 30 repetitions (the least disturbed by other work on the machine), a
repetition the mean over 50 ms of calls (margins) or one call (simulate), the same in both
languages; the C++ and Python runs alternate so that both see the same load.
"""

import json
import pathlib
import subprocess
import sys
import time

import numpy as np

import mavrisk

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cpp_times(executable, name, repetitions, min_time):
    """Seconds per call of each repetition (the mean over the calls that fit in min_time)."""
    done = subprocess.run([executable, f"--benchmark_filter=^{name}$", f"--benchmark_repetitions={repetitions}",
                           f"--benchmark_min_time={min_time}", "--benchmark_format=json"],
                          capture_output=True, text=True, check=True)
    runs = [b for b in json.loads(done.stdout)["benchmarks"] if b.get("run_type") == "iteration"]
    scale = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}
    return [(b["real_time"] * scale[b["time_unit"]], b["cpu_time"] * scale[b["time_unit"]]) for b in runs]


def python_times(call, repetitions, min_time):
    """The same for a Python call: per repetition, the mean over the calls that fit in min_time."""
    call()
    times = []
    for _ in range(repetitions):
        n, start, cpu = 0, time.perf_counter(), time.process_time()
        while n == 0 or time.perf_counter() - start < min_time:
            call()
            n += 1
        times.append(((time.perf_counter() - start) / n, (time.process_time() - cpu) / n))
    return times


def main():
    executable = sys.argv[1] if len(sys.argv) > 1 else ROOT / "build/release/tests/bench/bench_python"
    rounds = 6
    hexa = mavrisk.Project.load(ROOT / "projects/hexa-pnpnpn.json").airframe
    masks = np.array([[0.0 if mask & (1 << r) else 1.0 for r in range(6)] for mask in range(64)])
    octo = mavrisk.Project.load(ROOT / "projects/octo-ppnnppnn.json")
    flight = mavrisk.simulate(octo, faults=["3@5"], duration=20.0)
    samples = flight["t"].shape[0]

    def margins():
        mavrisk.margins(hexa, masks)

    def simulate():
        mavrisk.simulate(octo, faults=["3@5"], duration=20.0)

    results = {"margins": ([], []), "simulate": ([], [])}
    for _ in range(rounds):
        results["margins"][0].extend(cpp_times(executable, "MarginsHexa64", 5, 0.05))
        results["margins"][1].extend(python_times(margins, 5, 0.05))
        results["simulate"][0].extend(cpp_times(executable, "Simulate20s", 3, 0.01))
        results["simulate"][1].extend(python_times(simulate, 3, 0.01))

    for name, what, unit, target in (("margins", "margins, hexacopter, 64 masks", "ms", "< 5 %"),
                                      ("simulate", f"simulate, octocopter, 20 s ({samples} samples)", "ms",
                                       "< 2 ms")):
        cpp, py = results[name]
        for kind, k in (("wall", 0), ("CPU", 1)):
            c, p = min(t[k] for t in cpp), min(t[k] for t in py)
            print(f"{what}, {kind} time: C++ {c * 1e3:.3f} ms, Python {p * 1e3:.3f} ms, "
                  f"overhead {1e3 * (p - c):+.3f} ms = {100 * (p - c) / c:+.1f} % (target {target})")


if __name__ == "__main__":
    main()
