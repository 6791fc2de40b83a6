"""The calibration and diagnostics scripts run their grids as sweep plans (scripts/sweep_points.py):
their rows are the ones `steadyhand study` gives each point alone, and a kept --work resumes."""

import json
import subprocess
import sys

from conftest import SOURCE

SCRIPTS = SOURCE / "scripts"
DESIGN = ["--participants", "2", "--pathways", "1", "--jobs", "2"]  # UC: 2 runs a point


def run_script(name, *args):
    return subprocess.run([sys.executable, str(SCRIPTS / name), *args], check=True, capture_output=True, text=True)


def test_calibration_rows_are_the_studies_of_each_point_and_a_kept_work_resumes(binary, tmp_path):
    args = ["--bin", binary, "--base", str(SOURCE / "assets/participants/default.toml"), *DESIGN,
            "--grid", "prediction_s=0.2,0.3", "--work", str(tmp_path / "work"), "--write", str(tmp_path / "best.toml")]
    first = run_script("calibrate-participant.py", *args)
    lines = first.stdout.splitlines()
    assert lines[-1].startswith("best: prediction_s = ")
    rows = {float(line.split()[0]): line.split()[1:3] for line in lines[1:-1]}
    assert sorted(rows) == [0.2, 0.3]
    # The chosen point's row against `steadyhand study` of the population the script wrote.
    chosen = float(lines[-1].split("=")[1].split()[0])
    subprocess.run([binary, "study", "--methods", "UC", "--population", str(tmp_path / "best.toml"), "--out",
                    str(tmp_path / "study"), "--participants", "2", "--pathways", "1", "--seed", "1"],
                   check=True, capture_output=True)
    uc = json.loads((tmp_path / "study" / "summary.json").read_text())["methods"]["UC"]
    assert rows[chosen] == [f"{uc['separation_mean_mm']:.3f}", f"{uc['contact_mean_percent']:.1f}"]
    # Again on the kept folder: nothing is run (each cell's ran.json, naming the process that ran
    # it, is untouched), the same table comes out.
    ran = {p: p.read_text() for p in (tmp_path / "work").glob("sweep-*/cells/*/ran.json")}
    assert len(ran) == 2
    again = run_script("calibrate-participant.py", *args)
    assert again.stdout == first.stdout
    assert {p: p.read_text() for p in (tmp_path / "work").glob("sweep-*/cells/*/ran.json")} == ran


def test_leave_one_row_out_prints_every_grid_point_and_every_held_in_row(binary, tmp_path):
    out = run_script("participant-diagnostics.py", "loo", "--bin", binary, "--base",
                     str(SOURCE / "assets/participants/default.toml"), "--participants", "1", "--pathways", "1",
                     "--grid", "prediction_s=0.2,0.3", "--work", str(tmp_path / "w")).stdout
    grid = [line for line in out.splitlines() if line.startswith("grid ")]
    assert [g.split(":")[0] for g in grid] == ["grid prediction_s = 0.2", "grid prediction_s = 0.3"]
    assert all(len(g.split(": ", 1)[1].split(" | ")) == 5 for g in grid)  # the five methods' rows
    table = [line for line in out.splitlines() if line.startswith("| DFC") or line.startswith("| FC6")]
    assert len(table) == 4 * 3  # each constrained row held in, the three others predicted


def test_remeasuring_a_study_gives_its_rows_then_a_margin_only_lowers_separation(binary, tmp_path):
    study = tmp_path / "study"
    subprocess.run([binary, "study", "--methods", "UC", "FC6", "--participants", "1", "--pathways", "2", "--out",
                    str(study), "--jobs", "2"], check=True, capture_output=True)
    out = run_script("remeasure-study.py", str(study), "--chords", "24,8", "--margins", "0,0.5").stdout
    rows = {tuple(line.split(" | ")[0:2]): line.split(" | ")[2:4] for line in out.splitlines() if line.startswith("| ")
            and line[2].isdigit()}
    cells = {k: [[float(x.split()[0]) for x in cell.split(" / ")] for cell in v] for k, v in rows.items()}
    summary = json.loads((study / "summary.json").read_text())["methods"]
    # The recorded ring, no margin: the study's own rows.
    for i, method in enumerate(["UC", "FC6"]):
        assert cells[("| 24", "0")][i][0] == round(summary[method]["separation_mean_mm"], 3)
        assert cells[("| 24", "0")][i][1] == round(summary[method]["contact_mean_percent"], 1)
        for n in ("| 24", "| 8"):
            # A margin counts more as contact and leaves less separation; never the other way.
            assert cells[(n, "0.5")][i][0] < cells[(n, "0")][i][0]
            assert cells[(n, "0.5")][i][1] > cells[(n, "0")][i][1]
    # Eight chords measure the same motion differently.
    assert cells[("| 8", "0")] != cells[("| 24", "0")]


def test_remeasuring_refuses_a_study_whose_rows_are_not_its_recordings(binary, tmp_path):
    study = tmp_path / "study"
    subprocess.run([binary, "study", "--methods", "UC", "--participants", "1", "--pathways", "1", "--out",
                    str(study)], check=True, capture_output=True)
    runs = (study / "runs.csv").read_text().splitlines()
    cols = runs[0].split(",")
    fields = runs[1].split(",")
    fields[cols.index("mean_separation_mm")] = "0.5"
    (study / "runs.csv").write_text("\n".join([runs[0], ",".join(fields)]) + "\n")
    # The recorded ring is checked whether or not --chords asks for it.
    for chords in ("24", "8"):
        bad = subprocess.run([sys.executable, str(SCRIPTS / "remeasure-study.py"), str(study), "--chords", chords],
                             capture_output=True, text=True)
        assert bad.returncode == 2
        assert len(bad.stderr.splitlines()) == 1
        assert "p1-w1-UC.shreplay" in bad.stderr and "line 2" in bad.stderr
    # A row that names another method than its recording's.
    fields = runs[1].split(",")
    fields[cols.index("method")] = "FC6"
    (study / "runs.csv").write_text("\n".join([runs[0], ",".join(fields)]) + "\n")
    other = subprocess.run([sys.executable, str(SCRIPTS / "remeasure-study.py"), str(study)], capture_output=True,
                           text=True)
    assert other.returncode == 2 and "a UC test run" in other.stderr and "says FC6" in other.stderr
    (study / "runs.csv").write_text("\n".join(runs) + "\n")
    twice = subprocess.run([sys.executable, str(SCRIPTS / "remeasure-study.py"), str(study), "--margins", "0,0"],
                           capture_output=True, text=True)
    assert twice.returncode == 2 and "twice" in twice.stderr
    # Each refusal is one line and exit 2: a missing folder, a list out of range, a short row, a
    # value that is no number, a margin as wide as the ring's clearance.
    (study / "runs.csv").write_text("\n".join(runs) + "\n")
    fields = runs[1].split(",")
    short = ",".join(fields[:-1])
    fields[cols.index("contact_percent")] = "abc"
    cases = [([str(tmp_path / "nothing")], None, "runs.csv"),
             ([str(study), "--chords", "2"], None, "--chords"),
             ([str(study)], "\n".join([runs[0], short]), "line 2"),
             ([str(study)], "\n".join([runs[0], ",".join(fields)]), "'abc' is not a number"),
             ([str(study), "--margins", "3"], "\n".join(runs), "clearance")]
    for argv, text, said in cases:
        if text is not None:
            (study / "runs.csv").write_text(text + "\n")
        r = subprocess.run([sys.executable, str(SCRIPTS / "remeasure-study.py"), *argv], capture_output=True,
                           text=True)
        assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and said in r.stderr, (argv, r.stderr)


def test_remeasuring_reads_only_the_runs_the_statistics_count(binary, tmp_path):
    study = tmp_path / "study"
    subprocess.run([binary, "study", "--methods", "UC", "--participants", "1", "--pathways", "2", "--out",
                    str(study)], check=True, capture_output=True)
    runs = (study / "runs.csv").read_text().splitlines()
    cols = runs[0].split(",")
    # A training run and an invalid one that lie about their rows: neither is re-measured.
    lies = []
    for block, status in (("training", "valid"), ("test", "invalid")):
        fields = runs[1].split(",")
        fields[cols.index("block")], fields[cols.index("status")] = block, status
        fields[cols.index("mean_separation_mm")] = "9.5"
        lies.append(",".join(fields))
    (study / "runs.csv").write_text("\n".join(runs + lies) + "\n")
    out = run_script("remeasure-study.py", str(study)).stdout
    assert out.startswith("2 runs of ")
