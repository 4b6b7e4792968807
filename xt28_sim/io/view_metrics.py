"""What a live view derives from the run it serves (`topics.VIEWED`): the seat's frequency-weighted
accelerations and, every second of stamps and at the run's end, the running a_v, VDV, A(8) and Nt
on /diagnostics. It
takes them from the messages the view serves (a bag's, a simulation's, a graph recorder's) as the
metrics node takes them from the graph, so each of the three views shows the same."""

from __future__ import annotations

from collections.abc import Mapping

from xt28_common import cdr, topics
from xt28_common.errors import InputError
from xt28_metrics.message_feed import MessageFeed
from xt28_metrics.report import live_values
from xt28_metrics.streaming import DEFAULT_SEAT_SIGNAL, StreamingMetrics
from xt28_sim.io.run_messages import Message, diagnostics_message

DIAGNOSTICS_PERIOD_NS = 1_000_000_000
"""How often, in the run's time, the view's running metrics go out."""
STATUS_NAME = "xt28 metrics"
"""The /diagnostics status the running metrics are in (the metrics node's name for it)."""


class ViewMetrics:
    """Fed the messages a view serves (`add`), answers with the messages it derives from them:
    the metrics of the run's seat signal from the window's start (as its metrics.json has them)."""

    INPUTS = frozenset(t.absolute for t in (topics.SEAT_IMU, topics.WHEEL_LOADS,
                                            topics.STATIC_WHEEL_LOADS))  # fmt: skip
    SERVED = tuple(topics.VIEWED)

    def __init__(self, seat_signal: str = DEFAULT_SEAT_SIGNAL, window_from_s: float = 0.0,
                 exposure_hours: float = 8.0) -> None:  # fmt: skip
        self.feed = MessageFeed(StreamingMetrics((), None, None, exposure_hours, seat_signal,
                                                 window_from_s, keep_weighted=True))  # fmt: skip
        self._weighted = cdr.vector3_stamped_layout(topics.SEAT_IMU_FRAME)
        self._next_ns = DIAGNOSTICS_PERIOD_NS
        self._last_ns = 0
        self.refused: list[str] = []
        """What could not be used (a message each), for whoever shows the view to say."""

    @classmethod
    def of_run(cls, run: Mapping) -> ViewMetrics:
        """For a run described as a bag's `run` record is (the metrics' defaults where it says
        nothing, a bag of another tool)."""
        signal = run.get("seat_signal", DEFAULT_SEAT_SIGNAL)
        return cls(signal, float(run.get("metrics_from_s", 0.0)))

    def add(self, topic: str, data: bytes) -> list[Message]:
        """One served message (CDR, by the name a bag records); what the view adds after it."""
        if topic not in self.INPUTS:
            return []
        try:
            return self._add(topic, data)
        except InputError as exc:
            self.refused.append(f"{topic}: {exc}")
            return []

    def _add(self, topic: str, data: bytes) -> list[Message]:
        if topic == topics.SEAT_IMU.absolute:
            return self._derived(self.feed.seat_message(data))
        self.feed.load_message(data, static=topic == topics.STATIC_WHEEL_LOADS.absolute)
        return []

    def end(self) -> list[Message]:
        """The run ended: the seat samples and the loads still held, and the final metrics."""
        self.feed.flush()
        return self._derived(self._last_ns, at_end=True)

    def _derived(self, stamp_ns: int, at_end: bool = False) -> list[Message]:
        self._last_ns = stamp_ns
        diagnose = at_end or stamp_ns >= self._next_ns
        if diagnose:
            self._next_ns = (stamp_ns // DIAGNOSTICS_PERIOD_NS + 1) * DIAGNOSTICS_PERIOD_NS
        report = self.feed.report() if diagnose else None  # flushes the weighted samples too
        stamps, weighted = self.feed.live.take_weighted(flush=at_end)
        out = [
            (topics.SEAT_WEIGHTED.absolute, self._weighted.one(*divmod(int(t), 1_000_000_000), w),
             int(t))
            for t, w in zip(stamps, weighted.tolist(), strict=True)
        ]  # fmt: skip
        if diagnose:
            values = live_values(report)
            status = "streaming" if values else "waiting for 1 s of data"
            diagnostics = diagnostics_message(stamp_ns, STATUS_NAME, status, values)
            out.append((topics.DIAGNOSTICS.absolute, diagnostics, stamp_ns))
        return out
