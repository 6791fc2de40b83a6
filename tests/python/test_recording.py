"""steadyhand.Recording: the header, the inputs, replay() against `steadyhand export --csv`, damaged files."""

import json
import os
import struct
import subprocess
import sys

import numpy
import pytest

import steadyhand
from conftest import GOLDEN, read_csv, run_cli, same_bits


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.stem)
def test_replay_equals_export_csv_bit_for_bit(path, binary, tmp_path):
    csv = tmp_path / "export.csv"
    assert run_cli(binary, "export", str(path), "--csv", str(csv)).returncode == 0
    expected = read_csv(csv)
    r = steadyhand.Recording(path).replay()
    n = len(expected["tick"])
    assert r["ticks"] == n
    for name, text in expected.items():
        got = r[name]
        assert len(got) == n, name
        if name == "tick":
            assert numpy.array_equal(got, numpy.array([int(v) for v in text], dtype=numpy.int64))
        elif name == "contact":
            assert got.dtype == numpy.bool_
            assert numpy.array_equal(got, numpy.array([v == "1" for v in text]))
        elif got.dtype.kind == "u":  # phase (uint8), state_hash (uint64)
            assert numpy.array_equal(got, numpy.array([int(v) for v in text], dtype=got.dtype)), name
        else:
            assert same_bits(got, numpy.array([float(v) for v in text])), name
    # Every per-tick array of replay() is a column of the export, and the other way round.
    assert sorted(expected) == sorted(k for k, v in r.items() if isinstance(v, numpy.ndarray))
    assert r["mismatches"] == 0 and r["hash_checks"] > 0 and not r["diverged"]


@pytest.mark.parametrize("path", GOLDEN[:3], ids=lambda p: p.stem)
def test_replay_final_hash_is_the_one_steadyhand_replay_prints(path, binary):
    out = run_cli(binary, "replay", str(path), "--json")
    assert out.returncode == 0, out.stderr
    printed = json.loads(out.stdout)
    r = steadyhand.Recording(path).replay()
    assert f"{r['final_state_hash']:016x}" == printed["final_state_hash"]
    assert r["hash_checks"] == printed["hash_checks"]


def test_header_holds_the_configuration_and_format_version():
    rec = steadyhand.Recording(GOLDEN[0])
    h = rec.header
    assert h["format_version"] in (1, 2)
    assert h["format"] == "steadyhand-replay"
    assert "pathway" in h["session"] and "params" in h["session"]
    assert rec.complete and rec.tail_message == ""


def test_inputs_are_arrays_of_the_recorded_ticks():
    rec = steadyhand.Recording(GOLDEN[0])
    i = rec.inputs
    assert i["pose"].shape == (rec.ticks, 7) and i["pose"].dtype == numpy.float64
    assert numpy.array_equal(i["tick"], numpy.arange(rec.ticks))
    assert numpy.array_equal(i["qw"], i["pose"][:, 3])
    r = rec.replay()
    # A tool-pose recording: the tool is the input pose, as normalised by the session.
    if rec.header["session"]["input"] == "tool-pose":
        assert numpy.allclose(r["x"], i["x"])


def test_counterfactual_replay_through_another_method_changes_the_wrench():
    rec = steadyhand.Recording(GOLDEN[-1])
    a = rec.replay()
    b = rec.replay(method="UC")
    assert b["counterfactual"] and not a["counterfactual"]
    assert numpy.all(b["fx"] == 0.0)


def test_replay_until_stops_early():
    assert steadyhand.Recording(GOLDEN[0]).replay(until=10)["ticks"] == 10


def test_an_unknown_method_raises_value_error():
    with pytest.raises(ValueError, match="method"):
        steadyhand.Recording(GOLDEN[0]).replay(method="XYZ")


def test_a_truncated_file_raises_naming_the_offset(tmp_path):
    data = GOLDEN[0].read_bytes()
    cut = tmp_path / "cut.shreplay"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(steadyhand.RecordingError, match="offset") as e:
        steadyhand.Recording(cut)
    assert isinstance(e.value, ValueError)
    assert str(cut) in str(e.value)
    assert 0 < e.value.offset <= len(data) // 2
    assert str(e.value.offset) in str(e.value)


def test_a_corrupted_byte_is_reported_as_corrupt_not_truncated(tmp_path):
    data = GOLDEN[0].read_bytes()
    cut = tmp_path / "cut.shreplay"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(steadyhand.RecordingError, match=r": truncated at offset \d+ \(chunk \d+\): truncated: "):
        steadyhand.Recording(cut)
    # A byte changed in a chunk's payload, in a chunk's header, in the footer: the file is whole,
    # its bytes do not check out.
    first = steadyhand.Recording(GOLDEN[0], allow_partial=True).valid_end
    for where in (len(data) // 3, len(data) // 2, len(data) - 10):
        bad = bytearray(data)
        bad[where] ^= 0x55
        path = tmp_path / f"bad-{where}.shreplay"
        path.write_bytes(bytes(bad))
        with pytest.raises(steadyhand.RecordingError, match=r": corrupt at offset \d+ \(chunk \d+\): ") as e:
            steadyhand.Recording(path)
        assert "truncated" not in str(e.value)
        rec = steadyhand.Recording(path, allow_partial=True)
        assert not rec.complete and "corrupt at offset" in rec.tail_message
    assert first == len(data)


def test_the_valid_prefix_reads_when_asked(tmp_path):
    data = GOLDEN[0].read_bytes()
    cut = tmp_path / "cut.shreplay"
    cut.write_bytes(data[: len(data) // 2])
    rec = steadyhand.Recording(cut, allow_partial=True)
    full = steadyhand.Recording(GOLDEN[0])
    assert not rec.complete and "offset" in rec.tail_message
    assert 0 < rec.ticks < full.ticks
    r = rec.replay()
    assert r["ticks"] == rec.ticks
    assert same_bits(r["fx"], full.replay()["fx"][: rec.ticks])


def test_a_damaged_header_raises_with_its_offset(tmp_path):
    data = bytearray(GOLDEN[0].read_bytes())
    data[40] ^= 0xFF
    bad = tmp_path / "bad.shreplay"
    bad.write_bytes(bytes(data))
    with pytest.raises(steadyhand.RecordingError, match="offset"):
        steadyhand.Recording(bad, allow_partial=True)


def test_a_missing_file_raises_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        steadyhand.Recording(tmp_path / "none.shreplay")


def test_a_huge_file_is_streamed_and_a_device_refused_at_once(tmp_path):
    import resource

    padded = tmp_path / "padded.shreplay"
    padded.write_bytes(GOLDEN[0].read_bytes())
    os.truncate(padded, padded.stat().st_size + 200_000_000)  # sparse: no disk
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    rec = steadyhand.Recording(padded, allow_partial=True)
    assert not rec.complete and "200000000 unexpected bytes after the footer" in rec.tail_message
    assert rec.replay()["mismatches"] == 0
    # The file was never read whole (it would have taken 200 MB more).
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before < 64 * 1024
    with pytest.raises(steadyhand.RecordingError, match="not a regular file"):
        steadyhand.Recording("/dev/zero")


def test_to_pandas_gives_one_row_per_tick():
    pandas = pytest.importorskip("pandas")
    rec = steadyhand.Recording(GOLDEN[0])
    df = rec.to_pandas()
    assert isinstance(df, pandas.DataFrame)
    assert len(df) == rec.ticks
    assert {"t_s", "fx", "separation_mm", "ztx", "phase"} <= set(df.columns)


def _crc32c(data: bytes) -> int:
    """CRC32C (Castagnoli), as replays/FORMAT.md defines it."""
    table = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0x82F63B78 if c & 1 else c >> 1
        table.append(c)
    c = 0xFFFFFFFF
    for x in data:
        c = table[(c ^ x) & 0xFF] ^ (c >> 8)
    return c ^ 0xFFFFFFFF


def long_recording(source, out, copies: int) -> int:
    """Writes `source`'s chunks `copies` times over, renumbered, then a footer (replays/FORMAT.md):
    a valid recording whose inputs repeat (its replay diverges after the first copy). Returns its ticks."""
    data = source.read_bytes()
    config_length = struct.unpack_from("<I", data, 12)[0]
    pos = 36 + config_length
    chunks = []
    while data[pos:pos + 4] == b"SHRC":
        ticks, compressed = struct.unpack_from("<I", data, pos + 16)[0], struct.unpack_from("<I", data, pos + 24)[0]
        chunks.append((ticks, data[pos + 16:pos + 36], data[pos + 40:pos + 40 + compressed]))
        pos += 40 + compressed
    final_hash = struct.unpack_from("<Q", data, len(data) - 24)[0]
    index = tick = 0
    with open(out, "wb") as f:
        f.write(data[:36 + config_length])
        for _ in range(copies):
            for ticks, middle, payload in chunks:
                head = b"SHRC" + struct.pack("<IQ", index, tick) + middle
                f.write(head + struct.pack("<I", _crc32c(head)) + payload)
                index, tick = index + 1, tick + ticks
        footer = b"SHRF" + struct.pack("<IQQQI", index, tick, final_hash, 0, 0)
        f.write(footer + struct.pack("<I", _crc32c(footer)))
    return tick


# Run in a fresh interpreter. Each step's cost is the peak resident size during it (VmHWM, reset
# to the present size by writing 5 to /proc/self/clear_refs) over the resident size before it.
MEMORY_SCRIPT = r"""
import json, sys
import numpy, steadyhand

def status(key):
    return next(int(l.split()[1]) * 1024 for l in open("/proc/self/status") if l.startswith(key + ":"))

def start():
    with open("/proc/self/clear_refs", "w") as f:
        f.write("5")
    return status("VmRSS")

def peak_over(before):
    return status("VmHWM") - before

out = {}
before = start()
rec = steadyhand.Recording(sys.argv[1])
out["open"] = peak_over(before)
out["ticks"] = rec.ticks
before = start()
part = rec.read_inputs(rec.ticks // 2, rec.ticks // 2 + 1000)
out["part"] = peak_over(before)
out["part_ticks"] = len(part["tick"])
before = start()
inputs = rec.inputs
out["inputs"] = peak_over(before)
out["inputs_size"] = sum(inputs[k].nbytes for k in ("tick", "pose", "buttons", "command", "command_method"))
del inputs, part
before = start()
r = rec.replay(until=int(sys.argv[2]))
out["replay"] = peak_over(before)
out["replay_size"] = sum(v.nbytes for v in r.values() if isinstance(v, numpy.ndarray))
out["replay_ticks"] = len(r["tick"])
print(json.dumps(out))
"""


def test_a_long_recording_opens_in_bounded_memory_and_its_arrays_take_their_own_size(tmp_path):
    path = tmp_path / "long.shreplay"
    ticks = long_recording(GOLDEN[0], path, 200)  # 600,000 ticks = 10 min, 18 MB
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    run = subprocess.run([sys.executable, "-c", MEMORY_SCRIPT, str(path), "200000"], env=env, check=True,
                         capture_output=True, text=True)
    m = json.loads(run.stdout)
    assert m["ticks"] == ticks == 600_000 and m["part_ticks"] == 1000 and m["replay_ticks"] == 200_000
    mb = 1 << 20
    # Opening reads the header and every chunk but keeps none (9f77868 kept them all: 90 MB here).
    assert m["open"] < 20 * mb, m
    assert m["part"] < 20 * mb, m
    # The arrays (42 MB of inputs, 54 MB of replay columns) take their own size, not twice it.
    assert m["inputs"] <= 1.1 * m["inputs_size"], m
    assert m["replay"] <= 1.1 * m["replay_size"], m


def test_read_inputs_gives_a_tick_range_of_inputs():
    rec = steadyhand.Recording(GOLDEN[0])
    whole = rec.inputs
    part = rec.read_inputs(1000, 2500)
    assert numpy.array_equal(part["tick"], numpy.arange(1000, 2500))
    for name in ("pose", "x", "qz", "buttons", "command", "command_method"):
        assert numpy.array_equal(part[name], whole[name][1000:2500]), name
    # Clamped as a slice is.
    assert len(rec.read_inputs(2900, 10**12)["tick"]) == rec.ticks - 2900
    assert len(rec.read_inputs(2000, 1000)["tick"]) == 0
    assert len(rec.read_inputs(10**12)["tick"]) == 0
    assert numpy.array_equal(rec.read_inputs()["pose"], whole["pose"])
    # The inputs are read once and kept.
    assert rec.inputs is whole
    with pytest.raises(ValueError, match="start"):
        rec.read_inputs(-1)
    with pytest.raises(ValueError, match="until"):
        rec.read_inputs(0, -5)


def test_replay_from_start_holds_the_same_ticks_as_the_whole_replay():
    rec = steadyhand.Recording(GOLDEN[-1])
    whole = rec.replay()
    part = rec.replay(start=1200, until=2000)
    assert part["ticks"] == 2000 and len(part["tick"]) == 800
    assert numpy.array_equal(part["tick"], numpy.arange(1200, 2000))
    for name in ("fx", "separation_mm", "contact", "ztx", "phase", "state_hash", "hx"):
        assert numpy.array_equal(part[name], whole[name][1200:2000]), name
    assert part["mismatches"] == 0 and part["hash_checks"] > 0
    assert len(rec.replay(start=5000)["tick"]) == 0
    with pytest.raises(ValueError, match="start"):
        rec.replay(start=-1)


def test_a_file_changed_after_it_was_opened_raises_instead_of_reading_another(tmp_path):
    path = tmp_path / "rec.shreplay"
    path.write_bytes(GOLDEN[0].read_bytes())
    rec = steadyhand.Recording(path)
    path.write_bytes(GOLDEN[1].read_bytes())  # another recording, another size
    with pytest.raises(steadyhand.RecordingError, match="changed since it was opened"):
        rec.read_inputs()
    with pytest.raises(steadyhand.RecordingError, match="changed since it was opened"):
        rec.replay()


def test_a_file_cut_short_while_it_is_read_raises_instead_of_a_short_replay(tmp_path):
    # The file keeps its size (the check made on opening passes) but its second half is now
    # zeros, as a file cut while replay() reads it: the replay ends where the data does, and a
    # replay of fewer ticks than asked is an error, not a result.
    path = tmp_path / "rec.shreplay"
    data = GOLDEN[0].read_bytes()
    path.write_bytes(data)
    rec = steadyhand.Recording(path)
    path.write_bytes(data[: len(data) // 2] + bytes(len(data) - len(data) // 2))
    with pytest.raises(steadyhand.RecordingError, match="changed since it was opened .*valid data now ends at tick"):
        rec.replay()
    # The ticks before the damage still replay when only they are asked for.
    assert len(rec.replay(until=10)["tick"]) == 10


def _with_summary(data: bytes, change) -> bytes:
    """The recording with its summary JSON changed by `change(dict)`, every checksum made right."""
    footer = data[-40:]
    size = struct.unpack_from("<Q", footer, 24)[0]
    at = len(data) - 40 - size
    head = bytearray(data[at : at + 40])
    summary = json.loads(data[at + 40 : len(data) - 40])
    change(summary)
    text = json.dumps(summary, separators=(",", ":")).encode()
    struct.pack_into("<II", head, 4, len(text), _crc32c(text))
    struct.pack_into("<I", head, 36, _crc32c(bytes(head[:36])))
    foot = bytearray(footer)
    struct.pack_into("<Q", foot, 24, 40 + len(text))
    struct.pack_into("<I", foot, 36, _crc32c(bytes(foot[:36])))
    return data[:at] + bytes(head) + text + bytes(foot)


@pytest.mark.parametrize(
    "lie",
    [{"mean_separation_mm": 1e308}, {"contact_percent": -1e308}, {"ticks": 0}],
    ids=["separation-1e308", "contact-minus-1e308", "zero-ticks"],
)
def test_a_summary_that_lies_raises_and_the_prefix_has_none(binary, tmp_path, lie):
    good = tmp_path / "good.shreplay"
    assert run_cli(binary, "record", "--pathway", "2", "--duration", "1", "--out", str(good)).returncode == 0
    assert steadyhand.Recording(good).summary is not None
    bad = tmp_path / "bad.shreplay"
    bad.write_bytes(_with_summary(good.read_bytes(), lambda s: s.update(lie)))
    with pytest.raises(steadyhand.RecordingError, match="summary: "):
        steadyhand.Recording(bad)
    rec = steadyhand.Recording(bad, allow_partial=True)
    assert not rec.complete and rec.summary is None and rec.ticks == 1000


def test_a_configuration_with_120000_device_settings_is_refused_at_once(binary, tmp_path):
    good = tmp_path / "good.shreplay"
    assert run_cli(binary, "record", "--pathway", "2", "--duration", "1", "--out", str(good)).returncode == 0
    data = good.read_bytes()
    length = struct.unpack_from("<I", data, 12)[0]
    config = json.loads(data[36 : 36 + length])
    digits = "0123456789abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ_-"
    # 3-character keys: 961 KB of JSON, under the 1 MiB cap.
    keys = (digits[i // 4096 % 64] + digits[i // 64 % 64] + digits[i % 64] for i in range(120000))
    config["device"]["settings"] = {k: 0 for k in keys}
    text = json.dumps(config, separators=(",", ":")).encode()
    head = bytearray(data[:36])
    struct.pack_into("<I", head, 12, len(text))
    struct.pack_into("<I", head, 28, _crc32c(text))
    struct.pack_into("<I", head, 32, _crc32c(bytes(head[:32])))
    bad = tmp_path / "bad.shreplay"
    bad.write_bytes(bytes(head) + text + data[36 + length :])
    with pytest.raises(steadyhand.RecordingError, match="120000 settings, more than the 1024"):
        steadyhand.Recording(bad)
