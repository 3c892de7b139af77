#!/usr/bin/env bash
# Installs every build and run dependency of volray from Debian bookworm's packages.
# Idempotent: packages already present are skipped, so it is cheap to call every time.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkg-config python3 git
  libvtk9-dev            # readers only (IO modules); VTK's rendering is never linked
  libvtk-dicom-dev       # DICOM series (vtk-dicom)
  libgdcm-tools          # gdcmconv: the tests make compressed DICOM with it
  zlib1g-dev
  libopenimageio-dev     # image files and image comparison
  libglm-dev libglfw3-dev libimgui-dev   # the viewer: window (GLFW) and panels (Dear ImGui)
  libosmesa6-dev libegl-dev libegl-mesa0 libgl1-mesa-dri   # offscreen GL: OSMesa and EGL (llvmpipe)
  nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  fonts-dejavu-core      # annotations and the bench plot: text (OpenImageIO renders it with FreeType)
  ffmpeg                 # batch movies (.mp4, .webm, .gif): the ffmpeg and ffprobe programs
  xvfb xdotool x11-apps netpbm   # the viewer's tests: an X server, real input, xwd screenshots
  slurm-wlm munge parallel       # the cluster test: a single-node Slurm, GNU parallel
  pybind11-dev python3-dev python3-venv   # the Python module, and its tests' environment
  python3-pydicom python3-nibabel         # real files other tools wrote: their test files (DICOM, MINC)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "volray setup: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
