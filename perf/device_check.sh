#!/usr/bin/env bash
# The GPU check, for a machine with a CUDA GPU, in one go (under 5 minutes on
# a 16-core H100 machine): configure with the CUDA back end for the GPU that
# is there, build only what is needed, run the GPU tests (every kernel against
# its CPU twin), the CPU-twin tests, a CLI round trip cpu vs cuda, and
# bench_cuda (GPU and CPU path side by side), then the report rows. All output
# goes to one file: $OUT/device_check.txt when $OUT is set, else
# perf/device_check.txt. Needs no dataset (tests that want it skip).
#
#   perf/device_check.sh [BUILD_DIR]     (default: build-device)
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=${1:-$root/build-device}
if [[ -n "${OUT:-}" ]]; then
  mkdir -p "$OUT"
  result="$OUT/device_check.txt"
  artefacts="$OUT"
else
  result="$here/device_check.txt"
  artefacts="$build/device-check"
fi
mkdir -p "$artefacts"
jobs=$(nproc 2>/dev/null || echo 4)
# Seconds per stage: the whole run must stay under five minutes.
readonly kConfigureLimit=90 kBuildLimit=200 kTestLimit=60 kBenchLimit=150

exec > >(tee "$result") 2>&1
tee_pid=$!
started=$(date +%s)
stage() { echo; echo "== $1 ($(( $(date +%s) - started )) s)"; }
failures=0
run() {  # run LIMIT COMMAND...: a failing stage is counted and reported, the rest still runs
  local limit=$1
  shift
  timeout "$limit" "$@"
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "device_check: '$*' failed with status $rc$([[ $rc -eq 124 ]] && echo " (timed out after ${limit} s)")"
    failures=$((failures + 1))
  fi
  return $rc
}

stage "machine"
date -u
uname -srm
echo "cores: $jobs"
if command -v nvidia-smi >/dev/null; then
  nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.max.sm --format=csv
else
  echo "nvidia-smi not found"
fi
nvcc_path=$(command -v nvcc || echo /usr/local/cuda/bin/nvcc)
"$nvcc_path" --version | tail -2

stage "configure (CUDA on, the architecture of this GPU)"
# native: code for the GPU present only, which halves the nvcc time; fall back to the default list.
arch=native
command -v nvidia-smi >/dev/null || arch="80-real;90-real;90-virtual"
run "$kConfigureLimit" cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTAWS_CUDA=ON \
  -DCMAKE_CUDA_COMPILER="$nvcc_path" "-DCMAKE_CUDA_ARCHITECTURES=$arch" >"$artefacts/configure.log" 2>&1 ||
  tail -30 "$artefacts/configure.log"
grep -E "cuda|CUDA" "$artefacts/configure.log" | head -5

stage "build"
run "$kBuildLimit" ninja -C "$build" -j "$jobs" test_cuda test_kernels bench_cuda perf_report taws taws_ring taws_zone \
  >"$artefacts/build.log" 2>&1
grep -E "warning|error" "$artefacts/build.log" | head -20
tail -3 "$artefacts/build.log"

stage "GPU kernels vs their CPU twins (test_cuda)"
run "$kTestLimit" "$build/tests/test_cuda" --gtest_output="xml:$artefacts/test_cuda.xml"

stage "CPU twins and min-plus kernels (test_kernels)"
run "$kTestLimit" "$build/tests/test_kernels" --gtest_brief=1

stage "CLI: the same roadmap with --device cpu and --device cuda"
map="$artefacts/factory.yaml"
if run 30 "$build/engine/taws" generate-map --style factory --size 60x60 --seed 4 -o "$map" >/dev/null; then
  for device in cpu cuda; do
    run 60 "$build/engine/taws" -v roadmap --map "$map" --strategy batch --nodes 10000 --robot-radius 0.2 \
      --apsp dijkstra --memory-budget 2048 --device "$device" --json "$artefacts/roadmap-$device.json" \
      >"$artefacts/summary-$device.json"
    echo "$device: $(cat "$artefacts/summary-$device.json")"
  done
  if cmp -s "$artefacts/roadmap-cpu.json" "$artefacts/roadmap-cuda.json"; then
    echo "roadmaps identical (nodes, edges, weights)"
  else
    echo "device_check: the cpu and cuda roadmaps differ"
    failures=$((failures + 1))
  fi
fi

stage "bench_cuda (GPU and CPU path in the same run)"
run "$kBenchLimit" "$build/perf/bench_cuda" --benchmark_out="$artefacts/bench_cuda.json" --benchmark_out_format=json \
  --benchmark_counters_tabular=true

stage "report rows"
if [[ -s "$artefacts/bench_cuda.json" ]]; then
  "$build/perf/perf_report" "$artefacts/device_report.md" "$artefacts/bench_cuda.json" >/dev/null &&
    sed -n '/## GPU back end/,/## Scaling/p' "$artefacts/device_report.md" | sed '$d'
fi

stage "done: $failures failing stage(s), $(( $(date +%s) - started )) s in all"
# Let tee write the last lines before the caller collects the file.
exec >&- 2>&-
wait "$tee_pid"
exit $((failures > 0))
