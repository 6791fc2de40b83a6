#!/usr/bin/env bash
# Prints the direct dependencies between steadyhand's library targets as CMake sees them
# (cmake --graphviz), one "target -> dependency" a line, and exits 1 when one points upward, i.e.
# at a target that is not below it in the layout's order (README, "Layout and architecture").
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cmake -S . -B "$dir" -G Ninja -DSTEADYHAND_BUILD_TESTS=OFF -DSTEADYHAND_BUILD_BENCH=OFF \
  --graphviz="$dir/deps.dot" >/dev/null
/usr/bin/python3 - "$dir/deps.dot" <<'PY'
import re, sys
dot = open(sys.argv[1]).read()
order = ["base", "constraints", "engine", "replays", "devices", "glad", "render", "game", "study", "cli", "steadyhand"]
names = {}
for node, label in re.findall(r'"(node\d+)" \[ label = "([^"\\]+)', dot):
    short = "steadyhand" if label == "steadyhand" else label.removeprefix("steadyhand_")
    if short in order:
        names[node] = short
up = 0
for a, b in sorted(set(re.findall(r'"(node\d+)" -> "(node\d+)"', dot))):
    if a in names and b in names:
        bad = order.index(names[b]) >= order.index(names[a])
        up += bad
        print(f"{names[a]} -> {names[b]}" + ("   UPWARD" if bad else ""))
sys.exit(1 if up else 0)
PY
