"""How long the README's two commands take on a fresh clone with an empty kernel cache.

Clones this checkout's HEAD twice into a temporary folder and, in the first, times the phases
of `make demo` (the set-up: venv, pinned dependencies and the pybullet bridge; `make kernels`,
the one-time compile; the quick study) and, in the second, `make test` whole; and, after the
set-up, the README's first `xt28 simulate` on a cache of its own (what a first run compiles,
and how the run counts it apart). Each clone gets
an empty kernel cache of its own (NUMBA_CACHE_DIR); pip's download cache is the machine's, as
on any machine that has installed Python packages before. Writes the figures, the commit and
the date to docs/measured/fresh_clone.json, which the README and docs/performance.md quote
(test/unit/test_docs.py holds them to it).

Run: `python tools/fresh_clone_timing.py [--no-test]` (about 12 minutes on 2 cores).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))  # the one writer of measured files, the benchmarks'
from measured import write  # noqa: E402

FIRST_RUN = ["simulate", "--terrain", "track", "--speed", "0.5", "--duration", "30",
             "--suspension", "active", "--controller", "l_egh"]  # fmt: skip
"""The README's first `xt28 simulate`."""


def timed(command: list[str], cwd: Path, env: dict) -> tuple[float, str]:
    """Wall time of a command (it must succeed) and its output."""
    started = time.monotonic()
    done = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True)
    took = time.monotonic() - started
    if done.returncode != 0:
        sys.exit(
            f"{' '.join(command)} failed in {cwd}:\n{done.stdout[-2000:]}{done.stderr[-4000:]}"
        )
    return took, done.stdout + done.stderr


def clone(into: Path) -> dict:
    """A fresh clone of HEAD at `into` and its environment (an empty kernel cache)."""
    subprocess.run(["git", "clone", "--quiet", str(ROOT), str(into)], check=True)
    return os.environ | {"NUMBA_CACHE_DIR": str(into.parent / f"{into.name}-kernels")}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-test", action="store_true", help="time make demo only")
    args = parser.parse_args()
    result: dict = {}
    with tempfile.TemporaryDirectory(prefix="xt28-fresh-") as tmp:
        demo = Path(tmp) / "demo"
        env = clone(demo)
        set_up = [".venv/.xt28-installed", "xt28_sim/physics/xt28-bullet-bridge.so"]
        setup, _ = timed(["make", *set_up], demo, env)
        first = Path(tmp) / "first-run"  # the README's first run on a cache of its own, cold
        cold = env | {"NUMBA_CACHE_DIR": str(Path(tmp) / "first-run-kernels")}
        xt28 = str(demo / ".venv" / "bin" / "xt28")
        wall, _ = timed([xt28, *FIRST_RUN, "--out", str(first)], demo, cold)
        metrics = json.loads((first / "metrics.json").read_text())
        result["first_run"] = {"command": " ".join(["xt28", *FIRST_RUN]),
                               "total_s": round(wall, 1),
                               "compile_time_s": round(metrics["compile_time_s"], 1),
                               "wall_time_s": round(metrics["wall_time_s"], 2)}  # fmt: skip
        kernels, _ = timed(["make", "kernels"], demo, env)
        study, output = timed(["make", "demo"], demo, env)
        minutes = re.search(r"study quick: ([\d.]+) min", output)
        result["make_demo"] = {
            "setup_s": round(setup, 1),
            "kernels_s": round(kernels, 1),
            "study_s": round(study, 1),
            "total_s": round(setup + kernels + study, 1),
            "study_reported_min": float(minutes[1]) if minutes else None,
        }
        print(f"make demo: {result['make_demo']}", file=sys.stderr)
        if not args.no_test:
            test = Path(tmp) / "test"
            total, output = timed(["make", "test"], test, clone(test))
            counts = re.findall(r"(\d+) passed", output)
            result["make_test"] = {"total_s": round(total, 1), "passed": [int(c) for c in counts]}
            print(f"make test: {result['make_test']}", file=sys.stderr)
    write("fresh_clone", "python tools/fresh_clone_timing.py", result)


if __name__ == "__main__":
    main()
