"""`xt28 metrics`: the JSON report, its options, and a one-line error for every bad input."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from xt28_cli.main import main
from xt28_metrics import WheelLoads, WholeBodyVibration, seat_axes
from xt28_metrics.weighting import weighting_spec

FS_HZ = 500.0
WHEELS = [f"load_{w}" for w in ("fl", "fr", "ml", "mr", "rl", "rr")]


def write_csv(path, columns, decimals=9):
    names = list(columns)
    rows = zip(*(columns[n] for n in names), strict=True)
    lines = [",".join(names)] + [",".join(f"{v:.{decimals}f}" for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def ride(duration_s=5.0, with_time=True, with_wheels=True):
    rng = np.random.default_rng(3)
    n = round(duration_s * FS_HZ)
    columns = {"t": np.arange(n) / FS_HZ} if with_time else {}
    for axis, scale in (("ax", 0.3), ("ay", 0.4), ("az", 1.0)):
        columns[axis] = scale * rng.standard_normal(n)
    for j, name in enumerate(WHEELS if with_wheels else []):
        columns[name] = 44e3 + (1 + j) * 1e3 * rng.standard_normal(n)
    return columns


def run_cli(capsys, *argv):
    try:
        status = main(["metrics", *map(str, argv)])
    except SystemExit as exit_:  # argparse's usage errors
        status = exit_.code
    out, err = capsys.readouterr()
    return status, out, err


def report_of(capsys, *argv):
    status, out, err = run_cli(capsys, *argv)
    assert status == 0, err
    return json.loads(out)


def test_vdv_maxima_with_and_without_the_axis_factors(tmp_path, capsys):
    """x at 2 Hz, z at 6.3 Hz: z has the largest VDV of eq. 4, x the largest k·VDV (1.4 on x);
    both against the closed form VDV = A |W(f)| (3T/8)^¼."""
    duration, t = 60.0, np.arange(int(60.0 * FS_HZ)) / FS_HZ
    x, z = 1.0 * np.sin(2 * np.pi * 2.0 * t), 0.9 * np.sin(2 * np.pi * 6.3 * t)
    path = write_csv(tmp_path / "two.csv", {"t": t, "ax": x, "ay": 0.0 * t, "az": z})
    report = report_of(capsys, path)
    closed = {
        axis: amplitude * abs(weighting_spec(w).analogue_response(f)) * (3 * duration / 8) ** 0.25
        for axis, amplitude, w, f in (("ax", 1.0, "Wd", 2.0), ("az", 0.9, "Wk", 6.3))
    }
    assert report["vdv_max_unfactored"] == pytest.approx(closed["az"], rel=0.01)
    assert report["vdv_max_factored"] == pytest.approx(1.4 * closed["ax"], rel=0.01)
    assert closed["az"] > closed["ax"] and 1.4 * closed["ax"] > closed["az"]


def test_report_matches_the_api(tmp_path, capsys):
    data = ride()
    path = write_csv(tmp_path / "ride.csv", data)
    report = report_of(capsys, path, "--wheel-loads", ",".join(WHEELS))
    seat = WholeBodyVibration(seat_axes(["ax", "ay", "az"]), FS_HZ)
    seat.update(np.column_stack([data[c] for c in ("ax", "ay", "az")]))
    wheels = WheelLoads(WHEELS)
    wheels.update(np.column_stack([data[c] for c in WHEELS]))
    expected = seat.result()
    assert report["fs_hz"] == pytest.approx(FS_HZ)
    assert report["duration_s"] == pytest.approx(5.0)
    assert list(report["axes"]) == ["ax", "ay", "az"]
    assert [a["weighting"] for a in report["axes"].values()] == ["Wd", "Wd", "Wk"]
    assert [a["k"] for a in report["axes"].values()] == [1.4, 1.4, 1.0]
    for axis_report, m in zip(report["axes"].values(), expected.metrics, strict=True):
        assert axis_report["a_w"] == pytest.approx(m.a_w_m_s2, rel=1e-6)
        assert axis_report["vdv"] == pytest.approx(m.vdv_m_s175, rel=1e-6)
        assert axis_report["mtvv"] == pytest.approx(m.mtvv_m_s2, rel=1e-6)
        assert axis_report["mtvv_exp"] == pytest.approx(m.mtvv_exp_m_s2, rel=1e-6)
        assert axis_report["crest_factor"] == pytest.approx(m.crest_factor, rel=1e-6)
    assert report["a_v"] == pytest.approx(expected.a_v_m_s2, rel=1e-6)
    vdv = [m.vdv_m_s175 for m in expected.metrics]
    assert report["vdv_max_unfactored"] == pytest.approx(max(vdv), rel=1e-6)  # eq. 4, no factor
    factored = max(k * v for k, v in zip((1.4, 1.4, 1.0), vdv, strict=True))
    assert report["vdv_max_factored"] == pytest.approx(factored, rel=1e-6)
    assert report["nt_n"] == pytest.approx(wheels.result().nt_n, rel=1e-6)
    assert set(report["wheels"]) == set(WHEELS)
    assert set(report["eu_2002_44"]) == {
        "exposure_hours", "a8_action", "a8_limit", "vdv_action", "vdv_limit",
        "hours_to_action", "hours_to_limit",
    }  # fmt: skip
    a_w = {a["direction"]: a["a_w"] for a in report["axes"].values()}
    assert report["a8"] == pytest.approx(max(1.4 * a_w["x"], 1.4 * a_w["y"], a_w["z"]))


def test_options_fs_columns_weightings_factors_exposure(tmp_path, capsys):
    data = ride(with_time=False)
    path = write_csv(tmp_path / "ride.csv", data)
    base = report_of(capsys, path, "--fs", FS_HZ, "--columns", "ax,ay,az")
    comfort = report_of(
        capsys, path, "--fs", FS_HZ, "--columns", "ax,ay,az", "--factors", "comfort"
    )
    a_w = [a["a_w"] for a in base["axes"].values()]
    assert comfort["a_v"] == pytest.approx(math.sqrt(sum(a * a for a in a_w)))
    given = report_of(capsys, path, "--fs", FS_HZ, "--columns", "ax,ay,az", "--factors", "1,2,3")
    assert given["a_v"] == pytest.approx(math.sqrt(a_w[0] ** 2 + 4 * a_w[1] ** 2 + 9 * a_w[2] ** 2))
    day = report_of(capsys, path, "--fs", FS_HZ, "--columns", "ax,ay,az", "--exposure-hours", 2)
    assert day["a8"] == pytest.approx(base["a8"] / 2)
    weighted = report_of(capsys, path, "--fs", FS_HZ, "--columns", "az", "--weightings", "Wd")
    assert list(weighted["axes"]) == ["az"]
    assert weighted["axes"]["az"]["weighting"] == "Wd"
    assert weighted["axes"]["az"]["direction"] == "z"
    assert "nt_n" not in weighted


def test_same_column_once_per_axis(tmp_path, capsys):
    path = write_csv(tmp_path / "ride.csv", ride())
    report = report_of(capsys, path, "--columns", "az,az,az")
    assert list(report["axes"]) == ["az@x", "az@y", "az@z"]
    x, y, z = (report["axes"][k] for k in ("az@x", "az@y", "az@z"))
    assert x["a_w"] == y["a_w"] != z["a_w"]  # Wd twice, Wk once


def test_fs_must_agree_with_time_column(tmp_path, capsys):
    path = write_csv(tmp_path / "ride.csv", ride())
    assert report_of(capsys, path, "--columns", "az", "--fs", 500.0)["fs_hz"] == 500.0
    status, _, err = run_cli(capsys, path, "--columns", "az", "--fs", 1000)
    assert status == 2 and "disagrees with the time column" in err


def bad_csv(tmp_path, name, mutate):
    lines = write_csv(tmp_path / "ok.csv", ride(2.0, with_wheels=False)).read_text().splitlines()
    path = tmp_path / name
    path.write_text("\n".join(mutate(lines)) + "\n")
    return path


def binary_file(path):
    path.write_bytes(bytes(range(256)) * 8)
    return path


def set_cell(lines, row, column, value):
    """Set a cell by its spreadsheet row number (the header is row 1)."""
    cells = lines[row - 1].split(",")
    cells[lines[0].split(",").index(column)] = value
    lines[row - 1] = ",".join(cells)
    return lines


ERROR_CASES = {
    "missing file": (lambda p: [p / "nope.csv"], "no such file"),
    "missing column": (lambda p: [bad_csv(p, "a.csv", lambda x: x), "--columns", "ax,aq"],
                       "no column 'aq'"),
    "non-numeric cell": (lambda p: [bad_csv(p, "b.csv", lambda x: set_cell(x, 7, "az", "abc"))],
                         "row 7, column 'az': 'abc' is not a number"),
    "empty cell": (lambda p: [bad_csv(p, "c.csv", lambda x: set_cell(x, 9, "ay", ""))],
                   "row 9, column 'ay': '' is not a number"),
    "nan cell": (lambda p: [bad_csv(p, "d.csv", lambda x: set_cell(x, 5, "ax", "nan"))],
                 "row 5, column 'ax': nan is not finite"),
    "inf cell": (lambda p: [bad_csv(p, "e.csv", lambda x: set_cell(x, 6, "az", "-inf"))],
                 "row 6, column 'az': -inf is not finite"),
    "non-uniform time": (lambda p: [bad_csv(p, "f.csv", lambda x: set_cell(x, 51, "t", "0.0986"))],
                         "not uniformly sampled"),
    "time not increasing": (lambda p: [bad_csv(p, "g.csv", lambda x: set_cell(x, 3, "t", "0"))],
                            "does not increase"),
    "rate too low": (lambda p: [bad_csv(p, "h.csv", lambda x: [r.split(",", 1)[1] for r in x]),
                                "--fs", "200", "--columns", "az"], "at least 500 Hz"),
    "no rate": (lambda p: [bad_csv(p, "i.csv", lambda x: [r.split(",", 1)[1] for r in x]),
                           "--columns", "az"], "give --fs"),
    "shorter than window": (lambda p: [bad_csv(p, "j.csv", lambda x: x[:400]), "--columns", "az"],
                            "shorter than the 1 s running r.m.s. window"),
    "unknown weighting": (lambda p: [bad_csv(p, "k.csv", lambda x: x), "--columns", "az",
                                     "--weightings", "Wq"], "unknown weighting 'Wq'"),
    "weighting count": (lambda p: [bad_csv(p, "l.csv", lambda x: x), "--columns", "ax,az",
                                   "--weightings", "Wd"], "1 weightings given for 2 axes"),
    "bad factors": (lambda p: [bad_csv(p, "m.csv", lambda x: x), "--factors", "strong"],
                    "factors must be health, comfort or KX,KY,KZ"),
    "too many columns": (lambda p: [write_csv(p / "n.csv", ride())], "give 1 to 3 with --columns"),
    "short row": (lambda p: [bad_csv(p, "o.csv", lambda x: [*x[:20], x[20][:9], *x[21:]])],
                  "row 21 has 1 cells"),
    "empty file": (lambda p: [bad_csv(p, "q.csv", lambda x: [])], "empty file"),
    "header only": (lambda p: [bad_csv(p, "r.csv", lambda x: x[:1]), "--columns", "az"],
                    "no data rows"),
    "bad exposure": (lambda p: [bad_csv(p, "s.csv", lambda x: x), "--columns", "az",
                                "--exposure-hours", "-3"], "exposure time must be positive"),
    "exposure beyond a day": (lambda p: [bad_csv(p, "s2.csv", lambda x: x), "--columns", "az",
                                         "--exposure-hours", "1e308"], "at most 24 h a day"),
    "infinite rate": (lambda p: [bad_csv(p, "h2.csv", lambda x: [r.split(",", 1)[1] for r in x]),
                                 "--fs", "inf", "--columns", "az"],
                      "the rate must be finite and positive, got inf"),
    "no header": (lambda p: [bad_csv(p, "w.csv", lambda x: x[1:]), "--fs", "500"],
                  "the first row holds numbers, not column names"),
    "repeated column": (lambda p: [bad_csv(p, "x.csv", lambda x: [x[0].replace("ay", "ax"),
                                                                  *x[1:]])],
                        "names column 'ax' more than once"),
    "directory": (lambda p: [p], "no such bag"),  # a folder is read as a bag
    "not text": (lambda p: [binary_file(p / "v.csv")], "not UTF-8 text"),
    "usage": (lambda p: [bad_csv(p, "u.csv", lambda x: x), "--fs", "fast"],
              "argument --fs: invalid rate 'fast'"),
}  # fmt: skip


def test_spreadsheet_csv_files_read_as_plain_ones(tmp_path, capsys):
    """A UTF-8 byte-order mark (Excel's "CSV UTF-8") and semicolons with decimal commas (Excel
    in a Swedish locale) give the report of the plain comma-separated file."""
    plain = write_csv(tmp_path / "plain.csv", ride(2.0, with_wheels=False), decimals=6)
    expected = report_of(capsys, plain)
    lines = plain.read_text().splitlines()
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbf" + plain.read_bytes())
    semicolon = tmp_path / "semicolon.csv"
    semicolon.write_text("\n".join(r.replace(",", ";").replace(".", ",") for r in lines) + "\n")
    for path in (bom, semicolon):
        assert report_of(capsys, path) == expected, path.name


def test_values_that_overflow_are_null_in_strict_json_with_a_warning(tmp_path, capsys):
    data = ride(2.0, with_wheels=False)
    data["az"] = data["az"] * 1e300
    path = write_csv(tmp_path / "huge.csv", data)
    status, out, err = run_cli(capsys, path)
    assert status == 0, err
    report = json.loads(out, parse_constant=_refuse_constant)
    assert report["a_v"] is None and report["axes"]["az"]["vdv"] is None
    assert report["axes"]["ax"]["a_w"] > 0.0  # the finite values stay
    assert "not finite (written as null): " in err and "a_v" in err


def _refuse_constant(name):
    raise AssertionError(f"{name} in the JSON output")


@pytest.mark.parametrize("case", sorted(ERROR_CASES))
def test_bad_input_is_one_line_and_status_2(case, tmp_path, capsys):
    make_args, message = ERROR_CASES[case]
    status, out, err = run_cli(capsys, *make_args(tmp_path))
    assert status == 2
    assert out == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert message in err


@pytest.mark.slow
def test_installed_console_script(tmp_path):
    """The `xt28` entry point is installed and behaves like main()."""
    xt28 = Path(sys.executable).with_name("xt28")
    assert xt28.is_file(), f"the xt28 console script is not installed beside {sys.executable}"
    path = write_csv(tmp_path / "ride.csv", ride())
    done = subprocess.run(
        [xt28, "metrics", str(path), "--columns", "az"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["axes"]["az"]["weighting"] == "Wk"
    bad = subprocess.run(
        [xt28, "metrics", str(tmp_path / "missing.csv")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2
    assert bad.stderr.strip().endswith("no such file") and "Traceback" not in bad.stderr
