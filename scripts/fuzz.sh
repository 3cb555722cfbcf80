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
# (libFuzzer's cov: edges and ft: features at its last status line) and the finding files. Targets run one per core
# at a time ($BLENDMAP_FUZZ_JOBS sets how many). Exit status 1 when anything was found.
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
# shellcheck source=scripts/configure.sh
source "$root/scripts/configure.sh"
CC=clang CXX=clang++ configure "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DBLENDMAP_FUZZ=ON -DBLENDMAP_BUILD_TESTS=OFF -DBLENDMAP_BUILD_BENCHMARKS=OFF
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

# One target: fuzz it, then write its summary line (and its new findings) to logs/<target>.summary.
fuzz_one() {
  local t="$1" exe="$build/fuzz/fuzz_$1" corpus="$build/corpus/$1" artifacts="$build/artifacts/$1"
  local log="$build/logs/$1.log" before after last execs cov ft rate counts at new
  mkdir -p "$corpus" "$artifacts" "$build/logs"
  touch "$log.start"
  # Findings are crash-, leak-, timeout- and oom- files; slow-unit- files (an input over libFuzzer's 10 s report
  # threshold, typically on a loaded machine) are listed apart and do not fail the run.
  before=$(find "$artifacts" -type f ! -name 'slow-unit-*' | wc -l)
  local slow_before
  slow_before=$(find "$artifacts" -type f -name 'slow-unit-*' | wc -l)
  # Fork mode (one worker) keeps fuzzing after a finding; the worker's own timeout and memory limits still apply.
  (cd "$build" && "$exe" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
    -max_total_time="$seconds" -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 \
    -artifact_prefix="$artifacts/" "$corpus" "$root/fuzz/corpus/$t") >"$log" 2>&1 || true
  # Fork mode's status lines (one per finished job; the last is the final state up to the last seconds):
  # "#<execs>: cov: <edges> ft: <features> corp: <n> exec/s <n> oom/timeout/crash: <a>/<b>/<c> time: <s>s ...".
  last=$(grep -E '^#[0-9]+: cov: ' "$log" | tail -1 || true)
  execs=$(sed -nE 's/^#([0-9]+): .*/\1/p' <<<"$last")
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<<"$last")
  ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<<"$last")
  rate=$(sed -nE 's/.* exec\/s:? ([0-9]+) .*/\1/p' <<<"$last")
  counts=$(sed -nE 's/.* oom\/timeout\/crash: ([0-9]+\/[0-9]+\/[0-9]+).*/\1/p' <<<"$last")
  at=$(sed -nE 's/.* time: ([0-9]+)s.*/\1/p' <<<"$last")
  after=$(find "$artifacts" -type f ! -name 'slow-unit-*' | wc -l)
  new=$((after - before))
  local slow
  slow=$(($(find "$artifacts" -type f -name 'slow-unit-*' | wc -l) - slow_before))
  {
    printf '%-14s execs %9s  cov %5s  ft %6s  exec/s %5s  (at %4ss)  oom/timeout/crash %-7s  new findings %d\n' "$t" \
      "${execs:-?}" "${cov:-?}" "${ft:-?}" "${rate:-?}" "${at:-?}" "${counts:-0/0/0}" "$new"
    if [ "$new" -gt 0 ]; then
      find "$artifacts" -type f ! -name 'slow-unit-*' -newer "$log.start" | sed "s|^|    |" || true
    fi
    if [ "$slow" -gt 0 ]; then
      echo "    $slow slow input(s) (over 10 s once, not failures; time them alone with $exe <file>):"
      find "$artifacts" -type f -name 'slow-unit-*' -newer "$log.start" | sed "s|^|      |" || true
    fi
  } >"$build/logs/$t.summary"
  cat "$build/logs/$t.summary"
}

for t in "${targets[@]}"; do
  if [ ! -x "$build/fuzz/fuzz_$t" ]; then
    echo "fuzz.sh: no target $t (have: $(ls "$build"/fuzz | grep '^fuzz_' | sed 's/^fuzz_//' | tr '\n' ' '))" >&2
    exit 2
  fi
done
# Targets run $BLENDMAP_FUZZ_JOBS at a time (default: one per core), each for the full time.
jobs_max="${BLENDMAP_FUZZ_JOBS:-$(nproc)}"
echo "fuzz.sh: ${#targets[@]} targets, ${seconds} s each, ${jobs_max} at a time"
for t in "${targets[@]}"; do
  while [ "$(jobs -rp | wc -l)" -ge "$jobs_max" ]; do wait -n || true; done
  fuzz_one "$t" &
done
wait

echo
echo "Summary (${seconds} s per target; logs in $build/logs, findings in $build/artifacts):"
found=0
for t in "${targets[@]}"; do
  cat "$build/logs/$t.summary"
  if ! grep -q 'new findings 0$' "$build/logs/$t.summary"; then found=1; fi
done
exit "$found"
