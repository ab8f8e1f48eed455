"""Tornado plot of the elasticities of a sensitivity study (`cwjax sensitivity`)."""

from __future__ import annotations

import numpy as np

from ._common import DQ_Q, Y_Q, speed_text, subplots

__all__ = ["plot_tornado"]

_LABELS = {"unloading": f"smooth peak {DQ_Q}", "flange_climb": f"smooth peak {Y_Q}"}


def plot_tornado(result, outputs=("unloading", "flange_climb")):
    """Horizontal bars of the elasticities `(∂y/∂p)·p/y` [-], largest |elasticity| on top,
    one panel per output; returns the figure.

    **Arguments**: `result` (`cwjax.studies._sensitivity.SensitivityResult`); `outputs`
    among `"unloading"`, `"flange_climb"`. Each bar is annotated with the relative error of
    the autodiff gradient against the central finite difference.
    """
    fig, axes = subplots(
        1, len(outputs), figsize=(5.2 * len(outputs), 0.45 * len(result.names) + 1.6)
    )
    axes = np.atleast_1d(axes)
    for ax, output in zip(axes, outputs, strict=True):
        j = result.output_row(output)
        order = result.ranked(output)[::-1]  # matplotlib draws bottom-up
        e = np.asarray(result.elasticity[j])[order]
        names = [result.names[i] for i in order]
        colours = ["C3" if v > 0 else "C0" for v in e]
        y = np.arange(len(order))
        ax.barh(y, e, color=colours)
        ax.set_yticks(y, names, fontsize="small")
        ax.axvline(0.0, color="0.3", lw=0.8)
        lim = 1.35 * max(float(np.max(np.abs(e))), 1e-12)
        ax.set_xlim(-lim, lim)
        for k, i in enumerate(order):
            err = float(result.relative_error[j, i])
            ax.text(
                e[k] + (0.02 if e[k] >= 0 else -0.02) * lim,
                k,
                f"FD {err:.0e}",
                va="center",
                ha="left" if e[k] >= 0 else "right",
                fontsize="x-small",
                color="0.35",
            )
        value = float(result.response[j])
        ax.set_title(f"{_LABELS[output]} = {value:.3f}", fontsize="medium")
        ax.set_xlabel("elasticity (∂y/∂p)·p/y [-]")
        ax.grid(True, axis="x", alpha=0.3)
    pt = result.point
    fig.suptitle(
        f"case {pt.case}, {speed_text(pt.reference_speed, 'V')}, "
        f"cant deficiency D = {pt.reference_deficiency * 1e3:.0f} mm\n"
        f"{speed_text(pt.mean_wind, 'U')}, twist +1:{pt.twist_ratio:g}, seed {pt.seed} "
        f"({result.mode} mode)",
        fontsize="small",
    )
    fig.tight_layout()
    return fig
