"""Directive 2002/44/EC daily exposure against numbers worked by hand."""

import math

import pytest

from xt28_common.errors import InputError
from xt28_metrics import daily_exposure


def test_a8_takes_the_worst_factored_axis():
    e = daily_exposure({"x": 0.30, "y": 0.20, "z": 0.60}, {"z": 1.0}, 600.0, 8.0)
    # 1.4*0.30 = 0.42, 1.4*0.20 = 0.28, 0.60: z is worst, not the vector sum.
    assert e.a8_m_s2 == pytest.approx(0.60)
    assert e.a8_action and not e.a8_limit
    assert e.hours_to_action_a8 == pytest.approx(5.555556, rel=1e-6)  # 8 (0.5/0.6)^2
    assert e.hours_to_limit_a8 == pytest.approx(29.38889, rel=1e-6)  # 8 (1.15/0.6)^2


def test_a8_scales_with_the_root_of_exposure_time_and_horizontal_factor():
    e = daily_exposure({"x": 0.50, "z": 0.60}, {"z": 1.0}, 600.0, 2.0)
    assert e.a8_m_s2 == pytest.approx(0.35)  # 1.4*0.5 = 0.7 worst, times sqrt(2/8)
    assert not e.a8_action
    assert e.hours_to_action_a8 == pytest.approx(4.081633, rel=1e-6)  # 8 (0.5/0.7)^2


def test_day_vdv_takes_the_worst_factored_axis_and_fourth_root_of_time():
    e = daily_exposure({"z": 0.1}, {"x": 3.0, "z": 5.0}, 600.0, 8.0)
    # 1.4*3.0 = 4.2 < 5.0; 5.0 (28800/600)^(1/4) = 5 * 48^0.25.
    assert e.vdv_m_s175 == pytest.approx(13.16074, rel=1e-6)
    assert e.vdv_action and not e.vdv_limit
    assert e.hours_to_action_vdv == pytest.approx(1.828666, rel=1e-6)  # 600 s (9.1/5)^4
    assert e.hours_to_limit_vdv == pytest.approx(51.86160, rel=1e-6)  # 600 s (21/5)^4


def test_seed_table_1_eight_hour_vdv():
    """Seed Table 1: VDV 7.905 over the 30 s test-track run gives 44.002 for 8 hours."""
    e = daily_exposure({"z": 1.0}, {"z": 7.905}, 30.0, 8.0)
    assert e.vdv_m_s175 == pytest.approx(44.002, rel=2e-4)
    assert e.vdv_limit


def test_thresholds_are_reached_at_equality():
    e = daily_exposure({"z": 0.5}, {"z": 21.0}, 28800.0, 8.0)
    assert e.a8_action and e.vdv_limit
    assert e.hours_to_action_a8 == pytest.approx(8.0)
    assert e.hours_to_limit_vdv == pytest.approx(8.0)


def test_zero_vibration_never_reaches_a_threshold():
    e = daily_exposure({"z": 0.0}, {"z": 0.0}, 60.0, 8.0)
    assert not (e.a8_action or e.vdv_action)
    assert math.isinf(e.hours_to_action_a8) and math.isinf(e.hours_to_limit_vdv)


@pytest.mark.parametrize("hours", [0.0, -1.0, math.nan, math.inf])
def test_bad_exposure_time_is_an_error(hours):
    with pytest.raises(InputError, match="exposure time"):
        daily_exposure({"z": 0.5}, {"z": 5.0}, 60.0, hours)
