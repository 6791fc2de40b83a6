#!/bin/sh
# Mean and standard deviation of the section IV metrics of the default scripted-participant
# population, per method, over participants 0..P-1 × pathways 1..6 (one `steadyhand participant`
# run each). Calibration uses the UC row only; the other rows are the model's predictions.
# Usage: scripts/participant_calibration.sh BIN [PARTICIPANTS=7] [SEED=1] [METHODS="UC DFC3T DFC3R FC6 DFC6"] [JOBS=2]
set -eu
bin=$1
np=${2:-7}
seed=${3:-1}
methods=${4:-"UC DFC3T DFC3R FC6 DFC6"}
jobs=${5:-2}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for m in $methods; do
  for pw in 1 2 3 4 5 6; do
    i=0
    while [ "$i" -lt "$np" ]; do
      echo "$m $pw $i"
      i=$((i + 1))
    done
  done
done | xargs -P "$jobs" -L 1 sh -c '"$0" participant --pathway "$2" --method "$1" --seed '"$seed"' --participant "$3" --json > '"$tmp"'/"$1-$2-$3".json' "$bin"
python3 - "$tmp" $methods <<'PY'
import json, os, statistics as st, sys
d = sys.argv[1]
print(f"{'method':6} {'n':>3} {'sep mean':>9} {'sep sd':>7} {'contact %':>9} {'sd':>6} {'power mW':>9} {'completed':>9} {'time s':>7}")
for m in sys.argv[2:]:
    rs = [json.load(open(os.path.join(d, f))) for f in sorted(os.listdir(d)) if f.startswith(m + "-")]
    sep = [r["mean_separation_mm"] for r in rs]; con = [r["contact_percent"] for r in rs]
    done = [r for r in rs if r["completed"]]
    t = st.mean([r["completion_s"] for r in done]) if done else float("nan")
    print(f"{m:6} {len(rs):3d} {st.mean(sep):9.3f} {st.stdev(sep):7.3f} {st.mean(con):9.1f} {st.stdev(con):6.1f} "
          f"{st.mean(r['mean_power_mW'] for r in rs):9.3f} {len(done):4d}/{len(rs):<4d} {t:7.1f}")
PY
