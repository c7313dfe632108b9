#!/usr/bin/env bash
# Builds railflex and runs the default test suite (slow tests excluded):
#   1. release build (GCC), the default suite;
#   2. the asan preset (GCC, AddressSanitizer + UndefinedBehaviorSanitizer), the same suite
#      (RAILFLEX_TEST_ASAN=0 skips it);
#   3. a short fuzz run: 10^4 executions of each libFuzzer target (clang 14, ASan + UBSan), when
#      clang-14 and libFuzzer are installed (docs/fuzzing.md).
# Installs any missing Debian package first. Usage: bash scripts/test.sh
# RAILFLEX_TEST_QUICK=1 runs step 1 only (a developer's quick check).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="$(nproc)"
start=$SECONDS

cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release -j "$jobs"
echo "test.sh: release build and suite in $((SECONDS - start)) s"
[ "${RAILFLEX_TEST_QUICK:-0}" = 1 ] && exit 0

# Leaks are not errors here (third-party libraries keep static allocations); every other
# ASan or UBSan report fails the test that hit it.
export ASAN_OPTIONS="detect_leaks=0:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ "${RAILFLEX_TEST_ASAN:-1}" = 1 ]; then
  t=$SECONDS
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan -j "$jobs"
  echo "test.sh: asan build and suite in $((SECONDS - t)) s"
fi

if command -v clang++-14 >/dev/null && [ -e /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a ]; then
  t=$SECONDS
  bash scripts/fuzz.sh 10000
  echo "test.sh: short fuzz run in $((SECONDS - t)) s"
else
  echo "test.sh: clang-14 / libFuzzer not installed: fuzz run skipped"
fi
echo "test.sh: all in $((SECONDS - start)) s"
