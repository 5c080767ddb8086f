"""Can PyBullet's window (``pb.connect(pb.GUI)``) open here?

On Linux, PyBullet's GUI opens an X display; without one it does not raise but ends the
interpreter (exit 1, nothing to catch). `display_problem` asks first, the way the window
would: ``DISPLAY`` must be set and libX11 must open it. macOS and Windows always have their
window system. Nothing here imports PyBullet.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys


def display_problem() -> str | None:
    """Why PyBullet's window cannot open here (one phrase), or None if it can."""
    if not sys.platform.startswith("linux"):
        return None
    name = os.environ.get("DISPLAY")
    if not name:
        return "no display: DISPLAY is not set (on a headless machine run under xvfb-run)"
    library = ctypes.util.find_library("X11") or "libX11.so.6"
    try:
        x11 = ctypes.CDLL(library)
    except OSError:
        return "no display: libX11 cannot be loaded"
    x11.XOpenDisplay.restype = ctypes.c_void_p
    x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x11.XCloseDisplay.argtypes = [ctypes.c_void_p]
    handle = x11.XOpenDisplay(name.encode())
    if not handle:
        return f"no display: DISPLAY={name!r} cannot be opened"
    x11.XCloseDisplay(handle)
    return None


def display_available() -> bool:
    """PyBullet's window can open here (`display_problem` is None)."""
    return display_problem() is None
