#!/usr/bin/env bash
# Regenerates the pictures in data/readme/ from the real data (run tools/fetch_data.sh
# first). Side-by-side panels are joined with oiiotool (Debian's openimageio-tools).
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v oiiotool >/dev/null || apt-get install -y -qq --no-install-recommends openimageio-tools >/dev/null
v=./build/volray
d=data/readme
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

$v render data/scenes/cranium_ct.json -o $d/cranium_ct.png
$v render data/cranium_ct.vti --tf ct-skin-bone --azimuth 30 --elevation 10 -o $d/cranium_ct_skin.png
$v render data/mri/ch2better.nii.gz -o $d/mri_ch2better.png

# Classification modes: the narrow TF at a coarse step shows what each mode costs.
for mode in post pre preintegrated; do
  $v render data/scenes/cranium_ct_narrow.json --classify $mode --step 0.957 --size 384x384 -o "$tmp/$mode.png"
done
$v render data/scenes/cranium_ct_narrow.json --step 0.0191 --size 384x384 -o "$tmp/reference.png"
oiiotool "$tmp/post.png" "$tmp/pre.png" "$tmp/preintegrated.png" "$tmp/reference.png" --mosaic 4x1 -o $d/classification_narrow.png

for p in ct-bone ct-skin-bone ct-soft-tissue ct-lung ct-angio; do
  $v render data/cranium_ct.vti --tf $p --size 256x256 -o "$tmp/$p.png"
done
$v render data/mri/ch2.nii.gz --tf mri-t1-brain --size 256x256 -o "$tmp/mri.png"
oiiotool "$tmp"/ct-bone.png "$tmp"/ct-skin-bone.png "$tmp"/ct-soft-tissue.png "$tmp"/ct-lung.png \
  "$tmp"/ct-angio.png "$tmp"/mri.png --mosaic 6x1 -o $d/presets.png

# Shading models and blend modes: the CT (top) and the MRI (bottom).
ct=(data/cranium_ct.vti --size 256x256)
mr=(data/mri/ch2better.nii.gz --size 256x256)
$v render "${ct[@]}" --shading blinn-phong -o "$tmp/ct_bp.png"
$v render "${ct[@]}" --shading cook-torrance -o "$tmp/ct_ct.png"
$v render "${ct[@]}" --blend isosurface --iso 400 --shading blinn-phong -o "$tmp/ct_iso.png"
$v render "${ct[@]}" --blend mip --tf grey -o "$tmp/ct_mip.png"
$v render "${ct[@]}" --blend average --tf grey -o "$tmp/ct_avg.png"
$v render "${mr[@]}" --shading blinn-phong -o "$tmp/mr_bp.png"
$v render "${mr[@]}" --shading cook-torrance -o "$tmp/mr_ct.png"
$v render "${mr[@]}" --blend isosurface --iso 60 --shading blinn-phong --tf grey -o "$tmp/mr_iso.png"
$v render "${mr[@]}" --blend mip --tf grey -o "$tmp/mr_mip.png"
$v render "${mr[@]}" --blend average --tf grey -o "$tmp/mr_avg.png"
oiiotool "$tmp"/ct_bp.png "$tmp"/ct_ct.png "$tmp"/ct_iso.png "$tmp"/ct_mip.png "$tmp"/ct_avg.png \
  "$tmp"/mr_bp.png "$tmp"/mr_ct.png "$tmp"/mr_iso.png "$tmp"/mr_mip.png "$tmp"/mr_avg.png \
  --mosaic 5x2 -o $d/shading_blend.png
# Noisy normals: central differences against the Sobel-smoothed gradient, close up.
close=(data/cranium_ct.vti --size 384x384 --shading blinn-phong)
$v render "${close[@]}" -o "$tmp/central.png"
$v render "${close[@]}" --gradient sobel -o "$tmp/sobel.png"
oiiotool "$tmp"/central.png "$tmp"/sobel.png --mosaic 2x1 -o $d/gradients.png
# A batch turntable: 8 views of the CT in one process, joined as a strip.
$v batch --scene data/scenes/cranium_ct.json --orbit 8 --elevation 10 --progress none \
  -o "$tmp/turn/{name}_{frame:02}.png" data/cranium_ct.vti >/dev/null
oiiotool "$tmp"/turn/cranium_ct_0{0..7}.png --mosaic 8x1 --resize 1536x192 -o $d/batch_orbit.png
# Cropping: the whole head, a crop box (the right half), an oblique clip plane, an axial crop.
cut=(data/cranium_ct.vti --tf ct-skin-bone --azimuth 30 --elevation 10 --shading blinn-phong --size 320x320)
$v render "${cut[@]}" -o "$tmp/whole.png"
$v render "${cut[@]}" --crop=0,122,0,244,0,160.5 -o "$tmp/crop.png"
$v render "${cut[@]}" --clip-plane 122,140,80,0,-1,0.3 -o "$tmp/clip.png"
$v render "${cut[@]}" --crop=0,244,0,244,0,60 -o "$tmp/axial.png"
oiiotool "$tmp"/whole.png "$tmp"/crop.png "$tmp"/clip.png "$tmp"/axial.png --mosaic 4x1 -o $d/cropping.png
# Light through the volume (CONTRACT §10), the CT (top) and the MRI (bottom): surface
# shading under the headlight; single scattering lit from the upper left with shadow
# rays, with the light volume, and blended with the surface shading.
lit=(--model single-scattering --light-intensity 18)
ctv=(data/cranium_ct.vti --azimuth 30 --elevation 10 --size 320x320)
ctl=(--light-direction 1.366,-0.366,1)
mrv=(data/mri/ch2better.nii.gz --azimuth 30 --elevation 10 --size 320x320)
mrl=(--light-direction -0.5,-1.2,1)
for s in ct mr; do
  if [ $s = ct ]; then view=("${ctv[@]}"); light=("${ctl[@]}"); else view=("${mrv[@]}"); light=("${mrl[@]}"); fi
  $v render "${view[@]}" --shading blinn-phong -o "$tmp/l_${s}_surface.png"
  $v render "${view[@]}" "${lit[@]}" "${light[@]}" -o "$tmp/l_${s}_rays.png"
  $v render "${view[@]}" "${lit[@]}" "${light[@]}" --shadows light-volume -o "$tmp/l_${s}_volume.png"
  $v render "${view[@]}" "${lit[@]}" "${light[@]}" --shading blinn-phong -o "$tmp/l_${s}_blend.png"
done
oiiotool "$tmp"/l_ct_{surface,rays,volume,blend}.png "$tmp"/l_mr_{surface,rays,volume,blend}.png \
  --mosaic 4x2 -o $d/lighting.png
# The lecture's other integrators on the CT: emission-absorption, emission only (a bright
# projection of what emits), absorption only (the background seen through the head).
$v render "${ctv[@]}" -o "$tmp/m_ea.png"
$v render "${ctv[@]}" --model emission-only --tf attenuation -o "$tmp/m_eo.png"
$v render "${ctv[@]}" --model absorption-only --tf attenuation --background 1,1,1 -o "$tmp/m_ao.png"
oiiotool "$tmp"/m_ea.png "$tmp"/m_eo.png "$tmp"/m_ao.png --mosaic 3x1 -o $d/optical_models.png
# A NaN-masked statistical map (tools/data/make_masked_map.py): the template it is masked by,
# the map with the hot preset, its MIP.
python3 tools/data/make_masked_map.py data/mri/ch2.nii.gz "$tmp/map.nii"
mm=(--azimuth 30 --elevation 10 --size 320x320)
$v render data/mri/ch2.nii.gz --tf mri-t1-brain "${mm[@]}" -o "$tmp/mm_anatomy.png"
$v render "$tmp/map.nii" --tf hot "${mm[@]}" -o "$tmp/mm_map.png" 2>/dev/null
$v render "$tmp/map.nii" --tf grey --blend mip "${mm[@]}" -o "$tmp/mm_mip.png" 2>/dev/null
oiiotool "$tmp"/mm_anatomy.png "$tmp"/mm_map.png "$tmp"/mm_mip.png --mosaic 3x1 -o $d/masked_map.png
# The viewer (tools/figures/readme_viewer_shot.py drives it on its own Xvfb): data/readme/viewer.png
python3 tools/figures/readme_viewer_shot.py $v data/cranium_ct.vti $d/viewer.png
# The viewer four-up (CONTRACT §15) on the CT and the MRI, and a sagittal montage headless.
python3 tools/figures/readme_viewer_shot.py $v data/cranium_ct.vti $d/viewer_four_up.png \
  --layout four-up --tf ct-skin-bone --shading blinn-phong --slice-window 1000 --slice-level 400
python3 tools/figures/readme_viewer_shot.py $v data/mri/ch2better.nii.gz $d/viewer_four_up_mri.png \
  --layout four-up --tf mri-t1-brain --shading blinn-phong
$v slice data/mri/ch2better.nii.gz -o $d/slice_montage.png --plane sagittal --montage 12 --size 192x192

# Several volumes (CONTRACT §12): the CT with its skin mask as a faint medium, the CT tinted
# by its two masks, the AAL atlas tinting ch2better, the CT with itself as an overlay
# through another TF (two intensity volumes).
$v render data/scenes/cranium_ct_masks.json --size 256x256 -o "$tmp/masks_medium.png"
$v render data/cranium_ct.vti --labels data/cranium_masks.vti --label-table data/cranium_masks.txt \
  --label-mode tint --tf ct-skin-bone --shading blinn-phong --azimuth 35 --size 256x256 -o "$tmp/masks_tint.png"
$v render data/scenes/mri_ch2better_aal.json --size 256x256 -o "$tmp/aal.png"
$v render data/cranium_ct.vti --overlay data/cranium_ct.vti --overlay-tf ct-soft-tissue --tf ct-bone \
  --shading blinn-phong --azimuth 35 --size 256x256 -o "$tmp/overlay.png"
oiiotool "$tmp/masks_medium.png" "$tmp/masks_tint.png" "$tmp/aal.png" "$tmp/overlay.png" --mosaic 4x1 \
  -o $d/multi_volume.png

# Figures and movies (CONTRACT §13, §14): the CT annotated (orientation cube, the TF's colour
# bar in HU, a scale bar, a label), and a 24-frame turntable GIF of the annotated view.
fig=(data/cranium_ct.vti --tf ct-skin-bone --shading blinn-phong --azimuth 30 --elevation 10
  --size 512x448 --orientation-marker --color-bar --units HU --scale-bar)
$v render "${fig[@]}" --label "{name}: ct-skin-bone, Blinn-Phong, azimuth {camera.azimuth}" \
  -o $d/annotated_figure.png
$v batch --scene data/scenes/cranium_ct.json --orbit 24 --elevation 10 --size 256x256 \
  --orientation-marker --label "{name}, view {frame}" --fps 12 --progress none \
  -o $d/turntable.gif data/cranium_ct.vti >/dev/null
rm -f $d/turntable.gif.json

# The README's Python example (the module from this build; tools/python_env.sh's venv).
bash tools/python_env.sh
PYTHONPATH=build/python build/python-venv/bin/python tools/figures/python_example.py
