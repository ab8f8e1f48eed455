"""One realisation of a turbulent-wind run as a pure function of its key.

`RiskProblem` (everything the realisations at one mean wind share: a `cwjax.pipeline`
run — `RunSpec`, `RunParams` — and the seed-independent spectral factors of U),
`risk_problem` (one from a study's spec: `cwjax.studies.RiskSpec`, or anything with its
`mean_winds`, `layout`, `scenario(U)`, `wind_angle`), `Peaks` (per-realisation results)
and `realisation_peaks` (a `vmap` over the keys of one realisation — the pipeline's field
from the shared factors → `aero_loads` → `run_track` → `solve_run` — inside one `jit`):
the Monte Carlo study is "vary `RunParams.key`, reduce the peaks to exceedance
statistics". The study around it (its spec, blocks, workers, statistics):
`cwjax.studies` (`RiskSpec`, `monte_carlo`).

Against the code before the pipeline (2026-12-18), the same seeds give the same peaks to
rounding: ΔQ/Q identical, Y/Q within 2e-7 on the quick layout. The loads now see the speed
as a traced leaf (it was a compile-time constant), which XLA rounds differently; the
adaptive steps amplify that, as they do the vmap-width effect of the Monte Carlo study.
"""

from __future__ import annotations

import dataclasses

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._types import ArrayLike, Bool, Float, Int
from ..aero import class365_leading_car
from ..track import Track
from ..vehicle import PRESETS
from ..wind import SpectralFactors, WindField
from ._layout import PaperLayout, wind_key
from ._params import RunParams, key_leaf
from ._run import solve_run
from ._spec import RunSpec
from ._steps import aero_loads, run_track, wind_factors, wind_field
from ._sweep import SweepSettings
from ._winds import STUDY_SOLVERS, run_timing, scenario_params, scenario_spec

__all__ = [
    "RiskProblem",
    "risk_problem",
    "Peaks",
    "PEAK_FIELDS",
    "batch_peaks",
    "realisation_params",
    "realisation_field",
    "realisation_loads",
    "realisation_peaks",
    "keys_for",
]


class RiskProblem(eqx.Module):
    """Everything the realisations at one mean wind share (everything but the key): one
    run of the pipeline (`cwjax.pipeline`) and the spectral factors of its mean wind.

    **Fields**: `params` (`RunParams` of the scenario at U; each realisation replaces its
    `key`), `factors` (`SpectralFactors` of U), `track` (`run_track(spec, params)`,
    evaluated once outside the compiled block, as the paper study does: built inside it,
    XLA rounds the vector field differently and the adaptive steps amplify that to ≈ 7e-6
    in the peaks); static `spec` (`RunSpec`: the same for every U, so one compile serves
    all winds — U is the leaf `params.mean_wind`). The properties (`vehicle`,
    `coefficients`, `speed`, `wind`, `layout`, `timing`, `n_times`, `settings`) read them.
    """

    params: RunParams
    factors: SpectralFactors
    track: Track
    spec: RunSpec = eqx.field(static=True)

    @property
    def mean_wind(self) -> float:
        return float(self.params.mean_wind)

    @property
    def wind(self):
        return self.params.mean_wind

    @property
    def vehicle(self):
        return self.params.vehicle

    @property
    def coefficients(self):
        return self.params.coefficients

    @property
    def speed(self):
        return self.params.speed

    @property
    def layout(self) -> PaperLayout:
        return self.spec.layout

    @property
    def timing(self) -> RunSpec:
        """The run's grids (`start`, `end`, `max_duration`, `load_times`, … of the spec)."""
        return self.spec

    @property
    def n_times(self) -> int:
        return self.spec.n_field_times

    @property
    def settings(self) -> SweepSettings:
        return SweepSettings(self.spec.config, self.spec.layout.window, self.spec.temperature)


def risk_problem(spec, mean_wind: float, *, vehicle=None, coefficients=None):
    """`RiskProblem` of `spec` at `mean_wind` [m/s] (concrete; checks run before any compile).

    The spectral factors are those `study_field` (so `cwjax.wind.simulate_field`) uses for
    the same layout, run timing and U (`cwjax.pipeline.wind_factors`). `spec` is read for
    `mean_winds`, `layout`, `scenario(U)`, `wind_angle` and, if it has them, `vehicle` (a
    `cwjax.vehicle.PRESETS` name, used when `vehicle` is not given; default
    `"class365_like"`), `formulation` (default `"reference"`) and `solver` (a
    `STUDY_SOLVERS` key, default `"tsit5"`).
    """
    if float(mean_wind) not in spec.mean_winds:
        raise ValueError(f"mean_wind = {mean_wind!r} m/s is not one of {spec.mean_winds} m/s")
    vehicle = PRESETS[getattr(spec, "vehicle", "class365_like")]() if vehicle is None else vehicle
    coefficients = class365_leading_car() if coefficients is None else coefficients
    layout = spec.layout
    s = spec.scenario(float(mean_wind))
    timing = run_timing(layout, vehicle, coefficients, [s])
    formulation = getattr(spec, "formulation", "reference")
    solver = STUDY_SOLVERS[getattr(spec, "solver", "tsit5")]
    run_spec = scenario_spec(s, layout, timing, formulation=formulation, **dict(solver))
    params = scenario_params(s, vehicle, coefficients).replace(wind_angle=spec.wind_angle)
    return RiskProblem(
        params=params,
        factors=wind_factors(run_spec, params),
        track=run_track(run_spec, params),
        spec=run_spec,
    )


class Peaks(eqx.Module):
    """Per-realisation results (leading axis = realisation; NumPy out of `run_seeds`).

    **Fields**: `peak_unloading` [-] peak 2 m-mean ΔQ/Q over the 8 wheels and the run;
    `peak_unloading_at` [m] wheel track position; `peak_unloading_wheel` (0 = ws1 L);
    `full_unloading_length` [m] longest distance with ΔQ/Q ≥ 1; `peak_flange_climb` [-]
    peak 2 m-mean Y/Q; `peak_flange_climb_at` [m]; `ok` bool; `result` solver outcome (0 = success);
    `distance_reached` [m]; `num_steps`.
    """

    peak_unloading: Float[ArrayLike, " n"]
    peak_unloading_at: Float[ArrayLike, " n"]
    peak_unloading_wheel: Int[ArrayLike, " n"]
    full_unloading_length: Float[ArrayLike, " n"]
    peak_flange_climb: Float[ArrayLike, " n"]
    peak_flange_climb_at: Float[ArrayLike, " n"]
    ok: Bool[ArrayLike, " n"]
    result: Int[ArrayLike, " n"]
    distance_reached: Float[ArrayLike, " n"]
    num_steps: Int[ArrayLike, " n"]


PEAK_FIELDS = tuple(f.name for f in dataclasses.fields(Peaks))
#: `RunMetrics` names of the `Peaks` fields that are spelled differently there
_METRIC_OF = {
    "peak_unloading": "peak_unloading_ratio",
    "peak_flange_climb": "peak_flange_climb_ratio",
}


def realisation_params(problem: RiskProblem, key) -> RunParams:
    """The problem's `RunParams` with the turbulence `key` of one realisation."""
    return eqx.tree_at(lambda p: p.key, problem.params, key_leaf(key))


def realisation_field(problem: RiskProblem, key) -> WindField:
    """`U + u'` for one key: the pipeline's field from the precomputed factors."""
    return wind_field(problem.spec, realisation_params(problem, key), factors=problem.factors)


def realisation_loads(problem: RiskProblem, key):
    """`AeroLoads` of one realisation (`cwjax.pipeline.aero_loads` of its field)."""
    p = realisation_params(problem, key)
    return aero_loads(problem.spec, p, wind_field(problem.spec, p, factors=problem.factors))


def _one(problem: RiskProblem, key) -> Peaks:
    spec = problem.spec
    m = solve_run(
        problem.vehicle,
        problem.track,
        realisation_loads(problem, key),
        problem.speed,
        spec.config,
        spec.layout.window,
        spec.temperature,
    )
    return Peaks(**{name: getattr(m, _METRIC_OF.get(name, name)) for name in PEAK_FIELDS})


def batch_peaks(problem: RiskProblem, keys) -> Peaks:
    """`Peaks` (n,) of a batch of keys (n,): `vmap` of one realisation (not jitted; used by
    `realisation_peaks` and, per device, by `sharded_peaks` of `cwjax.studies._monte_carlo`)."""
    return jax.vmap(lambda k: _one(problem, k))(keys)


@eqx.filter_jit
def realisation_peaks(problem: RiskProblem, keys) -> Peaks:
    """`Peaks` (n,) of a batch of keys (n,) in one `jit` (one compile per batch size)."""
    return batch_peaks(problem, keys)


def keys_for(seeds, mean_wind: float):
    """Stacked `wind_key(seed, U)` for `seeds` (n,): the only randomness of a realisation."""
    return jnp.stack([wind_key(int(s), float(mean_wind)) for s in np.asarray(seeds).ravel()])
