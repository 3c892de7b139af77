#!/usr/bin/env bash
# The README's first command: install, build, fetch the real head CT, render it.
#   tools/quickstart.sh [OUT.png]      (default out/cranium_ct.png)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/cranium_ct.png}
bash tools/build.sh volray   # only what it runs; tools/test.sh builds the rest
bash tools/fetch_data.sh
mkdir -p "$(dirname "$out")"
./build/volray render data/scenes/cranium_ct.json -o "$out"
echo "open $out to see the skull"
