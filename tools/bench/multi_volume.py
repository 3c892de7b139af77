#!/usr/bin/env python3
"""Frame times of scenes of several volumes (CONTRACT §12) against their first volume alone.

Each case renders at SIZE (default 512) with `volray render --repeat N --json`; the cases
run interleaved for ROUNDS rounds (the machine is shared and noisy: only ratios measured in
one run compare), and the table gives each case's median frame and its ratio to the
single-volume frame of its first volume and to the costliest of its volumes rendered alone
(what the second medium costs by itself, skipping included). Needs tools/fetch_data.sh's data.

  tools/bench/multi_volume.py [build/volray] [--size 512] [--rounds 3] [--repeat 5]
"""
import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
T = ROOT / "data/fetched/mricron-data/usr/share/mricron/templates"
CT, MASKS, TABLE = ROOT / "data/cranium_ct.vti", ROOT / "data/cranium_masks.vti", ROOT / "data/cranium_masks.txt"
MRI, MRI_1MM = ROOT / "data/mri/ch2better.nii.gz", ROOT / "data/mri/ch2.nii.gz"

# name, the baselines (its first volume alone; the costliest of its volumes alone), arguments
CASES = [
    ("CT alone", None, [CT]),
    ("CT soft tissue alone", None, [CT, "--tf", "ct-soft-tissue"]),
    ("CT + its two masks (medium)", ("CT alone",), [CT, "--labels", MASKS, "--label-table", TABLE]),
    ("CT + its two masks (tint)", ("CT alone",),
     [CT, "--labels", MASKS, "--label-table", TABLE, "--label-mode", "tint"]),
    ("CT + CT soft tissue (two intensity volumes)", ("CT alone", "CT soft tissue alone"),
     [CT, "--overlay", CT, "--overlay-tf", "ct-soft-tissue"]),
    ("ch2better alone", None, [MRI]),
    # At ch2better's step (0.25 mm): the step of a scene is its first volume's.
    ("ch2 (1 mm, hot) alone, step 0.25 mm", None, [MRI_1MM, "--tf", "hot", "--step", "0.25"]),
    ("ch2better + AAL atlas (medium)", ("ch2better alone",),
     [MRI, "--labels", T / "aal.nii.gz", "--label-table", T / "aal.nii.lut"]),
    ("ch2better + AAL atlas (tint)", ("ch2better alone",),
     [MRI, "--labels", T / "aal.nii.gz", "--label-table", T / "aal.nii.lut", "--label-mode", "tint"]),
    ("ch2better + ch2 at 1 mm (two intensity volumes)", ("ch2better alone", "ch2 (1 mm, hot) alone, step 0.25 mm"),
     [MRI, "--overlay", MRI_1MM, "--overlay-tf", "hot"]),
]


def main() -> int:
    p = argparse.ArgumentParser()
    p.add_argument("volray", nargs="?", default=str(ROOT / "build/volray"))
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--shading", default="blinn-phong")
    a = p.parse_args()
    for f in (CT, MASKS, TABLE, MRI, MRI_1MM):
        if not f.exists():
            print(f"{f} is missing: run tools/fetch_data.sh", file=sys.stderr)
            return 1
    frames = {name: [] for name, _, _ in CASES}
    out = "/tmp/volray-multi-volume.png"
    for r in range(a.rounds):
        for name, _, args in CASES:
            cmd = [a.volray, "render", *map(str, args), "-o", out, "--size", str(a.size),
                   "--shading", a.shading, "--repeat", str(a.repeat), "--json"]
            run = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
            if run.returncode != 0:
                print(f"{name}: {run.stderr.strip()}", file=sys.stderr)
                return 1
            frames[name] += json.loads(run.stdout)["frames_ms"][1:]  # the first compiles
            print(f"round {r + 1}/{a.rounds}: {name}", file=sys.stderr)
    print(f"| scene ({a.size}², shading {a.shading}) | frame ms (median) | vs its first volume alone "
          "| vs the costliest of its volumes alone |")
    print("|---|---:|---:|---:|")
    med = {name: statistics.median(f) for name, f in frames.items()}
    for name, bases, _ in CASES:
        first = f"{med[name] / med[bases[0]]:.2f}x" if bases else ""
        worst = f"{med[name] / max(med[b] for b in bases):.2f}x" if bases else ""
        print(f"| {name} | {med[name]:.0f} | {first} | {worst} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
