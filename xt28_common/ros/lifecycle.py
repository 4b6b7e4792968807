"""A lifecycle node that refuses a transition its current state does not have, and stays up.

rclpy's lifecycle node (Jazzy's 7.1.x, the pinned one) hands a `~/change_state` request for a
transition that is not valid in the current state straight to rcl, whose error escapes the
service callback and ends the process (ros2/rclpy#1209; fixed upstream by ros2/rclpy#1319, not
in Jazzy's releases on PyPI). `GuardedLifecycleNode` checks each request against the current
state's transitions first: an invalid one is answered `success: false`, with the reason in the
log, and the node stays in its state. The same check guards the `trigger_*` methods.
"""

from __future__ import annotations

from lifecycle_msgs.srv import ChangeState
from rclpy.lifecycle import Node as LifecycleNode
from rclpy.lifecycle import TransitionCallbackReturn


class GuardedLifecycleNode(LifecycleNode):
    """`rclpy.lifecycle.Node` with invalid transitions refused instead of raised."""

    def __init__(self, node_name: str, **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        service = getattr(self, "_service_change_state", None)  # None: no communication interface
        if service is not None:
            handle = service.callback

            def on_change_state(request: ChangeState.Request, response: ChangeState.Response):
                transition = request.transition
                if self.transition_refusal(transition.id, transition.label) is not None:
                    response.success = False
                    return response
                return handle(request, response)

            service.callback = on_change_state

    def transition_refusal(self, transition_id: int, label: str = "") -> str | None:
        """Why the transition (by `label` if given, else by id) cannot start from the current
        state, logged as a warning; None if it can."""
        _, state = self._state_machine.current_state
        valid = [(t[0], t[1]) for t in self._state_machine.available_transitions]
        if any((label == name) if label else (transition_id == tid) for tid, name in valid):
            return None
        asked = f"{label!r}" if label else f"transition {transition_id}"
        names = ", ".join(f"{name} ({tid})" for tid, name in valid) or "none"
        reason = (
            f"lifecycle request refused: {asked} is not a transition of state {state!r} "
            f"(valid there: {names})"
        )
        self.get_logger().warning(reason)
        return reason

    def _guarded(self, label: str, trigger) -> TransitionCallbackReturn:
        if self.transition_refusal(0, label) is not None:
            return TransitionCallbackReturn.FAILURE
        return trigger()

    def trigger_configure(self) -> TransitionCallbackReturn:
        return self._guarded("configure", super().trigger_configure)

    def trigger_cleanup(self) -> TransitionCallbackReturn:
        return self._guarded("cleanup", super().trigger_cleanup)

    def trigger_activate(self) -> TransitionCallbackReturn:
        return self._guarded("activate", super().trigger_activate)

    def trigger_deactivate(self) -> TransitionCallbackReturn:
        return self._guarded("deactivate", super().trigger_deactivate)

    def trigger_shutdown(self) -> TransitionCallbackReturn:
        return self._guarded("shutdown", super().trigger_shutdown)
