#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (build-fuzz/,
# -DCGDA_FUZZ=ON: everything instrumented, AddressSanitizer and
# UndefinedBehaviorSanitizer on) and fuzzes each in turn, starting from its
# seed corpus (tests/fuzz/corpus/<target>), N seconds in total shared
# equally. Exits non-zero on the first crash, leak or timeout, printing the
# input that reproduces it. Usage:
#   scripts/fuzz.sh --seconds N [--only TARGET]...
# New inputs that reach new code go to build-fuzz/corpus/<target> (kept
# between runs, never committed); a crash's input to build-fuzz/crashes/.
# A crash, once fixed, becomes a regression test: copy its input to
# tests/fuzz/regressions/<target>/ (ctest replays it: fuzz.replay.<target>).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=""
only=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="${2:-}"; shift 2 ;;
    --only) only+=("${2:-}"); shift 2 ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (expected --seconds N [--only TARGET])" >&2; exit 2 ;;
  esac
done
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "fuzz.sh: expected --seconds N with N a whole number >= 1, found '${seconds}'" >&2
  exit 2
fi
targets=(config demonstration action_model urdf world cdr deep)
[ ${#only[@]} -gt 0 ] && targets=("${only[@]}")
build=${CGDA_FUZZ_DIR:-build-fuzz}
jobs=${CGDA_JOBS:-2}

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The `fuzz` preset (CMakePresets.json): clang, CGDA_FUZZ=ON, no tests.
cmake --preset fuzz -B "$build" "${launcher[@]}" >/dev/null
cmake --build "$build" -j"$jobs" --target "${targets[@]/#/fuzz_}"

# As in scripts/sanitize.sh: Fast DDS 2.9.1's known new-delete-type-mismatch
# report in RTPSReader's destructor is Fast DDS's, and the one check off.
export ASAN_OPTIONS="new_delete_type_mismatch=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Leaks inside urdfdom (tests/fuzz/lsan.supp says which and why).
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0"
each=$(( seconds / ${#targets[@]} ))
[ "$each" -lt 1 ] && each=1
mkdir -p "$build/crashes"
status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"
  mkdir -p "$corpus"
  log="$build/fuzz-$t.log"
  echo "fuzz.sh: $t for ${each} s (log: $log)"
  # -rss_limit_mb: a reader that allocates without bound is a finding;
  # -timeout: so is one input that takes more than 10 s.
  if ! "$build/bin/fuzz_$t" -max_total_time="$each" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
       -print_final_stats=1 -artifact_prefix="$build/crashes/$t-" \
       "$corpus" "tests/fuzz/corpus/$t" >"$log" 2>&1; then
    status=1
    echo "fuzz.sh: $t FAILED; the end of its log:" >&2
    tail -n 40 "$log" >&2
    grep -h "Test unit written to" "$log" | sed "s/.*Test unit written to /fuzz.sh: reproduce with: $build\/bin\/fuzz_$t /" >&2 || true
    break
  fi
  grep -h "stat::number_of_executed_units\|cov:" "$log" | tail -n 2 | sed "s/^/fuzz.sh: $t: /"
done
exit $status
