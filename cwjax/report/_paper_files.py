"""Results of the paper study as a table, an xarray Dataset and files (the edge: labels in
mph and mm appear here, in named columns, never inside the computation)."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import xarray as xr

from .._version import __version__
from ..io import write_csv, write_netcdf, write_text
from ..studies import PaperResult
from ._paper_report import WHEEL_LABELS, failures_text, report_markdown

__all__ = [
    "TABLE_COLUMNS",
    "table_rows",
    "study_dataset",
    "write_tables",
    "write_histories",
    "history_columns",
    "failures_text",
]

#: Columns of `tables.csv`, in order (issue 6).
TABLE_COLUMNS = (
    "scenario",
    "case",
    "radius_m",
    "cant_condition",
    "speed_mph",
    "mean_wind_m_s",
    "twist",
    "peak_unloading_ratio",
    "unloading_full_length_m",
    "peak_flange_climb_ratio",
    "seed",
)

#: Columns `tables.csv` gains at the end with `gradients` (`PaperResult.gradients`):
#: d(peak ΔQ/Q)/d(mean wind) [1/(m/s)] and d(peak ΔQ/Q)/d(twist slope) [-].
GRADIENT_COLUMNS = ("d_peak_unloading_d_mean_wind_per_m_s", "d_peak_unloading_d_twist_slope")


def _num(x, digits=6):
    x = float(x)
    return "nan" if math.isnan(x) else f"{x:.{digits}g}"


def table_rows(result: PaperResult) -> list[dict]:
    """One row per run with exactly `TABLE_COLUMNS` (strings; failed runs give "nan"),
    plus `GRADIENT_COLUMNS` when the study computed gradients."""
    m = result.metrics
    rows = []
    for i, s in enumerate(result.scenarios):
        grads = {}
        if result.gradients is not None:
            grads = {c: _num(g) for c, g in zip(GRADIENT_COLUMNS, result.gradients[i], strict=True)}
        rows.append(
            {
                "scenario": s.scenario,
                "case": s.case,
                "radius_m": _num(s.radius),
                "cant_condition": s.cant_condition,
                "speed_mph": _num(s.speed_mph, 4),
                "mean_wind_m_s": _num(s.mean_wind),
                "twist": s.twist_label,
                "peak_unloading_ratio": _num(m.peak_unloading_ratio[i]),
                "unloading_full_length_m": _num(m.full_unloading_length[i]),
                "peak_flange_climb_ratio": _num(m.peak_flange_climb_ratio[i]),
                "seed": str(s.seed),
                **grads,
            }
        )
    return rows


def table_columns(result: PaperResult) -> tuple:
    """The columns of `tables.csv` for `result` (`TABLE_COLUMNS`, then the gradients)."""
    return TABLE_COLUMNS + (GRADIENT_COLUMNS if result.gradients is not None else ())


def _layout_text(result: PaperResult) -> str:
    lay = result.options.layout
    return (
        f"{lay.length:g} m track: {lay.lead_in:g} m tangent, {lay.transition:g} m linear "
        f"transition (curvature and cant), full curve to the end; cases A and B right-hand "
        f"curves, case C left-hand (wind towards +y = towards the curve outside under "
        f"deficiency, towards the inside under excess); constant wind faded in over "
        f"{lay.onset:g}–{lay.onset + lay.onset_length:g} m; twists +1:N at "
        f"{lay.twist_positive_at:g} m and -1:N at {lay.twist_negative_at:g} m over "
        f"{lay.twist_length:g} m (dwell {lay.twist_dwell:g} m, return {lay.twist_recovery:g} m); "
        f"sudden runs: one twist at {lay.sudden_twist_at:g} m met by the leading wheelset as "
        f"the car leaves the shelter"
    )


def study_dataset(result: PaperResult) -> xr.Dataset:
    """Histories of every run: dims `case` (run) × `distance` × `wheel`, units on everything,
    run descriptions as `case` coordinates, the layout and versions in `attrs`."""
    m = result.metrics
    sc = result.scenarios
    dist = result.distance
    case_coords = {
        "scenario": ("case", [s.scenario for s in sc], {"long_name": "wind scenario"}),
        "paper_case": ("case", [s.case for s in sc], {"long_name": "case of Table 1"}),
        "radius": ("case", [s.radius for s in sc], {"units": "m", "long_name": "curve radius"}),
        "applied_cant": (
            "case",
            [s.cant for s in sc],
            {"units": "m", "long_name": "applied cant (cross-level)"},
        ),
        "cant_condition": ("case", [s.cant_condition for s in sc], {"long_name": "cant condition"}),
        "curve_direction": ("case", [s.direction for s in sc], {"long_name": "curve direction"}),
        "train_speed": ("case", [s.speed for s in sc], {"units": "m/s", "long_name": "speed"}),
        "mean_wind": (
            "case",
            [s.mean_wind for s in sc],
            {"units": "m/s", "long_name": "mean wind U"},
        ),
        "twist": ("case", [s.twist_label for s in sc], {"long_name": "twist fault 1:N"}),
        "seed": ("case", [s.seed for s in sc], {"long_name": "random seed"}),
    }
    wheel_dims = ("case", "distance", "wheel")

    def var(dims, data, units, long_name):
        return (dims, np.asarray(data, float), {"units": units, "long_name": long_name})

    data_vars = {
        "unloading_ratio": var(
            wheel_dims, m.unloading, "1", "wheel unloading dQ/Q, exact 2 m moving average"
        ),
        "flange_climb_ratio": var(wheel_dims, m.flange_climb, "1", "Y/Q, exact 2 m moving average"),
        "vertical_wheel_force": var(wheel_dims, m.Q, "N", "vertical wheel force Q"),
        "lateral_wheel_force": var(wheel_dims, m.Y, "N", "lateral wheel force Y (to field side)"),
        "static_wheel_load": var(("case", "wheel"), m.Q0, "N", "static wheel load Q0"),
        "side_force": var(("case", "distance"), result.side_force, "N", "aerodynamic side force"),
        "roll_moment": var(
            ("case", "distance"),
            result.roll_moment,
            "N m",
            "aerodynamic rolling moment about the track centre at rail level",
        ),
        "car_roll": var(("case", "distance"), m.car_roll, "rad", "car-body roll to the track"),
        "peak_unloading_ratio": var(("case",), m.peak_unloading_ratio, "1", "peak dQ/Q (2 m mean)"),
        "peak_unloading_at": var(
            ("case",), m.peak_unloading_at, "m", "wheel position of peak dQ/Q"
        ),
        "peak_unloading_wheel": (
            ("case",),
            np.asarray(m.peak_unloading_wheel, np.int32),
            {"units": "1", "long_name": "wheel index (0 = ws1 L) of peak dQ/Q"},
        ),
        "unloading_full_length": var(
            ("case",), m.full_unloading_length, "m", "longest distance with dQ/Q >= 1"
        ),
        "peak_flange_climb_ratio": var(
            ("case",), m.peak_flange_climb_ratio, "1", "peak Y/Q (2 m mean)"
        ),
        "peak_flange_climb_at": var(
            ("case",), m.peak_flange_climb_at, "m", "wheel position of peak Y/Q"
        ),
        "peak_flange_climb_wheel": (
            ("case",),
            np.asarray(m.peak_flange_climb_wheel, np.int32),
            {"units": "1", "long_name": "wheel index (0 = ws1 L) of peak Y/Q"},
        ),
        "ok": (
            ("case",),
            np.asarray(m.ok, np.int8),
            {"units": "1", "long_name": "run completed (1) or failed (0)"},
        ),
        "distance_reached": var(("case",), m.distance_reached, "m", "last finite distance"),
        "num_steps": (
            ("case",),
            np.asarray(m.num_steps, np.int64),
            {"units": "1", "long_name": "solver steps"},
        ),
        "wheel_offset": var(("wheel",), m.wheel_offset[0], "m", "wheel position - body centre"),
    }
    if result.gradients is not None:
        g = np.asarray(result.gradients, float)
        data_vars["d_peak_unloading_d_mean_wind"] = var(
            ("case",), g[:, 0], "s/m", "d(peak dQ/Q)/d(mean wind), autodiff"
        )
        data_vars["d_peak_unloading_d_twist_slope"] = var(
            ("case",), g[:, 1], "1", "d(peak dQ/Q)/d(twist slope 1/N), autodiff"
        )
    coords = {
        "case": ("case", np.arange(len(sc)), {"long_name": "run index"}),
        "distance": ("distance", dist, {"units": "m", "long_name": "car-body centre position"}),
        "wheel": ("wheel", list(WHEEL_LABELS), {"long_name": "wheel (wheelset, side)"}),
        **case_coords,
    }
    attrs = {
        "title": "cwjax paper study (Baker, Bouferrouk, Perez & Iwnicki)"
        + (" (QUICK run)" if result.options.quick else ""),
        "layout": _layout_text(result),
        "cwjax_version": __version__,
        "quick": int(result.options.quick),
        "seeds": np.asarray(result.options.seeds, np.int64),
        "run_start_m": result.timing.start,
        "run_end_m": result.timing.end,
        "failures": len(result.failures),
        "track_model": result.track_model,
        "vehicle": result.vehicle,
        "solver": result.options.solver_text,
        **result.options.layout.attrs(),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def write_tables(result: PaperResult, out: str | os.PathLike) -> list[Path]:
    """Write `tables.csv`, `paper.nc` and `failures.csv` atomically into `out`."""
    out = Path(out)
    paths = [
        write_csv(out / "tables.csv", table_rows(result), table_columns(result)),
        write_netcdf(study_dataset(result), out / "paper.nc"),
    ]
    fail_cols = ("run", "label", "case", "distance_reached", "reason")
    paths.append(write_csv(out / "failures.csv", result.failures, fail_cols))
    paths.append(write_text(out / "timings.txt", _timings_text(result)))
    return paths


def _timings_text(result: PaperResult) -> str:
    t = result.timings
    lines = [f"fields_s={t['fields']:.2f}", f"loads_s={t['loads']:.2f}"]
    lines += [
        f"batch seed={b['seed']} runs={b['runs']} kind={b['kind']} s={b['s']:.2f}"
        + (f" workers={b['workers']}" if "workers" in b else "")
        for b in t["batches"]
    ]
    lines.append(f"total_s={t.get('total', float('nan')):.2f}")
    return "\n".join(lines) + "\n"


FIGURES = (
    "unloading_vs_distance.png",
    "flange_climb_vs_distance.png",
    "side_force.png",
    "sudden_wind.png",
)


def write_figures(result: PaperResult, out: str | os.PathLike, ds=None) -> list[Path]:
    """The study figures (PNG, atomic) into `out`; returns the paths written."""
    from ..plot import plot_ratio_histories, plot_side_force, plot_sudden, save_figure

    out = Path(out)
    ds = study_dataset(result) if ds is None else ds
    opt = result.options
    case = "A" if "A" in opt.cases else opt.cases[0]
    twist = f"1:{opt.twists[0]:.0f}"
    paths = [
        save_figure(
            plot_ratio_histories(ds, "unloading_ratio", case=case, twist=twist), out / FIGURES[0]
        ),
        save_figure(
            plot_ratio_histories(ds, "flange_climb_ratio", case=case, twist=twist), out / FIGURES[1]
        ),
        save_figure(plot_side_force(ds, twist=twist), out / FIGURES[2]),
    ]
    if any(s.scenario == "sudden" for s in result.scenarios):
        paths.append(save_figure(plot_sudden(ds), out / FIGURES[3]))
    return paths


def history_columns() -> tuple:
    """Columns of a per-run history CSV (`write_histories`), units in the names."""
    cols = ["distance_m"]
    for quantity, unit in (
        ("vertical_wheel_force", "N"),
        ("lateral_wheel_force", "N"),
        ("unloading_ratio", "1"),
        ("flange_climb_ratio", "1"),
    ):
        cols += [f"{quantity}_{w}_{unit}" for w in WHEEL_LABELS]
    return tuple(cols + ["car_roll_rad", "car_lateral_acceleration_m_s2"])


def write_histories(result: PaperResult, out: str | os.PathLike) -> list[Path]:
    """One CSV per run in `out/histories/`: body-centre distance, Q and Y of the 8 wheels,
    their ΔQ/Q and Y/Q after the exact 2 m moving average, car roll and lateral
    acceleration (`history_columns`; the same numbers as paper.nc). Named
    `run<k>_<scenario>_<case>_U<U>_<twist>_seed<s>.csv`; a failed run's samples past the
    failure are `nan`."""
    m = result.metrics
    cols = history_columns()
    paths = []
    for i, s in enumerate(result.scenarios):
        columns = [np.asarray(m.distance[i], float)]
        for arr in (m.Q, m.Y, m.unloading, m.flange_climb):
            a = np.asarray(arr[i], float)
            columns += [a[:, w] for w in range(a.shape[1])]
        columns += [np.asarray(m.car_roll[i], float), np.asarray(m.car_lateral_acceleration[i])]
        data = np.stack(columns, axis=1)
        rows = [{c: _num(v, 9) for c, v in zip(cols, row, strict=True)} for row in data]
        twist = s.twist_label.replace(":", "-")
        name = f"run{i:03d}_{s.scenario}_{s.case}_U{s.mean_wind:g}_{twist}_seed{s.seed}.csv"
        paths.append(write_csv(Path(out) / "histories" / name, rows, cols))
    return paths


def write_study(
    result: PaperResult,
    out: str | os.PathLike,
    *,
    figures: bool = True,
    histories: bool = False,
) -> list[Path]:
    """Everything: `tables.csv`, `paper.nc`, `failures.csv`, `timings.txt`, figures,
    `report.md` and, with `histories`, the per-run CSVs (`write_histories`) into `out`
    (each file atomic)."""

    out = Path(out)
    paths = write_tables(result, out)
    if histories:
        paths += write_histories(result, out)
    fig_paths = write_figures(result, out) if figures else []
    paths += fig_paths
    text = report_markdown(result, _layout_text(result), [p.name for p in fig_paths])
    paths.append(write_text(out / "report.md", text))
    return paths
