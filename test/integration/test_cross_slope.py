"""The tyres' reactions on a cross slope act at the ground along its normal, as a real slope's
do: the machine's static lean there is the hand statics' with the overturning lever from the
ground (the seed paper's point tyre pushed vertically under the wheel centres, and the machine
leaned 2.5 degrees where these statics give 3.9)."""

import math

import numpy as np
import pytest

from xt28_sim.model.geometry import G_M_S2, Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.suspension_kinds import suspension_kind
from xt28_sim.physics.frames import RigidFrame
from xt28_sim.physics.suspension import static_stiffness_n_per_m
from xt28_sim.run.runner import START_MARGIN_M, RunConfig, Simulator
from xt28_sim.terrain.inclined import Inclined
from xt28_sim.terrain.profile import TerrainProfile

SLOPE_RAD = math.radians(10.0)
FLAT = TerrainProfile(0.0, 0.05, np.zeros((1600, 2)), "flat")


def hand_lean_rad(params) -> float:
    """The sprung body's lean beyond the slope, standing across it: its weight's component along
    the slope at its centre of mass's height above the ground, against the corners' roll
    stiffness (each corner's wheel rate in series with its tyre, at half the track) less the
    weight's own overturning as the body leans."""
    geometry = Geometry(params)
    static = geometry.static_state()
    spring = static_stiffness_n_per_m(suspension_kind("passive"), params, static)
    wheel = geometry.wheel_rate_n_per_m(spring, static)
    tyre = params.tire.vertical_stiffness_n_per_m
    roll_stiffness = (
        np.sum(wheel * tyre / (wheel + tyre)) * (0.5 * params.geometry.track_width_m) ** 2
    )
    chassis, payload = params.chassis, params.payload
    mass = chassis.mass_kg + payload.mass_kg
    height = (chassis.mass_kg * chassis.com_m[2] + payload.mass_kg * payload.com_m[2]) / mass
    overturning = mass * G_M_S2 * height
    return overturning * math.sin(SLOPE_RAD) / (roll_stiffness - overturning)


@pytest.mark.parametrize("tire", ["point", "enveloping"])
def test_the_static_lean_on_a_10_degree_cross_slope_is_the_real_ground_statics(tire):
    """On the rigid frame, which the hand statics describe (one body on its corners; the
    sectioned frames' statics are `lateral_roll`'s, test_load_cases.py)."""
    params = load_params()
    config = RunConfig(params, FLAT, 0.5, 50.0, "passive", tire, record=True, frame=RigidFrame)
    config.terrain = Inclined(FLAT, 0.0, SLOPE_RAD, params.geometry.track_width_m,
                              ramp_from_m=config.front_m() + START_MARGIN_M)  # fmt: skip
    result = Simulator().run(config)
    assert result.status == "finished"
    ts = result.timeseries
    settled = ts["t_s"] > 40.0  # 10 s on the full slope
    roll = ts["truth_chassis_rpy_rad"][settled, 0]
    assert np.ptp(roll) < 1e-3
    lean = math.degrees(np.mean(roll) - SLOPE_RAD)
    assert math.degrees(hand_lean_rad(params)) == pytest.approx(3.9, abs=0.05)
    assert lean == pytest.approx(math.degrees(hand_lean_rad(params)), abs=0.2)
