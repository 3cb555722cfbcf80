#!/usr/bin/env bash
# Installs the Debian packages blendmap builds, tests and runs with. Idempotent: does nothing when all are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libtinyobjloader-dev nlohmann-json3-dev libopenmesh-dev libcli11-dev
  libglfw3-dev libimgui-dev libstb-dev libgl-dev libgl1-mesa-dri libglx-mesa0 libepoxy-dev
  libtinygltf-dev  # glTF export (issue 12): Debian ships it as a shared library (TinyGLTF::TinyGLTF)
  libassimp-dev    # FBX rigs (issue 12): blend shapes as assimp anim meshes
  libgtest-dev libbenchmark-dev
  blender python3-numpy  # tests/core/blender_import_test.cpp imports our .glb with Blender's glTF add-on
  xvfb xauth ccache
  clang libclang-rt-dev  # the sanitizer build and the fuzzers (issue 10): clang, ASan/UBSan/libFuzzer runtimes
  slurm-wlm munge        # tests/core/slurm_batch_test.cpp runs a throwaway one-node cluster (issue 15)
)

# tests/core/gltf_validator_test.cpp runs Khronos' glTF-Validator (npm) with node: Debian's nodejs and npm, unless a
# node with npm is already installed (another vendor's nodejs package bundles npm and conflicts with Debian's).
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "blendmap: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
    echo "blendmap: need root to install: ${missing[*]} (run as root or install sudo)" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
