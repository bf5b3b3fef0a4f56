#!/usr/bin/env bash
# Instructions per point of each benchmark side, counted by
# valgrind --tool=callgrind (repeatable on a loaded machine, unlike time):
# enrich-bench toggles collection around the timed bodies only, so setup is
# not counted (the command path's row, one converge level, counts its level
# set-up too: the scene instantiated, the sample built). Usage: verify/bench/callgrind.sh [enrich-bench] [double points]
# [mpfr points] [exact points]. Prints a Markdown table.
set -euo pipefail
bench=${1:-build/bin/enrich-bench}
nd=${2:-2000}
nm=${3:-50}
nx=${4:-5}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "| side | points | instructions per point |"
echo "|---|---:|---:|"
for side in m3_k0/double/baseline m3_k0/double/evaluate m3_k0/double/converge m3_k0/double/fast1 \
            m3_k2/double/baseline m3_k2/double/evaluate m3_k2/double/converge m3_k2/double/fast1 \
            m3_k0/mpfr:256/baseline m3_k0/mpfr:256/evaluate m3_k0/mpfr:256/fast1 \
            m3_k0/exact/baseline m3_k0/exact/evaluate m3_k0/exact/fast1; do
  case $side in */double/*) n=$nd ;; */mpfr*) n=$nm ;; *) n=$nx ;; esac
  # The command path (one converge level) samples ⌊n/64⌋ points in each of the 64 elements, and b.
  [[ $side == */converge ]] && n=$((n / 64 * 64 + 1))
  valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file="$out" \
    "$bench" --filter "^$side/" --points-double "$nd" --points-mpfr "$nm" --points-exact "$nx" \
    --repetitions 1 >/dev/null 2>&1
  ir=$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')
  echo "| $side | $n | $((ir / n)) |"
done
