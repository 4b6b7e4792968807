"""Reading the text of an input file: UTF-8 (a byte-order mark dropped), or an error that says
which encoding it found and what to do. The one place the CSV and the YAML readers decode."""

from __future__ import annotations

from contextlib import contextmanager
from pathlib import Path

from xt28_common.errors import InputError

ENCODING = "utf-8-sig"
"""UTF-8, with or without the byte-order mark spreadsheets and some editors write."""
FOREIGN_MARKS = {  # byte-order marks of encodings that are not UTF-8, longest first
    b"\xff\xfe\x00\x00": "UTF-32", b"\x00\x00\xfe\xff": "UTF-32",
    b"\xff\xfe": "UTF-16", b"\xfe\xff": "UTF-16",
}  # fmt: skip


def encoding_problem(path: Path, exc: UnicodeDecodeError) -> str:
    """One line: where the file stops being UTF-8, and what it seems to be instead."""
    try:
        with path.open("rb") as handle:
            head = handle.read(4)
    except OSError:
        head = b""
    found = next((name for mark, name in FOREIGN_MARKS.items() if head.startswith(mark)), None)
    what = (
        f"{found} text (as some Windows editors save it)"
        if found
        else f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start})"
    )
    return f"{path}: {what}; save it as UTF-8"


@contextmanager
def reading(path: Path, error: type[InputError] = InputError, what: str = "file"):
    """Read errors inside the block as `error`, one line naming the file: missing, a folder,
    not UTF-8 (`encoding_problem`), unreadable."""
    try:
        yield
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a {what}") from None
    except UnicodeDecodeError as exc:
        raise error(encoding_problem(path, exc)) from None
    except OSError as exc:
        raise error(f"{path}: cannot read: {exc.strerror or exc}") from None


def read_text(path: str | Path, error: type[InputError] = InputError) -> str:
    """The file's text; `error` naming the file if it is missing, unreadable or not UTF-8."""
    path = Path(path)
    with reading(path, error):
        return path.read_text(encoding=ENCODING)
