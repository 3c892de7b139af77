#!/usr/bin/env bash
# The speed/accuracy sweeps shown in the README: the CT and the MRI, each with a smooth TF
# and a narrow one (an opacity peak a few units wide), 256 x 256, steps 1/8 to 2 voxels,
# the three classification modes. Plots to data/readme/, tables to out/sweeps/.
set -euo pipefail
cd "$(dirname "$0")/../.."
mkdir -p out/sweeps
for scene in cranium_ct cranium_ct_narrow mri_ch2better mri_ch2better_narrow; do
  ./build/volray bench data/scenes/$scene.json --size 256x256 --repeat 3 \
    --sweep step=0.125v,0.25v,0.5v,1v,2v --sweep classification=post,pre,preintegrated \
    --title "$scene, 256 x 256: error against frame time" \
    --csv out/sweeps/$scene.csv --markdown out/sweeps/$scene.md --plot data/readme/sweep_$scene.png
done
