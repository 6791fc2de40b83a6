"""The typed results: every dict the module returns has exactly the keys its TypedDict in
steadyhand.results names, each value of the type it says; mypy passes the example script, which uses
them, and fails a copy of it with a key misspelt."""

import os
import subprocess
import sys
import typing

import numpy
import pytest

import steadyhand
from steadyhand import analysis, results
from conftest import GOLDEN, SOURCE, run_cli

EXAMPLE = SOURCE / "examples" / "analyse_experiment.py"


def conforms(value, hint, where):
    """Asserts that `value` is of the type `hint` (a TypedDict checked key by key, recursively)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if typing.is_typeddict(hint):
        assert isinstance(value, dict), where
        hints = typing.get_type_hints(hint)
        keys = set(value)
        assert keys >= hint.__required_keys__, f"{where}: missing {sorted(hint.__required_keys__ - keys)}"
        assert keys <= set(hints), f"{where}: {sorted(keys - set(hints))} not in {hint.__name__}"
        for k in keys:
            conforms(value[k], hints[k], f"{where}[{k!r}]")
    elif hint is typing.Any:
        pass
    elif origin is typing.Union:
        assert any(_ok(value, a) for a in args), f"{where}: {type(value).__name__} is not {hint}"
    elif origin in (list, typing.List):
        assert isinstance(value, list), where
        for i, v in enumerate(value):
            conforms(v, args[0], f"{where}[{i}]")
    elif origin in (dict, typing.Dict):
        assert isinstance(value, dict), where
        for k, v in value.items():
            conforms(k, args[0], where)
            conforms(v, args[1], f"{where}[{k!r}]")
    elif origin in (tuple, typing.Tuple):
        assert isinstance(value, tuple) and len(value) == len(args), where
        for i, (v, a) in enumerate(zip(value, args)):
            conforms(v, a, f"{where}[{i}]")
    elif hint is float:
        assert isinstance(value, (float, int)) and not isinstance(value, bool), f"{where}: {value!r}"
    elif hint is int:
        assert isinstance(value, int) and not isinstance(value, bool), f"{where}: {value!r}"
    elif hint is type(None):
        assert value is None, where
    else:
        assert isinstance(value, hint), f"{where}: {type(value).__name__} is not {hint}"


def _ok(value, hint):
    try:
        conforms(value, hint, "")
        return True
    except AssertionError:
        return False


@pytest.fixture(scope="module")
def study_folder(binary, tmp_path_factory):
    out = tmp_path_factory.mktemp("typed") / "study"
    r = run_cli(binary, "study", "--participants", "3", "--pathways", "1", "--methods", "UC,DFC6", "--jobs", "2",
                "--out", str(out))
    assert r.returncode == 0, r.stderr
    return out


def test_every_returned_dict_has_the_keys_and_types_its_typeddict_names(study_folder, tmp_path):
    rec = steadyhand.Recording(GOLDEN[0])
    conforms(rec.replay(until=50), results.Replay, "replay")
    conforms(rec.inputs, results.Inputs, "inputs")
    conforms(rec.read_inputs(0, 10), results.Inputs, "read_inputs")
    conforms(rec.summary, typing.Optional[results.Summary], "summary")
    s = steadyhand.Session(rec.header)
    conforms(s.step(rec.inputs["pose"][0]), results.Tick, "step")
    conforms(s.metrics, results.Metrics, "metrics")
    conforms(s.run(rec.inputs["pose"][1:20]), results.Run, "run")
    p = steadyhand.Participant(1, seed=2)
    conforms(p.params, results.ParticipantParams, "params")
    hand = steadyhand.Session(pathway="1", method="DFC6", seed=2)
    run = hand.run_participant(p, explain=True)
    conforms(run, results.ParticipantRun, "run_participant")
    assert "hx" in run and "explanation" in run
    poses = numpy.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (3, 1))
    conforms(steadyhand.dfc_trace("DFC6", poses, poses), results.Trace, "dfc_trace")
    rows = [[1.0, 2.0, 3.5], [2.0, 2.5, 4.0], [1.5, 3.0, 3.0], [2.5, 2.0, 5.0]]
    conforms(steadyhand.repeated_measures_anova(rows), results.RepeatedMeasuresAnova, "rm")
    conforms(steadyhand.paired_comparisons(rows), typing.List[results.PairedComparison], "paired")
    conforms(steadyhand.tukey_hsd(rows), typing.List[results.TukeyPair], "tukey")
    conforms(steadyhand.one_way_anova(rows), results.OneWayAnova, "one_way_anova")
    conforms(steadyhand.study(participants=1, pathways=1, methods=["UC"], jobs=1), results.Runs, "study")
    conforms(steadyhand._steadyhand._read_runs([str(study_folder)]), results.ReadRuns, "_read_runs")
    answers = tmp_path / "answers.jsonl"
    answers.write_text('{"form":"tlx","after":"test-01","utc":"2026-01-01T00:00:00Z","answers":{"mental":35}}\n')
    conforms(steadyhand.read_answers(str(answers)), typing.List[results.AnswerRecord], "read_answers")
    table = steadyhand.load_experiment(study_folder)
    a = analysis.analyse(table)
    conforms(a, analysis.Analysis, "analyse")


def mypy(paths):
    """mypy on `paths` with the built package (its stub, its results module) on the path: (exit code,
    output). Its cache is kept beside the tests' build (as ccache keeps objects: mypy checks what
    changed), so that a run after a small change takes seconds, not the numpy stubs' dozen."""
    api = pytest.importorskip("mypy.api")
    package = os.path.dirname(os.path.dirname(steadyhand.__file__))
    old = os.environ.get("MYPYPATH")
    os.environ["MYPYPATH"] = package
    try:
        # Third-party packages without types (matplotlib 3.6, pandas 1.5) are taken as Any.
        out, err, code = api.run([*map(str, paths), "--ignore-missing-imports", "--cache-dir",
                                  os.path.join(os.getcwd(), "mypy-cache-typed-results"),
                                  "--python-executable", sys.executable])
    finally:
        if old is None:
            os.environ.pop("MYPYPATH", None)
        else:
            os.environ["MYPYPATH"] = old
    return code, out + err


def test_mypy_passes_the_example_and_fails_a_misspelt_key(tmp_path):
    # A key of a result the stub types (Recording.replay's) and of an analysis result, misspelt: each
    # an error naming the key in its copy of the example, and none in the example itself (one run).
    text = EXAMPLE.read_text()
    copies = []
    for right, wrong, typed in (('r["separation_mm"]', 'r["separaton_mm"]', "Replay"),
                                ('e["estimate"]', 'e["estimat"]', "MixedEffect")):
        assert right in text
        bad = tmp_path / f"misspelt_{typed}.py"
        bad.write_text(text.replace(right, wrong, 1))
        copies.append((bad, wrong.split("[")[1].strip("]'\""), typed))
    code, out = mypy([EXAMPLE] + [c[0] for c in copies])
    lines = out.splitlines()
    assert not [line for line in lines if line.startswith(str(EXAMPLE))], out
    for bad, key, typed in copies:
        errors = [line for line in lines if line.startswith(str(bad)) and ": error:" in line]
        assert len(errors) == 1 and f'TypedDict "{typed}" has no key "{key}"' in errors[0], out
    assert code == 1 and "Found 2 errors in 2 files" in out, out


HAND = {"hx", "hy", "hz", "hqw", "hqx", "hqy", "hqz"}


def test_the_keys_not_every_result_has_are_optional_and_the_rest_required():
    assert results.Columns.__optional_keys__ == HAND and results.Tick.__optional_keys__ == HAND
    assert results.Replay.__optional_keys__ == HAND and results.Run.__optional_keys__ == HAND
    assert results.ParticipantRun.__optional_keys__ == HAND | {"explanation"}
    assert {"tick", "state_hash", "phase"} <= results.Columns.__required_keys__
    assert {"fault", "phase"} <= results.Tick.__required_keys__
    assert {"ticks", "metrics", "tick"} <= results.ParticipantRun.__required_keys__


def test_the_results_module_imports_without_typing_extensions_and_without_typing_notrequired():
    # What a Python before 3.11 without typing_extensions has: no NotRequired anywhere (typing seen
    # through a module without it; typing's own TypedDict still uses its own). The module imports
    # there too, with the same optional keys.
    code = ("import importlib.util, sys, types, typing\n"
            "sys.modules['typing_extensions'] = None\n"
            "class Before311(types.ModuleType):\n"
            "    def __getattr__(self, name):\n"
            "        if name in ('NotRequired', 'Required'): raise AttributeError(name)\n"
            "        return getattr(typing, name)\n"
            "sys.modules['typing'] = Before311('typing')\n"
            f"spec = importlib.util.spec_from_file_location('results_alone', {results.__file__!r})\n"
            "m = importlib.util.module_from_spec(spec)\n"
            "spec.loader.exec_module(m)\n"
            "print(sorted(m.Columns.__optional_keys__), sorted(m.ParticipantRun.__optional_keys__))\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == f"{sorted(HAND)} {sorted(HAND | {'explanation'})}"
