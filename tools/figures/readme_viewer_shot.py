#!/usr/bin/env python3
"""The README's viewer screenshots: `volray view` on its own Xvfb at 1280x800, taken with
xwd. Without ARGS: the CT shaded, the pointer resting on the TF curve (its tooltip shows the
value there). With the viewer ARGS given (a `--layout` with slices): the pointer rests a
little off the centre of the first slice view, whose corner then reads the value there.

  tools/figures/readme_viewer_shot.py VOLRAY VOLUME OUT.png [ARGS...]
"""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "view"))
import x11_session as x11  # noqa: E402

volray, volume, out = sys.argv[1:4]
args = sys.argv[4:] or ["--tf", "ct-skin-bone", "--azimuth", "150", "--elevation", "10",
                        "--shading", "blinn-phong"]
work = tempfile.mkdtemp(prefix="volray_viewer_shot_")
xvfb, display = x11.start_xvfb()
os.environ["DISPLAY"] = display
viewer = None
try:
    viewer, view, window, _ = x11.start_viewer(
        volray, [volume, "--window", "1280x800", *args], os.path.join(work, "log"))
    time.sleep(3)  # the preset thumbnails, then the full-quality frame
    if sys.argv[4:]:
        import slice_session  # noqa: E402
        x, y, w, h = next(r for k, r in slice_session.views_of(os.path.join(work, "log")).items()
                          if k != "3d")
        x11.xdotool("mousemove", "--window", window, x + w * 3 // 5, y + h * 2 // 5)
    else:
        x11.xdotool("mousemove", "--window", window, view[0] // 2 + 40, view[1] + 110)
    time.sleep(1.5)
    x11.capture(window, None, out)
    x11.close_window(display, window)
    viewer.wait(timeout=20)
finally:
    x11.shut_down(viewer, xvfb)
