#!/usr/bin/env bash
# Rewrites tests/golden/*.png from the current renderer (OSMesa llvmpipe). Look at every
# changed image (git diff --stat tests/golden) before committing it.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/build.sh
VOLRAY_UPDATE_GOLDEN=1 ./build/tests/volray_gl_tests --gtest_filter='*Golden*'
git status --short tests/golden
