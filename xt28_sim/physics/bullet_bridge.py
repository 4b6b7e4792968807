"""pybullet's C API for compiled code: the bridge plugin (`bullet_bridge.cpp`, built by `make`).

`attach(client)` loads the plugin into a pybullet client and answers the slot under which the
bridge holds that client's server; compiled code then reads the state, writes the loads and steps
through `read`, `write` and `step` (numba external functions, resolved in the bridge library,
which links to pybullet's own). `available()` says whether the library was built.
"""

from __future__ import annotations

import sys
from pathlib import Path

import llvmlite.binding
from numba import types

from xt28_common.errors import InputError
from xt28_sim.physics.bullet import pybullet

LIBRARY = Path(__file__).with_name("xt28-bullet-bridge.so")
"""Built by make (a name no import can take for a Python module)."""
PLUGIN_POSTFIX = "_xt28"

_i32, _ints = types.int32, types.CPointer(types.int32)
_reals = types.CPointer(types.float64)
read = types.ExternalFunction("xt28_read", _i32(_i32, _i32, _i32, _ints, _ints, _reals, _reals,
                                                _reals))  # fmt: skip
"""(slot, body, n joints, q indices, u indices, base out (13), q out, qd out) -> 0 or -1."""
write = types.ExternalFunction("xt28_write", _i32(_i32, _i32, _i32, _ints, _reals, _reals,
                                                  _reals, _reals))  # fmt: skip
"""(slot, body, n joints, u indices, torques, base force, its point, base torque) -> 0 or -1."""
step = types.ExternalFunction("xt28_step", _i32(_i32))
"""(slot) -> 0 or -1: one stepSimulation."""

_loaded: bool | None = None


def available() -> bool:
    """Whether the bridge is built (and then loaded for compiled code); said once if not."""
    global _loaded
    if _loaded is None:
        _loaded = LIBRARY.exists()
        if _loaded:
            llvmlite.binding.load_library_permanently(str(LIBRARY))
        else:
            print(f"xt28: the pybullet bridge is not built ({LIBRARY}): runs step through "
                  "pybullet's Python API, about twice as slowly; build it with make (or "
                  "python tools/build_bullet_bridge.py)", file=sys.stderr)  # fmt: skip
    return _loaded


def attach(client: int) -> int:
    """The bridge's slot for this pybullet client (DIRECT connections: the server is in this
    process and this thread)."""
    if not available():
        raise InputError(f"the pybullet bridge is not built ({LIBRARY.name}): run make")
    plugin = pybullet.loadPlugin(str(LIBRARY), PLUGIN_POSTFIX, physicsClientId=client)
    slot = pybullet.executePluginCommand(plugin, physicsClientId=client) if plugin >= 0 else -1
    if slot < 0:
        raise InputError(f"pybullet refused the bridge plugin {LIBRARY} (plugin {plugin})")
    return slot
