#!/usr/bin/env bash
# Regenerates the pictures in data/readme/ from the real data (run tools/fetch_data.sh
# first). Side-by-side panels are joined with oiiotool (Debian's openimageio-tools).
set -euo pipefail
cd "$(dirname "$0")/.."
command -v oiiotool >/dev/null || apt-get install -y -qq --no-install-recommends openimageio-tools >/dev/null
v=./build/volray
d=data/readme
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$v render data/scenes/cranium_ct.json -o $d/cranium_ct.png
$v render data/cranium_ct.vti --tf ct-skin-bone --azimuth 150 --elevation 10 -o $d/cranium_ct_skin.png
$v render data/mri/ch2better.nii.gz --azimuth 180 -o $d/mri_ch2better.png

# Classification modes: the narrow TF at a coarse step shows what each mode costs.
for mode in post pre preintegrated; do
  $v render data/scenes/cranium_ct_narrow.json --classify $mode --step 0.957 --size 384x384 -o "$tmp/$mode.png"
done
$v render data/scenes/cranium_ct_narrow.json --step 0.0191 --size 384x384 -o "$tmp/reference.png"
oiiotool "$tmp/post.png" "$tmp/pre.png" "$tmp/preintegrated.png" "$tmp/reference.png" --mosaic 4x1 -o $d/classification_narrow.png

for p in ct-bone ct-skin-bone ct-soft-tissue ct-lung ct-angio; do
  $v render data/cranium_ct.vti --tf $p --azimuth 180 --size 256x256 -o "$tmp/$p.png"
done
$v render data/mri/ch2.nii.gz --tf mri-t1-brain --azimuth 180 --size 256x256 -o "$tmp/mri.png"
oiiotool "$tmp"/ct-bone.png "$tmp"/ct-skin-bone.png "$tmp"/ct-soft-tissue.png "$tmp"/ct-lung.png \
  "$tmp"/ct-angio.png "$tmp"/mri.png --mosaic 6x1 -o $d/presets.png
