"""Numeric CSV tables with a header row, read with errors that name the file, row and column.

Comma-, semicolon- or tab-separated, with or without a UTF-8 byte-order mark, as spreadsheets
save them.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from xt28_common.errors import CsvError
from xt28_common.text_file import ENCODING, reading

DELIMITERS = (",", ";", "\t")
"""Accepted separators, found from the header row; with ';' (spreadsheets in locales that write
decimal commas) a cell may use a decimal comma."""


@dataclass(frozen=True)
class _Layout:
    header: list[str]
    delimiter: str


@contextmanager
def _csv_rows(path: Path) -> Iterator[tuple[_Layout, Iterator[list[str]]]]:
    """The header and the remaining rows of a CSV file, with read errors as CsvError.

    A UTF-8 byte-order mark (as spreadsheets save) is dropped; the separator is the first of
    ',', ';', tab found in the header row.
    """
    with reading(path, CsvError, "CSV file"):
        try:
            with path.open(newline="", encoding=ENCODING) as handle:
                first = handle.readline()
                delimiter = next((d for d in DELIMITERS if d in first), ",")
                header = [h.strip() for h in next(csv.reader([first], delimiter=delimiter), [])]
                _check_header(path, header, delimiter)
                yield _Layout(header, delimiter), csv.reader(handle, delimiter=delimiter)
        except csv.Error as exc:
            raise CsvError(f"{path}: cannot read: {exc}") from None


def _check_header(path: Path, header: list[str], delimiter: str) -> None:
    if not any(header):
        raise CsvError(f"{path}: empty file, expected a header row")
    if all(_is_number(h, delimiter) for h in header):
        raise CsvError(
            f"{path}: the first row holds numbers, not column names: the file needs a header "
            f"row naming its columns (e.g. t,ax,ay,az)"
        )
    if not all(header):
        raise CsvError(f"{path}: the header row has an empty column name: {delimiter.join(header)}")
    repeated = sorted({h for h in header if header.count(h) > 1})
    if repeated:
        raise CsvError(f"{path}: the header names column {repeated[0]!r} more than once")


def _is_number(cell: str, delimiter: str) -> bool:
    try:
        _parse(cell, delimiter)
    except ValueError:
        return False
    return True


def _parse(cell: str, delimiter: str) -> float:
    text = cell.strip()
    if delimiter == ";" and "," in text and "." not in text:
        text = text.replace(",", ".", 1)  # a decimal comma
    return float(text)


def read_header(path: str | Path) -> list[str]:
    """The column names of a CSV file."""
    with _csv_rows(Path(path)) as (layout, _):
        return layout.header


def read_columns(path: str | Path, columns: Sequence[str]) -> dict[str, np.ndarray]:
    """Read the named columns of a CSV file as float arrays; every cell must be a finite number.

    Row numbers in errors count the header as row 1, as a spreadsheet shows them.
    """
    path = Path(path)
    with _csv_rows(path) as (layout, rows):
        header = layout.header
        missing = [c for c in columns if c not in header]
        if missing:
            raise CsvError(
                f"{path}: no column {', '.join(map(repr, missing))} (columns: {', '.join(header)})"
            )
        index = {c: header.index(c) for c in columns}
        values: dict[str, list[float]] = {c: [] for c in columns}
        n_rows = 0
        for row_number, row in enumerate(rows, start=2):
            if not row:
                continue
            if len(row) != len(header):
                raise CsvError(
                    f"{path}: row {row_number} has {len(row)} cells, the header has {len(header)}"
                )
            for name, i in index.items():
                values[name].append(_number(row[i], layout.delimiter, path, row_number, name))
            n_rows += 1
    if n_rows == 0:
        raise CsvError(f"{path}: no data rows")
    return {name: np.array(v) for name, v in values.items()}


def _number(cell: str, delimiter: str, path: Path, row_number: int, column: str) -> float:
    try:
        value = _parse(cell, delimiter)
    except ValueError:
        raise CsvError(
            f"{path}: row {row_number}, column {column!r}: {cell!r} is not a number"
        ) from None
    if not math.isfinite(value):
        raise CsvError(f"{path}: row {row_number}, column {column!r}: {cell.strip()} is not finite")
    return value


def sampling_rate_from_time(t_s: np.ndarray, tolerance: float = 0.01) -> float:
    """Sampling rate of a time column, which must increase in equal steps (within `tolerance`)."""
    if t_s.size < 2:
        raise CsvError("the time column needs at least two samples")
    dt = np.diff(t_s)
    mean_dt = (t_s[-1] - t_s[0]) / (t_s.size - 1)
    if mean_dt <= 0.0 or np.any(dt <= 0.0):
        i = int(np.argmax(dt <= 0.0))
        raise CsvError(f"time column does not increase at row {i + 3} (t = {t_s[i + 1]:g} s)")
    worst = int(np.argmax(np.abs(dt - mean_dt)))
    if abs(dt[worst] - mean_dt) > tolerance * mean_dt:
        raise CsvError(
            f"time column is not uniformly sampled: step of {dt[worst]:g} s at row {worst + 3} "
            f"against a mean step of {mean_dt:g} s (tolerance {tolerance:.0%})"
        )
    return 1.0 / mean_dt
