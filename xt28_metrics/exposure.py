"""Daily exposure to whole-body vibration as Directive 2002/44/EC defines it (Annex B, Art. 3).

Both forms take the worst axis with the Directive's own factors (1.4 a_wx, 1.4 a_wy, a_wz), not the
vector sum, and whatever factors the ISO 2631 evaluation used.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from xt28_common.errors import InputError

DIRECTIVE_FACTORS = {"x": 1.4, "y": 1.4, "z": 1.0}
A8_ACTION_M_S2 = 0.5
A8_LIMIT_M_S2 = 1.15
VDV_ACTION_M_S175 = 9.1
VDV_LIMIT_M_S175 = 21.0
REFERENCE_DAY_H = 8.0
SECONDS_PER_HOUR = 3600.0
DAY_H = 24.0


@dataclass(frozen=True)
class DailyExposure:
    """A(8), the day's VDV, the action/limit flags and the exposure hours that reach each value.

    Flags are true when the value is reached (>=). Hours are inf when the vibration is zero.
    """

    exposure_hours: float
    a8_m_s2: float
    vdv_m_s175: float
    hours_to_action_a8: float
    hours_to_limit_a8: float
    hours_to_action_vdv: float
    hours_to_limit_vdv: float

    @property
    def a8_action(self) -> bool:
        return self.a8_m_s2 >= A8_ACTION_M_S2

    @property
    def a8_limit(self) -> bool:
        return self.a8_m_s2 >= A8_LIMIT_M_S2

    @property
    def vdv_action(self) -> bool:
        return self.vdv_m_s175 >= VDV_ACTION_M_S175

    @property
    def vdv_limit(self) -> bool:
        return self.vdv_m_s175 >= VDV_LIMIT_M_S175


def _hours_a8(a_max: float, threshold: float) -> float:
    return REFERENCE_DAY_H * (threshold / a_max) ** 2 if a_max > 0.0 else math.inf


def _hours_vdv(vdv_max: float, measured_s: float, threshold: float) -> float:
    return measured_s * (threshold / vdv_max) ** 4 / SECONDS_PER_HOUR if vdv_max > 0.0 else math.inf


def check_exposure_hours(exposure_hours: float) -> float:
    """A daily exposure time: more than nothing, at most a day."""
    if not (math.isfinite(exposure_hours) and 0.0 < exposure_hours <= DAY_H):
        raise InputError(
            f"exposure time must be positive and at most {DAY_H:g} h a day; got {exposure_hours} h"
        )
    return exposure_hours


def daily_exposure(
    a_w_m_s2: Mapping[str, float],
    vdv_m_s175: Mapping[str, float],
    measured_s: float,
    exposure_hours: float = REFERENCE_DAY_H,
) -> DailyExposure:
    """Daily exposure from per-direction a_w and VDV measured over `measured_s` seconds.

    A(8) = max_i(k_i a_wi) sqrt(T/8 h); VDV_day = max_i(k_i VDV_i) (T/T_meas)^¼, T the daily
    exposure time. The hours to a value follow from the same laws solved for T.
    """
    check_exposure_hours(exposure_hours)
    if not (math.isfinite(measured_s) and measured_s > 0.0):
        raise InputError(f"measurement duration must be positive; got {measured_s} s")
    a_max = max(DIRECTIVE_FACTORS[d] * a for d, a in a_w_m_s2.items())
    vdv_max = max(DIRECTIVE_FACTORS[d] * v for d, v in vdv_m_s175.items())
    exposure_s = exposure_hours * SECONDS_PER_HOUR
    return DailyExposure(
        exposure_hours=exposure_hours,
        a8_m_s2=a_max * math.sqrt(exposure_hours / REFERENCE_DAY_H),
        vdv_m_s175=vdv_max * (exposure_s / measured_s) ** 0.25,
        hours_to_action_a8=_hours_a8(a_max, A8_ACTION_M_S2),
        hours_to_limit_a8=_hours_a8(a_max, A8_LIMIT_M_S2),
        hours_to_action_vdv=_hours_vdv(vdv_max, measured_s, VDV_ACTION_M_S175),
        hours_to_limit_vdv=_hours_vdv(vdv_max, measured_s, VDV_LIMIT_M_S175),
    )
