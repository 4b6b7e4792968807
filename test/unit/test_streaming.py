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
