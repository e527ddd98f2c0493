#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan+UBSan, coverage-instrumented
# engine) and runs each for SECONDS (default 60) from its seed corpus in
# fuzz/corpus/<reader>/, then prints executions and coverage per target.
#
#   fuzz/run.sh [SECONDS]
#
# Environment: TAWS_FUZZ_BUILD_DIR (build-asan, the tree scripts/sanitize.sh
# address builds and tests in), TAWS_FUZZ_JOBS (targets run
# at once, default the number of cores), TAWS_FUZZ_TARGETS (a subset, e.g.
# "map scenario"). New inputs go to BUILD/fuzz-work/<reader>/corpus, crashes
# to BUILD/fuzz-work/<reader>/crash-* etc.; the exit status is 1 when any
# target found something. Reproduce a finding: BUILD/fuzz/fuzz_<reader> FILE;
# once fixed, add FILE to fuzz/regressions/<reader>/ (a test replays it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${TAWS_FUZZ_BUILD_DIR:-build-asan}
jobs=${TAWS_FUZZ_JOBS:-$(nproc)}
targets=${TAWS_FUZZ_TARGETS:-"map scenario robis pddl_problem pddl_domain plan roadmap waypoints mesh"}
# A single input taking longer than this, or more memory, is a finding.
per_input_timeout=10
rss_limit_mb=2048

# clang, -O1 -g, ASan + UBSan, coverage-instrumented engine: one tree with the sanitizer tests.
TAWS_SANITIZE_BUILD_DIR=$build scripts/sanitize.sh --configure address
start=$SECONDS
cmake --build "$build" --target fuzz_all --parallel "$(nproc)"
echo "fuzz: build took $((SECONDS - start)) s"

work="$build/fuzz-work"
mkdir -p "$work"
run_one() {
  local t=$1 dir="$work/$1"
  mkdir -p "$dir/corpus"
  local dict=() seeds=("fuzz/corpus/$t")
  [[ -f fuzz/dict/$t.dict ]] && dict=(-dict="fuzz/dict/$t.dict")
  # Past findings (replayed by tests/fuzz/FuzzReplayTest.cpp too) seed the search.
  [[ -d fuzz/regressions/$t ]] && seeds+=("fuzz/regressions/$t")
  # New inputs are written to the first corpus folder; the seeds stay as they are.
  # UBSan reports abort (-fno-sanitize-recover) and count as crashes.
  local rc=0
  ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=0 \
    "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=$per_input_timeout -rss_limit_mb=$rss_limit_mb \
    -print_final_stats=1 -artifact_prefix="$dir/" "${dict[@]}" "$dir/corpus" "${seeds[@]}" >"$dir/log.txt" 2>&1 || rc=$?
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
