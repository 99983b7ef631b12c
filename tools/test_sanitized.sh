#!/usr/bin/env bash
# Builds only the mesh module's tests (glTF/OFF reading, the bad-input corpus,
# writing) with AddressSanitizer + UBSan into build-asan/ and runs them.
# Called by tools/test.sh; kept cheap: nothing else is built here.
set -euo pipefail
cd "$(dirname "$0")/.."
# -O1 -g1: the cheapest flags that keep ASan's reports useful (CI time).
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Sanitize -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1" \
  -DCMAKE_C_FLAGS_SANITIZE="-O1 -g1" -DMESHWAVE_SANITIZE=ON >/dev/null
targets=()
for source in tests/mesh_*_test.cpp; do
  targets+=("$(basename "${source%.cpp}")")
done
cmake --build build-asan -j2 --target "${targets[@]}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
ctest --test-dir build-asan -R '^Mesh' --no-tests=error --output-on-failure -j2 --timeout 600
