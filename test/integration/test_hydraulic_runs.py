"""The hydraulic suspensions in whole runs: they finish on the track, the active one under the
paper's L-EGH controller unchanged (its commands through its valves), and each reports its
circuits' power and energy."""

import pytest

from xt28_control.controller import REALISERS, SuspensionController
from xt28_sim.model.params import load_params
from xt28_sim.model.suspension_kinds import SEMI_ACTIVE, SEMI_ACTIVE_HYDRAULIC
from xt28_sim.run.runner import RunConfig, Simulator
from xt28_sim.terrain.test_track import load_test_track

PARAMS = load_params()


def run(suspension: str, controller=None):
    config = RunConfig(PARAMS, load_test_track(), 0.5, 8.0, suspension, controller=controller)
    return Simulator().run(config).record()


def test_the_semi_active_hydraulic_machine_runs_and_takes_the_semi_active_commands():
    """Its run reports heat and no supply; its controller is the semi-active one's (the same
    realisation of the damping command: the valve is the plant's), so EGH and L-EGH drive it
    unchanged (their runs: bench/hydraulic_kinds.py; each is a cold compile in a fresh
    checkout, so the suite runs the active hydraulic one only)."""
    report = run("semi_active_hydraulic")
    assert report["status"] == "finished"
    h = report["hydraulics"]
    assert h["dissipated_power_mean_w"] > 0.0
    assert h["supply_power_mean_w"] == 0.0 and h["supply_energy_per_100m_kj"] == 0.0
    realiser = REALISERS[SEMI_ACTIVE_HYDRAULIC]
    assert realiser.data(PARAMS, 1.0) == REALISERS[SEMI_ACTIVE].data(PARAMS, 1.0)
    assert type(realiser).rate_limit is type(REALISERS[SEMI_ACTIVE]).rate_limit


def test_a_hydropneumatic_run_reports_its_heat_and_a_linear_one_none():
    report = run("hydropneumatic")
    assert report["status"] == "finished"
    assert report["hydraulics"]["dissipated_power_mean_w"] > 0.0
    assert run("passive")["hydraulics"] is None


def test_the_active_hydraulic_machine_rides_under_the_papers_controllers_and_costs_power():
    """Its force commands through the servo valves: the supply gives power, up to the pump's
    (pressure times flow), and the energy per 100 m follows from the mean at the set speed."""
    report = run("active_hydraulic", SuspensionController("l_egh"))
    assert report["status"] == "finished"
    h = report["hydraulics"]
    servo = PARAMS.model("suspension", "active_hydraulic")
    assert 0.0 < h["supply_power_mean_w"] <= h["supply_power_peak_w"]
    assert h["supply_power_peak_w"] <= servo.supply_pressure_pa * servo.pump_flow_m3_per_s * (
        1 + 1e-12
    )
    per_100m = h["supply_power_mean_w"] / 0.5 * 100.0 / 1e3
    assert h["supply_energy_per_100m_kj"] == pytest.approx(per_100m, rel=1e-12)
    assert report["a_v"] != pytest.approx(run("active_hydraulic")["a_v"], rel=1e-3)
