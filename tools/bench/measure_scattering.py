#!/usr/bin/env python3
"""What each optical model and shadow method costs and how exact it is (CONTRACT §10), on
the CT: the closing note's table for issue 15.

  tools/bench/measure_scattering.py [VOLRAY] [SIZE] [REFERENCE_SIZE]   (512, 128)

For each model: ms per frame at SIZE^2 (the median of 5 frames in one process, all rows in
one run, alternated twice: the median of the two), for the light volume its build time
(the compute pass) and its RMSE against shadow rays at the same step; then every model's
RMSE (RGB, EXR files) against `volray reference` at REFERENCE_SIZE^2 (tolerance 1e-3).
Single scattering is lit by one directional light from the upper left of the default view.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

VOLRAY = sys.argv[1] if len(sys.argv) > 1 else "build/volray"
SIZE = int(sys.argv[2]) if len(sys.argv) > 2 else 512
REF_SIZE = int(sys.argv[3]) if len(sys.argv) > 3 else 128
CT = "data/cranium_ct.vti"
LIGHT = ["--light-direction", "-1,-1,1"]
SS = ["--model", "single-scattering"] + LIGHT
ROWS = [
    ("emission-absorption", []),
    ("emission-only", ["--model", "emission-only"]),
    ("absorption-only", ["--model", "absorption-only", "--background", "1,1,1"]),
    ("single scattering, shadow rays", SS),
    ("single scattering, light volume 1/4", SS + ["--shadows", "light-volume", "--light-volume-scale", "0.25"]),
    ("single scattering, light volume 1/2", SS + ["--shadows", "light-volume"]),
    ("single scattering, light volume 1", SS + ["--shadows", "light-volume", "--light-volume-scale", "1"]),
    ("single scattering + Blinn-Phong, shadow rays", SS + ["--shading", "blinn-phong"]),
]
work = tempfile.mkdtemp(prefix="volray_scattering_")


def run(args):
    out = subprocess.run([VOLRAY] + args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def render(name, flags, size, repeat):
    path = os.path.join(work, f"{name.replace(' ', '_').replace('/', '-')}_{size}.exr")
    s = run(["render", CT, "--size", str(size), "--repeat", str(repeat), "--json", "-o", path] + flags)
    return path, s["frame_ms"], s.get("light_volume_ms", 0.0)


def rmse(a, b):
    return run(["compare", a, b, "--json"])["rmse"]


times = {name: [] for name, _ in ROWS}
builds, images = {}, {}
for sitting in range(2):
    for name, flags in ROWS:
        path, ms, build = render(name, flags, SIZE, 5)
        times[name].append(ms)
        builds.setdefault(name, []).append(build)
        images[name] = path
print(f"CT {SIZE}x{SIZE}, step 0.5 voxel (0.4785 mm), post-interpolative, llvmpipe; ms/frame:")
print("| model | ms / frame | light volume build ms | RMSE against shadow rays |")
print("| --- | --- | --- | --- |")
rays = images["single scattering, shadow rays"]
for name, _ in ROWS:
    build = statistics.median(builds[name])
    lv = "light volume" in name
    print(f"| {name} | {statistics.median(times[name]):.0f} | {f'{build:.0f}' if lv else ''} | "
          f"{f'{rmse(rays, images[name]):.4f} ({rmse(rays, images[name]) * 255:.2f}/255)' if lv else ''} |",
          flush=True)

print(f"\nAgainst the reference at {REF_SIZE}x{REF_SIZE} (tolerance 1e-3), RMSE of RGB:")
print("| model | RMSE | reference s |")
print("| --- | --- | --- |")
for name, flags in ROWS:
    if "1/4" in name or name.endswith("volume 1"):
        continue
    gpu, _, _ = render(name, flags, REF_SIZE, 1)
    ref = os.path.join(work, f"ref_{os.path.basename(gpu)}")
    ref_flags = [f for f in flags]
    for k in ("--shadows", "--light-volume-scale"):  # the reference's shadows are exact
        if k in ref_flags:
            i = ref_flags.index(k)
            del ref_flags[i:i + 2]
    start = time.monotonic()
    subprocess.run([VOLRAY, "reference", CT, "--size", str(REF_SIZE), "--tolerance", "1e-3",
                    "-o", ref] + ref_flags, check=True, capture_output=True)
    seconds = time.monotonic() - start
    e = rmse(gpu, ref)
    print(f"| {name} | {e:.5f} ({e * 255:.2f}/255) | {seconds:.0f} |", flush=True)
