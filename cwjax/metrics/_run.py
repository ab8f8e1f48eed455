"""`RunMetrics` of one run: derailment histories and peaks from a `cwjax.solve.Trajectory`.

Derailment quantities (Baker et al. §1; docs/metrics.md): the wheel unloading ΔQ/Q and the
flange-climb ratio Y/Q of all 8 wheels, each filtered by a 2 m moving average in distance —
exact, from the running integrals `∫ Q ds`, `∫ Y/Q ds` that the solve integrates with the
state (`window_mean`; a sliding mean of the 0.5 m samples aliased the wheelset modes
excited at the twists by up to ±0.1) — then per run the peak ΔQ/Q, the longest distance
with ΔQ/Q ≥ 1 within `UNLOADING_TOLERANCE` (full unloading, `exceedance_length`, "samples"
convention), the peak Y/Q, the wheel and track position of each peak, and the smooth
peaks (`smooth_peak`, log-sum-exp over all samples and wheels at a temperature `T`), which
are differentiable everywhere and lie within `[peak, peak + T log(8 n)]`. Positions are
those of the wheel: body-centre distance plus the wheelset offset.

The function reads a trajectory by its fields only (duck typing), so this module sits
below `cwjax.solve` in the import graph.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp

from .._types import Array, Bool, Float, Int
from ._derailment import (
    UNLOADING_LIMIT,
    UNLOADING_TOLERANCE,
    exceedance_length,
    smooth_peak,
    window_mean,
)

__all__ = ["RunMetrics", "run_metrics", "running_gear_unloading", "WINDWARD_WHEELS"]


class RunMetrics(eqx.Module):
    """Histories and derailment quantities of one run (or of a batch: a leading axis on
    every field).

    **Fields** (n distance samples, 8 wheels: ws1 L, ws1 R, …, ws4 R)
    - `distance` (n,) [m] body-centre position; `wheel_offset` (8,) [m] wheel position
      relative to it.
    - `unloading` (n, 8) [-] ΔQ/Q after the exact 2 m moving average; `flange_climb`
      (n, 8) [-] Y/Q after it (NaN past a failure); `Q` (n, 8) [N], `Y` (n, 8) [N] raw wheel
      forces; `Q0` (8,) [N] static wheel loads.
    - `car_roll` (n,) [rad]; `car_lateral_acceleration` (n,) [m/s²].
    - `peak_unloading_ratio` [-], `peak_unloading_wheel` (0-based), `peak_unloading_at` [m]
      (wheel track position); `full_unloading_length` [m] (longest run with ΔQ/Q ≥ 1 over
      all wheels), `full_unloading_wheel`; `peak_flange_climb_ratio` [-],
      `peak_flange_climb_wheel`, `peak_flange_climb_at` [m].
    - `smooth_peak_unloading_ratio`, `smooth_peak_flange_climb_ratio` [-]: log-sum-exp
      peaks at the run's temperature (the quantities to differentiate).
    - `running_gear_unloading` (n, 2) [-]: per running gear the mean ΔQ/Q of its two
      windward wheels (`WINDWARD_WHEELS`: the right-hand wheels, on which a wind blowing
      towards +y — every wind angle in (0, π) — unloads; the customary EN 14067-6 form of
      the characteristic-wind-curve criterion, docs/cwc.md), after the same moving average;
      `peak_running_gear_unloading` [-] over both gears, `peak_running_gear` (0 = leading),
      `peak_running_gear_at` [m] (body-centre position), and its smooth peak
      `smooth_peak_running_gear_unloading` (log-sum-exp over samples and both gears).
    - `ok` bool, `result` int (solver outcome, 0 = success; `cwjax.solve.failure_report`),
      `distance_reached` [m], `num_steps` int.

    Peaks are taken over the finite part of the run only (samples past a failure, or whose
    window reaches past it, count as 0); a failed run is flagged by `ok`, never hidden.
    """

    distance: Float[Array, "*b n"]
    wheel_offset: Float[Array, "*b 8"]
    unloading: Float[Array, "*b n 8"]
    flange_climb: Float[Array, "*b n 8"]
    Q: Float[Array, "*b n 8"]
    Y: Float[Array, "*b n 8"]
    Q0: Float[Array, "*b 8"]
    car_roll: Float[Array, "*b n"]
    car_lateral_acceleration: Float[Array, "*b n"]
    peak_unloading_ratio: Float[Array, "*b"]
    peak_unloading_wheel: Int[Array, "*b"]
    peak_unloading_at: Float[Array, "*b"]
    full_unloading_length: Float[Array, "*b"]
    full_unloading_wheel: Int[Array, "*b"]
    peak_flange_climb_ratio: Float[Array, "*b"]
    peak_flange_climb_wheel: Int[Array, "*b"]
    peak_flange_climb_at: Float[Array, "*b"]
    smooth_peak_unloading_ratio: Float[Array, "*b"]
    smooth_peak_flange_climb_ratio: Float[Array, "*b"]
    running_gear_unloading: Float[Array, "*b n 2"]
    peak_running_gear_unloading: Float[Array, "*b"]
    peak_running_gear: Int[Array, "*b"]
    peak_running_gear_at: Float[Array, "*b"]
    smooth_peak_running_gear_unloading: Float[Array, "*b"]
    ok: Bool[Array, "*b"]
    result: Int[Array, "*b"]
    distance_reached: Float[Array, "*b"]
    num_steps: Int[Array, "*b"]


#: The windward (right-hand) wheels of running gear 1 (ws1 R, ws2 R) and 2 (ws3 R, ws4 R),
#: 0-based wheel indices in ws1 L, ws1 R, …, ws4 R order.
WINDWARD_WHEELS = ((1, 3), (5, 7))


def running_gear_unloading(unloading):
    """Per running gear the mean of its windward wheels' `unloading` (..., 8) → (..., 2)
    (`WINDWARD_WHEELS`)."""
    u = jnp.asarray(unloading)
    return jnp.stack([0.5 * (u[..., a] + u[..., b]) for a, b in WINDWARD_WHEELS], axis=-1)


def _argmax2(x, valid):
    """Peak of `x` (n, 8) over rows where `valid` (n,), with its (row, column)."""
    masked = jnp.where(valid[:, None], x, -jnp.inf)
    flat = jnp.argmax(masked.reshape(-1))
    row, col = flat // x.shape[1], flat % x.shape[1]
    return masked.reshape(-1)[flat], row, col


def run_metrics(traj, window: float = 2.0, temperature: float = 0.01) -> RunMetrics:
    """`RunMetrics` of a single-run trajectory (pure JAX; module docstring).

    **Arguments**: `traj` a `cwjax.solve.Trajectory` (no batch axis; `jax.vmap` this for a
    batch); `window` [m] of the moving average (2 m, paper §1); `temperature` T [-] of the
    smooth peaks (> 0).
    """
    d = traj.distance
    valid = jnp.all(jnp.isfinite(traj.Q), axis=-1) & jnp.all(jnp.isfinite(traj.Y), axis=-1)
    q0 = traj.Q0[None, :]
    dq = (q0 - window_mean(traj.cumulative_Q, d, window)) / q0
    yq = window_mean(traj.cumulative_flange_climb, d, window)
    # a sample whose window reaches past a failure is not trusted either
    reach = d <= traj.distance_reached - 0.5 * window
    valid = valid & (reach | traj.ok)
    dq = jnp.where(valid[:, None], dq, 0.0)
    yq = jnp.where(valid[:, None], yq, 0.0)
    offsets = jnp.repeat(traj.wheelset_offset, 2)
    p_dq, i_dq, w_dq = _argmax2(dq, valid)
    p_yq, i_yq, w_yq = _argmax2(yq, valid)
    full = exceedance_length(dq, d, UNLOADING_LIMIT - UNLOADING_TOLERANCE)
    gear = running_gear_unloading(dq)
    p_gear, i_gear, g_gear = _argmax2(gear, valid)
    nan = jnp.nan
    return RunMetrics(
        distance=d,
        wheel_offset=offsets,
        unloading=jnp.where(valid[:, None], dq, nan),
        flange_climb=jnp.where(valid[:, None], yq, nan),
        Q=traj.Q,
        Y=traj.Y,
        Q0=traj.Q0,
        car_roll=traj.car_roll,
        car_lateral_acceleration=traj.car_lateral_acceleration,
        peak_unloading_ratio=p_dq,
        peak_unloading_wheel=w_dq,
        peak_unloading_at=d[i_dq] + offsets[w_dq],
        full_unloading_length=jnp.max(full),
        full_unloading_wheel=jnp.argmax(full),
        peak_flange_climb_ratio=p_yq,
        peak_flange_climb_wheel=w_yq,
        peak_flange_climb_at=d[i_yq] + offsets[w_yq],
        smooth_peak_unloading_ratio=smooth_peak(dq.reshape(-1), temperature),
        smooth_peak_flange_climb_ratio=smooth_peak(yq.reshape(-1), temperature),
        running_gear_unloading=jnp.where(valid[:, None], gear, nan),
        peak_running_gear_unloading=p_gear,
        peak_running_gear=g_gear,
        peak_running_gear_at=d[i_gear],
        smooth_peak_running_gear_unloading=smooth_peak(gear.reshape(-1), temperature),
        ok=traj.ok,
        result=traj.result,
        distance_reached=traj.distance_reached,
        num_steps=traj.num_steps,
    )
