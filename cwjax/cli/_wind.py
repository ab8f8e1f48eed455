"""`cwjax wind`: simulate the paper's turbulent cross-wind field and write NetCDF + PNG."""

from __future__ import annotations

import math

import numpy as np

from ._common import (
    HelpFormatter,
    OutputFolder,
    add_deprecated_alias,
    add_no_figures_argument,
    add_out_argument,
    add_seeds_argument,
    figure_saver,
)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "wind",
        help="simulate a turbulent cross-wind field (Kaimal/Davenport, Deodatis)",
        description="Simulate the paper's turbulent wind field (100 points every 20 m, "
        "z = 3 m, z0 = 0.001 m, Cz = 10) and write wind_field.nc and wind_field.png into --out.",
        formatter_class=HelpFormatter,
    )
    add_out_argument(p, "wind")
    p.add_argument(
        "--mean-wind-m-s", type=float, default=22.0, metavar="U", help="mean wind U [m/s]"
    )
    add_seeds_argument(p, "one or more seeds, space-separated (one field each)")
    add_deprecated_alias(p, "--seed", "--seeds")
    p.add_argument("--duration-s", type=float, default=120.0, help="record length [s]")
    p.add_argument("--dt-s", type=float, default=0.05, help="time step [s]")
    p.add_argument("--points", type=int, default=100, help="number of wind points")
    p.add_argument("--spacing-m", type=float, default=20.0, help="point spacing [m]")
    p.add_argument("--height-m", type=float, default=3.0, help="height z [m]")
    p.add_argument("--roughness-m", type=float, default=0.001, help="roughness z0 [m]")
    p.add_argument("--decay", type=float, default=10.0, help="Davenport decay Cz [-]")
    p.add_argument(
        "--max-frequency-hz", type=float, default=10.0, help="top of the simulated band [Hz]"
    )
    add_no_figures_argument(p, "wind_field.png")
    p.set_defaults(func=run)


def build_dataset(args, fields, seeds):
    """xarray Dataset of the fields with spectra; units and long_name on every variable."""
    import scipy.signal
    import xarray as xr

    from ..wind import kaimal_psd

    u = np.stack([np.asarray(f.u) for f in fields])  # (case, position, time)
    times = np.asarray(fields[0].times)
    dt = float(times[1] - times[0])
    nperseg = min(u.shape[-1], 1024)
    freq, psd = scipy.signal.welch(
        u - u.mean(axis=-1, keepdims=True), fs=1 / dt, nperseg=nperseg, axis=-1
    )
    target = np.asarray(kaimal_psd(freq, args.mean_wind_m_s, args.height_m, args.roughness_m))
    ds = xr.Dataset(
        {
            "u": (
                ("case", "position", "time"),
                u,
                {"units": "m/s", "long_name": "wind normal to the track (mean + turbulence)"},
            ),
            "psd_simulated": (
                "frequency",
                psd.mean(axis=(0, 1)),
                {
                    "units": "m2 s-2 Hz-1",
                    "long_name": "one-sided PSD of u, Welch, mean over points",
                },
            ),
            "psd_target": (
                "frequency",
                target,
                {"units": "m2 s-2 Hz-1", "long_name": "Kaimal target spectrum"},
            ),
            "seed": ("case", np.asarray(seeds), {"units": "1", "long_name": "random seed"}),
        },
        coords={
            "position": (
                "position",
                np.asarray(fields[0].positions),
                {"units": "m", "long_name": "track position"},
            ),
            "time": ("time", times, {"units": "s", "long_name": "time"}),
            "frequency": ("frequency", freq, {"units": "Hz", "long_name": "frequency"}),
        },
        attrs={
            "title": "cwjax turbulent cross-wind field",
            "method": "Deodatis (1996) spectral representation, Kaimal spectrum, "
            "Davenport coherence",
            "mean_speed_m_s": args.mean_wind_m_s,
            "seeds": np.asarray(seeds),
            "dt_s": dt,
            "duration_s": args.duration_s,
            "height_m": args.height_m,
            "roughness_m": args.roughness_m,
            "decay": args.decay,
            "max_frequency_hz": args.max_frequency_hz,
        },
    )
    return ds


def run(args) -> int:
    import jax

    from .. import wind
    from ..io import write_netcdf
    from ..plot._wind import wind_field_figure

    check_args(args)
    positions = np.arange(args.points) * args.spacing_m
    seeds = list(args.seeds)
    stage = OutputFolder(args.out)  # checked before anything is computed
    with stage:
        fields = [
            wind.simulate_field(
                jax.random.key(s),
                positions,
                args.duration_s,
                args.dt_s,
                args.mean_wind_m_s,
                height=args.height_m,
                roughness=args.roughness_m,
                decay=args.decay,
                max_frequency=args.max_frequency_hz,
            )
            for s in seeds
        ]
        ds = build_dataset(args, fields, seeds)
        nc = write_netcdf(ds, stage / "wind_field.nc")
        png = figure_saver(args)(stage / "wind_field.png", wind_field_figure, ds)
        for path in stage.commit([nc, *png]):
            print(f"wrote {path}")
    return 0


def check_args(args) -> None:
    """Every flag of `cwjax wind` against its allowed range, named as on the command line."""

    def positive(flag, value, unit):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{flag} = {value:g} {unit}; allowed: > 0 {unit}")

    if args.points < 1:
        raise ValueError(f"--points = {args.points}; allowed: an integer ≥ 1")
    for seed in args.seeds:
        if seed < 0:
            raise ValueError(f"--seeds contains {seed}; allowed: integers ≥ 0")
    positive("--mean-wind-m-s", args.mean_wind_m_s, "m/s")
    positive("--duration-s", args.duration_s, "s")
    positive("--dt-s", args.dt_s, "s")
    positive("--spacing-m", args.spacing_m, "m")
    positive("--height-m", args.height_m, "m")
    positive("--roughness-m", args.roughness_m, "m")
    positive("--decay", args.decay, "")
    positive("--max-frequency-hz", args.max_frequency_hz, "Hz")
    if args.height_m <= args.roughness_m:
        raise ValueError(
            f"--height-m {args.height_m:g} m must be above the roughness --roughness-m "
            f"{args.roughness_m:g} m (log wind profile)"
        )
    if args.duration_s < args.dt_s:
        raise ValueError(
            f"--duration-s = {args.duration_s:g} s; allowed: ≥ --dt-s = {args.dt_s:g} s"
        )
    nyquist = 0.5 / args.dt_s
    if args.max_frequency_hz > nyquist:
        raise ValueError(
            f"--dt-s = {args.dt_s:g} s is too coarse for --max-frequency-hz = "
            f"{args.max_frequency_hz:g} Hz; allowed: --dt-s ≤ {0.5 / args.max_frequency_hz:g} s "
            "(Nyquist) or a lower --max-frequency-hz"
        )
