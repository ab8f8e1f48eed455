"""Figure of characteristic wind curves: critical mean wind versus train speed."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ._common import (
    DQ_Q,
    SPEED_AXES_PAD,
    add_speed_axes,
    legend_outside,
    subplots,
    symbols,
)

__all__ = ["cwc_figure"]

_STYLE = {"dynamic": "-", "quasi-static": "--"}


def cwc_figure(rows: Sequence[Mapping], title: str | None = None):
    """One line per (wind model, method) from CWC `rows` (dicts with `train_speed_kmh`,
    `critical_wind_m_s`, `wind_model`, `method`, as in `cwc.csv`); returns the figure.

    Solid lines: dynamic model; dashed: quasi-static three-mass oracle; one colour per wind
    model. Train speed in km/h (mph on the top axis), critical wind in m/s (km/h and mph on
    the right); the legend sits to the right of those axes.
    """
    fig, ax = subplots(figsize=(9.0, 4.8))
    models = list(dict.fromkeys(r["wind_model"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    for i, wind in enumerate(models):
        for method in methods:
            pts = sorted(
                (float(r["train_speed_kmh"]), float(r["critical_wind_m_s"]))
                for r in rows
                if r["wind_model"] == wind and r["method"] == method
            )
            if not pts:
                continue
            x, y = zip(*pts, strict=True)
            ax.plot(
                x,
                y,
                _STYLE.get(method, ":"),
                marker="o",
                color=f"C{i}",
                label=f"{wind}, {method}",
            )
    ax.set_xlabel("train speed [km/h]")
    ax.set_ylabel("critical mean wind speed [m/s]")
    add_speed_axes(ax, "x", "km/h")
    right = add_speed_axes(ax, "y", "m/s")
    ax.grid(True, alpha=0.3)
    legend_outside(ax, pad_points=SPEED_AXES_PAD * len(right) + 14.0)
    text = title or f"characteristic wind curves ({DQ_Q} = 0.9 on the worst running gear)"
    ax.set_title(symbols(text), fontsize=10)
    fig.tight_layout()
    return fig
