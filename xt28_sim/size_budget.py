"""What a run or a terrain would take, checked against what the machine has, before it starts.

Figures measured on this code (tracemalloc peaks and output sizes): generating an ISO 8608
profile peaks at about 160 B per grid sample (88 B kept); a run recording its time series keeps
about 1.1 kB per physics step (none without); a run's bag and time series file take about 400 kB
per simulated second on disk (a controlled 30 s run: 4.7 MB bag, 5.8 MB time series). A request
beyond the memory available (`MemAvailable`) or the free disk is refused with the estimate.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from xt28_common.errors import InputError

TERRAIN_BYTES_PER_SAMPLE = 160
RECORDED_BYTES_PER_STEP = 1100
DISK_BYTES_PER_SIM_SECOND = 400e3
HEADROOM = 0.8
"""Share of the available memory or disk a run may plan to use."""


def available_memory_bytes() -> float:
    """Memory the kernel says can be had without swapping (Linux), else the physical memory."""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                return float(line.split()[1]) * 1024
    except OSError:
        pass
    import os

    return float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))


def _gb(n: float) -> str:
    return f"{n / 1e9:.3g} GB"


def check_memory(estimate_bytes: float, what: str) -> None:
    available = available_memory_bytes()
    if estimate_bytes > HEADROOM * available:
        raise InputError(
            f"{what} would need about {_gb(estimate_bytes)} of memory; this machine has "
            f"{_gb(available)} available: make it shorter"
        )


def check_disk(estimate_bytes: float, folder: Path, what: str) -> None:
    existing = next((p for p in [folder, *folder.parents] if p.exists()), Path("."))
    free = shutil.disk_usage(existing).free
    if estimate_bytes > HEADROOM * free:
        raise InputError(
            f"{what} would write about {_gb(estimate_bytes)} to {existing}, which has "
            f"{_gb(free)} free: make it shorter, or record less (--no-bag, --no-timeseries)"
        )


def terrain_bytes(length_m: float, step_m: float) -> float:
    return TERRAIN_BYTES_PER_SAMPLE * length_m / step_m


def run_bytes(duration_s: float, step_s: float, record: bool) -> float:
    return RECORDED_BYTES_PER_STEP * duration_s / step_s if record else 0.0
