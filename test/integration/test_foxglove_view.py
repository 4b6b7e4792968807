"""`xt28 replay BAG --foxglove PORT` as Foxglove sees it: a WebSocket client (subprotocol
`foxglove.websocket.v1`, as Foxglove's app offers it, and the SDK's `foxglove.sdk.v1`) gets the
server's info and channels, subscribes to /tf and /robot_description and decodes what comes."""

import asyncio
import json
import socket
import struct
import subprocess
import sys
import time

import pytest
import websockets
from rosbags.typesys import Stores, get_typestore

from xt28_cli.main import main

STORE = get_typestore(Stores.ROS2_JAZZY)
SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


async def _watch(url: str, topics: set[str], wanted: int) -> tuple[dict, dict[str, list]]:
    """Connect (retrying while the server comes up), subscribe to `topics`, and collect the
    messages' payloads until `wanted` of /tf and one of each other topic have come."""
    for _ in range(200):
        try:
            connection = await websockets.connect(url, subprotocols=SUBPROTOCOLS)
            break
        except OSError:
            await asyncio.sleep(0.1)
    else:
        raise AssertionError(f"no server on {url}")
    async with connection:
        info = json.loads(await connection.recv())
        channels = {}
        while set(channels) < topics:
            message = json.loads(await connection.recv())
            if message["op"] == "advertise":
                channels |= {c["topic"]: c for c in message["channels"]}
        ids = {}
        for k, topic in enumerate(sorted(topics)):
            ids[k + 1] = topic
        await connection.send(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": k, "channelId": channels[t]["id"]} for k, t in ids.items()]}))  # fmt: skip
        got: dict[str, list] = {t: [] for t in topics}
        while len(got["/tf"]) < wanted or not all(got.values()):
            frame = await asyncio.wait_for(connection.recv(), timeout=30)
            if isinstance(frame, bytes) and frame[0] == 0x01:  # message data
                subscription, log_time = struct.unpack_from("<IQ", frame, 1)
                got[ids[subscription]].append((log_time, frame[13:]))
        return info | {"channels": channels}, got


def _watched(arguments: list[str], topics: set[str], wanted: int) -> tuple[dict, dict, str, float]:
    """Run `xt28 ARGUMENTS --foxglove PORT`, watch it to its end: the server's info, what came
    per topic, its stderr and how long it was watched (s)."""
    port = _free_port()
    command = [sys.executable, "-m", "xt28_cli.main", *arguments, "--foxglove", str(port)]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    try:
        started = time.monotonic()
        info, got = asyncio.run(_watch(f"ws://127.0.0.1:{port}", topics, wanted))
        assert process.wait(timeout=120) == 0
        watched = time.monotonic() - started
    finally:
        process.kill()
    err = process.stderr.read()
    assert f"Foxglove server on ws://127.0.0.1:{port}" in err, err
    return info, got, err, watched


@pytest.mark.slow
def test_a_foxglove_client_receives_tf_from_a_replay(tmp_path):
    assert main(["simulate", "--speed", "1", "--duration", "2", "--out", str(tmp_path)]) == 0
    replay = ["replay", str(tmp_path / "bag"), "--rate", "2"]
    shown = {"/tf", "/robot_description", "/metrics/seat_weighted_acceleration", "/diagnostics"}
    info, got, err, _ = _watched(replay, shown, 50)
    assert "served" in err, err
    tf = info["channels"]["/tf"]
    assert (tf["encoding"], tf["schemaName"], tf["schemaEncoding"]) == (
        "cdr", "tf2_msgs/msg/TFMessage", "ros2msg")  # fmt: skip
    first = STORE.deserialize_cdr(got["/tf"][0][1], "tf2_msgs/msg/TFMessage").transforms[0]
    assert (first.header.frame_id, first.child_frame_id) == ("world", "base_link")
    stamps = [t for t, _ in got["/tf"]]
    assert stamps == sorted(stamps) and stamps[1] - stamps[0] == 4_000_000  # the control rate
    (urdf,) = {
        STORE.deserialize_cdr(d, "std_msgs/msg/String").data for _, d in got["/robot_description"]
    }
    assert urdf.startswith("<?xml") and "wheel_rr" in urdf
    weighted = [STORE.deserialize_cdr(d, "geometry_msgs/msg/Vector3Stamped")
                for _, d in got["/metrics/seat_weighted_acceleration"]]  # fmt: skip
    assert weighted[0].header.frame_id == "seat_imu" and any(m.vector.z != 0 for m in weighted)
    (status,) = STORE.deserialize_cdr(got["/diagnostics"][0][1],
                                      "diagnostic_msgs/msg/DiagnosticArray").status  # fmt: skip
    assert status.name == "xt28 metrics"


@pytest.mark.slow
def test_a_simulation_with_foxglove_streams_as_it_runs_paced_to_the_wall_clock(tmp_path):
    simulate = ["simulate", "--speed", "1", "--duration", "2", "--suspension", "active",
                "--controller", "l_egh", "--rate", "2", "--out", str(tmp_path)]  # fmt: skip
    topics = {"/tf", "/truth/wheel_loads", "/cylinders/force_commands", "/diagnostics",
              "/metrics/seat_weighted_acceleration"}  # fmt: skip
    _, got, _, watched = _watched(simulate, topics, 400)
    assert watched >= 0.9  # 2 s of simulated time at twice the wall clock: about 1 s
    loads = [STORE.deserialize_cdr(d, "geometry_msgs/msg/WrenchStamped") for _, d in
             got["/truth/wheel_loads"]]  # fmt: skip
    assert {m.header.frame_id for m in loads} >= {"wheel_fl_load", "wheel_rr_load"}
    assert got["/cylinders/force_commands"], "the commands are shown too"
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["status"] == "finished"
    (status,) = STORE.deserialize_cdr(got["/diagnostics"][-1][1],
                                      "diagnostic_msgs/msg/DiagnosticArray").status  # fmt: skip
    live = {v.key: float(v.value) for v in status.values}  # the running metrics, at 1 s
    assert status.name == "xt28 metrics" and live["a_v"] > 0.0 and live["nt_n"] > 0.0


@pytest.mark.live
def test_the_graph_s_recorder_serves_foxglove_what_it_records(tmp_path):
    run = ["run", "--speed", "1", "--duration", "3", "--out", str(tmp_path)]
    shown = {"/tf", "/robot_description", "/metrics/seat_weighted_acceleration"}
    _, got, _, _ = _watched(run, shown, 20)
    first = STORE.deserialize_cdr(got["/tf"][0][1], "tf2_msgs/msg/TFMessage").transforms[0]
    assert first.child_frame_id == "base_link"  # /tf made by the recorder, served live
    assert got["/robot_description"], "a client that came late gets the latched URDF"
    weighted = STORE.deserialize_cdr(got["/metrics/seat_weighted_acceleration"][0][1],
                                     "geometry_msgs/msg/Vector3Stamped")  # fmt: skip
    assert weighted.header.frame_id == "seat_imu"


def test_the_layout_shows_topics_of_the_contract():
    """foxglove/xt28.json: every panel's topic is one the contract has (a bag's, a live view's)."""
    import re
    from pathlib import Path

    from xt28_common.topics import CONTRACT

    layout = json.loads((Path(__file__).parents[2] / "foxglove" / "xt28.json").read_text())
    names = {t.absolute for t in CONTRACT}
    shown = set()
    for config in layout["configById"].values():
        shown |= {
            re.match(r"(/[\w/]+?)(?:[{.]|$)", p["value"]).group(1) for p in config.get("paths", [])
        }
        shown |= set(config.get("topics", {})) | {config.get("topicToRender")} - {None}
    assert shown <= names, shown - names
    assert {"/robot_description", "/truth/wheel_loads", "/seat/imu", "/diagnostics",
            "/metrics/seat_weighted_acceleration"} <= shown  # fmt: skip
    panels = json.dumps(layout["layout"])
    assert all(panel in panels for panel in layout["configById"])
