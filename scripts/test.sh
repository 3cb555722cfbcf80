#!/usr/bin/env bash
# The README's test command: installs what is missing, builds everything and runs the whole test suite.
# Tests that need ../shared/data skip with a message when it is absent; GUI tests run under xvfb-run.
#
# BLENDMAP_SANITIZE=1 ./scripts/test.sh also runs scripts/sanitize.sh afterwards: the suite built with clang,
# AddressSanitizer + UndefinedBehaviorSanitizer at -O1 (build-asan/), and every fuzzer for 20 s (build-fuzz/).
# It is not part of the default run (.ci/run): on two cores it takes about 25 minutes from a cold cache, far past
# CI's 15 (fuzz/README.md has the measurements).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
status=0
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)" "$@") || status=1
if [ "${BLENDMAP_SANITIZE:-0}" != 0 ]; then
  "$root/scripts/sanitize.sh" || status=1
fi
exit "$status"
