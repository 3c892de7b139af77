#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), then configures and builds with the release
# preset (Ninja, ./build).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
[ -f build/build.ninja ] || cmake --preset release >/dev/null
cmake --build --preset release
