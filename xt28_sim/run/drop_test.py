"""The body's ride modes measured as on a rig: a small drop in a mode's shape, the free response
of the sprung body's centre of mass, its spectral peak.

What the multibody gives, for checking against the analytic estimate (`Geometry.ride_modes`):
light cylinder and tyre damping, and no drive (free-rolling wheels), so that the modes ring and
nothing restrains the body fore and aft.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import MachineParams, load_params
from xt28_sim.physics.drives import FreeRolling
from xt28_sim.run.runner import RunConfig, Simulator
from xt28_sim.terrain.profile import TerrainProfile

RIG = [
    "suspension.damping_n_s_per_m=4000",
    "tire.vertical_damping_n_s_per_m=500",
]
FLAT = TerrainProfile(0.0, 0.05, np.zeros((400, 2)), "flat")


def rig_params() -> MachineParams:
    return load_params(overrides=RIG)


def drop_test(mode: int, params: MachineParams | None = None, drop_m: float = 0.02,
              duration_s: float = 20.0) -> tuple[float, float]:  # fmt: skip
    """(measured, analytic) frequency in Hz of body mode `mode` (0: heave-pitch, 1: bounce)."""
    params = params or rig_params()
    geometry = Geometry(params)
    frequencies, shapes = geometry.ride_modes(params.suspension.spring_stiffness_n_per_m)
    heave, pitch, _ = shapes[:, mode] / shapes[0, mode] * drop_m
    config = RunConfig(params, FLAT, 0.0, duration_s, drive=FreeRolling, record=True,
                       start_offset=(heave, pitch))  # fmt: skip
    ts = Simulator().run(config).timeseries
    rotation = Rotation.from_quat(ts["chassis_orientation_xyzw"]).as_matrix()
    z = ts["truth_chassis_position_m"][:, 2] + (rotation @ geometry.sprung.com_m)[:, 2]
    spectrum = np.abs(np.fft.rfft((z - z.mean()) * np.hanning(z.size), 2**18))
    f = np.fft.rfftfreq(2**18, ts["t_s"][1] - ts["t_s"][0])
    band = (f > 0.3) & (f < 5.0)
    return float(f[band][np.argmax(spectrum[band])]), float(frequencies[mode])
