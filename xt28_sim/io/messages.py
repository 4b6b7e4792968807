"""Message types in bags: their definitions and hashes for the writer, decoding for readers.

Decoding and RIHS01 type hashes come from the rosbags typestore, which carries ROS 2 Jazzy's
message types built in, so reading a bag (metrics of a bag, the controller check, bag
comparisons) needs no ROS install; its hashes are those of Jazzy's generated type descriptions.
Decoded messages become the few plain samples xt28 reads (tuples of floats, comparable with ==).
A schema's text is the installed .msg files', as `ros2 bag record` writes it (rosbags would
write the definitions without their comments). Encoding stays with the hand-written encoders of
`cdr`, which give rosbags' bytes at a fraction of its cost (`bench/recording.py`).
"""

from __future__ import annotations

import os
import re
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from rosbags.typesys import Stores, get_typestore

from xt28_common import topics
from xt28_common.errors import BagError
from xt28_common.topics import CLOCK, IMU, JOINT_STATE

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"
"""The truth pose of contract version 1's bags."""

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
}  # fmt: skip
SEPARATOR = "=" * 80


def _msg_path(type_name: str) -> Path:
    """share/<pkg>/msg/<Type>.msg under AMENT_PREFIX_PATH (a ROS install) or this Python's
    prefix (the PyPI wheels)."""
    package, kind, name = _split(type_name)
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    for prefix in [*prefixes, sys.prefix]:
        path = Path(prefix) / "share" / package / kind / f"{name}.msg"
        if path.is_file():
            return path
    raise BagError(f"unknown message type {type_name!r} (no share/{package}/{kind}/{name}.msg)")


def _split(type_name: str) -> tuple[str, str, str]:
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise BagError(f"message type must look like pkg/msg/Type, got {type_name!r}")
    return parts[0], parts[1], parts[2]


def _dependencies(package: str, text: str) -> list[str]:
    """The non-primitive field types of a .msg text, as pkg/msg/Type (constants are primitive)."""
    found = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.sub(r"\[.*?\]$", "", line.split()[0]).split("<=")[0]
        if base in PRIMITIVES:
            continue
        pkg, name = base.split("/") if "/" in base else (package, base)
        found.append(f"{pkg}/msg/{name}")
    return found


@cache
def message_definition(type_name: str) -> str:
    """The ros2msg schema text of a type: its .msg and, after separators, every nested type's;
    for a type not installed (tf2_msgs from PyPI), the definition rosbags generates (the same
    fields, without the comments)."""
    package, _, _ = _split(type_name)
    try:
        top = _msg_path(type_name).read_text()
    except BagError:
        if type_name not in TYPESTORE.types:
            raise
        return TYPESTORE.generate_msgdef(type_name, ros_version=2)[0]
    sections, seen, queue = [], {type_name}, _dependencies(package, top)
    while queue:
        dependency = queue.pop(0)
        if dependency in seen:
            continue
        seen.add(dependency)
        text = _msg_path(dependency).read_text()
        pkg, _, name = _split(dependency)
        sections.append(f"{SEPARATOR}\nMSG: {pkg}/{name}\n{text}")
        queue.extend(_dependencies(pkg, text))
    return "\n".join([top, *sections])


def type_hash(type_name: str) -> str:
    """The RIHS01 type-description hash of a Jazzy message type."""
    try:
        return TYPESTORE.hash_rihs01(type_name)
    except KeyError:
        raise BagError(f"unknown message type {type_name!r} (not a ROS 2 Jazzy type)") from None


def decode(data: bytes, type_name: str) -> Any:
    """A CDR message of a Jazzy type, decoded (rosbags' message classes)."""
    if type_name not in TYPESTORE.types:
        raise BagError(f"unknown message type {type_name!r} (not a ROS 2 Jazzy type)")
    try:
        return TYPESTORE.deserialize_cdr(data, type_name)
    except Exception as exc:  # a short or garbled payload fails anywhere in the generated code
        raise BagError(f"a {type_name} message that cannot be decoded ({exc})") from None


@dataclass(frozen=True)
class Stamped:
    """A message's header: its stamp and frame."""

    sec: int
    nanosec: int
    frame: str


@dataclass(frozen=True)
class PoseSample(Stamped):
    position: tuple[float, ...]
    orientation_xyzw: tuple[float, ...]


@dataclass(frozen=True)
class ImuSample(Stamped):
    orientation_xyzw: tuple[float, ...]
    angular_velocity: tuple[float, ...]
    linear_acceleration: tuple[float, ...]


@dataclass(frozen=True)
class JointStateSample(Stamped):
    names: tuple[str, ...]
    position: tuple[float, ...]
    velocity: tuple[float, ...]
    effort: tuple[float, ...]


def _xyz(v) -> tuple[float, float, float]:
    return (v.x, v.y, v.z)


def _xyzw(q) -> tuple[float, float, float, float]:
    return (q.x, q.y, q.z, q.w)


def read_imu(data: bytes) -> ImuSample:
    m = decode(data, IMU)
    h = m.header
    return ImuSample(h.stamp.sec, h.stamp.nanosec, h.frame_id, _xyzw(m.orientation),
                     _xyz(m.angular_velocity), _xyz(m.linear_acceleration))  # fmt: skip


def read_joint_state(data: bytes) -> JointStateSample:
    m = decode(data, JOINT_STATE)
    h = m.header
    return JointStateSample(h.stamp.sec, h.stamp.nanosec, h.frame_id, tuple(m.name),
                            tuple(m.position.tolist()), tuple(m.velocity.tolist()),
                            tuple(m.effort.tolist()))  # fmt: skip


def read_pose_stamped(data: bytes) -> PoseSample:
    m = decode(data, POSE_STAMPED)
    h = m.header
    return PoseSample(h.stamp.sec, h.stamp.nanosec, h.frame_id, _xyz(m.pose.position),
                      _xyzw(m.pose.orientation))  # fmt: skip


def read_clock(data: bytes) -> int:
    """A rosgraph_msgs/Clock's time, in ns."""
    t = decode(data, CLOCK.type).clock
    return t.sec * 1_000_000_000 + t.nanosec


@dataclass(frozen=True)
class WrenchSample(Stamped):
    force: tuple[float, ...]
    torque: tuple[float, ...]


@dataclass(frozen=True)
class OdometrySample(Stamped):
    child_frame: str
    position: tuple[float, ...]
    orientation_xyzw: tuple[float, ...]
    linear_velocity: tuple[float, ...]
    angular_velocity: tuple[float, ...]


@dataclass(frozen=True)
class TransformSample(Stamped):
    child_frame: str
    translation: tuple[float, ...]
    rotation_xyzw: tuple[float, ...]


@dataclass(frozen=True)
class MarkerSample(Stamped):
    kind: int
    points: tuple[tuple[float, ...], ...]


def read_wrench_stamped(data: bytes) -> WrenchSample:
    m = decode(data, topics.WRENCH_STAMPED)
    h = m.header
    return WrenchSample(h.stamp.sec, h.stamp.nanosec, h.frame_id, _xyz(m.wrench.force),
                        _xyz(m.wrench.torque))  # fmt: skip


def read_odometry(data: bytes) -> OdometrySample:
    m = decode(data, topics.ODOMETRY.type)
    h, pose, twist = m.header, m.pose.pose, m.twist.twist
    return OdometrySample(h.stamp.sec, h.stamp.nanosec, h.frame_id, m.child_frame_id,
                          _xyz(pose.position), _xyzw(pose.orientation), _xyz(twist.linear),
                          _xyz(twist.angular))  # fmt: skip


def read_tf(data: bytes) -> tuple[TransformSample, ...]:
    m = decode(data, topics.TF_MESSAGE)
    return tuple(TransformSample(t.header.stamp.sec, t.header.stamp.nanosec, t.header.frame_id,
                                 t.child_frame_id, _xyz(t.transform.translation),
                                 _xyzw(t.transform.rotation))
                 for t in m.transforms)  # fmt: skip


def read_float64_array(data: bytes) -> tuple[tuple[str, ...], tuple[float, ...]]:
    """A Float64MultiArray's dimension labels and its values."""
    m = decode(data, topics.FLOAT64_ARRAY)
    return tuple(d.label for d in m.layout.dim), tuple(m.data.tolist())


def read_string(data: bytes) -> str:
    return decode(data, topics.STRING).data


def read_marker(data: bytes) -> MarkerSample:
    m = decode(data, topics.TERRAIN.type)
    h = m.header
    return MarkerSample(h.stamp.sec, h.stamp.nanosec, h.frame_id, m.type,
                        tuple(_xyz(p) for p in m.points))  # fmt: skip


def encode(message: Any) -> bytes:
    """A rosbags message object as CDR (for what goes out once: a URDF, the terrain)."""
    return bytes(TYPESTORE.serialize_cdr(message, message.__msgtype__))


READERS = {
    CLOCK.type: read_clock,
    IMU: read_imu,
    JOINT_STATE: read_joint_state,
    POSE_STAMPED: read_pose_stamped,
    topics.WRENCH_STAMPED: read_wrench_stamped,
    topics.ODOMETRY.type: read_odometry,
    topics.TF_MESSAGE: read_tf,
    topics.FLOAT64_ARRAY: read_float64_array,
    topics.STRING: read_string,
    topics.TERRAIN.type: read_marker,
}
"""The types a run records (this contract's and version 1's), and their sample readers."""
