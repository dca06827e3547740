#!/usr/bin/env python3
"""Markdown table rows from `mavrisk campaign ... --contingency MODE --json` results.

Usage: scripts/contingency-table.py [--label TEXT] RESULT.json [RESULT.json ...]

One row per plan: detection and contingency mode (from the result's inputs), the outcome counts
survived (mission completed) / stopped (a stop branch's hold reached) / degraded / crashed, survival
(survived + stopped) with its Wilson 95 % interval, and how often each predictor agreed with
"survived": "readiness margin >= 0 at the fault time" and "a branch existed at the detection"
((TP + TN) / flights). A file without contingency reads as mode off (no stopped, no branch column).
A last row per file sums the plans.
"""
import json
import sys


def pct(x):
    return f"{100 * x:.1f} %"


def rows(path, label):
    with open(path) as f:
        result = json.load(f)
    inputs = result["inputs"]
    detection = inputs.get("detection", "?")
    mode = inputs.get("contingency", {}).get("mode", "off")
    out = []
    total = {"flights": 0, "survived": 0, "stopped": 0, "degraded": 0, "crashed": 0, "agree": 0, "bagree": 0}
    for plan in result["plans"]:
        n = plan["flights"]
        c = plan["confusion"]
        agree = c["true_positive"] + c["true_negative"]
        b = plan.get("branch_confusion")
        bagree = b["true_positive"] + b["true_negative"] if b else None
        stopped = plan.get("stopped", 0)
        s = plan["survival"]
        out.append(
            f"| {label} | {detection} | {mode} | {plan['planner']} | {plan['duration']:.2f} | "
            f"{plan['survived']} / {stopped} / {plan['degraded']} / {plan['crashed']} | "
            f"{pct(s['fraction'])} [{100 * s['low']:.1f}, {100 * s['high']:.1f}] | "
            f"{pct(agree / n) if n else '-'} | {pct(bagree / n) if b and n else '-'} |"
        )
        for k in ("flights", "survived", "degraded", "crashed"):
            total[k] += plan[k]
        total["stopped"] += stopped
        total["agree"] += agree
        total["bagree"] += bagree or 0
    if len(result["plans"]) > 1:
        n = total["flights"]
        out.append(
            f"| {label} | {detection} | {mode} | all {len(result['plans'])} plans | | "
            f"{total['survived']} / {total['stopped']} / {total['degraded']} / {total['crashed']} | "
            f"{pct((total['survived'] + total['stopped']) / n)} | {pct(total['agree'] / n)} | "
            f"{pct(total['bagree'] / n) if mode != 'off' else '-'} |"
        )
    return out


def main(argv):
    label = ""
    files = []
    i = 0
    while i < len(argv):
        if argv[i] == "--label":
            label = argv[i + 1]
            i += 2
        else:
            files.append(argv[i])
            i += 1
    if not files:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    print("| project, model | detection | contingency | planner | T [s] | survived / stopped / degraded / crashed "
          "| survival [95 %] | margin agreement | branch agreement |")
    print("|---|---|---|---|---|---|---|---|---|")
    for path in files:
        for row in rows(path, label):
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
