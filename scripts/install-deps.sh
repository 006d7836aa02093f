#!/usr/bin/env bash
# Installs the Debian packages rkse needs (only those missing). Runs as root on the project's
# machines; uses sudo only where it exists and is needed.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libeigen3-dev           # design-time linear algebra
  libgtest-dev googletest # unit tests
  libbenchmark-dev        # benchmarks
  libtomlplusplus-dev     # scenario files
  libcli11-dev            # command line
  nlohmann-json3-dev      # JSON output
  python3 python3-matplotlib python3-numpy  # figures (/usr/bin/python3)
  python3-dev pybind11-dev python3-pybind11 python3-pytest  # the Python module rkse and its tests
  clang libclang-rt-dev   # the libFuzzer runs (tests/fuzz): clang++ and libclang_rt.fuzzer (libclang-rt-14-dev)
  valgrind                # callgrind instruction counts
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm  # Cortex-M4F target tests (ctest -L target)
)
missing=()
for p in "${packages[@]}"; do
  [[ $p == \#* ]] && continue
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
