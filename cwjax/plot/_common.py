"""Shared plotting helpers and the conventions every cwjax figure follows.

Figures are built as `matplotlib.figure.Figure` objects, not through `pyplot`: no backend is
selected and no global figure registry is touched, so the plots work headless (CLI, CI)
and still show inline in Jupyter (IPython renders a returned `Figure` as PNG) without
changing the user's backend.

Conventions (one helper each, used by every figure):
- forces in kN and moments in kN m on the axes (`display`, `axis_label`), whatever the
  Dataset stores (SI: N, N m); dimensionless quantities as `[-]`;
- the derailment quantities spelled `ΔQ/Q` and `Y/Q` (`DQ_Q`, `Y_Q`, `symbols`), also
  where a Dataset's `long_name` says `dQ/Q`;
- a speed in text is `speed_text`: `44.7 m/s (161 km/h, 100 mph)`; a speed on an axis gets
  secondary axes so that km/h and mph are both read off (`add_speed_axes`);
- the unloading limit, the flange-climb limit and twist-fault places are `marker_line`s:
  a labelled line (its label in the legend; a vertical one also tagged above the axes);
- legends sit outside the axes, to the right (`legend_outside`), never over the data.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from .._units import KMH, MPH
from ..io import atomic_path
from ..metrics import FLANGE_CLIMB_LIMIT as FLANGE_CLIMB_LIMIT
from ..metrics import UNLOADING_LIMIT as UNLOADING_LIMIT

#: How the figures spell the wheel unloading ratio ΔQ/Q₀ and the flange-climb ratio.
DQ_Q = "ΔQ/Q"
Y_Q = "Y/Q"
#: Full unloading (ΔQ/Q = 1) and the flange-climb limit (Y/Q = 1.2) come from
#: `cwjax.metrics` (one value for the figures and the studies), drawn as labelled marker lines.
#: Room [points] one secondary speed axis takes beside its parent axes.
SPEED_AXES_PAD = 36.0
#: Marker lines carry this gid, so tests (and users) can find them.
MARKER_GID = "cwjax-marker"

#: Units shown on an axis instead of the stored SI unit: (shown, factor stored → shown).
_DISPLAY_UNITS = {
    "N": ("kN", 1e-3),
    "N m": ("kN m", 1e-3),
    "N·m": ("kN m", 1e-3),
    "Nm": ("kN m", 1e-3),
    "m2 s-2 Hz-1": ("m² s⁻² Hz⁻¹", 1.0),
    "m2 s-2": ("m² s⁻²", 1.0),
    "1": ("-", 1.0),
    "": ("-", 1.0),
}
_SPEED_UNITS = {"m/s": 1.0, "km/h": KMH, "mph": MPH}  # m/s per unit
_DQ = re.compile(r"\b(?:dQ|ΔQ)/Q(?:0|₀)?(?![\w/])")


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, **kwargs):
    """`(figure, axes)` like `pyplot.subplots`, but a stand-alone `Figure` (no pyplot state).

    `kwargs` go to `Figure.subplots` (`sharex`, `squeeze`, `gridspec_kw`, …)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **kwargs)


def save_figure(fig, path: str | os.PathLike, dpi: int = 120) -> Path:
    """Save a matplotlib figure atomically as PNG (`path`, overwritten only when complete)."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png", bbox_inches="tight")
    return Path(path)


def symbols(text: str) -> str:
    """`text` with the unloading ratio spelled `ΔQ/Q` (`dQ/Q`, `dQ/Q0`, `ΔQ/Q0` → `ΔQ/Q`)."""
    return _DQ.sub(DQ_Q, text)


def display(var):
    """`(values, unit)` of a Dataset variable as shown on an axis: N → kN, N m → kN m,
    dimensionless → `-`; other units unchanged."""
    import numpy as np

    unit = str(var.attrs.get("units", ""))
    shown, factor = _DISPLAY_UNITS.get(unit, (unit, 1.0))
    return np.asarray(var.values) * factor, shown


def axis_label(var, prefix: str = "") -> str:
    """`"<prefix><long_name> [<shown unit>]"` of a Dataset variable (`display`, `symbols`)."""
    name = var.attrs.get("long_name", var.name)
    return symbols(f"{prefix}{name} [{display(var)[1]}]")


def speed_text(speed_m_s: float, symbol: str | None = None) -> str:
    """A speed in the figures' one convention: `44.7 m/s (161 km/h, 100 mph)`, optionally
    prefixed `"<symbol> = "`."""
    v = float(speed_m_s)
    text = f"{v:.3g} m/s ({v / KMH:.0f} km/h, {v / MPH:.0f} mph)"
    return f"{symbol} = {text}" if symbol else text


def add_speed_axes(ax, which: str = "x", unit: str = "m/s"):
    """Secondary axes so that a speed axis in `unit` (`m/s` or `km/h`) is also read in
    km/h and mph: the first one on the opposite side (top / right), the next further out.
    Returns the secondary axes."""
    if unit not in _SPEED_UNITS:
        raise ValueError(f"unit = {unit!r}; allowed: {', '.join(_SPEED_UNITS)}")
    base = _SPEED_UNITS[unit]
    made = []
    for other in ("km/h", "mph"):
        if other == unit:
            continue
        k = base / _SPEED_UNITS[other]
        fns = (lambda x, k=k: x * k, lambda x, k=k: x / k)
        if which == "x":
            sec = ax.secondary_xaxis("top", functions=fns)
            sec.set_xlabel(f"[{other}]", fontsize="small", labelpad=1)
            side = "top"
        else:
            sec = ax.secondary_yaxis("right", functions=fns)
            sec.set_ylabel(f"[{other}]", fontsize="small", labelpad=1)
            side = "right"
        sec.tick_params(labelsize="small")
        if made:
            sec.spines[side].set_position(("outward", SPEED_AXES_PAD * len(made)))
        made.append(sec)
    return made


def marker_line(
    ax, value: float, text: str, *, vertical: bool = False, tag: str | None = None, **style
):
    """A labelled reference line at `value` (a limit, a twist place): the line carries
    `text` as its label (so the legend lists it) and `MARKER_GID`; a vertical line can also
    carry a short `tag` written just above the axes (outside the data), e.g. `+1:126`.
    `style` goes to `axhline`/`axvline` (default black, dashed)."""
    kw = dict(color="k", lw=0.9, ls="--", zorder=1.5)
    kw.update(style)
    line = (ax.axvline if vertical else ax.axhline)(value, label=text, gid=MARKER_GID, **kw)
    if vertical and tag:
        ax.text(
            value,
            1.01,
            tag,
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize="x-small",
            color=kw["color"],
            gid=MARKER_GID,
            clip_on=False,
        )
    return line


def legend_outside(ax, handles=None, labels=None, *, pad_points: float = 0.0, **kwargs):
    """A framed legend outside `ax`, to its right (top-aligned), so it never covers data.

    `handles`/`labels` as for `Axes.legend` (default: the axes' labelled artists);
    `pad_points` moves it further right (past secondary axes on the right, e.g.
    `SPEED_AXES_PAD` per speed axis); `kwargs` go to `Axes.legend` (`title`, `ncols`, …)."""
    from matplotlib.transforms import offset_copy

    kw = dict(
        loc="upper left",
        bbox_to_anchor=(1.02, 1.0),
        bbox_transform=offset_copy(ax.transAxes, ax.figure, x=pad_points, units="points"),
        borderaxespad=0.0,
        frameon=True,
        fontsize="small",
    )
    kw.update(kwargs)
    if handles is None:
        return ax.legend(**kw)
    return ax.legend(handles, labels, **kw)
