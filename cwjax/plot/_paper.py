"""Figures of the paper study, read from the Dataset of `cwjax.studies.study_dataset`.

- `plot_ratio_histories`: ΔQ/Q or Y/Q versus distance for every mean wind (one case, one
  twist), the analogue of the paper's Figures 9 and 10;
- `plot_side_force`: aerodynamic side force [kN] versus distance for every mean wind, one
  panel per case (Figures 7 and 8);
- `plot_sudden`: ΔQ/Q near the synchronised twist, constant versus sudden wind.

Curves are the worst wheel at each distance (maximum over the 8 wheels of the 2 m sliding
mean) against the car-body centre position. The limits and the twist places are labelled
marker lines, legends sit outside the axes, speeds read in m/s, km/h and mph
(`cwjax.plot._common`).
"""

from __future__ import annotations

import numpy as np

from ._common import (
    DQ_Q,
    FLANGE_CLIMB_LIMIT,
    UNLOADING_LIMIT,
    Y_Q,
    axis_label,
    display,
    legend_outside,
    marker_line,
    speed_text,
    subplots,
)

__all__ = ["plot_ratio_histories", "plot_side_force", "plot_sudden"]

#: quantity → (symbol, limit, limit name)
_QUANTITIES = {
    "unloading_ratio": (DQ_Q, UNLOADING_LIMIT, "unloading limit"),
    "flange_climb_ratio": (Y_Q, FLANGE_CLIMB_LIMIT, "flange-climb limit"),
}


def _runs(ds, **match):
    sel = np.ones(ds.sizes["case"], bool)
    for k, v in match.items():
        sel &= np.asarray(ds[k].values == v)
    return np.flatnonzero(sel)


def _limit_line(ax, quantity):
    symbol, limit, name = _QUANTITIES[quantity]
    return marker_line(ax, limit, f"{name} {symbol} = {limit:g}")


def _twist_lines(ax, ds, twist, sudden=False):
    """Labelled lines where the leading wheelset reaches a twist (body-centre distance)."""
    ratio = str(twist).lstrip("+-±")
    if sudden:
        places = [(ds.attrs["layout_sudden_twist_at"], f"+{ratio}", " (synchronised)")]
    else:
        places = [
            (ds.attrs["layout_twist_positive_at"], f"+{ratio}", ""),
            (ds.attrs["layout_twist_negative_at"], f"−{ratio}", ""),
        ]
    lead = float(np.max(ds["wheel_offset"].values))
    for x, tag, note in places:
        text = f"{tag} twist{note}: leading wheelset at {float(x):g} m"
        marker_line(ax, float(x) - lead, text, vertical=True, tag=tag, ls=":", color="0.35")


def _run_text(ds, i):
    """`case A, right-hand curve, V = 44.7 m/s (161 km/h, 100 mph)` of run `i`."""
    hand = ""
    if "curve_direction" in ds:
        hand = f", {ds['curve_direction'].values[i]}-hand curve"
    speed = speed_text(float(ds["train_speed"].values[i]), "V")
    return f"case {ds['paper_case'].values[i]}{hand}, {speed}"


def plot_ratio_histories(ds, quantity="unloading_ratio", *, case="A", twist="1:126", seed=None):
    """Worst-wheel `quantity` (`"unloading_ratio"` or `"flange_climb_ratio"`) versus distance
    for every mean wind of the constant-wind runs of `case` and `twist`."""
    if quantity not in _QUANTITIES:
        raise ValueError(f"quantity = {quantity!r}; allowed: {', '.join(_QUANTITIES)}")
    fig, ax = subplots(figsize=(9.5, 4.0))
    seed = int(ds["seed"].values[0]) if seed is None else seed
    idx = _runs(ds, scenario="constant", paper_case=case, twist=twist, seed=seed)
    d = ds["distance"].values
    for i in idx:
        worst = np.nanmax(ds[quantity].values[i], axis=-1)
        ax.plot(d, worst, lw=0.9, label=speed_text(float(ds["mean_wind"].values[i]), "U"))
    _limit_line(ax, quantity)
    _twist_lines(ax, ds, twist)
    ax.set_xlabel(axis_label(ds["distance"]))
    ax.set_ylabel(f"worst wheel {_QUANTITIES[quantity][0]} (2 m moving average) [-]")
    run = _run_text(ds, idx[0]) if idx.size else f"case {case}"
    ax.set_title(
        f"{run}\ntwist ±{twist}, constant turbulent wind (seed {seed})", fontsize=9, pad=12
    )
    ax.grid(True, alpha=0.3)
    legend_outside(ax)
    fig.tight_layout()
    return fig


def plot_side_force(ds, *, cases=None, twist=None, seed=None):
    """Aerodynamic side force [kN] versus distance for every mean wind, one panel per case."""
    const = ds["scenario"].values == "constant"
    cases = list(dict.fromkeys(ds["paper_case"].values[const])) if cases is None else cases
    twist = ds["twist"].values[const][0] if twist is None else twist
    seed = int(ds["seed"].values[0]) if seed is None else seed
    fig, axes = subplots(len(cases), 1, figsize=(9.5, 2.6 * len(cases)), squeeze=False, sharex=True)
    d = ds["distance"].values
    force, unit = display(ds["side_force"])
    for ax, case in zip(axes[:, 0], cases, strict=True):
        idx = _runs(ds, scenario="constant", paper_case=case, twist=twist, seed=seed)
        for i in idx:
            ax.plot(d, force[i], lw=0.8, label=speed_text(float(ds["mean_wind"].values[i]), "U"))
        if idx.size:
            ax.set_title(_run_text(ds, idx[0]), fontsize=9)
        ax.set_ylabel(f"side force [{unit}]")
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    axes[-1, 0].set_xlabel(axis_label(ds["distance"]))
    fig.suptitle(
        f"{ds['side_force'].attrs.get('long_name', 'side force')}, twist ±{twist}, seed {seed}",
        fontsize=9,
    )
    fig.tight_layout()
    return fig


def plot_sudden(ds, *, window=120.0, seed=None):
    """Worst-wheel ΔQ/Q around the synchronised twist: constant wind (its +twist) versus
    sudden wind (both twist signs), one panel per mean wind."""
    seed = int(ds["seed"].values[0]) if seed is None else seed
    sud = _runs(ds, scenario="sudden", seed=seed)
    if not sud.size:
        raise ValueError(f"no sudden-wind runs with seed {seed} in the Dataset")
    winds = list(dict.fromkeys(float(u) for u in ds["mean_wind"].values[sud]))
    fig, axes = subplots(len(winds), 1, figsize=(9.5, 2.6 * len(winds)), squeeze=False)
    d = ds["distance"].values
    x0 = float(ds.attrs["layout_sudden_twist_at"]) - float(np.max(ds["wheel_offset"].values))
    near = (d > x0 - window / 2) & (d < x0 + window)
    case = ds["paper_case"].values[sud[0]]
    twist = ds["twist"].values[sud[0]].lstrip("+-")
    for ax, u in zip(axes[:, 0], winds, strict=True):
        for i in _runs(
            ds, scenario="constant", paper_case=case, twist=twist, mean_wind=u, seed=seed
        ):
            ax.plot(
                d[near],
                np.nanmax(ds["unloading_ratio"].values[i][near], axis=-1),
                "k-",
                lw=1.0,
                label="constant wind",
            )
        runs = _runs(ds, scenario="sudden", mean_wind=u, seed=seed)
        for i in runs:
            ax.plot(
                d[near],
                np.nanmax(ds["unloading_ratio"].values[i][near], axis=-1),
                lw=0.9,
                label=f"sudden wind, twist {ds['twist'].values[i]}",
            )
        _limit_line(ax, "unloading_ratio")
        _twist_lines(ax, ds, twist, sudden=True)
        ax.set_title(f"{_run_text(ds, runs[0])}, {speed_text(u, 'U')}", fontsize=9, pad=12)
        ax.set_ylabel(f"worst wheel {DQ_Q} [-]")
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    axes[-1, 0].set_xlabel(axis_label(ds["distance"]))
    fig.tight_layout()
    return fig
