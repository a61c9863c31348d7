#!/usr/bin/env bash
# Runs a set of ctest cases N times in a row while every core is kept busy,
# and says how many rounds passed: for the cases whose outcome must not
# depend on timing (the DDS world runs count motor executions by number).
# The load is one busy loop a core, started here and killed on exit, so
# that nothing outlives the script.
#
# Usage: scripts/repeat-under-load.sh [-n ROUNDS] [-R REGEX] [-b BUILD_DIR]
#   defaults: -n 20 -R 'CgdaWorld|WorldServer' -b build
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=20
regex='CgdaWorld|WorldServer'
build=build
while getopts "n:R:b:h" opt; do
  case $opt in
    n) rounds=$OPTARG ;;
    R) regex=$OPTARG ;;
    b) build=$OPTARG ;;
    h) sed -n '2,10p' "$0"; exit 0 ;;
    *) exit 2 ;;
  esac
done
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "repeat-under-load.sh: -n: expected a positive integer, found '$rounds'" >&2; exit 2; }
[ -d "$build" ] || { echo "repeat-under-load.sh: -b: no build folder '$build' (build first)" >&2; exit 2; }

load=()
stop_load() { [ ${#load[@]} -eq 0 ] || kill "${load[@]}" 2>/dev/null || true; }
trap stop_load EXIT
for _ in $(seq "$(nproc)"); do
  (while :; do :; done) &
  load+=($!)
done

log=$(mktemp -d)/rounds
mkdir -p "$log"
passed=0
for r in $(seq "$rounds"); do
  if ctest --test-dir "$build" -R "$regex" -j2 --output-on-failure > "$log/$r.txt" 2>&1; then
    passed=$((passed + 1))
    echo "round $r/$rounds: passed ($(grep -o 'tests passed.*' "$log/$r.txt" || true))"
  else
    echo "round $r/$rounds: FAILED (log: $log/$r.txt)"
    grep -E '^ *[0-9]+ - |Failed|\*\*\*' "$log/$r.txt" | head -5 || true
  fi
done
echo "repeat-under-load: $passed of $rounds rounds passed, '$regex', $(nproc) cores loaded"
[ "$passed" -eq "$rounds" ]
