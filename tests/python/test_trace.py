"""steadyhand.dfc_trace against `steadyhand trace`'s bundled outputs, bit for bit."""

import numpy
import pytest

import steadyhand
from conftest import TRAJECTORIES, read_csv, same_bits


def demo_poses():
    c = read_csv(TRAJECTORIES / "demo_poses.csv")
    tool = numpy.array([[float(v) for v in c[n]] for n in ("x", "y", "z", "qw", "qx", "qy", "qz")]).T
    target = numpy.array([[float(v) for v in c[n]] for n in ("tx", "ty", "tz", "tqw", "tqx", "tqy", "tqz")]).T
    return tool, target


@pytest.mark.parametrize("method", ["UC", "DFC3T", "DFC3R", "FC6", "DFC6"])
def test_dfc_trace_equals_the_bundled_trace_output(method):
    tool, target = demo_poses()
    expected = read_csv(TRAJECTORIES / f"demo_wrench_{method}.csv")
    got = steadyhand.dfc_trace(method, tool, target)
    assert numpy.array_equal(got["tick"], numpy.array([int(v) for v in expected["tick"]]))
    for name, text in expected.items():
        if name != "tick":
            assert same_bits(got[name], numpy.array([float(v) for v in text])), name


def test_dfc6c_with_coupling_zero_is_dfc6_bit_for_bit(tmp_path):
    tool, target = demo_poses()
    params = tmp_path / "uncoupled.toml"
    params.write_text("[constraint]\ncoupling = 0\n")
    dfc6 = steadyhand.dfc_trace("DFC6", tool, target)
    uncoupled = steadyhand.dfc_trace("DFC6C", tool, target, params=str(params))
    coupled = steadyhand.dfc_trace("DFC6C", tool, target)
    for name in ("fx", "fy", "fz", "mx", "my", "mz", "ztx", "zty", "ztz", "zrx", "zry", "zrz"):
        assert same_bits(uncoupled[name], dfc6[name]), name
    assert not numpy.array_equal(coupled["mx"], dfc6["mx"]), "the default coupling mixes the blocks"


def test_theta_overrides_the_apex_angle():
    tool, target = demo_poses()
    assert steadyhand.dfc_trace("DFC6", tool, target, theta=0.3)["theta"] == 0.3


def test_bad_input_raises_value_error():
    tool, target = demo_poses()
    with pytest.raises(ValueError, match="shape"):
        steadyhand.dfc_trace("DFC6", tool[:, :6], target)
    with pytest.raises(ValueError, match="rows"):
        steadyhand.dfc_trace("DFC6", tool, target[:-1])
    with pytest.raises(ValueError, match="FC6"):
        steadyhand.dfc_trace("FC6", tool, target, theta=0.2)
    with pytest.raises(ValueError):
        steadyhand.dfc_trace("nope", tool, target)
    bad = tool.copy()
    bad[0, 3] = 2.0
    with pytest.raises(ValueError, match="quaternion"):
        steadyhand.dfc_trace("DFC6", bad, target)
