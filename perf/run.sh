#!/usr/bin/env bash
# Runs every benchmark and writes perf/report.md with the ratios against the
# anchors measured in the same run (the GPU rows too when bench_cuda is built:
# it skips its GPU half without a device) and the scaling plots
# perf/scaling_*.svg. Usage: perf/run.sh [BUILD_DIR] [--quick]
set -euo pipefail
build=${1:-build}
quick=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
out="$build/perf-results"
mkdir -p "$out"
args=(--benchmark_format=console --benchmark_out_format=json)
[[ "$quick" == "--quick" ]] && args+=(--benchmark_min_time=0.05)
for b in bench_roadmap bench_segments bench_apsp bench_minplus bench_large bench_scoring bench_cuda; do
  exe="$build/perf/$b"
  if [[ ! -x "$exe" ]]; then
    echo "run.sh: $exe not built, skipped" >&2
    continue
  fi
  echo "== $b"
  "$exe" "${args[@]}" --benchmark_out="$out/$b.json"
done
"$build/perf/perf_report" "$here/report.md" "$out"/*.json
