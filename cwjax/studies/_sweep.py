"""One compiled, vmapped sweep: many runs of `cwjax.simulate` plus their derailment metrics.

`sweep(vehicle, tracks, loads, speeds, settings)` takes stacked `Track`s, `AeroLoads` and
speeds (leading batch axis) and returns a `RunMetrics` with a leading batch axis: one `jit`,
one `vmap` over array leaves, whatever the matrix. `run_one` is the same computation for a
single run (the Python-loop baseline of the benchmark and the vmap-equals-loop test).

Derailment quantities (Baker et al. §1, paper-method §1): the wheel unloading ΔQ/Q and the
flange-climb ratio Y/Q of all 8 wheels, each filtered by a 2 m moving average in distance
— exact, from the running integrals `∫ Q ds`, `∫ Y/Q ds` of the solve
(`cwjax.metrics.window_mean`; a sliding mean of the 0.5 m samples aliased the wheelset
modes excited at the twists by up to ±0.1); then per run the peak ΔQ/Q, the longest distance with
ΔQ/Q ≥ 1 (full unloading, `cwjax.metrics.exceedance_length`, "samples" convention), the
peak Y/Q, and the wheel and track position of each peak. Positions are those of the wheel:
body-centre distance plus the wheelset offset.
"""

from __future__ import annotations

import math
from typing import Any

import equinox as eqx
import jax
import jax.numpy as jnp

from .. import metrics
from ..solve import SimulationConfig, simulate

__all__ = ["SweepSettings", "RunMetrics", "sweep", "run_one", "settings_for"]


class SweepSettings(eqx.Module):
    """Static settings of a sweep: the solver config (with explicit `start`, `end`,
    `max_steps`, since inside `vmap` nothing is concrete) and the moving-average `window`
    [m]."""

    config: SimulationConfig = eqx.field(static=True)
    window: float = eqx.field(static=True, default=2.0)


def settings_for(timing, layout, *, steps_per_second: float = 4000.0) -> SweepSettings:
    """`SweepSettings` for a `RunTiming`: the step budget sized like `simulate` does it, a
    power of two of `steps_per_second · max_duration + 2000` (a run that exhausts it is
    reported as failed, never silently truncated)."""
    budget = 1 << int(math.ceil(math.log2(steps_per_second * timing.max_duration + 2000)))
    config = SimulationConfig(
        start=timing.start,
        end=timing.end,
        output_spacing=layout.output_spacing,
        max_steps=budget,
    )
    return SweepSettings(config=config, window=layout.window)


class RunMetrics(eqx.Module):
    """Histories and derailment quantities of one run (or a batch: leading axis).

    **Fields** (n distance samples, 8 wheels: ws1 L, ws1 R, …, ws4 R)
    - `distance` (n,) [m] body-centre position; `wheel_offset` (8,) [m] wheel position
      relative to it.
    - `unloading` (n, 8) [-] ΔQ/Q after the exact moving average; `flange_climb` (n, 8)
      [-] Y/Q after it; `Q` (n, 8) [N], `Y` (n, 8) [N] raw wheel forces; `Q0` (8,) [N].
    - `car_roll` (n,) [rad]; `car_lateral_acceleration` (n,) [m/s²].
    - `peak_unloading` [-], `peak_unloading_wheel` (0-based index), `peak_unloading_at` [m]
      (wheel track position); `full_unloading_length` [m] (longest run with ΔQ/Q ≥ 1, over
      all wheels), `full_unloading_wheel`; `peak_flange_climb` [-],
      `peak_flange_climb_wheel`, `peak_flange_climb_at` [m].
    - `ok` bool, `result` int (diffrax code), `distance_reached` [m], `num_steps` int.

    Peaks are taken over the finite part of the run only (samples past a failure are
    excluded); a failed run is flagged by `ok`, never hidden.
    """

    distance: Any
    wheel_offset: Any
    unloading: Any
    flange_climb: Any
    Q: Any
    Y: Any
    Q0: Any
    car_roll: Any
    car_lateral_acceleration: Any
    peak_unloading: Any
    peak_unloading_wheel: Any
    peak_unloading_at: Any
    full_unloading_length: Any
    full_unloading_wheel: Any
    peak_flange_climb: Any
    peak_flange_climb_wheel: Any
    peak_flange_climb_at: Any
    ok: Any
    result: Any
    distance_reached: Any
    num_steps: Any


def _argmax2(x, valid):
    """Peak of `x` (n, 8) over rows where `valid` (n,), with its (row, column)."""
    masked = jnp.where(valid[:, None], x, -jnp.inf)
    flat = jnp.argmax(masked.reshape(-1))
    row, col = flat // x.shape[1], flat % x.shape[1]
    return masked.reshape(-1)[flat], row, col


def derailment_metrics(traj, window: float) -> RunMetrics:
    """`RunMetrics` from a single-run `Trajectory` (pure JAX; see the module docstring)."""
    d = traj.distance
    valid = jnp.all(jnp.isfinite(traj.Q), axis=-1) & jnp.all(jnp.isfinite(traj.Y), axis=-1)
    # exact moving averages from the running integrals of the solve (no aliasing of the
    # wheelset modes by the output samples; docs/performance.md, "Exact moving averages")
    q0 = traj.Q0[None, :]
    dq = (q0 - metrics.window_mean(traj.cumulative_Q, d, window)) / q0
    yq = metrics.window_mean(traj.cumulative_flange_climb, d, window)
    # a sample whose window reaches past a failure is not trusted either
    reach = d <= traj.distance_reached - 0.5 * window
    valid = valid & (reach | traj.ok)
    dq = jnp.where(valid[:, None], dq, 0.0)
    yq = jnp.where(valid[:, None], yq, 0.0)
    offsets = jnp.repeat(traj.wheelset_offset, 2)
    p_dq, i_dq, w_dq = _argmax2(dq, valid)
    p_yq, i_yq, w_yq = _argmax2(yq, valid)
    full = metrics.exceedance_length(jnp.where(valid[:, None], dq, 0.0), d, 1.0)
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
        peak_unloading=p_dq,
        peak_unloading_wheel=w_dq,
        peak_unloading_at=d[i_dq] + offsets[w_dq],
        full_unloading_length=jnp.max(full),
        full_unloading_wheel=jnp.argmax(full),
        peak_flange_climb=p_yq,
        peak_flange_climb_wheel=w_yq,
        peak_flange_climb_at=d[i_yq] + offsets[w_yq],
        ok=traj.ok,
        result=traj.result,
        distance_reached=traj.distance_reached,
        num_steps=traj.num_steps,
    )


def _member(vehicle, track, loads, speed, settings: SweepSettings) -> RunMetrics:
    traj = simulate(vehicle, track, speed, loads, config=settings.config)
    return derailment_metrics(traj, settings.window)


@eqx.filter_jit
def sweep(vehicle, tracks, loads, speeds, settings: SweepSettings) -> RunMetrics:
    """All runs at once: `vmap` over the leading axis of `tracks`, `loads`, `speeds` [m/s]
    (the `vehicle` is shared), inside one `jit`. Returns a batched `RunMetrics`."""
    fn = jax.vmap(lambda tr, lo, v: _member(vehicle, tr, lo, v, settings))
    return fn(tracks, loads, speeds)


@eqx.filter_jit
def run_one(vehicle, track, loads, speed, settings: SweepSettings) -> RunMetrics:
    """One run, the same computation as a member of `sweep` (jitted on its own)."""
    return _member(vehicle, track, loads, speed, settings)
