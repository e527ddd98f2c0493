#!/usr/bin/env bash
# Runs clang-tidy (the checks of .clang-tidy) over the engine, the kernels'
# CPU code and the built-in plugins, with the compile commands of a build
# tree configured for it (build-tidy, made here when missing). Exits non-zero
# on any finding.
#   scripts/tidy.sh [files...]      (default: every .cpp of engine/, kernels/cpu/, plugins/)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${TAWS_TIDY_BUILD_DIR:-build-tidy}
if [[ ! -f $build/compile_commands.json ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DTAWS_CUDA=OFF -DTAWS_BUILD_PERF=OFF >/dev/null
fi
if (($#)); then
  files=("$@")
else
  mapfile -t files < <(git ls-files 'engine/*.cpp' 'kernels/cpu/*.cpp' 'plugins/*.cpp')
fi
status=0
printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 4 clang-tidy -p "$build" --quiet || status=$?
exit $status
