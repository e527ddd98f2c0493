#!/usr/bin/env bash
# Builds and runs every benchmark, then writes perf/report.md with the ratios
# against the anchors measured in the same run (OMPL PRM, Boost Graph, raw
# Embree, the register peaks; the GPU rows too when bench_cuda is built: it
# skips its GPU half without a device) and the scaling plots perf/scaling_*.svg.
#
#   perf/run.sh [BUILD_DIR] [--quick]     (BUILD_DIR default: build, configured already)
#
# --quick shortens the benchmarks without a fixed iteration count (a smoke
# test of the whole chain; its numbers are not for the record).
set -euo pipefail
build=${1:-build}
quick=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
out="$build/perf-results"
readonly benchmarks=(bench_roadmap bench_segments bench_apsp bench_minplus bench_large bench_scoring bench_cuda)
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  echo "run.sh: $build is not a configured build (scripts/build.sh makes ./build)" >&2
  exit 2
fi
# bench_cuda exists only with the CUDA back end (TAWS_CUDA).
targets=(perf_report)
for b in "${benchmarks[@]}"; do
  [[ $b == bench_cuda ]] && ! grep -q '^TAWS_CUDA:BOOL=ON' "$build/CMakeCache.txt" && continue
  targets+=("$b")
done
cmake --build "$build" --target "${targets[@]}" taws_ring taws_zone
rm -rf "$out"
mkdir -p "$out"
args=(--benchmark_format=console --benchmark_out_format=json)
[[ "$quick" == "--quick" ]] && args+=(--benchmark_min_time=0.05)
started=$(date +%s)
for b in "${benchmarks[@]}"; do
  exe="$build/perf/$b"
  if [[ ! -x "$exe" ]]; then
    echo "run.sh: $exe not built, skipped" >&2
    continue
  fi
  echo "== $b ($(( $(date +%s) - started )) s)"
  "$exe" "${args[@]}" --benchmark_out="$out/$b.json"
done
"$build/perf/perf_report" "$here/report.md" "$out"/*.json
echo "run.sh: $(( $(date +%s) - started )) s of benchmarks"
