#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, coverage-instrumented
# engine) and runs each for SECONDS (default 60) from its seed corpus in
# fuzz/corpus/<reader>/, then prints executions and coverage per target.
#
#   fuzz/run.sh [SECONDS]
#
# Environment: TAWS_FUZZ_BUILD_DIR (build-fuzz), TAWS_FUZZ_JOBS (targets run
# at once, default the number of cores), TAWS_FUZZ_TARGETS (a subset, e.g.
# "map scenario"). New inputs go to BUILD/fuzz-work/<reader>/corpus, crashes
# to BUILD/fuzz-work/<reader>/crash-* etc.; the exit status is 1 when any
# target found something. Reproduce a finding: BUILD/fuzz/fuzz_<reader> FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${TAWS_FUZZ_BUILD_DIR:-build-fuzz}
jobs=${TAWS_FUZZ_JOBS:-$(nproc)}
targets=${TAWS_FUZZ_TARGETS:-"map scenario robis pddl_problem pddl_domain plan roadmap waypoints"}
# A single input taking longer than this, or more memory, is a finding.
per_input_timeout=10
rss_limit_mb=2048

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_C_FLAGS_DEBUG="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DTAWS_FUZZ=ON -DTAWS_SANITIZE=address -DTAWS_CUDA=OFF -DTAWS_BUILD_PERF=OFF >/dev/null
fi
cmake --build "$build" --target fuzz_all --parallel "$(nproc)"

work="$build/fuzz-work"
mkdir -p "$work"
run_one() {
  local t=$1 dir="$work/$1"
  mkdir -p "$dir/corpus"
  local dict=()
  [[ -f fuzz/dict/$t.dict ]] && dict=(-dict="fuzz/dict/$t.dict")
  # New inputs are written to the first corpus folder; the seeds stay as they are.
  # UBSan reports abort (-fno-sanitize-recover) and count as crashes.
  local rc=0
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=$per_input_timeout -rss_limit_mb=$rss_limit_mb \
    -print_final_stats=1 -artifact_prefix="$dir/" "${dict[@]}" "$dir/corpus" "fuzz/corpus/$t" >"$dir/log.txt" 2>&1 || rc=$?
  echo $rc >"$dir/status"
}

running=0
for t in $targets; do
  rm -f "$work/$t/status" "$work/$t"/crash-* "$work/$t"/leak-* "$work/$t"/timeout-* "$work/$t"/oom-*
  run_one "$t" &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

failed=0
printf '%-14s %8s %12s %8s %8s %8s %8s  %s\n' target seconds executions exec/s cov ft corpus result
for t in $targets; do
  dir="$work/$t"
  log="$dir/log.txt"
  status=$(cat "$dir/status" 2>/dev/null || echo "?")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # The last status line: "#N  DONE  cov: C ft: F corp: K/..."
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
  result=ok
  if [[ $status != 0 ]]; then
    artifact=$(ls "$dir"/crash-* "$dir"/leak-* "$dir"/timeout-* "$dir"/oom-* 2>/dev/null | head -1 || true)
    result="FOUND (exit $status) ${artifact:-see $log}"
    failed=1
  fi
  printf '%-14s %8s %12s %8s %8s %8s %8s  %s\n' "$t" "$seconds" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
done
if ((failed)); then
  echo "fuzz: findings above; logs in $work/<target>/log.txt" >&2
fi
exit $failed
