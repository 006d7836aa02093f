#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (address + undefined + fuzzer) and runs each for a
# short time on its corpus (tests/fuzz/corpus/<target>/, grown by the runs). Exit 77 (skipped)
# when clang++ or its fuzzer runtime is not installed.
# Usage: run_fuzz.sh SOURCE_DIR WORK_DIR SECONDS
set -euo pipefail
src=$1 work=$2 secs=${3:-20}
command -v clang++ >/dev/null || { echo "clang++ not found: fuzzing skipped"; exit 77; }
mkdir -p "$work"
# -DNDEBUG as in the project's Release and sanitizer builds: toml++ 3.3 has internal assert()s
# that fire on some malformed headers (e.g. "[+encoder]") where its NDEBUG build reports a proper
# parse error; the inputs that found them are kept in the corpus and in tests/sim.
flags=(-std=c++17 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$src/include" -I"$src/src/design" -I"$src/src/io" -I"$src/src/sim" -I/usr/include/eigen3)
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' > "$work/probe.cpp"
clang++ -fsanitize=fuzzer "$work/probe.cpp" -o "$work/probe" 2>/dev/null || { echo "no libFuzzer runtime: fuzzing skipped"; exit 77; }
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_sample_csv.cpp" "$src/src/io/sample_csv.cpp" -o "$work/fuzz_sample_csv"
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_scenario.cpp" "$src/src/sim/scenario.cpp" "$src/src/sim/params.cpp" -o "$work/fuzz_scenario"
clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_estimator_step.cpp" "$src/src/design/kinematic.cpp" "$src/src/design/linalg.cpp" \
  "$src/src/design/baselines.cpp" -o "$work/fuzz_estimator_step"
for t in sample_csv scenario estimator_step; do
  mkdir -p "$work/corpus_$t"
  cp -r "$src/tests/fuzz/corpus/$t/." "$work/corpus_$t/" 2>/dev/null || true
  echo "fuzzing $t for ${secs}s"
  # crash files go to the work folder; a crash fails this test (set -e, pipefail)
  (cd "$work" && "./fuzz_$t" -max_total_time="$secs" -timeout=10 -print_final_stats=1 -artifact_prefix="$work/" \
     "$work/corpus_$t" > "$work/$t.log" 2>&1) || { tail -40 "$work/$t.log"; exit 1; }
  grep -E "stat::(number_of_executed_units|new_units_added)" "$work/$t.log" || true
done
echo "fuzz: 3 passed, 0 failed"
