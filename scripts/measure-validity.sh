#!/bin/sh
# The validity rule's measurement (docs/formats.md#the-validity-rule-measured): missed deadlines
# injected at the paper.toml threshold (0.02 %) and at 2x and 5x it, against none, for the paper's
# methods and a population's participants, the metrics' change against their between-run SD.
#   scripts/measure-validity.sh [BUILD_DIR] [measure_validity options: --participants N --population FILE ...]
set -eu
build=${1:-build/release}
[ $# -gt 0 ] && shift
exec "$build/bin/measure_validity" --rates 0.02,0.04,0.1 "$@"
