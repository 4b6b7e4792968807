"""The loop's timing figures (`xt28_control.loop_timing`) against hand-computed ones, the
controller_manager's thresholds at their edges, and the rig's restamping."""

import numpy as np
import pytest

from xt28_common.errors import InputError
from xt28_control.loop_timing import (
    VERDICT_LIMITS,
    LoopTiming,
    load_timing,
    timing_figures,
    verdicts,
)

MS = 1_000_000


def _samples(periods_ms, executions_us, ages_us):
    starts = np.concatenate([[0], np.cumsum(np.round(np.array(periods_ms) * MS))]).astype(np.int64)
    executions = np.round(np.array(executions_us) * 1e3).astype(np.int64)
    return {"starts_ns": starts, "executions_ns": executions, "decisions_ns": executions // 4,
            "ages_ns": np.round(np.array(ages_us) * 1e3).astype(np.int64)}  # fmt: skip


def test_figures_of_a_loop_with_one_late_start():
    """Nine periods of 4 ms and one of 8 ms at 250 Hz; executions of 100 µs but two of 5 ms."""
    periods = [4.0] * 9 + [8.0]
    executions = [100.0] * 9 + [5000.0, 5000.0]
    ages = [-1e-3] + [1000.0] * 10  # the first update had no sample yet
    f = timing_figures(_samples(periods, executions, ages), 250.0)
    assert f["updates"] == 11
    assert f["period_mean_s"] == pytest.approx(44e-3 / 10)
    assert f["period_std_s"] == pytest.approx(np.sqrt(0.9 * 0.1) * 4e-3)  # two values, 9:1
    assert (f["period_max_s"], f["period_min_s"]) == pytest.approx((8e-3, 4e-3))
    rates = np.array([250.0] * 9 + [125.0])
    assert f["rate_mean_error_hz"] == pytest.approx(250.0 - rates.mean())
    assert f["rate_std_hz"] == pytest.approx(rates.std())
    assert f["execution_mean_s"] == pytest.approx((9 * 100e-6 + 2 * 5e-3) / 11)
    assert f["execution_max_s"] == pytest.approx(5e-3) and f["overruns"] == 2
    assert f["decision_mean_s"] == pytest.approx(f["execution_mean_s"] / 4, rel=1e-3)
    assert f["sensor_age_mean_s"] == pytest.approx(1e-3)  # the one without a sample left out
    assert f["execution_p99_s"] <= f["execution_p999_s"] <= f["execution_max_s"]


@pytest.mark.parametrize("mean_us, expected", [(999.0, "ok"), (1001.0, "warn"), (2001.0, "error")])
def test_verdicts_at_the_controller_manager_s_thresholds(mean_us, expected):
    figures = {"execution_mean_s": mean_us * 1e-6, "execution_std_s": 50e-6,
               "rate_mean_error_hz": 0.0, "rate_std_hz": 5.5}  # fmt: skip
    judged = verdicts(figures)
    assert judged["execution_mean_us"] == expected
    assert judged["execution_std_us"] == "ok" and judged["rate_std_hz"] == "warn"
    assert VERDICT_LIMITS["execution_std_us"].warn == 100.0  # ros2_control's default (µs)


def test_a_timing_file_reads_back_and_bad_ones_are_named(tmp_path):
    timing = LoopTiming()
    for stamp in (None, 5, 6):
        timing.started()
        timing.decided()
        timing.done(10, stamp)
    timing.save(tmp_path / "t.npz")
    back = load_timing(tmp_path / "t.npz")
    assert list(back["ages_ns"]) == [-1, 5, 4] and len(back["starts_ns"]) == 3
    assert np.all((back["decisions_ns"] >= 0) & (back["decisions_ns"] <= back["executions_ns"]))
    assert np.all(np.diff(back["starts_ns"]) >= 0) and np.all(back["executions_ns"] >= 0)
    (tmp_path / "bad.npz").write_text("not numpy")
    with pytest.raises(InputError, match=r"bad\.npz: not a loop timing file"):
        load_timing(tmp_path / "bad.npz")
    np.savez(tmp_path / "short.npz", starts_ns=[1, 2], executions_ns=[1], decisions_ns=[1],
             ages_ns=[1])  # fmt: skip
    with pytest.raises(InputError, match="differ in length"):
        load_timing(tmp_path / "short.npz")
    with pytest.raises(InputError, match="fewer than three updates"):
        timing_figures({k: v[:2] for k, v in back.items()}, 250.0)


def test_the_rig_restamps_a_serialised_sample():
    from xt28_common import cdr
    from xt28_common.cdr import restamped
    from xt28_sim.io.messages import read_imu

    data = cdr.imu(1, 2, "chassis_imu", (0, 0, 0, 1), (0.1, 0.2, 0.3), (0.0, 0.0, 9.81))
    again = read_imu(restamped(data, 1_766_500_000_123_456_789))
    assert (again.sec, again.nanosec) == (1_766_500_000, 123_456_789)
    assert again.angular_velocity == (0.1, 0.2, 0.3) and again.frame == "chassis_imu"
