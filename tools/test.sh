#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite with ctest
# (Vulkan validation and its synchronization validation on: tests set
# MESHWAVE_VALIDATION=sync), then the installed package with
# examples/consumer (tools/test_package.sh), then the suite under
# AddressSanitizer and UBSan in build-asan/ (tools/test_sanitized.sh: every
# module and the tool, the longest tests left to the Release stage), then the
# libFuzzer harnesses of tests/fuzz, built in the same build-asan/, for a
# bounded time each (tools/fuzz.sh; MESHWAVE_FUZZ_SECONDS=0 skips them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/build.sh
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
ctest --test-dir build --output-on-failure -j2 --timeout 900
bash tools/test_package.sh
if [ -x tools/test_sanitized.sh ]; then bash tools/test_sanitized.sh; fi
if [ "${MESHWAVE_FUZZ_SECONDS:-30}" != 0 ]; then MESHWAVE_FUZZ_DIR=build-asan bash tools/fuzz.sh; fi
