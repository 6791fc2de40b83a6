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
import os
import re
import statistics
import sys

import numpy

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
identify = importlib.machinery.SourceFileLoader("identify", os.path.join(HERE, "identify-participant.py")).load_module()


def fail(message):
    print(f"remeasure-study: {message}", file=sys.stderr)
    sys.exit(2)


# Plain decimals only: Python's int() and float() also take "1_0", "inf" and other spellings.
NUMBER = {int: re.compile(r"[0-9]+"), float: re.compile(r"[0-9]+(\.[0-9]*)?|\.[0-9]+")}


def number_list(text, name, kind, lo, hi):
    parts = text.split(",")
    if not all(NUMBER[kind].fullmatch(p.strip()) for p in parts):
        fail(f"--{name} {text!r}: not a comma-separated list of plain {'integers' if kind is int else 'numbers'}")
    values = [kind(p) + 0 for p in parts]
    bad = [v for v in values if not lo <= v <= hi]
    if bad:
        fail(f"--{name} {text!r}: {bad[0]} is outside [{lo}, {hi}]")
    if len(set(values)) != len(values):
        fail(f"--{name} {text!r}: a value is listed twice")
    return values


NEED = ("block", "method", "status", "mean_separation_mm", "contact_percent", "recording")


def counted_runs(study):
    """(line, row) of the runs the report's statistics count, each row checked for shape."""
    path = os.path.join(study, "runs.csv")
    out, seen = [], {}
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f)
            names = next(reader, None)
            if names is None or not set(NEED) <= set(names):
                fail(f"{path}: not a study's runs.csv (needs the columns {', '.join(sorted(NEED))})")
            for fields in reader:
                line = reader.line_num
                if not fields:
                    continue
                if len(fields) != len(names):
                    fail(f"{path}: line {line}: {len(fields)} fields, the header has {len(names)}")
                row = dict(zip(names, fields))
                # The runs report.cpp's counts_in_statistics counts: test runs, valid or degraded,
                # timed-out ones included, so that the recorded ring gives summary.json's rows.
                if row["block"] != "test" or row["status"] not in ("valid", "degraded"):
                    continue
                for key in ("mean_separation_mm", "contact_percent"):
                    try:
                        float(row[key])
                    except ValueError:
                        fail(f"{path}: line {line}: {key} {row[key]!r} is not a number")
                if row["recording"] in seen:
                    fail(f"{path}: line {line}: {row['recording']} is named again (line {seen[row['recording']]})")
                seen[row["recording"]] = line
                out.append((line, row))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except (UnicodeDecodeError, csv.Error) as e:
        fail(f"{path}: not a CSV file of text ({e})")
    return path, out


def traversal_mask(columns, phases):
    """The ticks the session's metrics count: from the start of the run to its end, both included."""
    return numpy.asarray(columns["phase"]) != phases.index("waiting")


def measure(columns, phases, inner_radius, margin):
    """Separation sum (mm), contact ticks and traversal ticks as the session counts them, with margin M."""
    run = traversal_mask(columns, phases)
    sep = numpy.asarray(columns["separation_mm"])[run]
    contact = numpy.asarray(columns["contact"], dtype=bool)[run]
    d = numpy.sqrt(sum((numpy.asarray(columns[a])[run] - numpy.asarray(columns["t" + a])[run]) ** 2 for a in "xyz"))
    # Off the wire (the centreline outside the ring's hole) counts as contact, separation 0.
    touching = contact | (d >= inner_radius) | (sep <= margin)
    return float(numpy.where(touching, 0.0, sep - margin).sum()), int(touching.sum()), int(run.sum())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("study", help="a `steadyhand study` or `study-report` --out folder (its runs.csv names the recordings)")
    ap.add_argument("--chords", default="24", help="chord counts of the ring, e.g. 24,12,8 (each in [3, 64])")
    ap.add_argument("--margins", default="0", help="measurement offsets, mm, e.g. 0,0.3,0.6 (each below the ring's clearance)")
    args = ap.parse_args()
    chords = number_list(args.chords, "chords", int, 3, 64)
    margins = number_list(args.margins, "margins", float, 0.0, 100.0)
    try:
        import steadyhand
    except ImportError as e:
        fail(f"the steadyhand module is not importable ({e}); set PYTHONPATH=build/release/python")
    path, runs = counted_runs(args.study)
    if not runs:
        fail(f"{path}: no run the statistics count (a test run, valid or degraded)")
    phases = steadyhand.PHASES
    # (chords, margin) -> method -> [(separation, contact)] per run
    table = {}
    for line, row in runs:
        rec_path = os.path.join(args.study, row["recording"])
        try:
            rec = steadyhand.Recording(rec_path)
            header, inputs = rec.header, rec.inputs
        except (OSError, ValueError) as e:
            # The module's errors name the file already; an OSError's does not always.
            fail(str(e) if str(e).startswith(rec_path) else f"{rec_path}: {getattr(e, 'strerror', None) or e}")
        recorded = header["session"]
        at = f"runs.csv line {line}"
        if recorded["method"] != row["method"] or header.get("run", {}).get("block", "test") != row["block"]:
            fail(f"{rec_path}: the recording is a {recorded['method']} {header.get('run', {}).get('block', 'test')} "
                 f"run, {at} says {row['method']} {row['block']}")
        collision = recorded["collision"]
        clearance = collision["ring_inner_radius"] - collision["wire_radius"]
        if max(margins) >= clearance:
            fail(f"--margins {args.margins!r}: {max(margins)} mm is not below the ring's clearance of "
                 f"{clearance:g} mm ({rec_path})")
        for n in [collision["chord_count"]] + [c for c in chords if c != collision["chord_count"]]:
            h = copy.deepcopy(header)
            h["session"]["collision"]["chord_count"] = n
            session = steadyhand.Session(config=h)
            columns = session.run(inputs["pose"], inputs["buttons"])
            m = session.metrics
            # The premise: the motion does not depend on the ring's shape, only its measure does.
            motion = tuple(m[k] for k in ("traversal_ticks", "path_length_mm", "mean_power_mW", "energy_absorbed_mJ"))
            if n == collision["chord_count"]:
                recorded_motion = motion
            elif motion != recorded_motion:
                fail(f"{rec_path}: with {n} chords the run moves differently (ticks, path mm, power mW, "
                     f"energy mJ {motion} against {recorded_motion}): the collision model acts on the motion")
            if n == collision["chord_count"]:
                # The recorded ring must give the recorded row, bit for bit, or nothing here is a re-measure.
                if (repr(m["mean_separation_mm"]), repr(m["contact_percent"])) != (
                        repr(float(row["mean_separation_mm"])), repr(float(row["contact_percent"]))):
                    fail(f"{rec_path}: re-simulated {m['mean_separation_mm']!r} mm / {m['contact_percent']!r} % "
                         f"against {at}'s {row['mean_separation_mm']} / {row['contact_percent']}")
            # The margin's measure, at M = 0, must count what the session counted.
            _, contact0, ticks0 = measure(columns, phases, collision["ring_inner_radius"], 0.0)
            if (contact0, ticks0) != (m["contact_ticks"], m["traversal_ticks"]):
                fail(f"{rec_path}: the re-measure counts {contact0} of {ticks0} ticks in contact, the session "
                     f"{m['contact_ticks']} of {m['traversal_ticks']}")
            if n not in chords:
                continue
            for margin in margins:
                if margin == 0:
                    value = (m["mean_separation_mm"], m["contact_percent"])
                else:
                    total, contact, ticks = measure(columns, phases, collision["ring_inner_radius"], margin)
                    value = (total / ticks, 100.0 * contact / ticks)
                table.setdefault((n, margin), {}).setdefault(row["method"], []).append(value)
    order = ("UC", "DFC3T", "DFC3R", "FC6", "DFC6")
    methods = sorted({r["method"] for _, r in runs}, key=lambda k: (order.index(k) if k in order else len(order), k))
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
