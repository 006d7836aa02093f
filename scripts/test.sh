#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds with -Werror, runs every test, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build of the same suite. The tests that ctest
# skipped (exit 77: a fuzz target without clang++ or libFuzzer, the Python tests without
# pybind11) are listed at the end. scripts/install-deps.sh installs all of that, so a skip in
# the ci stage fails the run unless RKSE_ALLOW_SKIPS=1.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)
start=$SECONDS
stage() { echo "[test.sh] $1 at +$((SECONDS - start)) s" >&2; }
skipped=()  # "stage: test"
# ctest with its output on the terminal; the names of the tests it reports ***Skipped are kept.
run_ctest() {
  local name=$1 log rc=0
  shift
  log=$(mktemp)
  ctest "$@" 2>&1 | tee "$log" || rc=$?
  while read -r t; do skipped+=("$name: $t"); done < <(sed -n 's/.*Test *#[0-9]*: \([^ ]*\) .*\*\*\*Skipped.*/\1/p' "$log")
  rm -f "$log"
  return "$rc"
}
summary() {
  local rc=$?
  if ((${#skipped[@]})); then
    echo "[test.sh] SKIPPED, not run (${#skipped[@]}; ctest -V -R NAME says why):" >&2
    printf '[test.sh]   %s\n' "${skipped[@]}" >&2
  fi
  exit "$rc"
}
trap summary EXIT
stage "ci build"
cmake --preset ci >/dev/null
cmake --build --preset ci -j"$jobs"
stage "ci tests"
run_ctest ci --preset ci -j"$jobs"
ci_skips=${#skipped[@]}
if ((ci_skips)) && [ "${RKSE_ALLOW_SKIPS:-0}" != 1 ]; then
  echo "[test.sh] error: $ci_skips test(s) skipped in the ci stage although scripts/install-deps.sh installs what they need (RKSE_ALLOW_SKIPS=1 to accept)" >&2
  exit 1
fi
if [ "${RKSE_SKIP_ASAN:-0}" != 1 ]; then
  stage "asan build"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j"$jobs"
  stage "asan tests"
  run_ctest asan --preset asan -j"$jobs" -LE slow
fi
stage "done"
