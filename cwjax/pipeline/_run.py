"""`run(spec, params)`: one run of the pipeline, track → wind field → loads → `simulate` →
`RunMetrics`, as one jitted, vmappable, differentiable function.

`run_on_loads` is the same computation from given `AeroLoads` (a study that shares one
turbulent field between the runs at a mean wind computes the loads with
`cwjax.pipeline.aero_loads` and calls it); `run` composes it with the field and the loads.
Neither raises on a failed solve: `RunMetrics.ok` says whether it succeeded
(`cwjax.solve.failure_report` gives the reason).
"""

from __future__ import annotations

import equinox as eqx
import numpy as np

from .._checks import is_concrete
from ..metrics import RunMetrics, run_metrics
from ..solve import simulate
from ..track import with_irregularities
from ._params import RunParams
from ._spec import RunSpec
from ._steps import aero_loads, run_track, wind_field
from ._track_layout import TrackLayout

__all__ = ["run", "run_on_loads", "check_run", "solve_run"]


def check_run(spec: RunSpec, params: RunParams) -> None:
    """Checks of a run that need both halves (concrete values only; before any compile):
    the speed must not be below `spec.min_speed` (the grids would not cover the run), the
    applied cant (balance cant at this speed minus the cant deficiency) must not be negative
    (on the paper layout; a `TrackLayout` carries its own cant), a gust spec needs the
    params' `gust_amplitude`, and the vehicle's geometry must be the one the spec's timing
    was built for."""
    if not isinstance(spec, RunSpec):
        raise TypeError(f"spec is a {type(spec).__name__}; allowed: cwjax.RunSpec")
    if not isinstance(params, RunParams):
        raise TypeError(f"params is a {type(params).__name__}; allowed: cwjax.RunParams")
    if is_concrete(params.speed):
        v = np.asarray(params.speed, float)
        if np.any(v < spec.min_speed * (1.0 - 1e-12)):
            raise ValueError(
                f"speed = {float(v.min()):g} m/s is outside the allowed range "
                f"[{spec.min_speed:g}, 150] m/s of this spec (RunSpec.paper(min_speed=...) "
                "sizes the wind and load grids for the slowest run)"
            )
    if spec.scenario == "gust" and params.gust_amplitude is None:
        raise ValueError(
            "gust_amplitude = None for a spec of scenario 'gust'; allowed: the gust's peak "
            "above the mean wind [m/s] in [0, 100] (RunParams.replace(gust_amplitude=...))"
        )
    paper = not isinstance(spec.layout, TrackLayout)
    if paper and is_concrete((params.speed, params.radius, params.cant_deficiency)):
        leaves = (params.speed, params.radius, params.cant_deficiency, params.applied_cant)
        v, r, d, e = (np.ravel(x) for x in np.broadcast_arrays(*map(np.asarray, leaves)))
        if np.any(e < -1e-12):
            i = int(np.argmin(e))
            balance = 1e3 * (e[i] + d[i])
            raise ValueError(
                f"applied cant = {1e3 * e[i]:.1f} mm (balance cant {balance:.1f} mm at speed "
                f"{v[i]:g} m/s on radius {r[i]:g} m, minus cant_deficiency {1e3 * d[i]:.1f} mm) "
                f"is negative; allowed: cant_deficiency <= {balance:.1f} mm at this speed (a "
                "curve canted towards its outside is not a track layout)"
            )
    veh = params.vehicle
    if is_concrete((veh.bogie_semi_spacing, veh.semi_wheelbase)):
        half = np.asarray(veh.bogie_semi_spacing) + np.asarray(veh.semi_wheelbase)
        if np.any(np.abs(half - spec.leading_offset) > 1e-9):
            raise ValueError(
                f"vehicle a + l = {float(np.max(half)):g} m but the spec was built for "
                f"{spec.leading_offset:g} m; allowed: RunSpec.paper(vehicle=...) with the "
                "same vehicle geometry"
            )


def solve_run(vehicle, track, loads, speed, config, window=2.0, temperature=0.01) -> RunMetrics:
    """`simulate` then `run_metrics`: the last two steps of every run (pure, not jitted;
    the studies' compiled unit, shared by every scenario kind and curve hand)."""
    traj = simulate(vehicle, track, speed, loads, config=config)
    return run_metrics(traj, window, temperature)


def _solve(spec: RunSpec, params: RunParams, loads, irregularities=None) -> RunMetrics:
    track = run_track(spec, params)
    if irregularities is not None:
        track = with_irregularities(track, irregularities)
    return solve_run(
        params.vehicle,
        track,
        loads,
        params.speed,
        spec.config,
        spec.window(params.speed),
        spec.temperature,
    )


@eqx.filter_jit
def _run_on_loads(spec, params, loads, irregularities):
    return _solve(spec, params, loads, irregularities)


@eqx.filter_jit
def _run(spec, params):
    field = wind_field(spec, params)
    return _solve(spec, params, aero_loads(spec, params, field))


def run_on_loads(spec: RunSpec, params: RunParams, loads, irregularities=None) -> RunMetrics:
    """`RunMetrics` of the run with the given `AeroLoads` (on `spec.load_times`), on the
    spec's track with `irregularities` (`cwjax.track.IrregularityChannels`, e.g. measured:
    `cwjax.track.read_irregularities_csv`) added when given."""
    check_run(spec, params)
    return _run_on_loads(spec, params, loads, irregularities)


def run(spec: RunSpec, params: RunParams) -> RunMetrics:
    """One run: `RunMetrics` of `params` under `spec` (module docstring).

    Jitted (one compile per spec and leaf shapes); `jax.vmap(run, in_axes=(None, 0))` over
    stacked `RunParams` is a sweep in one call, `jax.grad` of a scalar of the result
    differentiates through the solve (diffrax adjoint of `spec.config`), the loads, the
    wind field and the track alike. With an adaptive step the gradient is that of the
    computed discrete solution (step-size decisions included); use
    `RunSpec.paper(..., constant_step=...)` where it must match finite differences closely.
    """
    check_run(spec, params)
    return _run(spec, params)
