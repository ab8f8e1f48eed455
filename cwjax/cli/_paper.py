"""`cwjax paper`: the paper's study end to end (tables, NetCDF, figures, report)."""

from __future__ import annotations

import argparse
import time

from ._common import (
    HelpFormatter,
    OutputFolder,
    add_deck_argument,
    add_deprecated_alias,
    add_formulation_argument,
    add_out_argument,
    add_solver_argument,
    add_vehicle_argument,
    deck_copy,
)
from ._progress import add_quiet_argument, reporter_from
from ._workers import add_workers_argument, workers_from


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "paper",
        formatter_class=HelpFormatter,
        help="run Baker et al.'s cross-wind study (24 constant + 8 sudden-wind runs)",
        description=(
            "Cases A, B, C of Table 1 × mean wind 0, 10, 15, 22 m/s × twist 1:126, 1:91 under "
            "a constant turbulent cross wind (one compiled run function, spread over --workers "
            "processes), and the sudden "
            "cross wind (shelter exit) for case A. Writes tables.csv, paper.nc, figures "
            "and report.md into --out, all at the end (checkpoints while it runs go to a "
            "temporary folder beside it, kept if the run fails)."
        ),
    )
    add_out_argument(p, "paper")
    add_deck_argument(p, "paper")
    p.add_argument(
        "--quick",
        action="store_true",
        help="reduced run for a fast look: 320 m track (the full layout's 100 m transition, "
        "wind ramp and twist shape, shorter tangent and curve), cases A and C, U = 0 and "
        "22 m/s, twist 1:126, sudden wind at 22 m/s",
    )
    p.add_argument(
        "--samples",
        type=int,
        default=1,
        metavar="N",
        help="turbulence realisations (seeds S … S+N−1) per case",
    )
    add_deprecated_alias(p, "--seeds", "--samples")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="first seed")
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
    add_vehicle_argument(p)
    add_formulation_argument(p)
    add_solver_argument(p)
    p.add_argument(
        "--gradients",
        action="store_true",
        help=(
            "also differentiate every run's peak dQ/Q with respect to its mean wind and "
            "twist slope (reverse-mode autodiff; new columns at the end of tables.csv, a "
            "table in report.md; about 3x the run time)"
        ),
    )
    p.add_argument(
        "--csv-histories",
        action="store_true",
        help=(
            "also write one CSV per run into histories/: distance, Q, Y, dQ/Q and Y/Q of "
            "the 8 wheels, car roll and lateral acceleration (units in the column names)"
        ),
    )
    add_workers_argument(p)
    add_quiet_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.samples < 1:
        raise ValueError(f"--samples = {args.samples}; allowed: an integer ≥ 1")
    if args.seed < 0:
        raise ValueError(f"--seed = {args.seed}; allowed: an integer ≥ 0")
    if args.track_stiffness_mn_m is not None and not 1.0 <= args.track_stiffness_mn_m <= 1e5:
        raise ValueError(
            f"--track-stiffness-mn-m = {args.track_stiffness_mn_m:g}; allowed: 1 to 100000 "
            "MN/m (or leave it out for a rigid track)"
        )
    workers = workers_from(args)
    from ..report import failures_text, write_study, write_tables
    from ..studies import paper_options, paper_study
    from ..vehicle import PRESETS, with_track_stiffness

    options = paper_options(
        quick=args.quick,
        seeds=args.samples,
        seed=args.seed,
        gradients=args.gradients,
        formulation=args.formulation,
        solver=args.solver,
    )
    stage = OutputFolder(args.out, keep_partial=True)  # checked before anything compiles
    report = reporter_from(args)
    t0 = time.perf_counter()

    def on_seed(result):
        # after every seed: tables and NetCDF so far into the staging folder (kept if the
        # run fails), so nothing finished is lost
        write_tables(result, stage.dir)
        report(f"saved {len(result.scenarios)} runs so far (in {stage.dir})")

    with stage, report:
        vehicle = PRESETS[args.vehicle]()
        if args.vehicle != "class365_like":
            report(f"vehicle: {args.vehicle}")
        if args.track_stiffness_mn_m is not None:
            vehicle = with_track_stiffness(vehicle, 1e6 * args.track_stiffness_mn_m)
            report(f"compliant track: {args.track_stiffness_mn_m:g} MN/m per wheel")
        result = paper_study(
            options,
            vehicle=vehicle,
            progress=report,
            on_seed=on_seed,
            workers=workers,
            vehicle_name=args.vehicle,
        )
        paths = stage.commit(
            write_study(
                result,
                stage.dir,
                figures=not args.no_figures,
                histories=args.csv_histories,
            )
            + deck_copy(args, stage.dir)
        )
    wall = time.perf_counter() - t0
    ok = len(result.scenarios) - len(result.failures)
    quick = " (QUICK run: reduced matrix and track)" if args.quick else ""
    print(f"cwjax paper{quick}: {ok}/{len(result.scenarios)} runs completed in {wall:.1f} s")
    print(f"failures: {failures_text(result)}")
    for p in paths:
        print(f"wrote {p}")
    return 1 if result.failures else 0
