"""Terrains: ISO 8608 profiles checked by their estimated PSD and coherence; profile files."""

import numpy as np
import pytest
from scipy import signal

from xt28_sim.terrain.iso8608 import (
    CLASS_GD_N0_M3,
    Iso8608Spec,
    generate,
    isotropic_coherence,
    psd_m3,
)
from xt28_sim.terrain.profile import TerrainProfile
from xt28_sim.terrain.surface import LEFT, RIGHT, TerrainError, require_covers, slope_along_x
from xt28_sim.terrain.test_track import build_test_track, load_test_track

OCTAVES = [(0.05 * 2**k, 0.1 * 2**k) for k in range(7)]  # 0.05 to 6.4 cycles/m


def rough_part(spec, profile):
    return profile.z_m[round((spec.level_m + spec.fade_m) / spec.step_m) :]


@pytest.fixture(scope="module")
def class_f():
    spec = Iso8608Spec(length_m=10_000.0, gd_n0_m3=CLASS_GD_N0_M3["F"], seed=11)
    return spec, generate(spec)


def test_psd_within_20_percent_in_every_octave(class_f):
    spec, profile = class_f
    n, psd = signal.welch(rough_part(spec, profile), fs=1 / spec.step_m, nperseg=2**15, axis=0)
    for lo, hi in OCTAVES:
        band = (n >= lo) & (n < hi)
        target = psd_m3(spec, n[band]).mean()
        for track in (LEFT, RIGHT):
            assert psd[band, track].mean() / target == pytest.approx(1.0, abs=0.2), (lo, track)


def test_left_right_coherence_follows_isotropic_model(class_f):
    spec, profile = class_f
    z = rough_part(spec, profile)
    n, coh = signal.coherence(z[:, LEFT], z[:, RIGHT], fs=1 / spec.step_m, nperseg=2**13)
    for lo in (0.05, 0.07, 0.1, 0.14, 0.2, 0.5, 1.0, 3.0):
        band = (n >= lo) & (n < 1.4 * lo)
        model = np.mean(isotropic_coherence(n[band], spec.track_width_m) ** 2)
        assert coh[band].mean() == pytest.approx(model, abs=0.05), lo
    assert np.mean(isotropic_coherence(np.array([0.05]), spec.track_width_m) ** 2) > 0.4


@pytest.mark.parametrize(("mode", "expected"), [("identical", 1.0), ("independent", 0.0)])
def test_coherence_options(mode, expected):
    spec = Iso8608Spec(length_m=3000.0, coherence=mode, seed=2)
    z = rough_part(spec, generate(spec))
    _, coh = signal.coherence(z[:, LEFT], z[:, RIGHT], fs=1 / spec.step_m, nperseg=2**12)
    assert np.mean(coh[1:200]) == pytest.approx(expected, abs=0.05)


def test_class_c_and_f_differ_by_1_in_64():
    def band_power(road_class, seed):
        spec = Iso8608Spec(length_m=5000.0, gd_n0_m3=CLASS_GD_N0_M3[road_class], seed=seed)
        n, psd = signal.welch(rough_part(spec, generate(spec)), fs=50, nperseg=2**14, axis=0)
        band = (n >= 0.05) & (n <= 5.0)
        return psd[band].mean()

    assert band_power("C", 1) / band_power("F", 2) == pytest.approx(1 / 64, rel=0.1)


def test_same_seed_same_profile_and_level_start():
    spec = Iso8608Spec(length_m=500.0, seed=5)
    a, b = generate(spec), generate(spec)
    np.testing.assert_array_equal(a.z_m, b.z_m)
    assert not np.array_equal(a.z_m, generate(Iso8608Spec(length_m=500.0, seed=6)).z_m)
    level = a.z_m[: round(spec.level_m / spec.step_m)]
    assert np.all(level == 0.0)
    fade = a.z_m[round(spec.level_m / spec.step_m) : round((spec.level_m + 1.0) / spec.step_m)]
    assert np.max(np.abs(fade)) < 0.01  # the first metre of the fade is still nearly level
    assert a.step_m <= 0.05
    assert a.x_end_m == pytest.approx(spec.level_m + spec.fade_m + spec.length_m)


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"length_m": -1.0}, "length must be positive"),
        ({"gd_n0_m3": float("nan")}, "must be finite"),
        ({"gd_n0_m3": 0.0}, "Gd"),
        ({"band_cycles_per_m": (1.0, 0.5)}, "band"),
        ({"band_cycles_per_m": (0.05, 30.0)}, "Nyquist"),
        ({"coherence": "partial"}, "coherence"),
    ],
)
def test_bad_iso_spec_is_an_error(change, message):
    spec = Iso8608Spec(**{"length_m": 100.0} | change)
    with pytest.raises(TerrainError, match=message):
        generate(spec)


def test_shipped_test_track_is_the_documented_one():
    shipped, built = load_test_track(), build_test_track()
    assert shipped.step_m == pytest.approx(built.step_m)
    np.testing.assert_allclose(shipped.z_m, built.z_m, atol=1e-9)
    assert shipped.z_m.max() == pytest.approx(0.20)
    left_only = (shipped.z_m[:, LEFT] > 0) & (shipped.z_m[:, RIGHT] == 0)
    right_only = (shipped.z_m[:, RIGHT] > 0) & (shipped.z_m[:, LEFT] == 0)
    assert left_only.any() and right_only.any()


def test_csv_round_trip_and_uneven_spacing(tmp_path):
    built = build_test_track()
    built.to_csv(tmp_path / "t.csv")
    back = TerrainProfile.from_csv(tmp_path / "t.csv")
    np.testing.assert_allclose(back.z_m, built.z_m, atol=1e-9)
    x = np.array([0.0, 0.01, 0.03, 0.04, 0.08])
    uneven = TerrainProfile.from_samples(x, x, -x)
    assert uneven.step_m == pytest.approx(0.01)
    np.testing.assert_allclose(uneven.height_m(np.array([0.02, 0.06]), 1.0), [0.02, 0.06])


def test_heights_and_normals_interpolate_under_each_side():
    """A two-track profile at (x, y): the left track for y > 0, the right for y < 0, their mean
    on the centreline; linear along x, held at its ends; normals from the slope along x."""
    p = TerrainProfile(0.0, 0.05, np.array([[0.0, 1.0], [0.1, 1.0], [0.3, 0.0]]))
    np.testing.assert_allclose(p.height_m(np.array([0.025, 0.075]), 1.15), [0.05, 0.2])
    np.testing.assert_allclose(p.height_m(np.array([0.025, 0.075]), -0.3), [1.0, 0.5])
    np.testing.assert_allclose(p.height_m(0.075, 0.0), 0.35)
    np.testing.assert_allclose(p.height_m(np.array([-5.0, 9.0]), 2.0), [0.0, 0.3])
    normal = p.normal(np.array([0.025, 0.075, 9.0]), -1.0)
    steep = np.array([20.0, 0.0, 1.0]) / np.sqrt(401.0)  # the right track falls 1 m in 0.05 m
    np.testing.assert_allclose(normal, [[0.0, 0.0, 1.0], steep, [0.0, 0.0, 1.0]])
    np.testing.assert_allclose(slope_along_x(normal), [0.0, -20.0, 0.0])
    np.testing.assert_allclose(np.linalg.norm(p.normal(np.linspace(-1, 1, 9), 0.5), axis=-1), 1.0)


def test_the_seam_gives_what_the_compiled_tyres_read_to_the_bit():
    """height_m at a wheel's side is the grid's `uniform_lookup` (the compiled tyres' ground),
    bit for bit, on and between grid points and past both ends."""
    from xt28_sim.model.compiled import uniform_lookup

    track = build_test_track()
    x = np.linspace(track.x0_m - 1.0, track.x_end_m + 1.0, 2001)
    x = np.concatenate([x, track.x_m[:50]])
    for y, side in ((1.15, LEFT), (-1.15, RIGHT)):
        seam = track.height_m(x, y)
        compiled = [uniform_lookup(track.z_m, track.x0_m, track.step_m, v, side)[0] for v in x]
        assert seam.tolist() == compiled


def write(tmp_path, text):
    path = tmp_path / "p.csv"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("x,z_left,z_right\n0,0,0\n0.01,0,0\n0.01,0,0\n", "x does not increase"),
        ("x,z_left,z_right\n0,0,0\n0.01,nan,0\n", "not finite"),
        ("x,z_left\n0,0\n0.01,0\n", "no column 'z_right'"),
        ("x,z_left,z_right\n0,0,0\n", "at least two samples"),
        ("x,z_left,z_right\n0,0,0\n0.01,0,0\n0.2,0,0\n", "gap of"),
    ],
)
def test_malformed_profiles_are_clear_errors(tmp_path, text, message):
    with pytest.raises(TerrainError, match=message):
        TerrainProfile.from_csv(write(tmp_path, text))


def test_profile_too_short_for_run():
    with pytest.raises(TerrainError, match="too short for the run"):
        require_covers(build_test_track(), -1.0, 40.0)


def test_terrain_cli_writes_profiles_and_plots(tmp_path):
    from xt28_cli.main import main

    out, png = tmp_path / "f.csv", tmp_path / "f.png"
    args = ["terrain", "iso8608", "--class", "F", "--length", "300", "--seed", "7"]
    assert main([*args, "--out", str(out), "--plot", str(png)]) == 0
    profile = TerrainProfile.from_csv(out)
    np.testing.assert_allclose(profile.z_m, generate(Iso8608Spec(300.0, seed=7)).z_m, atol=1e-9)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["terrain", "track", "--out", str(tmp_path / "t.csv")]) == 0
    np.testing.assert_allclose(
        TerrainProfile.from_csv(tmp_path / "t.csv").z_m, load_test_track().z_m
    )
    assert main([*args[:-2], "--length", "-5", "--out", str(out)]) == 2


def test_the_terrain_plot_reads_at_a_glance(tmp_path):
    """A file's name (not its folder) as the title, the ISO 8608 class named, and each track in
    one colour in the profile and the PSD alike."""
    from xt28_sim.terrain.plot import terrain_figure

    measured = tmp_path / "deep" / "folder" / "measured.csv"
    generate(Iso8608Spec(length_m=100.0, seed=2)).to_csv(measured)
    fig = terrain_figure(TerrainProfile.from_csv(measured))
    profile_axes, psd_axes = fig.axes
    assert profile_axes.get_title() == "measured.csv"
    colours = [{line.get_label().split(" (")[0]: line.get_color() for line in ax.get_lines()}
               for ax in (profile_axes, psd_axes)]  # fmt: skip
    assert colours[0] == colours[1] and len(set(colours[0].values())) == 2
    fig = terrain_figure(generate(Iso8608Spec(length_m=200.0, seed=7)), 20.0)
    assert all("class F" in ax.get_title() for ax in fig.axes)


def test_the_report_figures_read_at_a_glance():
    from types import SimpleNamespace

    from xt28_opt.study.report import fronts_figure, hypervolume_figure, pyplot

    plt = pyplot()
    history = [{"generation": g, "hypervolume": 10.0 * g} for g in (1, 2, 3)]
    front = [{"a_v_m_s2": 0.6 + 0.01 * i, "nt_kn": 20.0 - i} for i in range(3)]
    run = SimpleNamespace(history=history, front=front)
    fig = hypervolume_figure(plt, SimpleNamespace(optimizations={"track": {"passive": run}}))
    ticks = fig.axes[0].get_xticks()
    shown = [t for t in ticks if fig.axes[0].get_xlim()[0] <= t <= fig.axes[0].get_xlim()[1]]
    assert shown and all(float(t).is_integer() for t in shown)  # whole generations
    base = {"a_v": 1.11, "nt_n": 116.5e3}
    fig = fronts_figure(plt, "track", {"passive": run}, base, ("passive",), "fronts")
    ax = fig.axes[0]
    (x0, x1), (_, y1) = ax.get_xlim(), ax.get_ylim()
    assert x1 < base["a_v"] and y1 < base["nt_n"] / 1e3  # the axes sit on the front
    assert x1 - x0 < 0.2 and any("unsuspended" in t.get_text() for t in ax.texts)
    plt.close("all")


def test_an_inclined_terrain_builds_its_slopes_up_and_then_holds_them():
    import math

    from xt28_sim.terrain.inclined import Inclined
    from xt28_sim.terrain.profile import TerrainProfile
    from xt28_sim.terrain.surface import TerrainError

    flat = TerrainProfile(0.0, 0.05, np.zeros((800, 2)), "flat")
    t = Inclined(flat, math.radians(5.0), math.radians(10.0), 2.3, ramp_m=10.0)
    half = 1.15 * math.tan(math.radians(10.0))
    assert t.height_m(0.0, 1.15) == 0.0 and t.height_m(0.0, -1.15) == 0.0  # level at the start
    np.testing.assert_array_equal(t.normal(0.0, 1.15), [0.0, 0.0, 1.0])
    for x in (15.0, 30.0):  # past the ramp: the full grade, the full cross slope
        left, right = t.height_m(x, 1.15), t.height_m(x, -1.15)
        assert left - right == pytest.approx(2 * half)
        assert slope_along_x(t.normal(x, 1.15)) == pytest.approx(math.tan(math.radians(5.0)))
    x = np.linspace(0.3, 35.0, 400)
    for y in (1.15, -1.15):  # scalar and vector paths agree; slopes are the heights' rate
        assert [float(t.height_m(v, y)) for v in x] == t.height_m(x, y).tolist()
        # Away from the grid's points (the slopes are added there), where the rate steps.
        inside = np.abs(x / 0.05 - np.round(x / 0.05)) > 1e-3
        rate = (t.height_m(x + 1e-6, y) - t.height_m(x - 1e-6, y)) / 2e-6
        assert rate[inside] == pytest.approx(slope_along_x(t.normal(x, y))[inside], abs=1e-6)
    with pytest.raises(TerrainError, match="within"):
        Inclined(flat, math.radians(40.0), 0.0, 2.3)


def test_the_test_track_scales_its_obstacles_about_their_centres():
    from xt28_sim.terrain.surface import TerrainError

    base, scaled = build_test_track(), build_test_track(1.5, 1.2)
    assert scaled.z_m.max() == pytest.approx(1.5 * base.z_m.max())
    widths = [np.count_nonzero(t.z_m[:, LEFT] > 0) for t in (base, scaled)]
    assert widths[1] == pytest.approx(1.2 * widths[0], rel=0.02)
    centre = round(10.8 / base.step_m)  # the 0.20 m log on both tracks
    assert scaled.z_m[centre, LEFT] == pytest.approx(0.30)
    assert build_test_track(1.0, 1.0).name == base.name
    for height, length in ((0.0, 1.0), (1.0, 3.0), (float("nan"), 1.0)):
        with pytest.raises(TerrainError, match="scale must be in"):
            build_test_track(height, length)
