#!/usr/bin/env bash
# Builds another commit's volray (no tests) in a worktree under /tmp and prints the binary's
# path, for an interleaved comparison with tools/bench/ab_render.py:
#   tools/bench/ab_render.py 5 scenes.txt "$(tools/bench/build_commit.sh COMMIT)" build/volray
set -euo pipefail
cd "$(dirname "$0")/../.."
[ $# -eq 1 ] || { sed -n 2,5p "$0"; exit 2; }
tree=/tmp/volray-commit-$(git rev-parse --short "$1")
[ -d "$tree" ] || git worktree add -q --detach "$tree" "$1"
(cd "$tree" && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DVOLRAY_BUILD_TESTS=OFF \
   >/dev/null && cmake --build build --target volray >/dev/null)
echo "$tree/build/volray"
