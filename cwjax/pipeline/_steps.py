"""The steps of a run, each a pure function of `(spec, params, …)`: track → wind field →
aerodynamic loads (→ `cwjax.simulate` → `cwjax.metrics.run_metrics`, composed by
`cwjax.run`).

Each step works on concrete values (a study calls it eagerly, e.g. to share one turbulent
field between the runs at a mean wind) and inside `jit`/`vmap`/`grad` (the composed run).

- `run_track`: the paper layout (`cwjax.track.curve`: tangent `lead_in`, linear transition,
  full curve of radius R and applied cant `E = G V²/(g R) − D`, hand `spec.direction`) with
  two twist faults at `spec.twist_positions`, slopes `spec.twist_pattern × twist_slope`; or
  the design track of a `TrackLayout` with its faults, slopes `twist_pattern × twist_slope`
  (R and D are the paper curve's: not read there).
- `wind_field`: the turbulent field `U + u'` on `spec.field_positions` for the run's key
  (`cwjax.wind.simulate_field`: Kaimal, Davenport, Deodatis), or `None` for a steady
  wind. At U = 0 the field is identically 0 (no wind, no turbulence); it is synthesised at
  U = 1 m/s and masked, so that the trace never divides by a zero mean wind (the derivative
  at U = 0 is then 0 from the field, one-sided from above in reality).
- `aero_loads`: the wind seen by the moving car at `spec.stations` (faded in from the
  onset — with a gust on it for the `"gust"` scenario —, or released at the shelter exit;
  `seen_wind`) turned into `AeroLoads` by
  `cwjax.aero.unsteady_loads` on `spec.load_times`.
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np
import scipy.fft

from .._checks import is_concrete
from ..aero import AeroLoads, unsteady_loads
from ..track import Track, curve, twist_faults, with_twist_faults
from ..wind import (
    ShelterExit,
    SpectralFactors,
    UniformWind,
    WindField,
    WindSeen,
    WithOnset,
    seen_by_train,
    simulate_field,
    spectral_factors,
    synthesize,
)
from ._gust import gust_wind
from ._layout import twist_places
from ._params import RunParams
from ._spec import RunSpec
from ._track_layout import TrackLayout

__all__ = [
    "layout_track",
    "run_track",
    "wind_factors",
    "wind_field",
    "exposed_wind",
    "seen_wind",
    "aero_loads",
]


def layout_track(layout, scenario: str, direction: str, radius, applied_cant, twist_slope):
    """The `Track` of a run on `layout` (module docstring): curve of `radius` [m] and
    `applied_cant` [m] of hand `direction`, twist faults of `scenario` (`RunSpec.
    twist_positions`, `twist_pattern`) with first slope `twist_slope` [m/m]; on a
    `TrackLayout` its design track and faults (`radius`, `applied_cant`, `direction` not
    read)."""
    if isinstance(layout, TrackLayout):
        return with_twist_faults(layout.track(), layout.faults(twist_slope))
    track = curve(
        radius,
        applied_cant,
        length=layout.length,
        transition=layout.transition,
        lead_in=layout.lead_in,
        direction=direction,
    )
    positions, pattern = twist_places(layout, scenario)
    slope = jnp.asarray(twist_slope, dtype=float)
    faults = twist_faults(
        jnp.asarray(positions, dtype=float),
        slope=jnp.stack([pattern[0] * slope, pattern[1] * slope]),
        length=layout.twist_length,
        dwell=layout.twist_dwell,
        recovery=layout.twist_recovery,
        blend=layout.twist_blend,
    )
    return with_twist_faults(track, faults)


def run_track(spec: RunSpec, p: RunParams) -> Track:
    """The `Track` of the run (`layout_track` of the spec and the params)."""
    return layout_track(
        spec.layout, spec.scenario, spec.direction, p.radius, p.applied_cant, p.twist_slope
    )


def wind_factors(spec: RunSpec, p: RunParams) -> SpectralFactors:
    """The seed-independent spectral factors of the run's field at `p.mean_wind` > 0 (what
    `wind_field` factorises; computed once and shared by many keys, e.g. a Monte Carlo
    study: `wind_field(spec, p, factors=...)`)."""
    lay = spec.layout
    return spectral_factors(
        spec.field_positions,
        lay.wind_dt,
        p.mean_wind,
        n_fft=int(scipy.fft.next_fast_len(spec.n_field_times)),
        max_frequency=lay.max_frequency,
    )


def wind_field(spec: RunSpec, p: RunParams, factors=None) -> WindField | None:
    """The turbulent field of the run, or `None` for `spec.wind == "steady"`.

    With `factors` (`wind_factors` at the same mean wind, > 0) only the synthesis for
    `p.key` runs (`cwjax.wind.synthesize`): the same field `simulate_field` gives, to
    rounding, at a fraction of the cost."""
    if spec.wind == "steady":
        return None
    lay = spec.layout
    if factors is not None:
        turb = synthesize(p.prng_key, factors, spec.n_field_times)
        times = jnp.arange(spec.n_field_times, dtype=float) * lay.wind_dt
        return WindField(factors.positions, times, factors.mean_speed + turb, factors.mean_speed)
    u = jnp.asarray(p.mean_wind, dtype=float)
    calm = u <= 0.0
    u_safe = jnp.where(calm, 1.0, u)
    field = simulate_field(
        p.prng_key,
        spec.field_positions,
        spec.field_duration,
        lay.wind_dt,
        u_safe,
        max_frequency=lay.max_frequency,
    )
    return WindField(
        field.positions,
        field.times,
        jnp.where(calm, 0.0, field.u),
        jnp.where(calm, 0.0, field.mean_speed),
    )


def exposed_wind(spec: RunSpec, p: RunParams, field):
    """The wind of the run as an `AbstractWind`: `field` (or the steady mean wind) faded in
    from the onset (not faded on a `TrackLayout` with `onset = None`; constant, plus the
    gust of `spec.gust` with amplitude `p.gust_amplitude` for `"gust"`,
    `cwjax.pipeline.gust_wind`) or released at the shelter exit (sudden)."""
    if field is None and spec.wind == "turbulent":
        # a turbulent run without a field is a calm one (the study skips the field at U = 0)
        if not (is_concrete(p.mean_wind) and np.all(np.asarray(p.mean_wind) == 0.0)):
            raise ValueError(
                "field = None for a turbulent wind with mean_wind != 0; allowed: the "
                "field of `wind_field(spec, params)` (None only for U = 0 or a steady wind)"
            )
        base = UniformWind(0.0)
    elif field is None:
        base = UniformWind(p.mean_wind)
    else:
        base = field
    if spec.scenario == "sudden":
        return ShelterExit(base, spec.shelter_end, spec.layout.shelter_transition)
    lay = spec.layout
    faded = base if lay.onset is None else WithOnset(base, lay.onset, lay.onset_length)
    if spec.scenario == "gust":
        return gust_wind(faded, spec.gust, p.gust_amplitude, p.speed, spec.start)
    return faded


def seen_wind(spec: RunSpec, p: RunParams, field) -> WindSeen:
    """The wind the moving car sees at `spec.stations` on `spec.load_times` (clock 0 at the
    run start; the car's front end at `spec.nose_start + V t`), from `field`
    (`wind_field`'s result): the relative wind speed and yaw angle `aero_loads` turns into
    loads (`cwjax.wind.seen_by_train`)."""
    return seen_by_train(
        exposed_wind(spec, p, field),
        p.speed,
        spec.nose_start,
        times=jnp.asarray(spec.load_times),
        stations=jnp.asarray(spec.stations),
        wind_angle=p.wind_angle,
        # the load grid is sized for the slowest run (`spec.min_speed`), so a faster run's
        # grid outlasts it, and the field's last point (1980 m on the paper's 2 km layout)
        # covers the last 20 m: both by design (docs/method.md §2)
        beyond_field="hold",
    )


def aero_loads(spec: RunSpec, p: RunParams, field) -> AeroLoads:
    """`AeroLoads` of the run on `spec.load_times`, from `field` (`wind_field`'s result):
    `seen_wind` through `cwjax.aero.unsteady_loads`."""
    return unsteady_loads(p.coefficients, seen_wind(spec, p, field))
