#!/usr/bin/env bash
# Regenerates the committed OpenGL 4.5 core loader in src/gl/glad (glad2, reproducible:
# uses the Khronos XML bundled with the glad2 package, no download).
set -euo pipefail
cd "$(dirname "$0")/../.."
python3 -m pip install -q 'glad2==2.0.8'
rm -rf src/gl/glad
glad --reproducible --quiet --api gl:core=4.5 --extensions GL_KHR_debug --out-path src/gl/glad c
