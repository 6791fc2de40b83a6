#!/usr/bin/env bash
# Installs what is missing, builds the release preset and runs the main job: `steadyhand play`.
# With a display it opens the game window; on a server it says so and runs the headless demo
# (one round played, a PNG snapshot written, the metrics printed).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target steadyhand
build/release/bin/steadyhand play "$@"
