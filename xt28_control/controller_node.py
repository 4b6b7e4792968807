"""`controller_node`: the XT28 suspension controller as a ROS 2 lifecycle node (HIL-ready).

A thin wrapper: the control law is `SuspensionController`, the safety logic `Supervisor`; this
module turns messages into `SensorReadings` and decisions into messages. The topic contract is
docs/interfaces.md. Lifecycle: `configure` reads the parameters and creates the topics,
`activate` starts commanding, `deactivate` sends the safe command and stops, an error latches
the safe state (cleared by `~/reset`).

Time: by default the node commands from its own timer at `rate_hz`, as on the machine (on the
wall clock, or on /clock with `use_sim_time`). With `lockstep` it answers each sensor step at
once (co-simulation with the simulator node) and its timer only sends the safe command when the
watchdog or a latch calls for it.
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, ParameterDescriptor, SetParametersResult
from rclpy.lifecycle import Node as LifecycleNode
from rclpy.lifecycle import State, TransitionCallbackReturn
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.time import Time
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from xt28_control.controller import SuspensionController
from xt28_control.gains import DEFAULT_GAINS, MODES, STRATEGIES, ControlGains
from xt28_control.supervisor import Decision, Supervisor
from xt28_metrics.errors import InputError
from xt28_metrics.ros_spin import run_node
from xt28_sim.controller import ControllerContext
from xt28_sim.geometry import CORNERS, Geometry
from xt28_sim.params import load_params
from xt28_sim.sensors import SensorReadings

ARM_JOINTS = [f"arm_{c}" for c in CORNERS]
CYLINDERS = [f"cylinder_{c}" for c in CORNERS]
SENSOR_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
LATCHED_QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)
GAIN_NAMES = [f.name for f in dataclasses.fields(ControlGains)]
NAN3 = np.full(3, math.nan)


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _stamp(header) -> tuple[int, int]:
    return header.stamp.sec, header.stamp.nanosec


def readings_from(imu: Imu, arms: JointState) -> SensorReadings:
    """SensorReadings from the chassis IMU and the arm joint states (what the law uses)."""
    order = [arms.name.index(n) if n in arms.name else -1 for n in ARM_JOINTS]

    def pick(values) -> np.ndarray:
        if -1 in order or len(values) != len(arms.name):
            return np.full(len(arms.name), math.nan)  # refused by the estimator (wrong size)
        return np.array([values[i] for i in order], dtype=float)

    six = np.full(6, math.nan)
    o, w, a = imu.orientation, imu.angular_velocity, imu.linear_acceleration
    return SensorReadings(
        t_s=_seconds(arms.header.stamp),
        seat_specific_force_m_s2=NAN3,
        seat_angular_rate_rad_s=NAN3,
        seat_orientation_xyzw=np.full(4, math.nan),
        chassis_specific_force_m_s2=np.array([a.x, a.y, a.z]),
        chassis_angular_rate_rad_s=np.array([w.x, w.y, w.z]),
        chassis_orientation_xyzw=np.array([o.x, o.y, o.z, o.w]),
        arm_angle_rad=pick(arms.position),
        arm_rate_rad_s=pick(arms.velocity),
        cylinder_force_n=six,
        wheel_speed_rad_s=six,
    )


class ControllerNode(LifecycleNode):
    def __init__(self, **kwargs) -> None:
        super().__init__("xt28_controller", **kwargs)
        text = ParameterDescriptor
        self.declare_parameter("strategy", "l_egh", text(description=f"one of {STRATEGIES}"))
        self.declare_parameter("mode", "semi_active", text(description=f"one of {MODES}"))
        self.declare_parameter("rate_hz", 250.0, _ranged("control rate, Hz", 1.0, 2000.0))
        self.declare_parameter("watchdog_s", 0.004, _ranged("largest sensor age, s", 1e-4, 10.0))
        self.declare_parameter(
            "machine_params", "", text(description="machine YAML ('' = shipped)")
        )
        self.declare_parameter(
            "overrides", [""], text(description="machine parameter overrides KEY=VALUE")
        )
        lockstep_doc = "answer each sensor step at once (co-simulation) instead of on the timer"
        self.declare_parameter("lockstep", False, text(description=lockstep_doc))
        for f in dataclasses.fields(ControlGains):
            self.declare_parameter(
                f"gains.{f.name}",
                float(getattr(DEFAULT_GAINS, f.name)),
                _ranged(f.metadata["doc"], f.metadata["low"], f.metadata["high"]),
            )
        self.add_on_set_parameters_callback(self._check_parameters)
        self.supervisor: Supervisor | None = None
        self.imu: Imu | None = None
        self._waiting_arms: JointState | None = None
        self.active = False
        self._last_status = None
        self._handles: list = []

    # -- parameters ----------------------------------------------------------------------------

    def _settings(self, overrides: dict | None = None) -> dict:
        names = ["strategy", "mode", "rate_hz", "watchdog_s", "machine_params", "lockstep"]
        names += ["overrides"]
        names += [f"gains.{n}" for n in GAIN_NAMES]
        values = {n: self.get_parameter(n).value for n in names} | (overrides or {})
        gains = DEFAULT_GAINS.replace(**{n: float(values[f"gains.{n}"]) for n in GAIN_NAMES})
        if values["strategy"] not in STRATEGIES:
            raise InputError(f"strategy must be one of {STRATEGIES}, got {values['strategy']!r}")
        if values["mode"] not in MODES:
            raise InputError(f"mode must be one of {MODES}, got {values['mode']!r}")
        if not 1.0 <= float(values["rate_hz"]) <= 2000.0:
            raise InputError(f"rate_hz must be in [1, 2000], got {values['rate_hz']}")
        if not 0.0 < float(values["watchdog_s"]) <= 10.0:
            raise InputError(f"watchdog_s must be in (0, 10], got {values['watchdog_s']}")
        return values | {"gains": gains}

    def _check_parameters(self, parameters) -> SetParametersResult:
        try:
            settings = self._settings({p.name: p.value for p in parameters})
            if self.supervisor is not None:
                self._build(settings)  # a bad machine file or override is refused here
        except (InputError, TypeError, ValueError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _build(self, settings: dict) -> None:
        overrides = [o for o in settings["overrides"] if o]
        params = load_params(settings["machine_params"] or None, overrides)
        geometry = Geometry(params)
        controller = SuspensionController(settings["strategy"], settings["gains"])
        period = 1.0 / float(settings["rate_hz"])
        controller.reset(ControllerContext(settings["mode"], period, params, geometry,
                                           geometry.static_state()))  # fmt: skip
        latched = self.supervisor.latched if self.supervisor else None
        self.supervisor = Supervisor(controller, float(settings["watchdog_s"]))
        self.supervisor.latched = latched
        self.mode = settings["mode"]

    # -- lifecycle ----------------------------------------------------------------------------

    def on_configure(self, state: State) -> TransitionCallbackReturn:
        try:
            settings = self._settings()
            self._build(settings)
        except InputError as exc:
            self.get_logger().error(f"configure refused: {exc}")
            return TransitionCallbackReturn.FAILURE
        self.damping_pub = self.create_lifecycle_publisher(
            JointState, "cylinders/damping_command", SENSOR_QOS
        )
        self.force_pub = self.create_lifecycle_publisher(
            JointState, "cylinders/force_command", SENSOR_QOS
        )
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self._handles = [
            self.create_subscription(Imu, "chassis/imu", self._on_imu, SENSOR_QOS),
            self.create_subscription(JointState, "arms/joint_states", self._on_arms, SENSOR_QOS),
            self.create_subscription(Bool, "estop", self._on_estop, LATCHED_QOS),
            self.create_service(Trigger, "~/reset", self._on_reset),
        ]
        self.timer = self.create_timer(1.0 / float(settings["rate_hz"]), self._tick)
        self.timer.cancel()
        return super().on_configure(state)

    def on_activate(self, state: State) -> TransitionCallbackReturn:
        result = super().on_activate(state)
        self.active = True
        self.timer.reset()
        return result

    def on_deactivate(self, state: State) -> TransitionCallbackReturn:
        self.timer.cancel()
        self._publish(Decision(self.supervisor.controller.safe_command(), 0, "deactivated", None))
        self.active = False
        return super().on_deactivate(state)

    def on_cleanup(self, state: State) -> TransitionCallbackReturn:
        self._teardown()
        return super().on_cleanup(state)

    def on_shutdown(self, state: State) -> TransitionCallbackReturn:
        self._teardown()
        return super().on_shutdown(state)

    def on_error(self, state: State) -> TransitionCallbackReturn:
        if self.supervisor is not None:
            self.supervisor.fault("lifecycle error")
        return TransitionCallbackReturn.SUCCESS

    def _teardown(self) -> None:
        self.active = False
        if getattr(self, "timer", None) is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        for handle in self._handles:
            if hasattr(handle, "srv_type"):
                self.destroy_service(handle)
            else:
                self.destroy_subscription(handle)
        self._handles = []

    # -- data and commands --------------------------------------------------------------------

    def _now_s(self) -> float:
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_imu(self, message: Imu) -> None:
        self.imu = message
        waiting = self._waiting_arms
        if waiting is not None and _stamp(waiting.header) == _stamp(message.header):
            self._waiting_arms = None
            self._use(waiting)

    def _on_arms(self, message: JointState) -> None:
        """Lockstep pairs the arms with the IMU sample of the same stamp (the two topics may
        arrive in either order between processes); on the timer the latest IMU serves."""
        lockstep = self.get_parameter("lockstep").value
        if lockstep and (self.imu is None or _stamp(self.imu.header) != _stamp(message.header)):
            self._waiting_arms = message  # its IMU sample is still on the way
            return
        if self.imu is not None:
            self._use(message)

    def _use(self, arms: JointState) -> None:
        self.supervisor.sensors(readings_from(self.imu, arms))
        if self.active and self.get_parameter("lockstep").value:
            self._publish(self.supervisor.command(self._now_s()))  # answer this step

    def _on_estop(self, message: Bool) -> None:
        self.supervisor.estop(bool(message.data))
        if message.data and self.active:
            self._publish(self.supervisor.command(self._now_s()))

    def _on_reset(self, request, response):
        response.success, response.message = self.supervisor.reset()
        return response

    def _tick(self) -> None:
        decision = self.supervisor.command(self._now_s())
        if decision.level != 0 or not self.get_parameter("lockstep").value:
            self._publish(decision)

    def _publish(self, decision: Decision) -> None:
        if self.supervisor.controller.strategy == "passive" and decision.level == 0:
            return
        zeros = [0.0] * len(CYLINDERS)  # unused, filled: some bag decoders need full arrays
        command = JointState(
            name=CYLINDERS, position=zeros, velocity=zeros,
            effort=[float(v) for v in decision.command],
        )  # fmt: skip
        if decision.stamp_s is not None:
            command.header.stamp = Time(nanoseconds=round(decision.stamp_s * 1e9)).to_msg()
        else:
            command.header.stamp = self.get_clock().now().to_msg()
        (self.damping_pub if self.mode == "semi_active" else self.force_pub).publish(command)
        status = (decision.level, decision.message.split(":")[0])
        if status != self._last_status:
            self._last_status = status
            self._diagnose(decision)

    def _diagnose(self, decision: Decision) -> None:
        report = DiagnosticArray()
        report.header.stamp = self.get_clock().now().to_msg()
        report.status = [
            DiagnosticStatus(
                level=bytes([decision.level]),
                name="xt28 controller",
                message=decision.message,
                hardware_id="xt28",
                values=[KeyValue(key="mode", value=self.mode)],
            )
        ]
        self.diagnostics_pub.publish(report)


def _ranged(description: str, low: float, high: float) -> ParameterDescriptor:
    return ParameterDescriptor(
        description=description,
        floating_point_range=[FloatingPointRange(from_value=low, to_value=high)],
    )


def main(args: list[str] | None = None) -> int:
    return run_node(ControllerNode, args)


if __name__ == "__main__":
    sys.exit(main())
