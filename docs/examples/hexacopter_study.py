#!/usr/bin/env python3
"""The hexacopter study: the hover margin of every single and double rotor fault of a hexacopter,
for every spin pattern and arm cant angles from 0 to 30 degrees (docs/python.md).

The layouts come from the engine's layout search (one spin string per symmetry class, the rotor
axes canted in the arm's vertical plane, away from the centre), on the rotors, mass and inertia of
projects/hexa-pnpnpn.json; the margins of the 22 cases of each layout (healthy, 6 single, 15
double faults) come from one `mavrisk.margins` call.

    PYTHONPATH=build/release/python /usr/bin/python3 docs/examples/hexacopter_study.py

writes docs/figures/hexacopter-study.png (and, with --data FILE, the numbers as JSON).
"""

import argparse
import itertools
import json
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mavrisk  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def fault_cases(rotors):
    """The healthy case, every single and every double fault: names and capacity vectors."""
    names, masks = [], []
    for order in range(3):
        for failed in itertools.combinations(range(rotors), order):
            names.append("M" + "".join(str(i + 1) for i in failed) if failed else "healthy")
            masks.append([0.0 if i in failed else 1.0 for i in range(rotors)])
    return names, np.array(masks)


def study(base, cants, wrench):
    """{spins: {cant: margins of the cases}} and the case names."""
    found = mavrisk.search(6, spins="all", cants=list(cants), base=base, max_order=2, wrench=wrench)
    names, masks = fault_cases(6)
    table = {}
    for candidate in found["ranked"]:
        margins = mavrisk.margins(candidate["airframe"], masks, wrench=wrench)
        table.setdefault(candidate["spins"], {})[candidate["cant"]] = margins
    return table, names, found


def plot(table, names, cants, output, title):
    single = [i for i, n in enumerate(names) if len(n) == 2]
    double = [i for i, n in enumerate(names) if len(n) == 3]
    patterns = sorted(table, key=lambda s: -max(min(table[s][c][single]) for c in table[s]))
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.2), gridspec_kw={"width_ratios": [1, 1, 1.5]})
    colours = plt.cm.tab10(np.linspace(0, 1, 10))
    for k, spins in enumerate(patterns):
        c = sorted(table[spins])
        worst = [table[spins][x][single].min() for x in c]
        tolerated = [int((table[spins][x][double] > 0).sum()) for x in c]
        axes[0].plot(c, worst, "o-", color=colours[k % 10], label=spins, ms=3)
        axes[1].plot(c, tolerated, "o-", color=colours[k % 10], label=spins, ms=3)
    axes[0].axhline(0, color="black", lw=0.8)
    axes[0].set(xlabel="arm cant [deg]", ylabel="worst single-fault margin [N, N m]",
                title="Single faults: > 0 means every one stays controllable")
    axes[0].set_ylim(bottom=max(axes[0].get_ylim()[0], -1.0))
    axes[1].set(xlabel="arm cant [deg]", ylabel="double faults with margin > 0 (of 15)",
                title="Double faults that stay controllable")
    axes[0].legend(title="spins", fontsize=8)
    # The margins of every case at the largest cant, one row per pattern.
    last = max(cants)
    grid = np.array([table[s][last] for s in patterns if last in table[s]])
    limit = grid.max() if grid.max() > 0 else np.abs(grid).max()  # blue up to the best, red saturates
    image = axes[2].imshow(grid, cmap="RdBu", vmin=-limit, vmax=limit, aspect="auto")
    axes[2].set_xticks(range(len(names)), names, rotation=90, fontsize=7)
    axes[2].set_yticks(range(grid.shape[0]), [s for s in patterns if last in table[s]], fontsize=8)
    axes[2].set_title(f"Margin of every case at {last:g} deg cant (blue: controllable)")
    fig.colorbar(image, ax=axes[2], label="hover margin [N, N m]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(output, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--project", default=ROOT / "projects" / "hexa-pnpnpn.json", type=pathlib.Path,
                        help="the airframe whose rotors, mass and inertia the layouts take")
    parser.add_argument("--step", default=2.5, type=float, help="cant step [deg] (default 2.5)")
    parser.add_argument("--wrench", default="4d", choices=["4d", "6d"], help="the wrench model (default 4d)")
    parser.add_argument("--output", default=ROOT / "docs" / "figures" / "hexacopter-study.png", type=pathlib.Path)
    parser.add_argument("--data", type=pathlib.Path, help="also write the margins as JSON")
    args = parser.parse_args()

    base = mavrisk.Project.load(args.project)
    cants = np.round(np.arange(0, 30 + 1e-9, args.step), 6)
    table, names, found = study(base, cants, args.wrench)
    plot(table, names, cants, args.output,
         f"Hexacopter layouts on the rotors of {base.name}: hover margins of single and double faults "
         f"({args.wrench})")
    print(f"{len(table)} spin patterns x {len(cants)} cant angles, {len(names)} cases each -> {args.output}")
    for spins in sorted(table):
        best = max(table[spins], key=lambda c: table[spins][c][1:7].min())
        print(f"  {spins}: worst single-fault margin {table[spins][best][1:7].min():+.4f} at {best:g} deg")
    if args.data:
        args.data.write_text(json.dumps({
            "cases": names,
            "margins": {s: {f"{c:g}": list(m) for c, m in table[s].items()} for s in table},
            "search": [{k: v for k, v in c.items() if k != "airframe"} for c in found["ranked"]],
        }, indent=1))


if __name__ == "__main__":
    main()
