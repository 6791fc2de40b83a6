#!/usr/bin/env bash
# Re-records the golden replays in replays/golden/ and their expected metrics replays/expected/<name>.json
# from the current build. Run it only when the simulation changes on purpose: the review then shows
# the change as changed expected metrics (and changed binary recordings).
#   scripts/bless-replays.sh [path/to/steadyhand]     (default build/release/bin/steadyhand)
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/bin/steadyhand}"
# name           device           pathway method seed
goldens=(
  "follower-p1-UC       follower        1 UC    1"
  "follower-p2-DFC3T    follower        2 DFC3T 2"
  "follower-p3-DFC3R    follower        3 DFC3R 3"
  "follower-p4-FC6      follower        4 FC6   4"
  "follower-p5-DFC6     follower        5 DFC6  5"
  "handle-p6-UC         handle-follower 6 UC    6"
  "handle-p1-DFC3T      handle-follower 1 DFC3T 7"
  "handle-p2-DFC3R      handle-follower 2 DFC3R 8"
  "handle-p3-FC6        handle-follower 3 FC6   9"
  "handle-p4-DFC6       handle-follower 4 DFC6  10"
  "scripted-p5-DFC6     scripted        5 DFC6  11"
  "scripted-p1-UC       scripted        1 UC    12"
  "scripted-p2-FC6      scripted        2 FC6   13"
)
mkdir -p replays/golden replays/expected
for g in "${goldens[@]}"; do
  read -r name device pathway method seed <<<"$g"
  rm -f "replays/golden/$name.shreplay" "replays/golden/$name.shreplay.partial"
  "$bin" record --device "$device" --pathway "$pathway" --method "$method" --seed "$seed" --duration 3 \
    --out "replays/golden/$name.shreplay" >/dev/null
  "$bin" replay "replays/golden/$name.shreplay" --json >"replays/expected/$name.json"
done
echo "blessed ${#goldens[@]} golden replays in replays/golden/ with $bin"
