#!/usr/bin/env python3
"""--max-error against the truth and against the best fixed setting, on the real CT and MRI,
unshaded and shaded, for E = 1/255, 4/255, 16/255 (the issue's table).

  tools/measure_max_error.py [VOLRAY] [SIZE]      (SIZE: 256 by default)

For each row: the chosen classification and step, the estimate, the true RMSE against
`volray reference` (RGB, EXR files, no 8-bit rounding), the final frame's time and the
probes' time; and the fastest fixed setting (post or pre-integrated, steps 4 to 1/16 voxel)
whose true RMSE meets E, timed in the same run (median of 5 frames each).
"""
import json
import os
import subprocess
import sys
import tempfile

VOLRAY = sys.argv[1] if len(sys.argv) > 1 else "build/volray"
SIZE = int(sys.argv[2]) if len(sys.argv) > 2 else 256
DATA = [("CT", "data/cranium_ct.vti", []), ("MRI", "data/mri/ch2better.nii.gz", [])]
SHADING = ["none", "blinn-phong"]
TARGETS = [1, 4, 16]
FIXED_STEPS = ["4v", "2v", "1v", "0.5v", "0.25v", "0.125v", "0.0625v"]
work = tempfile.mkdtemp(prefix="volray_max_error_")


def volray(*args):
    out = subprocess.run([VOLRAY, *args], capture_output=True, text=True, timeout=1200)
    if out.returncode != 0:
        sys.exit(out.stderr)
    return out.stdout


def render(volume, extra, name):
    path = os.path.join(work, name + ".exr")
    summary = json.loads(volray("render", volume, "--size", "%dx%d" % (SIZE, SIZE), "--json",
                                "--repeat", "5", "-o", path, *extra))
    return path, summary


def rmse(a, b):
    return json.loads(volray("compare", a, b, "--json"))["rmse"]


print("| data | shading | E | chosen | step mm | estimate | true RMSE | est/true | frame ms |"
      " probes ms | fastest fixed meeting E | its frame ms | ratio |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for label, volume, base in DATA:
    if not os.path.exists(volume):
        print("| %s | (absent: tools/fetch_data.sh) |" % label)
        continue
    for shading in SHADING:
        extra = base + ["--shading", shading]
        ref = os.path.join(work, "%s_%s_ref.exr" % (label, shading))
        volray("reference", volume, "--size", "%dx%d" % (SIZE, SIZE), "-o", ref, *extra)
        fixed = []
        for mode in ["post", "preintegrated"]:
            for step in FIXED_STEPS:
                path, s = render(volume, extra + ["--classification", mode, "--step", step],
                                 "%s_%s_%s_%s" % (label, shading, mode, step))
                fixed.append((s["frame_ms"], rmse(path, ref), mode, step))
        for e in TARGETS:
            target = e / 255.0
            path, s = render(volume, extra + ["--max-error", "%.8f" % target],
                             "%s_%s_E%d" % (label, shading, e))
            m = s["max_error"]
            truth = rmse(path, ref)
            meeting = [f for f in fixed if f[1] <= target]
            best = min(meeting) if meeting else None
            print("| %s | %s | %d/255 | %s%s | %.3f | %.4f | %.4f | %.2f | %.1f | %.0f | %s | %s | %s |" % (
                label, shading, e, m["classification"], "" if m["met"] else " (NOT met)",
                m["step_mm"], m["estimated_rmse"], truth,
                m["estimated_rmse"] / truth if truth > 0 else float("inf"), s["frame_ms"],
                m["probe_ms"],
                "%s %s (RMSE %.4f)" % (best[2], best[3], best[1]) if best else "none",
                "%.1f" % best[0] if best else "-",
                "%.2f" % (s["frame_ms"] / best[0]) if best else "-"), flush=True)
