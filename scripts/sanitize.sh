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

# -O1 keeps the suite fast enough to run whole; -g1 gives file:line in
# reports; frame pointers give full stacks. NDEBUG as in the Release build
# the tests are written for.
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -O1 -g1 -DNDEBUG"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# Warnings are not errors here: GCC's manual warns that the sanitizers raise
# false positives, above all -Wmaybe-uninitialized (std::regex's
# std::function under -O1 here), and recommends against -Werror with them.
# The Release build of the README's test command keeps -Werror.
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCGDA_WERROR=OFF \
  "-DCMAKE_CXX_FLAGS_RELEASE=$flags" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_MODULE_LINKER_FLAGS=-fsanitize=address,undefined" "${launcher[@]}"
cmake --build "$build" -j"$jobs"

# new_delete_type_mismatch=0: Fast DDS 2.9.1 (Debian 12) deletes its
# RTPSReader through a base pointer whose size differs, in RTPSReader's
# destructor; that known report is in Fast DDS, not here, and is the only
# check turned off.
export ASAN_OPTIONS="new_delete_type_mismatch=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 1500 "$@"
