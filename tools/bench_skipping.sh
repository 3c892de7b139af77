#!/usr/bin/env bash
# Empty-space skipping on against off, in one sitting: frame time (median of --repeat 5) and
# the largest difference between the two images, per blend mode, on the CT and the MRI.
#   tools/bench_skipping.sh [SIZE]     (default 512x512)
set -euo pipefail
cd "$(dirname "$0")/.."
size=${1:-512x512}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ms() { python3 -c 'import json,sys; print("%.1f" % json.load(sys.stdin)["frame_ms"])'; }
echo "| scene | config | off ms | on ms | off / on | max difference |"
echo "| --- | --- | --- | --- | --- | --- |"
run() {  # label scene args...
  local label=$1 scene=$2; shift 2
  off=$(./build/volray render "$scene" --size "$size" "$@" --skip-empty=false --repeat 5 -o "$tmp/off.exr" --json | ms)
  on=$(./build/volray render "$scene" --size "$size" "$@" --repeat 5 -o "$tmp/on.exr" --json | ms)
  diff=$(./build/volray compare "$tmp/on.exr" "$tmp/off.exr" --json |
         python3 -c 'import json,sys; print("%.2g" % json.load(sys.stdin)["max_error"])')
  echo "| $(basename "$scene" .json) | $label | $off | $on | $(python3 -c "print('%.2f' % ($off / $on))") | $diff |"
}
for scene in data/scenes/cranium_ct.json data/scenes/mri_ch2better.json; do
  run "composite post" "$scene"
  run "composite preintegrated" "$scene" --classification preintegrated
  run "composite shaded" "$scene" --shading blinn-phong
  run "mip" "$scene" --blend mip --tf grey
  run "minip" "$scene" --blend minip --tf grey
  run "isosurface" "$scene" --blend isosurface --iso 400 --shading blinn-phong
done
