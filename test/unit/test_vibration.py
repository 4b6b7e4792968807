"""Per-axis ISO 2631-1 metrics against closed forms for sinusoids and bursts."""

import math

import numpy as np
import pytest

from xt28_metrics import AxisVibration, SignalError
from xt28_metrics.weighting import weighting_spec


def sine(f_hz, fs_hz, duration_s, amplitude=1.0):
    t = np.arange(round(duration_s * fs_hz)) / fs_hz
    return amplitude * np.sin(2 * np.pi * f_hz * t)


def evaluate(x, weighting, fs_hz):
    axis = AxisVibration(weighting, fs_hz)
    axis.update(x)
    return axis.result()


CASES = [("Wk", 1.0), ("Wk", 4.0), ("Wk", 8.0), ("Wk", 16.0), ("Wd", 1.0), ("Wd", 2.0), ("Wd", 5.0)]


@pytest.mark.parametrize("fs_hz", [500.0, 1000.0])
@pytest.mark.parametrize(("weighting", "f_hz"), CASES)
def test_sinusoid_a_w_and_vdv_closed_forms(weighting, f_hz, fs_hz):
    amplitude, duration = 1.7, 120.0
    m = evaluate(sine(f_hz, fs_hz, duration, amplitude), weighting, fs_hz)
    gain = abs(weighting_spec(weighting).analogue_response(f_hz))
    assert m.a_w_m_s2 == pytest.approx(amplitude * gain / math.sqrt(2), rel=3e-3)
    assert m.vdv_m_s175 == pytest.approx(amplitude * gain * (3 * duration / 8) ** 0.25, rel=3e-3)
    assert m.duration_s == duration


def test_sinusoid_near_80_hz_within_tolerance():
    fs = 500.0
    m = evaluate(sine(63.0, fs, 30.0), "Wk", fs)
    gain = abs(weighting_spec("Wk").analogue_response(63.0))
    assert m.a_w_m_s2 == pytest.approx(gain / math.sqrt(2), rel=0.02)


def test_sinusoid_running_rms_peak_and_crest_factor():
    fs, f, fade_s = 1000.0, 4.0, 5.0
    x = sine(f, fs, 60.0)
    n_fade = round(fade_s * fs)
    x[:n_fade] *= 0.5 - 0.5 * np.cos(np.pi * np.arange(n_fade) / n_fade)  # no onset transient
    m = evaluate(x, "Wk", fs)
    steady_peak = abs(weighting_spec("Wk").analogue_response(f))
    steady_rms = steady_peak / math.sqrt(2)
    # A 1 s window holds whole periods of the squared sine: the linear running r.m.s. is flat.
    assert m.mtvv_m_s2 == pytest.approx(steady_rms, rel=3e-3)
    # The exponential mean square of a sine ripples at 2f with the first-order gain |G(2f)|.
    alpha = math.exp(-1 / fs)
    g = abs((1 - alpha) / (1 - alpha * np.exp(-2j * np.pi * 2 * f / fs)))
    assert m.mtvv_exp_m_s2 == pytest.approx(steady_rms * math.sqrt(1 + g), rel=3e-3)
    assert m.peak_m_s2 == pytest.approx(steady_peak, rel=3e-3)
    # The raised-cosine fade holds 3/8 of its length's energy: crest = sqrt(2) / sqrt(energy share).
    energy_share = (60.0 - fade_s + 3 / 8 * fade_s) / 60.0
    assert m.crest_factor == pytest.approx(math.sqrt(2 / energy_share), rel=3e-3)


def test_mtvv_finds_a_one_second_burst():
    fs, f, amplitude = 1000.0, 8.0, 2.0
    x = np.zeros(round(20 * fs))
    x[round(10 * fs) : round(11 * fs)] = sine(f, fs, 1.0, amplitude)
    m = evaluate(x, "Wk", fs)
    burst_rms = amplitude * abs(weighting_spec("Wk").analogue_response(f)) / math.sqrt(2)
    assert m.mtvv_m_s2 == pytest.approx(burst_rms, rel=0.02)
    assert m.a_w_m_s2 == pytest.approx(burst_rms / math.sqrt(20), rel=0.02)
    assert m.mtvv_m_s2 / m.a_w_m_s2 > 4.0
    assert m.crest_factor > 5.0


def test_running_rms_waits_for_a_full_window():
    """A shock in the first second is seen by the first full window, not by partial ones."""
    fs = 500.0
    x = np.zeros(round(5 * fs))
    x[100:150] = 10.0
    m = evaluate(x, "Wk", fs)
    axis = AxisVibration("Wk", fs)
    aw = axis.update(x)
    first_window_rms = math.sqrt(np.mean(aw[:500] ** 2))
    assert m.mtvv_m_s2 >= first_window_rms * (1 - 1e-12)
    assert m.mtvv_m_s2 <= math.sqrt(np.sum(aw**2) / 500) * (1 + 1e-12)


def test_zero_signal_has_no_crest_factor():
    m = evaluate(np.zeros(1000), "Wd", 500.0)
    assert m.a_w_m_s2 == 0.0 and m.vdv_m_s175 == 0.0
    assert math.isnan(m.crest_factor)


def test_signal_shorter_than_window_is_an_error():
    axis = AxisVibration("Wk", 500.0)
    axis.update(np.ones(499))
    with pytest.raises(SignalError, match=r"shorter than the 1 s running r\.m\.s\. window"):
        axis.result()


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_samples_are_an_error(bad):
    x = np.ones(1000)
    x[10] = bad
    with pytest.raises(SignalError, match="NaN or infinite"):
        AxisVibration("Wk", 500.0).update(x)
