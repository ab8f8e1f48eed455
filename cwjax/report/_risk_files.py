"""Outputs of the Monte Carlo risk study (`cwjax.studies.monte_carlo`): the rows of
`risk.csv` and `convergence.csv`, the `xarray.Dataset` of `risk.nc`, and `write_risk`,
which writes them all (atomic) with the figures of `cwjax.plot`.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import jax
import numpy as np

from .._version import __version__
from ..io import write_csv, write_netcdf, write_text
from ..metrics import FLANGE_CLIMB_LIMIT, threshold_tag
from ..metrics import RISK_THRESHOLDS as THRESHOLDS
from ..studies import RiskResult

__all__ = [
    "RISK_COLUMNS",
    "CONVERGENCE_COLUMNS",
    "FIGURES",
    "risk_rows",
    "convergence_rows",
    "risk_dataset",
    "write_risk",
]

#: Columns of `risk.csv`, in order (issue 7 §1).
RISK_COLUMNS = (
    "mean_wind_m_s",
    "n_samples",
    "p_exceed_0_9",
    "p_exceed_1_0",
    "ci_low_1_0",
    "ci_high_1_0",
    "mean_peak_unloading",
)


def _num(x, digits=6) -> str:
    x = float(x)
    return "nan" if math.isnan(x) else f"{x:.{digits}g}"


def risk_rows(result: RiskResult) -> list[dict]:
    """One row per mean wind with exactly `RISK_COLUMNS` (strings)."""
    return [
        {
            "mean_wind_m_s": _num(u),
            **{
                c: (str(st.n_samples) if c == "n_samples" else _num(getattr(st, c)))
                for c in RISK_COLUMNS[1:]
            },
        }
        for u, st in result.stats.items()
    ]


CONVERGENCE_COLUMNS = (
    "mean_wind_m_s",
    "n_runs",
    "n_failed",
    *RISK_COLUMNS[1:],
    "ci_low_0_9",
    "ci_high_0_9",
)


def convergence_rows(result: RiskResult) -> list[dict]:
    """`convergence.csv`: the running estimate per mean wind and run count."""
    rows = []
    for u, table in result.convergence.items():
        for st in table:
            r = st.as_dict() | {"n_runs": st.n_runs}
            rows.append(
                {
                    "mean_wind_m_s": _num(u),
                    **{
                        c: (str(r[c]) if c in ("n_runs", "n_samples", "n_failed") else _num(r[c]))
                        for c in CONVERGENCE_COLUMNS[1:]
                    },
                }
            )
    return rows


def risk_dataset(result: RiskResult):
    """Everything as an `xarray.Dataset`: dims `mean_wind` × `sample` (per realisation),
    `threshold` (ΔQ/Q levels), `n_runs` (convergence ladder); units and long names on
    every variable; spec, layout, width, devices and version in `attrs`."""
    import xarray as xr

    winds = list(result.peaks)
    spec = result.spec
    peaks = [result.peaks[u] for u in winds]
    stats = [result.stats[u] for u in winds]
    ladder = [r.n_runs for r in result.convergence[winds[0]]]
    tags = [threshold_tag(c) for c in THRESHOLDS]

    def per(name, dtype=float):
        return np.stack([np.asarray(getattr(p, name), dtype) for p in peaks])

    def v(dims, data, units, long_name):
        return (dims, np.asarray(data), {"units": units, "long_name": long_name})

    ws, wt, wn = ("mean_wind", "sample"), ("mean_wind", "threshold"), ("mean_wind", "n_runs")
    conv = {
        key: np.array([[getattr(r, key) for r in result.convergence[u]] for u in winds], float)
        for key in ("n_samples", "n_failed", "mean_peak_unloading")
    }
    conv_t = {
        key: np.array(
            [
                [[getattr(r, f"{key}_{t}") for t in tags] for r in result.convergence[u]]
                for u in winds
            ],
            float,
        )
        for key in ("p_exceed", "ci_low", "ci_high")
    }
    data_vars = {
        "peak_unloading_ratio": v(ws, per("peak_unloading"), "1", "peak dQ/Q (2 m mean)"),
        "peak_unloading_at": v(ws, per("peak_unloading_at"), "m", "wheel position of peak dQ/Q"),
        "peak_unloading_wheel": v(
            ws, per("peak_unloading_wheel", np.int32), "1", "wheel index (0 = ws1 L) of peak dQ/Q"
        ),
        "unloading_full_length": v(
            ws, per("full_unloading_length"), "m", "longest distance with dQ/Q >= 1"
        ),
        "peak_flange_climb_ratio": v(ws, per("peak_flange_climb"), "1", "peak Y/Q (2 m mean)"),
        "peak_flange_climb_at": v(
            ws, per("peak_flange_climb_at"), "m", "wheel position of peak Y/Q"
        ),
        "ok": v(ws, per("ok", np.int8), "1", "run completed (1) or failed (0)"),
        "distance_reached": v(ws, per("distance_reached"), "m", "last finite distance"),
        "num_steps": v(ws, per("num_steps", np.int64), "1", "solver steps"),
        "n_samples": v(
            ("mean_wind",),
            [s.n_samples for s in stats],
            "1",
            "completed realisations (the statistics use these only)",
        ),
        "n_failed": v(("mean_wind",), [s.n_failed for s in stats], "1", "failed realisations"),
        "p_exceed": v(
            wt,
            [[getattr(s, f"p_exceed_{t}") for t in tags] for s in stats],
            "1",
            "probability that peak dQ/Q >= threshold",
        ),
        "ci_low": v(
            wt,
            [[getattr(s, f"ci_low_{t}") for t in tags] for s in stats],
            "1",
            "Clopper-Pearson lower bound of p_exceed",
        ),
        "ci_high": v(
            wt,
            [[getattr(s, f"ci_high_{t}") for t in tags] for s in stats],
            "1",
            "Clopper-Pearson upper bound of p_exceed",
        ),
        "p_exceed_failed_as_exceed": v(
            wt,
            [[getattr(s, f"p_exceed_{t}_failed_as_exceed") for t in tags] for s in stats],
            "1",
            "p_exceed over all runs, failed runs counted as exceedances",
        ),
        "p_flange_climb_exceed": v(
            ("mean_wind",),
            [s.p_flange_climb_exceed for s in stats],
            "1",
            f"probability that peak Y/Q >= {FLANGE_CLIMB_LIMIT:g}",
        ),
        "ci_low_flange_climb": v(
            ("mean_wind",),
            [s.ci_low_flange_climb for s in stats],
            "1",
            "Clopper-Pearson lower bound of p_flange_climb_exceed",
        ),
        "ci_high_flange_climb": v(
            ("mean_wind",),
            [s.ci_high_flange_climb for s in stats],
            "1",
            "Clopper-Pearson upper bound of p_flange_climb_exceed",
        ),
        "mean_peak_unloading": v(
            ("mean_wind",), [s.mean_peak_unloading for s in stats], "1", "mean of peak dQ/Q"
        ),
        "std_peak_unloading": v(
            ("mean_wind",),
            [s.std_peak_unloading for s in stats],
            "1",
            "sample standard deviation of peak dQ/Q",
        ),
        "mean_peak_flange_climb": v(
            ("mean_wind",), [s.mean_peak_flange_climb for s in stats], "1", "mean of peak Y/Q"
        ),
        "convergence_n_samples": v(
            wn, conv["n_samples"], "1", "completed realisations among the first n_runs"
        ),
        "convergence_n_failed": v(wn, conv["n_failed"], "1", "failed among the first n_runs"),
        "convergence_mean_peak_unloading": v(
            wn, conv["mean_peak_unloading"], "1", "running mean of peak dQ/Q"
        ),
        "convergence_p_exceed": v(
            (*wn, "threshold"), conv_t["p_exceed"], "1", "running estimate of p_exceed"
        ),
        "convergence_ci_low": v(
            (*wn, "threshold"), conv_t["ci_low"], "1", "running Clopper-Pearson lower bound"
        ),
        "convergence_ci_high": v(
            (*wn, "threshold"), conv_t["ci_high"], "1", "running Clopper-Pearson upper bound"
        ),
    }
    coords = {
        "mean_wind": ("mean_wind", winds, {"units": "m/s", "long_name": "mean wind U"}),
        "sample": ("sample", np.arange(spec.samples), {"long_name": "realisation index"}),
        "seed": ("sample", spec.seeds, {"long_name": "random seed of the realisation"}),
        "threshold": ("threshold", list(THRESHOLDS), {"units": "1", "long_name": "dQ/Q threshold"}),
        "n_runs": ("n_runs", ladder, {"long_name": "realisations used (seed order)"}),
    }
    s = spec.scenario(winds[0])
    attrs = {
        "title": "cwjax Monte Carlo overturning risk" + (" (QUICK layout)" if spec.quick else ""),
        "quick": int(spec.quick),
        "case": spec.case,
        "twist": f"±1:{spec.twist_ratio:g}",
        "vehicle": spec.vehicle,
        "formulation": spec.formulation,
        "solver": spec.solver,
        "wind_angle_deg": math.degrees(spec.wind_angle),
        "train_speed_m_s": s.speed,
        "radius_m": s.radius,
        "cant_condition": s.cant_condition,
        "samples": spec.samples,
        "first_seed": spec.seed,
        "seed_key": "fold_in(fold_in(key(seed), 0), round(1000 U))",
        "confidence": result.confidence,
        "interval": "Clopper-Pearson (exact binomial), two-sided",
        "exceedance": "peak dQ/Q >= threshold over completed runs",
        "vmap_width": result.width,
        "devices": result.devices,
        "engine": result.engine,
        "run_start_m": result.timing.start,
        "run_end_m": result.timing.end,
        "failures": len(result.failures),
        "platform": jax.default_backend(),
        "cwjax_version": __version__,
        **{k: float(x) for k, x in result.timings.items()},
        **spec.layout.attrs(),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


FIGURES = ("fragility.png", "histograms.png", "convergence.png")


def write_risk(result: RiskResult, out: str | os.PathLike, *, figures: bool = True) -> list[Path]:
    """`risk.csv`, `risk.nc`, `convergence.csv`, `failures.csv`, `timings.txt` and (with
    `figures`) the fragility curve, histograms and convergence plots into `out` (atomic)."""
    out = Path(out)
    ds = risk_dataset(result)
    fail_cols = ("mean_wind", "seed", "distance_reached", "reason")
    timing_text = "".join(f"{k}={x:.2f}\n" for k, x in result.timings.items())
    paths = [
        write_csv(out / "risk.csv", risk_rows(result), RISK_COLUMNS),
        write_netcdf(ds, out / "risk.nc"),
        write_csv(out / "convergence.csv", convergence_rows(result), CONVERGENCE_COLUMNS),
        write_csv(out / "failures.csv", result.failures, fail_cols),
        write_text(out / "timings.txt", timing_text),
    ]
    if figures:
        from ..plot import plot_convergence, plot_fragility, plot_histograms, save_figure

        for name, fn in zip(
            FIGURES, (plot_fragility, plot_histograms, plot_convergence), strict=True
        ):
            paths.append(save_figure(fn(ds), out / name))
    return paths
