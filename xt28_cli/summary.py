"""`xt28 summary DIR [DIR ...]`: one table row per run directory (its metrics.json)."""

from __future__ import annotations

import argparse
from pathlib import Path

from xt28_common.errors import InputError
from xt28_common.json_file import read_json

COLUMNS = (
    ("run", 28, "{}"),
    ("status", 12, "{}"),
    ("a_v m/s²", 10, "{:.3f}"),
    ("VDV m/s^1.75", 13, "{:.3f}"),
    ("A(8) m/s²", 10, "{:.3f}"),
    ("Nt kN", 9, "{:.2f}"),
    ("peak load kN", 13, "{:.1f}"),
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("runs", nargs="+", type=Path, metavar="DIR", help="xt28 simulate --out DIR")


def row(directory: Path) -> list[str]:
    path = directory / "metrics.json"
    if not path.exists():
        raise InputError(f"{path}: no such file (not an xt28 simulate output?)")
    report = read_json(path, "metrics.json")
    peak = max((w["max_n"] for w in (report.get("wheels") or {}).values()), default=None)
    kilo = [None if v is None else v / 1e3 for v in (report.get("nt_n"), peak)]
    values = (directory.name, report.get("status", "?"), report.get("a_v"),
              report.get("vdv_max_unfactored"), report.get("a8"), *kilo)  # fmt: skip
    return [
        "-".rjust(width) if value is None else fmt.format(value).rjust(width)
        for (_, width, fmt), value in zip(COLUMNS, values, strict=True)
    ]


def run(args: argparse.Namespace) -> int:
    rows = [row(d) for d in args.runs]
    print(" ".join(name.rjust(width) for name, width, _ in COLUMNS))
    for cells in rows:
        print(" ".join(cells))
    return 0
