"""Commands that answer sensor readings in real time, counted by their arrival: each control
step's readings are answered by the first command that comes in after them; a second command
before the next step's readings is a late answer to an earlier step; a step that no command
answers is missing. A command carries no stamp (std_msgs/Float64MultiArray, as
forward_command_controller takes it), so arrival is all there is to go by. The simulator counts
a controller's answers so in real time, and `xt28 timing` counts the controller node's."""

from __future__ import annotations


class AnswerCount:
    def __init__(self) -> None:
        self.steps = 0
        """Control steps whose readings went out."""
        self.on_time = 0
        self.late = 0
        self._sent: set[int] = set()
        self._answered: set[int] = set()
        self._latest: int | None = None

    def readings_sent(self, stamp_ns: int) -> None:
        """A control step's readings (stamped `stamp_ns`) went out: their answer is due before
        the next step's."""
        self._sent.add(stamp_ns)
        self._latest = stamp_ns
        self.steps += 1

    def answer(self) -> None:
        """A command came in: the answer to the latest readings or, if they have one, a late
        answer to an earlier step (before any readings it answers nothing)."""
        if self._latest is None:
            return
        if self._latest in self._answered:
            self.late += 1
        else:
            self._answered.add(self._latest)
            self.on_time += 1

    @property
    def missing(self) -> int:
        """Steps (by their stamps) that no command answered."""
        return len(self._sent) - len(self._answered)
