"""CDR encoders (little endian, XCDR1 as ROS 2 Jazzy's rmw writes it) for what a run records.

Hand-written for speed (`bench/recording.py`: the rosbags typestore takes 12-17 us to encode one
Imu or JointState) for what goes out at the control or the physics rate: rosgraph_msgs/Clock,
sensor_msgs/Imu, sensor_msgs/JointState, geometry_msgs/WrenchStamped,
geometry_msgs/Vector3Stamped, nav_msgs/Odometry, tf2_msgs/TFMessage and
std_msgs/Float64MultiArray; and `stamp_ns`, which a recorder reads from each serialised stamped
message it gets. Messages sent once (a URDF, the terrain's marker) are the typestore's
(`messages.encode`). Layout as Fast-CDR 2 writes it: a 4-byte
encapsulation header, then the fields with each primitive aligned to its size from the start of the
payload, and sequences of float64 aligned to 8 before their elements. Padding bytes are zero (rclpy
leaves them uninitialised, so compare decoded values, not bytes). The test suite checks every
encoder against rclpy's deserializer and against rosbags' serializer, byte for byte.

A message of these types with a given frame (and joint names) always has the same length: only its
stamps and its float64 values change. So each is a `Layout`, a template with the places of its
stamps (none, one, or one per transform of a TFMessage) and of each float64 field, which encodes one
message (`one`) or a block of them at once (`many`, numpy: a row of bytes per message). Decoding is
`messages`' (rosbags), but for `stamped_values`: a header and the float64 values after it, read
in place (a subscriber at the control or the physics rate, as the metrics node, reads no more).
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from functools import cache

import numpy as np

ENCAPSULATION = b"\x00\x01\x00\x00"
_TIME = struct.Struct("<iI")
_U32 = struct.Struct("<I")
_STAMP_AND_LENGTH = struct.Struct("<iII")
"""A header's stamp and the length of its frame (with its terminating zero)."""
STAMP_AT = 4
"""Every message here starts with its stamp (a header's, or Clock's time) after the
encapsulation."""


@dataclass(frozen=True)
class Layout:
    """One message type's bytes for a frame and names: a template (zero stamp and values) and
    the byte offset and length of each float64 field, in the order `one` and `many` take them."""

    template: bytes
    fields: tuple[tuple[int, int], ...]
    stamps: tuple[int, ...] = (STAMP_AT,)

    def one(self, sec: int, nanosec: int, *values) -> bytes:
        out = bytearray(self.template)
        for at in self.stamps:
            _TIME.pack_into(out, at, sec, nanosec)
        for (at, n), value in zip(self.fields, values, strict=True):
            struct.pack_into(f"<{n}d", out, at, *value)
        return bytes(out)

    def many(self, sec: np.ndarray, nanosec: np.ndarray, *values: np.ndarray) -> np.ndarray:
        """(n, size) uint8: n messages, stamps and values (each (n, field length)) by row."""
        n = len(sec)
        out = np.tile(np.frombuffer(self.template, dtype=np.uint8), (n, 1))
        stamp = np.empty((n, 2), dtype="<u4")
        stamp[:, 0] = np.asarray(sec, dtype="<i4").view("<u4")
        stamp[:, 1] = nanosec
        for at in self.stamps:
            out[:, at : at + 8] = stamp.view(np.uint8)
        for (at, k), value in zip(self.fields, values, strict=True):
            block = np.ascontiguousarray(value, dtype="<f8").reshape(n, k)
            out[:, at : at + 8 * k] = block.view(np.uint8)
        return out


def _pad(length: int, alignment: int) -> int:
    return (-length) % alignment


def _align(out: bytearray, alignment: int) -> None:
    out += b"\x00" * _pad(len(out) - 4, alignment)


def _string(out: bytearray, text: str) -> None:
    data = text.encode() + b"\x00"
    _align(out, 4)
    out += _U32.pack(len(data)) + data


def _header(frame: str, out: bytearray | None = None) -> bytearray:
    """A std_msgs/Header (zero stamp) appended to `out` (a new message when None)."""
    out = bytearray(ENCAPSULATION) if out is None else out
    _align(out, 4)
    out += _TIME.pack(0, 0)
    _string(out, frame)
    return out


def _count(out: bytearray, n: int) -> None:
    """A sequence's length."""
    _align(out, 4)
    out += _U32.pack(n)


def _doubles(out: bytearray, n: int) -> tuple[int, int]:
    """n float64 (aligned to 8) appended as zeros; their field."""
    _align(out, 8)
    at = len(out)
    out += bytes(8 * n)
    return at, n


@cache
def clock_layout() -> Layout:
    return Layout(ENCAPSULATION + _TIME.pack(0, 0), ())


@cache
def imu_layout(frame: str) -> Layout:
    """sensor_msgs/Imu with zero (unknown) covariances, as REP 145 allows: orientation [x, y, z,
    w], angular velocity, linear acceleration."""
    out = _header(frame)
    fields = []
    for n in (4, 3, 3):
        fields.append(_doubles(out, n))
        _doubles(out, 9)  # its covariance
    return Layout(bytes(out), tuple(fields))


JOINT_FIELDS = ("position", "velocity", "effort")


@cache
def joint_state_layout(frame: str, names: tuple[str, ...], fields=JOINT_FIELDS) -> Layout:
    """sensor_msgs/JointState of the named joints with the given fields (the others empty, as
    the message says of what is not measured): position, velocity, effort, in that order."""
    unknown = set(fields) - set(JOINT_FIELDS)
    if unknown:
        raise ValueError(f"JointState has no field {sorted(unknown)}")
    out = _header(frame)
    _count(out, len(names))
    for name in names:
        _string(out, name)
    places = []
    for field in JOINT_FIELDS:
        n = len(names) if field in fields else 0
        _count(out, n)
        if n:
            places.append(_doubles(out, n))
    return Layout(bytes(out), tuple(places))


@cache
def wrench_stamped_layout(frame: str) -> Layout:
    """geometry_msgs/WrenchStamped: force then torque, one field of 6 (N, N m, about the frame's
    origin)."""
    out = _header(frame)
    field = _doubles(out, 6)
    return Layout(bytes(out), (field,))


@cache
def vector3_stamped_layout(frame: str) -> Layout:
    """geometry_msgs/Vector3Stamped: one field of 3 (x, y, z in the frame's axes)."""
    out = _header(frame)
    field = _doubles(out, 3)
    return Layout(bytes(out), (field,))


@cache
def odometry_layout(frame: str, child: str) -> Layout:
    """nav_msgs/Odometry with zero (unknown) covariances: the pose (position, orientation [x, y,
    z, w]) in `frame`, one field of 7, and the twist (linear, angular) in `child`'s axes, one of
    6."""
    out = _header(frame)
    _string(out, child)
    pose = _doubles(out, 7)
    _doubles(out, 36)
    twist = _doubles(out, 6)
    _doubles(out, 36)
    return Layout(bytes(out), (pose, twist))


@cache
def tf_layout(frames: tuple[tuple[str, str], ...]) -> Layout:
    """tf2_msgs/TFMessage of (parent, child) transforms, all of one stamp: each a field of 7
    (translation, rotation [x, y, z, w])."""
    out = bytearray(ENCAPSULATION)
    _count(out, len(frames))
    stamps, fields = [], []
    for parent, child in frames:
        _align(out, 4)
        stamps.append(len(out))
        _header(parent, out)
        _string(out, child)
        fields.append(_doubles(out, 7))
    return Layout(bytes(out), tuple(fields), tuple(stamps))


@cache
def float64_array_layout(label: str, n: int) -> Layout:
    """std_msgs/Float64MultiArray of n values in one dimension named `label` (no stamp: the
    message has none)."""
    out = bytearray(ENCAPSULATION)
    _count(out, 1)
    _string(out, label)
    _count(out, n)  # size
    _count(out, n)  # stride
    _count(out, 0)  # data_offset
    _count(out, n)
    field = _doubles(out, n)
    return Layout(bytes(out), (field,), ())


def clock(sec: int, nanosec: int) -> bytes:
    return clock_layout().one(sec, nanosec)


def imu(sec: int, nanosec: int, frame: str, orientation_xyzw, angular_velocity,
        linear_acceleration) -> bytes:  # fmt: skip
    return imu_layout(frame).one(sec, nanosec, orientation_xyzw, angular_velocity,
                                 linear_acceleration)  # fmt: skip


def joint_state(sec: int, nanosec: int, frame: str, names, position, velocity, effort) -> bytes:
    n = len(names)
    if not len(position) == len(velocity) == len(effort) == n:
        raise ValueError("position, velocity and effort must each have one value per name")
    return joint_state_layout(frame, tuple(names)).one(sec, nanosec, position, velocity, effort)


def restamped(data: bytes, stamp_ns: int) -> bytes:
    """A serialised message that starts with a header or a time, with that stamp replaced (ns)."""
    out = bytearray(data)
    _TIME.pack_into(out, STAMP_AT, *divmod(stamp_ns, 1_000_000_000))
    return bytes(out)


IMU_VALUES = 28
"""sensor_msgs/Imu's float64 values after its header: orientation [x, y, z, w] (0-3), its
covariance (4-12), angular velocity (13-15), its covariance, linear acceleration (25-27)."""
IMU_ORIENTATION = slice(0, 4)
IMU_ORIENTATION_COVARIANCE_0 = 4
"""REP 145: -1 here means the IMU gives no orientation."""
IMU_LINEAR_ACCELERATION = slice(25, 28)
WRENCH_FORCE_VALUES = 3
"""geometry_msgs/WrenchStamped's first float64 values: the force (x, y, z); the torque follows."""


def stamped_values(data: bytes, n: int) -> tuple[int, str, tuple[float, ...]]:
    """Of a serialised message that is a header followed by float64 values only (Imu,
    WrenchStamped, Vector3Stamped): its stamp (ns), its frame and its first `n` values.
    ValueError, naming what is wrong, for bytes that cannot be such a message."""
    if data[:2] != ENCAPSULATION[:2]:
        raise ValueError(f"not little-endian CDR (encapsulation {bytes(data[:2]).hex()})")
    try:
        sec, nanosec, length = _STAMP_AND_LENGTH.unpack_from(data, STAMP_AT)
        at = STAMP_AT + _STAMP_AND_LENGTH.size + length
        values = struct.unpack_from(f"<{n}d", data, at + _pad(at - 4, 8))
        frame = bytes(data[at - length : at - 1]).decode()
    except (struct.error, UnicodeDecodeError) as exc:
        raise ValueError(
            f"{len(data)} bytes are not a header and {n} float64 values: {exc}"
        ) from None
    return sec * 1_000_000_000 + nanosec, frame, values


def stamp_ns(data: bytes) -> int:
    """The stamp of a message that starts with a header or a time (Clock), in ns (not of a
    TFMessage or a Float64MultiArray)."""
    sec, nanosec = _TIME.unpack_from(data, STAMP_AT)
    return sec * 1_000_000_000 + nanosec
