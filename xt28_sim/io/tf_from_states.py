"""/tf and /tf_static for a bag from what the simulator publishes, as robot_state_publisher
would compute them: the URDF (robot_description), then joint_states and truth/odometry of the
same stamps. The graph's recorder writes them where the simulator cannot publish /tf (the Jazzy
wheels on PyPI have no tf2_msgs); `RunMessages` gives the same bytes in process.
"""

from __future__ import annotations

import numpy as np

from xt28_common import topics
from xt28_common.errors import BagError
from xt28_sim.io import messages
from xt28_sim.io.run_messages import (
    Message,
    machine_frames,
    messages_of,
    tf_batch,
    tf_static_message,
)
from xt28_sim.model.robot_frames import RobotFrames


class TfFromStates:
    """Fed the serialised messages of robot_description, joint_states and truth/odometry (in
    any order between topics), gives the /tf and /tf_static messages they make."""

    INPUTS = (topics.ROBOT_DESCRIPTION.name, topics.JOINT_STATES.name, topics.ODOMETRY.name)

    def __init__(self) -> None:
        self._urdf: str | None = None
        self._robot: RobotFrames | None = None
        self._joints: dict[int, tuple[tuple[str, ...], tuple[float, ...]]] = {}
        self._poses: dict[int, messages.OdometrySample] = {}

    def add(self, topic: str, data: bytes) -> list[Message]:
        """One message of `INPUTS`; the /tf and /tf_static messages that are now complete."""
        if topic == topics.ROBOT_DESCRIPTION.name:
            self._urdf = messages.read_string(data)
        elif topic == topics.JOINT_STATES.name:
            j = messages.read_joint_state(data)
            self._joints[j.sec * 1_000_000_000 + j.nanosec] = (j.names, j.position)
        elif topic == topics.ODOMETRY.name:
            o = messages.read_odometry(data)
            self._poses[o.sec * 1_000_000_000 + o.nanosec] = o
        else:
            raise BagError(f"/tf is made of {', '.join(self.INPUTS)}, not {topic}")
        return self._ready()

    def _ready(self) -> list[Message]:
        out: list[Message] = []
        if self._urdf is None or not self._joints:
            return out
        if self._robot is None:
            names = next(iter(self._joints.values()))[0]
            corners = topics.corners_of("wheel", names[len(names) // 2 :])
            self._robot = machine_frames(self._urdf, corners)
            out.append(tf_static_message(self._robot))
        for stamp in sorted(set(self._joints) & set(self._poses)):
            _, positions = self._joints.pop(stamp)
            pose = self._poses.pop(stamp)
            out += messages_of([tf_batch(self._robot, [stamp], np.array([pose.position]),
                                         np.array([pose.orientation_xyzw]),
                                         np.array([positions]))])  # fmt: skip
        return out
