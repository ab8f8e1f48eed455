"""Wind → loads for every run of the paper study (docs/paper.md), on the run pipeline.

A `Scenario` (one run of the matrix) maps to a `RunSpec` (`scenario_spec`: its kind, curve
hand, the study's grids) and a `RunParams` (`scenario_params`: case values, mean wind,
twist, the key `wind_key(seed, U)`); the field and loads are then the pipeline's steps
(`cwjax.pipeline.wind_field`, `aero_loads`). One turbulent field per (seed, mean wind) on
the paper's grid (points `wind_spacing` apart along the whole track), long enough for the
slowest run of the study, is shared by every run at that wind. A mean wind of 0 m/s is no
wind at all (the Kaimal turbulence scales with U, so it vanishes too).
"""

from __future__ import annotations

import numpy as np

from ..aero import AeroLoads
from ._layout import PaperLayout
from ._layout import wind_key as _wind_key
from ._params import RunParams
from ._params import key_leaf as _key_leaf
from ._scenarios import Scenario
from ._spec import RunSpec, RunTiming
from ._steps import aero_loads, exposed_wind, wind_field

__all__ = [
    "RunTiming",
    "run_timing",
    "scenario_spec",
    "scenario_params",
    "study_field",
    "scenario_loads",
    "scenario_wind",
]


def run_timing(layout, vehicle, coefficients, scenarios) -> RunTiming:
    """`RunTiming` for a list of `Scenario`s (grids sized for the slowest)."""
    return RunTiming(layout, vehicle, coefficients, [s.speed for s in scenarios])


#: The integrators of the paper and risk studies (`SimulationConfig` fields as `(name,
#: value)` pairs): Tsit5 at the `SimulationConfig` defaults (rtol 1e-6; the default), or
#: Bogacki–Shampine 3(2) at rtol 1e-5 (opt-in: on the stability-limited vehicle 1.3× faster,
#: every peak of the seed-0 paper matrix within 3e-4, but a lifted-wheel risk realisation
#: off by 0.094 in Y/Q where Tsit5 at 1e-6 matches rtol 1e-8 to 5 digits;
#: docs/performance.md §9).
STUDY_SOLVERS = {
    "bosh3": (("solver", "bosh3"), ("rtol", 1e-5), ("atol", 1e-7)),
    "tsit5": (),
}


def check_study_solver(solver: str) -> None:
    """`ValueError` naming `solver` unless it is a `STUDY_SOLVERS` key."""
    if solver not in STUDY_SOLVERS:
        raise ValueError(f"solver = {solver!r}; allowed: {', '.join(STUDY_SOLVERS)}")


def scenario_spec(s: Scenario, layout: PaperLayout, timing, **solver_options) -> RunSpec:
    """The `RunSpec` of run `s` with the study's grids `timing`."""
    return RunSpec.from_timing(
        timing, layout, scenario=s.scenario, direction=s.direction, **solver_options
    )


def scenario_params(s: Scenario, vehicle, coefficients) -> RunParams:
    """The `RunParams` of run `s`: its case values, U, signed twist slope, key."""
    sign = 1 if s.twist_sign == 0 else s.twist_sign
    return RunParams(
        mean_wind=s.mean_wind,
        twist_slope=sign * (1.0 / s.twist_ratio),
        speed=s.speed,
        cant_deficiency=s.deficiency - s.excess,
        radius=s.radius,
        vehicle=vehicle,
        coefficients=coefficients,
        key=_key_leaf(_wind_key(s.seed, s.mean_wind)),
    )


def study_field(layout: PaperLayout, timing, seed: int, mean_wind: float):
    """Turbulent field `U + u'` (Kaimal, Davenport, Deodatis) for `seed` and U [m/s] > 0 on
    points `0, Δx, …` below `layout.length`, duration `timing.field_duration`; `None` for
    U = 0 (`cwjax.pipeline.wind_field` of any run of the study at that U)."""
    if mean_wind <= 0.0:
        return None
    spec = RunSpec.from_timing(timing, layout)
    params = RunParams(
        mean_wind=float(mean_wind),
        twist_slope=0.0,
        speed=timing.min_speed,
        cant_deficiency=0.0,
        radius=1e3,
        vehicle=None,  # the field reads only U and the key
        coefficients=None,
        key=_key_leaf(_wind_key(seed, mean_wind)),
    )
    return wind_field(spec, params)


def scenario_wind(s: Scenario, layout: PaperLayout, timing, field):
    """The wind of run `s` as an `AbstractWind` (`field` from `study_field`, or `None`)."""
    return exposed_wind(scenario_spec(s, layout, timing), scenario_params(s, None, None), field)


def scenario_loads(s: Scenario, layout: PaperLayout, timing, field, coefficients) -> AeroLoads:
    """`AeroLoads` of run `s` on `timing.load_times` (clock: 0 at the run start).

    The car's front end is at `timing.nose_start + V t`; `layout.stations` (constant wind)
    or `layout.sudden_stations` (sudden wind) stations are spread evenly over `[−L, 0]`.
    `field` is the study's field at the run's U (`study_field`), or `None` at U = 0.
    """
    spec = scenario_spec(s, layout, timing)
    # the loads read the speed, the mean wind (a steady wind) and the coefficients
    return aero_loads(spec, scenario_params(s, None, coefficients), field)


def loads_at_distance(loads: AeroLoads, timing, speed: float, distance):
    """Side force [N] of `loads` at body-centre positions `distance` [m] (NumPy, for plots)."""
    t = (np.asarray(distance) - timing.start) / speed
    return np.interp(t, np.asarray(loads.times), np.asarray(loads.side_force))
