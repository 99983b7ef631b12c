#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang (ASan + UBSan) in
# MESHWAVE_FUZZ_DIR (default build-fuzz/), writes their seed corpora
# (<dir>/make_seeds), and runs each
# harness for MESHWAVE_FUZZ_SECONDS seconds (default 30), MESHWAVE_FUZZ_JOBS
# at a time (default 2). Fails on any finding: a crash, a sanitizer report, a
# leak, an exception other than the library's own, a timeout or running out of
# memory; the input is left in <dir>/findings/<harness>/ and the harness's
# log is printed. Called by tools/test.sh; docs/TESTING.md says how to replay.
#   bash tools/fuzz.sh [HARNESS...]   (default: all: gltf off_obj_ply edits filter prepare_cache)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${MESHWAVE_FUZZ_SECONDS:-30}"
jobs="${MESHWAVE_FUZZ_JOBS:-2}"
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(gltf off_obj_ply edits filter prepare_cache)

dir="${MESHWAVE_FUZZ_DIR:-build-fuzz}"

start=$(date +%s)
# A build folder already configured for fuzzing (tools/test_sanitized.sh's
# build-asan, which tools/test.sh passes) is used as it is; otherwise only the
# harnesses are configured, -O1 -g1 as there: cheap to build, readable reports.
if ! grep -q '^MESHWAVE_FUZZ:BOOL=ON' "$dir/CMakeCache.txt" 2>/dev/null; then
  cmake -S . -B "$dir" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g1" -DCMAKE_C_FLAGS_FUZZ="-O1 -g1" \
    -DMESHWAVE_FUZZ=ON -DMESHWAVE_BUILD_TESTS=OFF >/dev/null
fi
cmake --build "$dir" -j2 --target fuzzers
built=$(date +%s)

rm -rf "$dir/seeds" "$dir/findings" "$dir/logs"
mkdir -p "$dir/logs"
"$dir/make_seeds" "$dir/seeds"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# One harness: new corpus entries go to $dir/corpus/<h> (kept between
# runs of this build folder), seeds are read from $dir/seeds/<h>.
run_one() {
  local h="$1"
  mkdir -p "$dir/corpus/$h" "$dir/findings/$h"
  local dict=()
  [ -f "tests/fuzz/$h.dict" ] && dict=("-dict=tests/fuzz/$h.dict")
  if "$dir/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$dir/findings/$h/" "${dict[@]}" "$dir/corpus/$h" "$dir/seeds/$h" \
    >"$dir/logs/$h.log" 2>&1; then
    echo "fuzz: $h: $(grep -o 'stat::number_of_executed_units: *[0-9]*' "$dir/logs/$h.log" | grep -o '[0-9]*$') runs, no finding" >&2
  else
    echo "fuzz: $h: FINDING (log: $dir/logs/$h.log; input: $dir/findings/$h/)" >&2
    tail -n 60 "$dir/logs/$h.log" >&2
    return 1
  fi
}
export -f run_one
export seconds dir

status=0
printf '%s\n' "${harnesses[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one "$@"' _ {} || status=1
echo "fuzz: build $((built - start)) s, fuzzing $(($(date +%s) - built)) s" >&2
exit $status
