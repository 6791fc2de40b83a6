#!/usr/bin/env python3
"""The changes made to stubgen's output for python/steadyhand/_steadyhand.pyi:

- pybind11 2.10 writes array arguments as `numpy.ndarray[numpy.float64]`, which is not a valid numpy
  type (ndarray takes two type arguments); they take anything numpy converts, so they become
  numpy.typing.ArrayLike.
- pybind11 types every dict and list it returns as plain `dict` or `list`: each becomes the TypedDict
  of steadyhand/results.py that names its keys (RETURNS below), so that an editor completes them and
  mypy refuses a misspelt key. results.py is a module of the package (importable at run time, and
  checked against the returned dicts by tests/python/test_typed_results.py), so the stub imports it.

  python_stub_fixup.py STUB   (rewrites STUB in place)
"""

import re
import sys

# (class, function or property) -> the return type stubgen writes as dict, list or object.
RETURNS = {
    ("Participant", "params"): "results.ParticipantParams",
    ("Participant", "units"): "Dict[str, str]",
    ("Recording", "read_inputs"): "results.Inputs",
    ("Recording", "replay"): "results.Replay",
    ("Recording", "header"): "Dict[str, Any]",
    ("Recording", "inputs"): "results.Inputs",
    ("Recording", "summary"): "Optional[results.Summary]",
    ("Session", "run"): "results.Run",
    ("Session", "run_participant"): "results.ParticipantRun",
    ("Session", "step"): "results.Tick",
    ("Session", "metrics"): "results.Metrics",
    ("", "_read_runs"): "results.ReadRuns",
    ("", "_sweep_table"): "Dict[str, numpy.ndarray]",
    ("", "dfc_trace"): "results.Trace",
    ("", "one_way_anova"): "results.OneWayAnova",
    ("", "paired_comparisons"): "List[results.PairedComparison]",
    ("", "read_answers"): "List[results.AnswerRecord]",
    ("", "repeated_measures_anova"): "results.RepeatedMeasuresAnova",
    ("", "study"): "results.Runs",
    ("", "tukey_hsd"): "List[results.TukeyPair]",
}

_DEF = re.compile(r"^(\s*)def (\w+)\((.*)\) -> (dict|list|object): \.\.\.$")


def fixup(text: str) -> str:
    text = re.sub(r"numpy\.ndarray\[numpy\.\w+\]", "numpy.typing.ArrayLike", text)
    out, cls = [], ""
    for line in text.split("\n"):
        m = re.match(r"^class (\w+)", line)
        if m:
            cls = m.group(1)
        elif line and not line.startswith((" ", "@")):
            cls = ""
        d = _DEF.match(line)
        if d and (cls if d.group(1) else "", d.group(2)) in RETURNS:
            line = f"{d.group(1)}def {d.group(2)}({d.group(3)}) -> {RETURNS[(cls if d.group(1) else '', d.group(2))]}: ..."
        out.append(line)
    text = "\n".join(out)
    # The typing names the new annotations use, and the results module.
    m = re.match(r"from typing import ([^\n]*)\n", text)
    names = set(m.group(1).split(", ")) if m else set()
    names |= {"Any", "Dict", "List", "Optional"}
    typing_line = "from typing import " + ", ".join(sorted(names)) + "\n"
    text = text[m.end():] if m else text
    text = text.replace("import numpy\n", "import numpy\nimport numpy.typing\nfrom steadyhand import results\n", 1)
    return typing_line + text


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        t = fixup(f.read())
    with open(sys.argv[1], "w", encoding="utf-8") as f:
        f.write(t)
