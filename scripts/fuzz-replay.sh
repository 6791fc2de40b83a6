#!/usr/bin/env bash
# Fuzzes the replay reader with libFuzzer for a bounded time on a seed corpus made of the golden
# replays and their truncations. Builds in its own folder with clang (ASan + UBSan + fuzzer).
#   scripts/fuzz-replay.sh [SECONDS (default 30)] [BUILD_DIR (default build/fuzz)]
# A crash leaves crash-* in the build folder: turn it into a test in tests/engine.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
dir="${2:-build/fuzz}"
cmake -S . -B "$dir" -G Ninja -DSTEADYHAND_PYTHON=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined" -DSTEADYHAND_FUZZ=ON \
  -DSTEADYHAND_BUILD_BENCH=OFF >/dev/null
cmake --build "$dir" -j2 --target fuzz_replay_reader
corpus="$dir/fuzz-corpus"
rm -rf "$corpus"
mkdir -p "$corpus"
for g in replays/golden/*.shreplay; do
  n=$(basename "$g" .shreplay)
  size=$(stat -c %s "$g")
  cp "$g" "$corpus/$n"
  for cut in 30 36 200 1300 $((size / 3)) $((size / 2)) $((size - 41)) $((size - 1)); do
    [ "$cut" -gt 0 ] && [ "$cut" -lt "$size" ] && head -c "$cut" "$g" >"$corpus/$n.cut$cut"
  done
done
cd "$dir"
./bin/fuzz_replay_reader -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=200000 \
  -print_final_stats=1 fuzz-corpus
