"""How a run ends: what metrics.json's `status`, the simulator node's result and a bag say."""

from __future__ import annotations

from enum import StrEnum


class RunStatus(StrEnum):
    FINISHED = "finished"
    DEGRADED = "degraded"
    """In the node graph: commands were refused, limited, or too many came late or not at all."""
    TIPPED_OVER = "tipped_over"
    UNSTABLE = "unstable"
    """A NaN, or a body faster than `limits.unstable_speed_m_s`."""
    FAILED = "failed"
    """A lockstep command that did not come, or an error in the run."""
    INTERRUPTED = "interrupted"
    """Stopped by SIGINT or SIGTERM: what ran is kept."""
