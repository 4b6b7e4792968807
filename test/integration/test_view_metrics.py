"""What a live view derives from a run as it serves it (`ViewMetrics`): fed a bag's messages in
their order, it gives the seat signal weighted as the metrics weight it, from the metrics
window's start, the run's own metrics (metrics.json) at its end, and a /diagnostics status of
the running values every second of stamps."""

import json

import numpy as np
import pytest

from xt28_cli.main import main
from xt28_common import cdr, topics
from xt28_common.gravity import G_M_S2
from xt28_metrics import WeightingFilter
from xt28_sim.io.bag_reader import open_bag, read_messages
from xt28_sim.io.messages import decode, read_imu
from xt28_sim.io.recorded_run import run_record
from xt28_sim.io.view_metrics import ViewMetrics


@pytest.fixture(scope="module")
def windowed_run(tmp_path_factory):
    """A run whose metrics start at 3.15 s (ISO 8608 class E after 6 m level and 1 m fade)."""
    out = tmp_path_factory.mktemp("view")
    terrain = ["--terrain", "iso8608", "--class", "E", "--level", "6", "--fade", "1"]
    assert main(["simulate", "--speed", "2", "--duration", "5", *terrain, "--out", str(out)]) == 0
    return out


def test_a_view_shows_the_run_s_weighted_seat_signal_and_its_metrics(windowed_run):
    metrics = json.loads((windowed_run / "metrics.json").read_text())
    window_ns = round(metrics["window_from_s"] * 1e9)
    assert window_ns > 3e9
    view = ViewMetrics.of_run(run_record(open_bag(windowed_run / "bag")))
    derived, seat = [], []
    for m in read_messages(windowed_run / "bag"):
        derived += view.add(m.topic, m.data)
        if m.topic == topics.SEAT_IMU.absolute:
            seat.append(read_imu(m.data))
    weighted = [(t, decode(d, topics.SEAT_WEIGHTED.type)) for n, d, t in derived
                if n == topics.SEAT_WEIGHTED.absolute]  # fmt: skip
    stamps = np.array([s.sec * 1_000_000_000 + s.nanosec for s in seat])
    shown = stamps >= window_ns
    before_end = len(weighted)
    assert before_end >= shown.sum() - 200  # all but a chunk: the rest comes at the end
    derived += view.end()
    weighted = [(t, decode(d, topics.SEAT_WEIGHTED.type)) for n, d, t in derived
                if n == topics.SEAT_WEIGHTED.absolute]  # fmt: skip
    assert len(weighted) > before_end
    assert [t for t, _ in weighted] == stamps[shown].tolist()
    assert {m.header.frame_id for _, m in weighted} == {topics.SEAT_IMU_FRAME}
    force = np.array([s.linear_acceleration for s in seat])[shown] - [0.0, 0.0, G_M_S2]
    independent = np.stack([WeightingFilter(w, 500.0).process(force[:, j])
                            for j, w in enumerate(("Wd", "Wd", "Wk"))], 1)  # fmt: skip
    got = np.array([(m.vector.x, m.vector.y, m.vector.z) for _, m in weighted])
    np.testing.assert_allclose(got, independent, rtol=1e-9, atol=1e-12)

    statuses = [(t, decode(d, topics.DIAGNOSTICS.type).status[0]) for n, d, t in derived
                if n == topics.DIAGNOSTICS.absolute]  # fmt: skip
    assert [t for t, _ in statuses] == [1e9, 2e9, 3e9, 4e9, stamps[-1]]  # each second, the end
    assert {s.name for _, s in statuses} == {"xt28 metrics"}
    waiting = [s.message for t, s in statuses if t < window_ns + 1e9]
    assert set(waiting) == {"waiting for 1 s of data"}  # the window's first second
    last = statuses[-1][1]
    assert last.message == "streaming"
    live = {v.key: float(v.value) for v in last.values}
    report = view.feed.report()
    for key in ("a_v", "vdv_max_unfactored", "a8", "nt_n"):  # the run's own metrics at its end
        assert report[key] == pytest.approx(metrics[key], rel=1e-9), key
        assert live[key] == pytest.approx(metrics[key], rel=1e-5), key  # as shown: 6 digits


def test_a_message_the_view_cannot_use_is_left_out_and_said():
    view = ViewMetrics()
    odd = cdr.wrench_stamped_layout("hub_9").one(1, 0, (0.0, 0.0, 4e4, 0.0, 0.0, 0.0))
    assert view.add(topics.WHEEL_LOADS.absolute, odd) == []
    assert view.add(topics.SEAT_IMU.absolute, b"\x00\x01\x00\x00") == []
    assert view.add("/elsewhere", b"") == []
    assert len(view.refused) == 2 and "wheel_<corner>_load" in view.refused[0]
    assert "cannot be decoded" in view.refused[1]
