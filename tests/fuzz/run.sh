#!/usr/bin/env bash
# Builds the libFuzzer targets (preset fuzz: clang-14, ASan + UBSan) and runs each one from its
# seed corpus for a bounded time or number of runs. Exits non-zero on the first finding and
# leaves the crashing input in build/fuzz/findings/<target>/ — copy it to
# tests/fuzz/regressions/<target>/ once fixed, so every test run replays it.
#   tests/fuzz/run.sh                 # 10 s per target (what CI runs)
#   FUZZ_SECONDS=600 tests/fuzz/run.sh
#   FUZZ_RUNS=1000000 tests/fuzz/run.sh pcd ply   # a number of executions instead of a time
set -euo pipefail
cd "$(dirname "$0")/../.."
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=($(sed -nE 's/^set\(FURROW_FUZZ_TARGETS (.*)\)$/\1/p' tests/fuzz/CMakeLists.txt))
fi
seconds=${FUZZ_SECONDS:-10}
runs=${FUZZ_RUNS:--1}
status=0 passed=0 failed=0
for t in "${targets[@]}"; do
  work=build/fuzz/work/$t findings=build/fuzz/findings/$t
  mkdir -p "$work" "$findings"
  cp -n tests/fuzz/corpus/"$t"/* "$work"/ 2>/dev/null || true
  limit=(-max_total_time="$seconds")
  [ "$runs" -gt 0 ] && limit=(-runs="$runs")
  # -rss_limit_mb: a reader that allocates what a lying header asks for is a finding too.
  if build/fuzz/tests/fuzz/fuzz_"$t" "$work" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$findings/" -print_final_stats=1 >"build/fuzz/$t.log" 2>&1; then
    execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+)/\1/p' "build/fuzz/$t.log")
    echo "fuzz $t: ${execs:-?} executions, no finding"
    passed=$((passed + 1))
  else
    echo "fuzz $t: FINDING (see build/fuzz/$t.log, input in $findings/)"
    tail -30 "build/fuzz/$t.log"
    status=1 failed=$((failed + 1))
  fi
done
echo "fuzz: $passed passed, $failed failed"
exit $status
