#!/usr/bin/env bash
# Fuzzes the input paths with libFuzzer: builds fuzz/ with clang-14
# (-fsanitize=fuzzer,address,undefined) in build-fuzz/, then runs each harness
# (scenario loader + build_scenario, sweep loader, tune-file loader, --set overrides) for
# FUZZ_SECONDS seconds (default 60), seeded from scenarios/, sweeps/,
# fuzz/corpus/ and fuzz/regressions/ with the dictionary fuzz/usvbench.dict.
# Prints each harness's executions, exec/s and coverage; exits non-zero if any
# harness found a crash, a sanitizer report or a contract violation (see
# fuzz/entry_points.hpp). Crashing inputs are copied to fuzz/regressions/<harness>/,
# which the GoogleTest suite replays (tests/fuzz_regressions_test.cpp): commit
# them with the fix.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
command -v clang++-14 >/dev/null || { echo "fuzz.sh: needs clang-14 (bash scripts/bootstrap.sh --test)"; exit 2; }

CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DUSVBENCH_FUZZ=ON \
  -DUSVBENCH_BUILD_TESTS=OFF -DUSVBENCH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j2 --target fuzz_scenario fuzz_sweep fuzz_tune fuzz_override

status=0
for h in scenario sweep tune override; do
  corpus=build-fuzz/corpus/$h
  artifacts=build-fuzz/artifacts/$h
  mkdir -p "$corpus" "$artifacts"
  case $h in
    scenario) seeds=(scenarios fuzz/regressions/scenario) ;;
    sweep) seeds=(sweeps fuzz/regressions/sweep) ;;
    tune) seeds=(tuning fuzz/regressions/tune) ;;
    override) seeds=(fuzz/corpus/override fuzz/regressions/override) ;;
  esac
  log=build-fuzz/fuzz_$h.log
  set +e
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ./build-fuzz/fuzz/fuzz_$h -max_total_time="$seconds" -dict=fuzz/usvbench.dict -max_len=65536 \
    -timeout=20 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  set -e
  done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)
  [ -n "$done_line" ] || done_line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' || true)
  echo "fuzz_$h: ${execs:-?} executions in ${seconds}s; last status: $done_line"
  if [ $rc -ne 0 ]; then
    status=1
    echo "fuzz_$h: FAILED (exit $rc); see $log"
    grep -E 'ERROR|SUMMARY|fuzz_'"$h"':' "$log" | head -5 || true
    mkdir -p "fuzz/regressions/$h"
    for f in "$artifacts"/*; do
      [ -f "$f" ] && cp "$f" "fuzz/regressions/$h/" && echo "  kept $(basename "$f") in fuzz/regressions/$h/"
    done
  fi
done
exit $status
