#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds with -Werror, runs every test, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)
start=$SECONDS
stage() { echo "[test.sh] $1 at +$((SECONDS - start)) s" >&2; }
stage "ci build"
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
stage "ci tests"
ctest --preset ci -j"$jobs"
if [ "${RKSE_SKIP_ASAN:-0}" != 1 ]; then
  stage "asan build"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j"$jobs"
  stage "asan tests"
  ctest --preset asan -j"$jobs" -LE slow
fi
stage "done"
