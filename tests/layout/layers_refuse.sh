#!/usr/bin/env bash
# tests/layout/layers.py must fail on a copy of lib/ with an include that runs
# up a layer, one between studies, one not written from lib/'s root and a
# file at lib/'s root, naming each (ctest layout_layers_refuse).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
py=${1:-python3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r "$root/lib" "$tmp/lib"
echo '#include "checks/context.hpp"' >> "$tmp/lib/audit/audit_points.hpp"
echo '#include "eval/eval_json.hpp"' >> "$tmp/lib/core/phases.hpp"
echo '#include "scalar.hpp"' >> "$tmp/lib/model/window.hpp"
touch "$tmp/lib/stray.hpp"
if "$py" "$root/tests/layout/layers.py" "$tmp" 2> "$tmp/err"; then
  echo "layers.py passed a lib/ with four violations" >&2; exit 1
fi
for want in "audit/ includes checks/context.hpp, another study" "core/ includes eval/eval_json.hpp, a layer above it" \
            '#include "scalar.hpp" is not a path from lib/' "lib/stray.hpp: a file at lib/'s root"; do
  grep -qF "$want" "$tmp/err" || { echo "layers.py did not report: $want" >&2; cat "$tmp/err" >&2; exit 1; }
done
echo "layers.py refuses all four"
