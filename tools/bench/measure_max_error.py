#!/usr/bin/env python3
"""--max-error against the truth and against the best fixed setting, on the real CT and MRI,
unshaded and shaded, for E = 1/255, 4/255, 16/255 (the issue's table).

  tools/bench/measure_max_error.py [VOLRAY] [SIZE] [LABEL]   (SIZE: 256; LABEL: only rows of that data)

For each row: the chosen classification and step, the estimate, the true RMSE against
`volray reference` (RGB, EXR files, no 8-bit rounding), the final frame's time and the
probes' time; and the fastest fixed setting (post or pre-integrated, steps 4 to 1/16 voxel)
whose true RMSE meets E. The chosen setting and that fixed one are then timed again in
alternation (three runs of 5 frames each, the median of the run medians), because runs of
one setting in separate processes differ by up to 40% on this shared machine; `segments`
is the ratio of segments per ray (1 / step), the cost the choice is made on.
"""
import statistics
import json
import os
import subprocess
import sys
import tempfile

VOLRAY = sys.argv[1] if len(sys.argv) > 1 else "build/volray"
SIZE = int(sys.argv[2]) if len(sys.argv) > 2 else 256
ONLY = sys.argv[3] if len(sys.argv) > 3 else ""  # rows whose data label contains this
DATA = [("CT", "data/cranium_ct.vti", []), ("MRI", "data/mri/ch2better.nii.gz", []),
        ("CT, 40-HU peak", "data/scenes/cranium_ct_narrow.json", []),
        ("MRI, 8-unit peak", "data/scenes/mri_ch2better_narrow.json", [])]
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


def timed(volume, extra):
    path = os.path.join(work, "timing.exr")
    return json.loads(volray("render", volume, "--size", "%dx%d" % (SIZE, SIZE), "--json",
                             "--repeat", "5", "-o", path, *extra))["frame_ms"]


def alternate(volume, a, b, runs=3):
    ta, tb = [], []
    for _ in range(runs):
        ta.append(timed(volume, a))
        tb.append(timed(volume, b))
    return statistics.median(ta), statistics.median(tb)


print("| data | shading | E | chosen | step mm | estimate | true RMSE | est/true | probes ms |"
      " fastest fixed meeting E | frame ms chosen / fixed | ratio | segments |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for label, volume, base in DATA:
    if ONLY not in label:
        continue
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
            spacing_step = None
            timing, ratio, segments = "-", "-", "-"
            if best:
                chosen_flags = extra + ["--classification", m["classification"], "--step",
                                        "%.6f" % m["step_mm"]]
                fixed_flags = extra + ["--classification", best[2], "--step", best[3]]
                t_chosen, t_fixed = alternate(volume, chosen_flags, fixed_flags)
                fixed_mm = json.loads(volray("render", volume, "--size", "8x8", "--json", "-o",
                                             os.path.join(work, "s.exr"), *fixed_flags))
                fixed_mm = fixed_mm["frame"]["step_mm"]
                timing = "%.1f / %.1f" % (t_chosen, t_fixed)
                ratio = "%.2f" % (t_chosen / t_fixed)
                segments = "%.2f" % (fixed_mm / m["step_mm"])
            print("| %s | %s | %d/255 | %s%s | %.3f | %.4f | %.4f | %.2f | %.0f | %s | %s | %s | %s |" % (
                label, shading, e, m["classification"], "" if m["met"] else " (NOT met)",
                m["step_mm"], m["estimated_rmse"], truth,
                m["estimated_rmse"] / truth if truth > 0 else float("inf"), m["probe_ms"],
                "%s %s (RMSE %.4f)" % (best[2], best[3], best[1]) if best else "none",
                timing, ratio, segments), flush=True)
