"""`steadyhand export --hdf5` read back with h5py: every dataset equals Recording.replay()'s column bit
for bit, with its unit, the header and summary as attributes, chunked, shuffle + deflate only."""

import json
import os
import pathlib
import shutil

import numpy
import pytest

import steadyhand
from conftest import GOLDEN, read_csv, run_cli

if os.environ.get("CI"):
    import h5py  # CI installs python3-h5py (scripts/install-deps.sh): a missing one fails there
else:
    h5py = pytest.importorskip("h5py")

# A tool-pose and a hand-target recording, the second with the hand target's columns.
CASES = [p for p in GOLDEN if p.stem in ("follower-p2-DFC3T", "spline-handle-p6-DFC6C", "scripted-p5-DFC6")]


def export(binary, rec, out, *extra):
    return run_cli(binary, "export", str(rec), "--hdf5", str(out), *extra)


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_every_dataset_equals_replay_bit_for_bit(path, binary, tmp_path):
    out = tmp_path / "run.h5"
    o = export(binary, path, out)
    assert o.returncode == 0, o.stderr
    rec = steadyhand.Recording(path)
    r = rec.replay()
    columns = [k for k, v in r.items() if isinstance(v, numpy.ndarray)]
    with h5py.File(out, "r") as f:
        assert list(f.attrs["columns"]) == columns
        assert sorted(f.keys()) == sorted(columns)
        for name in columns:
            d = f[name]
            got, want = d[()], r[name]
            assert d.shape == want.shape, name
            if name == "contact":  # a bool in Python, 0/1 uint8 in the file (MATLAB has no bool type here)
                assert got.dtype == numpy.uint8
                want = want.view(numpy.uint8)
            assert got.dtype == want.dtype, name
            assert got.tobytes() == want.tobytes(), name
            assert d.attrs["unit"] and d.attrs["description"], name
        assert "hx" in columns if rec.header["session"]["input"] == "hand-target" else "hx" not in columns
        assert f.attrs["ticks"] == r["ticks"] == rec.ticks
        assert f.attrs["complete"] == 1


def test_units_header_and_summary_are_attributes(binary, tmp_path):
    path = CASES[1]
    out = tmp_path / "run.h5"
    assert export(binary, path, out).returncode == 0
    rec = steadyhand.Recording(path)
    with h5py.File(out, "r") as f:
        units = {n: f[n].attrs["unit"] for n in ("t_s", "x", "fx", "mx", "ztx", "zrx", "work_mJ", "power_mW", "hx")}
        assert units == {"t_s": "s", "x": "mm", "fx": "N", "mx": "N*mm", "ztx": "mm", "zrx": "rad",
                         "work_mJ": "mJ", "power_mW": "mW", "hx": "mm"}
        header = json.loads(f.attrs["header_json"])
        assert header["session"] == rec.header["session"]
        # The flattened leaves: numbers as numbers, strings as strings, the pathway's points as a matrix.
        assert f.attrs["header.session.seed"] == rec.header["session"]["seed"]
        assert f.attrs["header.session.method"] == rec.header["session"]["method"]
        assert f.attrs["header.session.params.dt"] == rec.header["session"]["params"]["dt"]
        assert f.attrs["header.device.kind"] == rec.header["device"]["kind"]
        if rec.summary is not None:
            assert json.loads(f.attrs["summary_json"]) == rec.summary
            assert f.attrs["summary.mean_separation_mm"] == rec.summary["mean_separation_mm"]


def test_datasets_are_chunked_with_shuffle_and_deflate_only(binary, tmp_path):
    out = tmp_path / "run.h5"
    assert export(binary, CASES[0], out).returncode == 0
    with h5py.File(out, "r") as f:
        for name in f:
            d = f[name]
            assert d.chunks is not None and d.compression == "gzip" and d.shuffle, name
            assert d.id.get_create_plist().get_nfilters() == 2, name
            assert d.maxshape == (None,), name


def test_csv_and_hdf5_of_one_export_hold_the_same_columns(binary, tmp_path):
    csv, h5 = tmp_path / "run.csv", tmp_path / "run.h5"
    o = run_cli(binary, "export", str(CASES[1]), "--csv", str(csv), "--hdf5", str(h5))
    assert o.returncode == 0, o.stderr
    text = read_csv(csv)
    with h5py.File(h5, "r") as f:
        assert list(text) == list(f.attrs["columns"])
        for name, cells in text.items():
            kind = f[name].dtype.kind
            got = f[name][()]
            if kind == "f":
                assert got.tobytes() == numpy.array([float(v) for v in cells]).tobytes(), name
            else:
                assert got.tolist() == [int(v) for v in cells], name


def test_a_cut_off_recording_exports_its_valid_part_and_exits_2(binary, tmp_path):
    cut = tmp_path / "cut.shreplay"
    data = CASES[0].read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    out = tmp_path / "cut.h5"
    o = export(binary, cut, out)
    assert o.returncode == 2
    assert o.stderr.count("\n") == 1 and "exported the" in o.stderr
    valid = steadyhand.Recording(cut, allow_partial=True)
    with h5py.File(out, "r") as f:
        assert f.attrs["complete"] == 0
        assert f["tick"].shape == (valid.ticks,)


def test_bad_outputs_are_one_line_errors_and_leave_nothing(binary, tmp_path):
    rec = tmp_path / "a.shreplay"
    shutil.copy(CASES[0], rec)
    cases = [
        (tmp_path / "no-such-folder" / "x.h5", "does not exist"),
        (tmp_path, "is a folder"),
        (rec, "is the input"),
    ]
    other = tmp_path / "b.shreplay"
    shutil.copy(CASES[0], other)
    cases.append((other, "is a recording"))
    # Unwritable, even by root.
    cases.append((pathlib.Path("/proc/steadyhand-export-test.h5"), "cannot create the output file"))
    for out, message in cases:
        o = export(binary, rec, out)
        assert o.returncode == 2, (out, o.stderr)
        assert o.stderr.count("\n") == 1 and message in o.stderr, o.stderr
    assert other.read_bytes() == CASES[0].read_bytes() == rec.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.shreplay", "b.shreplay"]
    # A file that is not a recording is replaced whole, as --csv replaces one.
    old = tmp_path / "old.h5"
    old.write_text("not hdf5")
    assert export(binary, rec, old).returncode == 0
    with h5py.File(old, "r") as f:
        assert "tick" in f
    o = run_cli(binary, "export", str(rec))
    assert o.returncode == 2 and "--csv" in o.stderr and "--hdf5" in o.stderr
