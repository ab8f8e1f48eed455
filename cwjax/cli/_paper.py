"""`cwjax paper`: the paper's study end to end (tables, NetCDF, figures, report)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from ._workers import add_workers_argument, workers_from


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "paper",
        help="run Baker et al.'s cross-wind study (24 constant + 8 sudden-wind runs)",
        description=(
            "Cases A, B, C of Table 1 × mean wind 0, 10, 15, 22 m/s × twist 1:126, 1:91 under "
            "a constant turbulent cross wind (one compiled run function, spread over --workers "
            "processes), and the sudden "
            "cross wind (shelter exit) for case A. Writes tables.csv, paper.nc, figures "
            "and report.md into --out."
        ),
    )
    p.add_argument("--out", default="cwjax-out/paper", help="output folder")
    p.add_argument(
        "--quick",
        action="store_true",
        help="reduced run: 320 m track, cases A and C, U = 0 and 22 m/s, twist 1:126",
    )
    p.add_argument("--seeds", type=int, default=1, help="turbulence realisations (default 1)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.add_argument(
        "--track-stiffness-mn-m",
        type=float,
        default=None,
        help=(
            "vertical track stiffness per wheel [MN/m] in series with the contact "
            "(62 = the P2-formula value; 2-4.5x fewer solver steps, a different model: "
            "docs/performance.md); "
            "default: rigid track (the reference formulation)"
        ),
    )
    add_workers_argument(p)
    p.set_defaults(func=run)


def _progress(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    if args.seeds < 1:
        raise ValueError(f"--seeds = {args.seeds}; allowed: an integer ≥ 1")
    if args.seed < 0:
        raise ValueError(f"--seed = {args.seed}; allowed: an integer ≥ 0")
    if args.track_stiffness_mn_m is not None and not 1.0 <= args.track_stiffness_mn_m <= 1e5:
        raise ValueError(
            f"--track-stiffness-mn-m = {args.track_stiffness_mn_m:g}; allowed: 1 to 100000 "
            "MN/m (or leave it out for a rigid track)"
        )
    workers = workers_from(args)
    from ..studies import paper_options, paper_study, write_study, write_tables
    from ..studies._outputs import failures_text
    from ..vehicle import class365_like, with_track_stiffness

    options = paper_options(quick=args.quick, seeds=args.seeds, seed=args.seed)
    out = Path(args.out)
    t0 = time.perf_counter()

    def on_seed(result):
        # after every seed: tables and NetCDF so far (atomic), so nothing finished is lost
        write_tables(result, out)
        _progress(f"wrote {len(result.scenarios)} runs to {out / 'tables.csv'}, {out / 'paper.nc'}")

    vehicle = class365_like()
    if args.track_stiffness_mn_m is not None:
        vehicle = with_track_stiffness(vehicle, 1e6 * args.track_stiffness_mn_m)
        _progress(f"compliant track: {args.track_stiffness_mn_m:g} MN/m per wheel")
    result = paper_study(
        options, vehicle=vehicle, progress=_progress, on_seed=on_seed, workers=workers
    )
    paths = write_study(result, out, figures=not args.no_figures)
    wall = time.perf_counter() - t0
    ok = len(result.scenarios) - len(result.failures)
    print(f"cwjax paper: {ok}/{len(result.scenarios)} runs completed in {wall:.1f} s")
    print(f"failures: {failures_text(result)}")
    for p in paths:
        print(f"wrote {p}")
    return 1 if result.failures else 0
