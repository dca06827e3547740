#!/usr/bin/env python3
"""Writes the issue-11 reproducers as regression files (tests/fuzz/regressions/*.json) from the
bundled quadcopter and octocopter. Run from the repository root: /usr/bin/python3 tests/fuzz/make_regressions.py
The expected outcome of each file is in tests/fuzz/regressions/expected.tsv (replayed by
test_hardening and by the fuzz replay in the normal test suite)."""
import copy
import json
import os

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "regressions")
root = os.path.dirname(os.path.dirname(here))
quad = json.load(open(os.path.join(root, "projects", "quad-pnpn.json")))
octo = json.load(open(os.path.join(root, "projects", "octo-ppnnppnn.json")))


def write(name, project=None, text=None):
    with open(os.path.join(out, name), "w", encoding="utf-8") as f:
        f.write(text if text is not None else json.dumps(project, indent=1, ensure_ascii=False) + "\n")


def edited(base, edit):
    p = copy.deepcopy(base)
    edit(p)
    return p


write("time-search-min-1e-60.json", edited(octo, lambda p: p["planner"].setdefault("time_search", {}).update(min=1e-60)))
write("rotor-at-1e200.json", edited(quad, lambda p: p["airframe"]["rotors"][0]["position"].__setitem__(0, 1e200)))
deep = json.dumps(quad, indent=1).replace('"mass": 1.32', '"mass": ' + "[" * 50000 + "]" * 50000)
write("deep-nesting.json", text=deep)
write("mass-1e400.json", text=json.dumps(quad, indent=1).replace('"mass": 1.32', '"mass": 1e400'))
write("rotor-not-object.json", edited(quad, lambda p: p["airframe"]["rotors"].__setitem__(1, 5)))
write("results-not-object.json", edited(quad, lambda p: p.__setitem__("results", 5)))
write("results-design-not-object.json", edited(quad, lambda p: p.__setitem__("results", {"design": "x"})))
write("modes-beyond-int.json", edited(octo, lambda p: p["planner"].__setitem__("modes", ["99999999999"])))
write("waypoints-2e9.json", edited(octo, lambda p: p["mission"]["generator"].__setitem__("waypoints", 2000000000)))
write("version-4294967297.json", edited(quad, lambda p: p.__setitem__("version", 4294967297)))
write("samples-4294967297.json", edited(octo, lambda p: p["planner"].__setitem__("samples", 4294967297)))
write("mass-1e300.json", edited(quad, lambda p: p["airframe"].__setitem__("mass", 1e300)))
write("omega-max-1e200.json", edited(quad, lambda p: p["airframe"]["rotors"][2].__setitem__("omega_max", 1e200)))
write("long-utf8-value.json", edited(quad, lambda p: p["airframe"]["rotors"][0].__setitem__("spin", "é" * 50000)))
write("long-utf8-key.json", edited(quad, lambda p: p["airframe"].__setitem__("ü" * 300, 1)))
write("simulation-duration-1e16.json", edited(quad, lambda p: p.__setitem__("simulation", {"duration": 1e16})))
write("one-rotor.json", edited(quad, lambda p: p["airframe"].__setitem__("rotors", p["airframe"]["rotors"][:1])))
