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


def counted_runs(study, analysis):
    """(line, row) of the runs the report's statistics count, each row checked for shape."""
    path = os.path.join(study, "runs.csv")
    rows = []
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            reader = csv.reader(f)
            names = next(reader, None)
            if names is None or not set(NEED) <= set(names):
                fail(f"{path}: not a study's runs.csv (needs the columns {', '.join(sorted(NEED))})")
            for fields in reader:
                if not fields:
                    continue
                if len(fields) != len(names):
                    fail(f"{path}: line {reader.line_num}: {len(fields)} fields, the header has {len(names)}")
                rows.append((reader.line_num, dict(zip(names, fields))))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    except (UnicodeDecodeError, csv.Error) as e:
        fail(f"{path}: not a CSV file of text ({e})")
    # The runs the report's statistics count (timed-out ones included), so that the recorded ring
    # gives summary.json's rows: the module's own rule.
    mask = analysis.counted({k: numpy.array([r[k] for _, r in rows], dtype=str) for k in ("block", "status")})
    out, seen = [], {}
    for (line, row), counts in zip(rows, mask):
        if not counts:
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
    return path, out


def traversal_mask(columns, phases):
    """The ticks the session's metrics count: from the start of the run to its end, both included."""
    return numpy.asarray(columns["phase"]) != phases.index("waiting")


def traversal(columns, phases, inner_radius):
    """The separation (mm) and whether the session counted contact, per tick of the traversal."""
    run = traversal_mask(columns, phases)
    sep = numpy.asarray(columns["separation_mm"])[run]
    contact = numpy.asarray(columns["contact"], dtype=bool)[run]
    d = numpy.sqrt(sum((numpy.asarray(columns[a])[run] - numpy.asarray(columns["t" + a])[run]) ** 2 for a in "xyz"))
    # Off the wire (the centreline outside the ring's hole) counts as contact, separation 0.
    return sep, contact | (d >= inner_radius)


def with_margin(sep, touching, margin):
    """Separation sum (mm) and contact ticks with margin M: a separation up to M is contact, a larger one loses M."""
    touching = touching | (sep <= margin)
    return float(numpy.where(touching, 0.0, sep - margin).sum()), int(touching.sum())


def sd(x):
    return statistics.stdev(x) if len(x) > 1 else float("nan")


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
    import steadyhand.analysis
    path, runs = counted_runs(args.study, steadyhand.analysis)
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
        block = header.get("run", {}).get("block", "test")
        at = f"runs.csv line {line}"
        if recorded["method"] != row["method"] or block != row["block"]:
            fail(f"{rec_path}: the recording is a {recorded['method']} {block} run, {at} says {row['method']} "
                 f"{row['block']}")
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
                # The recorded ring must give the recorded row, bit for bit, or nothing here is a re-measure.
                if (repr(m["mean_separation_mm"]), repr(m["contact_percent"])) != (
                        repr(float(row["mean_separation_mm"])), repr(float(row["contact_percent"]))):
                    fail(f"{rec_path}: re-simulated {m['mean_separation_mm']!r} mm / {m['contact_percent']!r} % "
                         f"against {at}'s {row['mean_separation_mm']} / {row['contact_percent']}")
            elif motion != recorded_motion:
                fail(f"{rec_path}: with {n} chords the run moves differently (ticks, path mm, power mW, "
                     f"energy mJ {motion} against {recorded_motion}): the collision model acts on the motion")
            sep, touching = traversal(columns, phases, collision["ring_inner_radius"])
            # The margin's measure, at M = 0, must count what the session counted.
            contact0 = with_margin(sep, touching, 0.0)[1]
            if (contact0, len(sep)) != (m["contact_ticks"], m["traversal_ticks"]):
                fail(f"{rec_path}: the re-measure counts {contact0} of {len(sep)} ticks in contact, the session "
                     f"{m['contact_ticks']} of {m['traversal_ticks']}")
            if n not in chords:
                continue
            for margin in margins:
                if margin == 0:
                    value = (m["mean_separation_mm"], m["contact_percent"])
                else:
                    total, contact = with_margin(sep, touching, margin)
                    value = (total / len(sep), 100.0 * contact / len(sep))
                table.setdefault((n, margin), {}).setdefault(row["method"], []).append(value)
    order = steadyhand.analysis.METHOD_ORDER
    present = {r["method"] for _, r in runs}
    methods = [k for k in order if k in present] + sorted(present - set(order))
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
