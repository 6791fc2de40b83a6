#!/usr/bin/env python3
"""An experiment's analysis, notebook style: load the runs of experiment sessions or a study as one
table, print the paper's one-way ANOVA beside the within-subjects analysis and a mixed model, and
save a figure: each method's runs and each participant's mean, and the mixed model's method effects
with their 95 % intervals.

  PYTHONPATH=build/release/python /usr/bin/python3 examples/analyse_experiment.py sessions/paper \
      [study/] [--metric contact_percent] [--drop 0.1 --seed 1] [--figure analysis.png]

`--drop F` removes a fraction F of the counted runs at random (seeded) first, as aborted or invalid
runs would: the mixed model takes the unbalanced table as it is.
"""

import argparse
import os
import sys
from typing import List

import numpy

import steadyhand
from steadyhand import analysis

UNITS = {"mean_separation_mm": "mm", "contact_percent": "%", "mean_power_mW": "mW", "energy_absorbed_mJ": "mJ",
         "completion_s": "s"}


def main(argv: List[str]) -> int:
    ap = argparse.ArgumentParser(description="The analysis of steadyhand experiment sessions or a study")
    ap.add_argument("paths", nargs="+", help="session folders, a protocol's folder, a study's folder, recordings")
    ap.add_argument("--metric", default="mean_separation_mm", choices=sorted(UNITS), help="the metric analysed")
    ap.add_argument("--drop", type=float, default=0.0, help="remove this fraction of the counted runs at random")
    ap.add_argument("--seed", type=int, default=1, help="the seed of --drop")
    ap.add_argument("--pathway", default="fixed", choices=["fixed", "random", "none"],
                    help="the pathway in the mixed model")
    ap.add_argument("--figure", default="analysis.png", help="the figure's file (PNG, SVG, PDF)")
    a = ap.parse_args(argv)

    # One row a run: participant, block, pathway, method, status, the metrics, the answers.
    runs = steadyhand.load_experiment(a.paths)
    if a.drop > 0:
        runs = analysis.without_runs(runs, a.drop, seed=a.seed)
    result = analysis.analyse(runs, a.metric, pathway=None if a.pathway == "none" else a.pathway)
    print(analysis.format_analysis(result))

    # The runs of each method (dots) and each participant's mean (a line across the methods).
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ow, ws, mixed = result["one_way"], result["within_subjects"], result["mixed"]
    counted = analysis.counted(runs)
    unit = UNITS[a.metric]
    fig, (left, right, trace) = plt.subplots(1, 3, figsize=(15, 4.5))
    methods = ow["methods"]
    for j, m in enumerate(methods):
        values = runs[a.metric][counted & (runs["method"] == m)]
        left.scatter(numpy.full(len(values), j) + numpy.linspace(-0.15, 0.15, len(values)), values, s=8,
                     alpha=0.4, color="grey")
    for i, p in enumerate(ws["participants"]):
        left.plot(range(len(methods)), ws["means"][i], marker="o", lw=1, label=p)
    left.set_xticks(range(len(methods)), methods)
    left.set_ylabel(f"{a.metric}, {unit}")
    rm = ws["rm_anova"]
    left.set_title(f"runs and participant means (RM-ANOVA p = {rm['p']:.2g})" if rm else "runs and participant means")
    if len(ws["participants"]) <= 10:
        left.legend(fontsize=7, ncol=2)
    if mixed is not None:
        effects = mixed["effects"]
        y = numpy.arange(len(effects))
        est = numpy.array([e["estimate"] for e in effects])
        lo = numpy.array([e["lo"] for e in effects])
        hi = numpy.array([e["hi"] for e in effects])
        right.errorbar(est, y, xerr=[est - lo, hi - est], fmt="o", capsize=4)
        right.axvline(0.0, color="grey", lw=0.8)
        right.set_yticks(y, [e["method"] for e in effects])
        right.set_xlabel(f"difference from {mixed['reference']}, {unit} (95 % interval)")
        right.set_title(f"MixedLM: {mixed['n_runs']} runs, {mixed['n_participants']} participants")
    else:
        right.text(0.5, 0.5, "no mixed model:\n" + result["mixed_error"], ha="center", va="center", wrap=True)
        right.set_axis_off()
    # One run, re-simulated from its recording: the separation over its time.
    recorded = numpy.flatnonzero(counted & (runs["recording"] != ""))
    if len(recorded):
        i = int(recorded[0])
        r = steadyhand.Recording(runs["recording"][i]).replay()
        trace.plot(r["t_s"], r["separation_mm"], lw=0.8)
        trace.set_xlabel("time, s")
        trace.set_ylabel("separation, mm")
        trace.set_title(f"{runs['participant'][i]}, pathway {runs['pathway'][i]}, {runs['method'][i]}: "
                        f"mean {r['metrics']['mean_separation_mm']:.2f} mm")
    else:
        trace.set_axis_off()
    fig.tight_layout()
    fig.savefig(a.figure)
    print(f"\nfigure: {os.path.abspath(a.figure)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
