#!/usr/bin/env bash
# The GPU check, for a machine with a CUDA GPU, in one go and under five
# minutes: builds with the CUDA back end for the GPU that is there (or takes
# a bundle made by perf/device_bundle.sh), runs the GPU tests (every kernel
# against its CPU twin), the CPU-twin tests, a CLI round trip --device cpu vs
# --device cuda, and bench_cuda (GPU and CPU path side by side in the same
# run), then the report's GPU rows. Everything goes to one file:
# $OUT/device_check.txt when $OUT is set, else perf/device_check.txt.
# Needs no dataset (tests that want it skip).
#
#   perf/device_check.sh [BUILD_DIR]       configure and build here (nvcc and taws's libraries
#                                          installed; default BUILD_DIR: build-device)
#   perf/device_check.sh BUNDLE.tar.gz     run a prebuilt bundle (only the CUDA driver needed)
#
# Exit status 0 when every stage passed.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
target=${1:-$root/build-device}
if [[ -n "${OUT:-}" ]]; then
  mkdir -p "$OUT"
  result="$OUT/device_check.txt"
else
  result="$here/device_check.txt"
fi
scratch=$(mktemp -d "${TMPDIR:-/tmp}/taws-device-check.XXXXXX")
artefacts="$scratch/artefacts"
mkdir -p "$artefacts"
jobs=$(nproc 2>/dev/null || echo 4)
# The whole check stays inside kBudget seconds; each stage also has its own cap.
readonly kBudget=290
readonly kConfigureLimit=60 kBuildLimit=200 kTestLimit=60 kCliLimit=60 kBenchLimit=150

exec > >(tee "$result") 2>&1
tee_pid=$!
started=$(date +%s)
deadline=$((started + kBudget))
stage() { echo; echo "== $1 ($(( $(date +%s) - started )) s)"; }
failures=0
# run LIMIT COMMAND...: a failing stage is counted and reported, the rest still runs.
run() {
  local limit=$1
  shift
  local left=$((deadline - $(date +%s)))
  (( left < limit )) && limit=$left
  if (( limit < 1 )); then
    echo "device_check: no time left for '$*'"
    failures=$((failures + 1))
    return 124
  fi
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

runner=()  # how the programs are started (a loader for bundles on an older glibc)
if [[ -f "$target" ]]; then
  stage "bundle $(basename "$target")"
  tar -C "$scratch" -xzf "$target" || { echo "device_check: cannot unpack $target"; exit 1; }
  bin="$scratch/taws-device"
  cat "$bin/bundle.txt"
  need=$(sed -n 's/^needs glibc >= \([0-9.]*\).*/\1/p' "$bin/bundle.txt")
  have=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}')
  echo "glibc here: ${have:-unknown}"
  if [[ -n "$need" && -n "$have" && "$(printf '%s\n%s\n' "$need" "$have" | sort -V | head -1)" != "$need" ]]; then
    # An older C library here: start the programs through the bundle's loader and C library
    # (only they see it; the tools of this machine keep their own). The plugin folder is then
    # not found beside the program (the loader is the process image): name it.
    echo "glibc $have < $need: the programs run through the bundle's loader"
    runner=("$bin/glibc/$(basename "$bin"/glibc/ld-linux*)" --library-path
      "$bin/glibc:$bin/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}")
    export TAWS_PLUGIN_PATH="$bin/plugins"
  else
    export LD_LIBRARY_PATH="$bin/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  fi
else
  bin=$target
  nvcc_path=$(command -v nvcc || echo /usr/local/cuda/bin/nvcc)
  "$nvcc_path" --version | tail -2
  stage "configure (CUDA on, the architecture of this GPU)"
  # native: code for the GPU present only, which halves the nvcc time.
  arch=native
  command -v nvidia-smi >/dev/null || arch="80-real;90-real;90-virtual"
  run "$kConfigureLimit" cmake -S "$root" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTAWS_CUDA=ON \
    -DCMAKE_CUDA_COMPILER="$nvcc_path" "-DCMAKE_CUDA_ARCHITECTURES=$arch" >"$artefacts/configure.log" 2>&1 ||
    tail -30 "$artefacts/configure.log"
  grep -E "cuda|CUDA" "$artefacts/configure.log" | head -5
  stage "build"
  run "$kBuildLimit" ninja -C "$bin" -j "$jobs" test_cuda test_kernels bench_cuda perf_report taws taws_ring \
    taws_zone >"$artefacts/build.log" 2>&1
  grep -E "warning|error" "$artefacts/build.log" | head -20
  tail -3 "$artefacts/build.log"
fi
taws=("${runner[@]}" "$bin/engine/taws")

stage "GPU kernels vs their CPU twins (test_cuda)"
run "$kTestLimit" "${runner[@]}" "$bin/tests/test_cuda"

stage "CPU twins and min-plus kernels (test_kernels)"
run "$kTestLimit" "${runner[@]}" "$bin/tests/test_kernels"

stage "CLI: the same roadmap with --device cpu and --device cuda"
map="$artefacts/factory.yaml"
if run 20 "${taws[@]}" generate-map --style factory --size 60x60 --seed 4 -o "$map" >/dev/null; then
  for device in cpu cuda; do
    run "$kCliLimit" "${taws[@]}" -v roadmap --map "$map" --strategy batch --nodes 10000 --robot-radius 0.2 \
      --apsp dijkstra --memory-budget 2048 --device "$device" --json "$artefacts/roadmap-$device.json" \
      >"$artefacts/summary-$device.json"
    echo "$device: $(cat "$artefacts/summary-$device.json")"
  done
  # The GPU walks the exact traversal, the CPU path casts float rays (Embree): they may disagree
  # on a segment through a cell corner, so at most 1 edge in 10 000 may differ.
  if [[ ! -s "$artefacts/roadmap-cpu.json" || ! -s "$artefacts/roadmap-cuda.json" ]]; then
    echo "device_check: no roadmap to compare"
    failures=$((failures + 1))
  elif cmp -s "$artefacts/roadmap-cpu.json" "$artefacts/roadmap-cuda.json"; then
    echo "roadmaps identical (nodes, edges, weights)"
  elif ! python3 - "$artefacts/roadmap-cpu.json" "$artefacts/roadmap-cuda.json" <<'PY'; then
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
def edges(r):
    return {tuple(sorted((tuple(r["nodes"][e[0]]), tuple(r["nodes"][e[1]])))) for e in r["edges"]}
ea, eb = edges(a), edges(b)
differ = len(ea ^ eb)
print(f"roadmaps: {len(ea)} and {len(eb)} edges, {differ} differ (corner cases)")
sys.exit(0 if differ <= max(1, len(ea) // 10000) else 1)
PY
    echo "device_check: the cpu and cuda roadmaps differ beyond corner cases"
    failures=$((failures + 1))
  fi
fi

stage "bench_cuda (GPU and CPU path in the same run)"
run "$kBenchLimit" "${runner[@]}" "$bin/perf/bench_cuda" --benchmark_out="$artefacts/bench_cuda.json" --benchmark_out_format=json \
  --benchmark_counters_tabular=true

stage "report rows (perf_report, GPU section)"
if [[ -s "$artefacts/bench_cuda.json" ]]; then
  "${runner[@]}" "$bin/perf/perf_report" "$artefacts/device_report.md" "$artefacts/bench_cuda.json" >/dev/null &&
    sed -n '/^## GPU back end/,/^## Scaling/p' "$artefacts/device_report.md" | sed '$d'
  # The raw JSON, so that the numbers can be fed to perf_report again later.
  echo "-- bench_cuda.json"
  cat "$artefacts/bench_cuda.json"
fi

stage "done: $failures failing stage(s), $(( $(date +%s) - started )) s in all"
rm -rf "$scratch"
# Let tee write the last lines before the caller collects the file.
exec >&- 2>&-
wait "$tee_pid"
exit $((failures > 0))
