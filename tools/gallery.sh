#!/usr/bin/env bash
# Regenerates the README gallery, docs/images/*.png and docs/images/README.md,
# from real meshwave commands on the shared meshes, so anyone can rebuild
# them: tools/gallery.sh [MESHWAVE [DATA]]
#   MESHWAVE  the built tool (default build/meshwave, else build-*/meshwave)
#   DATA      the shared meshes (default ../shared/data beside the checkout)
# Each section runs only when its command is compiled in (see `meshwave
# --help`); the index lists every picture with the exact command that made it.
# Pictures are small PNGs (a few hundred KB in all).
set -euo pipefail
cd "$(dirname "$0")/.."
MESHWAVE=${1:-${MESHWAVE:-}}
if [[ -z "$MESHWAVE" ]]; then
  for candidate in build/meshwave build-*/meshwave; do
    if [[ -x "$candidate" ]]; then MESHWAVE=$candidate; break; fi
  done
fi
DATA=${2:-${DATA:-../shared/data}}
OUT=docs/images
[[ -x "$MESHWAVE" ]] || { echo "gallery.sh: no meshwave binary (build first: tools/build.sh)" >&2; exit 2; }
[[ -d "$DATA" ]] || { echo "gallery.sh: no mesh folder $DATA" >&2; exit 2; }
mkdir -p "$OUT"
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
INDEX=$WORK/README.md

has_command() { "$MESHWAVE" --help | grep -qE "^  $1 "; }

# The arguments as one shell-quoted line, with the data and scratch folders
# written as ../shared/data and $WORK.
shown_command() {
  local out="" arg
  for arg in "$@"; do
    if [[ "$arg" =~ ^[A-Za-z0-9_./,:=+-]+$ ]]; then out+="$arg "; elif [[ "$arg" != *"'"* ]]; then out+="'$arg' "; else out+="$(printf '%q' "$arg") "; fi
  done
  out=${out//$DATA/../shared/data}
  out=${out//$WORK/\$WORK}
  printf '%s' "${out% }"
}

# run NAME.png CAPTION -- meshwave ARGS...: runs the command, records it in the index.
run() {
  local name=$1 caption=$2
  shift 3
  echo "gallery.sh: $name" >&2
  "$MESHWAVE" "$@" --quiet >/dev/null || return 1
  printf '| ![%s](%s) | %s<br>`meshwave %s` |\n' "$name" "$name" "$caption" "$(shown_command "$@")" >>"$INDEX"
}

cat >"$INDEX" <<'HEADER'
# Gallery

Made by `tools/gallery.sh` from the commands shown (`../shared/data` holds the
shared meshes; `$WORK` is the script's scratch folder). Rerun it after a change
to regenerate every picture; pictures of commands not compiled in are skipped.

| picture | what and how |
|---|---|
HEADER

SIZE=320x240
run render_duck.png "Duck.glb (welded, closed genus 0), smooth shading, in its node's world space" -- \
  render "$DATA/Duck.glb" -o "$OUT/render_duck.png" --size $SIZE --view 40,20
run render_mannequin.png "mannequin-devil.off (26k triangles, slivers; z up)" -- \
  render "$DATA/mannequin-devil.off" -o "$OUT/render_mannequin.png" --size $SIZE --up z --view 20,10

# Optional sections: a failing one is reported and skipped, and the script
# exits 1 at the end (after writing the pictures that worked).
FAILED=()

# The demo's edit and filters, before and after (the demo's own disc, z up).
section_demo() {
  echo "gallery.sh: meshwave demo" >&2
  "$MESHWAVE" demo -o "$WORK/demo" --quiet >/dev/null || return 1
  run demo_edit.png "\`meshwave demo -o \$WORK/demo\`: its disc before (left) and after lifting the middle through the proxy with the smooth-deformation filter (right), each coloured by the distance to the other" -- \
    render "$WORK/demo/disc.glb" --compare "$WORK/demo/edited.glb" --color displacement \
    --label before --label "after: edited" -o "$OUT/demo_edit.png" --size 600x240 --up z --view 30,40 || return 1
  run demo_filters.png "\`meshwave demo -o \$WORK/demo\`: the disc's own spectrum filtered: original, enhance-details=3, smooth-details=3" -- \
    render "$WORK/demo/disc.glb" --compare "$WORK/demo/enhanced.glb" --compare "$WORK/demo/smoothed.glb" \
    --label original --label "enhance-details" --label "smooth-details" -o "$OUT/demo_filters.png" \
    --size 660x170 --up z --view 30,40
}
if has_command demo; then section_demo || FAILED+=(demo); fi

# The three sampling modes side by side on one mesh (the paper's Fig. 3/4).
section_resample() {
  local mode
  for mode in regular zhou adaptive; do
    echo "gallery.sh: meshwave resample --sampling $mode" >&2
    "$MESHWAVE" resample "$DATA/mushroom.off" --sampling $mode --resolution 64 -o "$WORK/resample_$mode" \
      --quiet >/dev/null 2>"$WORK/resample_$mode.log" || { cat "$WORK/resample_$mode.log" >&2; return 1; }
  done
  run sampling_modes.png "mushroom.off resampled by \`meshwave resample ../shared/data/mushroom.off --sampling MODE --resolution 64 -o \$WORK/resample_MODE\` with MODE regular, zhou and adaptive (left to right): the regular grid is coarse on the cap, zhou follows the vertex density, adaptive is uniform on the surface" -- \
    render "$WORK/resample_regular/resampled.glb" --compare "$WORK/resample_zhou/resampled.glb" \
    --compare "$WORK/resample_adaptive/resampled.glb" --label regular --label zhou --label adaptive \
    --wireframe --shading flat -o "$OUT/sampling_modes.png" --size 660x220 --view -35,25
}
if has_command resample; then section_resample || FAILED+=(resample); fi

# A spectrum picture, once a `spectrum` command exists.
section_spectrum() {
  echo "gallery.sh: spectrum_mushroom.png" >&2
  local args=(spectrum "$DATA/mushroom.off" --resolution 128 -o "$WORK/spectrum")
  "$MESHWAVE" "${args[@]}" --quiet >/dev/null || return 1
  cp "$WORK/spectrum/spectrum.png" "$OUT/spectrum_mushroom.png"
  printf '| ![%s](%s) | %s<br>`meshwave %s` (its DIR/spectrum.png) |\n' spectrum_mushroom.png spectrum_mushroom.png \
    "log10 of the wavelet coefficients of mushroom.off's geometry signal (128 x 128 adaptive grid), channels x, y, z, subbands outlined" \
    "$(shown_command "${args[@]}")" >>"$INDEX"
}
if has_command spectrum; then section_spectrum || FAILED+=(spectrum); fi

# Detail transfer (paper §4): SheenCloth's finest levels onto the mushroom.
section_transfer() {
  echo "gallery.sh: meshwave transfer" >&2
  local args=(transfer "$DATA/mushroom.off" "$DATA/SheenCloth/SheenCloth.gltf" -o "$WORK/mushroom_cloth.glb"
    --resolution 256 --detail-levels 3)
  "$MESHWAVE" "${args[@]}" --quiet >/dev/null || return 1
  run transfer_mushroom_sheencloth.png "detail transfer: mushroom.off (left) and with the 3 finest wavelet levels of SheenCloth added along the normals (right), made by \`meshwave $(shown_command "${args[@]}")\`" -- \
    render "$DATA/mushroom.off" --compare "$WORK/mushroom_cloth.glb" --label mushroom.off \
    --label "+ 3 finest levels of SheenCloth" -o "$OUT/transfer_mushroom_sheencloth.png" --size 500x300 --up z --view 30,35
}
if has_command transfer; then section_transfer || FAILED+=(transfer); fi

# What the filters do to a surface (docs/FILTERS.md): the input, the filter on
# the decimated transform (the default before 2026-12-25: cdf97, cycle
# spinning) and the default (the stationary Haar transform).
section_filters() {
  local spec name path filter view
  for spec in "filter_mannequin-devil|$DATA/mannequin-devil.off|smooth-details=2|30,20" \
              "filter_mushroom|$DATA/mushroom.off|smooth-details=3|30,10" \
              "filter_sheencloth|$DATA/SheenCloth/SheenCloth.gltf|smooth-details=3|30,35" \
              "filter_half_cylinder|$WORK/surfaces/half_cylinder.off|smooth-details=3|200,30"; do
    IFS='|' read -r name path filter view <<<"$spec"
    if [[ "$path" == "$WORK/surfaces/"* && ! -f "$path" ]]; then
      python3 tools/make_test_surfaces.py "$WORK/surfaces" || return 1
    fi
    echo "gallery.sh: meshwave filter ($name)" >&2
    "$MESHWAVE" filter "$path" --filter "$filter" -o "$WORK/$name-default.glb" --quiet >/dev/null 2>&1 || return 1
    "$MESHWAVE" filter "$path" --filter "$filter" --filter-transform decimated -o "$WORK/$name-decimated.glb" \
      --quiet >/dev/null 2>&1 || return 1
    run "$name.png" "\`meshwave filter $(shown_command "$path") --filter $filter\`: the input, with \`--filter-transform decimated\` (middle), and the default, the stationary transform (right)" -- \
      render "$path" --compare "$WORK/$name-decimated.glb" --compare "$WORK/$name-default.glb" --label input \
      --label "decimated cdf97" --label "stationary (default)" -o "$OUT/$name.png" --size 1500x520 --view "$view" \
      --shading flat || return 1
  done
}
if has_command filter; then section_filters || FAILED+=(filters); fi

# Wavelets against Fourier on the demo's edit (the paper's Fig. 5j).
section_fourier() {
  [[ -f "$WORK/demo/disc.glb" ]] || "$MESHWAVE" demo -o "$WORK/demo" --quiet >/dev/null || return 1
  echo "gallery.sh: meshwave fourier" >&2
  "$MESHWAVE" fourier "$WORK/demo/disc.glb" --edits "$WORK/demo/edits.json" -o "$WORK/fourier" --up z \
    --quiet >/dev/null || return 1
  cp "$WORK/fourier/compare.png" "$OUT/fourier_demo_disc.png"
  printf '| ![%s](%s) | %s<br>`meshwave %s` (its DIR/compare.png) |\n' fourier_demo_disc.png fourier_demo_disc.png \
    "the demo's edit through wavelets (left) and through the 2D DFT with the same gains (right), coloured by log10 of each vertex's move" \
    "$(shown_command fourier "$WORK/demo/disc.glb" --edits "$WORK/demo/edits.json" -o "$WORK/fourier" --up z)" >>"$INDEX"
}
if has_command fourier; then section_fourier || FAILED+=(fourier); fi

# The Blender add-on (docs/BLENDER.md): a session rendered headless with
# Workbench, when Blender and the Python module beside the tool are there.
section_blender() {
  local module_dir args
  module_dir=$(dirname "$MESHWAVE")/python
  echo "gallery.sh: blender_session.png" >&2
  args=(-b --factory-startup --python tools/blender/render_session.py -- "$DATA/SheenCloth/SheenCloth.gltf"
    "$OUT/blender_session.png")
  PYTHONPATH="$module_dir${PYTHONPATH:+:$PYTHONPATH}" blender "${args[@]}" >"$WORK/blender.log" 2>&1 ||
    { cat "$WORK/blender.log" >&2; return 1; }
  printf '| ![%s](%s) | %s<br>`PYTHONPATH=build/python blender %s` |\n' blender_session.png blender_session.png \
    "the Blender add-on: SheenCloth imported by Blender's glTF importer, prepared at N = 256, the top vertex of its proxy (orange wireframe) pulled up by 0.15 x the diagonal, the cloth following through smooth-deformation; Workbench" \
    "$(shown_command "${args[@]}")" >>"$INDEX"
}
if command -v blender >/dev/null && compgen -G "$(dirname "$MESHWAVE")/python/meshwave*.so" >/dev/null; then
  section_blender || FAILED+=(blender)
fi

cp "$INDEX" "$OUT/README.md"
du -ch "$OUT"/*.png | tail -1 | sed 's/^/gallery.sh: pictures in all: /' >&2
if ((${#FAILED[@]})); then
  echo "gallery.sh: these sections failed and were skipped: ${FAILED[*]}" >&2
  exit 1
fi
