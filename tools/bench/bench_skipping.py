#!/usr/bin/env python3
"""Empty-space skipping on against off, per blend mode, on the CT and the MRI: frame time
and the largest difference between the two images. The two runs of a row alternate in
order from round to round, so that they see the same machine noise; the table gives the
per-row minimum (noise only adds time) and median of `render --repeat 3`'s frame time.

usage: tools/bench/bench_skipping.py [ROUNDS] [SIZE] [BINARY]   (defaults 3, 512x512, build/volray)
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CT, MRI = "data/scenes/cranium_ct.json", "data/scenes/mri_ch2better.json"
ROWS = [(scene, label, args) for scene in (CT, MRI) for label, args in (
    ("composite post", []),
    ("composite preintegrated", ["--classification", "preintegrated"]),
    ("composite shaded", ["--shading", "blinn-phong"]),
    ("mip (grey)", ["--blend", "mip", "--tf", "grey"]),
    ("minip (grey)", ["--blend", "minip", "--tf", "grey"]),
    ("isosurface", ["--blend", "isosurface", "--iso", "400" if scene == CT else "60",
                    "--shading", "blinn-phong"]),
)]
# VTK's MIP scene: its TF is black below -200 HU, so the max starts there.
VTK_MIP_TF = {"color": [[-1024, 0, 0, 0], [-200, 0, 0, 0], [2000, 1, 1, 1], [3071, 1, 1, 1]],
              "opacity": [[-1024, 1], [3071, 1]]}


def run(binary, args, out):
    p = subprocess.run([binary, "render"] + args + ["--repeat", "3", "-o", out, "--json"],
                       capture_output=True, text=True, timeout=900, cwd=ROOT)
    if p.returncode != 0:
        sys.exit(f"render {' '.join(args)}: exit {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)["frame_ms"]


def main():
    try:
        rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    except ValueError:
        sys.exit(f"ROUNDS: not an integer: {sys.argv[1]}")
    if not 1 <= rounds <= 100:
        sys.exit(f"ROUNDS: {rounds} is outside 1..100")
    size = sys.argv[2] if len(sys.argv) > 2 else "512x512"
    binary = os.path.abspath(sys.argv[3]) if len(sys.argv) > 3 else os.path.join(ROOT, "build/volray")
    with tempfile.TemporaryDirectory() as tmp:
        tf = os.path.join(tmp, "vtk_mip_tf.json")
        with open(tf, "w") as f:
            json.dump(VTK_MIP_TF, f)
        rows = ROWS + [(CT, "mip (VTK's MIP TF)", ["--blend", "mip", "--tf", tf])]
        print("| scene | config | off ms (min / median) | on ms (min / median) | off / on (min) | max difference |")
        print("| --- | --- | --- | --- | --- | --- |")
        for scene, label, args in rows:
            base = [scene, "--size", size] + args
            times = {"off": [], "on": []}
            for r in range(rounds):
                for which in (("off", "on") if r % 2 == 0 else ("on", "off")):
                    extra = ["--skip-empty=false"] if which == "off" else []
                    times[which].append(run(binary, base + extra, os.path.join(tmp, which + ".exr")))
            cmp = subprocess.run([binary, "compare", os.path.join(tmp, "on.exr"),
                                  os.path.join(tmp, "off.exr"), "--json"],
                                 capture_output=True, text=True, timeout=300)
            if cmp.returncode != 0:
                sys.exit(f"compare: exit {cmp.returncode}: {cmp.stderr.strip()}")
            diff = json.loads(cmp.stdout)["max_error"]
            off, on = times["off"], times["on"]
            print(f"| {os.path.basename(scene)[:-5]} | {label} | {min(off):.1f} / {statistics.median(off):.1f} "
                  f"| {min(on):.1f} / {statistics.median(on):.1f} | {min(off) / min(on):.2f} | {diff:.2g} |",
                  flush=True)


if __name__ == "__main__":
    main()
