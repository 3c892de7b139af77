#!/usr/bin/env python3
"""The README's viewer screenshot: `volray view` on its own Xvfb at 1280x800, the CT shaded,
the pointer resting on the TF curve (its tooltip shows the value there), taken with xwd.

  tools/figures/readme_viewer_shot.py VOLRAY VOLUME OUT.png
"""
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tests", "view"))
import x11_session as x11  # noqa: E402

volray, volume, out = sys.argv[1:4]
work = tempfile.mkdtemp(prefix="volray_viewer_shot_")
xvfb, display = x11.start_xvfb()
os.environ["DISPLAY"] = display
viewer = None
try:
    viewer, view, window, _ = x11.start_viewer(
        volray, [volume, "--window", "1280x800", "--tf", "ct-skin-bone", "--azimuth", "150",
                 "--elevation", "10", "--shading", "blinn-phong"], os.path.join(work, "log"))
    time.sleep(3)  # the preset thumbnails, then the full-quality frame
    x11.xdotool("mousemove", "--window", window, view[0] // 2 + 40, view[1] + 110)
    time.sleep(1.5)
    x11.capture(window, None, out)
    x11.close_window(display, window)
    viewer.wait(timeout=20)
finally:
    x11.shut_down(viewer, xvfb)
