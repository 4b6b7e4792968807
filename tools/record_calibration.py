"""Run docs/validation.md's calibration to the paper and record it: docs/measured/NAME.json.

Runs `xt28 calibrate` with the given arguments (the defaults: the three chosen parameters of
docs/validation.md, "Calibrated to the paper") into `--out`, timed, and writes its
calibration.json (parameters, starts, costs, residuals) with the minutes it took, the command,
the date and the commit. docs/validation.md's calibration tables are these figures
(test/unit/test_docs.py holds them to it); the output folder stays for `xt28 study
--calibration`.

Run: `python tools/record_calibration.py [--all] [--out DIR]` (about 2 minutes on 2 cores; `--all`
fits the seven assumed parameters of "all the assumptions at once", about a minute).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))  # the one writer of measured files, the benchmarks'
from measured import write  # noqa: E402

PAPER_FIT = ["--targets", "baez_table1", "--fit", "terrain.obstacle_height_scale=0.5:2.5",
             "--fit", "tire.vertical_stiffness_n_per_m=3e5:1.6e6",
             "--fit", "sensors.seat_position_m[2]=2.2:3.2", "--starts", "4"]  # fmt: skip
"""The fit of docs/validation.md: the three chosen parameters, four starts."""
ALL_ASSUMED = ["--targets", "baez_table1", "--fit", "tire.vertical_stiffness_n_per_m=4e5:1.6e6",
               "--fit", "tire.vertical_damping_n_s_per_m=1e3:2e4",
               "--fit", "terrain.obstacle_height_scale=0.5:2.5",
               "--fit", "terrain.obstacle_length_scale=0.4:2.5",
               "--fit", "sensors.seat_position_m[0]=1.5:3.5",
               "--fit", "sensors.seat_position_m[2]=2.2:3.2",
               "--fit", "tire.cam_length_per_radius=0.3:1.5", "--starts", "3"]  # fmt: skip
"""docs/validation.md's "all the assumptions at once": seven parameters, three starts."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, help="default: bags/calibration_paper[_all]")
    parser.add_argument(
        "--all",
        action="store_true",
        help="the seven assumed parameters (calibration_paper_all) instead",
    )
    args = parser.parse_args()
    name = "calibration_paper_all" if args.all else "calibration_paper"
    fit = ALL_ASSUMED if args.all else PAPER_FIT
    out = args.out or ROOT / "bags" / name
    command = ["xt28", "calibrate", *fit, "--out", str(out), "--overwrite"]
    started = time.monotonic()
    done = subprocess.run([str(Path(sys.executable).parent / "xt28"), *command[1:]],
                          stderr=subprocess.PIPE, text=True)  # fmt: skip
    minutes = (time.monotonic() - started) / 60.0
    if done.returncode != 0:
        sys.exit(f"{' '.join(command)} failed:\n{done.stderr[-4000:]}")
    calibration = json.loads((out / "calibration.json").read_text())
    write(name, " ".join(command[:-3]) + " --out DIR",
          {"minutes": round(minutes, 2), "calibration": calibration})  # fmt: skip
    print(f"{minutes:.1f} min; the calibration in {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
