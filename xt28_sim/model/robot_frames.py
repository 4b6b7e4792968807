"""The machine's frames from its URDF, a pose and joint positions: what robot_state_publisher
puts on /tf and /tf_static, computed here so that bags get them without a ROS install.

`RobotFrames` reads a URDF's joints (fixed, revolute, continuous, prismatic; origin and axis) and
gives, for each step, the transform of every moving joint (parent link -> child link), the
world -> root transform of the pose, and per listed link a frame at that link's origin with the
world's axes (`world_aligned`: where the wheel loads act). The arithmetic is elementwise over
steps and joints (no matrix products, whose blocking depends on the batch), so a block of steps
and the same steps one by one give the same bits (test_robot_frames holds numpy's sines to it
on the machine at hand): the in-process recorder and the graph's recorder node write the same
/tf.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from xt28_common.errors import InputError

MOVING = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    kind: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    quaternion_xyzw: tuple[float, float, float, float]
    """Of the origin's rpy."""
    axis: tuple[float, float, float]


def _floats(text: str | None, n: int, what: str) -> tuple[float, ...]:
    values = tuple(float(v) for v in (text or " ".join(["0"] * n)).split())
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise InputError(f"URDF: {what} must be {n} finite numbers, got {text!r}")
    return values


def rpy_quaternion(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """URDF's fixed-axis roll, pitch, yaw as [x, y, z, w]."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)  # fmt: skip


def urdf_joints(text: str) -> list[UrdfJoint]:
    """The joints of a URDF's text, in document order."""
    try:
        robot = ET.fromstring(text)
    except ET.ParseError as exc:
        raise InputError(f"URDF: not XML ({exc})") from None
    joints = []
    for j in robot.iter("joint"):
        name, kind = j.get("name", ""), j.get("type", "")
        parent, child, origin = j.find("parent"), j.find("child"), j.find("origin")
        if parent is None or child is None or kind not in ("fixed", *MOVING):
            raise InputError(f"URDF: joint {name!r} needs a parent, a child and a known type")
        xyz = _floats(None if origin is None else origin.get("xyz"), 3, f"{name}'s origin xyz")
        rpy = _floats(None if origin is None else origin.get("rpy"), 3, f"{name}'s origin rpy")
        axis_element = j.find("axis")
        axis = _floats(None if axis_element is None else axis_element.get("xyz"), 3,
                       f"{name}'s axis") if kind in MOVING else (1.0, 0.0, 0.0)  # fmt: skip
        norm = math.sqrt(sum(a * a for a in axis))
        if norm == 0.0:
            raise InputError(f"URDF: joint {name!r} has a zero axis")
        joints.append(UrdfJoint(name, kind, parent.get("link", ""), child.get("link", ""), xyz,
                                rpy_quaternion(*rpy), tuple(a / norm for a in axis)))  # fmt: skip
    return joints


def _product(a: list[np.ndarray], b: list[np.ndarray]) -> list[np.ndarray]:
    """Quaternion products a b, componentwise ([x, y, z, w], arrays or floats)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return [
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    ]


def _rotate(q: list[np.ndarray], v: list[np.ndarray]) -> list[np.ndarray]:
    """v rotated by the unit quaternion q: v + 2 w (u x v) + 2 u x (u x v)."""
    x, y, z, w = q
    tx, ty, tz = 2 * (y * v[2] - z * v[1]), 2 * (z * v[0] - x * v[2]), 2 * (x * v[1] - y * v[0])
    return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz),
            v[2] + w * tz + (x * ty - y * tx)]  # fmt: skip


class RobotFrames:
    """The /tf of a robot: world -> root from a pose, its moving joints from their positions,
    world-aligned frames at chosen links; the fixed joints for /tf_static."""

    def __init__(self, urdf_text: str, joint_names: list[str], world: str, root: str,
                 world_aligned: dict[str, str]) -> None:  # fmt: skip
        """joint_names: the order of the positions `transforms` gets (every moving joint, once);
        world_aligned: frame name -> the link at whose origin it sits."""
        joints = urdf_joints(urdf_text)
        self.fixed = [j for j in joints if j.kind == "fixed"]
        by_name = {j.name: j for j in joints if j.kind in MOVING}
        if sorted(by_name) != sorted(joint_names) or len(set(joint_names)) != len(joint_names):
            raise InputError(f"URDF: its moving joints {sorted(by_name)} are not the joint "
                             f"states' {list(joint_names)}")  # fmt: skip
        self.moving = [by_name[n] for n in joint_names]
        parent_joint = {j.child: i for i, j in enumerate(self.moving)}
        self.chains = {name: self._chain(link, root, parent_joint)
                       for name, link in world_aligned.items()}  # fmt: skip
        """Per world-aligned frame, the moving joints from its link up to the root."""
        self.world, self.root = world, root
        self._xyz, self._axis, self._origin = (
            np.array([getattr(j, a) for j in self.moving]).T
            for a in ("xyz", "axis", "quaternion_xyzw")
        )  # components by joint: (3 or 4, joints)
        self._prismatic = np.array([j.kind == "prismatic" for j in self.moving])
        depth = max((len(c) for c in self.chains.values()), default=0)
        levels = [[c[d] if d < len(c) else -1 for c in self.chains.values()] for d in range(depth)]
        self._chains = np.array(levels, dtype=np.int64).reshape(depth, len(self.chains))
        """The chains by level (the links' own joints first), -1 past a chain's end."""
        self.frames = ((world, root), *((j.parent, j.child) for j in self.moving),
                       *((world, name) for name in world_aligned))  # fmt: skip
        """(parent, child) of each transform `transforms` gives, in its order."""

    def _chain(self, link: str, root: str, parent_joint: dict[str, int]) -> list[int]:
        chain = []
        while link != root:
            if link not in parent_joint or len(chain) > len(self.moving):
                raise InputError(f"URDF: {link!r} is not below {root!r} by moving joints")
            chain.append(parent_joint[link])
            link = self.moving[chain[-1]].parent
        return chain

    def static_frames(self) -> tuple[tuple[str, str], ...]:
        return tuple((j.parent, j.child) for j in self.fixed)

    def static_transforms(self) -> list[np.ndarray]:
        """Each fixed joint's transform (translation, rotation [x, y, z, w]), 7 values."""
        return [np.array([*j.xyz, *j.quaternion_xyzw]) for j in self.fixed]

    def transforms(self, position: np.ndarray, orientation_xyzw: np.ndarray,
                   joint_positions: np.ndarray) -> list[np.ndarray]:  # fmt: skip
        """(m, 7) per frame of `frames`: m steps of the root's pose in the world and the joints'
        positions (m, joints) in `joint_names` order."""
        q = np.asarray(joint_positions, dtype=float)
        m, joints = q.shape[0], len(self.moving)
        prismatic = self._prismatic
        origin = [np.broadcast_to(c, (m, joints)) for c in self._origin]
        turn = _product(origin, [a * np.sin(0.5 * q) for a in self._axis] + [np.cos(0.5 * q)])
        shift = _rotate(origin, [a * np.where(prismatic, q, 0.0) for a in self._axis])
        translation = [
            x + np.where(prismatic, d, 0.0) for x, d in zip(self._xyz, shift, strict=True)
        ]
        rotation = [np.where(prismatic, o, t) for o, t in zip(origin, turn, strict=True)]
        base_at = [position[:, k : k + 1] for k in range(3)]
        base_turn = [orientation_xyzw[:, k : k + 1] for k in range(4)]
        point = [np.zeros((m, self._chains.shape[1])) for _ in range(3)]
        for level in self._chains:  # from the links up: p_parent = t + R p_child
            on = level >= 0
            at = np.where(on, level, 0)
            moved = _rotate([r[:, at] for r in rotation], point)
            point = [np.where(on, t[:, at] + v, p)
                     for t, v, p in zip(translation, moved, point, strict=True)]  # fmt: skip
        world = [b + v for b, v in zip(base_at, _rotate(base_turn, point), strict=True)]
        identity = np.column_stack([np.zeros((m, 3)), np.ones(m)])
        out = [np.column_stack([position, orientation_xyzw])]
        out += [np.column_stack([*(t[:, k] for t in translation), *(r[:, k] for r in rotation)])
                for k in range(joints)]  # fmt: skip
        out += [np.column_stack([*(w[:, f] for w in world), identity])
                for f in range(len(self.chains))]  # fmt: skip
        return out
