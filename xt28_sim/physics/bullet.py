"""pybullet, imported without the build-time banner its C module prints at import.

Every module of xt28 takes pybullet from here, so no command prints "pybullet build time: ..."
(it would land in the middle of a command's own output). An import error still raises.
"""

from __future__ import annotations

import os
import sys


def _quiet_import():
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        import pybullet
    finally:
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        for fd in (*saved, devnull):
            os.close(fd)
    return pybullet


pybullet = _quiet_import()
