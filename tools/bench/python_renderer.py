#!/usr/bin/env python3
"""The Python module's frame time against the CLI's on the CT (issue: a loop over views in
one Renderer within 10 % of the CLI's frame time). Interleaved rounds, one sitting:
  - volray render SCENE --repeat 5: the CLI's median frame (GPU/llvmpipe time alone);
  - volray batch --orbit 36: frames over the views (the batch's own summary), and wall;
  - volray.Renderer over the same 36 views: each image's frame_ms, and wall a view;
  - volray.Renderer on the scene's own view 5 times: the median frame_ms, the CLI's view
    (a view's cost depends on the view: compare like with like).
  PYTHONPATH=build/python build/python-venv/bin/python tools/bench/python_renderer.py [ROUNDS]
"""
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import volray

SCENE = "data/scenes/cranium_ct.json"
VIEWS = 36


def cli_frame():
    r = subprocess.run([volray.cli_path(), "render", SCENE, "--repeat", "5", "-o",
                        os.path.join(tempfile.gettempdir(), "bench_cli.png")],
                       capture_output=True, text=True, check=True)
    return float(re.search(r"frame ([\d.]+) ms", r.stdout).group(1))


def batch_view():
    with tempfile.TemporaryDirectory() as d:
        start = time.perf_counter()
        r = subprocess.run([volray.cli_path(), "batch", "--scene", SCENE, "--orbit", str(VIEWS),
                            "-o", os.path.join(d, "{frame}.png"), "data/cranium_ct.vti",
                            "--progress", "none"], capture_output=True, text=True, check=True)
        wall = time.perf_counter() - start
    frames = float(re.search(r"frames ([\d.]+) s", r.stdout).group(1))
    return 1000 * frames / VIEWS, 1000 * wall / VIEWS


def renderer_view():
    renderer = volray.Renderer()
    scene = volray.Scene.load(SCENE)
    start = time.perf_counter()
    frames = [renderer.render(scene=scene, azimuth=360.0 * k / VIEWS).info["frame_ms"]
              for k in range(VIEWS)]
    return statistics.median(frames), 1000 * (time.perf_counter() - start) / VIEWS


def renderer_same_view():
    renderer = volray.Renderer()
    scene = volray.Scene.load(SCENE)
    return statistics.median(renderer.render(scene=scene).info["frame_ms"] for _ in range(5))


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    rows = []
    for n in range(rounds):
        c = cli_frame()
        bf, bw = batch_view()
        rf, rw = renderer_view()
        rs = renderer_same_view()
        rows.append((c, bf, bw, rf, rw, rs))
        print(f"round {n + 1}: CLI frame {c:.1f} ms | Renderer, the same view, {rs:.1f} ms | "
              f"batch frame {bf:.1f} ms, {bw:.1f} ms a view | Renderer frame {rf:.1f} ms, "
              f"{rw:.1f} ms a view")
    med = [statistics.median(col) for col in zip(*rows)]
    print(f"medians: CLI frame {med[0]:.1f} ms, Renderer on the same view {med[5]:.1f} ms "
          f"({med[5] / med[0]:.2f}x); over {VIEWS} views: batch {med[1]:.1f} ms frame, "
          f"{med[2]:.1f} ms a view, Renderer {med[3]:.1f} ms frame ({med[3] / med[1]:.2f}x), "
          f"{med[4]:.1f} ms a view ({med[4] / med[2]:.2f}x)")


if __name__ == "__main__":
    main()
