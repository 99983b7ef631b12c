#!/usr/bin/env bash
# Installs everything meshwave's build and tests need on Debian 12, from
# Debian's packages and the npm registry (the glTF validator, pinned by
# package-lock.json). Idempotent: quiet when everything is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslang-tools
  libglm-dev libtinygltf-dev nlohmann-json3-dev libstb-dev
  libopenmesh-dev libeigen3-dev libsuitesparse-dev libopenblas-dev zlib1g-dev libkissfft-dev
  libmetis-dev
  libdraco-dev libmeshoptimizer-dev  # compressed glTF in (gltf_io/decompress.h)
  googletest libgtest-dev libbenchmark-dev
  python3 python3-numpy python3-pywt
  python3-dev pybind11-dev  # the meshwave Python module (python/)
  clang libclang-rt-14-dev llvm  # tools/fuzz.sh: clang, its libFuzzer + ASan/UBSan runtimes, llvm-symbolizer
  blender
)
# Node.js may come from elsewhere (e.g. a nodesource build that bundles npm):
# only ask Debian for it when the commands are missing.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# node_modules/.meshwave-lock holds the lock file it was installed from.
if [ ! -f node_modules/gltf-validator/package.json ] || ! cmp -s package-lock.json node_modules/.meshwave-lock; then
  echo "setup: npm ci (gltf-validator, @gltf-transform/cli)" >&2
  npm ci --no-audit --no-fund --loglevel=error >/dev/null
  cp package-lock.json node_modules/.meshwave-lock
fi
