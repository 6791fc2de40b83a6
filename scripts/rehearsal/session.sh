#!/bin/sh
# A participant's session of paper.toml driven through the real window by xdotool under Xvfb
# (issue 33's must-show; docs/commands.md, "experiment"): a copy of assets/protocols/paper.toml
# whose time-outs are 30 s, the mouse device, the operator's window beside the participant's, and
# screenshots of each kind of screen. Takes 20-40 minutes (re-runs included).
#   scripts/rehearsal/session.sh BIN OUT [DISPLAY [EXPERIMENT-OPTION ...]]
# e.g. `session.sh build/release/bin/steadyhand /tmp/s :93 --spin-us 999` (extra options go to
# `steadyhand experiment` as they are).
# OUT gets paper30.toml, sessions/, the operator's records (operator.log), the driver's log, the
# load average every 20 s, screenshots shot-*.png, and report/ (study-report of the session).
# Needs xvfb, xdotool and imagemagick (`import`).
set -eu
bin=$(realpath "$1"); out=$2; disp=${3:-:91}
shift 2; [ $# -gt 0 ] && shift
here=$(dirname "$(realpath "$0")")
src=$(dirname "$(dirname "$here")")
[ -e "$out" ] && { echo "session.sh: $out: already exists" >&2; exit 2; }
mkdir -p "$out"
out=$(realpath "$out")
# The time-outs of both blocks to 30 s; everything else, the validity rule too, as paper.toml has it.
sed -E 's/^timeout_s = [0-9.]+.*/timeout_s = 30.0/' "$src/assets/protocols/paper.toml" > "$out/paper30.toml"
diff "$src/assets/protocols/paper.toml" "$out/paper30.toml" > "$out/paper30.diff" || true
Xvfb "$disp" -screen 0 3200x800x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
trap 'kill $load $xvfb 2>/dev/null || true' EXIT
sleep 2
( while sleep 20; do echo "$(date +%T) $(cat /proc/loadavg)"; done ) > "$out/loadavg.txt" &
load=$!
cd "$out"
/usr/bin/python3 "$here/drive.py" "$disp" "$out/shot-" "$out/operator.log" -- \
  "$bin" experiment --protocol "$out/paper30.toml" --participant-id P07 --out "$out/sessions" \
  --enrolment 7 --device mouse --operator-window --no-sound --size 1280x720 "$@" > "$out/drive.log" 2>&1 || true
"$bin" study-report "$out/sessions/paper/P07" --out "$out/report" > "$out/report.log" 2>&1 || true
grep -E "^drive: exit|^drive: ended" "$out/drive.log" | tail -3
