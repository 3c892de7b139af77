#!/usr/bin/env bash
# Fetches the real CT and MRI from Debian's packages (apt-get download; no other network)
# and converts the CT to data/cranium_ct.vti. Fetched and converted files are git-ignored.
#   CT:  Cranium.inv3 from invesalius-examples -> data/cranium_ct.vti, and its two masks ->
#        data/cranium_masks.vti (a label map) with data/cranium_masks.txt (ITK-SNAP labels)
#   MRI: ch2.nii.gz, ch2better.nii.gz from mricron-data -> data/mri/
# Idempotent: does nothing when the files are already there.
set -euo pipefail
cd "$(dirname "$0")/.."
data=$PWD/data
fetched=$data/fetched
mkdir -p "$fetched" "$data/mri"

download() {  # $1 = package; leaves its .deb unpacked under $fetched/$1
  local pkg=$1
  [ -d "$fetched/$pkg" ] && return 0
  local tmp
  tmp=$(mktemp -d)
  chmod 777 "$tmp"  # apt-get download runs as _apt where it can
  if ! (cd "$tmp" && apt-get download -qq "$pkg" 2>/dev/null); then
    apt-get update -qq && (cd "$tmp" && apt-get download -qq "$pkg")
  fi
  dpkg -x "$tmp"/"$pkg"_*.deb "$tmp/x"
  mv "$tmp/x" "$fetched/$pkg"
  rm -rf "$tmp"
}

# A CT an older conversion wrote (its rows flipped: the face at +y) is converted again.
marker="volray cranium conversion 2"
if [ -f "$data/cranium_ct.vti" ] && [[ "$(head -c 400 "$data/cranium_ct.vti")" != *"$marker"* ]]; then
  echo "tools/fetch_data.sh: $data/cranium_ct.vti is an older conversion: converting again" >&2
  rm -f "$data/cranium_ct.vti"
fi
if [ ! -f "$data/cranium_ct.vti" ]; then
  download invesalius-examples
  python3 tools/data/convert_cranium.py \
    "$fetched/invesalius-examples/usr/share/doc/invesalius-examples/examples/Cranium.inv3" \
    "$data/cranium_ct.vti"
fi
if [ ! -f "$data/cranium_masks.vti" ] || [ ! -f "$data/cranium_masks.txt" ]; then
  download invesalius-examples
  python3 tools/data/convert_cranium_masks.py \
    "$fetched/invesalius-examples/usr/share/doc/invesalius-examples/examples/Cranium.inv3" \
    "$data/cranium_masks.vti" "$data/cranium_masks.txt"
fi
if [ ! -f "$data/mri/ch2.nii.gz" ] || [ ! -f "$data/mri/ch2better.nii.gz" ]; then
  download mricron-data
  cp "$fetched/mricron-data/usr/share/mricron/templates/ch2.nii.gz" \
     "$fetched/mricron-data/usr/share/mricron/templates/ch2better.nii.gz" "$data/mri/"
  echo "wrote $data/mri/ch2.nii.gz, ch2better.nii.gz"
fi
