#!/usr/bin/env python3
"""Writes assets/trajectories/demo_poses.csv: a 3 s, 1 kHz tool/target trajectory that exercises
every branch of the constraint (penetration, parallel sliding, retraction, rotation about all axes).
Deterministic: plain Python floats, no randomness."""
import math
import os
import sys

# The quaternion helpers of the constraint's independent Python reference.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "constraints"))
from reference_dfc import qexp, qmul  # noqa: E402


def main(path):
    rows = ["tick,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz"]
    for k in range(3000):
        t = k * 0.001
        # The target slides along a curve at ~20 mm/s, turning slowly.
        target = (20.0 * t, 5.0 * math.sin(1.3 * t), 3.0 * math.cos(0.7 * t))
        tq = qexp((0.1 * math.sin(0.5 * t), 0.2 * t, 0.05))
        # The tool pushes away from the target, slides beside it, then comes back.
        depth = 5.0 * math.sin(math.pi * t / 3.0) ** 2
        off = (depth * math.cos(2.1 * t), depth * math.sin(2.1 * t), 1.5 * math.sin(3.7 * t))
        tool = tuple(target[i] + off[i] for i in range(3))
        dev = (0.3 * math.sin(1.7 * t), 0.25 * math.sin(2.3 * t + 0.5), 0.2 * math.cos(1.1 * t))
        q = qmul(qexp(dev), tq)
        vals = [k, *tool, *q, *target, *tq]
        rows.append(",".join(str(v) if isinstance(v, int) else repr(float(v)) for v in vals))
    with open(path, "w", newline="\n") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "assets/trajectories/demo_poses.csv")
