#!/usr/bin/env bash
# scripts/sanitize.sh [fuzz-seconds-per-target]
#
# The sanitizer half of the tests (issue 10): builds the whole test suite with clang, AddressSanitizer +
# UndefinedBehaviorSanitizer at -O1 (NDEBUG, like the normal build, so the tests see the same code paths) into
# ./build-asan and runs it, then runs every fuzzer for a short time (default 20 s each; 0 skips them) through
# scripts/fuzz.sh. Undefined behaviour and leaks fail the test that hits them. Extra ctest arguments can be given in
# $BLENDMAP_SANITIZE_CTEST_ARGS (e.g. "-R Fuzz").
#
# The studio's window tests (StudioGui.*, the real window under xvfb-run and Mesa's llvmpipe) run with leak detection
# off: Mesa's driver, loaded and unloaded at run time, leaves allocations LeakSanitizer reports against an unknown
# module (not ours, and not suppressible by name); ASan and UBSan still check the studio's own code on that path.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fuzz_seconds="${1:-20}"

"$root/scripts/install-deps.sh"
build="$root/build-asan"
# shellcheck source=scripts/configure.sh
source "$root/scripts/configure.sh"
CC=clang CXX=clang++ configure "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g -DNDEBUG" \
  -DBLENDMAP_SANITIZE=ON -DBLENDMAP_BUILD_BENCHMARKS=OFF
ninja -C "$build" -j"$(nproc)"

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Every part runs even when an earlier one fails; the exit status says whether all passed.
status=0
# shellcheck disable=SC2086
(cd "$build" && ctest --output-on-failure -j"$(nproc)" -E '^StudioGui\.' ${BLENDMAP_SANITIZE_CTEST_ARGS:-}) || status=1
# shellcheck disable=SC2086
(cd "$build" && ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" ctest --output-on-failure -R '^StudioGui\.' \
  ${BLENDMAP_SANITIZE_CTEST_ARGS:-}) || status=1
if [ "$fuzz_seconds" -gt 0 ]; then
  "$root/scripts/fuzz.sh" "$fuzz_seconds" || status=1
fi
exit "$status"
