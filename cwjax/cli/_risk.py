"""`cwjax risk`: Monte Carlo overturning risk (fragility curve) of one paper scenario."""

from __future__ import annotations

import argparse
import math
import time

from ._common import (
    HelpFormatter,
    OutputFolder,
    add_deck_argument,
    add_deprecated_alias,
    add_formulation_argument,
    add_list_argument,
    add_out_argument,
    add_solver_argument,
    add_vehicle_argument,
    check_twist_ratio,
    deck_copy,
)
from ._progress import add_quiet_argument, reporter_from
from ._workers import add_workers_argument, workers_from


def register(subparsers) -> None:
    from ..studies import RISK_DEFAULT_SAMPLES as DEFAULT_SAMPLES
    from ..studies import RISK_DEFAULT_WINDS as DEFAULT_WINDS

    p = subparsers.add_parser(
        "risk",
        help="Monte Carlo overturning risk: exceedance probability vs mean wind",
        description=(
            "N turbulent realisations (seeds) per mean wind of one constant-wind scenario of "
            "the paper study (default case A, twists ±1:126, a 320 m section around the "
            "twist): distribution of the peak 2 m-mean ΔQ/Q and Y/Q, P(ΔQ/Q ≥ 0.9) and "
            "P(ΔQ/Q ≥ 1) with Clopper–Pearson intervals, and the convergence of the "
            "estimate with N. Writes risk.csv, risk.nc, convergence.csv, failures.csv, "
            "timings.txt and figures into --out at the end (see docs/risk.md)."
        ),
        formatter_class=HelpFormatter,
    )
    add_out_argument(p, "risk")
    add_deck_argument(p, "risk")
    p.add_argument(
        "--case", choices=["A", "B", "C"], default="A", help="case of the paper's Table 1"
    )
    p.add_argument(
        "--twist-ratio",
        type=float,
        default=126.0,
        metavar="N",
        help="twist 1:N of the ±faults, N ≥ 10",
    )
    add_deprecated_alias(p, "--twist", "--twist-ratio")
    add_vehicle_argument(p)
    add_formulation_argument(p)
    add_solver_argument(p)
    p.add_argument(
        "--wind-angle-deg",
        type=float,
        default=90.0,
        metavar="DEG",
        help="mean wind's angle to the track [deg], 0 to 180 (90: the paper's cross wind; "
        "0: from straight ahead)",
    )
    add_list_argument(
        p,
        "--winds-m-s",
        what="mean winds in (0, 60] m/s",
        example="10 15 20",
        default=DEFAULT_WINDS,
        metavar="U",
        help="mean winds [m/s], space-separated",
    )
    p.add_argument(
        "--samples",
        type=int,
        default=DEFAULT_SAMPLES,
        metavar="N",
        help="realisations per mean wind",
    )
    p.add_argument("--seed", type=int, default=0, metavar="S", help="first seed (seeds S … S+N−1)")
    p.add_argument(
        "--width",
        type=int,
        default=None,
        help="realisations vmapped per device per call (default: 8 on CPU, 1024 on GPU, "
        "lowered to fit --memory-gb); results are bitwise reproducible for a given width",
    )
    p.add_argument(
        "--memory-gb",
        type=float,
        default=None,
        help="memory bound per device for the default width [GB] (default: 2 on CPU, half "
        "the accelerator memory)",
    )
    p.add_argument("--devices", type=int, default=1, help="local devices to shard each block over")
    p.add_argument("--confidence", type=float, default=0.95, help="confidence of the intervals")
    p.add_argument(
        "--scheduler",
        default=None,
        help="address of a Dask scheduler (tcp://host:8786): run on that cluster (default: "
        "none, run here)",
    )
    p.add_argument(
        "--local-workers",
        type=int,
        default=0,
        help="start a Dask LocalCluster with this many worker processes and run on it",
    )
    p.add_argument(
        "--quick",
        action="store_true",
        help="a 280 m section with the paper layout's 100 m transition instead of the "
        "320 m one (a fast look; the tests use it; its numbers are not the study's)",
    )
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    add_workers_argument(p)
    add_quiet_argument(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    for name, value, low in (
        ("--samples", args.samples, 1),
        ("--seed", args.seed, 0),
        ("--devices", args.devices, 1),
        ("--local-workers", args.local_workers, 0),
    ):
        if value < low:
            raise ValueError(f"{name} = {value}; allowed: an integer ≥ {low}")
    if args.width is not None and args.width < 1:
        raise ValueError(f"--width = {args.width}; allowed: an integer ≥ 1")
    if args.memory_gb is not None and not args.memory_gb > 0:
        raise ValueError(f"--memory-gb = {args.memory_gb}; allowed: > 0 GB")
    if args.scheduler and args.local_workers:
        raise ValueError("--scheduler and --local-workers exclude each other; give one")
    if (args.scheduler or args.local_workers) and args.devices != 1:
        raise ValueError("--devices applies to a single-process run; Dask workers use one each")
    dask = bool(args.scheduler or args.local_workers)
    if dask and args.workers is not None:
        raise ValueError("--workers and --scheduler/--local-workers exclude each other; give one")
    if args.devices != 1 and args.workers is not None and workers_from(args) != 1:
        raise ValueError(
            f"--workers = {args.workers} with --devices = {args.devices}; allowed: several "
            "devices in one process (--workers 1) or several worker processes"
        )
    workers = 1 if dask or args.devices != 1 else workers_from(args)
    check_twist_ratio("--twist-ratio", args.twist_ratio)
    if not 0.0 <= args.wind_angle_deg <= 180.0:
        raise ValueError(f"--wind-angle-deg = {args.wind_angle_deg:g}; allowed: [0, 180] deg")
    check_mean_winds(args.winds_m_s)
    if not 0 < args.confidence < 1:
        raise ValueError(f"--confidence = {args.confidence:g}; allowed: (0, 1)")
    from ..report import write_risk
    from ..studies import RiskSpec, quick_risk_layout, risk_layout
    from ..studies import risk_summary_line as summary_line

    spec = RiskSpec(
        case=args.case,
        twist_ratio=args.twist_ratio,
        mean_winds=tuple(args.winds_m_s),
        samples=args.samples,
        seed=args.seed,
        layout=quick_risk_layout() if args.quick else risk_layout(),
        wind_angle=math.radians(args.wind_angle_deg),  # deg at the edge, rad inside
        vehicle=args.vehicle,
        formulation=args.formulation,
        solver=args.solver,
    )
    memory = None if args.memory_gb is None else args.memory_gb * 1e9
    report = reporter_from(args)
    t0 = time.perf_counter()

    def on_wind(result):
        # after every mean wind: tables and NetCDF so far into the staging folder (kept if
        # the run fails), so nothing finished is lost
        write_risk(result, stage.dir, figures=False)
        report(f"saved {len(result.peaks)} mean wind(s) so far (in {stage.dir})")

    stage = OutputFolder(args.out, keep_partial=True)  # checked before anything compiles
    with stage, report:
        result = _run_study(args, spec, memory, workers, on_wind, report)
        written = write_risk(result, stage.dir, figures=not args.no_figures)
        paths = stage.commit(written + deck_copy(args, stage.dir))
    wall = time.perf_counter() - t0
    runs = len(spec.mean_winds) * spec.samples
    quick = " (QUICK layout)" if spec.quick else ""
    print(
        f"cwjax risk{quick}: {runs} realisations ({len(result.failures)} failed) in {wall:.1f} s, "
        f"{runs / wall:.3g} runs/s"
    )
    for u in result.stats:
        print(summary_line(result, u))
    for p in paths:
        print(f"wrote {p}")
    return 1 if result.failures else 0


def check_mean_winds(winds) -> None:
    """`--winds-m-s`: one or more distinct mean winds in (0, 60] m/s (those of `RiskSpec`)."""
    for u in winds:
        if not 0.0 < u <= 60.0:  # also NaN
            raise ValueError(f"--winds-m-s contains {u:g} m/s; allowed: (0, 60] m/s")
    if len(set(winds)) != len(winds):
        raise ValueError(f"--winds-m-s = {' '.join(f'{u:g}' for u in winds)} m/s repeats a value")


def _run_study(args, spec, memory, workers, on_wind, report):
    """The Monte Carlo study in this process or on a Dask cluster."""
    from ..studies import monte_carlo

    if args.scheduler or args.local_workers:
        from ..studies.distributed import local_client, run_on_dask

        if args.scheduler:
            from distributed import Client

            client = Client(args.scheduler)
        else:
            client = local_client(args.local_workers)
        try:
            width = args.width
            if width is None and memory is not None:
                from ..studies import default_width, risk_problem

                width = default_width(risk_problem(spec, spec.mean_winds[0]), memory)
            result = run_on_dask(
                spec,
                client,
                width=width,
                confidence=args.confidence,
                progress=report,
                on_wind=on_wind,
            )
        finally:
            cluster = client.cluster
            client.close()
            if cluster is not None and args.local_workers:
                cluster.close()
    else:
        result = monte_carlo(
            spec,
            width=args.width,
            memory_bytes=memory,
            devices=args.devices,
            confidence=args.confidence,
            progress=report,
            on_wind=on_wind,
            workers=workers,
        )
    return result
