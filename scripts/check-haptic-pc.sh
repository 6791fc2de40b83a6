#!/bin/sh
# Is this PC fit for a protocol's validity limit on missed deadlines (docs/formats.md, "Is a PC fit
# for the limit?")? Alternates, ROUNDS times, 30 s of the haptic thread alone
# (`steadyhand bench-loop`, SCHED_FIFO, its 500 us spin) and 30 s of cyclictest (rt-tests, the
# standard wake-up latency tool: a 1 kHz SCHED_FIFO timer thread, no spin), and prints each one's
# share of periods missed (cyclictest: woken 500 us or more late, which the spin cannot absorb)
# against LIMIT %. Needs root (or CAP_SYS_NICE) for SCHED_FIFO; cyclictest is `apt-get install
# rt-tests`. Run it with nothing else running, as a session would.
#   scripts/check-haptic-pc.sh BIN [ROUNDS (3)] [LIMIT % (0.02, paper.toml's)]
set -eu
[ $# -ge 1 ] || { echo "usage: check-haptic-pc.sh BIN [ROUNDS (3)] [LIMIT % (0.02)]" >&2; exit 2; }
bin=$1; rounds=${2:-3}; limit=${3:-0.02}
case $rounds in '' | *[!0-9]* | 0) echo "check-haptic-pc.sh: ROUNDS '$rounds': must be a whole number >= 1" >&2; exit 2 ;; esac
awk -v l="$limit" 'BEGIN { exit !(l ~ /^[0-9]*\.?[0-9]+$/) }' || { echo "check-haptic-pc.sh: LIMIT '$limit': must be a percentage such as 0.02" >&2; exit 2; }
[ -x "$bin" ] || { echo "check-haptic-pc.sh: $bin: not an executable" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "check-haptic-pc.sh: cyclictest not found (apt-get install rt-tests)" >&2; exit 2; }
hist=$(mktemp); trap 'rm -f "$hist"' EXIT
over=0; i=1
while [ "$i" -le "$rounds" ]; do
  b=$("$bin" bench-loop --seconds 30 2>&1 | sed -n 's/^bench-loop: missed deadlines [0-9]* (\([0-9.]*\) %).*/\1/p')
  [ -n "$b" ] || { echo "check-haptic-pc.sh: $bin bench-loop printed no missed-deadline line" >&2; exit 2; }
  cyclictest -m -p80 -i1000 -D30 -q -t1 -h2000 > "$hist" 2>&1 ||
    { echo "check-haptic-pc.sh: cyclictest failed: $(tail -n 1 "$hist")" >&2; exit 2; }
  c=$(awk '!/^#/ && NF >= 2 { n += $2; if ($1 >= 500) late += $2 }
           /^# Histogram Overflows:/ { late += $4 + 0; n += $4 + 0 }
           END { printf "%.4f", n ? 100 * late / n : 0 }' "$hist")
  m=$(sed -n 's/^# Max Latencies: *0*\([0-9]*\).*/\1/p' "$hist")
  echo "round $i: bench-loop missed $b %, cyclictest late >= 500 us $c % (max ${m:-?} us), limit $limit %"
  for v in "$b" "$c"; do awk -v v="$v" -v l="$limit" 'BEGIN { exit !(v > l) }' && over=$((over + 1)); done
  i=$((i + 1))
done
if [ "$over" -eq 0 ]; then echo "check-haptic-pc.sh: fit: every 30 s under $limit %"
else echo "check-haptic-pc.sh: not fit: $over of $((2 * rounds)) measurements over $limit % (runs will be re-run and cells degraded)"; fi
