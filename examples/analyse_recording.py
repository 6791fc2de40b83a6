#!/usr/bin/env python3
"""Loads a steadyhand recording, prints the section IV metrics of its run and plots separation
and force against time (when matplotlib is installed).

  PYTHONPATH=build/release/python /usr/bin/python3 examples/analyse_recording.py \
      replays/golden/scripted-p5-DFC6.shreplay [--method UC] [--plot out.png]
"""

import argparse

import numpy

import steadyhand


def main() -> None:
    ap = argparse.ArgumentParser(description="Metrics and plots of a steadyhand recording")
    ap.add_argument("recording", help="a .shreplay file")
    ap.add_argument("--method", help="re-simulate through another method (a counterfactual)")
    ap.add_argument("--plot", help="write the plot to this image file instead of showing it")
    ap.add_argument("--partial", action="store_true", help="read the valid prefix of a damaged file")
    a = ap.parse_args()

    rec = steadyhand.Recording(a.recording, allow_partial=a.partial)
    s = rec.header["session"]
    print(f"{rec.path}: format {rec.header['format_version']}, {rec.ticks} ticks ({rec.ticks / 1000:.3f} s), "
          f"method {s['method']}, device {rec.header['device']['kind']}")
    if not rec.complete:
        print(f"  incomplete: {rec.tail_message}")
    r = rec.replay(method=a.method)
    m = r["metrics"]
    print(f"  hash checks {r['hash_checks']}, mismatches {r['mismatches']}, final phase {r['final_phase']}")
    print(f"  mean separation {m['mean_separation_mm']:.3f} mm, contact {m['contact_percent']:.1f} %")
    print(f"  mean power {m['mean_power_mW']:.3f} mW, energy absorbed {m['energy_absorbed_mJ']:.3f} mJ")
    print(f"  completion {m['completion_s']:.3f} s, path length {m['path_length_mm']:.1f} mm, "
          f"peak force {m['peak_force_N']:.3f} N, peak torque {m['peak_torque_Nmm']:.3f} N*mm")

    try:
        import matplotlib

        if a.plot:
            matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("  (matplotlib is not installed: no plot)")
        return
    force = numpy.sqrt(r["fx"] ** 2 + r["fy"] ** 2 + r["fz"] ** 2)
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(9, 5))
    ax1.plot(r["t_s"], r["separation_mm"])
    ax1.set_ylabel("separation, mm")
    ax2.plot(r["t_s"], force)
    ax2.set_ylabel("|force|, N")
    ax2.set_xlabel("time, s")
    fig.suptitle(rec.path)
    if a.plot:
        fig.savefig(a.plot)
    else:
        plt.show()


if __name__ == "__main__":
    main()
