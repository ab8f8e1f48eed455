"""Aerodynamic loads of the characteristic-wind-curve study and their derivative w.r.t.
the mean wind U (for the Newton step of `cwjax.studies._cwc.critical_wind`).

- `hat_loads`: the Chinese-hat gust (`cwjax.wind.ChineseHatGust`, constants in
  `CWCSettings`, assumptions documented in docs/cwc.md) seen by the train, through the
  unsteady loads (`cwjax.aero.unsteady_loads`), by `jax.jvp` in U;
- `turbulent_loads`: a Kaimal field of a fixed seed whose key does not depend on U
  (`turbulence_key`), so the loads and the peak are smooth in U.
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ..aero import unsteady_loads
from ..wind import ChineseHatGust, seen_by_train, simulate_field

__all__ = ["hat_loads", "turbulent_loads", "turbulence_key"]


@eqx.filter_jit
def _hat_loads(coefficients, mean_wind, speed, times, peak_time, settings):
    gust = ChineseHatGust(
        mean_wind,
        mean_wind * settings.gust_peak_ratio,
        peak_time,
        settings.gust_time_constant,
        settings.gust_tip_width,
    )
    seen = seen_by_train(gust, speed, 0.0, times=times)
    return unsteady_loads(coefficients, seen)


def _zero_time_tangent(loads, tangent):
    return eqx.tree_at(lambda lo: lo.times, tangent, jnp.zeros_like(loads.times))


@eqx.filter_jit
def _hat_loads_jvp(coefficients, mean_wind, speed, times, peak_time, settings):
    def f(u):
        return _hat_loads(coefficients, u, speed, times, peak_time, settings)

    return jax.jvp(f, (mean_wind,), (jnp.ones_like(mean_wind),))


def hat_loads(layout, mean_wind, speed):
    """Chinese-hat `AeroLoads` and their derivative w.r.t. the mean wind U [m/s] at train
    `speed` [m/s] on `layout` (a `CWCLayout` of `cwjax.studies._cwc`): `(loads,
    dloads/dU)` (the times' tangent is zero)."""
    loads, tangent = _hat_loads_jvp(
        layout.coefficients,
        jnp.asarray(mean_wind, float),
        jnp.asarray(speed, float),
        jnp.asarray(layout.load_times),
        layout.peak_time,
        layout.settings,
    )
    return loads, _zero_time_tangent(loads, tangent)


def turbulence_key(seed: int):
    """Key of the CWC turbulence: `fold_in(key(seed), 1)`, independent of U (unlike
    `cwjax.studies.wind_key`, which folds U in), so the peak is smooth in U."""
    return jax.random.fold_in(jax.random.key(int(seed)), 1)


@eqx.filter_jit
def _turbulent_loads_of_field(coefficients, field, speed, times, nose_start, stations):
    seen = seen_by_train(field, speed, nose_start, times=times, stations=stations)
    return unsteady_loads(coefficients, seen)


def turbulent_loads(layout, mean_wind, speed, seed=None):
    """Turbulent `AeroLoads` (Kaimal field of `seed`, default `settings.seed`) on `layout`
    (a `CWCLayout`) and their derivative w.r.t. the mean wind U [m/s]: `(loads,
    dloads/dU)`."""
    s = layout.settings
    seed = s.seed if seed is None else seed
    positions = np.arange(0.0, float(layout.track.length) + s.wind_spacing, s.wind_spacing)
    duration = float(layout.load_times[-1]) + s.wind_dt
    key = turbulence_key(seed)
    n_st = int(s.stations)
    length = float(layout.coefficients.car_length)
    stations = jnp.asarray(-np.linspace(0.0, length, n_st) if n_st > 1 else np.zeros(1))

    def loads_of(u):
        field = simulate_field(
            key, positions, duration, s.wind_dt, u, max_frequency=s.max_frequency
        )
        return _turbulent_loads_of_field(
            layout.coefficients,
            field,
            jnp.asarray(speed, float),
            jnp.asarray(layout.load_times),
            layout.start + layout.nose_offset,
            stations,
        )

    u = jnp.asarray(mean_wind, float)
    loads, tangent = jax.jvp(loads_of, (u,), (jnp.ones_like(u),))
    return loads, _zero_time_tangent(loads, tangent)
