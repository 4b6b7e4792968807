"""A live view in Foxglove: a WebSocket server (the Foxglove SDK, no ROS install) that serves a
run's messages as its bag holds them (ROS 2 CDR, with their ros2msg schemas), /tf included, so
that Foxglove's 3-D panel, plots and layout (foxglove/xt28.json) show a bag and a live run alike.

A latched topic's last message (the URDF, /tf_static, the terrain, the static loads) goes out
again whenever a client subscribes to it: a client that comes late still gets the robot. Each
view adds what it derives from the run as it serves it (`ViewMetrics`: the seat's weighted
accelerations, the running metrics on /diagnostics).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import foxglove
from foxglove.websocket import ChannelView, Client

from xt28_common.errors import BagError
from xt28_common.topics import Qos, Topic, absolute
from xt28_sim.io.bag_reader import open_bag, paced
from xt28_sim.io.messages import TYPESTORE, message_definition
from xt28_sim.io.recorded_run import run_record
from xt28_sim.io.run_messages import messages_of
from xt28_sim.io.run_recorder import RunStream
from xt28_sim.io.view_metrics import ViewMetrics
from xt28_sim.model.signals import Block


class _Subscriptions(foxglove.ServerListener):
    def __init__(self, view: FoxgloveView) -> None:
        self.view = view

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        self.view.subscribed(channel.topic)


class FoxgloveView:
    """A Foxglove WebSocket server on `port` (0: any free one) with a channel per topic (bag
    name -> ROS type) and for what `metrics` derives; `latched` names the topics whose last
    message a late client gets."""

    def __init__(self, port: int, topics: dict[str, str], latched: set[str],
                 metrics: ViewMetrics) -> None:  # fmt: skip
        self.context = foxglove.Context()
        self.metrics = metrics
        topics = topics | {t.absolute: t.type for t in metrics.SERVED}
        self.latched = set(latched)
        self._last: dict[str, tuple[bytes, int]] = {}
        self._lock = threading.Lock()
        self.watched = threading.Event()
        """Set once a client subscribes to something."""
        self.channels = {
            name: foxglove.Channel(name, message_encoding="cdr", context=self.context,
                                   schema=foxglove.Schema(name=kind, encoding="ros2msg",
                                                          data=message_definition(kind).encode()))
            for name, kind in topics.items()
        }  # fmt: skip
        self.server = foxglove.start_server(name="xt28", host="127.0.0.1", port=port,
                                            context=self.context,
                                            server_listener=_Subscriptions(self))  # fmt: skip

    @classmethod
    def serving(cls, port: int, served: Iterable[tuple[str, str, Qos]],
                metrics: ViewMetrics) -> FoxgloveView:  # fmt: skip
        """A view of topics given as (name, type, QoS): the transient-local ones latched."""
        served = list(served)
        latched = {name for name, _, qos in served if qos.durability == "transient_local"}
        return cls(port, {name: kind for name, kind, _ in served}, latched, metrics)

    @property
    def port(self) -> int:
        return self.server.port

    @property
    def url(self) -> str:
        return f"ws://127.0.0.1:{self.port}"

    def log(self, topic: str, data: bytes, log_time_ns: int) -> None:
        """One message (its CDR bytes) of a topic the view serves, at its log time; then what
        the view derives from it."""
        if topic in self.latched:
            with self._lock:
                self._last[topic] = (data, log_time_ns)
        self.channels[topic].log(data, log_time=log_time_ns)
        self._log_derived(self.metrics.add(topic, data))

    def end_run(self) -> None:
        """The run it serves ended: what the view still derives from it (the final metrics)."""
        self._log_derived(self.metrics.end())

    def _log_derived(self, messages) -> None:
        for topic, data, log_time in messages:
            self.channels[topic].log(data, log_time=log_time)

    def subscribed(self, topic: str) -> None:
        """A client subscribed: it gets the latched topic's last message (everyone again)."""
        self.watched.set()
        with self._lock:
            last = self._last.get(topic)
        if last is not None:
            self.channels[topic].log(last[0], log_time=last[1])

    def close(self) -> None:
        self.server.stop()
        for channel in self.channels.values():
            channel.close()


def serve_bag(bag: str | Path, port: int, rate: float, ready: Callable[[str], None],
              warn: Callable[[str], None]) -> int:  # fmt: skip
    """Replay a bag to Foxglove at `rate` times its pace, once a client watches (`ready` gets
    the server's URL first); how many messages went out. Topics of types neither installed nor
    known to rosbags are left out, said through `warn`."""
    opened = open_bag(bag)
    for note in opened.notes:
        warn(f"{opened.path}: {note}")
    known = {n: t for n, t in opened.topics.items() if t.type in TYPESTORE.types}
    if len(known) < len(opened.topics):
        left = sorted(f"{n} ({t.type})" for n, t in opened.topics.items() if n not in known)
        warn(f"{opened.path}: not served, types unknown: {', '.join(left)}")
    served = ((n, t.type, t.qos) for n, t in known.items())
    view = FoxgloveView.serving(port, served, ViewMetrics.of_run(run_record(opened)))
    count = 0
    try:
        ready(view.url)
        view.watched.wait()
        for message in paced(opened.messages(set(known)), rate):
            view.log(message.topic, message.data, message.log_time_ns)
            count += 1
        view.end_run()
    finally:
        view.close()
    for refused in view.metrics.refused[:3]:
        warn(f"{opened.path}: left out of the running metrics: {refused}")
    if opened.damage:
        raise BagError(f"{opened.file}: {opened.damage}; {count} messages were served")
    return count


def contract_topics(served: Iterable[Topic]) -> Iterator[tuple[str, str, Qos]]:
    """Contract topics as a view serves them: (the name a bag records, type, QoS)."""
    return ((t.absolute, t.type, t.qos) for t in served)


class RunFoxgloveView:
    """A run shown live in Foxglove as it runs (`Simulator.run`'s observer, beside the bag):
    once a client watches, each block's messages (`RunStream`) go out as they come due at
    `rate` times the wall clock, the run waiting for them (the view runs a block, 1 s, behind
    the physics)."""

    def __init__(self, port: int, rate: float, ready: Callable[[str], None]) -> None:
        self.port, self.rate, self.ready = port, rate, ready
        self.view: FoxgloveView | None = None

    def start(self, session, commanded: bool) -> None:
        self.stream = RunStream(session, commanded)
        config = session.config
        metrics = ViewMetrics(config.seat_signal, config.metrics_from_s(), config.exposure_hours)
        self.view = FoxgloveView.serving(self.port, contract_topics(self.stream.topics), metrics)
        self.ready(self.view.url)
        self.view.watched.wait()
        for topic, data, log_time in self.stream.start():
            self.view.log(absolute(topic), data, log_time)
        self._started = time.monotonic()

    def on_block(self, block: Block) -> None:
        for topic, data, log_time in messages_of(self.stream.batches(block)):
            delay = self._started + log_time * 1e-9 / self.rate - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            self.view.log(absolute(topic), data, log_time)

    def close(self, status: str) -> None:
        if self.view is not None:
            self.view.end_run()
            self.view.close()
