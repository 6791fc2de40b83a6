"""Runs studies of several populations as one sweep plan (assets/sweeps' format, docs/sweeps.md)
for the calibration and diagnostics scripts: each population is written to a file, a compound axis
`point` names them, and `steadyhand sweep` runs the plan in a folder named by its text, resumed if
it is there (a script cut off goes on where it stopped). Each point's rows are its cell's
summary.json, the numbers `steadyhand study` would have given for it alone.
"""
from __future__ import annotations

import csv
import hashlib
import json
import os
import subprocess


def toml_value(v):
    """A Python value as TOML: str, bool, int, float, or a list of them."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return repr(v)


def run_points(binary, work, name, points, study, jobs=2):
    """Runs one study per (label, population text) of `points` with the plan's [study] keys
    `study` (a dict: participants, pathways, seed, methods, arm_stiffness, ...). Work goes in
    `work` (kept: the sweep resumes from it). Returns {label: summary.json's "methods"}."""
    labels = [label for label, _ in points]
    if len(set(labels)) != len(labels):
        raise ValueError(f"{name}: two points share a label")
    # The inputs' tag covers the study and every population's text, so that another base or grid
    # never writes over the files of a sweep kept in the same folder.
    inputs = hashlib.sha1(json.dumps([name, {k: str(v) for k, v in study.items()}, points]).encode()).hexdigest()[:12]
    axis = []
    for label, text in points:
        pop = os.path.abspath(os.path.join(work, f"points-{inputs}", label, "population.toml"))
        os.makedirs(os.path.dirname(pop), exist_ok=True)
        with open(pop, "w") as f:
            f.write(text)
        axis.append(f"  {{ label = {toml_value(label)}, population = {toml_value(pop)} }},")
    plan = "\n".join([f"# Written by scripts/sweep_points.py for {name}.", "[sweep]", f"name = {toml_value(name)}",
                      "[study]", *[f"{k} = {toml_value(v)}" for k, v in study.items()],
                      "[axes]", "point = [", *axis, "]", "[[grid]]", 'name = "points"', ""])
    tag = hashlib.sha1(plan.encode()).hexdigest()[:12]
    plan_path = os.path.join(work, f"plan-{tag}.toml")
    with open(plan_path, "w") as f:
        f.write(plan)
    sweep_dir = os.path.join(work, f"sweep-{tag}")
    subprocess.run([binary, "sweep", plan_path, "--out", sweep_dir, "--resume", "-j", str(jobs)], check=True,
                   stdout=subprocess.DEVNULL)
    cells = {}
    with open(os.path.join(sweep_dir, "report", "sweep.csv")) as f:
        for r in csv.DictReader(f):
            cells[r["axis_point"]] = r["cell"]
    out = {}
    for label in labels:
        with open(os.path.join(sweep_dir, "cells", cells[label], "summary.json")) as f:
            out[label] = json.load(f)["methods"]
    return out
