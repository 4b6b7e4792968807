"""Tyre-ground force models against a two-track terrain profile (the tyre is not pybullet's).

Both models take the six wheel centres' kinematics and return the force each tyre puts on its
wheel, in world axes, with the point to apply it at. They never pull (lift-off gives zero).

- `PointTire`: a radial spring-damper at the one point under the wheel centre. Used by the
  optimiser, like the simple point-contact tyre of the seed paper.
- `EnvelopingTire`: radial springs around the lower rim, each deflecting against the profile, its
  force normal to the local surface. A step or a log is then met over the footprint, not at a
  point. Used for verification, in the role FTire has in the paper.

Longitudinal and lateral forces come from the same Fiala-type saturating slip law with a
relaxation length, limited by mu N and combined on the friction circle.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from xt28_metrics.errors import InputError
from xt28_sim.model.params import TireParams
from xt28_sim.terrain.surface import LEFT, RIGHT, Terrain

TRACKS = (LEFT, RIGHT) * 3
"""Track of each wheel, corners ordered fl, fr, ml, mr, rl, rr."""


@dataclass
class TireForces:
    """Force of each tyre on its wheel (world axes, N), where it acts (world, m), normal load."""

    fx: list[float]
    fy: list[float]
    fz: list[float]
    at_x: list[float]
    at_z: list[float]
    normal_n: list[float]
    """Normal load, the ground-truth wheel load of the metrics."""


Vec3 = tuple[float, float, float]


class TireModel(Protocol):
    def forces(
        self, centres: Sequence[Vec3], velocities: Sequence[Vec3], spins: Sequence[float]
    ) -> TireForces:
        """Forces on the six wheels for this physics step (advances the slip state one step).

        centres and velocities of the wheel centres in world axes; spins about the axles.
        """
        ...


def fiala(slip: float, stiffness: float, limit_n: float) -> float:
    """Saturating slip force: slope `stiffness` at zero slip, limit_n (mu N) at full sliding."""
    if limit_n <= 0.0:
        return 0.0
    u = abs(slip) * stiffness / (3.0 * limit_n)
    if u >= 1.0:
        return math.copysign(limit_n, slip)
    return math.copysign(limit_n * u * (3.0 - 3.0 * u + u * u), slip)


class SlipForces:
    """Longitudinal and lateral slip forces with relaxation (a first-order carcass deflection).

    Per wheel and direction a deflection u obeys du/dt = v_slip - |v_x| u / sigma; the force is
    the Fiala law of the transient slip u / sigma. At speed this is the steady slip law delayed
    by a relaxation length sigma; at standstill it is a carcass spring, which keeps the stiff
    low-speed slip law stable at the physics step. u is held where the tyre slides.
    """

    def __init__(self, params: TireParams, dt_s: float) -> None:
        self.p = params
        self.dt = dt_s
        self.ux = [0.0] * 6
        self.uy = [0.0] * 6

    def forces(
        self, vx: list[float], vy: list[float], roll_speed: list[float], normal: list[float]
    ) -> tuple[list[float], list[float]]:
        """Slip forces of the six wheels, moving at (vx, vy) with their treads at roll_speed."""
        p, dt, ux_all, uy_all = self.p, self.dt, self.ux, self.uy
        sigma, mu = p.relaxation_length_m, p.friction_coefficient
        cx, cy = p.longitudinal_slip_stiffness_n, p.cornering_stiffness_n_per_rad
        exp, hypot = math.exp, math.hypot
        fxs, fys = [], []
        for i in range(6):
            v = vx[i]
            decay = (v if v > 0.0 else -v) / sigma
            if decay * dt > 1e-9:
                keep = exp(-decay * dt)
                gain = (1.0 - keep) / decay
            else:
                keep, gain = 1.0, dt
            limit = mu * normal[i]
            if limit <= 0.0:  # airborne: the carcass relaxes freely
                ux_all[i] *= keep
                uy_all[i] *= keep
                fxs.append(0.0)
                fys.append(0.0)
                continue
            slide_x, slide_y = 3.0 * limit * sigma / cx, 3.0 * limit * sigma / cy
            ux = ux_all[i] * keep + (roll_speed[i] - v) * gain
            uy = uy_all[i] * keep - vy[i] * gain
            ux = slide_x if ux > slide_x else (-slide_x if ux < -slide_x else ux)
            uy = slide_y if uy > slide_y else (-slide_y if uy < -slide_y else uy)
            ux_all[i], uy_all[i] = ux, uy
            fx, fy = fiala(ux / sigma, cx, limit), fiala(uy / sigma, cy, limit)
            total = hypot(fx, fy)
            if total > limit:
                fx, fy = fx * limit / total, fy * limit / total
            fxs.append(fx)
            fys.append(fy)
        return fxs, fys


class PointTire:
    """Radial spring-damper at the point under the wheel centre."""

    def __init__(self, params: TireParams, terrain: Terrain, dt_s: float) -> None:
        self.p = params
        self.terrain = terrain
        self.slip = SlipForces(params, dt_s)

    def forces(self, centres, velocities, spins) -> TireForces:
        p = self.p
        r0, k, c = p.radius_m, p.vertical_stiffness_n_per_m, p.vertical_damping_n_s_per_m
        height_slope = self.terrain.height_slope
        normals, xs, grounds, vxs, vys, rolls = [], [], [], [], [], []
        for i in range(6):
            x, _, z = centres[i]
            vx, vy, vz = velocities[i]
            ground, slope = height_slope(x, TRACKS[i])
            deflection = r0 - (z - ground)
            if deflection > 0.0:
                normal = k * deflection + c * (slope * vx - vz)
                normals.append(normal if normal > 0.0 else 0.0)
                rolls.append(spins[i] * (r0 - deflection))
            else:
                normals.append(0.0)
                rolls.append(spins[i] * r0)
            xs.append(x)
            grounds.append(ground)
            vxs.append(vx)
            vys.append(vy)
        fx, fy = self.slip.forces(vxs, vys, rolls, normals)
        return TireForces(fx, fy, normals, xs, grounds, normals)


class EnvelopingTire:
    """Radial springs over the lower rim; each force is normal to the local surface it touches.

    Each spring's free length is the tyre radius; its distance to the ground along its ray is
    found by fixed-point iteration on the profile, which gives its contact point. The local
    surface is the envelope through neighbouring springs' contact points: on a smooth profile
    its normal is the ground's, and at an edge (a step, a log's corner) the envelope bridges the
    edge, so a step is met over the footprint and pushes the wheel back as it climbs. The forces
    sum into vertical and longitudinal components and a moment about the wheel centre. Spring
    stiffness: on level ground the tyre carries the nominal static load at the same deflection as
    the point tyre; damping: its vertical damping there equals the point tyre's. Slip forces act
    at the contact centroid along the mean contact tangent.
    """

    ITERATIONS = 3

    def __init__(
        self, params: TireParams, terrain: Terrain, dt_s: float, nominal_load_n: float
    ) -> None:
        self.p = params
        self.terrain = terrain
        half = params.enveloping_half_angle_rad
        self.angles = np.linspace(-half, half, params.enveloping_springs)
        self.sin, self.cos = np.sin(self.angles), np.cos(self.angles)
        self.tracks = np.repeat(np.array(TRACKS)[:, None], self.angles.size, axis=1)
        deflection = nominal_load_n / params.vertical_stiffness_n_per_m
        level = np.maximum(params.radius_m - (params.radius_m - deflection) / self.cos, 0.0)
        self.spring_n_per_m = nominal_load_n / level.sum()
        self.damping_n_s_per_m = params.vertical_damping_n_s_per_m / np.sum((level > 0) / self.cos)
        self.slip = SlipForces(params, dt_s)

    def forces(self, centres, velocities, spins) -> TireForces:
        r0 = self.p.radius_m
        centre = np.array(centres)
        velocity = np.array(velocities)
        x, z = centre[:, :1], centre[:, 2:]
        rho = np.full((6, self.angles.size), r0)
        ground = np.empty_like(rho)
        for _ in range(self.ITERATIONS):
            tips = x + rho * self.sin
            for track in (LEFT, RIGHT):  # rows alternate left, right (TRACKS)
                ground[track::2] = self.terrain.track_heights(tips[track::2], track)
            rho = np.minimum((z - ground) / self.cos, r0)
        dx, dz = rho * self.sin, -rho * self.cos  # contact points from the centre
        slope = self.terrain.slopes(x + dx, self.tracks)
        deflection = r0 - rho
        rate = (slope * velocity[:, :1] - velocity[:, 2:]) / self.cos
        f = self.spring_n_per_m * deflection + self.damping_n_s_per_m * rate
        f = np.maximum(f, 0.0) * (deflection > 0.0)
        tx, tz = _along(dx), _along(dz)  # tangent of the envelope through the contact points
        scale = f / np.hypot(tx, tz)
        fx_parts, fz_parts = -tz * scale, tx * scale  # f times the envelope's upward normal
        fx_sum, fz_sum = fx_parts.sum(axis=1), fz_parts.sum(axis=1)
        moment = (dz * fx_parts - dx * fz_parts).sum(axis=1)
        total = f.sum(axis=1)
        weight = f / np.maximum(total, 1e-9)[:, None]  # force-weighted contact centroid
        at_dx, at_dz = (weight * dx).sum(axis=1).tolist(), (weight * dz).sum(axis=1).tolist()
        fz_list, fxn_list, moments = fz_sum.tolist(), fx_sum.tolist(), moment.tolist()
        normals = [math.hypot(a, b) for a, b in zip(fz_list, fxn_list, strict=True)]
        loaded = (total > 0.0).tolist()
        rolls = [spins[i] * (math.hypot(at_dx[i], at_dz[i]) if loaded[i] else r0) for i in range(6)]
        slips, fys = self.slip.forces(velocity[:, 0].tolist(), velocity[:, 1].tolist(), rolls,
                                      normals)  # fmt: skip
        out = TireForces([], fys, [], [], [], normals)
        for i in range(6):
            cx_i, _, cz_i = centres[i]
            if not loaded[i]:
                values = (0.0, 0.0, cx_i, cz_i - r0)
            else:
                sx, sz, slip = at_dx[i], at_dz[i], slips[i]
                ux, uz = fz_list[i] / normals[i], -fxn_list[i] / normals[i]  # mean tangent
                fx, fz = fxn_list[i] + slip * ux, fz_list[i] + slip * uz
                # One force at the centroid's height, placed so that its moment about the
                # centre is the springs' plus the slip force's at the centroid.
                total_moment = moments[i] + sz * slip * ux - sx * slip * uz
                shift = (sz * fx - total_moment) / fz if abs(fz) > 1e-6 else sx
                values = (fx, fz, cx_i + shift, cz_i + sz)
            for column, value in zip((out.fx, out.fz, out.at_x, out.at_z), values, strict=True):
                column.append(value)
        return out


def _along(a: np.ndarray) -> np.ndarray:
    """Differences along each row: central inside, one-sided at the ends (twice np.gradient)."""
    d = np.empty_like(a)
    d[:, 1:-1] = a[:, 2:] - a[:, :-2]
    d[:, 0] = 2.0 * (a[:, 1] - a[:, 0])
    d[:, -1] = 2.0 * (a[:, -1] - a[:, -2])
    return d


TireFactory = Callable[[TireParams, Terrain, float, float], TireModel]
"""Builds a tyre model from its parameters, the terrain, the physics step (s) and the nominal
static load of one wheel (N)."""

TIRE_MODELS: dict[str, TireFactory] = {
    "point": lambda params, terrain, dt_s, _load_n: PointTire(params, terrain, dt_s),
    "enveloping": EnvelopingTire,
}
"""The tyre models by name: every choice of a tyre (command line, nodes, study configs) is one of
these; a new model is a class with `forces` registered here."""


def make_tire(
    kind: str, params: TireParams, terrain: Terrain, dt_s: float, nominal_load_n: float
) -> TireModel:
    """The tyre model named `kind`, stepping every dt_s."""
    if kind not in TIRE_MODELS:
        raise InputError(f"unknown tyre model {kind!r} ({', '.join(TIRE_MODELS)})")
    return TIRE_MODELS[kind](params, terrain, dt_s, nominal_load_n)
