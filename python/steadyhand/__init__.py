"""steadyhand from Python: read and re-simulate recordings, step sessions, run the constraint alone.

The compiled part (steadyhand._steadyhand, pybind11) runs the same C++ as the ``steadyhand``
command: ``Recording.replay()`` gives the columns of ``steadyhand export --csv`` bit for bit,
``Session`` steps the same ``Session::step`` as the haptic thread, ``dfc_trace`` is
``steadyhand trace``. Units: mm, rad, s, N, N*mm, mW, mJ.
"""

from __future__ import annotations

from typing import Any, Optional

import numpy

from . import _steadyhand
from ._steadyhand import RecordingError, Session, dfc_trace

__all__ = ["PHASES", "Recording", "RecordingError", "Session", "dfc_trace"]

#: The names of the phase codes in Recording.replay()["phase"] and Session.run()["phase"].
PHASES = ("waiting", "running", "completed", "timed-out")


class Recording(_steadyhand.Recording):
    """A steadyhand replay file (.shreplay): header, inputs, re-simulation (see _steadyhand.Recording)."""

    def to_pandas(self, method: Optional[str] = None) -> Any:
        """The per-tick arrays of replay(method) as a pandas DataFrame (one row per 1 ms tick).

        Raises ImportError when pandas is not installed.
        """
        import pandas

        r = self.replay(method)
        n = r["ticks"]
        cols = {k: v for k, v in r.items() if isinstance(v, numpy.ndarray) and v.ndim == 1 and len(v) == n}
        return pandas.DataFrame(cols)
