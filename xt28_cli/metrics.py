"""`xt28 metrics FILE.csv`: ISO 2631-1 and Directive 2002/44/EC report of a recorded signal."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from xt28_common import json_file
from xt28_common.csv_table import read_columns, read_header, sampling_rate_from_time
from xt28_common.errors import InputError
from xt28_metrics.exposure import check_exposure_hours
from xt28_metrics.report import metrics_report
from xt28_metrics.streaming import SEAT_SIGNALS
from xt28_metrics.terrain_friendliness import WheelLoads
from xt28_metrics.whole_body import WholeBodyVibration, factor_set, seat_axes

TIME_COLUMN = "t"
FS_TOLERANCE = 0.01
"""Allowed relative disagreement between --fs and the rate of the time column."""


def _rate(text: str) -> float:
    """--fs: a finite positive rate (the realisation then says whether it is high enough)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid rate {text!r}: give a number in Hz") from None
    if not (math.isfinite(value) and value > 0.0):
        raise argparse.ArgumentTypeError(f"the rate must be finite and positive, got {text}")
    return value


def _loads(text: str) -> list[float]:
    try:
        loads = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"six loads in N, comma separated; got {text!r}") from None
    if len(loads) != 6 or not all(math.isfinite(v) and v > 0.0 for v in loads):
        raise argparse.ArgumentTypeError(f"six positive loads in N; got {text!r}")
    return loads


def _names(text: str) -> list[str]:
    names = [n.strip() for n in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"empty name in {text!r}")
    return names


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "csv",
        metavar="FILE.csv|BAG",
        help="CSV with a header row (accelerations m/s²), or a run's bag folder or .mcap file",
    )
    parser.add_argument(
        "--fs", type=_rate, metavar="HZ", help="sampling rate; not needed with a time column 't'"
    )
    parser.add_argument(
        "--columns",
        type=_names,
        metavar="X,Y,Z",
        help="1-3 acceleration columns, read as x,y,z (one column: z; two: x,y); a column may "
        "repeat. Default: every column but 't' and the wheel loads",
    )
    parser.add_argument(
        "--weightings",
        type=_names,
        metavar="W,...",
        help="one weighting per column (Wk, Wd, Wc, We, Wj, Wf); default Wd for x, y and Wk for z",
    )
    parser.add_argument(
        "--factors",
        default="health",
        metavar="health|comfort|KX,KY,KZ",
        help="ISO 2631-1 multiplying factors for a_v and vdv_max_factored (default: health, "
        "1.4, 1.4, 1)",
    )
    parser.add_argument(
        "--exposure-hours",
        type=float,
        default=8.0,
        metavar="H",
        help="daily exposure time for A(8) and the day's VDV, in (0, 24] (default 8)",
    )
    parser.add_argument(
        "--static-loads",
        type=_loads,
        metavar="N1,...,N6",
        help="a bag: the six static wheel loads (N) Nt is taken about, where the bag records "
        "none (default: the bag's, else each wheel's mean)",
    )
    parser.add_argument(
        "--seat-signal", choices=SEAT_SIGNALS,
        help="a bag: what the seat metrics weight, specific_force or translational (default: "
        "the recorded run's, else specific_force)",
    )  # fmt: skip
    parser.add_argument(
        "--window-from", type=float, metavar="S",
        help="a bag: the stamp (s) the metrics start at (default: the recorded run's, else 0)",
    )  # fmt: skip
    parser.add_argument(
        "--wheel-loads",
        type=_names,
        metavar="C1,...,C6",
        help="tyre normal-force columns in N: adds Nt and per-wheel statistics",
    )


def _sampling_rate(fs_arg: float | None, t_s: np.ndarray | None) -> float:
    if t_s is None:
        if fs_arg is None:
            raise InputError(f"no time column {TIME_COLUMN!r} in the file: give --fs HZ")
        return fs_arg
    fs_t = sampling_rate_from_time(t_s)
    if fs_arg is not None and abs(fs_arg - fs_t) > FS_TOLERANCE * fs_t:
        raise InputError(f"--fs {fs_arg:g} Hz disagrees with the time column ({fs_t:g} Hz)")
    return fs_t if fs_arg is None else fs_arg


def report_from_csv(args: argparse.Namespace) -> dict:
    """The metrics report of the CSV file and options in `args`."""
    header = read_header(args.csv)
    wheel_columns = args.wheel_loads or []
    columns = args.columns or [c for c in header if c != TIME_COLUMN and c not in wheel_columns]
    if not 1 <= len(columns) <= 3:
        raise InputError(
            f"{len(columns)} acceleration columns ({', '.join(columns) or 'none'}): "
            "give 1 to 3 with --columns"
        )
    wanted = list(dict.fromkeys([*columns, *wheel_columns]))
    if TIME_COLUMN in header:
        wanted.append(TIME_COLUMN)
    data = read_columns(args.csv, wanted)
    fs_hz = _sampling_rate(args.fs, data.get(TIME_COLUMN))
    seat = WholeBodyVibration(seat_axes(columns, args.weightings), fs_hz, factor_set(args.factors))
    seat.update(np.column_stack([data[c] for c in columns]))
    terrain = None
    if wheel_columns:
        wheels = WheelLoads(wheel_columns)
        wheels.update(np.column_stack([data[c] for c in wheel_columns]))
        terrain = wheels.result()
    return metrics_report(seat.result(), fs_hz, args.exposure_hours, terrain)


BAG_SUFFIXES = (".mcap", ".db3")


def run(args: argparse.Namespace) -> int:
    """Print the report as one JSON object (of a CSV signal, or of a recorded run's bag).

    A bag damaged part way: the report of what could be read is printed, then the damage is
    the command's one-line error (exit status 2)."""
    check_exposure_hours(args.exposure_hours)
    source = Path(args.csv)
    damage = None
    if source.is_dir() or source.suffix in BAG_SUFFIXES:
        from xt28_sim.io.recorded_run import metrics_from_bag  # the simulator's bag layout

        result = metrics_from_bag(source, args.exposure_hours, args.static_loads,
                                  args.seat_signal, args.window_from)  # fmt: skip
        for note in result.notes:
            print(f"xt28 metrics: warning: {note}", file=sys.stderr)
        report, damage = result.report, result.damage
    else:
        for given, option in ((args.static_loads, "--static-loads"),
                              (args.seat_signal, "--seat-signal"),
                              (args.window_from is not None, "--window-from")):  # fmt: skip
            if given:
                raise InputError(f"{option} applies to a bag, not to a CSV file")
        report = report_from_csv(args)
    overflowed = json_file.non_finite(report)
    if overflowed:
        print(f"xt28 metrics: warning: not finite (written as null): {', '.join(overflowed)}",
              file=sys.stderr)  # fmt: skip
    sys.stdout.write(json_file.dumps(report, indent=2) + "\n")
    if damage:
        raise InputError(f"{source}: {damage}")
    return 0
