#!/usr/bin/env bash
# Installs what is missing, builds the release preset and runs the main job.
# Until the game window exists this is the constraint demo: the bundled trajectory through DFC6
# (and, once the engine is in, one headless session).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target steadyhand
out="${TMPDIR:-/tmp}/steadyhand-demo-wrench.csv"
build/release/bin/steadyhand trace --method DFC6 --input assets/trajectories/demo_poses.csv --output "$out"
