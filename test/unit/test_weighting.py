"""ISO 2631-1 weightings: analogue H against Table 3, digital realisation against analogue H."""

import numpy as np
import pytest

from xt28_metrics import WEIGHTINGS, WeightingError, WeightingFilter, digital_weighting
from xt28_metrics.weighting import realisation_error, weighting_spec

# ISO 2631-1 Table 3, |W| x 1000 at the nominal one-third-octave frequencies, as printed.
NOMINAL_HZ = [0.1, 0.125, 0.16, 0.2, 0.25, 0.315, 0.4, 0.5, 0.63, 0.8, 1, 1.25, 1.6, 2, 2.5, 3.15,
              4, 5, 6.3, 8, 10, 12.5, 16, 20, 25, 31.5, 40, 50, 63, 80, 100, 125, 160, 200, 250,
              315, 400]  # fmt: skip
TABLE3 = {
    "Wk": "31.2 48.6 79.0 121 182 263 352 418 459 477 482 484 494 531 631 804 967 1039 1054 1036 "
          "988 902 768 636 513 405 314 246 186 132 88.7 54.0 28.5 15.2 7.90 3.98 1.95",
    "Wd": "62.4 97.3 158 243 365 530 713 853 944 992 1011 1008 968 890 776 642 512 409 323 253 202 "
          "161 125 100 80.0 63.2 49.4 38.8 29.5 21.1 14.1 8.63 4.55 2.43 1.26 0.64 0.31",
}  # fmt: skip


def table_tolerance(printed: str) -> float:
    """0.3 % (the table is computed at nominal frequencies and rounded), at least its rounding."""
    half_unit = 0.5 * 10.0 ** -len(printed.partition(".")[2])
    return max(3e-3 * float(printed), half_unit)


@pytest.mark.parametrize("name", sorted(TABLE3))
def test_analogue_weighting_matches_table_3(name):
    printed = TABLE3[name].split()
    magnitude = np.abs(weighting_spec(name).analogue_response(NOMINAL_HZ)) * 1000.0
    for f, value, text in zip(NOMINAL_HZ, magnitude, printed, strict=True):
        assert abs(value - float(text)) <= table_tolerance(text), f"{name} at {f} Hz"


@pytest.mark.parametrize("fs_hz", [500.0, 512.0, 1000.0, 2000.0, 4096.0, 48000.0])
@pytest.mark.parametrize("name", sorted(WEIGHTINGS))
def test_digital_magnitude_tracks_analogue(name, fs_hz):
    f = np.geomspace(0.1, 80.0, 3000)
    error, _ = realisation_error(digital_weighting(name, fs_hz), f)
    assert np.max(np.abs(error)) <= 0.02
    core = (f >= 0.5) & (f <= 20.0)
    assert np.max(np.abs(error[core])) <= 0.005


def test_plain_bilinear_would_fail_the_tolerance():
    """The equaliser matters: without it, 500 Hz misses the 80 Hz tolerance."""
    w = digital_weighting("Wk", 500.0)
    stages_only = type(w)(w.name, w.fs_hz, w.sos[:-2], 0)
    error, _ = realisation_error(stages_only, np.array([80.0]))
    assert abs(error[0]) > 0.02


def test_filter_output_is_the_analogue_response_in_time():
    fs, f = 1000.0, 6.3
    t = np.arange(round(30 * fs)) / fs
    y = WeightingFilter("Wk", fs).process(np.sin(2 * np.pi * f * t))
    steady = y[round(10 * fs) :]
    expected = abs(weighting_spec("Wk").analogue_response(f))
    assert np.max(np.abs(steady)) == pytest.approx(expected, rel=3e-3)


def test_multichannel_filter_equals_single_channel():
    fs = 500.0
    x = np.random.default_rng(1).standard_normal((3, 2000))
    multi = WeightingFilter("Wd", fs, channels=3).process(x)
    for c in range(3):
        np.testing.assert_array_equal(multi[c], WeightingFilter("Wd", fs).process(x[c]))


@pytest.mark.parametrize("fs_hz", [499.0, 200.0, 0.0, -500.0, float("nan")])
def test_rate_too_low_is_a_clear_error(fs_hz):
    with pytest.raises(WeightingError, match="at least 500 Hz"):
        digital_weighting("Wk", fs_hz)


def test_unknown_weighting_is_a_clear_error():
    with pytest.raises(WeightingError, match=r"unknown weighting 'Wx' \(known: Wk"):
        digital_weighting("Wx", 1000.0)
