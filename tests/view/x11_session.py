"""Driving an X client as a person would, for the viewer's test and measurements: an
Xvfb of its own, xdotool (XTEST input), screenshots with xwd from the server, and the
window manager's close (WM_DELETE_WINDOW)."""
import ctypes
import json
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import time

TOOLS = ["Xvfb", "xdotool", "xwd", "xwdtopnm", "pnmcut", "pnmtopng"]


def missing_tools():
    return [t for t in TOOLS if shutil.which(t) is None]


def start_xvfb(attempts=5):
    """Its own server on a free display (-displayfd), so tests can run side by side. A
    server that announces a display and then exits (it lost a race for that display to one
    still shutting down) is started again, a bounded number of times."""
    for attempt in range(attempts):
        read_end, write_end = os.pipe()
        xvfb = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1280x1024x24",
             "-nolisten", "tcp"],
            pass_fds=[write_end], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(write_end)
        number = b""
        deadline = time.time() + 20
        while not number.endswith(b"\n") and time.time() < deadline:
            ready, _, _ = select.select([read_end], [], [], max(deadline - time.time(), 0))
            chunk = os.read(read_end, 64) if ready else b""
            if not chunk:
                break
            number += chunk
        os.close(read_end)
        display = ":" + number.decode().strip()
        if number.strip() and alive(xvfb, display):
            return xvfb, display
        stop(xvfb)
        time.sleep(0.5 * (attempt + 1))
    sys.exit("Xvfb did not start (%d attempts)" % attempts)


def alive(xvfb, display, timeout=10):
    """The server still runs and answers a client."""
    deadline = time.time() + timeout
    while time.time() < deadline and xvfb.poll() is None:
        probe = subprocess.run(["xdotool", "getdisplaygeometry"], capture_output=True,
                               env=dict(os.environ, DISPLAY=display), timeout=10)
        if probe.returncode == 0:
            return True
        time.sleep(0.2)
    return False


def run(args, timeout=60, **kw):
    return subprocess.run(args, timeout=timeout, check=True, capture_output=True, text=True, **kw)


def xdotool(*args):
    return run(["xdotool", *map(str, args)]).stdout.strip()


def between_frames(viewer, *args):
    """Runs `xdotool ARGS` with the viewer stopped (SIGSTOP), so that all its events reach
    the viewer between two of its frames, as they do on a loaded machine or behind a slow
    frame."""
    viewer.send_signal(signal.SIGSTOP)
    try:
        xdotool(*args)
        time.sleep(0.1)  # the server has delivered them
    finally:
        viewer.send_signal(signal.SIGCONT)


def capture(window, view, path, at=(0, 0)):
    """The window (view None) or a rectangle of the view's size at `at` (its top left by
    default), from the X server."""
    xwd = subprocess.run(["xwd", "-silent", "-id", window], capture_output=True, timeout=30,
                         check=True).stdout
    pnm = subprocess.run(["xwdtopnm"], input=xwd, capture_output=True, timeout=30,
                         check=True).stdout
    if view is not None:
        pnm = subprocess.run(["pnmcut", "-left", str(at[0]), "-top", str(at[1]), "-width", str(view[0]),
                              "-height", str(view[1])], input=pnm, capture_output=True,
                             timeout=30, check=True).stdout
    png = subprocess.run(["pnmtopng"], input=pnm, capture_output=True, timeout=30,
                         check=True).stdout
    with open(path, "wb") as f:
        f.write(png)
    return path


def compare(volray, a, b):
    out = run([volray, "compare", a, b, "--json"]).stdout
    return json.loads(out)


def frames(log_path):
    """The frames a viewer started with --log-frames has drawn so far: "full" or
    "interaction", in order."""
    with open(log_path) as f:
        return re.findall(r"^volray view: frame (full|interaction) ", f.read(), re.M)


def settle(volray, work, window, view, name, log_path, since=None, timeout=30):
    """Screenshots until the full-quality frame is on screen: the viewer's last logged frame
    is full quality (with `since`, one drawn after the first `since` frames: the action's),
    no frame came between two screenshots, and the two agree. Two agreeing screenshots alone
    are not enough on a loaded machine: an interaction frame can stay up longer than the
    gap between them while the full-quality one renders."""
    deadline = time.time() + timeout
    previous = capture(window, view, os.path.join(work, name + "_a.png"))
    before = frames(log_path)
    n = 0
    while time.time() < deadline:
        time.sleep(0.4)
        n += 1
        current = capture(window, view, os.path.join(work, "%s_%d.png" % (name, n % 2)))
        now = frames(log_path)
        done = (now and now[-1] == "full" and len(now) == len(before) and
                (since is None or len(now) > since))
        if done and compare(volray, previous, current)["max_error"] == 0:
            final = os.path.join(work, name + ".png")
            shutil.copyfile(current, final)
            return final
        previous, before = current, now
    with open(log_path) as f:
        tail = f.read().splitlines()[-8:]
    sys.exit("the view did not settle within %d s (%s): %d frames drawn (more than %s expected); "
             "the viewer's log ends:\n  %s" % (timeout, name, len(frames(log_path)), since,
                                              "\n  ".join(tail)))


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



def start_viewer(volray, args, log_path, timeout=60):
    """Starts `volray view ARGS`; waits for its first frame. Returns (process, view size,
    window id, first-frame ms as the viewer measured it)."""
    log = open(log_path, "w+")
    viewer = subprocess.Popen([volray, "view", *args], stdout=log, stderr=subprocess.STDOUT,
                              text=True)
    deadline = time.time() + timeout
    while time.time() < deadline and viewer.poll() is None:
        time.sleep(0.1)
        log.seek(0)
        m = re.search(r"view (\d+) x (\d+) at \(\d+, \d+\).*first frame after (\d+) ms", log.read())
        if m:
            window = xdotool("search", "--sync", "--onlyvisible", "--name", "^volray").split()[0]
            xdotool("windowfocus", "--sync", window)
            return viewer, (int(m.group(1)), int(m.group(2))), window, int(m.group(3))
    viewer.kill()
    log.seek(0)
    sys.exit("the viewer showed no first frame:\n" + log.read())


def drag(window, points, button=1, pause=0.03, modifiers=()):
    """Presses at the first point, moves through the others, releases (window coordinates)."""
    xdotool("mousemove", "--window", window, *points[0])
    for key in modifiers:
        xdotool("keydown", key)
    xdotool("mousedown", button)
    for p in points[1:]:
        xdotool("mousemove", "--window", window, *p)
        time.sleep(pause)
    xdotool("mouseup", button)
    for key in modifiers:
        xdotool("keyup", key)


def shut_down(viewer, xvfb):
    """A viewer still running is killed, then the X server stopped (the scripts' finally)."""
    if viewer is not None and viewer.poll() is None:
        viewer.kill()
    stop(xvfb)


def stop(process, timeout=10):
    if process is None:
        return
    process.terminate()
    try:
        process.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        process.kill()
