#!/usr/bin/env python3
"""Frame time of two or more volray binaries on the same scenes, interleaved so that they
see the same machine noise: each round renders every scene with every binary, the order
of the binaries rotating from round to round (`render SCENE --repeat 3`, the human line's
"frame X ms"). Reports, against the first binary, the geometric mean over scenes of the
ratio of per-scene minima (noise only adds time, so the minimum is what the code can do)
and of per-scene medians; where the two agree, the difference is the code's.

usage: tools/bench/ab_render.py ROUNDS SCENES.txt BINARY [BINARY...]
       (SCENES.txt: scene files, whitespace-separated; copy the binaries out of build/
       first, so that a rebuild cannot change one mid-run)
"""
import re
import statistics
import subprocess
import sys
import tempfile


def frame_ms(binary, scene, out):
    run = subprocess.run([binary, "render", scene, "--repeat", "3", "-o", out],
                         capture_output=True, text=True, timeout=600)
    if run.returncode != 0:
        sys.exit(f"{binary} render {scene}: exit {run.returncode}: {run.stderr.strip()}")
    match = re.search(r"frame ([0-9.]+) ms", run.stdout)
    if not match:
        sys.exit(f"{binary} render {scene}: no 'frame X ms' in its output")
    return float(match.group(1))


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    try:
        rounds = int(sys.argv[1])
    except ValueError:
        sys.exit(f"ROUNDS: not an integer: {sys.argv[1]}")
    if not 1 <= rounds <= 1000:
        sys.exit(f"ROUNDS: {rounds} is outside 1..1000")
    with open(sys.argv[2]) as f:
        scenes = f.read().split()
    if not scenes:
        sys.exit(f"{sys.argv[2]}: no scene files")
    binaries = sys.argv[3:]
    times = {b: {s: [] for s in scenes} for b in binaries}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            order = binaries[r % len(binaries):] + binaries[:r % len(binaries)]
            for s in scenes:
                for b in order:
                    times[b][s].append(frame_ms(b, s, f"{tmp}/frame.png"))
            print(f"round {r + 1}/{rounds}", file=sys.stderr, flush=True)
    first = binaries[0]
    for b in binaries:
        t = times[b]
        mins = [min(t[s]) / min(times[first][s]) for s in scenes]
        meds = [statistics.median(t[s]) / statistics.median(times[first][s]) for s in scenes]
        spread = ", ".join(f"{min(t[s]):.1f}-{max(t[s]):.1f}" for s in scenes)
        print(f"{b}: per-scene ms min-max {spread}; against {first}: "
              f"min ratio {statistics.geometric_mean(mins):.3f}, "
              f"median ratio {statistics.geometric_mean(meds):.3f}")


if __name__ == "__main__":
    main()
