#!/usr/bin/env bash
# Builds qsplan in Release and runs the whole test suite with CTest; then builds it again with
# AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/ and runs the suite there too.
# CI (.ci/run) runs both. QS_SKIP_SANITIZE=1 skips the sanitizer pass, for quick local runs only.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
start=$SECONDS
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"
release_s=$((SECONDS - start))
echo "test-all: Release pass (build and tests) took ${release_s} s"

if [[ "${QS_SKIP_SANITIZE:-0}" == "1" ]]; then
  echo "test-all: sanitizer pass skipped (QS_SKIP_SANITIZE=1); CI runs it"
  exit 0
fi

# Debug keeps the asserts on; -O1 keeps the build and the run inside CI's budget. Any report
# fails its test: halt at the first error, leaks included, with exit status 99 (distinct from
# qsplan's own 0/1/2/130). No suppressions here; the only one in the tree is OMPL's known leak,
# declared with its reason in tools/ompl/main.cpp.
start=$SECONDS
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DQSPLAN_SANITIZE=ON
cmake --build build-asan -j "$jobs"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:exitcode=99:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=99
ctest --test-dir build-asan --output-on-failure -j "$jobs"
echo "test-all: Release pass took ${release_s} s; sanitizer pass (build and tests) took $((SECONDS - start)) s"
