#!/usr/bin/python3
"""Diagnostics of the simulated participant's model; they never set a parameter of the kept model.

Each mode runs its studies as one sweep plan (`steadyhand sweep`, scripts/sweep_points.py; --work
DIR keeps it, and a second run resumes it).

  loo          Leave-one-row-out: runs the full five-method study at each point of a grid of the
               calibrated parameters, then, for each constrained row R, picks the point that best
               fits UC + R and reports how far the other three constrained rows are from the
               paper there (effect = method − UC; ratio ours / paper's).
  sensitivity  Each literature parameter at both ends of its cited range (every participant at
               that end), with everything else as in the base population; the rows it gives.

    scripts/participant-diagnostics.py loo --bin BIN --base assets/participants/default.toml \\
        --grid prediction_s=0.1,0.2 --grid attention_suppression=0.15,0.35
    scripts/participant-diagnostics.py sensitivity --bin BIN --base assets/participants/default.toml \\
        --participants 4 --pathways 3
"""
import argparse
import importlib.util
import itertools
import os
import sys
import tempfile

_spec = importlib.util.spec_from_file_location(
    "calibrate", os.path.join(os.path.dirname(os.path.abspath(__file__)), "calibrate-participant.py"))
cal = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cal)

METHODS = ["UC", "DFC3T", "DFC3R", "FC6", "DFC6"]
CONSTRAINED = METHODS[1:]


def cells(rows):
    return " | ".join(f"{rows[m]['separation_mean_mm']:.2f} / {rows[m]['contact_mean_percent']:.1f}" for m in METHODS)


def effect_ratios(rows, m):
    uc_s, _, uc_c, _ = cal.PAPER["UC"]
    s, _, c, _ = cal.PAPER[m]
    rs = (rows[m]["separation_mean_mm"] - rows["UC"]["separation_mean_mm"]) / (s - uc_s)
    rc = (rows[m]["contact_mean_percent"] - rows["UC"]["contact_mean_percent"]) / (c - uc_c)
    return rs, rc


def loo(args, base):
    keys, values = cal.parse_grid(args.grid)
    grid = list(itertools.product(*values))
    results = cal.run_points(args, base, keys, grid, METHODS, "diagnostics-loo")
    points = []
    for point in grid:
        rows = results[point]
        points.append((point, rows))
        print("grid " + ", ".join(f"{k} = {v:g}" for k, v in zip(keys, point)) + ": " + cells(rows), flush=True)
    print("\n| held-in row | chosen point | predicted row | separation effect ratio | contact effect ratio |")
    print("|---|---|---|---|---|")
    for held in CONSTRAINED:
        point, rows = min(points, key=lambda pr: cal.error(pr[1], ["UC", held]))
        label = ", ".join(f"{k} = {v:g}" for k, v in zip(keys, point))
        for m in CONSTRAINED:
            if m == held:
                continue
            rs, rc = effect_ratios(rows, m)
            print(f"| {held} | {label} | {m} | {rs:.2f} | {rc:.2f} |")


def literature_ranges(base):
    out = []
    for line in base.splitlines():
        m = cal.RANGE.match(line)
        if m and 'source = "literature"' in line and float(m.group(2)) != float(m.group(3)):
            out.append((m.group(1), float(m.group(2)), float(m.group(3))))
    return out


def fixed_at(base, key, value):
    lines = [cal.with_range(line, value, value) if line.startswith(key + " = {") else line for line in base.splitlines()]
    return "\n".join(lines) + "\n"


def sensitivity(args, base):
    print(f"{args.participants} participants x {args.pathways} pathways, seed {args.seed}; "
          "separation mm / contact % per method\n")
    print("| parameter | at | " + " | ".join(METHODS) + " |")
    print("|---|---|" + "---|" * len(METHODS))
    # The base population, then each literature parameter at both ends: one sweep plan.
    points = [("base", None, None, base)]
    for key, lo, hi in literature_ranges(base):
        for end, v in (("lo", lo), ("hi", hi)):
            points.append((f"{key}-{end}", key, v, fixed_at(base, key, v)))
    with tempfile.TemporaryDirectory() as tmp:
        rows = cal.sweep_points.run_points(args.bin, args.work or tmp, "diagnostics-sensitivity",
                                           [(label, text) for label, _, _, text in points],
                                           cal.study_keys(args, METHODS), args.jobs)
    for label, key, v, _ in points:
        if key is None:
            print(f"| (base population) | | {cells(rows[label])} |")
        else:
            print(f"| {key} | {v:g} | {cells(rows[label])} |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("mode", choices=["loo", "sensitivity"])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--base", required=True)
    ap.add_argument("--grid", action="append", default=[])
    ap.add_argument("--participants", type=int, default=7)
    ap.add_argument("--pathways", type=int, default=6)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--study", action="append", default=[],
                    help="a sweep plan [study] key as KEY=TOML_VALUE, e.g. 'arm_stiffness=0.135'")
    ap.add_argument("--work", help="keep the sweep here (resumed when run again); default a temporary folder")
    args = ap.parse_args()
    with open(args.base) as f:
        base = f.read()
    if args.mode == "loo":
        if not args.grid:
            sys.exit("participant-diagnostics: loo needs --grid KEY=V1,V2,...")
        loo(args, base)
    else:
        sensitivity(args, base)


if __name__ == "__main__":
    main()
