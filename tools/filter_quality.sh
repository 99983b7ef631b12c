#!/usr/bin/env bash
# Measures the filters' damage (docs/FILTERS.md, "What the filters do to a
# surface"): for each mesh and preset, `meshwave filter --json` gives the share
# of faces turned past 90 degrees (folded) and past 45, the roughness and
# curvature-energy ratios and the RMS move (/ the bounding-box diagonal).
# usage: tools/filter_quality.sh [MESHWAVE] MESH... (extra meshwave options in $FILTER_OPTIONS)
set -euo pipefail
meshwave=${MESHWAVE:-build/meshwave}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
echo "| mesh | filter | folded (> 90°) | turned > 45° | roughness after / before | curvature energy after / before | RMS move / diagonal | guard: faces repaired |"
echo "|---|---|---|---|---|---|---|---|"
for mesh in "$@"; do
  for preset in smooth-details=1 smooth-details=2 smooth-details=3 enhance-details=2; do
    # shellcheck disable=SC2086
    "$meshwave" filter "$mesh" --filter "$preset" -o "$tmp/out.glb" --json --quiet ${FILTER_OPTIONS:-} 2>/dev/null |
      python3 -c '
import json, sys
e = json.load(sys.stdin)["edit"]
s, r = e["surface"], e["fold_repair"]
print("| %s | %s | %.3g %% | %.3g %% | %.4g | %.4g | %.2g | %d of %d |" % (sys.argv[1], sys.argv[2], 100 * s["folded_share"],
      100 * s["turned_45_share"], s["roughness_ratio"], s["curvature_energy_ratio"], s["rms_move"] / e["diagonal"],
      r["turned_before"] - r["turned_after"], r["turned_before"]))
' "$(basename "$mesh")" "$preset"
  done
done
