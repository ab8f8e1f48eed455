"""The wind seen by a train moving through a wind field (docs/method.md §2, last bullet)."""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_finite, check_nonnegative, check_positive, is_concrete
from .._types import Array, Float


class WindSeen(eqx.Module):
    """Wind normal to the track as seen at stations along a moving train.

    See `docs/conventions.md` (Wind → aero). `relative_speed` and `yaw` are derived:
    `U_R = sqrt(u² + V²)`, `β = atan2(u, V)` (docs/method.md §2; the paper's printed
    `tan⁻¹(V/u)` is a typo).

    **Fields**
    - `times` (n_t,) [s], uniform from 0.
    - `stations` (n_s,) [m], offsets from the car's front end (0 = nose, negative = rearward).
    - `distance` (n_t,) [m], track position of the front end.
    - `u` (n_t, n_s) [m/s], wind normal to the track (mean + fluctuation), 0 where sheltered.
    - `mean_speed` [m/s] scalar, the mean wind `U`; `train_speed` [m/s] scalar, `V`.
    """

    times: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    stations: Float[Array, " n_s"] = eqx.field(converter=jnp.asarray)
    distance: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    u: Float[Array, "n_t n_s"] = eqx.field(converter=jnp.asarray)
    mean_speed: Float[Array, ""] = eqx.field(converter=jnp.asarray)
    train_speed: Float[Array, ""] = eqx.field(converter=jnp.asarray)

    @property
    def relative_speed(self) -> Float[Array, "n_t n_s"]:
        """`U_R = sqrt(u² + V²)` [m/s]."""
        return jnp.sqrt(self.u**2 + self.train_speed**2)

    @property
    def yaw(self) -> Float[Array, "n_t n_s"]:
        """Yaw angle `β = atan2(u, V)` [rad] (0 for no wind; falls as V rises)."""
        return jnp.arctan2(self.u, self.train_speed)

    @property
    def dt(self) -> Float[Array, ""]:
        """Time step [s] of the uniform grid."""
        return self.times[1] - self.times[0]


def seen_by_train(
    wind,
    train_speed,
    start=0.0,
    *,
    times=None,
    stations=None,
) -> WindSeen:
    """Sample a wind along the path of a train running at constant speed.

    The reference point (the car's front end) is at `x(t) = start + V t`; station `s` is at
    `x(t) + s`; `u[t, s] = wind.velocity(x(t) + s, t)` (docs/method.md §2: the field is
    interpolated linearly between its 20 m points).

    **Arguments**
    - `wind`: any `AbstractWind` (turbulent `WindField` or a deterministic scenario).
    - `train_speed` V [m/s] ≥ 0; `start` [m], track position at `t = 0`.
    - `times` (n_t,) [s], uniform from 0; default: the `times` of a `WindField` (required
      for deterministic winds).
    - `stations` (n_s,) [m] offsets from the nose (≤ 0 towards the tail); default `(0,)`.

    **Returns** `WindSeen` (docs/conventions.md): `u` (n_t, n_s), `relative_speed`
    `sqrt(u² + V²)`, `yaw` `atan2(u, V)`.
    """
    check_nonnegative("train_speed", train_speed, "m/s")
    check_finite("start", start, "m")
    if times is None:
        times = getattr(wind, "times", None)
        if times is None:
            raise ValueError(
                f"times is required for a deterministic wind ({type(wind).__name__}); "
                "allowed: a uniform (n_t,) grid in s starting at 0"
            )
    times = jnp.asarray(times, float)
    if times.ndim != 1 or times.shape[0] < 2:
        raise ValueError(f"times must be a 1-D grid of ≥ 2 samples [s]; got shape {times.shape}")
    if is_concrete(times):
        t = np.asarray(times)
        steps = np.diff(t)
        if abs(t[0]) > 1e-12 or not np.allclose(steps, steps[0], rtol=1e-9, atol=1e-12):
            raise ValueError(
                f"times must be uniform and start at 0 [s]; got start {t[0]:g} s, steps "
                f"{steps.min():g}..{steps.max():g} s"
            )
        check_positive("times step", steps[0], "s")
    stations = jnp.zeros(1) if stations is None else jnp.asarray(stations, float)
    if stations.ndim != 1:
        raise ValueError(f"stations must be 1-D [m]; got shape {stations.shape}")
    check_finite("stations", stations, "m")
    distance = start + train_speed * times
    u = wind.velocity(distance[:, None] + stations[None, :], times[:, None])
    return WindSeen(
        times=times,
        stations=stations,
        distance=distance,
        u=u,
        mean_speed=jnp.asarray(wind.mean_speed, float),
        train_speed=jnp.asarray(train_speed, float),
    )
