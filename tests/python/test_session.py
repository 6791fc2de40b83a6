"""steadyhand.Session: step and run, the same Session::step as the recordings."""

import copy
import json
import math
import signal

import numpy
import pytest

import steadyhand
from conftest import GOLDEN, run_cli, same_bits


def test_run_over_a_recordings_inputs_gives_the_hash_steadyhand_replay_prints(binary):
    for path in GOLDEN:
        rec = steadyhand.Recording(path)
        if numpy.any(rec.inputs["command"] != 0):
            continue  # Session.run carries no commands
        out = run_cli(binary, "replay", str(path), "--json")
        printed = json.loads(out.stdout)
        s = steadyhand.Session(rec.header)
        r = s.run(rec.inputs["pose"], buttons=rec.inputs["buttons"])
        assert f"{s.state_hash:016x}" == printed["final_state_hash"], path.name
        assert f"{int(r['state_hash'][-1]):016x}" == printed["final_state_hash"]


def test_run_equals_step_by_step():
    rec = steadyhand.Recording(GOLDEN[0])
    poses = rec.inputs["pose"][:300]
    a = steadyhand.Session(rec.header)
    ra = a.run(poses)
    b = steadyhand.Session(rec.header)
    for k in range(len(poses)):
        t = b.step(poses[k])
        assert t["tick"] == k
        assert t["fx"] == ra["fx"][k] and t["separation_mm"] == ra["separation_mm"][k]
    assert a.state_hash == b.state_hash and a.ticks == b.ticks == 300


def test_run_equals_replay_column_for_column():
    rec = steadyhand.Recording(GOLDEN[0])
    r = rec.replay()
    s = steadyhand.Session(rec.header).run(rec.inputs["pose"], buttons=rec.inputs["buttons"])
    for name in ("t_s", "x", "tqw", "fx", "mz", "separation_mm", "power_mW", "ztx", "zrz", "work_mJ"):
        assert same_bits(s[name], r[name]), name
    assert numpy.array_equal(s["phase"], r["phase"])


def test_a_session_from_names():
    s = steadyhand.Session(pathway="2", method="FC6", seed=3)
    t = s.step([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    assert t["tick"] == 0 and t["phase"] in steadyhand.PHASES
    assert s.ticks == 1 and s.dt == 0.001
    assert set(s.metrics) >= {"mean_separation_mm", "contact_percent", "mean_power_mW", "energy_absorbed_mJ"}


def test_a_session_from_names_takes_the_tangent_mode():
    poses = steadyhand.Recording(GOLDEN[0]).inputs["pose"][:500]
    hashes = {}
    for tangent in ("", "spline", "segment"):
        s = steadyhand.Session(pathway="1", method="DFC6", tangent=tangent)
        s.run(poses)
        hashes[tangent] = s.state_hash
    assert hashes[""] == hashes["spline"]  # the pathway file says nothing: the spline's tangent
    assert hashes["segment"] != hashes["spline"]
    with pytest.raises(ValueError, match="tangent"):
        steadyhand.Session(tangent="curved")


@pytest.mark.parametrize(
    "bad",
    [numpy.zeros((10, 6)), numpy.zeros(7), numpy.zeros((2, 7, 1)), [[1, 2, 3]]],
    ids=["six-columns", "one-dimensional", "three-dimensional", "short-list"],
)
def test_a_wrongly_shaped_array_raises_value_error(bad):
    with pytest.raises(ValueError, match="shape"):
        steadyhand.Session().run(bad)


def test_a_wrong_pose_for_step_raises_value_error():
    with pytest.raises(ValueError):
        steadyhand.Session().step([1.0, 2.0])


def test_buttons_of_another_length_raise_value_error():
    with pytest.raises(ValueError, match="buttons"):
        steadyhand.Session().run(numpy.zeros((5, 7)), buttons=numpy.zeros(4, dtype=numpy.uint32))


def test_bad_names_raise_value_error():
    with pytest.raises(ValueError):
        steadyhand.Session(method="DFC7")
    with pytest.raises(ValueError):
        steadyhand.Session(pathway="99")
    with pytest.raises(ValueError):
        steadyhand.Session(input="joystick")
    with pytest.raises(ValueError):
        steadyhand.Session({"format": "steadyhand-replay"})  # a header without its keys


def test_ctrl_c_interrupts_a_long_run():
    rec = steadyhand.Recording(GOLDEN[0])
    poses = numpy.tile(rec.inputs["pose"], (50, 1))

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    old = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        with pytest.raises(KeyboardInterrupt):
            steadyhand.Session(rec.header).run(poses)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def _nested(depth: int) -> dict:
    d: dict = {}
    inner = d
    for _ in range(depth):
        inner["settings"] = {}
        inner = inner["settings"]
    return d


def _self_containing(h: dict) -> None:
    h["device"]["settings"]["loop"] = h


# A recording's header with one value changed: (where, the change, what the message must name).
BAD_CONFIGS = [
    ("format-version-70000", lambda h: h.update(format_version=70000), r"format_version: expected 1\.\.\d.*70000"),
    ("format-version-0", lambda h: h.update(format_version=0), r"format_version: expected 1\.\."),
    ("format-version-next", lambda h: h.update(format_version=99), r"format_version: expected 1\.\."),
    ("format-version-negative", lambda h: h.update(format_version=-1), r"format_version: expected 1\.\."),
    ("format-version-huge", lambda h: h.update(format_version=10**30), r"format_version: .*bits, outside"),
    ("format-version-text", lambda h: h.update(format_version="2"), r"format_version: expected an integer.*str"),
    ("format-version-float", lambda h: h.update(format_version=2.0), r"format_version: expected an integer.*float"),
    ("format-version-bool", lambda h: h.update(format_version=True), r"format_version: expected an integer.*bool"),
    ("theta-nan", lambda h: h["session"]["params"].update(theta=float("nan")), r"session\.params\.theta: .*finite.*nan"),
    ("theta-inf", lambda h: h["session"]["params"].update(theta=float("inf")), r"session\.params\.theta: .*finite"),
    ("theta-text", lambda h: h["session"]["params"].update(theta="0.4"), r"session\.params\.theta: expected a number"),
    ("theta-huge-int", lambda h: h["session"]["params"].update(theta=10**400), r"session\.params\.theta: .*bits"),
    ("theta-huger-int", lambda h: h["session"]["params"].update(theta=10**5000), r"session\.params\.theta: .*bits"),
    ("seed-2^64", lambda h: h["session"].update(seed=2**64), r"session\.seed: .*65 bits"),
    ("seed-negative", lambda h: h["session"].update(seed=-1), r"session\.seed: expected an integer"),
    ("seed-float", lambda h: h["session"].update(seed=1.5), r"session\.seed: expected an integer"),
    ("keyframe-interval-huge", lambda h: h.update(keyframe_interval=10**30), r"keyframe_interval: .*bits"),
    ("point-minus-inf", lambda h: h["session"]["pathway"]["points"][2].__setitem__(1, -math.inf),
     r"session\.pathway\.points\[2\]\[1\]: .*finite"),
    ("points-ndarray", lambda h: h["session"]["pathway"].update(points=numpy.zeros((3, 3))),
     r"session\.pathway\.points: expected a number, text.*ndarray"),
    ("device-object", lambda h: h.update(device=object()), r"device: expected a number, text.*object"),
    ("device-bytes", lambda h: h.update(device=b"scripted"), r"device: .*bytes"),
    ("session-none", lambda h: h.update(session=None), r"session: expected an object"),
    ("int-key", lambda h: h.update({1: 2}), r"keys must be text, got the int key 1"),
    ("tuple-key", lambda h: h["session"].update({(1, 2): 3}), r"session: keys must be text, got the tuple key"),
    ("unknown-key", lambda h: h["session"].update(colour="red"), r"session\.colour: unknown key"),
    ("nested-too-deep", lambda h: h["device"].update(settings=_nested(40)), r"device\.settings.*nested more than"),
    ("contains-itself", _self_containing, r"device\.settings\.loop.*nested more than"),
    ("over-the-size-cap", lambda h: h["device"].update(settings={f"k{i}": 1.0 for i in range(100_000)}),
     r"bytes as JSON, over the"),
]


@pytest.mark.parametrize("change,message", [(c, m) for _, c, m in BAD_CONFIGS], ids=[i for i, _, _ in BAD_CONFIGS])
def test_every_bad_configuration_value_is_a_value_error_naming_its_key(change, message):
    header = copy.deepcopy(steadyhand.Recording(GOLDEN[0]).header)
    change(header)
    with pytest.raises(ValueError, match=r"^config: .*" + message):
        steadyhand.Session(header)


def test_a_configuration_takes_numpy_numbers_and_tuples_and_is_left_as_it_was():
    rec = steadyhand.Recording(GOLDEN[0])
    header = copy.deepcopy(rec.header)
    header["session"]["seed"] = numpy.int64(header["session"]["seed"])
    header["session"]["params"]["theta"] = numpy.float64(header["session"]["params"]["theta"])
    header["session"]["pathway"]["points"] = tuple(tuple(p) for p in header["session"]["pathway"]["points"])
    before = copy.deepcopy(header)
    a = steadyhand.Session(header)
    a.run(rec.inputs["pose"][:200])
    b = steadyhand.Session(rec.header)
    b.run(rec.inputs["pose"][:200])
    assert a.state_hash == b.state_hash
    assert header == before and "format_version" in header


# An integer out of its argument's range is a bad value (ValueError naming the argument), not a
# wrong type; a value that is not an integer stays a TypeError; numpy's integers are integers.
@pytest.mark.parametrize(
    "call, name",
    [
        (lambda v: steadyhand.Session(seed=v), "seed"),
        (lambda v: steadyhand.Participant(0, seed=v), "seed"),
        (lambda v: steadyhand.study(participants=1, pathways=1, methods=["UC"], seed=v), "seed"),
    ],
    ids=["Session", "Participant", "study"],
)
def test_a_seed_out_of_range_raises_value_error_naming_it(call, name):
    for bad in (-1, 2**64, -(2**70), 2**200):
        with pytest.raises(ValueError, match=rf"^{name}: expected an integer in 0 \.\. 2\^64 - 1, got "):
            call(bad)
    for wrong_type in ("1", 1.0, True, None):
        with pytest.raises(TypeError):
            call(wrong_type)


def test_seeds_of_every_integer_type_give_the_same_session():
    def hash_after_a_second(seed):
        s = steadyhand.Session(seed=seed)
        s.run(numpy.tile([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0], (1000, 1)))
        return s.state_hash

    assert hash_after_a_second(7) != hash_after_a_second(8)  # the seed walks the wire
    assert hash_after_a_second(numpy.uint64(2**64 - 1)) == hash_after_a_second(2**64 - 1)
    assert hash_after_a_second(numpy.int32(7)) == hash_after_a_second(7)


def test_integer_counts_out_of_64_bits_raise_value_error_naming_them():
    with pytest.raises(ValueError, match=r"^index: expected an integer in -2\^63"):
        steadyhand.Participant(2**63)
    with pytest.raises(ValueError, match=r"^index: expected a participant index >= 0, got -1"):
        steadyhand.Participant(-1)
    for key in ("participants", "pathways", "jobs"):
        with pytest.raises(ValueError, match=rf"^{key}: expected"):
            steadyhand.study(**{key: 2**64})
        with pytest.raises(ValueError, match=rf"^{key}: expected"):
            steadyhand.study(**{key: -(2**40)})


# Errors in the words of the Python call, not of the command line: method='DFC7', not --method 'DFC7'.
@pytest.mark.parametrize("call, words", [
    (lambda: steadyhand.Session(method="DFC7"), "method='DFC7': unknown method (expected one of UC,"),
    (lambda: steadyhand.Recording(GOLDEN[0]).replay(method="DFC7"), "method='DFC7': unknown method"),
    (lambda: steadyhand.dfc_trace("DFC7", numpy.zeros((1, 7)), numpy.zeros((1, 7))), "method='DFC7': unknown"),
    (lambda: steadyhand.Session(pathway="9"), "pathway='9': no such built-in pathway"),
    (lambda: steadyhand.Session(method="FC6", theta=0.2), "theta: FC6 is the frictional constraint"),
    (lambda: steadyhand.Session(tangent="bent"), "tangent='bent': unknown tangent mode"),
], ids=["session", "replay", "trace", "pathway", "theta", "tangent"])
def test_errors_are_worded_for_python(call, words):
    with pytest.raises(ValueError) as e:
        call()
    assert str(e.value).startswith(words), str(e.value)
    assert "--" not in str(e.value)
