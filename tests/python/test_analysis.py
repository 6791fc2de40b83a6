"""steadyhand.analysis: the report's one-way and within-subjects analyses (its own C++, so summary.json's
numbers exactly) and statsmodels' MixedLM over a table of runs, balanced or with runs missing."""

import json
import sys

import numpy
import pytest

import steadyhand
from steadyhand import analysis
from conftest import run_cli

METRICS = {"separation": "mean_separation_mm", "contact": "contact_percent"}


@pytest.fixture(scope="module")
def study(binary, tmp_path_factory):
    """A study of 4 participants x 2 pathways x 3 methods (24 runs, recorded) and its summary.json."""
    out = tmp_path_factory.mktemp("analysis") / "study"
    r = run_cli(binary, "study", "--participants", "4", "--pathways", "2", "--methods", "UC,DFC3T,DFC6", "--seed", "2",
                "--jobs", "2", "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out, json.loads((out / "summary.json").read_text())


def null(x):
    return None if isinstance(x, float) and numpy.isnan(x) else x


@pytest.mark.parametrize("key", sorted(METRICS))
def test_the_one_way_analysis_is_the_reports(study, key):
    out, summary = study
    ow = analysis.one_way(steadyhand.load_experiment(out), METRICS[key])
    theirs = summary[key]
    assert ow["methods"] == ["UC", "DFC3T", "DFC6"] and ow["n"] == [8, 8, 8]
    a = ow["anova"]
    assert (a["F"], a["df"][0], a["df"][1], a["p"], a["partial_eta2"]) == (
        theirs["anova"]["F"], theirs["anova"]["df_between"], theirs["anova"]["df_within"], theirs["anova"]["p"],
        theirs["anova"]["partial_eta2"])
    assert [(ow["methods"][t["a"]], ow["methods"][t["b"]], t["diff"], t["q"], t["p"], t["lo"], t["hi"])
            for t in ow["tukey"]] == [(t["a"], t["b"], t["diff"], t["q"], t["p"], t["lo"], t["hi"])
                                      for t in theirs["tukey"]]


@pytest.mark.parametrize("key", sorted(METRICS))
def test_the_within_subjects_analysis_is_the_reports(study, key):
    out, summary = study
    ws = analysis.within_subjects(steadyhand.load_experiment(out), METRICS[key])
    theirs = summary[key]["within_subjects"]
    assert ws["participants"] == theirs["participants"] == ["S1", "S2", "S3", "S4"] and ws["excluded"] == []
    rm, t = ws["rm_anova"], theirs["rm_anova"]
    assert rm is not None
    assert (rm["F"], list(rm["df"]), rm["p"], rm["partial_eta2"], rm["ss_condition"], rm["ss_subjects"],
            rm["ss_error"]) == (t["F"], t["df"], t["p"], t["partial_eta2"], t["ss_method"], t["ss_participant"],
                                t["ss_error"])
    assert {k: null(v) for k, v in rm["mauchly"].items()} == t["mauchly"]
    assert (rm["greenhouse_geisser"]["epsilon"], rm["greenhouse_geisser"]["p"]) == (
        t["greenhouse_geisser"]["epsilon"], t["greenhouse_geisser"]["p"])
    assert [(ws["methods"][c["a"]], ws["methods"][c["b"]], c["diff"], c["lo"], c["hi"], c["t"], c["p"], c["p_holm"],
             c["d_z"]) for c in ws["paired"]] == [(c["a"], c["b"], c["diff"], c["lo"], c["hi"], c["t"], c["p"],
                                                   c["p_holm"], c["d_z"]) for c in theirs["paired"]]


def test_the_mixed_model_of_a_balanced_table_gives_the_differences_of_the_means(study):
    pytest.importorskip("statsmodels")
    table = steadyhand.load_experiment(study[0])
    for pathway in (None, "fixed"):
        m = analysis.mixed_model(table, "mean_separation_mm", pathway=pathway)
        assert m["converged"] and m["n_runs"] == 24 and m["n_participants"] == 4 and m["reference"] == "UC"
        # Balanced: every fixed effect is the difference of the methods' means, whatever the random part.
        uc = table["mean_separation_mm"][table["method"] == "UC"].mean()
        for e in m["effects"]:
            diff = table["mean_separation_mm"][table["method"] == e["method"]].mean() - uc
            assert e["estimate"] == pytest.approx(diff, rel=1e-6, abs=1e-9)
            assert e["lo"] < e["estimate"] < e["hi"] and 0.0 <= e["p"] <= 1.0
        assert [e["method"] for e in m["effects"]] == ["DFC3T", "DFC6"]
    # The crossed random pathway: the same fixed effects (balanced), and a variance of its own.
    r = analysis.mixed_model(table, "mean_separation_mm", pathway="random")
    assert r["pathway_variance"] >= 0.0 and numpy.isfinite(r["pathway_variance"])
    f = analysis.mixed_model(table, "mean_separation_mm", pathway=None)
    for a, b in zip(r["effects"], f["effects"]):
        assert a["estimate"] == pytest.approx(b["estimate"], rel=1e-6)


def test_runs_removed_at_random_leave_an_unbalanced_table_the_mixed_model_takes(study):
    pytest.importorskip("statsmodels")
    table = steadyhand.load_experiment(study[0])
    fewer = analysis.without_runs(table, 0.25, seed=3)
    assert len(fewer["run"]) == 18
    assert numpy.array_equal(analysis.without_runs(table, 0.25, seed=3)["run"], fewer["run"])  # seeded
    m = analysis.mixed_model(fewer, "contact_percent")
    assert m["n_runs"] == 18 and len(m["effects"]) == 2
    a = analysis.analyse(fewer, "contact_percent")
    assert a["counted"] == 18 and sum(a["one_way"]["n"]) == 18
    # A participant without some method is left out of the repeated measures, not of the mixed model.
    ws = a["within_subjects"]
    assert len(ws["participants"]) + len(ws["excluded"]) == 4
    assert a["mixed"] is not None and a["mixed"]["n_participants"] == 4
    text = analysis.format_analysis(a)
    assert "Mixed model" in text and "Repeated-measures ANOVA" in text and "Tukey" in text


def test_the_text_names_the_confidence_level_the_intervals_were_computed_at(study):
    table = steadyhand.load_experiment(study[0])
    at95, at99 = analysis.analyse(table, confidence=0.95), analysis.analyse(table, confidence=0.99)
    # The 99 % intervals are the wider ones: the level asked for is the level used ...
    t95, t99 = at95["one_way"]["tukey"][0], at99["one_way"]["tukey"][0]
    assert t99["hi"] - t99["lo"] > t95["hi"] - t95["lo"]
    # ... and the text says which, in every section with intervals.
    text = analysis.format_analysis(at99)
    assert "99 % simultaneous interval" in text and "b - a, 99 % interval, Holm p" in text
    assert "95 %" not in text
    if at99["mixed"] is not None:
        assert "99 % Wald interval" in text
    assert "97.5 % simultaneous interval" in analysis.format_analysis(analysis.analyse(table, confidence=0.975))
    assert "95 % simultaneous interval" in analysis.format_analysis(at95)


def test_without_statsmodels_the_rest_works_and_says_what_to_install(study, monkeypatch):
    table = steadyhand.load_experiment(study[0])
    monkeypatch.setitem(sys.modules, "statsmodels", None)
    a = analysis.analyse(table)
    assert a["mixed"] is None and "python3-statsmodels" in a["mixed_error"]
    assert a["within_subjects"]["rm_anova"] is not None and len(a["one_way"]["tukey"]) == 3
    with pytest.raises(ImportError, match="apt install python3-statsmodels"):
        analysis.mixed_model(table)


def test_a_mixed_model_that_cannot_be_fitted_leaves_the_other_analyses(study, monkeypatch):
    table = steadyhand.load_experiment(study[0])

    def singular(*args, **kwargs):
        raise numpy.linalg.LinAlgError("Singular matrix")
    monkeypatch.setattr(analysis, "mixed_model", singular)
    a = analysis.analyse(table)
    assert a["mixed"] is None and "could not be fitted: Singular matrix" in a["mixed_error"]
    assert a["within_subjects"]["rm_anova"] is not None and len(a["one_way"]["tukey"]) == 3


def test_bad_arguments(study):
    table = steadyhand.load_experiment(study[0])
    with pytest.raises(ValueError, match="metric='mean_seperation_mm'"):
        analysis.one_way(table, "mean_seperation_mm")
    with pytest.raises(ValueError, match="pathway='crossed'"):
        analysis.mixed_model(table, pathway="crossed")
    with pytest.raises(ValueError, match="reference='FC6'"):
        analysis.mixed_model(table, reference="FC6")
    with pytest.raises(ValueError, match="fraction"):
        analysis.without_runs(table, 1.0)
    # A study() table (no counted column) counts as the report does.
    runs = steadyhand.study(participants=2, pathways=1, methods=["UC", "DFC6"], jobs=2)
    assert analysis.counted(runs).all()
    assert analysis.within_subjects(runs)["not_computed"] == ""
