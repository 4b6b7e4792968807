"""`xt28 timing`'s rig: plays the machine's sensors to the controller node (in a process of its
own) in real time and watches what it commands.

Sensor samples (chassis/imu and arms/joint_states, serialised as the simulator publishes them)
go out at the control rate from a thread of their own, paced by absolute deadlines on the
monotonic clock and stamped by the wall clock, the node's clock (or ahead of it by a lead: a
sensor whose clock runs ahead). Each command that comes back is counted against the readings it
answers (`AnswerCount`) and its arrival kept, so that once the sensors stop (or their stamps go
wrong) the time to the first safe command can be read (`reaction_s`).
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rclpy
from lifecycle_msgs.msg import Transition
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray

from xt28_common import topics
from xt28_common.answer_count import AnswerCount
from xt28_common.cdr import restamped
from xt28_common.ros.contract import publisher, subscription
from xt28_sim.ros.graph_launcher import (
    Launcher,
    ProcessOptions,
    start_processes,
    stop_processes,
    unique_namespace,
)

SILENCE_S = 0.3
"""How long past the watchdog the rig waits for the safe command once the sensors stop."""
RECOVER_S = 1.0
"""Sensor data before the measured stretch (its first updates' one-off costs left out) and
before each watchdog case (so that the controller commands again first)."""
LEAD_WITHIN = 0.8
LEAD_BEYOND = 4.0
"""The stamps' leads of the two stamp cases, in stamp-lead tolerances: accepted, and refused."""
CONTROLLER = "xt28_controller"


@dataclass
class Stream:
    """What one play of sensor samples gave: the answers to its readings (the commands that
    came while it played, and up to a period after its last sample) and when the last sample of
    each of its segments went out (monotonic ns)."""

    answers: AnswerCount = field(default_factory=AnswerCount)
    started_ns: int = 0
    segment_ends_ns: list[int] = field(default_factory=list)
    sent_ns: list[int] = field(default_factory=list)
    """When each sample went out (monotonic): the source's own jitter."""
    safe_commands: int = 0
    until_ns: int | None = None
    """Commands after this answer nothing of it (set once its last sample is out)."""


class TimingRig(Node):
    """Plays `samples` ((imu, arms) CDR pairs, in turn and again) at `rate_hz` and logs the
    commands on `command_topic` (arrival, monotonic ns; whether safe): a command equal to `safe`
    (per cylinder) is the safe one."""

    def __init__(self, samples: Sequence[tuple[bytes, bytes]], command_topic: topics.Topic,
                 safe: Sequence[float], rate_hz: float, **kwargs) -> None:  # fmt: skip
        super().__init__("xt28_timing_rig", **kwargs)
        if not samples:
            raise ValueError("the rig needs sensor samples to play")
        self.samples, self.period_ns = list(samples), round(1e9 / rate_hz)
        self.safe = np.asarray(safe, dtype=float)
        self.imu_pub = publisher(self, topics.CHASSIS_IMU)
        self.arms_pub = publisher(self, topics.ARM_STATES)
        self.command_sub = subscription(self, command_topic, self._on_command)
        self._lock = threading.Lock()
        self.stream = Stream()
        self.commands: list[tuple[int, bool]] = []
        self._next = 0

    def connected(self) -> bool:
        """The controller subscribes to both sensor topics and publishes commands to the rig."""
        subscribed = min(self.imu_pub.get_subscription_count(),
                         self.arms_pub.get_subscription_count())  # fmt: skip
        return subscribed > 0 and self.count_publishers(self.command_sub.topic_name) > 0

    def play(self, segments: Sequence[tuple[float, float]]) -> threading.Thread:
        """Start a new play: for each (seconds, lead_s) segment in turn, samples stamped lead_s
        ahead of the wall clock, from a thread (the caller spins meanwhile); `stream` collects
        what it gives."""
        with self._lock:
            self.stream = Stream(started_ns=time.monotonic_ns())
        thread = threading.Thread(target=self._play, args=(list(segments),), daemon=True)
        thread.start()
        return thread

    def _play(self, segments: list[tuple[float, float]]) -> None:
        start, k = self.stream.started_ns, 0
        for seconds, lead_s in segments:
            lead_ns = round(lead_s * 1e9)
            for _ in range(max(1, round(seconds * 1e9 / self.period_ns))):
                delay = start + k * self.period_ns - time.monotonic_ns()
                k += 1
                if delay > 0:
                    time.sleep(delay * 1e-9)
                imu, arms = self.samples[self._next % len(self.samples)]
                self._next += 1
                stamp = time.time_ns() + lead_ns
                self.imu_pub.publish(restamped(imu, stamp))
                self.arms_pub.publish(restamped(arms, stamp))
                with self._lock:
                    self.stream.answers.readings_sent(stamp)
                    self.stream.sent_ns.append(time.monotonic_ns())
            self.stream.segment_ends_ns.append(time.monotonic_ns())
        self.stream.until_ns = self.stream.segment_ends_ns[-1] + self.period_ns

    def _on_command(self, message: Float64MultiArray) -> None:
        arrived = time.monotonic_ns()
        safe = len(message.data) == len(self.safe) and np.array_equal(message.data, self.safe)
        with self._lock:
            stream = self.stream
            if stream.until_ns is None or arrived <= stream.until_ns:
                stream.answers.answer()
                stream.safe_commands += bool(safe)
            self.commands.append((arrived, bool(safe)))

    def reaction_s(self, since_ns: int) -> float | None:
        """From `since_ns` (monotonic) to the first safe command after it, s (None: none)."""
        with self._lock:
            after = [t for t, safe in self.commands if safe and t > since_ns]
        return (min(after) - since_ns) * 1e-9 if after else None


def time_controller(samples: Sequence[tuple[bytes, bytes]], controller: dict,
                    command_topic: topics.Topic, safe: Sequence[float], duration_s: float,
                    watchdog_s: float, params_file: Path,
                    how: ProcessOptions) -> tuple[Stream, dict[str, float | None]]:  # fmt: skip
    """Start the controller node (its parameters `controller`, its process `how`; the rig on
    the other CPUs where it is pinned), bring it to active, play `duration_s` of samples after
    a warm-up, then stop them three ways: the steady stretch's stream and the watchdog's
    reaction to each (s; None where no safe command came). The watchdog's stamp-lead tolerance
    is taken equal to `watchdog_s`, as the node's defaults are. Saving its timing file is
    the node's, at deactivation."""
    rate_hz = float(controller["rate_hz"])
    context = rclpy.Context()
    rclpy.init(context=context, args=[])
    namespace = unique_namespace()
    rig = TimingRig(samples, command_topic, safe, rate_hz, context=context, namespace=namespace)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(rig)
    cpus = os.sched_getaffinity(0)
    if how.cpus:
        os.sched_setaffinity(0, cpus - how.cpus)
    processes = {}
    try:
        parameters = {CONTROLLER: controller}
        processes = start_processes(parameters, params_file, namespace, {CONTROLLER: how})
        launcher = Launcher(rig, executor, parameters, namespace, processes)
        launcher.transition(CONTROLLER, Transition.TRANSITION_CONFIGURE,
                            Transition.TRANSITION_ACTIVATE)  # fmt: skip
        launcher.spin_until(rig.connected, 30.0, "the controller to see the rig")

        def play(segments: list[tuple[float, float]], what: str) -> Stream:
            thread = rig.play(segments)
            seconds = sum(s for s, _ in segments)
            launcher.spin_until(lambda: not thread.is_alive(), seconds + 30.0, what)
            return rig.stream

        def silence() -> None:
            wait = watchdog_s + 1.0 / rate_hz + SILENCE_S
            end = time.monotonic() + wait
            launcher.spin_until(lambda: time.monotonic() > end, wait + 5.0, "the watchdog")

        play([(RECOVER_S, 0.0)], "the warm-up")  # the first updates' one-off costs
        steady = play([(duration_s, 0.0)], "the steady stretch")
        silence()
        reactions = {"true_stamps": rig.reaction_s(steady.segment_ends_ns[-1])}
        ahead = play([(RECOVER_S, LEAD_WITHIN * watchdog_s)], "stamps ahead")
        silence()
        reactions["stamps_ahead_within_tolerance"] = rig.reaction_s(ahead.segment_ends_ns[-1])
        refused = play([(RECOVER_S, 0.0), (0.5, LEAD_BEYOND * watchdog_s)], "refused stamps")
        silence()
        reactions["stamps_ahead_refused"] = rig.reaction_s(refused.segment_ends_ns[0])
        launcher.transition(CONTROLLER, Transition.TRANSITION_DEACTIVATE)
    finally:
        executor.shutdown()
        rig.destroy_node()
        stop_processes(processes)
        rclpy.try_shutdown(context=context)
        os.sched_setaffinity(0, cpus)
    return steady, reactions
