#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: `meshwave demo`
# generates a detailed disc, prepares it (parameterization, proxy, adaptive
# sampling), lifts part of it through the proxy, enhances and smooths its
# details, and writes every result (.glb + a before/after .png) to
# meshwave-demo/ (or the folder given as the first argument).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
./build/meshwave demo -o "${1:-meshwave-demo}"
