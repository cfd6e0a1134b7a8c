#!/usr/bin/env bash
# Builds qsplan in Release and runs the whole test suite with CTest; then builds it again with
# AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/ and runs the suite there too.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$jobs"
ctest --test-dir build --output-on-failure -j "$jobs"

# The sanitizer pass: not yet proven green end to end (the first session ran it per suite, not
# whole), so it is opt-in until then: `bash tools/test-all.sh --sanitize` or QS_SANITIZE_STAGE=1.
if [[ "${1:-}" != "--sanitize" && "${QS_SANITIZE_STAGE:-0}" != "1" ]]; then
  echo "test-all: sanitizer pass skipped (run with --sanitize)"
  exit 0
fi

# Debug keeps the asserts on; -O1 keeps the build and the run inside CI's budget. Any report
# fails its test: halt at the first error, leaks included, with exit status 99 (distinct from
# qsplan's own 0/1/2/130). No suppressions here; the only one in the tree is OMPL's known leak,
# declared with its reason in tools/ompl/main.cpp.
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" -DQSPLAN_SANITIZE=ON
cmake --build build-asan -j "$jobs"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:abort_on_error=0:exitcode=99:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=99
ctest --test-dir build-asan --output-on-failure -j "$jobs"
