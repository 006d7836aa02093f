#!/usr/bin/env bash
# Instructions per step on the target, counted from the image: runs the bench image
# (tests/target/firmware/bench.c) under QEMU with one guest instruction per translation block
# (-singlestep -d exec,nochain) and logs every block executed (-d exec,nochain), then counts the
# instructions between the rkse_bench_begin/rkse_bench_end markers. The windows come in pairs, the
# call over N samples and the same loop calling an empty function; the image prints each pair's
# label ("bench window 1: rkse_f_servo_step ...") and
#   instructions per call = (first window - second window) / N + 2
# (+2: the empty function's own movs/bx, which the second window executes instead of the call).
# Pair 1 is the composed servo step, whose count is bounded.
# usage: count_insns.sh QEMU BENCH_ELF N [MAX_SERVO_INSNS]  -- exits 1 if the servo step exceeds MAX.
set -euo pipefail
qemu=$1 elf=$2 n=$3 max=${4:-0}
log=$(mktemp) out=$(mktemp)
trap 'rm -f "$log" "$out"' EXIT
"$qemu" -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -singlestep -d exec,nochain -D "$log" -kernel "$elf" >"$out" 2>&1
awk -v n="$n" -v max="$max" '
  FILENAME == ARGV[1] {
    if ($1 == "bench" && $2 == "window") { i = $3; sub(":", "", i); l = $0; sub(/^bench window [0-9]+: /, "", l); label[i] = l }
    next
  }
  /^Trace / {
    sym = $NF
    if (sym == "rkse_bench_begin") { if (!inside) { inside = 1; w++; c[w] = 0 } next }
    if (sym == "rkse_bench_end") { inside = 0; next }
    if (inside) c[w]++
  }
  END {
    pairs = w / 2
    if (w < 2 || w % 2 != 0 || !(pairs in label)) { print "count_insns: expected labelled pairs of marker windows, found " w " windows"; exit 1 }
    for (p = 1; p <= pairs; ++p) {
      x = (c[2 * p - 1] - c[2 * p]) / n + 2
      if (p == 1) servo = x
      printf "instructions per %s: %.1f\n", label[p], x
    }
    if (max > 0 && servo >= max) { printf "FAIL: servo step %.1f >= bound %d\n", servo, max; exit 1 }
    if (max > 0) printf "within the bound of %d instructions per composed step\n", max
  }' "$out" "$log"
