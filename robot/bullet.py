"""PyBullet, imported once without its start-up banner.

``import pybullet`` prints "pybullet build time: ..." from C, which would stand before
the one-line error or the JSON that entry points print. The import here points file
descriptors 1 and 2 at /dev/null for the duration of the import only (an ImportError is
still raised normally, after they are restored). Every module of the body imports
``pb`` from here.
"""

import os
import sys


def _quiet_import():
    sys.stdout.flush()
    sys.stderr.flush()
    saved = {fd: os.dup(fd) for fd in (1, 2)}
    try:
        with open(os.devnull, "wb") as null:
            for fd in saved:
                os.dup2(null.fileno(), fd)
            import pybullet
    finally:
        for fd, copy in saved.items():
            os.dup2(copy, fd)
            os.close(copy)
    return pybullet


pb = _quiet_import()
