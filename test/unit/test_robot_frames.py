"""`RobotFrames` (/tf from a URDF and joint positions) against scipy's rotations composed by hand,
for each joint kind, an origin with rpy, and a frame at a link three joints down."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from xt28_common.errors import InputError
from xt28_sim.model.robot_frames import RobotFrames

URDF = """<robot name="r">
  <link name="root"/><link name="a"/><link name="b"/><link name="c"/><link name="s"/>
  <joint name="ja" type="revolute"><parent link="root"/><child link="a"/>
    <origin xyz="1 2 3" rpy="0.1 -0.2 0.3"/><axis xyz="0 0 2"/></joint>
  <joint name="jb" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="0.5 0 0" rpy="0 0.4 0"/><axis xyz="1 0 0"/></joint>
  <joint name="jc" type="continuous"><parent link="b"/><child link="c"/>
    <origin xyz="0 0 -1"/><axis xyz="0 1 0"/></joint>
  <joint name="js" type="fixed"><parent link="root"/><child link="s"/>
    <origin xyz="0 0 9" rpy="0 0 1.5"/></joint>
</robot>"""


def _pose(translation, rotation):
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = rotation.as_matrix(), translation
    return m


def test_transforms_compose_as_scipy_does():
    frames = RobotFrames(URDF, ["jc", "ja", "jb"], "world", "root", {"at_c": "c"})
    assert frames.frames == (("world", "root"), ("b", "c"), ("root", "a"), ("a", "b"),
                             ("world", "at_c"))  # fmt: skip
    rng = np.random.default_rng(3)
    m = 5
    position = rng.normal(size=(m, 3))
    orientation = Rotation.random(m, random_state=4).as_quat()
    q = rng.normal(size=(m, 3))  # jc, ja, jb
    out = frames.transforms(position, orientation, q)
    for k in range(m):
        base = _pose(position[k], Rotation.from_quat(orientation[k]))
        ja = _pose((1, 2, 3), Rotation.from_euler("xyz", (0.1, -0.2, 0.3))
                   * Rotation.from_rotvec((0, 0, q[k, 1])))  # fmt: skip
        pitch = Rotation.from_euler("xyz", (0, 0.4, 0))
        jb = _pose(np.array([0.5, 0, 0]) + pitch.apply((q[k, 2], 0, 0)), pitch)
        jc = _pose((0, 0, -1), Rotation.from_rotvec((0, q[k, 0], 0)))
        for got, want in ((out[1][k], jc), (out[2][k], ja), (out[3][k], jb)):
            np.testing.assert_allclose(got[:3], want[:3, 3], atol=1e-12)
            np.testing.assert_allclose(_pose(got[:3], Rotation.from_quat(got[3:])), want,
                                       atol=1e-12)  # fmt: skip
        np.testing.assert_allclose(out[4][k][:3], (base @ ja @ jb @ jc)[:3, 3], atol=1e-12)
        np.testing.assert_array_equal(out[4][k][3:], (0, 0, 0, 1))
    (static,) = frames.static_transforms()
    np.testing.assert_allclose(static[3:], Rotation.from_euler("z", 1.5).as_quat(), atol=1e-15)
    assert frames.static_frames() == (("root", "s"),)


def test_a_block_and_its_steps_one_by_one_give_the_same_bits():
    frames = RobotFrames(URDF, ["ja", "jb", "jc"], "world", "root", {"at_c": "c"})
    rng = np.random.default_rng(5)
    position, q = rng.normal(size=(40, 3)), rng.normal(size=(40, 3))
    orientation = Rotation.random(40, random_state=6).as_quat()
    block = frames.transforms(position, orientation, q)
    for k in (0, 17, 39):
        one = frames.transforms(position[k : k + 1], orientation[k : k + 1], q[k : k + 1])
        for a, b in zip(block, one, strict=True):
            assert a[k].tobytes() == b[0].tobytes()


@pytest.mark.parametrize("text, joints, message", [
    (URDF, ["ja", "jb"], "are not the joint states'"),
    ("<robot", ["ja"], "not XML"),
    (URDF.replace('xyz="0 1 0"', 'xyz="0 0 0"'), ["ja", "jb", "jc"], "zero axis"),
    (URDF.replace('xyz="1 2 3"', 'xyz="1 2"'), ["ja", "jb", "jc"], "3 finite numbers"),
])  # fmt: skip
def test_a_bad_urdf_is_refused_with_what_is_wrong(text, joints, message):
    with pytest.raises(InputError, match=message):
        RobotFrames(text, joints, "world", "root", {"at_c": "c"})


def test_a_frame_off_the_moving_chains_is_refused():
    with pytest.raises(InputError, match="'s' is not below 'root' by moving joints"):
        RobotFrames(URDF, ["ja", "jb", "jc"], "world", "root", {"at_s": "s"})
