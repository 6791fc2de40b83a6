#!/usr/bin/env python3
"""`steadyhand info --json` holds every field of `steadyhand info`'s text form, with the same values.

Usage: check_info_json.py STEADYHAND_BINARY SOURCE_DIR WORK_DIR

For each recording (the golden ones, a fresh one with a summary and a haptic-less timing, one cut
in the middle, one of an experiment session's folder), the text form is parsed back into the
fields it shows, and each must equal the JSON's; the exit code and the error line must agree.
"""

import glob
import json
import os
import subprocess
import sys


def run(*args):
    return subprocess.run(list(args), check=False, capture_output=True, text=True)


def fixed(v, digits):
    """The text's fixed notation of a JSON number (the shortest form past 1e15, as info prints)."""
    return f"{v:.{digits}f}" if abs(v) < 1e15 else repr(v)


def shortest(v):
    """format_double: the shortest form that reads back exactly ("0.001", "3", "1e-05")."""
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))


def expected_lines(j):
    """The text form's lines, as info prints them from the JSON's fields."""
    out = [f"file:        {j['file']} ({j['bytes']} bytes)",
           f"format:      steadyhand replay version {j['format_version']}, recorded by steadyhand "
           f"{j['program_version']}"]
    if j["format_version"] < 2:
        out.append("run:         format version 1 (no run information)")
    else:
        r = j["run"]
        out.append(f"run:         origin {r['origin'] or 'none'}, participant {r['participant_id'] or 'none'}, "
                   f"utc start {r['utc_start'] or 'none (no wall clock)'}")
        if r["protocol"] or r["block"] or r["run_index"] > 0:
            where = "protocol " + (r["protocol"] or "none")
            if r["protocol_hash"]:
                where += f" (hash {r['protocol_hash']})"
            if r["block"]:
                where += f", {r['block']} block"
            if r["run_index"] > 0:
                where += f", run {r['run_index']}"
            if r["run_count"] > 0:
                where += f" of {r['run_count']}"
            out.append(f"experiment:  {where}, {'blind' if r['blind'] else 'not blind'}")
        elif r["blind"]:
            out.append("experiment:  blind")
    out.append(f"device:      {j['device']} ({j['input']})")
    p = j["pathway"]
    out.append(f"session:     pathway '{p['name']}' ({p['control_points']} control points), {j['method']}, "
               f"theta {shortest(j['theta'])} rad, seed {j['seed']}, {j['tangent']} tangent")
    out.append(f"duration:    {j['ticks']} ticks = {shortest(j['duration_s'])} s at dt {shortest(j['dt_s'])} s")
    out.append(f"chunks:      {j['chunks']} (up to {j['ticks_per_chunk']} ticks each), {j['keyframes']} keyframes "
               f"(every {j['keyframe_interval']} ticks and at each chunk end)")
    out.append(f"header:      {j['header_bytes']} bytes")
    f = j["footer"]
    out.append(f"footer:      {f['ticks']} ticks, final state hash {f['final_state_hash']}" if f else "footer:      none")
    if j["format_version"] >= 2:
        s = j["summary"]
        if s is None:
            why = {"complete": "", "cut off": " (no footer: the run was cut off; `steadyhand repair` recomputes the "
                   "metrics)"}.get(j["status"], " (the tail is damaged, below; `steadyhand repair` recomputes the "
                                                 "metrics)")
            out.append("summary:     none" + why)
        else:
            out.append(f"summary:     {s['phase']} after {s['ticks']} ticks"
                       + (", recomputed by re-simulation (the run was cut off)" if s["recomputed"] else "")
                       + (f", utc end {s['utc_end']}" if s["utc_end"] else ""))
            completion = "none" if s["completion_s"] is None else fixed(s["completion_s"], 3) + " s"
            out.append(f"metrics:     mean separation {fixed(s['mean_separation_mm'], 4)} mm, contact "
                       f"{fixed(s['contact_percent'], 2)} %, mean power {fixed(s['mean_power_mW'], 4)} mW, energy "
                       f"absorbed {fixed(s['energy_absorbed_mJ'], 4)} mJ, completion {completion}")
            t = s["timing"]
            if t is None:
                out.append("timing:      none (no haptic loop clock)")
            else:
                out.append(f"timing:      {t['ticks']} ticks, {t['missed_deadlines']} missed deadlines, lateness p99 "
                           f"{fixed(t['lateness_p99_us'], 1)} us, max {fixed(t['lateness_max_us'], 1)} us"
                           + (", the device was lost" if t["device_lost"] else ""))
    s = j["session"]
    if s is not None:
        if s["error"] is not None:
            out.append(f"session:     its folder's manifest.json cannot be read: {s['error']}")
        elif s["run"] is None:
            out.append("session:     not a run of its folder's manifest.json")
        else:
            r, v = s["run"], s["run"]["rule"]
            out.append(f"session:     {r['status']}{': ' if r['reason'] else ''}{r['reason']}; rule (max missed "
                       f"{shortest(v['max_missed_percent'])} %, lateness p99 {shortest(v['max_lateness_p99_us'])} us, "
                       f"{v['max_reruns']} re-runs a cell, then {v['past_max_reruns']}): "
                       f"{r['validity'] or 'not judged (no haptic loop timing)'}")
    out.append("status:      " + ("cut off (no footer)" if j["status"] == "cut off" else j["status"]))
    return out


def check(binary, path):
    text, js = run(binary, "info", path), run(binary, "info", path, "--json")
    assert text.returncode == js.returncode, (path, text.returncode, js.returncode)
    assert text.stderr == js.stderr, (path, text.stderr, js.stderr)
    j = json.loads(js.stdout)
    lines = text.stdout.splitlines()
    want = expected_lines(j)
    assert lines == want, f"{path}:\n" + "\n".join(f"text: {a}\njson: {b}" for a, b in zip(lines, want) if a != b)
    if js.returncode != 0:
        assert j["problem"] and js.stderr == f"steadyhand: error: {j['problem']}\n", (path, js.stderr)
    else:
        assert j["status"] == "complete" and j["problem"] is None
    return j


def main():
    binary, source, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    paths = sorted(glob.glob(os.path.join(source, "replays", "golden", "*.shreplay")))
    fresh = os.path.join(work, "fresh.shreplay")
    assert run(binary, "record", "--duration", "2.5", "--device", "scripted", "--out", fresh, "--force").returncode == 0
    cut = os.path.join(work, "cut.shreplay")
    with open(fresh, "rb") as f:
        data = f.read()
    with open(cut, "wb") as f:
        f.write(data[: len(data) * 2 // 3])
    # A recording of a session folder whose manifest.json cannot be read.
    folder = os.path.join(work, "session")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "manifest.json"), "w") as f:
        f.write("{")
    in_folder = os.path.join(folder, "run.shreplay")
    with open(in_folder, "wb") as f:
        f.write(data)
    seen = {}
    for p in paths + [fresh, cut, in_folder]:
        j = check(binary, p)
        seen.setdefault(j["status"], p)
        seen.setdefault(f"version {j['format_version']}", p)
        if j["summary"] is not None:
            seen.setdefault("summary", p)
        if j["session"] is not None:
            seen.setdefault("session", p)
    for kind in ("complete", "summary", "session"):
        assert kind in seen, f"no recording showed {kind}: {sorted(seen)}"
    assert "cut off" in seen or "damaged tail" in seen, f"no recording was incomplete: {sorted(seen)}"
    print(f"check_info_json: {len(paths) + 3} recordings, text and --json agree ({', '.join(sorted(seen))})")


if __name__ == "__main__":
    main()
