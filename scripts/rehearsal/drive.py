#!/usr/bin/python3
"""Drives `steadyhand experiment --device mouse` under Xvfb with xdotool, reading its terminal.

usage: drive.py DISPLAY SHOT_PREFIX LOG -- steadyhand experiment ...  (scripts/rehearsal/session.sh runs it)
Keys and mouse go through XTest (xdotool without --window) to the window under the pointer.
"""
import math, os, random, subprocess, sys, threading, time

display, prefix, logpath = sys.argv[1], sys.argv[2], sys.argv[3]
cmd = sys.argv[sys.argv.index("--") + 1:]
env = dict(os.environ, DISPLAY=display)
rnd = random.Random(7)
lines = []
cv = threading.Condition()

def xdo(*a):
    subprocess.run(["xdotool", *a], env=env, check=False)

def shot(name, window=None):
    path = f"{prefix}{name}.png"
    target = ["-window", window or "root"]
    subprocess.run(["import", *target, path], env=env, check=False)
    print(f"drive: screenshot {path}", flush=True)

def window_id(name):
    r = subprocess.run(["xdotool", "search", "--name", name], env=env, capture_output=True, text=True)
    ids = r.stdout.split()
    return ids[0] if ids else None

proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
log = open(logpath, "w")

def reader():
    for line in proc.stdout:
        log.write(line); log.flush()
        with cv:
            lines.append(line.rstrip("\n"))
            cv.notify_all()
    with cv:
        lines.append("<eof>")
        cv.notify_all()

threading.Thread(target=reader, daemon=True).start()

def wait_for(pred, timeout, poke=None, every=0.7):
    """Waits for a new line with pred(line); calls poke() every `every` s meanwhile."""
    start = len(lines)
    t0 = time.time()
    seen = start
    while time.time() - t0 < timeout:
        with cv:
            cv.wait(timeout=every)
            new = lines[seen:]
            seen = len(lines)
        for l in new:
            if l == "<eof>": return l
            if pred(l): return l
        if poke: poke()
    return None

time.sleep(3.0)
part = window_id("steadyhand experiment")
oper = window_id("steadyhand operator")
print(f"drive: participant window {part}, operator window {oper}", flush=True)
xdo("mousemove", "1600", "400")
time.sleep(0.5)
shot("01-consent")
xdo("key", "Up"); time.sleep(0.3); xdo("key", "Return")
wait_for(lambda l: "consent:" in l, 10)
time.sleep(1.0)
shot("02-information")
# The information step with the mouse: a click at a random x picks that option.
def click_random():
    # The keys move the choice (the mouse chooses only over the options as drawn): a few steps, Enter.
    xdo("key", *(["Right"] * rnd.randint(0, 6) + ["Left"] * rnd.randint(0, 6) + ["Down"] * rnd.randint(0, 2)))
    time.sleep(0.1); xdo("key", "Return")
wait_for(lambda l: "information:" in l, 20, poke=click_random, every=0.8)
time.sleep(1.0)
shot("03-instructions")
xdo("mousemove", "1600", "400")
xdo("key", "space")
shots = {"test-run": False, "questionnaire": False, "break": False, "next-call": False, "next": False}
runs = 0
while True:
    # The next-run screen: Space until the run begins (its countdown, then the haptic thread).
    time.sleep(0.8)
    if not shots["next"]:
        shot("04-next-run"); shots["next"] = True
    xdo("mousemove", "1600", "400")
    begun = wait_for(lambda l: ", recording to " in l, 20, poke=lambda: xdo("key", "space"), every=2.0)
    if begun is None or begun == "<eof>": break
    runs += 1
    test = "/test-" in begun
    # The run: the mouse moves in small relative steps, a slow sweep with a little jitter.
    t0 = time.time(); k = 0; ended = None; took = False
    while ended is None:
        k += 1
        dx = int(round(6 * math.cos(k / 15.0) + rnd.uniform(-2, 2)))
        dy = int(round(3 * math.sin(k / 23.0) + rnd.uniform(-1, 1)))
        xdo("mousemove_relative", "--", str(dx), str(dy))
        if test and not shots["test-run"] and time.time() - t0 > 8:
            shot("05-blind-test-run"); shots["test-run"] = True
        with cv:
            for l in lines[-6:]:
                if l.startswith("experiment: run ") and "/" in l.split()[2] and ("next:" in l):
                    if l not in getattr(sys.modules[__name__], "_done", set()):
                        ended = l
        time.sleep(0.03)
    _done = getattr(sys.modules[__name__], "_done", set()); _done.add(ended); setattr(sys.modules[__name__], "_done", _done)
    print(f"drive: ended: {ended}", flush=True)
    if oper and runs in (4, 20):
        shot(f"09-operator-window-after-run-{runs}", oper)
    nxt = ended.split("next: ", 1)[1]
    if nxt == "end of session":
        break
    if "end of session" in nxt and oper:
        time.sleep(0.5); shot("10-operator-window-end", oper)
    if "questionnaire" in nxt:
        time.sleep(1.0)
        if not shots["questionnaire"]:
            shot("06-questionnaire"); shots["questionnaire"] = True
        wait_for(lambda l: "tlx after" in l, 30, poke=click_random, every=0.7)
        if "end of session" in nxt:
            break
    if "break" in nxt:
        time.sleep(2.0)
        if not shots["break"]:
            shot("07-break"); shots["break"] = True
        # The operator skips it: S, then Y to confirm.
        xdo("mousemove", "1600", "400"); xdo("key", "s"); time.sleep(0.5); xdo("key", "y")
    with cv:
        warned = any(l.startswith("WARNING:") for l in lines[-4:])
    if warned and not shots["next-call"]:
        time.sleep(1.0); shot("08-next-run-call-the-experimenter"); shots["next-call"] = True
shot("11-root-end")
wait_for(lambda l: l == "<eof>", 30)
proc.wait(timeout=30)
print(f"drive: exit {proc.returncode}, {runs} runs", flush=True)
