#!/usr/bin/env bash
# The README's run command: installs what is missing, builds, and opens blendmap-studio on the embedded default
# (arguments go to the studio, e.g. --rig DIR --take FILE --map FILE). Where no display is available the studio says
# so, and this falls back to `blendmap demo`, which runs the same pipeline in the terminal and writes its outputs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
rc=0
"$root/build/app/studio/blendmap-studio" "$@" || rc=$?
if [ "$rc" -ne 3 ]; then
  exit "$rc"
fi
echo "blendmap: falling back to \`blendmap demo\` (the same pipeline in the terminal; outputs in $root/demo-out)" >&2
exec "$root/build/app/blendmap" demo --out "$root/demo-out"
