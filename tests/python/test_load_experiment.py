"""steadyhand.load_experiment: experiment sessions and a study as one table of runs, the rows of
`steadyhand study-report`'s runs.csv (the same C++ reads them), with the questionnaire answers."""

import random
import re
import shutil
import warnings

import numpy
import pytest

import steadyhand
from conftest import SOURCE, read_csv, run_cli


def short_protocol(path):
    """The paper's protocol, shortened so that a dry run takes a second: one practice run, 2 pathways x
    2 methods, 2 s and 3 s time-outs; its forms (consent, information, a NASA-TLX a test run) kept."""
    t = (SOURCE / "assets" / "protocols" / "paper.toml").read_text()
    t = re.sub(r"timeout_s = 60\.0", "timeout_s = 2.0", t)
    t = re.sub(r"timeout_s = 180\.0", "timeout_s = 3.0", t)
    t = re.sub(r"\nruns = 3\n", "\nruns = 1\n", t)
    t = re.sub(r'\npathways = \[[^\]]*\]', '\npathways = ["1", "2"]', t)
    t = re.sub(r'\nmethods = \[[^\]]*\]', '\nmethods = ["UC", "DFC6"]', t)
    path.write_text(t)
    return path


@pytest.fixture(scope="module")
def experiment(binary, tmp_path_factory):
    """Two participants' dry-run sessions of the short protocol, a small study, and study-report over both."""
    d = tmp_path_factory.mktemp("experiment")
    protocol = short_protocol(d / "paper.toml")
    for who, enrolment in (("P03", "3"), ("P04", "4")):
        r = run_cli(binary, "experiment", "--protocol", str(protocol), "--participant-id", who, "--enrolment",
                    enrolment, "--dry-run", "--out", str(d / "sessions"))
        assert r.returncode == 0, r.stdout + r.stderr
    r = run_cli(binary, "study", "--participants", "2", "--pathways", "1", "--methods", "UC,DFC6", "--jobs", "2",
                "--out", str(d / "study"))
    assert r.returncode == 0, r.stderr
    r = run_cli(binary, "study-report", str(d / "sessions" / "paper"), str(d / "study"), "--out", str(d / "report"))
    assert r.returncode == 0, r.stderr
    return d


def same_rows(table, csv, report_dir):
    """Every column of runs.csv equals the table's, row for row; the recording as the same file."""
    assert len(table["method"]) == len(csv["method"])
    for name, text in csv.items():
        ours = table[name]
        if name == "recording":
            assert [str((report_dir / t).resolve()) for t in text] == list(ours)
        elif name == "state_hash":
            assert [f"{int(h):016x}" for h in ours] == text
        elif ours.dtype.kind == "U":
            assert list(ours) == text, name
        elif ours.dtype.kind == "b":
            assert [("1" if v else "0") for v in ours] == text, name
        elif name == "study_seed":
            theirs = numpy.array([float(t) if t else numpy.nan for t in text])
            assert numpy.array_equal(ours, theirs, equal_nan=True)
        else:
            assert numpy.array_equal(ours, numpy.array([float(t) for t in text])), name


def test_sessions_and_a_study_give_the_rows_of_study_reports_runs_csv(experiment):
    table = steadyhand.load_experiment([experiment / "sessions" / "paper", experiment / "study"])
    csv = read_csv(experiment / "report" / "runs.csv")
    # runs.csv's columns in its order, then counted and the answers.
    assert list(table)[:len(csv)] == list(csv)
    same_rows(table, csv, experiment / "report")
    assert sorted(set(table["source"])) == ["dry-run", "study"]
    assert sorted(set(table["participant"])) == ["P03", "P04", "S1", "S2"]
    # The report's rule: valid or degraded test runs count, the practice runs do not.
    assert list(table["counted"]) == [b == "test" and s in ("valid", "degraded")
                                      for b, s in zip(table["block"], table["status"])]
    assert sum(table["block"] == "training") == 2 and sum(table["counted"]) == 2 * 4 + 4


def test_one_participants_folder_and_a_study_folder_alone(experiment):
    everything = steadyhand.load_experiment([experiment / "sessions" / "paper", experiment / "study"])
    p03 = steadyhand.load_experiment(experiment / "sessions" / "paper" / "P03")
    mine = everything["participant"] == "P03"
    assert list(p03["recording"]) == list(everything["recording"][mine])
    assert numpy.array_equal(p03["state_hash"], everything["state_hash"][mine])
    study = steadyhand.load_experiment(str(experiment / "study"))
    assert list(study["source"]) == ["study"] * 4
    # The study's own runs.csv holds the same runs (its recordings relative to its folder).
    same_rows(study, read_csv(experiment / "study" / "runs.csv"), experiment / "study")


def test_the_questionnaire_answers_are_columns_of_their_runs(experiment):
    table = steadyhand.load_experiment(experiment / "sessions" / "paper")
    answers = steadyhand.read_answers(str(experiment / "sessions" / "paper" / "P03" / "answers.jsonl"))
    tlx = [a for a in answers if a["form"] == "tlx"]
    assert len(tlx) == 4
    p03 = numpy.flatnonzero(table["participant"] == "P03")
    for a in tlx:
        block, index = a["after"].split("-")
        (row,) = [i for i in p03 if table["block"][i] == block and table["run"][i] == int(index)]
        for item, value in a["answers"].items():
            assert table[f"tlx.{item}"][row] == value
        # The raw TLX, the mean of the six subscales, as the report derives it.
        assert table["tlx.tlx_raw"][row] == pytest.approx(numpy.mean(list(a["answers"].values())))
    # Not asked after a practice run: NaN there; the information step on every row of its participant.
    training = p03[table["block"][p03] == "training"]
    assert numpy.isnan(table["tlx.mental"][training]).all()
    info = [a for a in answers if a["form"] == "information"][0]["answers"]
    assert set(table["information.age"][p03]) == {info["age"]}
    assert table["information.age"].dtype.kind == "U"


def test_as_a_data_frame(experiment):
    pandas = pytest.importorskip("pandas")
    df = steadyhand.load_experiment(experiment / "sessions" / "paper", as_frame=True)
    table = steadyhand.load_experiment(experiment / "sessions" / "paper")
    assert isinstance(df, pandas.DataFrame) and list(df.columns) == list(table) and len(df) == len(table["run"])
    assert df.groupby("participant")["counted"].sum().to_dict() == {"P03": 4, "P04": 4}


def test_a_file_that_gives_no_run_is_left_out_with_a_warning(experiment, tmp_path):
    session = tmp_path / "P03"
    shutil.copytree(experiment / "sessions" / "paper" / "P03", session)
    (session / "stray.shreplay").write_bytes(b"not a recording")
    with pytest.warns(steadyhand.LeftOutWarning, match="stray.shreplay"):
        table = steadyhand.load_experiment(session)
    assert len(table["run"]) == 5


def test_a_garbage_recording_is_left_out_with_the_loaders_one_line_error(experiment, tmp_path):
    folder = tmp_path / "garbage"
    folder.mkdir()
    junk = folder / "x.shreplay"
    junk.write_bytes(random.Random(7).randbytes(4096))
    with pytest.raises(steadyhand.RecordingError) as opened:
        steadyhand.Recording(str(junk))
    loader_says = str(opened.value)
    assert loader_says.startswith(str(junk) + ": ") and "\n" not in loader_says
    for path in (folder, junk):
        with pytest.warns(steadyhand.LeftOutWarning) as caught:
            table = steadyhand.load_experiment(path)
        assert [str(w.message) for w in caught] == [f"left out {loader_says}"]
        assert len(table["run"]) == 0


def test_a_manifest_that_is_not_json_is_named_with_its_line_and_column(experiment, tmp_path):
    session = tmp_path / "P03"
    shutil.copytree(experiment / "sessions" / "paper" / "P03", session)
    bad_line = '  "format": "steadyhand-session",,'
    (session / "manifest.json").write_text("{\n" + bad_line + "\n}\n")
    column = bad_line.index(",,") + 2  # the second comma, 1-based
    with pytest.warns(steadyhand.LeftOutWarning) as caught:
        table = steadyhand.load_experiment(session)
    said = [str(w.message) for w in caught]
    assert len(said) == 1, said
    assert said[0].startswith(f"left out {session / 'manifest.json'}: line 2: column {column}: not a valid manifest: "
                              "not valid JSON ("), said
    assert "json.exception" not in said[0] and "\n" not in said[0]
    # Its recordings report their own status.
    assert len(table["run"]) == 5


def test_bad_paths(experiment, tmp_path):
    with pytest.raises(FileNotFoundError, match="nowhere"):
        steadyhand.load_experiment(tmp_path / "nowhere")
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(ValueError, match="not a recording"):
        steadyhand.load_experiment(tmp_path / "notes.txt")
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "notes.txt").write_text("x")
    # Worded for the caller: the folder, and the files looked for (no command or its options).
    with pytest.raises(ValueError) as empty:
        steadyhand.load_experiment(tmp_path / "empty")
    said = str(empty.value)
    assert said.startswith(f"{tmp_path / 'empty'}: no recordings (files named *.shreplay or *.shreplay.partial) "
                           "in this folder or below"), said
    assert "study-report" not in said and "inputs given" not in said
    (tmp_path / "empty2").mkdir()
    with pytest.raises(ValueError, match=re.escape(f"{tmp_path / 'empty'} and {tmp_path / 'empty2'}: no recordings")):
        steadyhand.load_experiment([tmp_path / "empty", tmp_path / "empty2"])
    with pytest.raises(ValueError, match="at least one"):
        steadyhand.load_experiment([])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        steadyhand.load_experiment(experiment / "study", verify=True, jobs=2)
