"""The fingerprint of xt28's results, for changes that must not alter them (refactors).

Runs a fixed set of scenarios through the command line (`xt28 simulate`, `xt28 run`, `xt28
metrics`, `xt28 replay --check-controller`) and prints, per scenario, SHA-256 digests of what
they wrote: metrics.json without its wall time, every array of timeseries.npz, and the bag's
messages (topic, log time, serialised data) in file order with its channels (QoS) and schemas,
which leaves out metadata.yaml's dates. Two checkouts whose fingerprints are equal gave the
same results bit for bit.

Run: `python tools/results_fingerprint.py [--out FILE.json] [--compare OTHER.json]`
(about a minute on one core); `--study DIR` adds the digest of a study's table1.json.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from mcap.reader import make_reader

BIN = Path(sys.executable).parent
SCENARIOS = {
    "passive_track_point": ["simulate", "--speed", "0.5", "--duration", "20"],
    "passive_track_enveloping": ["simulate", "--speed", "0.5", "--duration", "8",
                                 "--tire", "enveloping"],
    "unsuspended_class_f": ["simulate", "--terrain", "iso8608", "--speed", "1.667",
                            "--duration", "14", "--suspension", "unsuspended"],
    "semi_active_egh_track": ["simulate", "--speed", "0.5", "--duration", "10",
                              "--suspension", "semi_active", "--controller", "egh"],
    "active_l_egh_class_f": ["simulate", "--terrain", "iso8608", "--speed", "1.667",
                             "--duration", "14", "--suspension", "active",
                             "--controller", "l_egh",
                             "--set", "tire.vertical_damping_n_s_per_m=3000"],
    "graph_active_l_egh_track": ["run", "--speed", "0.5", "--duration", "6",
                                 "--suspension", "active", "--controller", "l_egh"],
}  # fmt: skip
VOLATILE = ("wall_time_s", "compile_time_s")
"""Fields of metrics.json that differ between two runs of the same thing."""


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def bag_digest(bag: Path) -> str:
    h = hashlib.sha256()
    for file in sorted(bag.glob("*.mcap")):
        with file.open("rb") as stream:
            reader = make_reader(stream)
            for _, channel, message in reader.iter_messages(log_time_order=False):
                h.update(channel.topic.encode())
                h.update(message.log_time.to_bytes(8, "little"))
                h.update(message.data)
            summary = reader.get_summary()
            for channel in sorted(summary.channels.values(), key=lambda c: c.topic):
                schema = summary.schemas[channel.schema_id]
                h.update(json.dumps([channel.topic, channel.metadata, schema.name]).encode())
                h.update(schema.data)
    return h.hexdigest()[:16]


def run_digests(out: Path) -> dict[str, str]:
    metrics = json.loads((out / "metrics.json").read_text())
    for key in VOLATILE:
        metrics.pop(key, None)
    found = {"metrics.json": digest(json.dumps(metrics, sort_keys=True).encode())}
    with np.load(out / "timeseries.npz") as series:
        for name in sorted(series.files):
            found[f"timeseries:{name}"] = digest(np.ascontiguousarray(series[name]).tobytes())
    found["bag"] = bag_digest(out / "bag")
    return found


def xt28(*args: str) -> str:
    done = subprocess.run([str(BIN / "xt28"), *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"xt28 {' '.join(args)} failed:\n{done.stderr}")
    return done.stdout


def fingerprint(study: Path | None) -> dict[str, dict[str, str]]:
    found: dict[str, dict[str, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in SCENARIOS.items():
            out = Path(tmp) / name
            xt28(*args, "--out", str(out))
            found[name] = run_digests(out)
            print(f"{name}: {found[name]['metrics.json']}", file=sys.stderr)
        bag = Path(tmp) / "active_l_egh_class_f" / "bag"
        found["metrics_of_bag"] = {"stdout": digest(xt28("metrics", str(bag)).encode())}
        check = xt28("replay", str(bag), "--check-controller")
        found["check_controller"] = {"stdout": digest(check.encode())}
    if study is not None:
        found["study"] = {"table1.json": digest((study / "table1.json").read_bytes())}
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="write the fingerprint to this JSON file")
    parser.add_argument("--compare", type=Path, help="a fingerprint to compare with")
    parser.add_argument("--study", type=Path, help="a study folder whose table1.json to add")
    args = parser.parse_args()
    found = fingerprint(args.study)
    text = json.dumps(found, indent=1, sort_keys=True)
    if args.out:
        args.out.write_text(text + "\n")
    print(text)
    if args.compare:
        other = json.loads(args.compare.read_text())
        differ = [f"{run}/{key}" for run in sorted(set(found) | set(other))
                  for key in sorted(set(found.get(run, {})) | set(other.get(run, {})))
                  if found.get(run, {}).get(key) != other.get(run, {}).get(key)]  # fmt: skip
        print("identical" if not differ else "differ: " + ", ".join(differ))
        sys.exit(1 if differ else 0)


if __name__ == "__main__":
    main()
