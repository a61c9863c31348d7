#!/usr/bin/env bash
# Builds the project and its tests with AddressSanitizer and
# UndefinedBehaviorSanitizer (GCC) in build-asan/ and runs the whole ctest
# suite there. Any report fails the run: ASan aborts on its first error, and
# UBSan is told to halt as well. Usage: scripts/sanitize.sh [ctest args...]
#   CGDA_ASAN_DIR   the build folder (default: build-asan)
#   CGDA_JOBS       parallel build and test jobs (default: 2)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${CGDA_ASAN_DIR:-build-asan}
jobs=${CGDA_JOBS:-2}

# The flags are the `asan` preset's (CMakePresets.json): -O1 keeps the
# suite fast enough to run whole, -g1 gives file:line in reports, frame
# pointers give full stacks, NDEBUG as in the Release build the tests are
# written for. Warnings are not errors there: GCC's manual warns that the
# sanitizers raise false positives, above all -Wmaybe-uninitialized
# (std::regex's std::function under -O1 here), and recommends against
# -Werror with them. The Release build of the README's test command keeps
# -Werror.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake --preset asan -B "$build" "${launcher[@]}"
cmake --build "$build" -j"$jobs"

# new_delete_type_mismatch=0: Fast DDS 2.9.1 (Debian 12) deletes its
# RTPSReader through a base pointer whose size differs, in RTPSReader's
# destructor; that known report is in Fast DDS, not here, and is the only
# ASan check turned off. intercept_tls_get_addr=0 turns no check off: it
# stops ASan tracking dynamic TLS blocks for LeakSanitizer, whose tracer in
# GCC 12's libsanitizer otherwise walks the block of a plugin that
# PluginLoader has already unloaded and crashes at exit ("Tracer caught
# signal 11", PluginLoaderTest.MissingDescribeIsRejected under ctest). The
# blocks stay reachable through the thread's own TLS, which is scanned.
export ASAN_OPTIONS="new_delete_type_mismatch=0:intercept_tls_get_addr=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Leaks inside Fast DDS's security plugins and OpenSSL (the file says which).
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitize/lsan.supp:print_suppressions=0"
# tests/sdk builds the plugin template against the installed (sanitized)
# package: a program that loads sanitized libraries is built the same way.
export CXXFLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer"
export LDFLAGS="-fsanitize=address,undefined"

# A case that fails is run once more: the suite's timings are loose enough
# for the sanitizers' slowdown on an idle machine, not always on a loaded
# one. A second chance never hides a finding: every sanitizer report in any
# attempt fails the run.
status=0
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 1500 --repeat until-pass:2 "$@" || status=$?
log="$build/Testing/Temporary/LastTest.log"
if grep -nE "ERROR: (AddressSanitizer|LeakSanitizer)|: runtime error: " "$log" >"$build/sanitizer-reports.txt"; then
  echo "sanitize.sh: sanitizer reports in the suite's output ($log):" >&2
  head -n 20 "$build/sanitizer-reports.txt" >&2
  status=1
fi
if grep -q "has encountered a fatal error\|Tracer caught signal" "$log"; then
  echo "sanitize.sh: note: LeakSanitizer's tracer failed in some attempt (not a finding; the case was re-run):" >&2
  grep -n "Tracer caught signal" "$log" | head -n 5 >&2
fi
exit "$status"
