#!/usr/bin/env bash
# Load time and peak memory of whole `volray info` and `volray render` processes on one
# 512^3 int16 CT-like volume (256 MiB of voxels) in every format volray_bench's LoadVolume
# writes (.vti raw and zlib, .nii, .nii.gz, .mha, a 512-file DICOM series), for one or more
# volray binaries (another commit's: tools/bench/build_commit.sh builds one under /tmp).
# Medians of N runs, files cached; render is one 256^2 frame of the default scene.
#   tools/bench/measure_load.sh [DIR] [N] [BINARY...]
# defaults: /tmp/volray-load-files, 3, ./build/volray. Writes ~1.6 GB to DIR once.
set -euo pipefail
cd "$(dirname "$0")/../.."
dir=${1:-/tmp/volray-load-files}
n=${2:-3}
shift $(( $# >= 2 ? 2 : $# ))
[ $# -gt 0 ] || set -- ./build/volray
if [ ! -e "$dir/complete" ]; then
  mkdir -p "$dir"
  VOLRAY_LOAD_FILES=$dir ./build/tests/volray_bench --benchmark_filter=LoadVolume
fi
python3 - "$dir" "$n" "$@" <<'PY'
import os, statistics, subprocess, sys, tempfile
folder, n, binaries = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
files = [(".vti raw", "ct_raw.vti"), (".vti zlib", "ct.vti"), (".nii", "ct.nii"),
         (".nii.gz", "ct.nii.gz"), (".mha", "ct.mha"), ("DICOM", "dicom")]

def run(command):
    """Wall seconds and peak resident MB of one process (GNU time)."""
    with tempfile.NamedTemporaryFile() as t:
        subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", t.name, *command], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        seconds, kb = open(t.name).read().split()[-2:]
        return float(seconds), int(kb) / 1024

print("| format | binary | info s | info peak MB | render s | render peak MB |")
print("| --- | --- | --- | --- | --- | --- |")
with tempfile.TemporaryDirectory() as tmp:
    for label, name in files:
        path = os.path.join(folder, name)
        for exe in binaries:
            info = [run([exe, "info", path]) for _ in range(n)]
            render = [run([exe, "render", path, "--size", "256", "-o", f"{tmp}/x.png"])
                      for _ in range(n)]
            med = lambda rows, k: statistics.median(r[k] for r in rows)
            print(f"| {label} | {exe} | {med(info, 0):.2f} | {med(info, 1):.0f} | "
                  f"{med(render, 0):.2f} | {med(render, 1):.0f} |", flush=True)
PY
