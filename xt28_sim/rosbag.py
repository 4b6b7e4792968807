"""rosbag2 bags with MCAP storage: what every run is recorded to (no rclpy needed).

Conventions (Jazzy's rosbag2_storage_mcap, see ros2-notes.md): a bag is a folder holding
`<name>_0.mcap` and `metadata.yaml`. The MCAP header profile is `ros2`; each message type has a
schema named `pkg/msg/Type` with encoding `ros2msg` whose data is the type's .msg text followed,
for every nested type, by a line of 80 '=' and `MSG: pkg/Type` and that type's text; channels
carry `cdr` messages (as rclpy serialises them) with the metadata `offered_qos_profiles` (a YAML
string) and `topic_type_hash` (RIHS01); a metadata record `rosbag2` holds `serialized_metadata`,
the content of metadata.yaml. Log times are nanoseconds (sim time for simulated runs). Message
definitions and type hashes come from the installed message packages (share/<pkg>/msg).

The writer takes messages already serialised, so the simulator and a graph recorder write the
same bytes; the reader gives them back and, from a truncated file, everything before the damage.
(rclpy's CDR aligns before an empty float64 sequence as Fast-CDR 2 does; some other decoders do
not, so recorded JointStates fill position, velocity and effort.)
"""

from __future__ import annotations

import json
import os
import re
import sys
from collections import Counter
from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import yaml
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

from xt28_metrics.errors import InputError

PRIMITIVES = {
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
}  # fmt: skip
SEPARATOR = "=" * 80
DISTRO = "jazzy"


class BagError(InputError):
    """A bag or message type that cannot be used."""


@dataclass(frozen=True)
class Qos:
    """The QoS a topic was offered with (rosbag2's YAML form)."""

    reliability: str = "reliable"
    durability: str = "volatile"
    history: str = "keep_last"
    depth: int = 10

    def yaml(self) -> str:
        codes = {"reliable": 1, "best_effort": 2, "transient_local": 1, "volatile": 2,
                 "keep_last": 1, "keep_all": 2}  # fmt: skip
        never = {"sec": 9223372036, "nsec": 854775807}
        profile = {
            "history": codes[self.history], "depth": self.depth,
            "reliability": codes[self.reliability], "durability": codes[self.durability],
            "deadline": never, "lifespan": never, "liveliness": 1,
            "liveliness_lease_duration": never, "avoid_ros_namespace_conventions": False,
        }  # fmt: skip
        return yaml.safe_dump([profile], sort_keys=False)


@dataclass(frozen=True)
class Topic:
    name: str
    type: str
    """ROS type, `pkg/msg/Type`."""
    qos: Qos = field(default_factory=Qos)


def _msg_path(type_name: str, suffix: str) -> Path:
    """share/<pkg>/msg/<Type><suffix> under AMENT_PREFIX_PATH (a ROS install) or this Python's
    prefix (the PyPI wheels)."""
    package, kind, name = _split(type_name)
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    for prefix in [*prefixes, sys.prefix]:
        path = Path(prefix) / "share" / package / kind / f"{name}{suffix}"
        if path.is_file():
            return path
    raise BagError(f"unknown message type {type_name!r} (no share/{package}/{kind}/{name}{suffix})")


def _split(type_name: str) -> tuple[str, str, str]:
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise BagError(f"message type must look like pkg/msg/Type, got {type_name!r}")
    return parts[0], parts[1], parts[2]


def _dependencies(package: str, text: str) -> list[str]:
    """The non-primitive field types of a .msg text, as pkg/msg/Type (constants are primitive)."""
    found = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        base = re.sub(r"\[.*?\]$", "", line.split()[0]).split("<=")[0]
        if base in PRIMITIVES:
            continue
        pkg, name = base.split("/") if "/" in base else (package, base)
        found.append(f"{pkg}/msg/{name}")
    return found


@cache
def message_definition(type_name: str) -> str:
    """The ros2msg schema text of a type: its .msg and, after separators, every nested type's."""
    package, _, _ = _split(type_name)
    top = _msg_path(type_name, ".msg").read_text()
    sections, seen, queue = [], {type_name}, _dependencies(package, top)
    while queue:
        dependency = queue.pop(0)
        if dependency in seen:
            continue
        seen.add(dependency)
        text = _msg_path(dependency, ".msg").read_text()
        pkg, _, name = _split(dependency)
        sections.append(f"{SEPARATOR}\nMSG: {pkg}/{name}\n{text}")
        queue.extend(_dependencies(pkg, text))
    return "\n".join([top, *sections])


@cache
def type_hash(type_name: str) -> str:
    """RIHS01 type-description hash, from the package's generated type description."""
    description = json.loads(_msg_path(type_name, ".json").read_text())
    for entry in description.get("type_hashes", []):
        if entry["type_name"] == type_name:
            return entry["hash_string"]
    raise BagError(f"no type hash for {type_name}")


class BagWriter:
    """Write one bag folder; `close` writes the rosbag2 metadata (also on an error)."""

    def __init__(
        self,
        folder: str | Path,
        topics: list[Topic],
        custom_data: dict[str, str],
        compression: str = "zstd",
        chunk_size_bytes: int = 256 * 1024,
    ) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.file_name = f"{self.folder.name}_0.mcap"
        self._stream = (self.folder / self.file_name).open("wb")
        kinds = {"zstd": CompressionType.ZSTD, "lz4": CompressionType.LZ4,
                 "none": CompressionType.NONE}  # fmt: skip
        if compression not in kinds:
            raise BagError(f"compression must be zstd, lz4 or none, got {compression!r}")
        # Smallish chunks: a truncated bag keeps all but its last chunk.
        self._writer = Writer(
            self._stream, chunk_size=chunk_size_bytes, compression=kinds[compression]
        )
        self._writer.start(profile="ros2", library="xt28")
        self.topics = {t.name: t for t in topics}
        self.custom_data = {str(k): str(v) for k, v in custom_data.items()}
        self._channels: dict[str, int] = {}
        schemas: dict[str, int] = {}
        for topic in topics:
            if topic.type not in schemas:
                schemas[topic.type] = self._writer.register_schema(
                    topic.type, "ros2msg", message_definition(topic.type).encode()
                )
            metadata = {
                "offered_qos_profiles": topic.qos.yaml(),
                "topic_type_hash": type_hash(topic.type),
            }
            self._channels[topic.name] = self._writer.register_channel(
                topic.name, "cdr", schemas[topic.type], metadata
            )
        self.counts: Counter[str] = Counter()
        self.first_ns: int | None = None
        self.last_ns = 0
        self._closed = False

    def write(self, topic: str, data: bytes, log_time_ns: int) -> None:
        channel = self._channels.get(topic)
        if channel is None:
            raise BagError(f"topic {topic!r} was not declared for this bag")
        self._writer.add_message(channel, log_time_ns, data, log_time_ns, self.counts[topic])
        self.counts[topic] += 1
        self.first_ns = log_time_ns if self.first_ns is None else min(self.first_ns, log_time_ns)
        self.last_ns = max(self.last_ns, log_time_ns)

    def close(self, **custom_data: str) -> Path:
        """Finish the bag; extra custom data (a run's status) is added first."""
        if self._closed:
            return self.folder
        self.custom_data |= {k: str(v) for k, v in custom_data.items()}
        text = yaml.safe_dump(self._metadata(), sort_keys=False)
        self._writer.add_metadata("rosbag2", {"serialized_metadata": text})
        self._writer.finish()
        self._stream.close()
        (self.folder / "metadata.yaml").write_text(text)
        self._closed = True
        return self.folder

    def _metadata(self) -> dict:
        start = self.first_ns or 0
        duration = self.last_ns - start if self.first_ns is not None else 0
        total = sum(self.counts.values())
        return {
            "rosbag2_bagfile_information": {
                "version": 9,
                "storage_identifier": "mcap",
                "duration": {"nanoseconds": duration},
                "starting_time": {"nanoseconds_since_epoch": start},
                "message_count": total,
                "topics_with_message_count": [
                    {
                        "topic_metadata": {
                            "name": t.name,
                            "type": t.type,
                            "serialization_format": "cdr",
                            "offered_qos_profiles": t.qos.yaml(),
                            "type_description_hash": type_hash(t.type),
                        },
                        "message_count": self.counts[t.name],
                    }
                    for t in self.topics.values()
                ],
                "compression_format": "",
                "compression_mode": "",
                "relative_file_paths": [self.file_name],
                "files": [
                    {
                        "path": self.file_name,
                        "starting_time": {"nanoseconds_since_epoch": start},
                        "duration": {"nanoseconds": duration},
                        "message_count": total,
                    }
                ],
                "custom_data": self.custom_data,
                "ros_distro": DISTRO,
            }
        }


@dataclass(frozen=True)
class BagMessage:
    topic: str
    type: str
    data: bytes
    log_time_ns: int


def bag_file(folder: str | Path) -> Path:
    """The .mcap file of a bag folder (or the file itself)."""
    path = Path(folder)
    if path.is_file():
        return path
    files = sorted(path.glob("*.mcap")) if path.is_dir() else []
    if not files:
        raise BagError(f"{path}: no such bag (a folder with an .mcap file, or the file)")
    return files[0]


def read_messages(folder: str | Path, topics: set[str] | None = None) -> Iterator[BagMessage]:
    """Messages in the order written; a truncated file yields what it holds, then raises."""
    path = bag_file(folder)
    schemas: dict[int, str] = {}
    channels: dict[int, tuple[str, int]] = {}
    with path.open("rb") as stream:
        try:
            for record in StreamReader(stream).records:  # sequential: reads on to the damage
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    channels[record.id] = (record.topic, record.schema_id)
                elif isinstance(record, Message):
                    topic, schema = channels[record.channel_id]
                    if topics is None or topic in topics:
                        yield BagMessage(topic, schemas[schema], record.data, record.log_time)
        except (McapError, EOFError, ValueError, KeyError) as exc:
            raise BagError(f"{path}: damaged bag ({exc!r}); what came before was read") from None


def read_metadata(folder: str | Path) -> dict:
    """The rosbag2 metadata (metadata.yaml, or the file's own `rosbag2` record)."""
    path = Path(folder)
    side = path / "metadata.yaml" if path.is_dir() else path.parent / "metadata.yaml"
    if side.is_file():
        return yaml.safe_load(side.read_text())["rosbag2_bagfile_information"]
    with bag_file(path).open("rb") as stream:
        try:
            for record in make_reader(stream).iter_metadata():
                if record.name == "rosbag2":
                    return yaml.safe_load(record.metadata["serialized_metadata"])[
                        "rosbag2_bagfile_information"
                    ]
        except (McapError, EOFError, ValueError) as exc:
            raise BagError(f"{path}: damaged bag ({exc})") from None
    raise BagError(f"{path}: no rosbag2 metadata")
