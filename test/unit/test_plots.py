"""The plots a user reads: every panel says what its values are and in which unit, ticks and
legends are legible, every panel has its legend; titles name what the user made."""

import os

import numpy as np
import pytest

from xt28_opt.calibration import plots
from xt28_opt.calibration.features import features
from xt28_opt.calibration.measurement import Channel, Measurement
from xt28_opt.calibration.problems import BagProblem, TargetsProblem
from xt28_opt.calibration.targets import Target, TargetRun
from xt28_sim.run.options import RunOptions

UNITS = ("m/s²", "rad/s", "rad", "N", "kN", "m/s^1.75")


def measurement(seed: int) -> Measurement:
    rng = np.random.default_rng(seed)

    def channel(rate_hz, columns, scale, offset=0.0):
        t = np.arange(int(8 * rate_hz)) / rate_hz
        return Channel(t, offset + scale * rng.standard_normal((t.size, columns)))

    return Measurement({"seat": channel(500.0, 3, 0.3), "chassis_rate": channel(250.0, 3, 0.01),
                        "arm_angle": channel(250.0, 6, 0.01),
                        "wheel_load": channel(250.0, 6, 3e3, 4e4)})  # fmt: skip


def check(fig) -> None:
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert axes and fig._suptitle is not None and fig._suptitle.get_text()
    for ax in axes:
        label = ax.get_ylabel()
        assert any(unit in label for unit in UNITS) or "in its unit" in label, label
        assert ax.get_legend() is not None, ax.get_title()
        for tick in ax.get_xticklabels() + ax.get_yticklabels():
            assert tick.get_fontsize() >= 8, (ax.get_title(), tick.get_text())
    plots.save(fig, os.devnull)


def rows_of(names, values):
    return [{"residual": n, "data": v, "model_start": 1.1 * v, "model": v}
            for n, v in zip(names, values, strict=True)]  # fmt: skip


def test_the_fit_plot_of_a_bag_labels_every_panel_with_its_unit():
    data = features(measurement(0))
    problem = BagProblem(data, [], 0.05)
    fig = plots.features_figure(rows_of(data.names, data.values), problem)
    by_title = {ax.get_title(): ax.get_ylabel() for ax in fig.axes if ax.get_visible()}
    assert "(m/s²)²" in by_title["seat x"] and "(rad/s)²" in by_title["chassis_rate roll"]
    assert "rad²" not in by_title["seat x"] and "(rad)²" in by_title["arm_angle arm_fl"]
    assert by_title["wheel_load"].endswith(", N")
    check(fig)


def test_the_fit_plot_of_targets_names_each_metric_with_its_unit():
    run = TargetRun("unsuspended", (Target("nt_kn", 42.4, 2.1), Target("a_v", 3.3, 0.2)),
                    RunOptions(0.5, 30.0))  # fmt: skip
    problem = TargetsProblem([run], [])
    fig = plots.features_figure(rows_of(problem.residual_names, [42.4, 3.3]), problem)
    ticks = [t.get_text() for t in fig.axes[0].get_xticklabels()]
    assert ticks == ["nt_kn, kN", "a_v, m/s²"]
    check(fig)


def test_the_spectra_and_time_series_plots_label_their_axes():
    data, model = measurement(1), measurement(2)
    check(plots.spectra_figure(data, model, {}))
    check(plots.timeseries_figure({"data": data, "calibrated model": model}))


def test_the_terrain_plot_is_titled_with_the_file_the_user_wrote(tmp_path, monkeypatch):
    """`xt28 terrain track --out mytrack.csv --plot ...` was titled test_track.csv, the
    shipped source."""
    from xt28_cli import terrain
    from xt28_cli.main import main
    from xt28_sim.terrain.plot import terrain_figure

    titles = []
    monkeypatch.setattr(terrain, "plot_terrain", lambda p, path, skip, title: titles.append(
        (p, title)))  # fmt: skip
    assert main(["terrain", "track", "--out", str(tmp_path / "mytrack.csv"), "--plot",
                 str(tmp_path / "t.png")]) == 0  # fmt: skip
    ((profile, title),) = titles
    assert title == "mytrack.csv: Skogforsk-style test track"
    fig = terrain_figure(profile, title=title)
    assert [ax.get_title().split(":")[0] for ax in fig.axes] == ["mytrack.csv"] * 2
    plots.save(fig, os.devnull)


@pytest.mark.parametrize("tire", ["point", "enveloping", "radial_springs"])
def test_simulate_help_says_what_each_tyre_is(capsys, tire):
    from xt28_cli.main import main
    from xt28_sim.physics.tires import TIRE_MODELS

    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    first = " ".join(TIRE_MODELS[tire].__doc__.split("\n\n")[0].split()).rstrip(".")
    assert f"{tire}: {first[0].lower()}{first[1:]}" in text
    assert "radial springs over the lower rim (verification)" not in text
    if tire == "enveloping":
        assert "tandem elliptical cams" in text
