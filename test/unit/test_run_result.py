"""A run's result: each end-state field listed once (`record` follows the dataclass), the status
an enum that goes out as its plain name."""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from xt28_sim.run.run_status import RunStatus
from xt28_sim.run.runner import NOT_RECORDED, RunResult


def test_the_record_is_the_report_and_every_end_state_field_in_order():
    result = RunResult(status=RunStatus.TIPPED_OVER, sim_time_s=2.0, wall_time_s=0.1,
                       bump_stop_contacts=3, wheel_lift_offs=1, report={"a_v": 0.5},
                       static_wheel_load_n=np.zeros(6))  # fmt: skip
    record = result.record()
    fields = [f.name for f in dataclasses.fields(RunResult) if f.name not in NOT_RECORDED]
    assert list(record) == ["a_v", *fields]
    assert type(record["status"]) is str and record["status"] == "tipped_over"
    assert json.loads(json.dumps(record))["status"] == "tipped_over"


def test_a_status_compares_and_formats_as_its_name():
    assert RunStatus.FINISHED == "finished" and f"{RunStatus.DEGRADED}" == "degraded"
    assert {s.value for s in RunStatus} == {
        "finished", "degraded", "tipped_over", "unstable", "failed", "interrupted",
    }  # fmt: skip
