"""Terrain friendliness Nt (seed eq. 1) and wheel-load statistics against closed forms."""

import math

import numpy as np
import pytest

from xt28_common.errors import InputError
from xt28_metrics import SignalError, WheelLoads

FS_HZ = 1000.0


def loads_of(amplitudes_n, static_n=44e3, duration_s=10.0, f_hz=1.3):
    t = np.arange(round(duration_s * FS_HZ)) / FS_HZ
    phases = np.linspace(0.0, 2.0, len(amplitudes_n))
    pairs = zip(amplitudes_n, phases, strict=True)
    waves = [a * np.sin(2 * np.pi * f_hz * t + p) for a, p in pairs]
    return static_n + np.column_stack(waves)


@pytest.mark.parametrize("static", [None, [44e3] * 6])
def test_nt_is_the_sum_of_dynamic_rms(static):
    amplitudes = [1e3, 2e3, 3e3, 4e3, 5e3, 6e3]
    wheels = WheelLoads([f"w{j}" for j in range(6)], static)
    wheels.update(loads_of(amplitudes))  # 13 whole periods
    result = wheels.result()
    assert result.nt_n == pytest.approx(sum(amplitudes) / math.sqrt(2), rel=1e-6)
    for a, stats in zip(amplitudes, result.wheels.values(), strict=True):
        assert stats.dynamic_rms_n == pytest.approx(a / math.sqrt(2), rel=1e-6)
        assert stats.mean_n == pytest.approx(44e3, rel=1e-9)
        assert stats.max_n == pytest.approx(44e3 + a, rel=1e-6)
        assert stats.min_n == pytest.approx(44e3 - a, rel=1e-6)
        assert stats.unloaded_fraction == 0.0


def test_static_value_differs_from_mean():
    """Dynamic force about a given static value includes the offset of the mean."""
    wheels = WheelLoads(["w"], static_n=[40e3])
    wheels.update(loads_of([3e3])[:, :1])
    assert wheels.result().nt_n == pytest.approx(math.sqrt(4e3**2 + 3e3**2 / 2), rel=1e-6)


def test_unloaded_fraction_of_a_lifting_wheel():
    # N = 1000 + 2000 sin: the tyre cannot pull, so it is unloaded where sin <= -1/2, 1/3 of time.
    raw = loads_of([2000.0], static_n=1000.0)
    wheels = WheelLoads(["w"])
    wheels.update(np.maximum(raw, 0.0))
    stats = wheels.result().wheels["w"]
    assert stats.unloaded_fraction == pytest.approx(1 / 3, abs=2e-3)
    assert stats.min_n == 0.0


def test_bad_wheel_input_is_an_error():
    with pytest.raises(InputError, match="at least one"):
        WheelLoads([])
    with pytest.raises(InputError, match="2 static loads given for 6 wheels"):
        WheelLoads([f"w{j}" for j in range(6)], [1.0, 2.0])
    wheels = WheelLoads(["a", "b"])
    with pytest.raises(SignalError, match=r"shape \(n, 2\)"):
        wheels.update(np.ones((10, 3)))
    with pytest.raises(SignalError, match="NaN or infinite"):
        wheels.update(np.array([[1.0, np.nan]]))
    with pytest.raises(SignalError, match="no wheel-load samples"):
        wheels.result()
