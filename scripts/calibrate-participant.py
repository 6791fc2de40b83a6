#!/usr/bin/python3
"""Calibrates the simulated participants' `calibrated` parameters on the paper's UC row only.

It runs UC-only studies over a grid of the calibrated parameters (one sweep plan of them,
`steadyhand sweep`: scripts/sweep_points.py), reads each study's UC row (and nothing else: no
constrained run is made), and picks the grid point nearest the paper's UC means, each error measured in units of the paper's 95 %
interval of the mean (n = 42 runs). The chosen population is written as a population file.

    scripts/calibrate-participant.py --bin build/release/bin/steadyhand \\
        --base assets/participants/default.toml --write /tmp/calibrated.toml [--work DIR]

Grid: --grid KEY=V1,V2,... (repeatable; default prediction_s and progress_speed_mm_s). Each value
is the centre of the parameter's range, kept at the base file's width (a fixed value stays fixed).
With --target UC:SEP:CONTACT (repeatable, for the leave-one-row-out diagnostic only) other rows
can be added: they make the script run those methods too, and it says so.
"""
import argparse
import itertools
import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_points  # noqa: E402

# The paper's Table II (mean, stdev over 42 runs per method).
PAPER = {
    "UC": (0.14, 0.09, 82.2, 9.5),
    "DFC3T": (1.20, 0.50, 23.4, 22.4),
    "DFC3R": (0.17, 0.11, 82.1, 10.8),
    "FC6": (1.06, 0.56, 34.0, 23.9),
    "DFC6": (1.57, 0.50, 12.8, 13.3),
}
N_PAPER = 42


def half_width(sd):
    return 1.96 * sd / math.sqrt(N_PAPER)


# A population-file line with a range: key, lo, hi.
RANGE = re.compile(r"(\w+) = \{ lo = ([-0-9.e+]+), hi = ([-0-9.e+]+)")


def with_range(line, lo, hi):
    """A population-file line with its range set to [lo, hi]."""
    line = re.sub(r"lo = [-0-9.e+]+", f"lo = {lo:.9g}", line, count=1)
    return re.sub(r"hi = [-0-9.e+]+", f"hi = {hi:.9g}", line, count=1)


def with_centre(line, lo, hi, centre):
    """A population-file line with its range moved to `centre`, keeping its width."""
    w = (hi - lo) / 2.0
    # Rounded, so that a range starting at 0 does not start at -1e-17.
    return with_range(line, round(centre - w, 9), round(centre + w, 9))


def population_text(base_text, values):
    out = []
    for line in base_text.splitlines():
        m = RANGE.match(line)
        if m and m.group(1) in values:
            line = with_centre(line, float(m.group(2)), float(m.group(3)), values[m.group(1)])
        out.append(line)
    return "\n".join(out) + "\n"


def study_keys(args, methods):
    """The sweep plan's [study] table: the script's design, then --study KEY=VALUE (TOML values)."""
    keys = {"participants": args.participants, "pathways": args.pathways, "seed": args.seed, "methods": list(methods)}
    for kv in getattr(args, "study", []):
        k, v = kv.split("=", 1)
        keys[k] = plain_value(v)
    return keys


def plain_value(v):
    """A --study value: a number, true or false, or else a string."""
    for parse in (int, float):
        try:
            return parse(v)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(v, v)


def point_label(keys, point, index):
    """The point's cell label: its keys and values, or its index when that is over a label's 64
    characters or not plain (A-Z a-z 0-9 . _ + -)."""
    label = "_".join(f"{k}{v:g}" for k, v in zip(keys, point))
    return label if len(label) <= 64 and re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9._+-]*", label) else f"point{index:03d}"


def run_points(args, base, keys, points, methods, name):
    """One study per grid point, as one sweep plan (scripts/sweep_points.py); {point: rows}."""
    labelled = [(point_label(keys, p, i), population_text(base, dict(zip(keys, p)))) for i, p in enumerate(points)]
    with tempfile.TemporaryDirectory() as tmp:
        work = args.work or tmp
        rows = sweep_points.run_points(args.bin, work, name, labelled, study_keys(args, methods), args.jobs)
    return {p: rows[label] for p, (label, _) in zip(points, labelled)}


def error(rows, targets):
    e = 0.0
    for m in targets:
        sep, sep_sd, con, con_sd = PAPER[m]
        r = rows[m]
        e += ((r["separation_mean_mm"] - sep) / half_width(sep_sd)) ** 2
        e += ((r["contact_mean_percent"] - con) / half_width(con_sd)) ** 2
    return e


def parse_grid(grid):
    keys, values = [], []
    for g in grid:
        k, v = g.split("=", 1)
        keys.append(k)
        values.append([float(x) for x in v.split(",")])
    return keys, values


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--base", required=True, help="population file whose calibrated parameters are fitted")
    ap.add_argument("--write", help="write the best population here")
    ap.add_argument("--grid", action="append", default=[])
    ap.add_argument("--target", action="append", default=[], help="rows fitted (default UC only)")
    ap.add_argument("--participants", type=int, default=7)
    ap.add_argument("--pathways", type=int, default=6)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--study", action="append", default=[],
                    help="a sweep plan [study] key as KEY=TOML_VALUE, e.g. 'arm_stiffness=0.135'")
    ap.add_argument("--work", help="keep the sweep here (resumed when run again); default a temporary folder")
    args = ap.parse_args()
    targets = args.target or ["UC"]
    if targets != ["UC"]:
        print(f"calibrate: fitting {targets}: a diagnostic, not the kept model's calibration", file=sys.stderr)
    grid = args.grid or ["prediction_s=0.1,0.2,0.3,0.4", "progress_speed_mm_s=6,10,15,20"]
    keys, values = parse_grid(grid)
    with open(args.base) as f:
        base = f.read()
    points = list(itertools.product(*values))
    results = run_points(args, base, keys, points, targets, "calibrate")
    best = None
    print(" ".join(f"{k:>20}" for k in keys) + " " + " ".join(f"{m + ' sep':>10} {m + ' con':>10}" for m in targets) +
          "      error")
    for point in points:
        rows = results[point]
        e = error(rows, targets)
        print(" ".join(f"{v:20.4g}" for v in point) + " " +
              " ".join(f"{rows[m]['separation_mean_mm']:10.3f} {rows[m]['contact_mean_percent']:10.1f}"
                       for m in targets) + f" {e:10.2f}", flush=True)
        if best is None or e < best[0]:
            best = (e, point, population_text(base, dict(zip(keys, point))))
    print("best: " + ", ".join(f"{k} = {v:g}" for k, v in zip(keys, best[1])) + f" (error {best[0]:.2f})")
    if args.write:
        with open(args.write, "w") as f:
            f.write(best[2])


if __name__ == "__main__":
    main()
