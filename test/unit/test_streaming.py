"""Streaming accumulators fed in chunks of any size give the one-chunk (batch) results."""

import dataclasses

import numpy as np
import pytest

from xt28_metrics import WheelLoads, WholeBodyVibration, seat_axes


def chunked(x, rng):
    """Split rows of x into chunks: single samples first, then sizes from 2 to 7000."""
    edges = list(range(1, 600))
    while edges[-1] < len(x):
        edges.append(edges[-1] + int(rng.choice([2, 3, 17, 499, 500, 501, 1000, 7000])))
    return np.split(x, [e for e in edges if e < len(x)])


def assert_same(a, b, rel=1e-9):
    for field in dataclasses.fields(a):
        va, vb = getattr(a, field.name), getattr(b, field.name)
        if isinstance(va, float):
            assert va == pytest.approx(vb, rel=rel, abs=0.0), field.name
        else:
            assert va == vb, field.name


@pytest.mark.parametrize("fs_hz", [500.0, 1024.0])
def test_whole_body_streaming_equals_batch(fs_hz):
    rng = np.random.default_rng(7)
    x = rng.standard_normal((round(40 * fs_hz), 3)) * [0.3, 0.4, 1.2]
    x[round(20 * fs_hz) : round(20.3 * fs_hz), 2] += 15.0  # a shock, so the MTVVs are not flat
    axes = seat_axes(["ax", "ay", "az"])
    batch = WholeBodyVibration(axes, fs_hz)
    batch.update(x)
    stream = WholeBodyVibration(axes, fs_hz)
    for chunk in chunked(x, rng):
        stream.update(chunk)
    for a, b in zip(batch.result().metrics, stream.result().metrics, strict=True):
        assert_same(a, b)
    assert stream.result().a_v_m_s2 == pytest.approx(batch.result().a_v_m_s2, rel=1e-9)


@pytest.mark.parametrize("static", [None, [44e3] * 6])
def test_wheel_loads_streaming_equals_batch(static):
    rng = np.random.default_rng(8)
    loads = 44e3 + 9e3 * rng.standard_normal((30000, 6))
    loads = np.maximum(loads, 0.0)
    names = [f"w{j}" for j in range(6)]
    batch = WheelLoads(names, static)
    batch.update(loads)
    stream = WheelLoads(names, static)
    for chunk in chunked(loads, rng):
        stream.update(chunk)
    assert stream.result().nt_n == pytest.approx(batch.result().nt_n, rel=1e-9)
    for name in names:
        assert_same(batch.result().wheels[name], stream.result().wheels[name])


def test_seat_signals_of_a_tilted_seat_at_rest():
    """At rest an accelerometer reads gravity's reaction in its own axes: the translational
    signal is zero, the specific-force one keeps g sin(tilt) on the tilted axis (analytic)."""
    from scipy.spatial.transform import Rotation

    from xt28_common.gravity import G_M_S2
    from xt28_metrics.streaming import SEAT_SIGNALS

    roll, pitch = 0.1, -0.05
    seat = Rotation.from_euler("xy", [roll, pitch])  # seat axes in world, REP 103
    at_rest = seat.inv().apply([0.0, 0.0, G_M_S2])  # specific force: minus gravity, seat axes
    q = seat.as_quat()
    np.testing.assert_allclose(SEAT_SIGNALS["translational"](at_rest, q), 0.0, atol=1e-12)
    specific = SEAT_SIGNALS["specific_force"](at_rest, q)
    assert specific[0] == pytest.approx(-G_M_S2 * np.sin(pitch), rel=1e-12)
    assert specific[1] == pytest.approx(G_M_S2 * np.sin(roll) * np.cos(pitch), rel=1e-12)
    # moving level, the two are the same
    level = np.array([[0.4, -0.2, G_M_S2 + 1.0]])
    np.testing.assert_array_equal(
        SEAT_SIGNALS["translational"](level, [[0.0, 0.0, 0.0, 1.0]]),
        SEAT_SIGNALS["specific_force"](level),
    )


def test_the_translational_signal_needs_the_orientation():
    from xt28_metrics.errors import SignalError
    from xt28_metrics.streaming import StreamingMetrics

    live = StreamingMetrics([f"w{j}" for j in range(6)], 500.0, seat_signal="translational")
    with pytest.raises(SignalError, match="needs the seat IMU's orientation"):
        for _ in range(600):
            live.add_seat((0.0, 0.0, 9.81))
        live.report()
    with pytest.raises(SignalError, match="seat signal must be one of"):
        StreamingMetrics(["w"], 500.0, seat_signal="magic")


def test_a_window_weights_only_the_samples_from_its_start():
    """Samples stamped before the window count as received but not in the metrics: the report
    equals that of the samples from the window's start alone."""
    from xt28_metrics.streaming import StreamingMetrics

    rng = np.random.default_rng(3)
    fs, n, start = 500.0, 5000, 1234
    force = rng.standard_normal((n, 3)) + np.array([0.0, 0.0, 9.81])
    loads = 44e3 + 5e3 * rng.standard_normal((n // 2, 6))
    stamps = np.round(np.arange(n) / fs * 1e9).astype(np.int64)
    names = [f"w{j}" for j in range(6)]
    windowed = StreamingMetrics(names, None, [44e3] * 6, window_from_s=start / fs)
    alone = StreamingMetrics(names, fs, [44e3] * 6)
    for i in range(n):
        windowed.add_seat(force[i], int(stamps[i]))
        if i >= start:
            alone.add_seat(force[i])
    for j in range(n // 2):
        windowed.add_wheel_loads(loads[j], int(stamps[2 * j]))
        if 2 * j >= start:
            alone.add_wheel_loads(loads[j])
    a, b = windowed.report(), alone.report()
    assert windowed.seat_samples == n and windowed.wheel_samples == n // 2
    assert a["window_from_s"] == pytest.approx(start / fs) and b["window_from_s"] == 0.0
    assert a["duration_s"] == b["duration_s"] == pytest.approx((n - start) / fs)
    for key in ("a_v", "vdv_max_unfactored", "nt_n"):
        assert a[key] == b[key], key


def test_the_weighted_seat_samples_are_the_signal_weighted_at_once():
    """`take_weighted` gives, at their stamps, the samples from the window's start weighted as
    one batch by ISO 2631-1's weightings (x, y Wd, z Wk): taken piecemeal as they stream, and
    whether the rate is given or found from the stamps."""
    from xt28_common.gravity import G_M_S2
    from xt28_metrics import WeightingFilter
    from xt28_metrics.errors import SignalError
    from xt28_metrics.streaming import StreamingMetrics

    rng = np.random.default_rng(5)
    fs, n, start = 500.0, 3001, 250
    force = rng.standard_normal((n, 3)) + np.array([0.0, 0.0, G_M_S2])
    stamps = np.round(np.arange(1, n + 1) / fs * 1e9).astype(np.int64)
    expected = np.stack([WeightingFilter(w, fs).process(force[start:, j] - [0, 0, G_M_S2][j])
                         for j, w in enumerate(("Wd", "Wd", "Wk"))], 1)  # fmt: skip
    for rate in (fs, None):
        live = StreamingMetrics((), rate, window_from_s=float(stamps[start]) * 1e-9,
                                keep_weighted=True)  # fmt: skip
        taken_stamps, taken = [], []
        for i in range(n):
            live.add_seat(force[i], int(stamps[i]))
            if i % 97 == 0:
                t, w = live.take_weighted()
                assert len(t) % 200 == 0  # a chunk at a time
                taken_stamps.append(t), taken.append(w)
        t, w = live.take_weighted(flush=True)
        taken_stamps.append(t), taken.append(w)
        np.testing.assert_array_equal(np.concatenate(taken_stamps), stamps[start:])
        np.testing.assert_allclose(np.concatenate(taken), expected, rtol=1e-12, atol=1e-12)
        assert live.take_weighted(flush=True)[0].size == 0
    with pytest.raises(SignalError, match="only with keep_weighted"):
        StreamingMetrics((), fs).take_weighted()
