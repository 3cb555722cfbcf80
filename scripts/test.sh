#!/usr/bin/env bash
# The README's test command: installs what is missing, builds everything and runs the whole test suite.
# Tests that need ../shared/data skip with a message when it is absent; GUI tests run under xvfb-run.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -j"$(nproc)" "$@"
