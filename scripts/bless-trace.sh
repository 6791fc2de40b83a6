#!/usr/bin/env bash
# Re-writes the bundled expected trace outputs assets/trajectories/demo_wrench_<METHOD>.csv from the
# current build. Do this only when the constraint's numbers change on purpose; the independent
# Python reference (ctest -R reference_dfc) must still agree afterwards, and the diff is reviewed.
set -euo pipefail
cd "$(dirname "$0")/.."
bin="${1:-build/release/bin/steadyhand}"
for m in UC DFC3T DFC3R FC6 DFC6 DFC6C; do
  "$bin" trace --method "$m" --input assets/trajectories/demo_poses.csv --output "assets/trajectories/demo_wrench_$m.csv" >/dev/null
done
echo "blessed assets/trajectories/demo_wrench_{UC,DFC3T,DFC3R,FC6,DFC6,DFC6C}.csv with $bin"
