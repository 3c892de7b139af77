#!/usr/bin/env python3
"""Measures the viewer as a user drives it: start-up to the first frame, interaction
frames while rotating, a TF edit (an opacity point dragged) to its frame on screen, and
the full-quality frame, on a 1280x800 window of its own Xvfb, with real X input.

  tools/bench/measure_viewer.py [VOLRAY] [VOLUME] [-- extra view flags, e.g. --shading blinn-phong]

Prints medians of the viewer's own per-frame log (`volray view --log-frames`).
"""
import os
import re
import statistics
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "view"))
import x11_session as x11  # noqa: E402
import slice_session  # noqa: E402

args = sys.argv[1:]
extra = []
if "--" in args:
    extra = args[args.index("--") + 1:]
    args = args[:args.index("--")]
VOLRAY = args[0] if len(args) > 0 else "build/volray"
VOLUME = args[1] if len(args) > 1 else "data/cranium_ct.vti"
FRAME = re.compile(r"frame (full|interaction) (\d+) x (\d+): draw ([\d.]+) ms, tables ([\d.]+) ms, "
                   r"on screen after ([\d.]+) ms")


def frames(log_path, since):
    with open(log_path) as f:
        lines = f.read().splitlines()[since:]
    return [FRAME.search(l).groups() for l in lines if FRAME.search(l)]


def line_count(log_path):
    with open(log_path) as f:
        return len(f.read().splitlines())


def summary(name, rows):
    if not rows:
        print("| %s | (no frames) |" % name)
        return
    draw = statistics.median(float(r[3]) for r in rows)
    tables = statistics.median(float(r[4]) for r in rows)
    screen = statistics.median(float(r[5]) for r in rows)
    sizes = sorted({"%sx%s" % (r[1], r[2]) for r in rows})
    print("| %s | %d | %s | %.1f | %.1f | %.1f |" % (name, len(rows), ", ".join(sizes[:3]), draw,
                                                    tables, screen))


def main():
    if x11.missing_tools():
        sys.exit("missing: " + " ".join(x11.missing_tools()))
    work = tempfile.mkdtemp(prefix="volray_measure_viewer_")
    xvfb, display = x11.start_xvfb()
    os.environ["DISPLAY"] = display
    viewer = None
    try:
        log = os.path.join(work, "viewer.log")
        t0 = time.time()
        viewer, view, window, first_ms = x11.start_viewer(
            VOLRAY, [VOLUME, "--window", "1280x800", "--log-frames", *extra], log)
        seen = time.time() - t0
        time.sleep(2)
        # The 3D view's rectangle (with --layout, not the whole area) and the area's height:
        # the TF editor starts under it.
        views = slice_session.views_of(log)
        ox, oy, w, h = views.get("3d", (0, 0) + tuple(view))
        area_h = max(r[1] + r[3] for r in views.values()) if views else view[1]
        if "3d" not in views:
            sys.exit("the layout has no 3D view to measure")
        print("volume %s, 3D view %d x %d at (%d, %d), flags %s" % (VOLUME, w, h, ox, oy,
                                                                    " ".join(extra) or "(none)"))
        print("start-up: first frame after %d ms (viewer's clock), %.2f s from launch" %
              (first_ms, seen))
        print()
        print("| what | frames | sizes | draw ms (median) | tables+setup ms | on screen after ms |")
        print("|---|---|---|---|---|---|")
        n = line_count(log)
        reach = min(200, w // 2 - 10)  # the drag stays in the 3D view
        x11.drag(window, [(ox + w // 2 - reach + (2 * reach // 60) * i, oy + h // 2 + (i % 10))
                          for i in range(60)], pause=0.05)
        rotate = [r for r in frames(log, n) if r[0] == "interaction"]
        time.sleep(1.5)
        n = line_count(log)
        time.sleep(1.0)
        full = [r for r in frames(log, n - 2) if r[0] == "full"][-1:]
        # A TF edit: a new opacity point, then dragged along the curve.
        n = line_count(log)
        y = area_h + 80
        x11.drag(window, [(300 + 4 * i, y + (i % 5)) for i in range(40)], pause=0.05)
        tf = [r for r in frames(log, n) if r[0] == "interaction"]
        summary("rotate (left-drag)", rotate)
        summary("TF edit (point drag)", tf)
        summary("full quality after idle", full)
        x11.close_window(display, window)
        viewer.wait(timeout=20)
    finally:
        x11.shut_down(viewer, xvfb)


if __name__ == "__main__":
    main()
