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
