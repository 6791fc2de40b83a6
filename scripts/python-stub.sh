#!/usr/bin/env bash
# Regenerates the Python module's stub (python/steadyhand/_steadyhand.pyi) with mypy's stubgen from
# the module built with the given preset (default: release), with the one fix-up of
# scripts/python_stub_fixup.py, then checks it with stubtest.
set -euo pipefail
cd "$(dirname "$0")/.."
preset="${1:-release}"
cmake --build --preset "$preset" --target steadyhand_python
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
export PYTHONPATH="build/$preset/python" MYPYPATH="build/$preset/python" MYPY_CACHE_DIR="$tmp/cache"
/usr/bin/python3 -c "from mypy.stubgen import main; main()" -p steadyhand._steadyhand -o "$tmp"
scripts/python_stub_fixup.py "$tmp/steadyhand/_steadyhand.pyi"
cp "$tmp/steadyhand/_steadyhand.pyi" python/steadyhand/_steadyhand.pyi
cmake --build --preset "$preset" --target steadyhand_python
/usr/bin/python3 -c "import sys; from mypy.stubtest import main; sys.exit(main())" steadyhand._steadyhand --allowlist python/stubtest-allowlist.txt
