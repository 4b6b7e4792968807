"""xt28_control: signs of the laws, energy of the semi-active commands, allocation, estimator,
safe commands, and the controllers in the simulator."""

import dataclasses

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from xt28_common.errors import InputError
from xt28_control.controller import SuspensionController
from xt28_control.estimator import CornerEstimator, CornerStates
from xt28_control.gains import DEFAULT_GAINS
from xt28_control.laws import allocate, allocation_matrix, corner_forces
from xt28_sim.model.controller_interface import ControllerContext
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.signals import SensorReadings
from xt28_sim.model.suspension_kinds import suspension_kind
from xt28_sim.run.runner import RunConfig, Simulator
from xt28_sim.terrain.iso8608 import Iso8608Spec, generate
from xt28_sim.terrain.test_track import load_test_track


@pytest.fixture(scope="module")
def params():
    return load_params()


NO_SHARE = np.zeros((6, 3))  # the levelling share: the laws tested here take none


def states(body_v=0.0, body_z=0.0, wheel_v=0.0, wheel_z=0.0):
    six = np.ones(6)
    return CornerStates(body_v * six, body_z * six, wheel_v * six, wheel_z * six, 0.0, 0.0,
                        0.0, 0.0, 0.0, 0.0, -0.45 * six, -1.0 * six)  # fmt: skip


def gains_with(**kw):
    base = {f: 0.0 for f in ("sky_damping_n_s_per_m", "sky_stiffness_n_per_m",
                             "ground_damping_n_s_per_m", "ground_stiffness_n_per_m")}  # fmt: skip
    return DEFAULT_GAINS.replace(**(base | kw))


def test_sky_hook_opposes_body_motion_and_ground_hook_wheel_motion():
    sky = gains_with(sky_damping_n_s_per_m=1e4, sky_stiffness_n_per_m=1e5)
    assert np.all(
        corner_forces("skyhook", sky, states(body_v=0.3), NO_SHARE) < 0
    )  # body rising: pull down
    assert np.all(
        corner_forces("skyhook", sky, states(body_z=-0.02), NO_SHARE) > 0
    )  # body low: push up
    assert np.all(corner_forces("skyhook", sky, states(wheel_v=0.3), NO_SHARE) == 0)
    ground = gains_with(ground_damping_n_s_per_m=1e4, ground_stiffness_n_per_m=1e5)
    # F pushes the wheel down: a rising wheel is pushed down, a low wheel pulled up.
    assert np.all(corner_forces("groundhook", ground, states(wheel_v=0.3), NO_SHARE) > 0)
    assert np.all(corner_forces("groundhook", ground, states(wheel_z=-0.02), NO_SHARE) < 0)
    assert np.all(corner_forces("groundhook", ground, states(body_v=0.3), NO_SHARE) == 0)
    both = gains_with(sky_damping_n_s_per_m=1e4, ground_damping_n_s_per_m=2e3)
    egh = corner_forces("egh", both, states(body_v=0.1, wheel_v=0.2), NO_SHARE)
    np.testing.assert_allclose(egh, -1e4 * 0.1 + 2e3 * 0.2)


def test_allocation_reproduces_heave_and_moments(params):
    g = Geometry(params)
    a = allocation_matrix(g.static_state().wheel_x_m, g.corner_y_m)
    share = np.linalg.pinv(a)
    for request in ([5e4, 0, 0], [0, 2e5, 0], [0, 0, -1e5], [3e4, -1e5, 4e4]):
        forces = allocate(share, *request)
        np.testing.assert_allclose(a @ forces, request, atol=1e-6)
    pitch_only = allocate(share, 0.0, 1e5, 0.0)
    assert pitch_only[0] < 0 < pitch_only[4]  # nose-down moment: down at the front, up at rear


def context(params, suspension: str):
    g = Geometry(params)
    return ControllerContext(suspension_kind(suspension), 0.004, params, g, g.static_state())


def readings(params, q=None, arm_rate=None, force=(0.0, 0.0, 9.81), rate=(0.0, 0.0, 0.0),
             quat=(0.0, 0.0, 0.0, 1.0)):  # fmt: skip
    static = Geometry(params).static_state()
    three, six = np.zeros(3), np.zeros(6)
    return SensorReadings(0.0, three, three, np.array(quat), np.array(force), np.array(rate),
                          np.array(quat), static.arm_q_rad if q is None else np.asarray(q),
                          six if arm_rate is None else np.asarray(arm_rate), six, six)  # fmt: skip


def test_estimator_at_rest_rotation_and_arm_motion(params):
    g = Geometry(params)
    static = g.static_state()
    estimator = CornerEstimator(g, static.arm_q_rad, 0.004, 0.1)
    rest = estimator.update(readings(params))
    assert np.allclose(rest.body_velocity_m_s, 0) and np.allclose(rest.wheel_velocity_m_s, 0)
    assert rest.ride_height_m == pytest.approx(0.0, abs=1e-12)
    pitching = estimator.update(readings(params, rate=(0.0, 0.1, 0.0)))  # nose going down
    front, rear = pitching.body_velocity_m_s[0], pitching.body_velocity_m_s[4]
    imu_x = params.sensors.chassis_imu_position_m[0]
    assert front == pytest.approx(-0.1 * (g.pivot_x_m[0] - imu_x), rel=1e-6)
    assert rear > 0 > front
    arm = CornerEstimator(g, static.arm_q_rad, 0.004, 0.1).update(
        readings(params, arm_rate=np.full(6, 0.2))
    )
    wx, _ = g.wheel_offset(static.arm_q_rad)
    np.testing.assert_allclose(arm.wheel_velocity_m_s, -wx * 0.2, rtol=1e-9)  # wheels rise
    assert arm.ride_height_rate_m_s < 0  # body sinks towards the wheels
    tilted = CornerEstimator(g, static.arm_q_rad, 0.004, 0.1).update(
        readings(
            params,
            quat=Rotation.from_euler("x", 0.05).as_quat(),
            force=Rotation.from_euler("x", 0.05).inv().apply([0, 0, 9.81]),
        )
    )
    assert tilted.roll_rad == pytest.approx(0.05)
    assert tilted.body_displacement_m[0] > 0 > tilted.body_displacement_m[1]  # left side up
    assert np.allclose(tilted.body_velocity_m_s, 0.0, atol=1e-9)  # gravity is not motion


def test_semi_active_commands_never_add_energy(params):
    rng = np.random.default_rng(5)
    controller = SuspensionController("egh", gains_with(sky_damping_n_s_per_m=8e4,
                                                        ground_damping_n_s_per_m=2e4))  # fmt: skip
    controller.reset(context(params, "semi_active"))
    g = Geometry(params)
    static = g.static_state()
    c_min, c_max = params.suspension.damping_min_n_s_per_m, params.suspension.damping_max_n_s_per_m
    for _ in range(500):
        q = static.arm_q_rad + rng.normal(0, 0.1, 6)
        rate = rng.normal(0, 0.5, 6)
        reading = readings(params, q=q, arm_rate=rate, rate=rng.normal(0, 0.2, 3),
                           force=np.array([0, 0, 9.81]) + rng.normal(0, 2.0, 3))  # fmt: skip
        c = controller.step(reading).values
        assert np.all((c >= c_min) & (c <= c_max))
        _, lever = g.cylinder(q)
        damper_force = -c * lever * rate
        assert np.all(damper_force * lever * rate <= 0.0)


@pytest.mark.parametrize("suspension", ["semi_active", "active"])
def test_bad_sensor_data_gives_the_safe_command(params, suspension):
    controller = SuspensionController("l_egh")
    controller.reset(context(params, suspension))
    bad = readings(params, arm_rate=[0, 0, np.nan, 0, 0, 0])
    command = controller.step(bad)
    expected = 0.5 * (params.suspension.damping_min_n_s_per_m
                      + params.suspension.damping_max_n_s_per_m)  # fmt: skip
    assert command.safe
    assert np.all(command.values == (expected if suspension == "semi_active" else 0.0))
    assert controller.step(readings(params, q=np.zeros(5))).safe
    assert not controller.step(readings(params)).safe


def test_active_commands_respect_rate_and_capacity(params):
    controller = SuspensionController("skyhook", gains_with(sky_damping_n_s_per_m=1e6))
    controller.reset(context(params, "active"))
    fast = readings(params, force=(0.0, 0.0, 9.81 + 500.0))  # a violent upward acceleration
    first = controller.step(fast).values
    assert np.all(np.abs(first) <= DEFAULT_GAINS.force_rate_limit_n_per_s * 0.004 + 1e-9)


def test_gains_set_while_running_apply_from_the_next_step(params):
    """The controller node sets gains live: the next command is the new gains', and a new rate
    limit holds from then on."""
    rng = np.random.default_rng(2)
    kept, changed = (SuspensionController("l_egh") for _ in "ab")
    for c in (kept, changed):
        c.reset(context(params, "active"))
    upright = np.array([0, 0, 9.81])
    sample = [readings(params, rate=rng.normal(0, 0.2, 3), force=upright + rng.normal(0, 2.0, 3))
              for _ in range(40)]  # fmt: skip
    for r in sample[:20]:
        np.testing.assert_array_equal(kept.step(r).values, changed.step(r).values)
    slower = DEFAULT_GAINS.replace(force_rate_limit_n_per_s=1e4)
    changed.gains = slower
    assert changed.gains is slower
    before = changed.step(sample[20]).values
    assert not np.array_equal(before, kept.step(sample[20]).values)
    for r in sample[21:]:
        after = changed.step(r).values
        assert np.all(np.abs(after - before) <= 1e4 * 0.004 * (1 + 1e-12))
        before = after


def test_gains_and_strategy_errors(params):
    with pytest.raises(InputError, match="outside"):
        DEFAULT_GAINS.replace(sky_damping_n_s_per_m=-1.0)
    with pytest.raises(InputError, match="unknown gain"):
        DEFAULT_GAINS.replace(sky=1.0)
    with pytest.raises(InputError, match="unknown strategy"):
        SuspensionController("fuzzy")
    with pytest.raises(InputError, match="needs a semi_active or active"):
        SuspensionController("egh").reset(context(params, "passive"))


def attitude_rms(result):
    rpy = result.timeseries["truth_chassis_rpy_rad"]
    return np.sqrt(np.mean((rpy[:, :2] - rpy[:, :2].mean(axis=0)) ** 2, axis=0))


TERRAINS = {
    "track": (lambda: load_test_track(), 0.5, 30.0),
    "class_f": (lambda: generate(Iso8608Spec(length_m=120.0, seed=7)), 6.0 / 3.6, 40.0),
}


@pytest.mark.slow
@pytest.mark.parametrize(
    ("terrain", "mode"), [("track", "semi_active"), ("track", "active"), ("class_f", "active")]
)
def test_levelling_reduces_pitch_and_roll(params, terrain, mode):
    make, speed, duration = TERRAINS[terrain]
    profile = make()
    runs = {
        s: Simulator().run(RunConfig(params, profile, speed, duration, mode, "point",
                                     controller=SuspensionController(s), record=True))
        for s in ("egh", "l_egh")
    }  # fmt: skip
    assert all(r.status == "finished" for r in runs.values())
    roll_egh, pitch_egh = attitude_rms(runs["egh"])
    roll_l, pitch_l = attitude_rms(runs["l_egh"])
    assert roll_l < roll_egh and pitch_l < pitch_egh


@pytest.mark.slow
@pytest.mark.parametrize("terrain", sorted(TERRAINS))
def test_active_l_egh_beats_passive_in_a_v(params, terrain):
    make, speed, duration = TERRAINS[terrain]
    profile = make()
    active = Simulator().run(RunConfig(params, profile, speed, duration, "active", "point",
                                       controller=SuspensionController("l_egh")))  # fmt: skip
    passive = Simulator().run(RunConfig(params, profile, speed, duration, "passive", "point"))
    assert active.report["a_v"] < passive.report["a_v"]


@pytest.mark.slow
def test_recorded_controller_run_is_reproduced_from_its_bag(tmp_path):
    from xt28_cli.main import main
    from xt28_control.regression import check_controller

    out = tmp_path / "run"
    args = ["simulate", "--terrain", "track", "--speed", "0.5", "--duration", "4",
            "--suspension", "active", "--controller", "l_egh", "--no-timeseries",
            "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    check = check_controller(out / "bag")
    assert check["commands"] == 999 and check["reproduced"]
    assert check["max_relative_difference"] <= 1e-9
    changed = check_controller(out / "bag", gains={"sky_damping_n_s_per_m": 10e3})
    assert not changed["reproduced"]  # the check sees a different controller
    assert main(["replay", str(out / "bag"), "--check-controller"]) == 0
    passive = tmp_path / "passive"
    assert (
        main([*args[:7], "--suspension", "passive", "--no-timeseries", "--out", str(passive)]) == 0
    )
    with pytest.raises(InputError, match="no controller commands"):
        check_controller(passive / "bag")
    assert main(["replay", str(passive / "bag"), "--check-controller"]) == 2


@pytest.mark.ros
def test_the_node_and_the_bag_check_read_the_machine_s_sensors_alike():
    """One conversion of the chassis IMU and the arm joint states: the controller node's (rclpy
    messages, joints by name in any order) and the bag check's give the same readings; what the
    machine does not measure (seat IMU, wheel speeds) is NaN, and a joint missing makes the arm
    readings NaN (the estimator refuses them)."""
    from geometry_msgs.msg import Quaternion, Vector3
    from sensor_msgs.msg import Imu, JointState

    from xt28_common.topics import joint_names
    from xt28_control.ros.controller_node import readings_from

    arm_joints = joint_names("arm", ("fl", "fr", "ml", "mr", "rl", "rr"))
    from xt28_sim.model.signals import machine_readings

    q, rate = [0.01 * k for k in range(6)], [0.1 * k for k in range(6)]
    imu = Imu(orientation=Quaternion(x=0.0, y=0.1, z=0.0, w=0.995),
              angular_velocity=Vector3(x=0.1, y=0.2, z=0.3),
              linear_acceleration=Vector3(x=0.5, y=-0.2, z=9.8))  # fmt: skip
    order = [3, 0, 5, 1, 4, 2]
    arms = JointState(
        name=[arm_joints[i] for i in order], position=[q[i] for i in order],
        velocity=[rate[i] for i in order],
    )  # fmt: skip
    arms.header.stamp.sec, arms.header.stamp.nanosec = 12, 500_000_000
    node = readings_from(imu, arms, arm_joints)
    bag = machine_readings(12.5, [0.5, -0.2, 9.8], [0.1, 0.2, 0.3], [0.0, 0.1, 0.0, 0.995],
                           q, rate)  # fmt: skip
    for field in dataclasses.fields(SensorReadings):
        np.testing.assert_array_equal(getattr(node, field.name), getattr(bag, field.name))
    assert np.isnan(node.seat_specific_force_m_s2).all() and np.isnan(node.wheel_speed_rad_s).all()
    assert np.isnan(node.cylinder_force_n).all()  # not the arms' (cylinders/joint_states)
    arms.name = [*arms.name[:5], "arm_xx"]
    assert np.isnan(readings_from(imu, arms, arm_joints).arm_angle_rad).all()


class _Controls:
    """An observer that keeps its run's blocks' control steps: the steps read, the commands."""

    def __init__(self):
        self.steps, self.commands, self.blocks = [], [], []

    def start(self, session, commanded):
        pass

    def on_block(self, block):
        self.blocks.append(block.first_step)
        self.steps.append(block.controls.read_steps)
        self.commands.append(block.controls.commands)

    def close(self, status):
        pass


@pytest.mark.parametrize(("suspension", "strategy"), [("semi_active", "l_egh"),
                                                      ("active", "egh")])  # fmt: skip
def test_the_controller_in_the_compiled_loop_commands_as_it_does_from_python(
    params, monkeypatch, suspension, strategy
):
    """A controller stepped inside the compiled loop and the same controller called from Python
    each control period: the same commands, states, metrics and end states, to the bit."""
    from xt28_sim.run.runner import RunSession

    def run(in_loop: bool):
        if not in_loop:
            monkeypatch.setattr(RunSession, "control_loop", lambda self, controller: None)
        config = RunConfig(params, load_test_track(), 0.5, 6.0, suspension, "point",
                           controller=SuspensionController(strategy), record=True)  # fmt: skip
        seen = _Controls()
        result = Simulator().run(config, seen)
        monkeypatch.undo()
        return result, seen

    (compiled, in_loop), (python, from_python) = run(True), run(False)
    steps = np.concatenate(in_loop.steps)
    np.testing.assert_array_equal(steps, np.arange(1, 2998, 2))  # every 4 ms, from the first
    assert in_loop.blocks == from_python.blocks
    np.testing.assert_array_equal(steps, np.concatenate(from_python.steps))
    np.testing.assert_array_equal(np.concatenate(in_loop.commands),
                                  np.concatenate(from_python.commands))  # fmt: skip
    record_a, record_b = compiled.record(), python.record()
    for volatile in ("wall_time_s", "compile_time_s"):
        record_a.pop(volatile), record_b.pop(volatile)
    assert record_a == record_b
    for name, series in compiled.timeseries.items():
        np.testing.assert_array_equal(series, python.timeseries[name], name)
