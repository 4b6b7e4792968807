"""Benchmark: what one standard message costs through rclpy here, the floor under the node graph.

The graph's lockstep publishes about 3 750 messages per simulated second (4 000 with a controller
node), each taken by one or two subscribers; whatever a message costs bounds the graph's real-time
factor from above. This measures that cost with no simulation and no work in the callbacks, for
each option issue 26 names:
- `burst`: one process, a producer (a zero-period timer, as the simulator's lockstep) publishing
  one serialised WrenchStamped per executor turn to 1 or 2 raw subscribers: µs per message, by
  executor (single-threaded, multi-threaded, EventsExecutor), by QoS (reliable or best effort)
  and by how the executor is spun (`spin_once` from Python each event, or `spin` in C++);
- `callback`: the same producer publishing nothing: an executor turn's own cost;
- `round_trip`: ping-pong between two nodes (the control period's readings out, command back),
  in one process and across two, by Fast DDS's builtin transport (FASTDDS_BUILTIN_TRANSPORTS:
  its default, shared memory only, UDP only).
The figures are the best of three runs, each case in a fresh interpreter.
The bound it gives is 1 / (messages per simulated second x µs per message).
Run: `python bench/messages.py [--record]` (the ROS domain is private to the benchmark).
"""

from __future__ import annotations

import argparse
import contextlib
import itertools
import os
import subprocess
import sys
import time

os.environ.setdefault("ROS_DOMAIN_ID", str(100 + os.getpid() % 100))
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")

from measured import add_record_option, record

MESSAGES = {"events": 20_000, "single": 2_000, "multi": 200}
"""Per executor: the slow ones take fewer (the figure is per message)."""
ROUND_TRIPS = 5_000
REPEATS = 3
TRANSPORTS = ("DEFAULT", "SHM", "UDPv4")
GRAPH_MESSAGES_PER_S = {"passive": 3_500, "with the controller node": 3_750}
"""What the graph's nodes exchange over DDS per simulated second (docs/performance.md: 3 750 and
4 000 published; /tf, 250 of them, is computed by the recorder without tf2_msgs)."""


def _rclpy():
    """rclpy, the executors by name, and a QoS profile maker (depth, reliability by name)."""
    import rclpy
    from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy

    from xt28_common.ros.executors import make_executor

    executors = {"single": SingleThreadedExecutor, "events": lambda: make_executor("events"),
                 "multi": lambda: MultiThreadedExecutor(num_threads=2)}  # fmt: skip
    reliability = {"reliable": ReliabilityPolicy.RELIABLE,
                   "best_effort": ReliabilityPolicy.BEST_EFFORT}  # fmt: skip

    def profile(depth: int, kind: str = "reliable"):
        return QoSProfile(depth=depth, reliability=reliability[kind])

    return rclpy, executors, profile


def _wrench_bytes() -> bytes:
    from geometry_msgs.msg import WrenchStamped
    from rclpy.serialization import serialize_message

    message = WrenchStamped()
    message.header.frame_id = "wheel_front_left"
    return serialize_message(message)


def burst(executor_kind: str, qos: str, subscribers: int, spin: str, publish: bool) -> float:
    """µs per message (or per producer turn when not `publish`)."""
    rclpy, executors, make_profile = _rclpy()
    from geometry_msgs.msg import WrenchStamped

    count = MESSAGES[executor_kind]

    rclpy.init()
    try:
        executor = executors[executor_kind]()
        profile = make_profile(1000, qos)  # the recorder: 2000
        producer = rclpy.create_node("bench_producer")
        publisher = producer.create_publisher(WrenchStamped, "bench", profile)
        received = [0] * subscribers
        nodes = [producer]
        for i in range(subscribers):
            node = rclpy.create_node(f"bench_subscriber_{i}")
            node.create_subscription(WrenchStamped, "bench",
                                     lambda _m, i=i: received.__setitem__(i, received[i] + 1),
                                     profile, raw=True)  # fmt: skip
            nodes.append(node)
        for node in nodes:
            executor.add_node(node)
        while publisher.get_subscription_count() < subscribers:
            executor.spin_once(timeout_sec=0.05)
        data = _wrench_bytes()
        sent = [0]

        def produce() -> None:
            if publish:
                publisher.publish(data)
            sent[0] += 1
            if sent[0] >= count:
                wake.cancel()

        wake = producer.create_timer(0.0, produce)  # each turn, as the simulator's lockstep
        wake.cancel()
        start = time.perf_counter()
        wake.reset()
        done = (lambda: min(received) >= count) if publish else (lambda: sent[0] >= count)
        if spin == "spin_once":
            while not done():
                executor.spin_once(timeout_sec=1.0)
        else:
            future = rclpy.task.Future()
            producer.create_timer(0.001, lambda: done() and future.set_result(True))
            executor.spin_until_future_complete(future, timeout_sec=60.0)
        elapsed = time.perf_counter() - start
        lost = count - min(received) if publish else 0
        if lost:
            raise RuntimeError(f"{lost} messages lost ({executor_kind}, {qos})")
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        return elapsed / count * 1e6
    finally:
        rclpy.shutdown()


def echo() -> None:
    """The far end of a round trip (a child process): answers every ping until stopped.
    Spun in slices: the EventsExecutor's `spin()` takes a whole core while it waits and does
    not end at a shutdown (measured here, rclpy 7.1.6)."""
    rclpy, _, make_profile = _rclpy()
    from std_msgs.msg import Int64

    from xt28_common.ros.executors import make_executor

    rclpy.init()
    node = rclpy.create_node("bench_echo")
    pong = node.create_publisher(Int64, "pong", make_profile(10))
    node.create_subscription(Int64, "ping", pong.publish, make_profile(10))
    executor = make_executor("events")
    executor.add_node(node)
    never = rclpy.task.Future()
    with contextlib.suppress(rclpy.executors.ExternalShutdownException):  # terminated
        while rclpy.ok():
            executor.spin_until_future_complete(never, timeout_sec=0.1)


def round_trip(processes: int, transport: str) -> float:
    """µs per round trip (ping out, pong back, each a callback), spun as the graph's launcher
    spins (slices of the executor's own loop)."""
    environment = dict(os.environ, FASTDDS_BUILTIN_TRANSPORTS=transport)
    if transport == "DEFAULT":
        environment.pop("FASTDDS_BUILTIN_TRANSPORTS")
    if processes == 1:
        return _ping(echo_in_process=True)
    os.environ.update(environment)  # this end's transport too (a child of its own: `in_child`)
    child = subprocess.Popen([sys.executable, __file__, "--child"], env=environment)
    try:
        return _ping(echo_in_process=False)
    finally:
        child.terminate()
        child.wait(timeout=10)


def _ping(echo_in_process: bool) -> float:
    rclpy, _, make_profile = _rclpy()
    from std_msgs.msg import Int64

    from xt28_common.ros.executors import make_executor

    rclpy.init()
    try:
        executor = make_executor("events")
        node = rclpy.create_node("bench_ping")
        ping = node.create_publisher(Int64, "ping", make_profile(10))
        answered = [-1]
        finished = rclpy.task.Future()

        def on_pong(message: Int64) -> None:
            answered[0] = message.data
            if 0 < message.data < ROUND_TRIPS:
                ping.publish(Int64(data=message.data + 1))
            elif message.data == ROUND_TRIPS:
                finished.set_result(True)

        node.create_subscription(Int64, "pong", on_pong, make_profile(10))
        executor.add_node(node)
        if echo_in_process:
            far = rclpy.create_node("bench_echo")
            pong = far.create_publisher(Int64, "pong", make_profile(10))
            far.create_subscription(Int64, "ping", pong.publish, make_profile(10))
            executor.add_node(far)
        end = time.monotonic() + 30.0
        while answered[0] < 0:  # both ways matched: a ping 0 answered
            if time.monotonic() > end:
                raise RuntimeError("the echo never answered")
            ping.publish(Int64(data=0))
            executor.spin_until_future_complete(finished, timeout_sec=0.1)
        start = time.perf_counter()
        ping.publish(Int64(data=1))
        while not finished.done():
            executor.spin_until_future_complete(finished, timeout_sec=0.01)
        elapsed = time.perf_counter() - start
        executor.shutdown()
        return elapsed / ROUND_TRIPS * 1e6
    finally:
        rclpy.shutdown()


def in_child(function, *args) -> float:
    """The best of `REPEATS` runs of `function(*args)`, each in a fresh interpreter (rclpy's
    state and DDS's apart per case; the best, as the machine is noisy)."""
    code = (f"import sys; sys.path[:0] = [{os.path.dirname(__file__)!r}]; import messages; "
            f"print(messages.{function}(*{args!r}))")  # fmt: skip
    runs = []
    for _ in range(REPEATS):
        output = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                                text=True, timeout=300).stdout  # fmt: skip
        runs.append(float(output.strip().splitlines()[-1]))
    return min(runs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_record_option(parser)
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        echo()
        return
    results: dict = {"messages": MESSAGES, "round_trips": ROUND_TRIPS, "repeats": REPEATS,
                     "burst_us": {},
                     "callback_us": {}, "round_trip_us": {}}  # fmt: skip
    for executor in ("single", "multi", "events"):
        results["callback_us"][executor] = in_child("burst", executor, "reliable", 1,
                                                    "spin_once", False)  # fmt: skip
        print(f"{executor}: an executor turn {results['callback_us'][executor]:.1f} µs")
        # the multi-threaded executor only as the graph would spin it: its `spin` loses
        # messages to the turn's timer in the other thread, and it is the slowest by far
        spins = ("spin_once",) if executor == "multi" else ("spin_once", "spin")
        for qos, subscribers, spin in itertools.product(("reliable", "best_effort"), (1, 2), spins):
            key = f"{executor}, {qos}, {subscribers} subscriber(s), {spin}"
            us = in_child("burst", executor, qos, subscribers, spin, True)
            results["burst_us"][key] = us
            print(f"{key}: {us:.1f} µs a message")
    for processes, transport in [(1, "DEFAULT"), *((2, t) for t in TRANSPORTS)]:
        key = f"{processes} process(es), {transport}"
        results["round_trip_us"][key] = us = in_child("round_trip", processes, transport)
        print(f"{key}: {us:.1f} µs a round trip")
    best = min(results["burst_us"].values())
    results["rtf_bound"] = {case: 1e6 / (count * best)
                            for case, count in GRAPH_MESSAGES_PER_S.items()}  # fmt: skip
    print(f"best {best:.1f} µs a message: the graph's RTF at most "
          + ", ".join(f"{v:.1f} {k}" for k, v in results["rtf_bound"].items()))  # fmt: skip
    if args.record:
        record("messages", results)


if __name__ == "__main__":
    main()
