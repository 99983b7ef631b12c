#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with ctest
# (Vulkan validation on: tests set MESHWAVE_VALIDATION=1), then the bad-input
# corpus under AddressSanitizer and UBSan in build-asan/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
ctest --test-dir build --output-on-failure -j2 --timeout 900
if [ -x tools/test_sanitized.sh ]; then bash tools/test_sanitized.sh; fi
