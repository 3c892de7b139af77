#!/usr/bin/env bash
# Frame time of the current build against another commit's, alternating runs of the same
# render so that both see the same machine noise. Builds COMMIT in a worktree under /tmp.
#   tools/bench_against_commit.sh COMMIT [N] [render arguments...]
# default: 9 runs each of the real CT's default scene at 512 x 512 (--repeat 3 per run).
# It reads the human line ("frame X ms"), not --json, because older commits lack --json.
set -euo pipefail
cd "$(dirname "$0")/.."
commit=$1
n=${2:-9}
shift $(( $# >= 2 ? 2 : 1 ))
[ $# -gt 0 ] || set -- data/scenes/cranium_ct.json
tree=/tmp/volray-bench-$(git rev-parse --short "$commit")
[ -d "$tree" ] || git worktree add -q --detach "$tree" "$commit"
(cd "$tree" && cmake --preset release -DVOLRAY_BUILD_TESTS=OFF >/dev/null && cmake --build --preset release >/dev/null)
python3 - "$n" "$tree/build/volray" ./build/volray "$@" <<'PY'
import re, statistics, subprocess, sys, tempfile
n, old, new, args = int(sys.argv[1]), sys.argv[2], sys.argv[3], sys.argv[4:]
times = {old: [], new: []}
with tempfile.TemporaryDirectory() as tmp:
    for _ in range(n):
        for exe in (old, new):
            out = subprocess.run([exe, "render", *args, "--repeat", "3", "-o", f"{tmp}/b.png"],
                                 check=True, capture_output=True, text=True).stdout
            times[exe].append(float(re.search(r"frame ([0-9.]+) ms", out).group(1)))
mo, mn = statistics.median(times[old]), statistics.median(times[new])
print(f"other commit: median frame {mo:.1f} ms (min {min(times[old]):.1f}, max {max(times[old]):.1f})")
print(f"this build:   median frame {mn:.1f} ms (min {min(times[new]):.1f}, max {max(times[new]):.1f})")
print(f"ratio this / other: {mn / mo:.3f} over {n} alternating runs")
PY
