"""The speed sweep's speeds, and its highest compliant speed and crossing, against hand cases."""

import pytest

from xt28_common.errors import InputError
from xt28_opt.study.speed_sweep import highest_speeds, parse_speeds


def test_speeds_run_from_a_to_b_in_steps():
    assert parse_speeds("0.5:2:0.5") == (0.5, 1.0, 1.5, 2.0)
    assert parse_speeds("0.3:1:0.3") == (0.3, 0.6, 0.9)  # B where the steps meet it
    for bad in ("1:0.5:0.1", "0:1:0.5", "1:2", "a:b:c", "0.5:12:1", "0.5:1:0"):
        with pytest.raises(InputError, match="--speed"):
            parse_speeds(bad)


def row(speed, a8, vdv=1.0, status="finished"):
    return {"system": "passive", "terrain": "track", "speed_m_s": speed, "status": status,
            "a8_m_s2": a8, "vdv_day_m_s175": vdv,
            "compliant": status == "finished" and a8 < 0.5 and vdv < 9.1}  # fmt: skip


def test_the_highest_compliant_speed_and_where_the_next_crosses_the_action_value():
    """A(8) 0.3, 0.4, 0.6 at 1, 2, 3 m/s: compliant up to 2 m/s, crossing 0.5 at 2.5 m/s."""
    found = highest_speeds([row(3.0, 0.6), row(1.0, 0.3), row(2.0, 0.4)])["track"]["passive"]
    assert found == {"highest_compliant_m_s": 2.0, "crossing_m_s": pytest.approx(2.5),
                     "exceeds": "a8"}  # fmt: skip


def test_the_vdv_the_first_exceedance_none_compliant_and_a_run_that_failed():
    vdv = highest_speeds([row(1.0, 0.3, 5.1), row(2.0, 0.4, 13.1)])["track"]["passive"]
    assert vdv["exceeds"] == "vdv" and vdv["crossing_m_s"] == pytest.approx(1.5)
    none = highest_speeds([row(1.0, 0.7), row(2.0, 0.9)])["track"]["passive"]
    assert none == {"highest_compliant_m_s": None, "crossing_m_s": None, "exceeds": "a8"}
    tipped = highest_speeds([row(1.0, 0.3), row(2.0, None, None, "tipped_over")])
    assert tipped["track"]["passive"] == {"highest_compliant_m_s": 1.0, "crossing_m_s": None,
                                          "exceeds": "tipped_over"}  # fmt: skip
    later = highest_speeds([row(1.0, 0.3), row(2.0, 0.6), row(3.0, 0.4)])  # not compliant again
    assert later["track"]["passive"]["highest_compliant_m_s"] == 1.0
