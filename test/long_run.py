"""A long `xt28 simulate` in a process of its own, for tests that stop, kill or race a run."""

import subprocess
import sys
import time
from contextlib import contextmanager
from pathlib import Path

import yaml

BIN = Path(sys.executable).parent


def _recorded(metadata) -> int:
    """The message count metadata.yaml gives (its writer rewrites it whole as it records), read
    as it is: the bag reader would recount a bag still recording from its file, which takes
    longer than the run has left."""
    try:
        info = yaml.safe_load(metadata.read_text())
    except (OSError, yaml.YAMLError):
        return 0
    return int(info["rosbag2_bagfile_information"]["message_count"])


@contextmanager
def long_run(out: Path, messages: int = 1):
    """`xt28 simulate` of 200 s of the test track at 0.1 m/s (its metrics start at once) into
    `out`, once its bag holds `messages`; on the way out it is given 30 s to end (the test
    stopped it), then killed."""
    process = subprocess.Popen([str(BIN / "xt28"), "simulate", "--terrain", "track", "--speed",
                                "0.1", "--duration", "200", "--out", str(out)],
                               stderr=subprocess.PIPE, text=True)  # fmt: skip
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if _recorded(out / "bag" / "metadata.yaml") >= messages:
                break
            time.sleep(0.1)
        else:
            raise AssertionError(f"the run did not record {messages} messages in 60 s")
        yield process
    finally:
        try:
            process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
