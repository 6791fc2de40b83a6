"""examples/analyse_recording.py runs on a golden recording and prints the section IV metrics."""

import os
import subprocess
import sys

from conftest import GOLDEN, SOURCE


def test_the_example_prints_the_metrics(tmp_path):
    args = [sys.executable, str(SOURCE / "examples" / "analyse_recording.py"), str(GOLDEN[-1])]
    args += ["--plot", str(tmp_path / "plot.png")]
    r = subprocess.run(args, capture_output=True, text=True, env=dict(os.environ, MPLCONFIGDIR=str(tmp_path)))
    assert r.returncode == 0, r.stderr
    assert "mean separation" in r.stdout and "energy absorbed" in r.stdout and "mismatches 0" in r.stdout


def test_the_experiment_example_prints_the_analysis_and_saves_a_figure(binary, tmp_path):
    study = tmp_path / "study"
    r = subprocess.run([binary, "study", "--participants", "3", "--pathways", "1", "--methods", "UC,FC6,DFC6",
                        "--jobs", "2", "--out", str(study)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    figure = tmp_path / "analysis.png"
    args = [sys.executable, str(SOURCE / "examples" / "analyse_experiment.py"), str(study), "--figure", str(figure),
            "--metric", "contact_percent", "--drop", "0.2", "--seed", "4"]
    r = subprocess.run(args, capture_output=True, text=True, env=dict(os.environ, MPLCONFIGDIR=str(tmp_path)))
    assert r.returncode == 0, r.stderr
    assert "contact_percent: 7 of 7 runs counted" in r.stdout
    for section in ("One-way ANOVA", "Repeated-measures ANOVA", "Mixed model (statsmodels MixedLM)"):
        assert section in r.stdout
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and figure.stat().st_size > 10_000
