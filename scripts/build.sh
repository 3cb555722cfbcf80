#!/usr/bin/env bash
# Configures and builds blendmap into ./build (Release). Extra arguments go to CMake.
# With ccache installed, compilations are cached (paths relative to the checkout, so clones share the cache).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck source=scripts/configure.sh
source "$root/scripts/configure.sh"
configure "$root/build" -DCMAKE_BUILD_TYPE=Release "$@"
ninja -C "$root/build" -j"$(nproc)"
