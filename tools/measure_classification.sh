#!/usr/bin/env bash
# Frame time and error of each classification mode on the real CT (issue 3's figures):
# 512 x 512, steps of 1 and 0.25 voxel (smallest spacing), RMSE against a
# post-interpolative render at 0.02 voxel; SCENE=... picks another scene. Prints a Markdown table; renders go to $OUT
# (default out/classification).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${OUT:-out/classification}
mkdir -p "$out"
scene=${SCENE:-data/scenes/cranium_ct.json}
voxel=0.9570312
step() { python3 -c "print($voxel * $1)"; }
frame() { python3 -c 'import json,sys; print("%.1f" % json.load(sys.stdin)["frame_ms"])'; }
./build/volray render $scene --step "$(step 0.02)" -o "$out/reference.exr" >/dev/null
echo "| mode | step (voxel) | frame ms (median of 5) | RMSE vs post @ 0.02 voxel |"
echo "| --- | --- | --- | --- |"
for s in 1 0.25; do
  for mode in post pre preintegrated; do
    ms=$(./build/volray render $scene --classify $mode --step "$(step $s)" --repeat 5 \
         -o "$out/${mode}_$s.exr" --json | frame)
    rmse=$(./build/volray compare "$out/${mode}_$s.exr" "$out/reference.exr" --json |
           python3 -c 'import json,sys; print("%.5f" % json.load(sys.stdin)["rmse"])')
    echo "| $mode | $s | $ms | $rmse |"
  done
done
