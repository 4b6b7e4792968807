"""`xt28 terrain iso8608|track --out FILE.csv [--plot FILE.png]`: write terrain profiles."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from xt28_sim.terrain.iso8608 import CLASS_GD_N0_M3, COHERENCE_MODES, Iso8608Spec, generate
from xt28_sim.terrain.plot import plot_terrain
from xt28_sim.terrain.test_track import load_test_track


def add_arguments(parser: argparse.ArgumentParser) -> None:
    kinds = parser.add_subparsers(dest="kind", required=True)
    iso = kinds.add_parser("iso8608", help="random two-track terrain of an ISO 8608 class")
    iso.add_argument("--class", dest="road_class", choices=sorted(CLASS_GD_N0_M3), default="F")
    iso.add_argument("--gd-n0", type=float, metavar="M3", help="explicit Gd(0.1 cycles/m), m³")
    iso.add_argument("--waviness", type=float, default=2.0, help="PSD exponent w (default 2)")
    iso.add_argument("--length", type=float, required=True, metavar="M", help="rough length (m)")
    iso.add_argument("--seed", type=int, default=0)
    iso.add_argument("--band", type=float, nargs=2, default=(0.05, 10.0), metavar=("LO", "HI"),
                     help="spatial frequency band, cycles/m (default 0.05 10)")  # fmt: skip
    iso.add_argument("--step", type=float, default=0.02, metavar="M", help="grid step (m)")
    iso.add_argument("--track-width", type=float, default=2.30, metavar="M")
    iso.add_argument("--coherence", choices=COHERENCE_MODES, default="isotropic")
    kinds.add_parser("track", help="the shipped Skogforsk-style test track")
    for sub in kinds.choices.values():
        sub.add_argument("--out", type=Path, required=True, metavar="FILE.csv")
        sub.add_argument("--plot", type=Path, metavar="FILE.png", help="profile and PSD picture")


def run(args: argparse.Namespace) -> int:
    skip_m = 0.0
    if args.kind == "track":
        profile = load_test_track()
    else:
        spec = Iso8608Spec(
            length_m=args.length,
            gd_n0_m3=args.gd_n0 if args.gd_n0 is not None else CLASS_GD_N0_M3[args.road_class],
            waviness=args.waviness,
            band_cycles_per_m=tuple(args.band),
            step_m=args.step,
            track_width_m=args.track_width,
            coherence=args.coherence,
            seed=args.seed,
        )
        profile = generate(spec)
        skip_m = spec.level_m + spec.fade_m
    profile.to_csv(args.out)
    print(f"wrote {args.out}: x = {profile.x0_m:g} to {profile.x_end_m:g} m", file=sys.stderr)
    if args.plot:
        plot_terrain(profile, args.plot, skip_m, f"{args.out.name}: {profile.name}")
        print(f"wrote {args.plot}", file=sys.stderr)
    return 0
