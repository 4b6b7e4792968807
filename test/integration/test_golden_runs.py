"""The golden runs rerun: a_v, VDV, Nt and the chassis' roll and pitch of each scenario of
test/data/golden_runs.yaml, the values docs/control.md and docs/validation.md quote."""

import pytest
from golden import KEYS, golden, measure

GOLDEN = golden()


@pytest.mark.slow
@pytest.mark.parametrize("name", list(GOLDEN["runs"]))
def test_a_golden_run_gives_its_values(name):
    run = GOLDEN["runs"][name]
    measured = measure(run)
    for key in KEYS:
        assert measured[key] == pytest.approx(run[key], rel=GOLDEN["rtol"]), key
