#!/usr/bin/env bash
# Instructions per estimator step, counted by callgrind (repeatable, unlike timings):
# (Ir of run_steps with the estimator - Ir with a do-nothing estimator) / 1e6 steps; a bank
# "bank_<sse|rkse|kkf>_<N>" does N estimator-steps per sample, so its figure is divided by N.
# Valgrind has no AVX-512: under it a bank runs its AVX2 copy. "sim" is the simulator's plant +
# sensors at one 1 us step (BM_SimPlantSensors' loop), counted whole.
# Usage: scripts/callgrind-steps.sh [build-dir] [estimator ...]   (estimators: registry names,
# rkse_guarded*, servo_*, bank_*, sim; none given: every registry row on the benchmarks' surface)
set -euo pipefail
build=${1:-build}
shift || true
names=("$@")
bin="$build/bin/rkse_callgrind_steps"
# Default: every registry row on the benchmarks' surface (rkse_callgrind_steps --list).
((${#names[@]})) || mapfile -t names < <("$bin" --list)
tmp=$(mktemp -d)
count() {
  valgrind --tool=callgrind --toggle-collect='*run_steps*' --callgrind-out-file="$tmp/$1.out" "$bin" "$1" >/dev/null 2>&1
  callgrind_annotate "$tmp/$1.out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1; exit}'
}
base=$(count none)
printf 'estimator instructions_per_step\n'
for n in "${names[@]}"; do
  ir=$(count "$n")
  lanes=1 b=$base
  [[ $n =~ ^bank_.*_([0-9]+)$ ]] && lanes=${BASH_REMATCH[1]}
  [[ $n == sim ]] && b=0
  awk -v a="$ir" -v b="$b" -v n="$n" -v l="$lanes" 'BEGIN { printf "%s %.2f\n", n, (a - b) / 1e6 / l }'
done
rm -rf "$tmp"
