"""The XT28 suspension bus's frames (xt28.dbc, read with cantools): each message encoded with its
alive counter and checksum, and decoded only when both are right.

The checksum is CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF; check value 0x4B) over the
frame's 11-bit identifier (two bytes, little endian) and its data bytes other than the checksum's
own, so that a frame whose identifier or any bit was corrupted on the way, or data sent under
another message's identifier, is refused. The database is the project's, every message assumed
(the machine's own is not public).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import cantools

from xt28_common.errors import InputError

DATABASE = Path(__file__).with_name("xt28.dbc")
COUNTER, CRC = "counter", "crc"
COUNTER_MODULO = 16


class FrameError(InputError):
    """A frame that cannot be used: unknown identifier, wrong length, bad checksum."""


def crc8_sae_j1850(data: bytes) -> int:
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


@cache
def database(path: str | Path = DATABASE):
    """The bus's database (cantools), checked: every message has a counter and a checksum."""
    try:
        db = cantools.database.load_file(str(path))
    except (OSError, cantools.database.UnsupportedDatabaseFormatError) as exc:
        raise InputError(f"{path}: not a CAN database cantools reads ({exc})") from None
    for message in db.messages:
        names = {s.name for s in message.signals}
        if not {COUNTER, CRC} <= names:
            raise InputError(f"{path}: message {message.name} has no {COUNTER} and {CRC} signals")
    return db


@dataclass(frozen=True)
class Frame:
    """A decoded frame: its message's name, its signals (physical units, counter and checksum
    left out) and its alive counter."""

    name: str
    values: dict[str, float]
    counter: int


class Codec:
    """Encodes and decodes the messages of a database (`database()`'s by default)."""

    def __init__(self, path: str | Path = DATABASE) -> None:
        self.db = database(path)
        self._crc_byte = {}
        for message in self.db.messages:
            crc = message.get_signal_by_name(CRC)
            if crc.start % 8 or crc.length != 8:
                raise InputError(f"{path}: {message.name}'s {CRC} must be a whole byte")
            self._crc_byte[message.frame_id] = crc.start // 8

    def frame_id(self, name: str) -> int:
        return self.db.get_message_by_name(name).frame_id

    def encode(self, name: str, values: Mapping[str, float], counter: int) -> tuple[int, bytes]:
        """(identifier, data) of message `name` with `values` (clipped to the signals' ranges:
        a value beyond what the bus can carry goes as its limit), counter and checksum."""
        message = self.db.get_message_by_name(name)
        signals = {s.name: s for s in message.signals}
        clipped = {k: min(max(float(v), signals[k].minimum), signals[k].maximum)
                   for k, v in values.items()}  # fmt: skip
        data = bytearray(message.encode(clipped | {COUNTER: counter % COUNTER_MODULO, CRC: 0},
                                        scaling=True, strict=True))  # fmt: skip
        at = self._crc_byte[message.frame_id]
        data[at] = self._checksum(message.frame_id, data, at)
        return message.frame_id, bytes(data)

    def decode(self, frame_id: int, data: bytes) -> Frame:
        """The frame's message, refused (FrameError) if unknown, short or its checksum wrong."""
        try:
            message = self.db.get_message_by_frame_id(frame_id)
        except KeyError:
            raise FrameError(f"no message has the identifier 0x{frame_id:x}") from None
        if len(data) != message.length:
            raise FrameError(f"{message.name}: {len(data)} bytes, not {message.length}")
        at = self._crc_byte[frame_id]
        if data[at] != self._checksum(frame_id, data, at):
            raise FrameError(f"{message.name}: checksum error")
        values = message.decode(bytes(data), decode_choices=False)
        counter = int(values.pop(COUNTER))
        values.pop(CRC)
        return Frame(message.name, {k: float(v) for k, v in values.items()}, counter)

    @staticmethod
    def _checksum(frame_id: int, data: bytes | bytearray, at: int) -> int:
        covered = frame_id.to_bytes(2, "little") + bytes(data[:at]) + bytes(data[at + 1 :])
        return crc8_sae_j1850(covered)
