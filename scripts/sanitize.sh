#!/usr/bin/env bash
# Builds and runs the test suite under a sanitizer, leanly enough for CI:
# clang, -O1 -g, no CUDA, no benchmarks, and only the test programs that
# exercise the engine's own code.
#
#   scripts/sanitize.sh address   # ASan + UBSan (the same tree also builds the fuzzers)
#   scripts/sanitize.sh thread    # TSan: travel costs, pipeline and plugins (watchdog,
#                                 # thread-safety checks, serialised plugins); reports
#                                 # inside TBB are dropped (scripts/tsan.supp says why)
#   scripts/sanitize.sh --configure address   # only configure the tree
#
# Trees: build-asan and build-tsan (TAWS_SANITIZE_BUILD_DIR overrides). Extra
# arguments after the mode go to ctest (e.g. -R Interrupt). Any sanitizer
# report fails the test that triggered it.
set -euo pipefail
cd "$(dirname "$0")/.."
configure_only=0
if [[ ${1:-} == --configure ]]; then
  configure_only=1
  shift
fi
mode=${1:-}
shift || true
case $mode in
  address)
    build=${TAWS_SANITIZE_BUILD_DIR:-build-asan}
    # The fuzz targets share this tree (fuzz/run.sh): coverage instrumentation
    # costs the tests little and saves a third build of the engine.
    extra=(-DTAWS_FUZZ=ON)
    tests=(test_core test_map test_roadmap test_paths test_scenario test_pipeline test_sampling test_plugins test_planner
      test_pddl test_cli test_fuzz_replay)
    ;;
  thread)
    build=${TAWS_SANITIZE_BUILD_DIR:-build-tsan}
    extra=()
    # The programs with std::thread concurrency TSan can see (TBB's is
    # suppressed, so test_roadmap, whose parallelism is all TBB, is left out).
    tests=(test_paths test_plugins test_pipeline)
    ;;
  *)
    echo "usage: scripts/sanitize.sh [--configure] address|thread [ctest arguments]" >&2
    exit 2
    ;;
esac

if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DCMAKE_C_FLAGS_DEBUG="-O1 -g" \
    -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
    -DTAWS_SANITIZE="$mode" -DTAWS_CUDA=OFF -DTAWS_BUILD_PERF=OFF "${extra[@]}" >/dev/null
fi
((configure_only)) && exit 0

start=$SECONDS
cmake --build "$build" --parallel "$(nproc)" --target "${tests[@]}"
echo "sanitize($mode): build took $((SECONDS - start)) s"

# Each test program is a ctest label (tests/CMakeLists.txt).
labels=$(IFS='|'; echo "^(${tests[*]})\$")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# second_deadlock_stack helps reading lock-order reports.
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp}
start=$SECONDS
ctest --test-dir "$build" --output-on-failure --parallel "$(nproc)" --timeout 900 -L "$labels" "$@"
echo "sanitize($mode): tests took $((SECONDS - start)) s"
