#!/usr/bin/env python3
"""The viewer as a person uses it: the real `volray view` binary on its own Xvfb server,
driven by real X input (xdotool: XTEST pointer and key events), checked on screenshots
taken from the X server (xwd), not from inside the program.

  viewer_x11_test.py VOLRAY WORKDIR VOLUME [FALLBACK_VOLUME...]   (the first that exists)

Checks: the volume is drawn; a left-drag turns it; a click on the TF curve changes it;
Ctrl+Z brings the previous image back and Ctrl+Shift+Z the edit; Ctrl+S saves a scene
that `volray render` draws as the viewer showed it (max 1/255); a bad file given on the
command line exits 1 naming it; WM_DELETE_WINDOW (the window manager's close) exits 0.
Exits 77 (skipped) when the X tools are missing outside CI.
"""
import ctypes
import json
import os
import re
import select
import shutil
import subprocess
import sys
import time

VOLRAY, WORK = sys.argv[1], sys.argv[2]
VOLUME = next((v for v in sys.argv[3:] if os.path.exists(v)), None) or sys.exit("no volume")
TOOLS = ["Xvfb", "xdotool", "xwd", "xwdtopnm", "pnmcut", "pnmtopng"]
WINDOW = (1024, 720)
FAILURES = []


def check(condition, what):
    print(("ok:   " if condition else "FAIL: ") + what, flush=True)
    if not condition:
        FAILURES.append(what)


def start_xvfb():
    """Its own server on a free display (-displayfd), so tests can run side by side."""
    read_end, write_end = os.pipe()
    xvfb = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x1024x24", "-nolisten", "tcp"],
        pass_fds=[write_end], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    ready, _, _ = select.select([read_end], [], [], 20)
    if not ready:
        xvfb.kill()
        sys.exit("Xvfb did not start within 20 s")
    display = os.read(read_end, 64).decode().strip()
    os.close(read_end)
    return xvfb, ":" + display


def run(args, timeout=60, **kw):
    return subprocess.run(args, timeout=timeout, check=True, capture_output=True, text=True, **kw)


def xdotool(*args):
    return run(["xdotool", *map(str, args)]).stdout.strip()


def capture(window, view, path):
    """The view's rectangle of the window, from the X server."""
    xwd = subprocess.run(["xwd", "-silent", "-id", window], capture_output=True, timeout=30,
                         check=True).stdout
    pnm = subprocess.run(["xwdtopnm"], input=xwd, capture_output=True, timeout=30,
                         check=True).stdout
    cut = subprocess.run(["pnmcut", "-left", "0", "-top", "0", "-width", str(view[0]),
                          "-height", str(view[1])], input=pnm, capture_output=True, timeout=30,
                         check=True).stdout
    png = subprocess.run(["pnmtopng"], input=cut, capture_output=True, timeout=30,
                         check=True).stdout
    with open(path, "wb") as f:
        f.write(png)
    return path


def compare(a, b):
    out = run([VOLRAY, "compare", a, b, "--json"]).stdout
    return json.loads(out)


def settle(window, view, name, timeout=30):
    """Screenshots until two in a row agree: the full-quality frame has arrived."""
    deadline = time.time() + timeout
    previous = capture(window, view, os.path.join(WORK, name + "_a.png"))
    n = 0
    while time.time() < deadline:
        time.sleep(0.4)
        n += 1
        current = capture(window, view, os.path.join(WORK, "%s_%d.png" % (name, n % 2)))
        if compare(previous, current)["max_error"] == 0:
            final = os.path.join(WORK, name + ".png")
            shutil.copyfile(current, final)
            return final
        previous = current
    sys.exit("the view did not settle within %d s (%s)" % (timeout, name))


def close_window(display, window):
    """What a window manager's close button does: a WM_DELETE_WINDOW client message."""
    x = ctypes.cdll.LoadLibrary("libX11.so.6")
    x.XOpenDisplay.restype = ctypes.c_void_p
    x.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x.XInternAtom.restype = ctypes.c_ulong
    x.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long,
                             ctypes.c_void_p]
    x.XFlush.argtypes = [ctypes.c_void_p]
    x.XCloseDisplay.argtypes = [ctypes.c_void_p]

    class ClientMessage(ctypes.Structure):  # XClientMessageEvent, format 32
        _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong),
                    ("send_event", ctypes.c_int), ("display", ctypes.c_void_p),
                    ("window", ctypes.c_ulong), ("message_type", ctypes.c_ulong),
                    ("format", ctypes.c_int), ("data", ctypes.c_long * 5),
                    ("pad", ctypes.c_long * 24)]

    d = x.XOpenDisplay(display.encode())
    event = ClientMessage()
    event.type = 33  # ClientMessage
    event.window = int(window)
    event.message_type = x.XInternAtom(d, b"WM_PROTOCOLS", 0)
    event.format = 32
    event.data[0] = x.XInternAtom(d, b"WM_DELETE_WINDOW", 0)
    event.data[1] = 0  # CurrentTime
    x.XSendEvent(d, int(window), 0, 0, ctypes.byref(event))
    x.XFlush(d)
    x.XCloseDisplay(d)


def main():
    missing = [t for t in TOOLS if shutil.which(t) is None]
    if missing:
        print("missing: " + " ".join(missing) + " (tools/setup.sh installs them)")
        sys.exit(1 if os.environ.get("CI") == "true" else 77)
    os.makedirs(WORK, exist_ok=True)
    print("volume: " + VOLUME)
    xvfb, display = start_xvfb()
    os.environ["DISPLAY"] = display  # for xdotool and xwd too
    env = dict(os.environ)
    viewer = None
    try:
        bad = subprocess.run([VOLRAY, "view", os.path.join(WORK, "missing.vti")], env=env,
                             capture_output=True, text=True, timeout=60)
        check(bad.returncode == 1 and "missing.vti" in bad.stderr,
              "a missing file exits 1 naming it: " + bad.stderr.strip())

        scene_path = os.path.join(WORK, "saved_scene.json")
        log = open(os.path.join(WORK, "viewer.log"), "w+")
        start = time.time()
        viewer = subprocess.Popen(
            [VOLRAY, "view", VOLUME, "--window", "%dx%d" % WINDOW, "--save-scene", scene_path,
             "--screenshot", os.path.join(WORK, "f12.png")],
            env=env, stdout=log, stderr=subprocess.STDOUT, text=True)
        view = None
        deadline = time.time() + 60
        while view is None and time.time() < deadline and viewer.poll() is None:
            time.sleep(0.1)
            log.seek(0)
            m = re.search(r"view (\d+) x (\d+) at \(0, 0\).*first frame after (\d+) ms", log.read())
            if m:
                view = (int(m.group(1)), int(m.group(2)))
                print("first frame after %s ms (the viewer's clock), %.1f s seen from here" %
                      (m.group(3), time.time() - start))
        if view is None:
            log.seek(0)
            sys.exit("the viewer showed no first frame:\n" + log.read())
        window = xdotool("search", "--sync", "--onlyvisible", "--name", "^volray")
        window = window.split()[0]
        xdotool("windowfocus", "--sync", window)
        w, h = view

        shot0 = settle(window, view, "0_opened")
        blank = os.path.join(WORK, "black.png")
        with open(blank, "wb") as f:
            f.write(subprocess.run(["pnmtopng"], input=b"P6 %d %d 255\n" % (w, h) + bytes(3 * w * h),
                                   capture_output=True, check=True).stdout)
        drawn = compare(shot0, blank)
        check(drawn["share_above_8_255"] > 0.05,
              "the volume is drawn (%.0f%% of the view is not background)"
              % (100 * drawn["share_above_8_255"]))

        # A left-drag across the view: real pointer motion with the button held.
        xdotool("mousemove", "--window", window, w // 2 - 100, h // 2)
        xdotool("mousedown", "1")
        for step in range(1, 11):
            xdotool("mousemove", "--window", window, w // 2 - 100 + 20 * step, h // 2 + 3 * step)
            time.sleep(0.03)
        xdotool("mouseup", "1")
        shot1 = settle(window, view, "1_turned")
        turned = compare(shot0, shot1)
        check(turned["share_above_8_255"] > 0.01, "a drag turned it (%.0f%% of the view changed)"
              % (100 * turned["share_above_8_255"]))

        # A click high on the TF curve, at a quarter of the value axis: an opaque point.
        tf_top = h + 60
        xdotool("mousemove", "--window", window, w // 4, tf_top)
        xdotool("click", "1")
        xdotool("mousemove", "--window", window, w // 2, h // 2)  # away, so no tooltip
        shot2 = settle(window, view, "2_tf_edited")
        edited = compare(shot1, shot2)
        check(edited["share_above_8_255"] > 0.02, "a TF edit changed it (%.0f%% of the view)"
              % (100 * edited["share_above_8_255"]))

        xdotool("key", "ctrl+z")
        shot3 = settle(window, view, "3_undone")
        check(compare(shot1, shot3)["max_error"] == 0, "Ctrl+Z brought the image before the edit back")
        xdotool("key", "ctrl+shift+z")
        shot4 = settle(window, view, "4_redone")
        check(compare(shot2, shot4)["max_error"] == 0, "Ctrl+Shift+Z redid the edit")

        xdotool("key", "ctrl+s")
        deadline = time.time() + 20
        while not os.path.exists(scene_path) and time.time() < deadline:
            time.sleep(0.1)
        check(os.path.exists(scene_path), "Ctrl+S saved the scene")
        rendered = os.path.join(WORK, "rendered_from_saved_scene.png")
        run([VOLRAY, "render", scene_path, "-o", rendered], timeout=300)
        same = compare(shot4, rendered)
        check(same["max_error"] <= 1.0 / 255 + 1e-6,
              "volray render of the saved scene gives the viewer's image (max %.4f, rmse %.5f)"
              % (same["max_error"], same["rmse"]))

        close_window(display, window)
        try:
            rc = viewer.wait(timeout=20)
        except subprocess.TimeoutExpired:
            rc = None
        check(rc == 0, "closing the window exits 0 (got %s)" % rc)
    finally:
        if viewer is not None and viewer.poll() is None:
            viewer.kill()
        xvfb.terminate()
        try:
            xvfb.wait(timeout=10)
        except subprocess.TimeoutExpired:
            xvfb.kill()
    if FAILURES:
        sys.exit("%d check(s) failed; screenshots in %s" % (len(FAILURES), WORK))


if __name__ == "__main__":
    main()
