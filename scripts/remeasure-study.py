#!/usr/bin/python3
"""Re-measure a study's recorded motion with another ring: a diagnostic of issue 31 (it sets nothing).

The paper gives its ring and wire as diameters (14 mm inner, 8 mm) but not as Bullet shapes: a
ring of fewer flat chords, or a collision margin, would have measured people's separation smaller
than a true torus does. In every method the motion does not depend on the collision model (the
constraints aim at the centreline, the simulated person never reads the contact), so each
recording of STUDY is re-simulated as it was, checked against runs.csv, then re-measured:

  --chords N,...   the ring as N capsule chords (Bullet, the session's own query; ours 24)
  --margins M,...  a measurement offset M mm: a separation of at most M counts as contact, a
                   larger one is reduced by M (a collision margin on both shapes)

For each variant and method: mean separation (between-run SD) mm, contact (SD) %, and the
separation while clear (separation / the share out of contact); then UC's clear separation over
FC6's, people's 0.79 / 1.61 = 0.49 (Table II). Needs the steadyhand module (PYTHONPATH=build/release/python).

    PYTHONPATH=build/release/python scripts/remeasure-study.py /tmp/study --chords 24,12,8 --margins 0,0.3,0.6
"""
import argparse
import copy
import csv
import importlib.machinery
import math
import os
import statistics
import sys

import numpy

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
identify = importlib.machinery.SourceFileLoader("identify", os.path.join(HERE, "identify-participant.py")).load_module()


def fail(message):
    print(f"remeasure-study: {message}", file=sys.stderr)
    sys.exit(2)


def number_list(text, name, kind, lo):
    try:
        values = [kind(v) for v in text.split(",")]
    except ValueError:
        fail(f"--{name} {text!r}: not a comma-separated list of numbers")
    bad = [v for v in values if not (math.isfinite(v) and v >= lo)]
    if bad:
        fail(f"--{name} {text!r}: {bad[0]} is below {lo} or not finite")
    return values


def counted_runs(study):
    path = os.path.join(study, "runs.csv")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    need = {"block", "method", "status", "mean_separation_mm", "contact_percent", "recording"}
    if not rows or not need <= set(rows[0]):
        fail(f"{path}: not a study's runs.csv (needs the columns {', '.join(sorted(need))})")
    # The runs the report's statistics count (report.cpp, counts_in_statistics): test runs, valid or
    # degraded, timed-out ones included, so that the recorded ring gives summary.json's rows.
    return path, [(line, r) for line, r in enumerate(rows, start=2)
                  if r["block"] == "test" and r["status"] in ("valid", "degraded")]


def measure(columns, phase_running, inner_radius, margin):
    """Mean separation (mm) and contact (%) over the traversal, as the session counts them, with margin M."""
    running = columns["phase"] == phase_running
    sep = numpy.asarray(columns["separation_mm"])[running]
    contact = numpy.asarray(columns["contact"], dtype=bool)[running]
    d = numpy.sqrt(sum((numpy.asarray(columns[a])[running] - numpy.asarray(columns["t" + a])[running]) ** 2
                       for a in "xyz"))
    # Off the wire (the centreline outside the ring's hole) counts as contact, separation 0.
    touching = contact | (d >= inner_radius) | (sep <= margin)
    return float(numpy.where(touching, 0.0, sep - margin).mean()), 100.0 * float(touching.mean())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study", help="a `steadyhand study` or `study-report` --out folder (its runs.csv names the recordings)")
    ap.add_argument("--chords", default="24", help="chord counts of the ring, e.g. 24,12,8 (each in [3, 64])")
    ap.add_argument("--margins", default="0", help="measurement offsets, mm, e.g. 0,0.3,0.6")
    args = ap.parse_args()
    chords = number_list(args.chords, "chords", int, 3)
    if max(chords) > 64:
        fail(f"--chords {args.chords!r}: {max(chords)} is above 64")
    margins = number_list(args.margins, "margins", float, 0.0)
    try:
        import steadyhand
    except ImportError as e:
        fail(f"the steadyhand module is not importable ({e}); set PYTHONPATH=build/release/python")
    path, runs = counted_runs(args.study)
    if not runs:
        fail(f"{path}: no run the statistics count (a test run, valid or degraded)")
    phase_running = steadyhand.PHASES.index("running")
    # (chords, margin) -> method -> [(separation, contact)] per run
    table = {}
    for line, row in runs:
        rec_path = os.path.join(args.study, row["recording"])
        try:
            rec = steadyhand.Recording(rec_path)
        except (OSError, ValueError) as e:
            # The module's errors name the file already; an OSError's does not always.
            fail(str(e) if str(e).startswith(rec_path) else f"{rec_path}: {getattr(e, 'strerror', None) or e}")
        header, inputs = rec.header, rec.inputs
        inner = header["session"]["collision"]["ring_inner_radius"]
        for n in chords:
            h = copy.deepcopy(header)
            h["session"]["collision"]["chord_count"] = n
            session = steadyhand.Session(config=h)
            columns = session.run(inputs["pose"], inputs["buttons"])
            m = session.metrics
            if n == header["session"]["collision"]["chord_count"]:
                # The recorded ring must give the recorded row, bit for bit, or nothing here is a re-measure.
                if (repr(m["mean_separation_mm"]), repr(m["contact_percent"])) != (
                        repr(float(row["mean_separation_mm"])), repr(float(row["contact_percent"]))):
                    fail(f"{rec_path}: re-simulated {m['mean_separation_mm']!r} mm / {m['contact_percent']!r} % "
                         f"against runs.csv line {line}'s {row['mean_separation_mm']} / {row['contact_percent']}")
            for margin in margins:
                value = (m["mean_separation_mm"], m["contact_percent"]) if margin == 0 else \
                    measure(columns, phase_running, inner, margin)
                table.setdefault((n, margin), {}).setdefault(row["method"], []).append(value)
    methods = sorted({r["method"] for _, r in runs}, key=lambda k: ("UC", "DFC3T", "DFC3R", "FC6", "DFC6", k).index(k))
    print(f"{len(runs)} runs of {args.study}, re-measured; separation mm (SD) / contact % (SD) / clear mm\n")
    print("| chords | margin mm | " + " | ".join(methods) + " | UC clear / FC6 clear |")
    print("|---|---|" + "---|" * len(methods) + "---|")
    clear_paper = {k: v["separation"][0] / (1 - v["contact"][0] / 100) for k, v in identify.CALIBRATION.items()}
    for n in chords:
        for margin in margins:
            cells, clear = [], {}
            for method in methods:
                vals = table[(n, margin)][method]
                s = [v[0] for v in vals]
                c = [v[1] for v in vals]
                sd = (lambda x: statistics.stdev(x) if len(x) > 1 else float("nan"))
                out = 1 - statistics.mean(c) / 100
                clear[method] = statistics.mean(s) / out if out > 0 else float("nan")
                cells.append(f"{statistics.mean(s):.3f} ({sd(s):.3f}) / {statistics.mean(c):.1f} ({sd(c):.1f}) / "
                             f"{clear[method]:.2f}")
            ratio = f"{clear['UC'] / clear['FC6']:.2f}" if {"UC", "FC6"} <= set(clear) else ""
            print(f"| {n} | {margin:g} | " + " | ".join(cells) + f" | {ratio} |")
    print(f"\npeople (Table II): UC clear {clear_paper['UC']:.2f} mm, FC6 clear {clear_paper['FC6']:.2f} mm, "
          f"ratio {clear_paper['UC'] / clear_paper['FC6']:.2f}")


if __name__ == "__main__":
    main()
