#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (address + undefined + fuzzer) and runs each for a
# short time on its corpus (tests/fuzz/corpus/<target>/, grown by the runs). Exit 77 (skipped)
# when clang++ or its fuzzer runtime is not installed.
# Usage: run_fuzz.sh SOURCE_DIR WORK_DIR SECONDS [TARGET...]   (targets: sample_csv scenario
# estimator_step; default all three). ctest runs one target per test, so they build and run in
# parallel with the rest of the suite.
set -euo pipefail
src=$1 work=$2 secs=${3:-20}
shift $(( $# < 3 ? $# : 3 ))
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(sample_csv scenario estimator_step)
command -v clang++ >/dev/null || { echo "clang++ not found: fuzzing skipped"; exit 77; }
mkdir -p "$work"
# -DNDEBUG as in the project's Release and sanitizer builds: toml++ 3.3 has internal assert()s
# that fire on some malformed headers (e.g. "[+encoder]") where its NDEBUG build reports a proper
# parse error; the inputs that found them are kept in the corpus and in tests/sim.
flags=(-std=c++17 -O1 -g -DNDEBUG -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$src/include" -I"$src/src/design" -I"$src/src/io" -I"$src/src/sim" -I/usr/include/eigen3)
probe="$work/probe_${targets[0]}"
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' > "$probe.cpp"
clang++ -fsanitize=fuzzer "$probe.cpp" -o "$probe" 2>/dev/null || { echo "no libFuzzer runtime: fuzzing skipped"; exit 77; }
for t in "${targets[@]}"; do
  case $t in
    sample_csv) clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_sample_csv.cpp" "$src/src/io/sample_csv.cpp" -o "$work/fuzz_sample_csv" ;;
    scenario) clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_scenario.cpp" "$src/src/sim/scenario.cpp" "$src/src/sim/toml_keys.cpp" "$src/src/sim/params.cpp" \
                -o "$work/fuzz_scenario" ;;
    estimator_step)
      # The design code only computes the coefficients once, before any input is read: it is built
      # plain at -O0 (17 s instead of 88 s for linalg.cpp instrumented at -O1); the estimators
      # under test are the core headers, instrumented in the fuzz target's own translation unit.
      design=()
      for f in kinematic linalg linalg_lyapunov linalg_expm baselines guard crossing bias; do
        clang++ -std=c++17 -O0 -DNDEBUG -I"$src/include" -I"$src/src/design" -I/usr/include/eigen3 \
          -c "$src/src/design/$f.cpp" -o "$work/design_$f.o"
        design+=("$work/design_$f.o")
      done
      clang++ "${flags[@]}" "$src/tests/fuzz/fuzz_estimator_step.cpp" "${design[@]}" -o "$work/fuzz_estimator_step" ;;
    *) echo "run_fuzz.sh: unknown target '$t' (sample_csv, scenario, estimator_step)" >&2; exit 2 ;;
  esac
done
for t in "${targets[@]}"; do
  mkdir -p "$work/corpus_$t"
  cp -r "$src/tests/fuzz/corpus/$t/." "$work/corpus_$t/" 2>/dev/null || true
  echo "fuzzing $t for ${secs}s"
  # crash files go to the work folder; a crash fails this test (set -e, pipefail)
  (cd "$work" && "./fuzz_$t" -max_total_time="$secs" -timeout=10 -print_final_stats=1 -artifact_prefix="$work/" \
     "$work/corpus_$t" > "$work/$t.log" 2>&1) || { tail -40 "$work/$t.log"; exit 1; }
  grep -E "stat::(number_of_executed_units|new_units_added)" "$work/$t.log" || true
done
echo "fuzz: ${#targets[@]} passed, 0 failed"
