"""Figure of a track layout: curvature, cant and irregularities against distance.

The figure states the hand of the curve read from the curvature's sign (positive: left-hand,
`cwjax.track`), and for a paper case compares it with the hand the paper runs use
(`cwjax.pipeline.CASE_DIRECTION`); the twist faults are labelled marker lines.
"""

from __future__ import annotations

import numpy as np

from ._common import axis_label, legend_outside, marker_line, speed_text, subplots

__all__ = ["plot_track", "curve_hand"]


def curve_hand(ds) -> str | None:
    """`"left"` or `"right"`: the hand of the curve of a track Dataset (sign of the
    curvature of largest magnitude; positive is a left-hand curve), `None` on a straight."""
    k = np.asarray(ds["curvature"].values)
    if not k.size or not np.any(k):
        return None
    return "left" if k[np.argmax(np.abs(k))] > 0 else "right"


def _hand_text(ds) -> str:
    """`right-hand curve (curvature < 0), as in the paper runs of case A`, or the mismatch."""
    from ..pipeline import CASE_DIRECTION

    hand = curve_hand(ds)
    if hand is None:
        return "straight track"
    text = f"{hand}-hand curve (curvature {'>' if hand == 'left' else '<'} 0)"
    case = ds.attrs.get("case")
    if case in CASE_DIRECTION:
        paper = CASE_DIRECTION[case]
        if paper == hand:
            text += f", as in the paper runs of case {case}"
        else:
            text += f" — NOT the paper runs' hand: case {case} runs on a {paper}-hand curve"
    return text


def _twist_places(ds):
    """`[(start, slope)]` of the twist faults: the Dataset's `twist_positions_m` and
    `twist_slopes` attrs when present, else the paper pair (`cwjax.track.paper_twist_faults`)
    for a paper case with a `twist_ratio` attr > 0, else none."""
    if "twist_positions_m" in ds.attrs:
        pos = np.atleast_1d(ds.attrs["twist_positions_m"])
        slope = np.atleast_1d(ds.attrs.get("twist_slopes", np.zeros_like(pos)))
        return list(zip(pos.tolist(), slope.tolist(), strict=True))
    ratio = float(ds.attrs.get("twist_ratio", 0.0) or 0.0)
    if ratio <= 0 or "case" not in ds.attrs:
        return []
    from ..track import paper_twist_faults

    faults = paper_twist_faults(ratio)
    return list(
        zip(np.asarray(faults.position).tolist(), np.asarray(faults.slope).tolist(), strict=True)
    )


def plot_track(ds, title: str | None = None):
    """Four stacked panels from a `cwjax.track.track_dataset` Dataset; returns the figure.

    Curvature; applied cant; cross-level irregularity (twist faults and random); lateral,
    vertical and gauge irregularities. The title gives the hand of the curve and the speed
    (`speed_m_s` attr) in m/s, km/h and mph; the twist faults are labelled marker lines on
    the cross-level panel. Lengths are shown in mm (converted here, for display only).
    """
    s = ds["distance"].values
    fig, axes = subplots(4, 1, figsize=(9.5, 9.0), sharex=True)
    axes[0].plot(s, ds["curvature"].values * 1e3, color="C0", label="curvature")
    axes[0].set_ylabel("curvature [1/km]\n(+ left-hand)")
    axes[1].plot(s, ds["cant"].values * 1e3, color="C1", label="applied cant")
    axes[1].set_ylabel("applied cant [mm]\n(signed as curvature)")
    axes[2].plot(s, ds["cross_level"].values * 1e3, color="C2", label="cross-level")
    axes[2].set_ylabel("cross-level irr. [mm]\n(left − right rail)")
    for name, colour, label in (
        ("lateral", "C3", "lateral alignment"),
        ("vertical", "C4", "vertical level"),
        ("gauge_irregularity", "C5", "gauge"),
    ):
        axes[3].plot(s, ds[name].values * 1e3, color=colour, lw=0.8, label=label)
    axes[3].set_ylabel("irregularity [mm]")
    axes[3].set_xlabel(axis_label(ds["distance"]))
    for start, slope in _twist_places(ds):
        sign = "+" if slope >= 0 else "−"
        tag = f"{sign}1:{1 / abs(slope):.0f}" if slope else "twist"
        text = f"twist {tag} from {start:g} m"
        marker_line(axes[2], start, text, vertical=True, tag=tag, color="0.35", ls=":")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    lines = [title] if title else []
    lines.append(_hand_text(ds))
    if ds.attrs.get("speed_m_s") is not None:
        lines.append(speed_text(ds.attrs["speed_m_s"], "V"))
    axes[0].set_title("\n".join(lines), fontsize=9)
    fig.tight_layout()
    return fig
