#!/usr/bin/env bash
# Installs every build and test dependency from Debian 12 packages (run as root).
# Quiet and idempotent: packages already present are skipped by apt.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  libeigen3-dev libsimbody-dev liburdfdom-dev libopencv-dev
  libboost-dev libboost-filesystem-dev libtomlplusplus-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev libtbb-dev libssl-dev
  libgtest-dev libgmock-dev libbenchmark-dev iproute2 util-linux
  cyclonedds-tools cyclonedds-dev
  openssl
  # cgda-experiment's MPI path (runs spread over the ranks of mpirun).
  libopenmpi-dev openmpi-bin
  # scripts/fuzz.sh: clang++ and libFuzzer with its sanitizer runtimes
  # (libclang_rt.fuzzer and .asan are in libclang-rt-14-dev).
  clang clang-14 libclang-rt-14-dev
  # cgda-view: three.js for its page, and Chromium that tests the page.
  libjs-three chromium
  # cgda-jog's test drives it under tmux, as a person at a terminal would.
  tmux
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
