"""`controller_node`: the XT28 suspension controller as a ROS 2 lifecycle node (HIL-ready).

A thin wrapper: the control law is `SuspensionController`, the safety logic `Supervisor`; this
module turns messages into `SensorReadings` and decisions into messages. The topic contract is
docs/interfaces.md. Lifecycle: `configure` reads the parameters and creates the topics,
`activate` starts commanding, `deactivate` sends the safe command and stops, an error latches
the safe state (cleared by `~/reset`).

Time: by default the node commands from its own timer at `rate_hz`, as on the machine (on the
wall clock, or on /clock with `use_sim_time`). With `lockstep` it answers each sensor step at
once (co-simulation with the simulator node) and its timer only sends the safe command when the
watchdog or a latch calls for it. The watchdog's default, five control periods, rides out the
jitter of sensors from another process; the safe command follows within `watchdog_s` plus one
period of the sensors stopping.

Parameters: the gains and `watchdog_s` may change at any time and apply at the next step; the
others shape the controller and are refused while it is active (deactivate first). /diagnostics
goes out every `diagnostics_period_s` with the worst state of the period and its counts, and at
once when the e-stop or a fault latches.

Topics (created at configure): subscribes chassis/imu, arms/joint_states, estop (latched);
publishes cylinders/damping_command (semi_active) or cylinders/force_command (active),
/diagnostics. Service: ~/reset. Contract: docs/interfaces.md.
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import SetParametersResult
from rclpy.lifecycle import Node as LifecycleNode
from rclpy.lifecycle import State, TransitionCallbackReturn
from rclpy.time import Time
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Bool
from std_srvs.srv import Trigger

from xt28_control.controller import SuspensionController
from xt28_control.gains import DEFAULT_GAINS, ControlGains
from xt28_control.laws import STRATEGIES
from xt28_control.supervisor import Decision, Supervisor
from xt28_metrics.errors import InputError
from xt28_sim.model import topics
from xt28_sim.model.commands import COMMANDED
from xt28_sim.model.controller_interface import ControllerContext
from xt28_sim.model.geometry import Geometry
from xt28_sim.model.params import load_params
from xt28_sim.model.ranges import Range, range_of
from xt28_sim.model.signals import SensorReadings, machine_readings
from xt28_sim.ros.contract import lifecycle_publisher, publisher, subscription
from xt28_sim.ros.node_main import run_node
from xt28_sim.ros.parameters import accept_integers_for_doubles, declare

GAIN_NAMES = [f.name for f in dataclasses.fields(ControlGains)]
LIVE = {"watchdog_s", *(f"gains.{n}" for n in GAIN_NAMES if n != "highpass_hz")}
"""What may change while active (the estimator's high-pass is built at configure)."""
RATE_HZ = Range(1.0, 2000.0, "control rate, Hz")
WATCHDOG_S = Range(
    1e-4, 10.0, "largest sensor age before the safe command, s (default five control periods)"
)
DIAGNOSTICS_PERIOD_S = Range(0.01, 60.0, "/diagnostics period, s")
WATCHDOG_PERIODS = 5.0
"""The watchdog's default in control periods: sensor jitter between processes stays far below."""


def _seconds(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def _stamp(header) -> tuple[int, int]:
    return header.stamp.sec, header.stamp.nanosec


def readings_from(imu: Imu, arms: JointState) -> SensorReadings:
    """SensorReadings from the chassis IMU and the arm joint states (what the law uses)."""
    order = [arms.name.index(n) if n in arms.name else -1 for n in topics.ARM_JOINTS]

    def pick(values) -> np.ndarray:
        if -1 in order or len(values) != len(arms.name):
            return np.full(len(arms.name), math.nan)  # refused by the estimator (wrong size)
        return np.array([values[i] for i in order], dtype=float)

    o, w, a = imu.orientation, imu.angular_velocity, imu.linear_acceleration
    return machine_readings(_seconds(arms.header.stamp), [a.x, a.y, a.z], [w.x, w.y, w.z],
                            [o.x, o.y, o.z, o.w], pick(arms.position), pick(arms.velocity),
                            pick(arms.effort))  # fmt: skip


class ControllerNode(LifecycleNode):
    def __init__(self, **kwargs) -> None:
        super().__init__("xt28_controller", **kwargs)
        declare(self, "strategy", "l_egh", f"one of {STRATEGIES}")
        if "mode" in self._parameter_overrides:  # its name before 0.2: refuse, never ignore
            raise InputError("the controller node's parameter 'mode' is now 'suspension' (the "
                             "suspension it commands): rename it in the params file")  # fmt: skip
        declare(
            self, "suspension", "semi_active", f"the suspension it commands, one of {COMMANDED}"
        )
        rate = declare(self, "rate_hz", 250.0, RATE_HZ)
        declare(self, "watchdog_s", WATCHDOG_PERIODS / rate, WATCHDOG_S)
        declare(self, "machine_params", "", "machine YAML ('' = shipped)")
        declare(self, "overrides", [""], "machine parameter overrides KEY=VALUE")
        lockstep_doc = "answer each sensor step at once (co-simulation) instead of on the timer"
        declare(self, "lockstep", False, lockstep_doc)
        declare(self, "diagnostics_period_s", 1.0, DIAGNOSTICS_PERIOD_S)
        for f in dataclasses.fields(ControlGains):
            declare(self, f"gains.{f.name}", float(getattr(DEFAULT_GAINS, f.name)), range_of(f))
        accept_integers_for_doubles(self)
        self.add_on_set_parameters_callback(self._check_parameters)
        self.add_post_set_parameters_callback(self._apply_parameters)
        self.supervisor: Supervisor | None = None
        self.imu: Imu | None = None
        self._waiting_arms: JointState | None = None
        self.active = False
        self._period_worst: Decision | None = None
        self._counts = {"commands": 0, "safe_commands": 0}
        self._handles: list = []

    # -- parameters ----------------------------------------------------------------------------

    def _settings(self, overrides: dict | None = None) -> dict:
        names = ["strategy", "suspension", "rate_hz", "watchdog_s", "machine_params", "lockstep"]
        names += ["overrides"]
        names += [f"gains.{n}" for n in GAIN_NAMES]
        values = {n: self.get_parameter(n).value for n in names} | (overrides or {})
        gains = DEFAULT_GAINS.replace(**{n: float(values[f"gains.{n}"]) for n in GAIN_NAMES})
        if values["strategy"] not in STRATEGIES:
            raise InputError(f"strategy must be one of {STRATEGIES}, got {values['strategy']!r}")
        if values["suspension"] not in COMMANDED:
            raise InputError(f"suspension must be one of {COMMANDED}, got {values['suspension']!r}")
        RATE_HZ.check("rate_hz", values["rate_hz"])
        WATCHDOG_S.check("watchdog_s", values["watchdog_s"])
        return values | {"gains": gains}

    def _check_parameters(self, parameters) -> SetParametersResult:
        fixed = sorted(p.name for p in parameters if p.name not in LIVE and p.name != "use_sim_time"
                       and p.name != "diagnostics_period_s")  # fmt: skip
        if self.active and fixed:
            return SetParametersResult(
                successful=False,
                reason=f"{', '.join(fixed)} cannot change while the controller is active "
                "(deactivate it first; gains and watchdog_s may change live)",
            )
        try:
            settings = self._settings({p.name: p.value for p in parameters})
            if self.supervisor is not None and not self.active:
                load_params(settings["machine_params"] or None,
                            [o for o in settings["overrides"] if o])  # fmt: skip
        except (InputError, TypeError, ValueError) as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply_parameters(self, parameters) -> None:
        """Accepted changes take effect: live ones at once, the rest in a configured node's
        rebuilt controller (it commands only once active)."""
        if self.supervisor is None:
            return  # read at configure
        settings = self._settings()
        if self.active:
            self.supervisor.watchdog_s = float(settings["watchdog_s"])
            self.supervisor.controller.gains = settings["gains"]
        else:
            self._build(settings)

    def _build(self, settings: dict) -> None:
        overrides = [o for o in settings["overrides"] if o]
        params = load_params(settings["machine_params"] or None, overrides)
        geometry = Geometry(params)
        controller = SuspensionController(settings["strategy"], settings["gains"])
        period = 1.0 / float(settings["rate_hz"])
        controller.reset(ControllerContext(settings["suspension"], period, params, geometry,
                                           geometry.static_state()))  # fmt: skip
        latched = self.supervisor.latched if self.supervisor else None
        self.supervisor = Supervisor(controller, float(settings["watchdog_s"]))
        self.supervisor.latched = latched
        self.suspension = settings["suspension"]

    # -- lifecycle ----------------------------------------------------------------------------

    def on_configure(self, state: State) -> TransitionCallbackReturn:
        try:
            settings = self._settings()
            self._build(settings)
        except InputError as exc:
            self.get_logger().error(f"configure refused: {exc}")
            return TransitionCallbackReturn.FAILURE
        self.damping_pub = lifecycle_publisher(self, topics.DAMPING_COMMAND)
        self.force_pub = lifecycle_publisher(self, topics.FORCE_COMMAND)
        self.diagnostics_pub = publisher(self, topics.DIAGNOSTICS)
        self._handles = [
            subscription(self, topics.CHASSIS_IMU, self._on_imu),
            subscription(self, topics.ARM_STATES, self._on_arms),
            subscription(self, topics.ESTOP, self._on_estop),
            self.create_service(Trigger, "~/reset", self._on_reset),
        ]
        self.timer = None  # made at activate, at the rate_hz of then
        period = float(self.get_parameter("diagnostics_period_s").value)
        self.diagnostics_timer = self.create_timer(period, self._diagnose)
        return super().on_configure(state)

    def on_activate(self, state: State) -> TransitionCallbackReturn:
        result = super().on_activate(state)
        self.active = True
        self.timer = self.create_timer(1.0 / float(self.get_parameter("rate_hz").value), self._tick)
        return result

    def on_deactivate(self, state: State) -> TransitionCallbackReturn:
        self.destroy_timer(self.timer)
        self.timer = None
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
        for name in ("timer", "diagnostics_timer"):
            if getattr(self, name, None) is not None:
                self.destroy_timer(getattr(self, name))
                setattr(self, name, None)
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
        zeros = [0.0] * len(
            topics.CYLINDER_JOINTS
        )  # unused, filled: some bag decoders need full arrays
        command = JointState(
            name=topics.CYLINDER_JOINTS, position=zeros, velocity=zeros,
            effort=[float(v) for v in decision.command],
        )  # fmt: skip
        if decision.stamp_s is not None:
            command.header.stamp = Time(nanoseconds=round(decision.stamp_s * 1e9)).to_msg()
        else:
            command.header.stamp = self.get_clock().now().to_msg()
        (self.damping_pub if self.suspension == "semi_active" else self.force_pub).publish(command)
        self._counts["commands"] += 1
        self._counts["safe_commands"] += decision.level != 0
        worst = self._period_worst
        if worst is None or decision.level >= worst.level:
            self._period_worst = decision
        if decision.level == 2 and (worst is None or worst.level < 2):
            self._diagnose()  # a latch shows at once, not a period later

    def _diagnose(self) -> None:
        """The period's worst state and its counts (steady rate, so flapping cannot flood)."""
        decision = self._period_worst or Decision(np.zeros(6), 0, "idle", None)
        if not self.active and self._period_worst is None:
            decision = Decision(np.zeros(6), 0, "inactive", None)
        values = {"suspension": self.suspension, "strategy": self.supervisor.controller.strategy,
                  **{k: str(v) for k, v in self._counts.items()}}  # fmt: skip
        report = DiagnosticArray()
        report.header.stamp = self.get_clock().now().to_msg()
        report.status = [
            DiagnosticStatus(
                level=bytes([decision.level]),
                name=f"{self.get_fully_qualified_name()}: xt28 controller",
                message=decision.message,
                hardware_id="xt28",
                values=[KeyValue(key=k, value=v) for k, v in values.items()],
            )
        ]
        self.diagnostics_pub.publish(report)
        self._period_worst = None
        self._counts = dict.fromkeys(self._counts, 0)


def main(args: list[str] | None = None) -> int:
    return run_node(ControllerNode, args)


if __name__ == "__main__":
    sys.exit(main())
