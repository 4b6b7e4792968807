"""Suspension elements in the pendulum-arm cylinders (one per corner): unsuspended, passive,
semi-active, active, hydro-pneumatic.

Each element turns cylinder length L, rate dL/dt and the controller's command into the force it
really applies along the cylinder (push > 0, which lowers the wheel), keeping whatever internal
state its hardware has. Springs are preloaded so that the machine stands at its static ride
height: F_spring = F0 + k (L0 - L), with L0, F0 of the static state.

- `unsuspended`: no element; the arm joint is fixed at its static angle (the plant's job).
- `passive`: spring plus linear damper -c dL/dt. Command ignored.
- `semi_active`: spring plus a variable damper whose coefficient follows the commanded one
  (clipped to [c_min, c_max]) with a first-order lag. c >= 0, so the damper never adds energy.
  Command: damping coefficient, N s/m (NaN keeps the last command).
- `active`: actuator force following the command with a first-order lag and a rate limit, in
  parallel with a spring (whose preload carries the static load) and a damper; the total stays
  within the cylinder's push and pull capacity. Command: actuator force, N (NaN keeps the last).
- `hydropneumatic`: the piston chamber through a line and an orifice to a gas accumulator, the
  annulus to tank: the gas's polytropic pressure plus the line's laminar and the orifice's
  quadratic drop at the chamber's flow, capped by a relief valve (its oil lost to tank), none
  where the chamber cavitates. Command ignored.

Each element's law is a compiled kernel (`xt28_sim.model.compiled`) on its `data` (a `LawData`
of the element's own class, registered in `LAWS`), called from compiled code as
`suspension_law(data, length, rate, command, force out)`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from xt28_common.errors import InputError
from xt28_sim.model.compiled import compiled, seam
from xt28_sim.model.geometry import StaticState
from xt28_sim.model.params import HydropneumaticParams, MachineParams, SuspensionParams
from xt28_sim.model.suspension_kinds import (
    ACTIVE,
    HYDROPNEUMATIC,
    PASSIVE,
    SEMI_ACTIVE,
    SuspensionKind,
    cylinder_capacity_n,
)


class LawData(NamedTuple):
    """An element's arrays: its static lengths and forces, its law's parameters (a NamedTuple of
    the law's own, spring stiffness first), state rows, the damper's force of the last step (N)
    and the corner-steps at the cylinder's capacity so far (one count). Each element has its
    own subclass: the law is chosen by it."""

    l0: np.ndarray
    f0: np.ndarray
    params: NamedTuple
    state: np.ndarray
    damper: np.ndarray
    saturated: np.ndarray


def suspension_law(data, length, rate, command, force):
    """Compiled code only: the applied cylinder force of each corner into force, by the element
    whose data this is."""


LAWS = seam(suspension_law, "suspension law")


class SuspensionElement:
    """Base: the preloaded spring shared by every suspended element. Values per corner."""

    kind: SuspensionKind
    Data: type[LawData] = LawData

    def __init__(
        self,
        params: SuspensionParams,
        static_length_m: Sequence[float],
        static_force_n: Sequence[float],
        law_params: NamedTuple,
        state_rows: int,
    ) -> None:
        self.p = params
        corners = len(static_length_m)
        self.data = self.Data(
            np.asarray(static_length_m, dtype=float).copy(),
            np.asarray(static_force_n, dtype=float).copy(),
            law_params,
            np.zeros((max(state_rows, 1), corners)),
            np.zeros(corners),
            np.zeros(1, dtype=np.int64),
        )
        self.l0, self.f0, self.params, self.state = self.data[:4]
        self.damper_force_n = self.data.damper
        """Force of the dissipative part in the last step (for energy checks)."""

    @classmethod
    def build(cls, params: MachineParams, static_length_m, static_force_n,
              dt_s: float) -> SuspensionElement:  # fmt: skip
        """The element of a run: the machine's suspension parameters, in its cylinders."""
        return cls(params.suspension, static_length_m, static_force_n, dt_s)

    @property
    def saturated_steps(self) -> int:
        """Corner-steps at the cylinder's push or pull capacity (an actuator limit)."""
        return int(self.data.saturated[0])

    @property
    def k(self) -> float:
        """Spring stiffness (N/m)."""
        return self.params.stiffness_n_per_m

    def springs(self, length_m: np.ndarray) -> np.ndarray:
        """The preloaded spring's force at these lengths."""
        return self.f0 + self.k * (self.l0 - np.asarray(length_m, dtype=float))

    def apply(self, length: np.ndarray, rate: np.ndarray, command: np.ndarray,
              force_out: np.ndarray) -> None:  # fmt: skip
        """`suspension_law` from Python."""
        LAWS[type(self.data)](self.data, length, rate, command, force_out)

    def force(self, length_m, rate_m_s, command) -> list[float]:
        """`apply` to sequences: the applied forces."""
        out = np.empty(self.l0.size)
        self.apply(*(np.asarray(v, dtype=float) for v in (length_m, rate_m_s, command)), out)
        return out.tolist()


@compiled
def _held(state, command):
    """The new command where one is given, the previous (state[1]) where it is NaN."""
    for i in range(command.shape[0]):
        if not np.isnan(command[i]):
            state[1, i] = command[i]


@compiled
def _spring_and_damper(d, i, k, c, length, rate):
    """Corner i's preloaded spring (stiffness k) and damper (c): its force; the damper's into
    d.damper."""
    d.damper[i] = -c * rate[i]
    return d.f0[i] + k * (d.l0[i] - length[i]) + d.damper[i]


class PassiveParams(NamedTuple):
    stiffness_n_per_m: float
    damping_n_s_per_m: float


class PassiveLaw(LawData):
    __slots__ = ()


@compiled
def passive_law(d, length, rate, command, force):
    """Spring and linear damper."""
    k, c = d.params.stiffness_n_per_m, d.params.damping_n_s_per_m
    for i in range(force.shape[0]):
        force[i] = _spring_and_damper(d, i, k, c, length, rate)


class SemiActiveParams(NamedTuple):
    stiffness_n_per_m: float
    damping_min_n_s_per_m: float
    damping_max_n_s_per_m: float
    blend: float
    """The lag's share of the way to the command per step."""


class SemiActiveLaw(LawData):
    __slots__ = ()


@compiled
def semi_active_law(d, length, rate, command, force):
    """Spring and a damper whose coefficient (state[0]) follows the held command (state[1])
    clipped, with a first-order lag."""
    p = d.params
    k, low, high, blend = (p.stiffness_n_per_m, p.damping_min_n_s_per_m, p.damping_max_n_s_per_m,
                           p.blend)  # fmt: skip
    state = d.state
    _held(state, command)
    for i in range(force.shape[0]):
        c = state[0, i]
        c = c + (min(max(state[1, i], low), high) - c) * blend
        state[0, i] = c
        force[i] = _spring_and_damper(d, i, k, c, length, rate)


class ActiveParams(NamedTuple):
    stiffness_n_per_m: float
    damping_n_s_per_m: float
    blend: float
    """The lag's share of the way to the command per step."""
    step_n: float
    """The largest change of the actuator force per step."""
    push_n: float
    pull_n: float


class ActiveLaw(LawData):
    __slots__ = ()


@compiled
def active_law(d, length, rate, command, force):
    """Actuator force (state[0]) following the held command (state[1]) with a lag and a rate
    limit, with a spring and a damper, within the capacity."""
    p, state = d.params, d.state
    k, c, blend, step = p.stiffness_n_per_m, p.damping_n_s_per_m, p.blend, p.step_n
    push, pull = p.push_n, p.pull_n
    _held(state, command)
    saturated = 0
    for i in range(force.shape[0]):
        a = state[0, i]
        # first-order lag, rate limit, and no wind-up past the capacity
        a = min(max(a + min(max((state[1, i] - a) * blend, -step), step), -pull), push)
        state[0, i] = a
        total = min(max(_spring_and_damper(d, i, k, c, length, rate) + a, -pull), push)
        force[i] = total
        saturated += (total == push) + (total == -pull)
    d.saturated[0] += saturated


class HydropneumaticParamsOfLaw(NamedTuple):
    stiffness_n_per_m: np.ndarray
    """Each corner's gas spring linearised at its static state, n p A^2 / V."""
    area_m2: float
    """The full piston's."""
    static_gas_m3: float
    """The gas volume at the static state (the same at every corner: each is precharged to the
    same share of its static pressure)."""
    accumulator_volume_m3: float
    precharge_pa: np.ndarray
    polytropic_index: float
    line_pa_s_per_m3: float
    orifice_pa_s2_per_m6: float
    """The orifice's pressure drop per flow squared: rho / (2 (Cd A)^2)."""
    relief_pa: float
    dt_s: float


class HydropneumaticLaw(LawData):
    __slots__ = ()


VENTED, VOID = 0, 1
"""The hydro-pneumatic state's rows: the oil each corner's relief valve let out to tank so far,
and the vapour in its chamber (m^3)."""


@compiled
def _line_flow(drop, line, orifice):
    """The flow (m^3/s) through the line and orifice under this pressure drop: the root of
    line q + orifice q |q| = drop."""
    size = abs(drop)
    flow = 2.0 * size / (line + math.sqrt(line * line + 4.0 * orifice * size))
    return flow if drop >= 0.0 else -flow


@compiled
def hydropneumatic_law(d, length, rate, command, force):
    """The piston chamber's pressure on the full piston. Its oil is the accumulator's
    complement: the gas volume follows the stroke, the oil vented and the chamber's vapour.
    The pressure is the gas's plus the line's and orifice's drop at the chamber's flow, capped by
    the relief valve (the oil it lets out is lost); where it would fall below tank's, or the
    accumulator is empty, the chamber cavitates: no pressure, its vapour filled by the
    accumulator's oil and collapsed as the cylinder closes."""
    p, state = d.params, d.state
    area, full, line, orifice = (p.area_m2, p.accumulator_volume_m3, p.line_pa_s_per_m3,
                                 p.orifice_pa_s2_per_m6)  # fmt: skip
    relieved = 0
    for i in range(force.shape[0]):
        gas = p.static_gas_m3 + area * (length[i] - d.l0[i]) + state[VENTED, i] - state[VOID, i]
        if gas > full:  # the accumulator has emptied: the chamber's oil parts
            state[VOID, i] += gas - full
            gas = full
        gas_pa = p.precharge_pa[i] * (full / max(gas, 1e-6 * full)) ** p.polytropic_index
        flow = -area * rate[i]  # out of the chamber
        chamber = gas_pa + line * flow + orifice * flow * abs(flow)
        if state[VOID, i] > 0.0 or chamber < 0.0:
            through = _line_flow(-gas_pa, line, orifice) if gas < full else 0.0
            state[VOID, i] = max(state[VOID, i] + (through - flow) * p.dt_s, 0.0)
            chamber = 0.0
        elif chamber > p.relief_pa:
            chamber = p.relief_pa
            through = _line_flow(chamber - gas_pa, line, orifice)
            state[VENTED, i] += (flow - through) * p.dt_s
            relieved += 1
        force[i] = area * chamber
        d.damper[i] = area * (chamber - gas_pa)
    d.saturated[0] += relieved


LAWS[PassiveLaw] = passive_law
LAWS[SemiActiveLaw] = semi_active_law
LAWS[ActiveLaw] = active_law
LAWS[HydropneumaticLaw] = hydropneumatic_law


class Passive(SuspensionElement):
    kind = PASSIVE
    Data = PassiveLaw

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        p = params
        law = PassiveParams(float(p.spring_stiffness_n_per_m), float(p.damping_n_s_per_m))
        super().__init__(p, static_length_m, static_force_n, law, 0)


class SemiActive(SuspensionElement):
    kind = SEMI_ACTIVE
    Data = SemiActiveLaw

    def __init__(self, params, static_length_m, static_force_n, dt_s) -> None:
        p = params
        if p.damping_min_n_s_per_m > p.damping_max_n_s_per_m:
            raise InputError("suspension.damping_min_n_s_per_m exceeds damping_max_n_s_per_m")
        blend = 1.0 - math.exp(-dt_s / p.damper_time_constant_s)
        law = SemiActiveParams(float(p.spring_stiffness_n_per_m), float(p.damping_min_n_s_per_m),
                               float(p.damping_max_n_s_per_m), blend)  # fmt: skip
        super().__init__(p, static_length_m, static_force_n, law, 2)
        self.state[:] = min(max(p.damping_n_s_per_m, p.damping_min_n_s_per_m),
                            p.damping_max_n_s_per_m)  # fmt: skip

    @property
    def damping(self) -> np.ndarray:
        """The damping coefficient of each corner (N s/m)."""
        return self.state[0]


class Active(SuspensionElement):
    kind = ACTIVE
    Data = ActiveLaw

    def __init__(self, params, static_length_m, static_force_n, dt_s, capacity_n) -> None:
        p = params
        push, pull = capacity_n
        law = ActiveParams(float(p.active_spring_stiffness_n_per_m),
                           float(p.active_damping_n_s_per_m),
                           1.0 - math.exp(-dt_s / p.actuator_time_constant_s),
                           float(p.actuator_rate_limit_n_per_s * dt_s), float(push),
                           float(pull))  # fmt: skip
        super().__init__(p, static_length_m, static_force_n, law, 2)

    @classmethod
    def build(cls, params, static_length_m, static_force_n, dt_s) -> Active:
        return cls(params.suspension, static_length_m, static_force_n, dt_s,
                   cylinder_capacity_n(params.cylinder))  # fmt: skip

    @property
    def actuator_n(self) -> np.ndarray:
        """The actuator force of each corner (N)."""
        return self.state[0]


class Hydropneumatic(SuspensionElement):
    """Each corner's oil charged so that it stands at its static length (its gas at the static
    pressure F0 / A), its accumulator precharged to a share of that pressure."""

    kind = HYDROPNEUMATIC
    Data = HydropneumaticLaw

    def __init__(self, params: HydropneumaticParams, area_m2: float, static_length_m,
                 static_force_n, dt_s: float) -> None:  # fmt: skip
        p = params
        static_pa = np.asarray(static_force_n, dtype=float) / area_m2
        if np.any(static_pa <= 0.0):
            raise InputError("a hydro-pneumatic cylinder cannot pull: a static force is not a push")
        if p.relief_pressure_pa <= static_pa.max():
            raise InputError(
                f"suspension.relief_pressure_pa {p.relief_pressure_pa:.4g} Pa is not above the "
                f"static pressure {static_pa.max():.4g} Pa"
            )
        n = p.polytropic_index
        gas = p.accumulator_volume_m3 * p.precharge_ratio ** (1.0 / n)
        orifice_m2 = p.discharge_coefficient * math.pi / 4.0 * p.orifice_diameter_m**2
        law = HydropneumaticParamsOfLaw(
            n * static_pa * area_m2**2 / gas, float(area_m2), float(gas),
            float(p.accumulator_volume_m3), p.precharge_ratio * static_pa, float(n),
            float(p.line_resistance_pa_s_per_m3), p.oil_density_kg_per_m3 / (2.0 * orifice_m2**2),
            float(p.relief_pressure_pa), float(dt_s))  # fmt: skip
        super().__init__(p, static_length_m, static_force_n, law, 2)

    @classmethod
    def build(cls, params, static_length_m, static_force_n, dt_s) -> Hydropneumatic:
        return cls(params.model("suspension", cls.kind.name), params.cylinder.piston_area_m2,
                   static_length_m, static_force_n, dt_s)  # fmt: skip

    @property
    def k(self) -> np.ndarray:
        """Each corner's gas spring linearised at its static state (N/m)."""
        return self.params.stiffness_n_per_m

    @property
    def vented_m3(self) -> np.ndarray:
        """The oil each corner's relief valve has let out to tank."""
        return self.state[VENTED]

    def springs(self, length_m) -> np.ndarray:
        """The gas's force at rest at these lengths with the oil the corners hold now (none
        where the accumulator is empty)."""
        p = self.params
        gas = p.static_gas_m3 + p.area_m2 * (np.asarray(length_m, dtype=float) - self.l0)
        gas = gas + self.state[VENTED]
        held = gas < p.accumulator_volume_m3
        gas = np.clip(gas, 1e-6 * p.accumulator_volume_m3, p.accumulator_volume_m3)
        pressure = p.precharge_pa * (p.accumulator_volume_m3 / gas) ** p.polytropic_index
        return np.where(held, p.area_m2 * pressure, 0.0)


ELEMENTS: dict[SuspensionKind, type[SuspensionElement]] = {
    e.kind: e for e in (Passive, SemiActive, Active, Hydropneumatic)
}
"""The element of each suspended kind."""


def make_element(
    kind: SuspensionKind,
    params: MachineParams,
    static_length_m: Sequence[float],
    static_force_n: Sequence[float],
    dt_s: float,
) -> SuspensionElement | None:
    """The element of `kind` in this machine's cylinders, preloaded for this static state (None
    for a kind whose arms are fixed)."""
    if not kind.suspended:
        return None
    return ELEMENTS[kind].build(params, static_length_m, static_force_n, dt_s)


def static_stiffness_n_per_m(kind: SuspensionKind, params: MachineParams, static: StaticState):
    """Each cylinder's spring about this static state (N/m): a linear kind's spring, a
    hydro-pneumatic one's gas spring linearised (one value per corner)."""
    element = make_element(kind, params, static.cylinder_length_m, static.cylinder_force_n,
                           params.numerics.physics_step_s)  # fmt: skip
    if element is None:
        raise InputError(f"a {kind.name} machine has no cylinder springs")
    return element.k
