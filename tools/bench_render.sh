#!/usr/bin/env bash
# Median time of `volray render` (whole process, and the frame alone) over N runs.
#   tools/bench_render.sh [N] [render arguments...]   default: 7 runs of the CT at 512x512
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-7}
shift || true
[ $# -gt 0 ] || set -- data/cranium_ct.vti --size 512x512
python3 - "$n" "$@" <<'PY'
import json, statistics, subprocess, sys, tempfile, time
n, args = int(sys.argv[1]), sys.argv[2:]
proc, frame = [], []
with tempfile.TemporaryDirectory() as tmp:
    for _ in range(n):
        start = time.perf_counter()
        out = subprocess.run(["./build/volray", "render", *args, "-o", f"{tmp}/b.png", "--json"],
                             check=True, capture_output=True, text=True).stdout
        proc.append((time.perf_counter() - start) * 1000)
        frame.append(json.loads(out)["frame_ms"])
print(f"runs {n}: process median {statistics.median(proc):.0f} ms (min {min(proc):.0f}, max {max(proc):.0f}); "
      f"frame median {statistics.median(frame):.1f} ms (min {min(frame):.1f}, max {max(frame):.1f})")
PY
