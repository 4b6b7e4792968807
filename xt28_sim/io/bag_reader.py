"""Reading rosbag2 bags, whoever wrote them: xt28, `ros2 bag record`, rosbags (`rosbags-convert`).

A bag is a folder with metadata.yaml and its storage file, or the file alone: MCAP (`.mcap`) or
sqlite3 (`.db3`). Metadata versions up to 9 are read, QoS in either form; topic names are
matched with or without their leading slash and under a namespace (`seat/imu` finds `/seat/imu`
or `/xt28/seat/imu`; two candidates are an error naming both). A metadata.yaml that is missing,
empty or broken is replaced by what the storage file holds (its `rosbag2` record, else its
channels), with a note saying so.

Messages are read in file order up to the first damage. A file that ends at a record boundary
without its summary was cut off while it was written (a killed recorder: its status says
`recording`): everything in it is read and the bag is `incomplete`. Damage inside the file (a
bad checksum, an undecodable chunk, a record cut in the middle) stops the reading there: what
came before is given, and `Bag.damage` says where and how far the reading got.
"""

from __future__ import annotations

import contextlib
import math
import sqlite3
import struct
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Footer, Message, Schema
from mcap.stream_reader import StreamReader, breakup_chunk
from zstandard import ZstdError

from xt28_common.errors import BagError, InputError
from xt28_common.topics import Qos, absolute
from xt28_common.yaml_file import read_yaml
from xt28_sim.io.rosbag import RECORDING, parse_offered

STORAGE = {".mcap": "mcap", ".db3": "sqlite3"}
DAMAGE = (McapError, EOFError, ValueError, KeyError, OSError, MemoryError, OverflowError,
          struct.error, RuntimeError, ZstdError)  # fmt: skip
"""What reading a damaged MCAP file raises: the mcap reader's errors, a length or field cut
short or past the file, and the decompressors' errors (zstd's; lz4's are RuntimeErrors) on a
corrupted chunk."""
FINISHED = ("finished", "closed")
"""Statuses of a bag whose writer closed it after a complete run."""


@dataclass(frozen=True)
class BagMessage:
    topic: str
    """As recorded (absolute)."""
    type: str
    data: bytes
    log_time_ns: int


@dataclass(frozen=True)
class BagTopic:
    name: str
    type: str
    qos: Qos
    count: int | None
    """Messages the metadata counts (None: it does not say)."""


@dataclass
class Bag:
    """An opened bag: its storage file, its metadata (or what the file says) and its topics."""

    path: Path
    file: Path
    storage: str
    info: dict[str, Any]
    """rosbag2_bagfile_information (rebuilt from the file when the metadata.yaml is unusable)."""
    topics: dict[str, BagTopic]
    notes: list[str] = field(default_factory=list)
    """What a reader should know: metadata rebuilt, the bag not closed."""
    metadata_damage: str | None = None
    """Why metadata.yaml could not be used (the storage file's own records were)."""
    data_damage: str | None = None
    """Set once reading stopped at damage in the storage file: where, and how far it got."""
    read: int = 0
    """Messages read so far."""
    last_log_time_ns: int | None = None

    @property
    def custom_data(self) -> dict[str, str]:
        return self.info.get("custom_data") or {}

    @property
    def status(self) -> str:
        """The writer's word on the run (`finished`, `interrupted`, `recording` if never
        closed, ...); `unknown` when the writer kept none (ros2 bag record, rosbags)."""
        return str(self.custom_data.get("status", "unknown"))

    @property
    def complete(self) -> bool:
        return self.damage is None and self.status not in ("recording", "interrupted", "incomplete")

    def resolve(self, name: str) -> str | None:
        """The bag's topic for `name` (relative or absolute), or None if it has none."""
        wanted = absolute(name)
        if wanted in self.topics:
            return wanted
        found = [t for t in self.topics if t.endswith(wanted)]
        if len(found) > 1:
            raise BagError(f"{self.path}: {name} matches {', '.join(found)}: name one in full")
        return found[0] if found else None

    def messages(self, topics: set[str] | None = None) -> Iterator[BagMessage]:
        """Messages in file order (of `topics`, names as recorded), up to any damage."""
        reading = _mcap_messages if self.storage == "mcap" else _sqlite_messages
        for message in reading(self, topics):
            self.read += 1
            self.last_log_time_ns = message.log_time_ns
            yield message

    def how_far(self) -> str:
        """How much was read, for messages about damage."""
        if self.last_log_time_ns is None:
            return "no message could be read"
        start = (self.info.get("starting_time") or {}).get("nanoseconds_since_epoch") or 0
        return (
            f"{self.read} messages read, up to t = {(self.last_log_time_ns - start) * 1e-9:.3f} s"
        )

    @property
    def damage(self) -> str | None:
        """What is damaged, and how far the reading got (None: nothing)."""
        if self.data_damage:
            return self.data_damage
        if self.metadata_damage:
            return (f"damaged metadata.yaml ({self.metadata_damage}); the storage file was read "
                    f"instead: {self.how_far()}")  # fmt: skip
        return None

    def _damaged(self, where: str, reason: str) -> None:
        self.data_damage = f"damaged at {where} ({reason}): {self.how_far()}"


def bag_file(path: str | Path) -> Path:
    """The storage file of a bag folder (or the file itself)."""
    path = Path(path)
    if path.is_file():
        if path.suffix not in STORAGE:
            raise BagError(f"{path}: not a bag file (.mcap or .db3)")
        return path
    files = sorted(f for s in STORAGE for f in path.glob(f"*{s}")) if path.is_dir() else []
    if not files:
        raise BagError(f"{path}: no such bag (a folder with an .mcap or .db3 file, or the file)")
    return files[0]


def open_bag(path: str | Path) -> Bag:
    """Open a bag for reading (nothing is read but its metadata)."""
    path = Path(path)
    file = bag_file(path)
    storage = STORAGE[file.suffix]
    notes: list[str] = []
    info, problem = _metadata_yaml(file.parent / "metadata.yaml", notes)
    if info is None:
        info = _mcap_metadata(file, notes) if storage == "mcap" else _sqlite_metadata(file, notes)
    bag = Bag(path, file, storage, info, _topics(info), notes, problem)
    if storage == "mcap" and not bag.topics:
        bag.info["topics_with_message_count"] = _mcap_channels(file)
        bag.topics = _topics(bag.info)
    if bag.status == RECORDING:
        _reindex(bag)
        bag.notes.append(
            "the bag was never closed (status recording): its writer was killed, or is still "
            f"writing; it holds what reached the disk ({bag.info['message_count']} messages, "
            "counted from the file)"
        )
    return bag


def _reindex(bag: Bag) -> None:
    """Counts, start and duration of a bag never closed, from its file (as `ros2 bag reindex`
    would): its metadata.yaml may lag the file by the chunk its writer was killed after."""
    counts: dict[str, int] = dict.fromkeys(bag.topics, 0)
    first = last = None
    for message in bag.messages():
        counts[message.topic] = counts.get(message.topic, 0) + 1
        first = message.log_time_ns if first is None else min(first, message.log_time_ns)
        last = message.log_time_ns if last is None else max(last, message.log_time_ns)
    bag.read, bag.last_log_time_ns = 0, None
    bag.info["message_count"] = sum(counts.values())
    bag.info["starting_time"] = {"nanoseconds_since_epoch": first or 0}
    bag.info["duration"] = {"nanoseconds": (last - first) if first is not None else 0}
    for entry in bag.info.get("topics_with_message_count") or []:
        name = absolute(str(((entry or {}).get("topic_metadata") or {}).get("name", "")))
        if name in counts:
            entry["message_count"] = counts[name]
    bag.topics = _topics(bag.info)


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The rosbag2 metadata of a bag (or what its file says, if metadata.yaml is unusable)."""
    return open_bag(path).info


def read_messages(path: str | Path, topics: set[str] | None = None) -> Iterator[BagMessage]:
    """Messages in file order; at damage, what came before, then BagError saying how far."""
    bag = open_bag(path)
    yield from bag.messages(None if topics is None else {absolute(t) for t in topics})
    if bag.damage:
        raise BagError(f"{bag.file}: {bag.damage}")


# -- metadata ----------------------------------------------------------------------------------


def _metadata_yaml(path: Path, notes: list[str]) -> tuple[dict | None, str | None]:
    """The metadata, or None and why it is unusable (None: there is none, which is noted)."""
    if not path.is_file():
        notes.append("no metadata.yaml: the topics come from the storage file")
        return None, None
    try:
        document = read_yaml(path, "metadata.yaml")
        info = document["rosbag2_bagfile_information"]
        if not isinstance(info, dict) or not isinstance(
            info.get("topics_with_message_count", []), list
        ):
            raise TypeError("not a rosbag2 metadata mapping")
    except InputError as exc:
        return None, str(exc).removeprefix(f"{path}: ")
    except (TypeError, KeyError) as exc:
        reason = type(exc).__name__ if not str(exc) else str(exc).splitlines()[0]
        return None, reason or "empty"
    return info, None


def _topics(info: dict) -> dict[str, BagTopic]:
    topics = {}
    for entry in info.get("topics_with_message_count") or []:
        meta = (entry or {}).get("topic_metadata") or {}
        if not meta.get("name") or not meta.get("type"):
            continue
        name = absolute(str(meta["name"]))
        count = entry.get("message_count")
        qos = parse_offered(meta.get("offered_qos_profiles"))
        topics[name] = BagTopic(
            name, str(meta["type"]), qos, count if isinstance(count, int) else None
        )
    return topics


def _mcap_metadata(file: Path, notes: list[str]) -> dict:
    """The file's `rosbag2` metadata record, if its summary can be read."""
    with contextlib.suppress(McapError, EOFError, ValueError, OSError, yaml.YAMLError), \
            file.open("rb") as stream:  # fmt: skip
        for record in make_reader(stream).iter_metadata():
            if record.name == "rosbag2":
                info = yaml.safe_load(record.metadata["serialized_metadata"])
                return info.get("rosbag2_bagfile_information", info)
    notes.append("the MCAP file has no readable summary: its topics are read from its records")
    return {"storage_identifier": "mcap", "custom_data": {}}


def _mcap_channels(file: Path) -> list[dict]:
    """Topics from the channel and schema records as far as they can be read."""
    schemas, found = {}, {}
    with file.open("rb") as stream:
        try:
            for record in StreamReader(stream, validate_crcs=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel) and record.topic not in found:
                    found[record.topic] = {
                        "topic_metadata": {
                            "name": record.topic,
                            "type": schemas.get(record.schema_id, ""),
                            "serialization_format": record.message_encoding,
                            "offered_qos_profiles": record.metadata.get("offered_qos_profiles"),
                        },
                        "message_count": None,
                    }
        except DAMAGE:
            pass
    return list(found.values())


def _sqlite_metadata(file: Path, notes: list[str]) -> dict:
    """The topics table of a .db3 file (rosbag2's sqlite3 storage)."""
    try:
        with contextlib.closing(_connect(file)) as db:
            rows = db.execute(
                "SELECT name, type, serialization_format, offered_qos_profiles FROM topics"
            ).fetchall()
    except sqlite3.Error as exc:
        raise BagError(f"{file}: not a readable sqlite3 bag ({exc})") from None
    return {
        "storage_identifier": "sqlite3",
        "custom_data": {},
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": n,
                    "type": t,
                    "serialization_format": f,
                    "offered_qos_profiles": q,
                },
                "message_count": None,
            }
            for n, t, f, q in rows
        ],
    }


# -- messages ----------------------------------------------------------------------------------


def _mcap_messages(bag: Bag, topics: set[str] | None) -> Iterator[BagMessage]:
    size = bag.file.stat().st_size
    schemas: dict[int, str] = {}
    channels: dict[int, tuple[str, int]] = {}
    with bag.file.open("rb") as stream:
        end = 0  # the end of the last record read whole
        reader = StreamReader(stream, emit_chunks=True, validate_crcs=True,
                              record_size_limit=size)  # fmt: skip
        try:
            for record in reader.records:
                chunk = isinstance(record, Chunk)
                inner = breakup_chunk(record, validate_crc=True) if chunk else [record]
                end = stream.tell()
                for item in inner:
                    if isinstance(item, Schema):
                        schemas[item.id] = item.name
                    elif isinstance(item, Channel):
                        channels[item.id] = (absolute(item.topic), item.schema_id)
                    elif isinstance(item, Message) and item.channel_id in channels:
                        topic, schema = channels[item.channel_id]
                        if topics is None or topic in topics:
                            yield BagMessage(topic, schemas.get(schema, ""), item.data,
                                             item.log_time)  # fmt: skip
                if isinstance(record, Footer):
                    return
        except DAMAGE as exc:
            reason = type(exc).__name__ + (f": {exc}" if str(exc) else "")
            if end == size and bag.status == RECORDING:  # cut between records while written
                bag.notes.append(f"the MCAP file ends without its summary: {bag.how_far()}")
                return
            where = "its end (no summary: cut short)" if end == size else f"byte {end} of {size}"
            bag._damaged(where, reason)


def _connect(file: Path) -> sqlite3.Connection:
    return sqlite3.connect(f"file:{file}?mode=ro", uri=True)


def _sqlite_messages(bag: Bag, topics: set[str] | None) -> Iterator[BagMessage]:
    try:
        with contextlib.closing(_connect(bag.file)) as db:
            names = {
                i: (absolute(n), t) for i, n, t in db.execute("SELECT id, name, type FROM topics")
            }
            for topic_id, timestamp, data in db.execute(
                "SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id"
            ):
                topic, kind = names.get(topic_id, ("", ""))
                if topic and (topics is None or topic in topics):
                    yield BagMessage(topic, kind, bytes(data), int(timestamp))
    except sqlite3.Error as exc:
        bag._damaged("the sqlite3 file", str(exc))


def check_rate(rate: float) -> float:
    if not (math.isfinite(rate) and rate > 0.0):
        raise BagError(
            f"--rate must be positive, got {rate:g} (as for ros2 bag play; replay fast with a "
            "large rate, e.g. 20, and subscribers with queues deep enough for it)"
        )
    return rate


def paced(messages: Iterable[BagMessage], rate: float) -> Iterator[BagMessage]:
    """The messages as they come due at `rate` times their recorded pace (by log time, from the
    first), on the monotonic clock: a replay's."""
    start_wall, start_log = time.monotonic(), None
    for message in messages:
        if start_log is None:
            start_log = message.log_time_ns
        delay = start_wall + (message.log_time_ns - start_log) * 1e-9 / rate - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        yield message
