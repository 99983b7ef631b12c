#!/usr/bin/env bash
# Checks the installed C++ package (README "Library"): installs build/ into a
# fresh temporary prefix, configures and builds examples/consumer against it
# (find_package(meshwave CONFIG REQUIRED) -> meshwave::meshwave), runs it on a
# small generated disc, and checks its output: the glTF validator finds no
# error, the vertices moved, and the file is the one the installed CLI
# writes for the same filter (`meshwave filter IN --filter smooth-details=2`);
# a missing input is caught as a meshwave::Error with its one-line message.
# Also that only the public headers are installed. Called by tools/test.sh
# after the build; about 10 s on a 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
work="$(mktemp -d "${TMPDIR:-/tmp}/meshwave-package.XXXXXX")"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install build --prefix "$prefix" >/dev/null
headers="$(cd "$prefix/include" && find . -type f | sort | tr '\n' ' ')"
if [ "$headers" != "./meshwave/errors.h ./meshwave/export.h ./meshwave/meshwave.h " ]; then
  echo "test_package: the prefix has other headers than the public ones: $headers" >&2
  exit 1
fi
cmake -S examples/consumer -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null

# A small disc with a bump and a fine ripple (a polar mesh of 48 rings x 144 segments) as OFF.
python3 - "$work/disc.off" <<'PY'
import math, sys
rings, segments = 48, 144
vertices = [(0.0, 0.0, 0.15)]
for r in range(1, rings + 1):
    for s in range(segments):
        a = 2 * math.pi * s / segments
        x, y = r / rings * math.cos(a), r / rings * math.sin(a)
        vertices.append((x, y, 0.15 * math.exp(-8 * (x * x + y * y)) + 0.01 * math.sin(90 * x) * math.cos(83 * y)))
def index(r, s):
    return 0 if r == 0 else 1 + (r - 1) * segments + s % segments
faces = []
for r in range(rings):
    for s in range(segments):
        if r == 0:
            faces.append((0, index(1, s), index(1, s + 1)))
        else:
            faces.append((index(r, s), index(r + 1, s), index(r + 1, s + 1)))
            faces.append((index(r, s), index(r + 1, s + 1), index(r, s + 1)))
with open(sys.argv[1], "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(vertices), len(faces)))
    f.writelines("%.9g %.9g %.9g\n" % v for v in vertices)
    f.writelines("3 %d %d %d\n" % t for t in faces)
PY

export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"
report="$("$work/consumer/consumer" "$work/disc.off" "$work/consumer.glb")"
echo "$report"
"$prefix/bin/meshwave" filter "$work/disc.off" --filter smooth-details=2 -o "$work/cli.glb" --quiet
node tools/gltf_validate.js "$work/consumer.glb" >/dev/null
move="$(echo "$report" | sed -n 's/.*largest move \([^,]*\),.*/\1/p')"
if ! python3 -c "import sys; sys.exit(0 if float('$move') > 1e-3 else 1)"; then
  echo "test_package: the consumer's output did not move (largest move '$move')" >&2
  exit 1
fi
if ! cmp -s "$work/consumer.glb" "$work/cli.glb"; then
  echo "test_package: the consumer's output differs from meshwave filter's" >&2
  exit 1
fi
# Bad input: meshwave's one-line message reaches the program as a meshwave::Error.
set +e
message="$("$work/consumer/consumer" "$work/missing.off" "$work/x.glb" 2>&1)"
code=$?
set -e
if [ "$code" != 1 ] || [ "$message" != "consumer: $work/missing.off: no such file" ]; then
  echo "test_package: the consumer's bad input gave exit $code and '$message'" >&2
  exit 1
fi
echo "test_package: ok (installed $(du -sh "$prefix" | cut -f1), consumer output equals the CLI's)"
