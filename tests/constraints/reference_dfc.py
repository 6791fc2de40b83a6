#!/usr/bin/env python3
"""Independent reference implementation of the dynamic frictional constraint step.

Written directly from docs/dfc-conventions.md (not ported from the C++ code),
in plain Python 3 with the standard library only, so that it can check `steadyhand trace`.

Usage:
  reference_dfc.py --method DFC6 --input poses.csv --compare wrench.csv [--tol 1e-9]
  reference_dfc.py --method DFC6 --input poses.csv --output ref_wrench.csv
  reference_dfc.py --make-random N SEED OUT

Exit codes: 0 agreement (and passivity holds), 1 a difference or a passivity violation,
2 bad usage or bad input.
"""

import argparse
import math
import random
import sys

INPUT_HEADER = "tick,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz"
OUTPUT_HEADER = "tick,fx,fy,fz,mx,my,mz,ztx,zty,ztz,zrx,zry,zrz"
METHODS = ("UC", "DFC3T", "DFC3R", "FC6", "DFC6")
MIN_PENETRATION = 1e-9


class InputError(Exception):
    pass


# --------------------------------------------------------------------------------------------
# Table I defaults (dfc-conventions.md, "Methods")
# --------------------------------------------------------------------------------------------
class Params:
    def __init__(self, theta=0.4):
        self.f_c = 3.0        # N
        self.sigma_t0 = 1.0   # N/mm
        self.sigma_t1 = 0.0   # N s/mm
        self.sigma_t2 = 0.0025  # N s/mm
        self.tau_c = 20.0     # N mm
        self.sigma_r0 = 100.0  # N mm/rad
        self.sigma_r1 = 0.0   # N mm s/rad
        self.sigma_r2 = 0.002  # N mm s/rad
        self.theta = theta    # rad
        self.dt = 0.001       # s


# --------------------------------------------------------------------------------------------
# 3-vectors and quaternions (w, x, y, z), Hamilton product
# --------------------------------------------------------------------------------------------
def vadd(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def vsub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def vscale(s, a):
    return (s * a[0], s * a[1], s * a[2])


def vdot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def vcross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def vnorm(a):
    return math.sqrt(vdot(a, a))


ZERO3 = (0.0, 0.0, 0.0)
QIDENT = (1.0, 0.0, 0.0, 0.0)


def qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw)


def qconj(q):
    return (q[0], -q[1], -q[2], -q[3])


def qnormalise(q):
    n = math.sqrt(sum(c * c for c in q))
    return tuple(c / n for c in q)


def qlog(q):
    """Rotation vector of a unit quaternion, angle in [0, pi], from the w >= 0 representative."""
    w, x, y, z = q
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    n = math.sqrt(x * x + y * y + z * z)
    if n < 1e-8:
        # angle/n = 2 atan2(n, w)/n = (2/w)(1 - (n/w)^2/3 + ...); w ~ 1 here
        k = (2.0 / w) * (1.0 - (n * n) / (3.0 * w * w))
    else:
        k = 2.0 * math.atan2(n, w) / n
    return (k * x, k * y, k * z)


def qexp(r):
    a = vnorm(r)
    if a < 1e-8:
        s = 0.5 - a * a / 48.0  # sin(a/2)/a
    else:
        s = math.sin(0.5 * a) / a
    return (math.cos(0.5 * a), s * r[0], s * r[1], s * r[2])


# --------------------------------------------------------------------------------------------
# Cone projection (eqs 13-16 with the conventions' degenerate cases)
# --------------------------------------------------------------------------------------------
def project_cone(zc, p, theta, radius):
    """Returns (z, branch) with branch in {'inside', 'truncated', 'edge', 'zero'}."""
    pn = vnorm(p)
    if pn < MIN_PENETRATION:
        return ZERO3, "zero"
    ph = vscale(1.0 / pn, p)
    zn = vnorm(zc)
    if zn == 0.0:
        return ZERO3, "inside"
    along = vdot(zc, ph)
    ang = math.atan2(vnorm(vcross(zc, ph)), along)
    if ang <= theta:
        if zn > radius:
            return vscale(radius / zn, zc), "truncated"
        return zc, "inside"
    perp = vsub(zc, vscale(along, ph))
    perpn = vnorm(perp)
    if perpn == 0.0:
        # no perpendicular part while outside the cone: anti-parallel to p
        return ZERO3, "zero"
    uh = vscale(1.0 / perpn, perp)
    yh = vadd(vscale(math.cos(theta), ph), vscale(math.sin(theta), uh))
    s = vdot(zc, yh)
    if s <= 0.0:
        return ZERO3, "zero"
    return vscale(min(s, radius), yh), "edge"


# --------------------------------------------------------------------------------------------
# The constraint over a whole trajectory
# --------------------------------------------------------------------------------------------
def ep_wrench(z_new, z, motion, sigma0, sigma1, sigma2, dt):
    """The elasto-plastic force (or torque) of one block: -(s0 z' + s1 (z' - z)/dt + s2 motion/dt)."""
    return vscale(-1.0, vadd(vadd(vscale(sigma0, z_new), vscale(sigma1 / dt, vsub(z_new, z))),
                             vscale(sigma2 / dt, motion)))


def method_flags(method):
    translate = method in ("DFC3T", "FC6", "DFC6")
    rotate = method in ("DFC3R", "FC6", "DFC6")
    return translate, rotate


def run_reference(rows, method, theta=0.4, params=None):
    """rows: list of (tick, x, q, tx, tq). Returns list of per-tick dicts."""
    prm = params or Params(theta)
    if method == "FC6":
        prm.theta = 0.0
    if not (0.0 <= prm.theta <= math.pi / 2):
        raise InputError("theta %r outside [0, pi/2]" % prm.theta)
    translate, rotate = method_flags(method)
    dt = prm.dt
    zt_css = prm.f_c / prm.sigma_t0
    zr_css = prm.tau_c / prm.sigma_r0

    out = []
    x_prev = q_prev = None
    zt = ZERO3
    zr = ZERO3
    for (tick, x, q, tx, tq) in rows:
        if x_prev is None:
            dx = ZERO3
            dq = QIDENT
        else:
            dx = vsub(x, x_prev)
            dq = qmul(q, qconj(q_prev))
        w_rot = qlog(dq)  # log(dq), rad per tick

        # translation
        if translate:
            pt = vsub(x, tx)
            zc = vadd(zt, dx)
            zt_new, case_t = project_cone(zc, pt, prm.theta, zt_css)
            f = ep_wrench(zt_new, zt, dx, prm.sigma_t0, prm.sigma_t1, prm.sigma_t2, dt)
        else:
            zt_new, case_t, f = ZERO3, "off", ZERO3

        # rotation
        if rotate:
            pr = qlog(qmul(q, qconj(tq)))
            zqc = qmul(dq, qexp(zr))
            zrc = qlog(zqc)
            zr_new, case_r = project_cone(zrc, pr, prm.theta, zr_css)
            tau = ep_wrench(zr_new, zr, w_rot, prm.sigma_r0, prm.sigma_r1, prm.sigma_r2, dt)
        else:
            zr_new, case_r, tau = ZERO3, "off", ZERO3

        out.append({"tick": tick, "f": f, "tau": tau, "zt": zt_new, "zr": zr_new,
                    "dx": dx, "w": w_rot, "case_t": case_t, "case_r": case_r})
        zt, zr = zt_new, zr_new
        x_prev, q_prev = x, q
    return out, prm


def energy_ledger(steps, prm, forces=None):
    """Power P_k = f.dx/dt + tau.w/dt, stored energy, cumulative work; split by translation and
    rotation. `forces` optionally replaces (f, tau, zt, zr) per tick (e.g. from the C++ output).
    Returns dict with the maxima of (work + stored) overall and per part."""
    dt = prm.dt
    wt = wr = 0.0
    max_t = max_r = max_all = -math.inf
    max_stored = 0.0
    ineq39 = -math.inf   # max over k of ||z_k|| - ||z_k-1|| - zhat_k . dx_k (translation), mm
    zt_prev = ZERO3
    for i, s in enumerate(steps):
        if forces is None:
            f, tau, zt, zr = s["f"], s["tau"], s["zt"], s["zr"]
        else:
            f, tau, zt, zr = forces[i]
        pt = vdot(f, s["dx"]) / dt       # mW
        pr = vdot(tau, s["w"]) / dt
        wt += pt * dt                    # mJ
        wr += pr * dt
        et = 0.5 * prm.sigma_t0 * vdot(zt, zt)
        er = 0.5 * prm.sigma_r0 * vdot(zr, zr)
        max_stored = max(max_stored, et + er)
        ztn = vnorm(zt)
        lhs = vdot(zt, s["dx"]) / ztn if ztn > 0.0 else 0.0
        ineq39 = max(ineq39, ztn - vnorm(zt_prev) - lhs)
        zt_prev = zt
        if i == 0 and len(steps) > 1:
            continue  # tick 0 has no motion and no stored energy: W+E = 0 trivially
        max_t = max(max_t, wt + et)
        max_r = max(max_r, wr + er)
        max_all = max(max_all, wt + wr + et + er)
    return {"work_mJ": wt + wr, "work_t_mJ": wt, "work_r_mJ": wr, "max_stored_mJ": max_stored,
            "max_t": max_t, "max_r": max_r, "max_all": max_all, "ineq39": ineq39}


# --------------------------------------------------------------------------------------------
# CSV
# --------------------------------------------------------------------------------------------
def _read_lines(path):
    with open(path, "rb") as fh:
        data = fh.read().decode("utf-8")
    lines = data.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return [ln[:-1] if ln.endswith("\r") else ln for ln in lines]


def _num(text, path, lineno, col, name):
    try:
        v = float(text)
    except ValueError:
        raise InputError("%s:%d: column %d (%s): not a number: %r" % (path, lineno, col, name, text))
    if not math.isfinite(v):
        raise InputError("%s:%d: column %d (%s): not finite: %r" % (path, lineno, col, name, text))
    return v


def read_csv(path, header):
    lines = _read_lines(path)
    if not lines or lines[0] != header:
        raise InputError("%s:1: header must be exactly %r" % (path, header))
    names = header.split(",")
    rows = []
    for i, ln in enumerate(lines[1:], start=2):
        cells = ln.split(",")
        if len(cells) != len(names):
            raise InputError("%s:%d: %d columns, expected %d" % (path, i, len(cells), len(names)))
        vals = [_num(c, path, i, j + 1, names[j]) for j, c in enumerate(cells)]
        if vals[0] != int(vals[0]):
            raise InputError("%s:%d: column 1 (tick): not an integer" % (path, i))
        vals[0] = int(vals[0])
        rows.append((i, vals))
    return rows


def read_input(path):
    rows = []
    prev_tick = None
    for lineno, v in read_csv(path, INPUT_HEADER):
        x = tuple(v[1:4])
        q = tuple(v[4:8])
        tx = tuple(v[8:11])
        tq = tuple(v[11:15])
        for col, qq, nm in ((5, q, "qw"), (12, tq, "tqw")):
            n = math.sqrt(sum(c * c for c in qq))
            if abs(n - 1.0) > 1e-6:
                raise InputError("%s:%d: column %d (%s): quaternion norm %r is not 1" %
                                 (path, lineno, col, nm, n))
        if prev_tick is not None and v[0] != prev_tick + 1:
            print("warning: %s:%d: tick %d does not follow %d" % (path, lineno, v[0], prev_tick),
                  file=sys.stderr)
        prev_tick = v[0]
        rows.append((v[0], x, qnormalise(q), tx, qnormalise(tq)))
    return rows


def write_output(path, steps):
    with open(path, "w", newline="\n") as fh:
        fh.write(OUTPUT_HEADER + "\n")
        for s in steps:
            vals = list(s["f"]) + list(s["tau"]) + list(s["zt"]) + list(s["zr"])
            fh.write(str(s["tick"]) + "," + ",".join(repr(float(v)) for v in vals) + "\n")


# --------------------------------------------------------------------------------------------
# Random trajectory
# --------------------------------------------------------------------------------------------
def make_random(n, seed, out):
    """A smooth random trajectory around a moving target, exercising every projection branch:
    penetrations of a few mm / tenths of a rad, stationary stretches, ticks exactly on target,
    and quaternion sign flips (q and -q are the same orientation)."""
    rng = random.Random(seed)

    def harmonics(k, amp_lo, amp_hi):
        return [(rng.uniform(amp_lo, amp_hi), rng.uniform(0.2, 3.0) * 2 * math.pi,
                 rng.uniform(0, 2 * math.pi)) for _ in range(k)]

    pos_h = [harmonics(3, 0.5, 4.0) for _ in range(3)]        # tool offset from target, mm
    tgt_h = [harmonics(2, 5.0, 30.0) for _ in range(3)]       # target path, mm
    rot_h = [harmonics(3, 0.05, 0.35) for _ in range(3)]      # tool rotation offset, rad
    trot_h = [harmonics(2, 0.2, 1.0) for _ in range(3)]       # target orientation, rad
    jitter = rng.uniform(0.0, 0.02)

    def ev(h, t):
        return sum(a * math.sin(w * t + ph) for a, w, ph in h)

    # stretches where the tool is held still, and where it sits exactly on its target
    still = set()
    on_target = set()
    for _ in range(max(1, n // 500)):
        s = rng.randrange(n)
        still.update(range(s, min(n, s + rng.randint(5, 60))))
        s = rng.randrange(n)
        on_target.update(range(s, min(n, s + rng.randint(2, 10))))

    lines = [INPUT_HEADER]
    last_tool = None
    for k in range(n):
        t = k * 0.001
        tx = tuple(ev(tgt_h[i], t) for i in range(3))
        tq = qexp(tuple(ev(trot_h[i], t) for i in range(3)))
        if k in still and last_tool is not None:
            x, q = last_tool
        elif k in on_target:
            x, q = tx, tq
        else:
            x = tuple(tx[i] + ev(pos_h[i], t) + rng.gauss(0.0, jitter) for i in range(3))
            q = qmul(qexp(tuple(ev(rot_h[i], t) + rng.gauss(0.0, jitter * 0.01) for i in range(3))), tq)
        last_tool = (x, q)
        qo = q if rng.random() > 0.02 else tuple(-c for c in q)
        tqo = tq if rng.random() > 0.02 else tuple(-c for c in tq)
        qo = qnormalise(qo)
        tqo = qnormalise(tqo)
        vals = list(x) + list(qo) + list(tx) + list(tqo)
        lines.append(str(k) + "," + ",".join(repr(float(v)) for v in vals))
    with open(out, "w", newline="\n") as fh:
        fh.write("\n".join(lines) + "\n")
    print("wrote %d ticks to %s (seed %d)" % (n, out, seed))


# --------------------------------------------------------------------------------------------
# Comparison
# --------------------------------------------------------------------------------------------
GROUPS = (("f", 1, 4), ("tau", 4, 7), ("zt", 7, 10), ("zr", 10, 13))


def compare(steps, path, tol):
    names = OUTPUT_HEADER.split(",")
    rows = read_csv(path, OUTPUT_HEADER)
    maxdiff = {g[0]: 0.0 for g in GROUPS}
    first = None
    if len(rows) != len(steps):
        first = "row count: reference %d, %s %d" % (len(steps), path, len(rows))
    forces = []
    for s, (lineno, v) in zip(steps, rows):
        ref = [s["tick"]] + list(s["f"]) + list(s["tau"]) + list(s["zt"]) + list(s["zr"])
        forces.append((tuple(v[1:4]), tuple(v[4:7]), tuple(v[7:10]), tuple(v[10:13])))
        if first is None and v[0] != ref[0]:
            first = "line %d: tick %d, expected tick %d" % (lineno, v[0], ref[0])
        for gname, lo, hi in GROUPS:
            for j in range(lo, hi):
                a, b = ref[j], v[j]
                d = abs(a - b)
                maxdiff[gname] = max(maxdiff[gname], d)
                if first is None and d > tol * max(1.0, abs(a), abs(b)):
                    first = ("tick %d (line %d) column %s: reference %r, compared %r, diff %.3e "
                             "[case_t=%s case_r=%s]" % (s["tick"], lineno, names[j], a, b, d,
                                                        s["case_t"], s["case_r"]))
    return first, maxdiff, forces


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--method", choices=METHODS, type=str.upper)
    ap.add_argument("--theta", type=float, default=0.4, help="apex angle, rad (FC6 always uses 0)")
    ap.add_argument("--input")
    ap.add_argument("--compare", help="output CSV of `steadyhand trace` to check")
    ap.add_argument("--output", help="write the reference output CSV here")
    ap.add_argument("--tol", type=float, default=1e-9,
                    help="relative tolerance: |a-b| <= tol*max(1,|a|,|b|)")
    ap.add_argument("--passivity-tol", type=float, default=1e-9,
                    help="allowed (translational work to the tool + stored energy), mJ")
    ap.add_argument("--make-random", nargs=3, metavar=("N", "SEED", "OUT"))
    args = ap.parse_args(argv)

    try:
        if args.make_random:
            n, seed, out = int(args.make_random[0]), int(args.make_random[1]), args.make_random[2]
            if n < 1:
                raise InputError("N must be >= 1")
            make_random(n, seed, out)
            if not args.input:
                return 0
        if not args.method or not args.input:
            ap.error("--method and --input are required (unless only --make-random)")
        rows = read_input(args.input)
        steps, prm = run_reference(rows, args.method, args.theta)
    except (InputError, OSError, UnicodeDecodeError) as e:
        print("error: %s" % e, file=sys.stderr)
        return 2

    if args.output:
        write_output(args.output, steps)

    cases = {}
    for s in steps:
        for key in ("case_t", "case_r"):
            if s[key] != "off":
                cases[key[-1] + ":" + s[key]] = cases.get(key[-1] + ":" + s[key], 0) + 1
    led = energy_ledger(steps, prm)
    status = 0
    msg = []

    if led["max_t"] > args.passivity_tol or led["ineq39"] > 1e-12:
        status = 1
        msg.append("PASSIVITY VIOLATION (reference, translation): max(W_t+E_t) = %.3e mJ, "
                   "max eq(39) defect %.3e mm" % (led["max_t"], led["ineq39"]))

    summary = ("%s theta=%g: %d ticks; branches %s; ledger: work %.6g mJ, max stored %.6g mJ, "
               "max(W+E) transl %.3e rot %.3e total %.3e mJ; max eq(39) defect %.3e mm" %
               (args.method, prm.theta, len(steps),
                ",".join("%s=%d" % kv for kv in sorted(cases.items())) or "-",
                led["work_mJ"], led["max_stored_mJ"], led["max_t"], led["max_r"], led["max_all"],
                led["ineq39"]))

    if args.compare:
        try:
            first, maxdiff, forces = compare(steps, args.compare, args.tol)
        except (InputError, OSError, UnicodeDecodeError) as e:
            print("error: %s" % e, file=sys.stderr)
            return 2
        if len(forces) == len(steps):
            led_c = energy_ledger(steps, prm, forces)
            summary += "; compared file max(W_t+E_t) %.3e mJ, eq(39) defect %.3e mm" % (
                led_c["max_t"], led_c["ineq39"])
            if led_c["max_t"] > args.passivity_tol or led_c["ineq39"] > 1e-12:
                status = 1
                msg.append("PASSIVITY VIOLATION (compared file, translation): max(W_t+E_t) = %.3e mJ"
                           % led_c["max_t"])
        summary += "; max |diff| f %.2e tau %.2e zt %.2e zr %.2e" % tuple(
            maxdiff[g[0]] for g in GROUPS)
        if first is not None:
            status = 1
            msg.insert(0, "MISMATCH: " + first)
        else:
            summary += " -> agree (tol %g)" % args.tol
    print(summary)
    for m in msg:
        print(m)
    return status


if __name__ == "__main__":
    sys.exit(main())
