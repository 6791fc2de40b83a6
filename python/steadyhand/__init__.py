"""steadyhand from Python: read and re-simulate recordings, step sessions, run the constraint alone.

The compiled part (steadyhand._steadyhand, pybind11) runs the same C++ as the ``steadyhand``
command: ``Recording.replay()`` gives the columns of ``steadyhand export --csv`` bit for bit,
``Session`` steps the same ``Session::step`` as the haptic thread, ``dfc_trace`` is
``steadyhand trace``, ``Session.run_participant(Participant(i, seed))`` is ``steadyhand participant``
and ``study()`` is ``steadyhand study`` (its runs.csv as arrays); ``read_answers()`` reads an
experiment session's answers.jsonl. ``repeated_measures_anova()``, ``paired_comparisons()``,
``tukey_hsd()``, ``one_way_anova()`` and ``holm()`` are the study report's statistics (the same C++
functions); ``load_experiment()`` reads experiment sessions and studies as one table of runs, and
``steadyhand.analysis`` analyses it (the report's tests and a mixed model); ``sweep()`` runs a sweep
plan's cells over any concurrent.futures executor (steadyhand.sweeps). The dicts the module returns
are typed in ``steadyhand.results`` (TypedDicts: an editor completes their keys).
Units: mm, rad, s, N, N*mm, mW, mJ.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path
from typing import Any, Dict, List, Literal, Optional, Sequence, Union, cast, overload

import numpy


def _installed_assets() -> Optional[Path]:
    """The assets of the installed tree this package is part of (<prefix>/lib/python3/dist-packages/
    steadyhand -> <prefix>/share/steadyhand/assets, as cmake --install and the packages lay it out),
    None in the build tree. The extension would otherwise look beside the Python executable."""
    assets = Path(__file__).resolve().parents[4] / "share" / "steadyhand" / "assets"
    return assets if (assets / "pathways").is_dir() else None


# An installed tree, moved or unpacked anywhere (the .tar.gz, or a .deb unpacked with dpkg -x),
# reads its own assets unless STEADYHAND_ASSETS says otherwise.
if not os.environ.get("STEADYHAND_ASSETS") and _installed_assets() is not None:
    os.environ["STEADYHAND_ASSETS"] = str(_installed_assets())

from . import _steadyhand  # noqa: E402
from ._steadyhand import (Participant, RecordingError, Session, dfc_trace, holm,  # noqa: E402
                          one_way_anova, paired_comparisons, read_answers, repeated_measures_anova, tukey_hsd)
from .sweeps import sweep  # noqa: E402
from . import analysis, results  # noqa: E402

__all__ = ["PHASES", "LeftOutWarning", "Participant", "Recording", "RecordingError", "Session", "analysis",
           "dfc_trace", "holm", "load_experiment", "one_way_anova", "paired_comparisons", "read_answers",
           "repeated_measures_anova", "results", "study", "sweep", "tukey_hsd"]

#: The names of the phase codes in Recording.replay()["phase"] and Session.run()["phase"].
PHASES = ("waiting", "running", "completed", "timed-out")


class Recording(_steadyhand.Recording):
    """A steadyhand replay file (.shreplay): header, inputs, re-simulation (see _steadyhand.Recording)."""

    def to_pandas(self, method: Optional[str] = None, start: int = 0, until: Optional[int] = None) -> Any:
        """The per-tick arrays of replay(method, until, start) as a pandas DataFrame (one row per 1 ms
        tick of [start, until)).

        Raises ImportError when pandas is not installed.
        """
        import pandas  # type: ignore

        r = self.replay(method, until, start)
        n = len(r["tick"])
        cols = {k: v for k, v in r.items() if isinstance(v, numpy.ndarray) and v.ndim == 1 and len(v) == n}
        return pandas.DataFrame(cols)


def study(participants: int = 7, pathways: int = 6, methods: Optional[Sequence[str]] = None, seed: int = 1,
          deformation_speed: float = 20.0, theta: Optional[float] = None, population: Any = None, jobs: int = 0,
          as_frame: bool = False) -> Any:
    """The simulated study of ``steadyhand study`` (the same runs, metrics and state hashes; no files).

    Returns the runs as a dict of numpy arrays keyed by runs.csv's columns (see
    _steadyhand.study for the arguments, units and columns), or with ``as_frame=True`` a pandas
    DataFrame of them (ImportError when pandas is not installed). Ctrl-C raises KeyboardInterrupt.
    """
    runs = _steadyhand.study(participants, pathways, None if methods is None else list(methods), seed,
                             deformation_speed, theta, population, jobs)
    if not as_frame:
        return runs
    import pandas  # type: ignore

    return pandas.DataFrame(runs)


class LeftOutWarning(UserWarning):
    """A file under load_experiment's folders that gives no run (unreadable, or a recording its session's
    manifest does not list), as study-report lists it under "Files left out"."""


PathLike = Union[str, "os.PathLike[str]"]


def _answer_columns(runs: Dict[str, numpy.ndarray], answers: List[results.ReportAnswer]) -> Dict[str, numpy.ndarray]:
    """The questionnaire answers as columns "FORM.ITEM" of the runs: a form after a run on its run's row,
    one after a block on each run of the block, one before the runs (consent, information) on each of
    the participant's rows. A column of numbers is float64 (NaN where not asked), else str ('')."""
    n = len(runs["participant"])
    where: Dict[tuple, List[int]] = {}
    for i in range(n):
        who = (str(runs["participant"][i]), str(runs["protocol"][i]))
        for key in (who + ("", 0), who + (str(runs["block"][i]), 0), who + (str(runs["block"][i]), int(runs["run"][i]))):
            where.setdefault(key, []).append(i)
    values: Dict[str, Dict[int, Any]] = {}
    for a in answers:
        # A form after a run names its block and run; after a block its block; else neither.
        key = (a["participant"], a["protocol"], a["block"], a["run"])
        for i in where.get(key, []):
            values.setdefault(f"{a['form']}.{a['item']}", {})[i] = a["value"]
    out: Dict[str, numpy.ndarray] = {}
    for name, by_row in values.items():
        if all(isinstance(v, float) for v in by_row.values()):
            col = numpy.full(n, numpy.nan)
        else:
            col = numpy.full(n, "", dtype=object)
        for i, v in by_row.items():
            col[i] = v
        out[name] = col.astype(str) if col.dtype == object else col
    return out


def _holds_a_recording(folder: str) -> bool:
    """Whether a file under `folder` (links to folders not followed) has a recording's name, as the
    C++ reader looks for them."""
    for _, _, files in os.walk(folder):
        if any(f.endswith((".shreplay", ".shreplay.partial")) for f in files):
            return True
    return False


@overload
def load_experiment(path: Union[PathLike, Sequence[PathLike]], as_frame: Literal[False] = ..., verify: bool = ...,
                    jobs: int = ...) -> Dict[str, numpy.ndarray]: ...


@overload
def load_experiment(path: Union[PathLike, Sequence[PathLike]], as_frame: Literal[True], verify: bool = ...,
                    jobs: int = ...) -> Any: ...


def load_experiment(path: Union[PathLike, Sequence[PathLike]], as_frame: bool = False, verify: bool = False,
                    jobs: int = 0) -> Any:
    """The runs of an experiment as one table: `path` is one participant's session folder
    (``sessions/<protocol>/<participant>/``), a protocol's folder of many, a study's folder (``steadyhand
    study --out``), a recording, or a list of any of these, read as ``steadyhand study-report`` reads
    them (the same C++: every recording found, each run's status from its session's manifest or its own
    file, its metrics from its summary or a re-simulation).

    Returns a dict of numpy arrays, one row a run in the report's order, keyed by runs.csv's columns
    (source, participant, protocol, block, run, pathway, method, blind, status, reason, speed_mm_s,
    theta, study_seed, completed, the metrics mean_separation_mm, contact_percent, mean_power_mW,
    energy_absorbed_mJ, completion_s, state_hash, and recording: the recording's absolute path), then
    counted (bool: the run enters the statistics, a valid or degraded test run) and the questionnaire
    answers where the protocol asks any, one column "FORM.ITEM" each (e.g. "tlx.mental", "tlx.tlx_raw",
    "information.age"; float64 with NaN where not asked, or str). With ``as_frame=True``, a pandas
    DataFrame of the same columns (ImportError when pandas is not installed).

    A file that gives no run is left out with a LeftOutWarning saying why. `verify` re-simulates every
    run and checks its hashes (ValueError naming each recording that differs); `jobs`: threads for the
    re-simulations (0 = all cores). ValueError for a path that is neither a folder nor a recording, no
    recording under the paths (the message names the folders), a malformed answers file or two valid
    runs of one cell.
    """
    paths: List[object] = [path] if isinstance(path, (str, os.PathLike)) else list(path)
    for p in paths:
        if not os.path.exists(os.fspath(cast(PathLike, p))):
            raise FileNotFoundError(f"{os.fspath(cast(PathLike, p))}: no such file or folder")
    folders = [os.fspath(cast(PathLike, p)) for p in paths]
    if folders and all(os.path.isdir(f) for f in folders) and not any(_holds_a_recording(f) for f in folders):
        where = folders[0] if len(folders) == 1 else ", ".join(folders[:-1]) + " and " + folders[-1]
        raise ValueError(f"{where}: no recordings (files named *.shreplay or *.shreplay.partial) in "
                         f"{'this folder' if len(folders) == 1 else 'these folders'} or below")
    r = _steadyhand._read_runs(paths, verify, jobs)
    for e in r["excluded"]:
        warnings.warn(f"left out {e['file']}: {e['reason']}", LeftOutWarning, stacklevel=2)
    table = cast(Dict[str, numpy.ndarray], dict(r["runs"]))
    table.update(_answer_columns(table, r["answers"]))
    if not as_frame:
        return table
    import pandas  # type: ignore

    return pandas.DataFrame(table)
