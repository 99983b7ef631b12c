#!/usr/bin/env bash
# The test suite under AddressSanitizer + UBSan in build-asan/ (tools/test.sh's
# second stage): the libraries and the tool built with
# -fsanitize=address,undefined by clang (-O1 -g1), with the test executables of
# MESHWAVE_ASAN_TARGETS, and ctest on every test of them except those matched
# by MESHWAVE_ASAN_EXCLUDE. The default targets cover every module and the
# tool (its CLI tests run the sanitized meshwave), sized for CI on 2 cores
# (docs/TESTING.md "Sanitizers"); MESHWAVE_ASAN_TARGETS=all builds and runs
# the whole suite. The GPU tests run on lavapipe with the validation layer as
# in the Release stage. LeakSanitizer checks the modules that never load the
# Vulkan driver (mesh, io, generate, param, proxy); the others run with
# detect_leaks=0: lavapipe keeps an allocation in a global it initializes
# once (pthread_once), the Vulkan loader unloads the driver at
# vkDestroyInstance, and LeakSanitizer then reports it from an unnamed
# "<unknown module>" that no suppression can name (preloading the driver keeps
# it reachable, but the preload reaches the tests' node and python children).
# A Vulkan object meshwave forgets to destroy is still caught there: the
# validation layer reports it at vkDestroyDevice and the tests fail on it.
#   bash tools/test_sanitized.sh [ctest args...]   e.g. -R '^Mesh' to run a part
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
# One clang build serves this stage and the fuzz stage (tools/fuzz.sh
# MESHWAVE_FUZZ_DIR=build-asan): MESHWAVE_FUZZ compiles every module with ASan,
# UBSan and libFuzzer's coverage instrumentation, whose callbacks the ASan
# runtime provides in the test executables; only the harnesses link libFuzzer.
# -O1 -g1: the cheapest flags that keep the reports useful (CI time).
# (No Python module here: an ASan-built extension cannot load into Debian's
# uninstrumented python3; the Release stage runs its tests.)
cmake -S . -B build-asan -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g1" -DCMAKE_C_FLAGS_FUZZ="-O1 -g1" \
  -DMESHWAVE_FUZZ=ON -DMESHWAVE_BUILD_PYTHON=OFF >/dev/null
default_targets="mesh_adjacency_test io_bad_input_test mesh_cut_test io_asset_test mesh_surface_change_test
  mesh_topology_test mesh_vertex_rotations_test io_write_test generate_meshes_test param_amg_test param_parameterize_test
  param_huge_pages_test proxy_build_test
  sampling_input_test sampling_locate_test sampling_measures_test sampling_equalize_test wavelet_signal_test
  wavelet_transform_test synth_filter_test synth_mask_test synth_synthesize_test synth_stationary_test fourier_fft_test
  fourier_edit_test gpu_reduce_test gpu_texel_gather_test pipeline_edits_test pipeline_session_test
  pipeline_prepare_cache_test pipeline_landmarks_test pipeline_inverse_sampling_test render_distance_test
  cli_info_test cli_edit_test cli_formats_test"
targets="${MESHWAVE_ASAN_TARGETS:-$default_targets}"
if [ "$targets" = all ]; then
  cmake --build build-asan -j2
else
  # shellcheck disable=SC2086
  cmake --build build-asan -j2 --target meshwave fuzzers $targets
fi
built=$(date +%s)
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
asan_options="${ASAN_OPTIONS:-abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Test executables not built have a placeholder test (<name>_NOT_BUILT); the
# excluded tests are the longest of the built ones (over ~5 s in Release),
# which the Release stage runs.
exclude="${MESHWAVE_ASAN_EXCLUDE:-_NOT_BUILT|^CliEdit.PrepCacheMustMatchEveryPrepareOptionOfTheEdit\$}"
cpu_labels='^(mesh|io|generate|param|proxy)$'
ASAN_OPTIONS="detect_leaks=1:$asan_options" ctest --test-dir build-asan -L "$cpu_labels" -E "$exclude" \
  --no-tests=error --output-on-failure -j2 --timeout 900 "$@"
ASAN_OPTIONS="detect_leaks=0:$asan_options" ctest --test-dir build-asan -LE "$cpu_labels" -E "$exclude" \
  --no-tests=ignore --output-on-failure -j2 --timeout 900 "$@"
echo "sanitized stage: build $((built - start)) s, tests $(($(date +%s) - built)) s"
