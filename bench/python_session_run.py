#!/usr/bin/env python3
"""Speed of steadyhand.Session.run against `steadyhand replay` over the same 60 s of inputs.

Records a 60 s follower run (slow enough not to complete early), then times, RUNS times each,
`steadyhand replay FILE` (a new process: read, decompress, step, check every state hash) and
Session(rec.header).run(rec.inputs["pose"]) in this process (step every tick and fill the per-tick
arrays). Prints the medians and their ratio (Python / CLI). Run from the source tree:

  PYTHONPATH=build/release/python /usr/bin/python3 bench/python_session_run.py \
      --bin build/release/bin/steadyhand [--runs 7] [--method DFC6]
"""

import argparse
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import steadyhand


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default="build/release/bin/steadyhand", help="the steadyhand binary")
    ap.add_argument("--runs", type=int, default=7, help="timed runs of each (the median is kept)")
    ap.add_argument("--method", default="DFC6")
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated time, s")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "bench.shreplay"
        subprocess.run(
            [a.bin, "record", "--device", "follower", "--follow-speed", "1", "--method", a.method,
             "--duration", str(a.seconds), "--out", str(f)],
            check=True, capture_output=True)
        rec = steadyhand.Recording(f)
        poses = rec.inputs["pose"]
        cli, py = [], []
        for _ in range(a.runs):
            t0 = time.perf_counter()
            subprocess.run([a.bin, "replay", str(f)], check=True, capture_output=True)
            cli.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            s = steadyhand.Session(rec.header)
            s.run(poses)
            py.append(time.perf_counter() - t0)
        mc, mp = statistics.median(cli), statistics.median(py)
        print(f"{rec.ticks} ticks ({rec.ticks / 1000:.1f} s simulated), {a.method}, {a.runs} runs each")
        print(f"steadyhand replay : median {mc * 1000:8.1f} ms  (runs: {', '.join(f'{x * 1000:.0f}' for x in cli)})")
        print(f"Session.run       : median {mp * 1000:8.1f} ms  (runs: {', '.join(f'{x * 1000:.0f}' for x in py)})")
        print(f"ratio Session.run / steadyhand replay: {mp / mc:.3f}")


if __name__ == "__main__":
    main()
