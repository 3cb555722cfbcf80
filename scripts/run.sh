#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, and runs blendmap on the embedded default.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
exec "$root/build/app/blendmap" demo --out "$root/demo-out" "$@"
