"""Figures of the aero block: coefficients, admittance fit, weighting functions, loads.

Each function takes the Dataset built by `cwjax.aero._dataset` and returns a matplotlib
figure; axis labels come from the variables' `long_name` and `units`, forces shown in kN
and moments in kN m, speeds as `speed_text`, legends outside the axes
(`cwjax.plot._common`).
"""

from __future__ import annotations

import numpy as np

from ._common import axis_label, display, legend_outside, speed_text, subplots


def plot_coefficients(ds):
    """`C_S, C_L, C_M` versus yaw [deg] with the paper's seed `C_S` points."""
    fig, ax = subplots(figsize=(8.0, 4.0))
    yaw_deg = np.rad2deg(ds["yaw"].values)
    for name, style in (
        ("side_coefficient", "-"),
        ("lift_coefficient", "--"),
        ("roll_coefficient", ":"),
    ):
        ax.plot(yaw_deg, ds[name].values, style, label=ds[name].attrs["long_name"])
    ax.plot(
        np.rad2deg(ds["seed_yaw"].values),
        ds["seed_side_coefficient"].values,
        "ko",
        label=ds["seed_side_coefficient"].attrs["long_name"],
    )
    ax.set_xlabel("yaw angle [deg]")
    ax.set_ylabel("coefficient [-]")
    ax.set_title(
        f"reference area {ds.attrs['reference_area_m2']:g} m², "
        f"moment length {ds.attrs['reference_length_m']:g} m",
        fontsize=10,
    )
    ax.grid(True, alpha=0.3)
    legend_outside(ax)
    fig.tight_layout()
    return fig


def plot_admittance_fit(ds):
    """Squared admittance data (markers) and the optax fit (lines) per yaw, log-log."""
    fig, (ax, ax2) = subplots(1, 2, figsize=(11.0, 4.0))
    for i in range(ds.sizes["yaw"]):
        row = ds.isel(yaw=i)
        label = f"{np.rad2deg(float(row['yaw'])):.0f}°"
        (line,) = ax.loglog(row["reduced_frequency"], row["admittance_fit"], label=label)
        ax.loglog(row["reduced_frequency"], row["admittance_data"], ".", color=line.get_color())
        ax2.semilogy(row["loss_history"].values, color=line.get_color(), label=label)
    ax.set_xlabel(axis_label(ds["reduced_frequency"]))
    ax.set_ylabel("squared admittance X² [-]")
    ax.set_title("admittance: data (dots), Eq. 6 fit (lines)", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax2.set_xlabel("Adam step")
    ax2.set_ylabel(axis_label(ds["loss_history"]))
    ax2.grid(True, alpha=0.3)
    legend_outside(ax2, title="yaw")
    fig.tight_layout()
    return fig


def plot_weighting_functions(ds):
    """Side and lift weighting functions versus lag (like the paper's Figure 6)."""
    fig, ax = subplots(figsize=(8.0, 4.0))
    ax.plot(ds["lag"], ds["side_weighting"], label=ds["side_weighting"].attrs["long_name"])
    ax.plot(ds["lag"], ds["lift_weighting"], "--", label=ds["lift_weighting"].attrs["long_name"])
    ax.set_xlabel(axis_label(ds["lag"]))
    ax.set_ylabel("weighting function [1/s]")
    ax.set_title(
        f"{speed_text(ds.attrs['mean_wind_m_s'], 'U')}, "
        f"{speed_text(ds.attrs['train_speed_m_s'], 'V')}\n"
        f"{speed_text(ds.attrs['relative_speed_m_s'], 'U_R')}",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)
    legend_outside(ax)
    fig.tight_layout()
    return fig


def plot_force_histories(ds, variable: str = "side_force"):
    """One panel per train speed, one line per mean wind (like the paper's Figures 7–8);
    forces in kN, moments in kN m."""
    speeds = np.unique(ds["train_speed"].values)
    fig, axes = subplots(
        len(speeds), 1, figsize=(9.5, 2.4 * len(speeds) + 0.4), sharex=True, squeeze=False
    )
    values, unit = display(ds[variable])
    for ax, v in zip(axes[:, 0], speeds, strict=True):
        for c in np.flatnonzero(ds["train_speed"].values == v):
            ax.plot(
                ds["time"],
                values[c],
                label=speed_text(float(ds["mean_wind"][c]), "U"),
                lw=0.8,
            )
        ax.set_title(speed_text(v, "V"), fontsize=9)
        ax.set_ylabel(f"{variable.replace('_', ' ')} [{unit}]")
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    axes[-1, 0].set_xlabel(axis_label(ds["time"]))
    fig.suptitle(ds[variable].attrs.get("long_name", variable), fontsize=10)
    fig.tight_layout()
    return fig
