#!/usr/bin/env bash
# Installs what is missing, checks the C++ formatting (.clang-format), builds with the given preset
# (default: ci) and runs the whole CTest suite.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-ci}"
scripts/install-deps.sh
scripts/check-format.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset" -j "$(nproc)"
