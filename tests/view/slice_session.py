"""The viewer's slice views driven by real X input (CONTRACT §15), part of
viewer_x11_test.py: `l` switches to four-up; the wheel over the axial view moves that
slice alone (the other views change only by the crosshair's line); a click in the axial
view moves the coronal and sagittal slices; `l` changes the layout; a double-click maximises
a view and another restores it; Ctrl+S saves the layout and the crosshair."""
import json
import os
import re
import time

import x11_session as x11


def views_of(log_path):
    """The last `volray view: views ...` line: {kind: (x, y, w, h)}."""
    with open(log_path) as f:
        lines = [l for l in f.read().splitlines() if l.startswith("volray view: views ")]
    out = {}
    for m in re.finditer(r"(\w+) (\d+) x (\d+) at \((\d+), (\d+)\)", lines[-1] if lines else ""):
        out[m.group(1)] = (int(m.group(4)), int(m.group(5)), int(m.group(2)), int(m.group(3)))
    return out


def reslices(log_path):
    """The planes resliced so far, in order."""
    with open(log_path) as f:
        return re.findall(r"^volray view: slice (\w+) ", f.read(), re.M)


def shot(volray, work, window, rect, name):
    return x11.capture(window, rect[2:], os.path.join(work, name + ".png"), at=rect[:2])


def changed(volray, a, b):
    return x11.compare(volray, a, b)["share_above_8_255"]


def wait_for(predicate, timeout=20):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return True
        time.sleep(0.1)
    return False


def check_slices(volray, work, volume, window_size, display, check):
    log = os.path.join(work, "slices_viewer.log")
    saved = os.path.join(work, "slices_saved.json")
    viewer, view, window, _ = x11.start_viewer(
        volray, [volume, "--window", "%dx%d" % window_size, "--log-frames", "--save-scene",
                 saved], log)
    try:
        check(sorted(views_of(log)) == ["3d"], "the viewer opens on the 3D view alone")
        # `l`: the next layout, four-up.
        x11.xdotool("mousemove", "--window", window, view[0] // 2, view[1] // 2, "key", "l")
        wait_for(lambda: len(views_of(log)) == 4)
        views = views_of(log)
        check(sorted(views) == ["3d", "axial", "coronal", "sagittal"],
              "l switches to four-up: the 3D view and three slices: %s" % views)
        check(wait_for(lambda: set(reslices(log)) >= {"axial", "coronal", "sagittal"}),
              "the three slices are drawn")
        x11.settle(volray, work, window, views["3d"][2:], "slices_3d", log)
        time.sleep(0.5)
        before = {k: shot(volray, work, window, views[k], "slices_0_" + k)
                  for k in ("axial", "coronal", "sagittal")}
        # The wheel over the axial view: three notches up.
        ax, ay, aw, ah = views["axial"]
        n = len(reslices(log))
        frames = len(x11.frames(log))
        x11.xdotool("mousemove", "--window", window, ax + aw // 2, ay + ah // 2)
        for _ in range(3):
            x11.xdotool("click", "4")
            time.sleep(0.15)
        wait_for(lambda: len(reslices(log)) >= n + 1)
        time.sleep(0.8)
        after = {k: shot(volray, work, window, views[k], "slices_1_" + k)
                 for k in ("axial", "coronal", "sagittal")}
        planes = set(reslices(log)[n:])
        check(planes == {"axial"}, "the wheel over the axial view reslices it alone: %s" % planes)
        share = {k: changed(volray, before[k], after[k]) for k in before}
        # The others change by the crosshair's horizontal line alone: two rows (where it was,
        # where it is), each a pixel or two: under 2.5 % of a view 239 rows high.
        check(share["axial"] > 0.04 and share["coronal"] < 0.025 and share["sagittal"] < 0.025,
              "only the axial view changed (axial %.1f%%, coronal %.2f%% and sagittal %.2f%%: "
              "the crosshair's line)" % tuple(100 * share[k] for k in ("axial", "coronal", "sagittal")))
        check(len(x11.frames(log)) == frames, "the 3D view did not redraw for a slice")
        # A click in the axial view, off its centre: the coronal and sagittal slices move.
        n = len(reslices(log))
        x11.xdotool("mousemove", "--window", window, ax + aw // 3, ay + ah // 3, "click", "1")
        wait_for(lambda: {"coronal", "sagittal"} <= set(reslices(log)[n:]))
        x11.xdotool("mousemove", "--window", window, ax + aw // 2, ay + ah + 120)  # away
        time.sleep(0.8)
        clicked = {k: shot(volray, work, window, views[k], "slices_2_" + k)
                   for k in ("axial", "coronal", "sagittal")}
        share = {k: changed(volray, after[k], clicked[k]) for k in after}
        planes = set(reslices(log)[n:])
        check(planes == {"coronal", "sagittal"} and share["coronal"] > 0.02 and
              share["sagittal"] > 0.02,
              "a click in the axial view moves the coronal (%.1f%% changed) and sagittal "
              "(%.1f%%) slices; resliced: %s" % (100 * share["coronal"], 100 * share["sagittal"],
                                                 sorted(planes)))
        x11.capture(window, None, os.path.join(work, "slices_four_up.png"))
        # A double-click maximises the coronal view; another restores the four.
        cx, cy, cw, ch = views["coronal"]
        x11.xdotool("mousemove", "--window", window, cx + cw // 2, cy + ch // 2, "click",
                    "--repeat", "2", "--delay", "80", "1")
        check(wait_for(lambda: sorted(views_of(log)) == ["coronal"]),
              "a double-click maximises the coronal view: %s" % views_of(log))
        x11.xdotool("click", "--repeat", "2", "--delay", "80", "1")
        check(wait_for(lambda: len(views_of(log)) == 4), "another double-click restores four-up")
        x11.xdotool("mousemove", "--window", window, ax + aw // 2, ay + ah + 120, "key", "l")
        check(wait_for(lambda: sorted(views_of(log)) == ["3d", "axial", "coronal", "sagittal"] and
                       views_of(log)["3d"][2] == views_of(log)["3d"][2] and
                       views_of(log)["3d"][0] == 0),
              "l switches to the conventional layout (3D over three slices): %s" % views_of(log))
        x11.xdotool("key", "ctrl+s")
        wait_for(lambda: os.path.exists(saved))
        with open(saved) as f:
            slices = json.load(f).get("slices", {})
        check(slices.get("layout") == "conventional" and len(slices.get("crosshair", [])) == 3,
              "the saved scene holds the layout and the crosshair: %s" % slices)
        x11.close_window(display, window)
        viewer.wait(timeout=20)
    finally:
        x11.stop(viewer)
