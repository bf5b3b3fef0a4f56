#!/usr/bin/env bash
# .ci/run must fail as soon as any stage fails, and run every stage when all
# succeed: a copy of it runs against stand-in stages (scripts that record that
# they ran and exit with a chosen code) and a stand-in ctest on PATH.
set -euo pipefail
source_root=$(cd "$(dirname "$0")/../.." && pwd)
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
mkdir -p "$scratch/.ci" "$scratch/bin"
cp "$source_root/.ci/run" "$scratch/.ci/run"
# A stand-in stage records that it ran (ran_NAME, NAME = the script and its
# argument: sanitize-build) and exits with $FAIL_NAME (- written _); with
# $HANG_NAME it ignores TERM and hangs (exec: the process timeout signals is
# the one that ignores it).
for stage in setup reports mutation sanitize fuzz; do
  cat > "$scratch/.ci/$stage" <<STAGE
#!/usr/bin/env bash
name=$stage\${1:+-\$1}
var=\${name//-/_}
touch "$scratch/ran_\$name"
fail=FAIL_\$var hang=HANG_\$var
[ -n "\${!hang:-}" ] && { trap "" TERM; exec sleep 600; }
exit "\${!fail:-0}"
STAGE
done
printf '#!/usr/bin/env bash\ntouch "%s/ran_tests"\nexit "${FAIL_tests:-0}"\n' "$scratch" > "$scratch/bin/ctest"
chmod +x "$scratch/bin/ctest"

# expect FAILING_STAGE STAGES_THAT_MUST_HAVE_RUN...
expect() {
  local failing=$1
  shift
  rm -f "$scratch"/ran_*
  local code=0
  env "FAIL_$failing=1" PATH="$scratch/bin:$PATH" bash "$scratch/.ci/run" > /dev/null 2>&1 || code=$?
  if [ "$failing" = none ]; then
    [ "$code" -eq 0 ] || { echo "all stages pass but .ci/run exited $code" >&2; exit 1; }
  else
    [ "$code" -ne 0 ] || { echo "stage $failing failed but .ci/run exited 0" >&2; exit 1; }
  fi
  local ran
  ran=$(cd "$scratch" && ls ran_* 2> /dev/null | sed 's/^ran_//' | sort | tr '\n' ' ')
  local want
  want=$(printf '%s\n' "$@" | sort | tr '\n' ' ')
  [ "$ran" = "$want" ] || { echo "stage $failing failing: ran '$ran', expected '$want'" >&2; exit 1; }
}
expect setup setup
expect tests setup tests
expect reports setup tests reports
expect mutation setup tests reports mutation
expect sanitize_build setup tests reports mutation sanitize-build
expect sanitize_test setup tests reports mutation sanitize-build sanitize-test
expect fuzz setup tests reports mutation sanitize-build sanitize-test fuzz
expect none setup tests reports mutation sanitize-build sanitize-test fuzz

# A stage that ignores TERM is killed after its limit plus the grace time, and
# the run fails there: limits read in seconds (reports: 6 s), KILL 1 s later.
start=$SECONDS
rm -f "$scratch"/ran_*
code=0
HANG_reports=1 ENRICH_CI_LIMIT_UNIT=s ENRICH_CI_KILL_AFTER=1 PATH="$scratch/bin:$PATH" \
  bash "$scratch/.ci/run" > /dev/null 2>&1 || code=$?
elapsed=$((SECONDS - start))
[ "$code" -ne 0 ] || { echo "a hung stage did not fail .ci/run" >&2; exit 1; }
[ "$elapsed" -lt 60 ] || { echo "a stage ignoring TERM ran ${elapsed} s past its 6 s limit" >&2; exit 1; }
[ ! -e "$scratch/ran_mutation" ] || { echo "the stages after a hung one ran" >&2; exit 1; }
echo ".ci/run stops at the first failing stage, and kills a stage that ignores TERM (${elapsed} s)"
