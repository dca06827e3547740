#!/usr/bin/env python3
"""Markdown table rows from `mavrisk campaign ... --json` results.

Usage: scripts/campaign-table.py [--label TEXT] [--contingency] RESULT.json [RESULT.json ...]

One row per plan: its allocation and detection (from the result's inputs), the outcome counts,
survival with its Wilson 95 % interval, the crashes, and how often "readiness margin >= 0 at the
fault time" agreed with "survived" ((TP + TN) / flights). A last row per file sums the plans.

--contingency: the columns of campaigns flown with `--contingency MODE`: detection and contingency
mode, survived (mission completed) / stopped (a stop branch's hold reached) / degraded / crashed,
survival (survived + stopped), and the agreement with "survived" of "readiness margin >= 0" and of
"a branch existed at the detection". A file flown without contingency reads as mode off.
"""
import json
import sys


def pct(x):
    return f"{100 * x:.1f} %"


def rows(path, label):
    with open(path) as f:
        result = json.load(f)
    inputs = result["inputs"]
    allocation = inputs.get("allocation", inputs.get("simulation", {}).get("allocation", "?"))
    detection = inputs.get("detection", "ideal" if inputs.get("ideal_detection") else "?")
    out = []
    total = {"flights": 0, "survived": 0, "degraded": 0, "crashed": 0, "agree": 0}
    for plan in result["plans"]:
        c = plan["confusion"]
        n = plan["flights"]
        agree = c["true_positive"] + c["true_negative"]
        crashes = [f for f in result["flights"] if f["planner"] == plan["planner"] and f["outcome"] == "crashed"]
        when = ""
        if crashes:
            times = sorted(f["time"] for f in crashes)
            when = f" (faults at {times[0]:.1f}-{times[-1]:.1f} s)"
        s = plan["survival"]
        out.append(
            f"| {label} | {allocation} | {detection} | {plan['planner']} | {plan['duration']:.2f} | "
            f"{plan['survived']} / {plan['degraded']} / {plan['crashed']}{when} | "
            f"{pct(s['fraction'])} [{100 * s['low']:.1f}, {100 * s['high']:.1f}] | "
            f"{c['true_positive']}/{c['false_positive']}/{c['false_negative']}/{c['true_negative']} | "
            f"{pct(agree / n) if n else '-'} |"
        )
        for k in ("flights", "survived", "degraded", "crashed"):
            total[k] += plan[k]
        total["agree"] += agree
    if len(result["plans"]) > 1:
        n = total["flights"]
        out.append(
            f"| {label} | {allocation} | {detection} | all {len(result['plans'])} plans | | "
            f"{total['survived']} / {total['degraded']} / {total['crashed']} | "
            f"{pct(total['survived'] / n)} | | {pct(total['agree'] / n)} |"
        )
    return out


def contingency_rows(path, label):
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
    contingency = False
    i = 0
    while i < len(argv):
        if argv[i] == "--label":
            label = argv[i + 1]
            i += 2
        elif argv[i] == "--contingency":
            contingency = True
            i += 1
        else:
            files.append(argv[i])
            i += 1
    if not files:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    if contingency:
        print("| project, model | detection | contingency | planner | T [s] | survived / stopped / degraded / "
              "crashed | survival [95 %] | margin agreement | branch agreement |")
    else:
        print("| project, model | allocation | detection | planner | T [s] | survived / degraded / crashed "
              "| survival [95 %] | margin>=0 vs survived TP/FP/FN/TN | agreement |")
    print("|---|---|---|---|---|---|---|---|---|")
    for path in files:
        for row in (contingency_rows if contingency else rows)(path, label):
            print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
