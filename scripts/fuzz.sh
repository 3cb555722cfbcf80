#!/usr/bin/env bash
# scripts/fuzz.sh [seconds-per-target] [target ...]
#
# Builds the libFuzzer targets of fuzz/ (clang, -O1, AddressSanitizer + UndefinedBehaviorSanitizer, asserts on)
# into ./build-fuzz and runs each for a fixed time (default 60 s; all targets unless some are named), starting from
# its seed corpus fuzz/corpus/<target> plus what earlier runs found (build-fuzz/corpus/<target>). Limits: 2 GB of
# memory (-rss_limit_mb; one allocation above it is a finding too) and 10 s per input (-timeout).
#
# A run does not stop at the first finding (libFuzzer's fork mode with -ignore_crashes): every crash, leak, timeout
# and out-of-memory input is kept in build-fuzz/artifacts/<target>/. Prints per target the executions, the coverage
# (libFuzzer's cov: edges and ft: features at the end) and the finding files. Exit status 1 when anything was found.
# To keep a finding as a regression input: copy it into fuzz/regressions/<target>/ (the test suite runs it).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
[ $# -gt 0 ] && shift
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh [seconds-per-target] [target ...]" >&2
  exit 2
fi

"$root/scripts/install-deps.sh"
build="$root/build-fuzz"
launcher=()
if command -v ccache >/dev/null 2>&1; then
  export CCACHE_BASEDIR="$root"
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DBLENDMAP_FUZZ=ON -DBLENDMAP_BUILD_TESTS=OFF -DBLENDMAP_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
ninja -C "$build" -j"$(nproc)" blendmap_fuzzers

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/fuzz/fuzz_*; do targets+=("$(basename "$f" | sed 's/^fuzz_//')"); done
fi

# Scratch files of the targets go to a folder of this run (removed at the end, also after a crash).
scratch="$(mktemp -d "${TMPDIR:-/tmp}/blendmap-fuzz-run-XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
export TMPDIR="$scratch"
# Reports symbolised, and undefined behaviour reported with its stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-symbolize=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

found=0
summary=()
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  if [ ! -x "$exe" ]; then
    echo "fuzz.sh: no target $t (have: $(ls "$build"/fuzz | grep '^fuzz_' | sed 's/^fuzz_//' | tr '\n' ' '))" >&2
    exit 2
  fi
  corpus="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  log="$build/logs/$t.log"
  mkdir -p "$corpus" "$artifacts" "$(dirname "$log")"
  before=$(find "$artifacts" -type f | wc -l)
  echo "== fuzz_$t: ${seconds} s"
  # Fork mode (one worker) keeps fuzzing after a finding; the worker's own timeout and memory limits still apply.
  set +e
  (cd "$build" && "$exe" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "$root/fuzz/corpus/$t") >"$log" 2>&1
  set -e
  # Fork mode's status lines: "#<execs>: cov: <edges> ft: <features> corp: <n> exec/s <n> oom/timeout/crash: a/b/c".
  last=$(grep -E '^#[0-9]+: cov: ' "$log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+): .*/\1/p' <<<"$last")
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<<"$last")
  rate=$(sed -nE 's/.* exec\/s:? ([0-9]+) .*/\1/p' <<<"$last")
  ooms=$(sed -nE 's/.* oom\/timeout\/crash: ([0-9]+\/[0-9]+\/[0-9]+).*/\1/p' <<<"$last")
  after=$(find "$artifacts" -type f | wc -l)
  new=$((after - before))
  line=$(printf '%-14s execs %9s  cov %5s  ft %6s  exec/s %6s  oom/timeout/crash %s  new findings %d' "$t" \
    "${execs:-?}" "${cov:-?}" "${ft:-?}" "${rate:-?}" "${ooms:-0/0/0}" "$new")
  echo "$line"
  summary+=("$line")
  if [ "$new" -gt 0 ]; then
    found=1
    ls -t "$artifacts" | head -n "$new" | sed "s|^|    $artifacts/|"
  fi
done

echo
echo "Summary (${seconds} s per target; logs in $build/logs, findings in $build/artifacts):"
printf '%s\n' "${summary[@]}"
exit "$found"
