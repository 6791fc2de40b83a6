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


def uc_study(binary, tmp_path, pathways):
    """A UC study of one participant on `pathways` pathways: its folder, runs.csv's lines and columns."""
    study = tmp_path / "study"
    subprocess.run([binary, "study", "--methods", "UC", "--participants", "1", "--pathways", str(pathways), "--out",
                    str(study)], check=True, capture_output=True)
    runs = (study / "runs.csv").read_text().splitlines()
    return study, runs, runs[0].split(",")


def remeasure(*args):
    return subprocess.run([sys.executable, str(SCRIPTS / "remeasure-study.py"), *args], capture_output=True, text=True)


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
    study, runs, cols = uc_study(binary, tmp_path, 1)

    def row_with(key, value):
        fields = runs[1].split(",")
        fields[cols.index(key)] = value
        return "\n".join([runs[0], ",".join(fields)])

    lying = row_with("mean_separation_mm", "0.5")
    # Each refusal is one line and exit 2: (runs.csv's text or None for the study's own, the
    # arguments after the folder, what the line says).
    cases = [
        # The recorded ring is checked whether or not --chords asks for it.
        (lying, [], "p1-w1-UC.shreplay: re-simulated"),
        (lying, ["--chords", "8"], "runs.csv line 2"),
        (row_with("method", "FC6"), [], "is a UC test run, runs.csv line 2 says FC6"),
        ("\n".join([runs[0], runs[1].rsplit(",", 1)[0]]), [], "line 2: 20 fields"),
        (row_with("contact_percent", "abc"), [], "'abc' is not a number"),
        (None, ["--margins", "0,0"], "twice"),
        (None, ["--margins", "3"], "clearance"),
        (None, ["--chords", "2"], "--chords"),
    ]
    for text, argv, said in cases:
        (study / "runs.csv").write_text((text if text is not None else "\n".join(runs)) + "\n")
        r = remeasure(str(study), *argv)
        assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and said in r.stderr, (argv, r.stderr)
    missing = remeasure(str(tmp_path / "nothing"))
    assert missing.returncode == 2 and len(missing.stderr.splitlines()) == 1 and "runs.csv" in missing.stderr


def test_remeasuring_reads_only_the_runs_the_statistics_count(binary, tmp_path):
    study, runs, cols = uc_study(binary, tmp_path, 2)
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
