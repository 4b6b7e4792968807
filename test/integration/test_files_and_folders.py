"""Output folders, full disks, unwritable paths and sizes beyond the machine: one line, exit 2,
nothing mixed, nothing half written that says otherwise."""

import json
import resource
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from long_run import long_run

from xt28_cli.main import main
from xt28_sim.io.bag_reader import open_bag, read_metadata

BIN = Path(sys.executable).parent
ROOT = Path(__file__).resolve().parents[2]
RUN = ["simulate", "--speed", "0.5", "--duration", "2"]


def one_line_error(capsys, *args) -> str:
    assert main(list(args)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_a_run_folder_holding_a_run_is_refused_unless_overwrite_replaces_it(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*RUN, "--out", str(out)]) == 0
    capsys.readouterr()
    (out / "bag" / "stale.txt").write_text("from the earlier run")
    err = one_line_error(capsys, *RUN, "--suspension", "unsuspended", "--out", str(out))
    assert "is not empty" in err and "--overwrite" in err
    assert json.loads((out / "metrics.json").read_text())["run"]["suspension"] == "passive"
    assert main([*RUN, "--suspension", "unsuspended", "--out", str(out), "--overwrite"]) == 0
    assert json.loads((out / "metrics.json").read_text())["run"]["suspension"] == "unsuspended"
    assert not (out / "bag" / "stale.txt").exists()  # the old outputs went first
    assert json.loads(read_metadata(out / "bag")["custom_data"]["run"])["suspension"] == (
        "unsuspended"
    )


def test_a_folder_another_run_is_writing_is_refused(tmp_path, capsys):
    out = tmp_path / "busy"
    with long_run(out) as first:
        err = one_line_error(capsys, *RUN, "--out", str(out), "--overwrite")
        assert "being written by another xt28 run" in err and f"pid {first.pid}" in err
        first.send_signal(signal.SIGTERM)
    assert read_metadata(out / "bag")["custom_data"]["status"] == "interrupted"  # untouched


def _limit_file_size():
    """A disk that fills: writes past 300 kB fail (EFBIG) instead of killing the process."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (300_000, 300_000))


@pytest.mark.slow
def test_a_full_disk_is_one_line_and_the_bag_is_closed_as_far_as_it_got(tmp_path):
    out = tmp_path / "full"
    done = subprocess.run([str(BIN / "xt28"), "simulate", "--speed", "0.5", "--duration", "30",
                           "--no-timeseries", "--out", str(out)], capture_output=True, text=True,
                          preexec_fn=_limit_file_size, timeout=120, check=False)  # fmt: skip
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in done.stderr
    assert "cannot write the bag" in lines[0] and "File too large" in lines[0]
    info = read_metadata(out / "bag")
    assert info["custom_data"]["status"] == "failed"
    assert "File too large" in info["custom_data"]["error"]
    bag = open_bag(out / "bag")
    readable = sum(1 for _ in bag.messages())
    assert readable >= info["message_count"] > 0  # what the metadata counts is in the file


def test_an_unwritable_output_is_one_line(tmp_path, capsys):
    assert "/proc/x" in one_line_error(capsys, "terrain", "track", "--out", "/proc/x")


def test_sizes_beyond_the_machine_are_refused_with_the_estimate(tmp_path, capsys):
    err = one_line_error(capsys, "terrain", "iso8608", "--length", "1e7", "--out",
                         str(tmp_path / "t.csv"))  # fmt: skip
    assert "would need about" in err and "GB of memory" in err
    err = one_line_error(capsys, "simulate", "--terrain", "iso8608", "--speed", "10",
                         "--duration", "1e6", "--out", str(tmp_path / "s"))  # fmt: skip
    assert "would need about" in err and "GB" in err
    assert not (tmp_path / "s").exists() and not (tmp_path / "t.csv").exists()


def test_the_recorder_writes_under_bags_by_default_and_no_bag_folder_is_shipped():
    tracked = subprocess.run(["git", "ls-files", "bag"], cwd=ROOT, capture_output=True,
                             text=True, check=False)  # fmt: skip
    assert tracked.stdout == ""  # nothing committed at the root's bag/
    from xt28_sim.ros.recorder_node import default_bag_folder

    folder = Path(default_bag_folder("active"))
    assert folder.parts[0] == "bags" and folder.name.endswith("-active-recorded")
