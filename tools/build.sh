#!/usr/bin/env bash
# Installs what is missing (tools/setup.sh), then configures and builds with the release
# preset (Ninja, ./build).
#   tools/build.sh [TARGET ...]   (default: everything, tests included)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
[ -f build/build.ninja ] || cmake --preset release >/dev/null
if [ $# -gt 0 ]; then
  cmake --build --preset release --target "$@"
else
  cmake --build --preset release
fi
