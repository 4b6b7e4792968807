"""The CAN bus core (xt28_common.can): the database loads with cantools and fits the machine,
frames round-trip to the bus's quantisation, the checksum is CRC-8/SAE-J1850, and the monitor
counts each fault a bus can have."""

import math

import numpy as np
import pytest

from xt28_common.can.bus_monitor import BusMonitor
from xt28_common.can.codec import DATABASE, Codec, FrameError, crc8_sae_j1850, database
from xt28_common.can.machine_frames import (
    FrameSet,
    MachineFrames,
    SensorStep,
    quaternion_from_rpy,
    rpy_from_quaternion,
)
from xt28_common.errors import InputError

CORNERS = ("fl", "fr", "ml", "mr", "rl", "rr")


def test_the_database_loads_and_marks_every_message_assumed():
    import cantools

    db = cantools.database.load_file(str(DATABASE))
    assert len(db.messages) == 18
    for message in db.messages:
        assert message.comment.startswith("Assumed"), message.name
        assert message.cycle_time == 4 and message.length <= 8  # 250 Hz, classic CAN
        assert {"counter", "crc"} <= {s.name for s in message.signals}
    assert database() is database()  # read once


def test_the_checksum_is_crc8_sae_j1850():
    assert crc8_sae_j1850(b"123456789") == 0x4B  # the catalogued check value
    assert crc8_sae_j1850(b"") == 0x00


def test_frames_round_trip_to_the_bus_s_resolution():
    """Sensor and command values come back within half a step of their scaling."""
    frames = MachineFrames(CORNERS)
    rng = np.random.default_rng(2)
    q = quaternion_from_rpy(0.05, -0.03, 1.2)
    step = SensorStep(
        rng.uniform(-0.4, 0.4, 6),
        rng.uniform(-2, 2, 6),
        np.array([0.3, -0.2, 9.9]),
        np.array([0.1, -0.05, 0.02]),
        np.array(q),
    )
    sensors = FrameSet(frames.sensor_messages)
    done = None
    for frame_id, data in frames.sensor_frames(step):
        assert len(data) <= 8
        done = sensors.add(frames.codec.decode(frame_id, data)) or done
    back = frames.sensor_step(done)
    np.testing.assert_allclose(back.arm_angle_rad, step.arm_angle_rad, atol=0.5e-4 + 1e-12)
    np.testing.assert_allclose(back.arm_rate_rad_s, step.arm_rate_rad_s, atol=0.5e-3 + 1e-12)
    np.testing.assert_allclose(back.specific_force_m_s2, step.specific_force_m_s2, atol=0.5e-3)
    np.testing.assert_allclose(back.angular_rate_rad_s, step.angular_rate_rad_s, atol=0.5e-4)
    assert abs(np.dot(back.orientation_xyzw, q)) == pytest.approx(1.0, abs=1e-8)
    for quantity, values, step_size in (
        ("damping", [5e3, 3e5, 1.525e5, 7e4, 1e4, 2e5], 10.0),
        ("force", [-2e5, 3.4e5, 0.0, 1e3, -5, 77], 20.0),
    ):
        commands = FrameSet(frames.command_messages(quantity))
        got = [commands.add(frames.codec.decode(*f))
               for f in frames.command_frames(quantity, values)]  # fmt: skip
        np.testing.assert_allclose(frames.command(quantity, got[-1]), values, atol=step_size / 2)
    pressures = FrameSet(frames.pressure_messages)
    area = math.pi * 0.0625**2
    got = [pressures.add(frames.codec.decode(*f)) for f in frames.pressure_frames([1e5] * 6, area)]
    np.testing.assert_allclose(frames.forces(got[-1], area), 1e5, atol=0.5e3 * area * 1e3)


def test_the_attitude_angles_are_the_quaternion_s():
    for rpy in ((0.0, 0.0, 0.0), (0.1, -0.2, 0.3), (-0.4, 0.3, -2.9)):
        back = rpy_from_quaternion(quaternion_from_rpy(*rpy))
        np.testing.assert_allclose(back, rpy, atol=1e-12)


def test_a_value_beyond_the_bus_goes_as_its_limit_and_counters_step():
    frames = MachineFrames(CORNERS)
    codec = frames.codec
    got = [codec.decode(*f) for f in frames.command_frames("force", [1e7, -1e7, 0, 0, 0, 0])]
    assert got[0].values == {"force_fl": 655340.0, "force_fr": -655360.0}
    counters = [codec.decode(*frames.command_frames("force", [0] * 6)[0]).counter
                for _ in range(20)]  # fmt: skip
    assert counters == [(1 + k) % 16 for k in range(20)]


def test_a_corrupted_frame_is_refused():
    codec = Codec()
    frame_id, data = codec.encode("ARM_FL", {"angle": 0.1, "rate": 0.0}, 3)
    assert codec.decode(frame_id, data).counter == 3
    flipped = bytes([data[0] ^ 0x01, *data[1:]])
    with pytest.raises(FrameError, match="ARM_FL: checksum error"):
        codec.decode(frame_id, flipped)
    with pytest.raises(FrameError, match="checksum error"):  # the same data under another id
        codec.decode(codec.frame_id("ARM_FR"), data)
    with pytest.raises(FrameError, match="no message has the identifier 0x7ff"):
        codec.decode(0x7FF, data)
    with pytest.raises(FrameError, match="5 bytes, not 6"):
        codec.decode(frame_id, data[:5])


def test_a_database_without_counters_is_refused(tmp_path):
    bad = tmp_path / "bad.dbc"
    bad.write_text('VERSION ""\n\nNS_ :\n\nBS_:\n\nBU_: A\n\nBO_ 256 X: 2 A\n'
                   ' SG_ v : 0|16@1+ (1,0) [0|65535] "" A\n')  # fmt: skip
    with pytest.raises(InputError, match="X has no counter and crc"):
        database(bad)
    (tmp_path / "no.dbc").write_text("not a database")
    with pytest.raises(InputError, match="not a CAN database"):
        database(tmp_path / "no.dbc")


def test_a_lost_frame_drops_its_set():
    frames = MachineFrames(CORNERS)
    sensors = FrameSet(frames.sensor_messages)
    step = SensorStep(np.zeros(6), np.zeros(6), np.array([0, 0, 9.81]), np.zeros(3),
                      np.array([0.0, 0.0, 0.0, 1.0]))  # fmt: skip
    first = [frames.codec.decode(*f) for f in frames.sensor_frames(step)]
    second = [frames.codec.decode(*f) for f in frames.sensor_frames(step)]
    assert [sensors.add(f) for f in first[1:]] == [None] * 8  # ARM_FL lost
    assert sensors.add(second[0]) is None and sensors.dropped == 1  # the next step's counter
    assert all(sensors.add(f) is None for f in second[1:-1])
    assert sensors.add(second[-1])["ARM_FL"].counter == 1  # the second step, whole


def test_the_monitor_counts_each_fault_and_recovers():
    codec = Codec()
    monitor = BusMonitor(["ARM_FL"], timeout_s=0.012, started_s=0.0)
    frame = codec.decode(*codec.encode("ARM_FL", {"angle": 0.0, "rate": 0.0}, 5))
    assert not monitor.healthy(0.02)  # never heard
    assert monitor.counts["timeout"] == 1
    assert monitor.frame(frame, 0.021)
    assert not monitor.healthy(0.022)  # within hold_s of the fault
    assert monitor.healthy(0.0325)
    skipped = codec.decode(*codec.encode("ARM_FL", {"angle": 0.0, "rate": 0.0}, 7))
    assert not monitor.frame(skipped, 0.033) and monitor.counts["counter_jump"] == 1
    assert "alive counter 5 -> 7" in monitor.last_fault and not monitor.healthy(0.035)
    monitor.refused(FrameError("ARM_FL: checksum error"), 0.05)
    monitor.refused(FrameError("no message has the identifier 0x7ff"), 0.05)
    assert (monitor.counts["checksum"], monitor.counts["unknown_frame"]) == (1, 1)
    monitor.check(0.1)
    monitor.check(0.2)
    assert monitor.counts["timeout"] == 2  # a silence counts once, however long
