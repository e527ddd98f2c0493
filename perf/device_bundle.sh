#!/usr/bin/env bash
# Packs what perf/device_check.sh runs into one relocatable archive, for a GPU
# machine that has the CUDA driver but not taws's libraries (Embree, TBB,
# yaml-cpp, ...): the programs, the built-in plugins and every shared library
# they need except the C library and the CUDA driver (the CUDA runtime is
# linked statically). Built here, run there:
#
#   perf/device_bundle.sh [BUILD_DIR] [ARCHIVE]
#       BUILD_DIR  a build with -DTAWS_CUDA=ON (default: build-device, configured
#                  here for sm_90, the H100 / H200, when it does not exist yet)
#       ARCHIVE    default: build-device-bundle/taws-device.tar.gz
#   perf/device_check.sh build-device-bundle/taws-device.tar.gz     (on the GPU machine)
#
# The glibc it needs is named in bundle.txt; an older one there is bypassed
# with the bundled C library and loader.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=${1:-$root/build-device}
archive=${2:-$root/build-device-bundle/taws-device.tar.gz}
readonly programs=(engine/taws tests/test_cuda tests/test_kernels perf/bench_cuda perf/perf_report)

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DTAWS_CUDA=ON "-DCMAKE_CUDA_ARCHITECTURES=90"
fi
if ! grep -q '^TAWS_CUDA:BOOL=ON' "$build/CMakeCache.txt"; then
  echo "device_bundle: $build is configured without the CUDA back end (-DTAWS_CUDA=ON)" >&2
  exit 1
fi
ninja -C "$build" test_cuda test_kernels bench_cuda perf_report taws taws_ring taws_zone

stage=$(mktemp -d)
trap 'rm -rf "$stage"' EXIT
bundle="$stage/taws-device"
mkdir -p "$bundle"/{engine,tests,perf,plugins,lib}
for p in "${programs[@]}"; do
  cp "$build/$p" "$bundle/$p"
  strip --strip-unneeded "$bundle/$p"
done
cp "$build"/plugins/*.so "$bundle/plugins/"
# Every shared library the programs and plugins load, except the C library
# family and the loader (the target's own must be used) and the CUDA driver.
for f in "$bundle"/{engine,tests,perf,plugins}/*; do
  ldd "$f" | awk '$3 ~ /^\// {print $3}'
done | sort -u | while read -r lib; do
  case "$(basename "$lib")" in
    libc.so*|libm.so*|libpthread.so*|libdl.so*|librt.so*|ld-linux*|libcuda.so*) continue ;;
  esac
  cp -L "$lib" "$bundle/lib/"
done
# The C library and its loader too, for a GPU machine with an older glibc:
# device_check.sh then starts the programs through this loader.
mkdir -p "$bundle/glibc"
for lib in $(ldd "$bundle/tests/test_cuda" | awk '{print ($3 ~ /^\// ? $3 : $1)}' | grep -E '/(libc|libm|ld-linux[^/]*)\.so'); do
  cp -L "$lib" "$bundle/glibc/"
done
nvcc=$(sed -n 's/^CMAKE_CUDA_COMPILER:[A-Z]*=//p' "$build/CMakeCache.txt")
cuobjdump=$(command -v cuobjdump || echo "$(dirname "$nvcc")/cuobjdump")
{
  echo "taws device bundle"
  echo "made: $(date -u +%Y-%m-%dT%H:%M:%SZ) on $(uname -srm)"
  echo "source: $(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)"
  if [[ -x "$cuobjdump" ]]; then
    echo "cuda code: $("$cuobjdump" --list-elf "$bundle/tests/test_cuda" | grep -o 'sm_[0-9a-z]*' | sort -u | tr '\n' ' ')"
  else
    arch=$(sed -n 's/^CMAKE_CUDA_ARCHITECTURES:[A-Z]*=//p' "$build/CMakeCache.txt")
    echo "cuda architectures: ${arch:-the default of CMakeLists.txt (80-real 90-real 90-virtual)}"
  fi
  echo "nvcc: $("$nvcc" --version | tail -1)"
  echo "needs glibc >= $(objdump -T "$bundle"/{engine,tests,perf,plugins,lib}/* 2>/dev/null |
    grep -o 'GLIBC_[0-9.]*' | sort -uV | tail -1 | cut -d_ -f2) (built on $(ldd --version | head -1 | awk '{print $NF}'))"
  echo "libraries: $(ls "$bundle/lib" | tr '\n' ' ')"
} >"$bundle/bundle.txt"
mkdir -p "$(dirname "$archive")"
tar -C "$stage" -czf "$archive" taws-device
echo "device_bundle: wrote $archive ($(du -h "$archive" | cut -f1))"
