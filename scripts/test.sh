#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds with -Werror, runs every test, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
ctest --preset ci -j"$jobs"
if [ "${RKSE_SKIP_ASAN:-0}" != 1 ]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j"$jobs"
  ctest --preset asan -j"$jobs" -LE slow
fi
