"""Shared fixtures of the Python module's tests: the steadyhand binary and the source tree."""

import os
import pathlib
import subprocess

import numpy
import pytest

SOURCE = pathlib.Path(os.environ.get("STEADYHAND_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
GOLDEN = sorted((SOURCE / "replays" / "golden").glob("*.shreplay"))
TRAJECTORIES = SOURCE / "assets" / "trajectories"


@pytest.fixture(scope="session")
def binary() -> str:
    b = os.environ.get("STEADYHAND_BIN")
    if not b:
        pytest.skip("STEADYHAND_BIN is not set (run under CTest)")
    return b


def run_cli(binary: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([binary, *args], check=False, capture_output=True, text=True)


def read_csv(path) -> dict:
    """A CSV of numbers as {column: list of str}, to parse exactly (float() of a shortest round-trip number)."""
    lines = pathlib.Path(path).read_text().splitlines()
    names = lines[0].split(",")
    cols = {n: [] for n in names}
    for line in lines[1:]:
        for n, v in zip(names, line.split(",")):
            cols[n].append(v)
    return cols


def same_bits(a: numpy.ndarray, b: numpy.ndarray) -> bool:
    """The two float64 arrays hold the same bits (so -0 differs from 0, and NaN equals the same NaN)."""
    a = numpy.ascontiguousarray(a, dtype=numpy.float64)
    b = numpy.ascontiguousarray(b, dtype=numpy.float64)
    return a.shape == b.shape and bool(numpy.array_equal(a.view(numpy.uint64), b.view(numpy.uint64)))
