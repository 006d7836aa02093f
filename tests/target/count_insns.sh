#!/usr/bin/env bash
# Instructions per step on the target, counted from the image: runs the bench image
# (tests/target/firmware/bench.c) under QEMU with one guest instruction per translation block
# (-singlestep) and logs every block executed (-d exec,nochain), then counts the instructions
# between the rkse_bench_begin/rkse_bench_end markers of its four windows:
#   servo step = (window 1 - window 2) / N + 2,   RKSE step = (window 3 - window 4) / N + 2
# (+2: the empty function's own movs/bx, which windows 2 and 4 execute instead of the step).
# usage: count_insns.sh QEMU BENCH_ELF N [MAX_SERVO_INSNS]  -- exits 1 if the servo step exceeds MAX.
set -euo pipefail
qemu=$1 elf=$2 n=$3 max=${4:-0}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$qemu" -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -singlestep -d exec,nochain -D "$log" -kernel "$elf"
awk -v n="$n" -v max="$max" '
  /^Trace / {
    sym = $NF
    if (sym == "rkse_bench_begin") { if (!inside) { inside = 1; w++; c[w] = 0 } next }
    if (sym == "rkse_bench_end") { inside = 0; next }
    if (inside) c[w]++
  }
  END {
    if (w != 4) { print "count_insns: expected 4 marker windows, found " w; exit 1 }
    servo = (c[1] - c[2]) / n + 2
    rkse = (c[3] - c[4]) / n + 2
    printf "windows: %d %d %d %d instructions over %d steps each\n", c[1], c[2], c[3], c[4], n
    printf "instructions per rkse_f_servo_step (Exp A, N = 1): %.1f\n", servo
    printf "instructions per rkse_f_estimator_step (RKSE): %.1f\n", rkse
    if (max > 0 && servo >= max) { printf "FAIL: servo step %.1f >= bound %d\n", servo, max; exit 1 }
    if (max > 0) printf "within the bound of %d instructions per composed step\n", max
  }' "$log"
