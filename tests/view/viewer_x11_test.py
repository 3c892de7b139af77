#!/usr/bin/env python3
"""The viewer as a person uses it: the real `volray view` binary on its own Xvfb server,
driven by real X input (xdotool: XTEST pointer and key events), checked on screenshots
taken from the X server (xwd), not from inside the program.

  viewer_x11_test.py VOLRAY WORKDIR VOLUME [FALLBACK_VOLUME...]   (the first that exists)

Checks: the volume is drawn; a left-drag turns it; a click on the TF curve changes it;
Ctrl+Z brings the previous image back and Ctrl+Shift+Z the edit; a bad file typed into
the open field shows the reader's error and keeps the volume; Ctrl+S saves a scene
that `volray render` draws as the viewer showed it (max 1/255); a bad file given on the
command line exits 1 naming it; WM_DELETE_WINDOW (the window manager's close) exits 0.
With a label map over the phantom (CONTRACT §12): a click in the view picks the label
under the pointer by name; unchecking a label in the volumes panel removes its colour
from the view, Ctrl+Z brings it back, and the saved scene lists the visible labels.
The slice views (tests/view/slice_session.py): four-up, the wheel, a click, the layouts.
Exits 77 (skipped) when the X tools are missing outside CI.
"""
import json
import os
import struct
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import x11_session as x11  # noqa: E402
import slice_session  # noqa: E402

VOLRAY, WORK = sys.argv[1], sys.argv[2]
VOLUME = next((v for v in sys.argv[3:] if os.path.exists(v)), None) or sys.exit("no volume")
WINDOW = (1024, 720)
FAILURES = []


def check(condition, what):
    print(("ok:   " if condition else "FAIL: ") + what, flush=True)
    if not condition:
        FAILURES.append(what)


def colour_share(png, wanted):
    """The share of the image's pixels whose (r, g, b) in [0, 255] satisfy `wanted`."""
    ppm = subprocess.run(["pngtopnm", png], capture_output=True, check=True, timeout=30).stdout
    fields, at = [], 0
    while len(fields) < 4:  # P6 W H MAX, whitespace-separated
        while ppm[at:at + 1].isspace():
            at += 1
        start = at
        while not ppm[at:at + 1].isspace():
            at += 1
        fields.append(ppm[start:at])
    width, height, pixels = int(fields[1]), int(fields[2]), ppm[at + 1:]
    hits = sum(1 for n in range(0, 3 * width * height, 3) if wanted(pixels[n], pixels[n + 1], pixels[n + 2]))
    return hits / float(width * height)


def label_session(work):
    """The phantom invisible, a label map over it: left half red (1), right half blue (2)."""
    phantom = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "golden", "blob_phantom.vti")
    dims, spacing, origin = (48, 48, 40), (1.0, 1.0, 1.25), (-23.5, -23.5, -24.375)
    voxels = bytearray()
    for k in range(dims[2]):
        for j in range(dims[1]):
            for i in range(dims[0]):
                x, y, z = (origin[a] + (i, j, k)[a] * spacing[a] for a in range(3))
                voxels.append(0 if x * x + y * y + z * z > 18 * 18 else (1 if x < 0 else 2))
    labels = os.path.join(work, "labels.nrrd")
    with open(labels, "wb") as f:
        f.write(("NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
                 "sizes: %d %d %d\nspace directions: (%g,0,0) (0,%g,0) (0,0,%g)\n"
                 "space origin: (%g,%g,%g)\nencoding: raw\n\n" % (dims + spacing + origin)).encode())
        f.write(bytes(voxels))
    with open(os.path.join(work, "labels.ctbl"), "w") as f:
        f.write("# Color table file\n0 background 0 0 0 0\n1 left-red 255 0 0 255\n"
                "2 right-blue 0 0 255 255\n")
    scene = os.path.join(work, "labels_scene.json")
    with open(scene, "w") as f:
        f.write('{"volumes": [{"volume": "%s", "visible": false},'
                ' {"volume": "labels.nrrd", "labels": {"table": "labels.ctbl", "opacity": 0.5}}]}'
                % os.path.abspath(phantom))
    return scene


def check_labels(display):
    saved = os.path.join(WORK, "labels_saved.json")
    log = os.path.join(WORK, "labels_viewer.log")
    shot = os.path.join(WORK, "labels_f12.png")
    viewer, view, window, _ = x11.start_viewer(
        VOLRAY, [label_session(WORK), "--window", "%dx%d" % WINDOW, "--save-scene", saved,
                 "--log-frames", "--screenshot", shot, "--label", "{name}"], log)
    try:
        w, h = view
        blue = lambda r, g, b: b > 100 and r < 60  # noqa: E731
        red = lambda r, g, b: r > 100 and b < 60  # noqa: E731
        shot0 = x11.settle(VOLRAY, WORK, window, view, "labels_0", log)
        check(colour_share(shot0, blue) > 0.01 and colour_share(shot0, red) > 0.01,
              "both labels are drawn (%.1f%% blue, %.1f%% red)"
              % (100 * colour_share(shot0, blue), 100 * colour_share(shot0, red)))
        # A click without motion picks the label under the pointer, by name (the log).
        for x in (w // 2 - 40, w // 2 + 40):
            x11.xdotool("mousemove", "--window", window, x, h // 2, "click", "1")
        time.sleep(1.0)
        with open(log) as f:
            text = f.read()
        check("picked left-red (1)" in text and "picked right-blue (2)" in text,
              "clicks in the view pick each label by name: " +
              ", ".join(l for l in text.splitlines() if "picked" in l))
        # The volumes panel under the settings: label 2's checkbox is row 2 of its table,
        # which starts at row 3 (src/app/view/panels.hpp: kVolumesTop 30, kVolumesRow 24).
        panel_top = WINDOW[1] - 330
        drawn_before = len(x11.frames(log))
        x11.between_frames(viewer, "mousemove", "--window", window, w + 17, panel_top + 30 + 24 * 3 + 24 * 2 + 9,
                           "click", "1", "mousemove", "--window", window, w // 2, h + 100)
        shot1 = x11.settle(VOLRAY, WORK, window, view, "labels_1_hidden", log, drawn_before)
        check(colour_share(shot1, blue) < 0.001 and colour_share(shot1, red) > 0.01,
              "unchecking label 2 removes its colour (%.2f%% blue left, %.1f%% red)"
              % (100 * colour_share(shot1, blue), 100 * colour_share(shot1, red)))
        drawn_before = len(x11.frames(log))
        x11.xdotool("key", "ctrl+z")
        shot2 = x11.settle(VOLRAY, WORK, window, view, "labels_2_undone", log, drawn_before)
        check(x11.compare(VOLRAY, shot0, shot2)["max_error"] == 0, "Ctrl+Z shows label 2 again")
        x11.xdotool("key", "ctrl+shift+z", "ctrl+s")
        deadline = time.time() + 20
        while not os.path.exists(saved) and time.time() < deadline:
            time.sleep(0.1)
        with open(saved) as f:
            labels = json.load(f)["volumes"][1]["labels"]
        check(labels.get("visible") == [1], "the saved scene lists the visible labels: %s" % labels.get("visible"))
        # F12: the screenshot carries the scene's annotations (a label band above the view).
        x11.xdotool("key", "F12")
        deadline = time.time() + 20
        while not os.path.exists(shot) and time.time() < deadline:
            time.sleep(0.1)
        size = (0, 0)
        if os.path.exists(shot):
            with open(shot, "rb") as f:
                size = struct.unpack(">II", f.read(24)[16:24])  # PNG IHDR: width, height
        check(size[0] == w and size[1] > h,
              "F12 writes the view with its label band (%d x %d for a %d x %d view)"
              % (size[0], size[1], w, h))
        x11.close_window(display, window)
        viewer.wait(timeout=20)
    finally:
        x11.stop(viewer)


def main():
    missing = x11.missing_tools()
    if missing:
        print("missing: " + " ".join(missing) + " (tools/setup.sh installs them)")
        sys.exit(1 if os.environ.get("CI") == "true" else 77)
    os.makedirs(WORK, exist_ok=True)
    print("volume: " + VOLUME)
    xvfb, display = x11.start_xvfb()
    os.environ["DISPLAY"] = display  # for the viewer, xdotool and xwd
    os.environ["XDG_CONFIG_HOME"] = os.path.join(WORK, "config")  # the recent-files list
    viewer = None
    try:
        bad = subprocess.run([VOLRAY, "view", os.path.join(WORK, "missing.vti")],
                             capture_output=True, text=True, timeout=60)
        check(bad.returncode == 1 and "missing.vti" in bad.stderr,
              "a missing file exits 1 naming it: " + bad.stderr.strip())

        scene_path = os.path.join(WORK, "saved_scene.json")
        start = time.time()
        log = os.path.join(WORK, "viewer.log")
        viewer, view, window, first_ms = x11.start_viewer(
            VOLRAY, [VOLUME, "--window", "%dx%d" % WINDOW, "--save-scene", scene_path,
                     "--screenshot", os.path.join(WORK, "f12.png"), "--log-frames"], log)
        print("first frame after %d ms (the viewer's clock), %.1f s seen from here"
              % (first_ms, time.time() - start))
        w, h = view

        shot0 = x11.settle(VOLRAY, WORK, window, view, "0_opened", log)
        blank = os.path.join(WORK, "black.png")
        with open(blank, "wb") as f:
            f.write(subprocess.run(["pnmtopng"], input=b"P6 %d %d 255\n" % (w, h) + bytes(3 * w * h),
                                   capture_output=True, check=True).stdout)
        drawn = x11.compare(VOLRAY, shot0, blank)
        check(drawn["share_above_8_255"] > 0.05,
              "the volume is drawn (%.0f%% of the view is not background)"
              % (100 * drawn["share_above_8_255"]))

        # A left-drag across the view: real pointer motion with the button held.
        drawn_before = len(x11.frames(log))
        x11.drag(window, [(w // 2 - 100 + 20 * i, h // 2 + 3 * i) for i in range(11)])
        shot1 = x11.settle(VOLRAY, WORK, window, view, "1_turned", log, drawn_before)
        turned = x11.compare(VOLRAY, shot0, shot1)
        check(turned["share_above_8_255"] > 0.01, "a drag turned it (%.0f%% of the view changed)"
              % (100 * turned["share_above_8_255"]))

        # A click high on the TF curve, at a quarter of the value axis: an opaque point.
        tf_top = h + 60
        drawn_before = len(x11.frames(log))
        # The press, the release and the move away (no tooltip on the view) all between two
        # of the viewer's frames: the click still lands where it was made.
        x11.between_frames(viewer, "mousemove", "--window", window, w // 4, tf_top, "click",
                           "1", "mousemove", "--window", window, w // 2, h // 2)
        shot2 = x11.settle(VOLRAY, WORK, window, view, "2_tf_edited", log, drawn_before)
        edited = x11.compare(VOLRAY, shot1, shot2)
        check(edited["share_above_8_255"] > 0.02, "a TF edit changed it (%.0f%% of the view)"
              % (100 * edited["share_above_8_255"]))

        drawn_before = len(x11.frames(log))
        x11.xdotool("key", "ctrl+z")
        shot3 = x11.settle(VOLRAY, WORK, window, view, "3_undone", log, drawn_before)
        check(x11.compare(VOLRAY, shot1, shot3)["max_error"] == 0, "Ctrl+Z brought the image before the edit back")
        drawn_before = len(x11.frames(log))
        x11.xdotool("key", "ctrl+shift+z")
        shot4 = x11.settle(VOLRAY, WORK, window, view, "4_redone", log, drawn_before)
        check(x11.compare(VOLRAY, shot2, shot4)["max_error"] == 0, "Ctrl+Shift+Z redid the edit")

        # A file that cannot be read, typed into the open field: its error shows, the view
        # keeps the volume it had.
        bad = os.path.join(WORK, "not_a_volume.vti")
        with open(bad, "w") as f:
            f.write("garbage\n")
        x11.xdotool("mousemove", "--window", window, w + 130, 76)
        x11.xdotool("click", "1")
        x11.xdotool("type", "--delay", "5", bad)
        # Enter pressed and released between two frames is still seen; a click in the view
        # then takes the keyboard back from the field.
        x11.between_frames(viewer, "key", "Return", "mousemove", "--window", window, w // 2,
                           h // 2, "click", "1")
        shot5 = x11.settle(VOLRAY, WORK, window, view, "5_bad_file", log)  # may not redraw
        with open(log) as f:
            text = f.read()
        check("not_a_volume.vti" in text and "volray view: " in text,
              "a bad file typed into the open field reports the reader's error: " +
              next((l for l in text.splitlines() if "not_a_volume" in l), "(none)"))
        check(x11.compare(VOLRAY, shot4, shot5)["max_error"] == 0,
              "after the bad file the view shows the volume it had")
        with open(os.path.join(WORK, "config", "volray", "recent.json")) as f:
            check(os.path.abspath(VOLUME) in f.read(), "the opened volume is in the recent-files list")

        x11.xdotool("key", "ctrl+s")
        deadline = time.time() + 20
        while not os.path.exists(scene_path) and time.time() < deadline:
            time.sleep(0.1)
        check(os.path.exists(scene_path), "Ctrl+S saved the scene")
        rendered = os.path.join(WORK, "rendered_from_saved_scene.png")
        x11.run([VOLRAY, "render", scene_path, "-o", rendered], timeout=300)
        same = x11.compare(VOLRAY, shot4, rendered)
        check(same["max_error"] <= 1.0 / 255 + 1e-6,
              "volray render of the saved scene gives the viewer's image (max %.4f, rmse %.5f)"
              % (same["max_error"], same["rmse"]))

        x11.close_window(display, window)
        try:
            rc = viewer.wait(timeout=20)
        except subprocess.TimeoutExpired:
            rc = None
        check(rc == 0, "closing the window exits 0 (got %s)" % rc)
        check_labels(display)
        slice_session.check_slices(VOLRAY, WORK, VOLUME, WINDOW, display, check)
    finally:
        x11.shut_down(viewer, xvfb)
    if FAILURES:
        sys.exit("%d check(s) failed; screenshots in %s" % (len(FAILURES), WORK))


if __name__ == "__main__":
    main()
