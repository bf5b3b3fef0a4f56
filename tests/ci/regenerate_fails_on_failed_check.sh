#!/usr/bin/env bash
# data/reports/regenerate must fail when a command it runs reports a failed
# check (exit 1), even when the text it printed matches the committed report:
# a stand-in enrich prints the committed suite report and exits 1.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
printf '#!/bin/sh\ncat "%s/data/reports/suite/suite.txt"\nexit "${STAND_IN_EXIT:-1}"\n' "$root" > "$scratch/enrich"
chmod +x "$scratch/enrich"
code=0
ENRICH="$scratch/enrich" bash "$root/data/reports/regenerate" --check suite 2> "$scratch/err" || code=$?
cat "$scratch/err" >&2
[ "$code" -eq 1 ] || { echo "regenerate --check passed over a failed check (exit $code)" >&2; exit 1; }
grep -q "^regenerate: a check failed: $scratch/enrich run data/scenes/" "$scratch/err" ||
  { echo "regenerate did not name the failed command" >&2; exit 1; }
# The same text with exit 0 is current; exit 3 (a write failure) stops at once with that code.
STAND_IN_EXIT=0 ENRICH="$scratch/enrich" bash "$root/data/reports/regenerate" --check suite 2> /dev/null
code=0
STAND_IN_EXIT=3 ENRICH="$scratch/enrich" bash "$root/data/reports/regenerate" --check suite 2> /dev/null || code=$?
[ "$code" -eq 3 ] || { echo "regenerate went on after exit 3 (exit $code)" >&2; exit 1; }
echo "regenerate fails on a failed check and names the command"
