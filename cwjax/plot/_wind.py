"""Wind-field figures: simulated vs target spectrum and a sample history (paper Figs 1–2)."""

from __future__ import annotations

import xarray as xr

from ._common import add_speed_axes, display, legend_outside, speed_text, subplots


def wind_field_figure(ds: xr.Dataset, point: int = 0, case: int = 0):
    """Two panels from a `cwjax wind` Dataset; returns the matplotlib figure.

    Left: `psd_simulated` and `psd_target` against `frequency`, log-log (paper Fig. 1).
    Right: `u` at `position[point]` for `case` against `time` (paper Fig. 2), also read in
    km/h and mph on the right. Labels come from the variables' `long_name` and `units`
    attributes.
    """

    def label(var):
        return f"{var.attrs.get('long_name', var.name)} [{var.attrs.get('units', '')}]"

    fig, (ax1, ax2) = subplots(1, 2, figsize=(12, 4))
    f = ds["frequency"]
    sel = f.values > 0
    ax1.loglog(f.values[sel], ds["psd_simulated"].values[sel], label="simulated (Welch)")
    ax1.loglog(f.values[sel], ds["psd_target"].values[sel], "k--", label="target")
    ax1.set_xlabel(label(f))
    ax1.set_ylabel(f"PSD of u [{display(ds['psd_target'])[1]}]")
    legend_outside(ax1)
    ax1.set_title(
        f"Point spectrum, {speed_text(float(ds.attrs['mean_speed_m_s']), 'U')}", fontsize=10
    )
    u = ds["u"].isel(case=case, position=point)
    ax2.plot(ds["time"].values, u.values, lw=0.8)
    ax2.set_xlabel(label(ds["time"]))
    ax2.set_ylabel(label(ds["u"]))
    add_speed_axes(ax2, "y", ds["u"].attrs.get("units", "m/s"))
    x = float(ds["position"].values[point])
    ax2.set_title(f"Wind history at x = {x:g} m (seed {int(ds['seed'].values[case])})", fontsize=10)
    ax1.grid(True, which="both", alpha=0.3)
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig
