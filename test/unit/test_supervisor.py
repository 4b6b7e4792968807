"""The supervisor's watchdog on two clocks: the node's (stamps) and its own monotonic one
(arrivals). A stamp ahead of the node's clock, a clock that stops or steps back, and sensors
that stop all end in the safe command."""

import numpy as np
import pytest

from xt28_control.controller import SuspensionController
from xt28_control.gains import DEFAULT_GAINS
from xt28_control.supervisor import OK, WARN, Supervisor
from xt28_sim.model.controller_interface import ControllerContext
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.signals import machine_readings
from xt28_sim.model.suspension_kinds import SEMI_ACTIVE

PERIOD_S = 0.004
WATCHDOG_S = 5 * PERIOD_S  # the node's defaults: five control periods for all three settings
PARAMS = load_params()
GEOMETRY = Geometry(PARAMS)
STATIC = GEOMETRY.static_state()


def supervisor() -> Supervisor:
    controller = SuspensionController("l_egh", DEFAULT_GAINS)
    controller.reset(ControllerContext(SEMI_ACTIVE, PERIOD_S, PARAMS, GEOMETRY, STATIC))
    return Supervisor(controller, WATCHDOG_S, WATCHDOG_S, WATCHDOG_S)


def reading(stamp_s: float):
    return machine_readings(stamp_s, [0.0, 0.0, 9.81], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0],
                            STATIC.arm_q_rad, np.zeros(6), np.zeros(6))  # fmt: skip


def stream(s: Supervisor, start_s: float, steps: int, *, lead_s: float = 0.0, steady0: float = 0.0):
    """Samples every period stamped `lead_s` ahead of the node's clock, which reads true time;
    the decisions of each tick."""
    decisions = []
    for k in range(steps):
        now = start_s + k * PERIOD_S
        s.sensors(reading(now + lead_s), now, steady0 + k * PERIOD_S)
        decisions.append(s.command(now, steady0 + k * PERIOD_S))
    return decisions


def within_a_period_of_the_watchdog(silence_s: float) -> bool:
    """The tick that trips comes after the watchdog's time and no later than a period after."""
    return WATCHDOG_S - 1e-9 <= silence_s <= WATCHDOG_S + PERIOD_S + 1e-9


def is_safe(s: Supervisor, decision) -> bool:
    return np.array_equal(decision.command, s.controller.safe_command())


def test_true_stamps_command():
    s = supervisor()
    decisions = stream(s, 100.0, 50)
    assert all(d.level == OK and d.message == "commanding" for d in decisions)
    assert s.ahead == 0


@pytest.mark.parametrize("lead_s", [0.05, 10.0, 3600.0, 1e9])
def test_stamps_ahead_of_the_clock_are_refused_and_end_in_the_safe_command(lead_s):
    """The reported case (10 s, 1 h ahead) and its neighbours: from the first sample on."""
    s = supervisor()
    decisions = stream(s, 100.0, 50, lead_s=lead_s)
    assert all(d.level == WARN and is_safe(s, d) for d in decisions)
    assert all(d.message.startswith("stamp: sensor data") for d in decisions)
    assert f"{lead_s:.3f} s ahead" in decisions[-1].message
    assert s.ahead == 50


def test_a_lead_within_the_tolerance_is_taken():
    s = supervisor()
    decisions = stream(s, 100.0, 50, lead_s=0.5 * WATCHDOG_S)
    assert all(d.level == OK for d in decisions) and s.ahead == 0


def test_stamps_that_jump_ahead_mid_stream_hold_then_trip_within_the_watchdog():
    """One stray sample is refused and the last good data serves; when they persist, the safe
    command comes once that data is older than the watchdog (on either clock)."""
    s = supervisor()
    stream(s, 100.0, 20)
    now0, steady0 = 100.0 + 20 * PERIOD_S, 20 * PERIOD_S
    decisions = stream(s, now0, 20, lead_s=10.0, steady0=steady0)
    held = [d for d in decisions if d.level == OK]
    assert held and all(not is_safe(s, d) for d in held)
    first_safe = next(k for k, d in enumerate(decisions) if d.level != OK)
    assert within_a_period_of_the_watchdog((first_safe + 1) * PERIOD_S)
    assert all(d.message.startswith("stamp:") for d in decisions[first_safe:])
    assert s.ahead == 20
    stream(s, now0 + 20 * PERIOD_S, 5, steady0=steady0 + 20 * PERIOD_S)  # true stamps again
    assert s.command(now0 + 25 * PERIOD_S, steady0 + 25 * PERIOD_S).level == OK


def test_a_stopped_clock_does_not_stop_the_watchdog():
    """/clock stops (the node's clock stands at the last stamp) and so do the sensors: the
    stamps never age, the arrivals do."""
    s = supervisor()
    stream(s, 100.0, 10)
    now = 100.0 + 9 * PERIOD_S  # the clock stands here from now on
    ticks = [s.command(now, 9 * PERIOD_S + k * PERIOD_S) for k in range(1, 20)]
    tripped = [k for k, d in enumerate(ticks, 1) if d.level != OK]
    assert tripped and within_a_period_of_the_watchdog(tripped[0] * PERIOD_S)
    assert ticks[-1].message.startswith("watchdog: no sensor data for")
    assert is_safe(s, ticks[-1])


def test_a_clock_stepped_back_behind_the_held_data_ends_in_the_safe_command():
    s = supervisor()
    stream(s, 100.0, 10)
    decision = s.command(50.0, 10 * PERIOD_S)  # the clock jumped back 50 s, the data is fresh
    assert decision.level == WARN and is_safe(s, decision)
    assert "ahead of the node's clock (it stepped back" in decision.message


def test_old_stamps_trip_at_once():
    s = supervisor()
    decisions = stream(s, 100.0, 10, lead_s=-1.0)
    assert all(d.message == "watchdog: sensor data 1.000 s old" for d in decisions)
