"""A deterministic gust on the run's wind (`RunSpec.scenario == "gust"`): the static shape
of the gust (`GustShape`: which gust, where along the track, how long) and the wind it
makes, `gust_wind` — the run's mean wind (steady or turbulent, faded in from the onset)
plus the gust's rise above it, whose amplitude is the array leaf `RunParams.gust_amplitude`
(so that `jax.grad` can take the sensitivity to it).

The gusts are `cwjax.wind`'s, as felt along the train's path (uniform along the car):
- `"chinese_hat"`: `cwjax.wind.ChineseHatGust`, `ΔU exp(−|t − t_p|_w / τ)` (EN 14067-6
  style; its constants are parameters, see that class);
- `"cosine"`: `cwjax.wind.CosineGust`, `(ΔU/2)(1 − cos(2π (t − t_0)/T))` over `T`, peak at
  mid-gust (docs/method.md §6).
`t_p` is when the car-body centre passes `position` at the run's speed V: `t_p = (position −
start)/V` on the run's clock (the centre is at `start` at `t = 0`), or a fixed `time` [s]
after the run start at every speed (the characteristic-wind-curve study's gust, which
peaks `3 τ` after the start whatever the train speed); a cosine gust given by its `length`
[m] along the track lasts `T = length / V`.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp

from .._checks import check_positive, check_range
from ..wind import AbstractWind, ChineseHatGust, CosineGust

__all__ = ["GUSTS", "GustShape", "GustOn", "gust_wind"]

#: Gust shapes of the `"gust"` scenario.
GUSTS = ("chinese_hat", "cosine")


class GustShape(eqx.Module):
    """The static part of a gust (Python scalars, SI; the amplitude is a `RunParams` leaf).

    **Fields**
    - `model` `"chinese_hat"` | `"cosine"` (`GUSTS`).
    - `position` [m]: track position of the car-body centre when the gust peaks; or `time`
      [s] ≥ 0: when it peaks on the run's clock (`t = 0` at the run start), at every speed.
      Exactly one of the two.
    - `time_constant` τ [s] > 0 and `tip_width` w [s] > 0: the Chinese hat's decay time and
      the rounding of its cusp (`cwjax.wind.ChineseHatGust`; defaults 1.0 s, 0.05 s).
    - `duration` T [s] or `length` [m] (one of them, for `"cosine"`): how long the gust
      lasts, in time or as the distance the train runs through it (`T = length / V`).
    """

    model: str = eqx.field(static=True)
    position: float | None = eqx.field(static=True, default=None)
    time_constant: float = eqx.field(static=True, default=1.0)
    tip_width: float = eqx.field(static=True, default=0.05)
    duration: float | None = eqx.field(static=True, default=None)
    length: float | None = eqx.field(static=True, default=None)
    time: float | None = eqx.field(static=True, default=None)

    def __check_init__(self):
        if self.model not in GUSTS:
            raise ValueError(f"gust model = {self.model!r}; allowed: {', '.join(GUSTS)}")
        if (self.position is None) == (self.time is None):
            raise ValueError(
                f"gust position = {self.position!r} m, time = {self.time!r} s; allowed: "
                "exactly one of them (where the car-body centre is, or when on the run's "
                "clock, at the gust's peak)"
            )
        if self.time is not None:
            check_range("gust time", self.time, "s", low=0.0, high=1e4)
        check_positive("gust time_constant", self.time_constant, "s")
        check_positive("gust tip_width", self.tip_width, "s")
        if self.model == "cosine":
            if (self.duration is None) == (self.length is None):
                raise ValueError(
                    "a cosine gust needs its duration [s] or its length [m], exactly one"
                )
            if self.duration is not None:
                check_positive("gust duration", self.duration, "s")
            else:
                check_positive("gust length", self.length, "m")

    def half_extent(self, speed: float) -> float:
        """Half the distance [m] the car centre runs while the gust blows noticeably at
        `speed` [m/s]: half the cosine's length, or 3 τ V for the Chinese hat (e^−3 ≈ 5 %
        of the peak)."""
        if self.model == "cosine":
            return 0.5 * (self.length if self.length is not None else self.duration * speed)
        return 3.0 * self.time_constant * speed


class GustOn(AbstractWind):
    """`wind` plus the rise of `gust` (a `cwjax.wind` gust with `mean_speed = 0`, so that its
    `velocity` is the rise above the mean alone); the mean speed is `wind`'s.

    **Fields**: `wind` (`AbstractWind`), `gust` (`ChineseHatGust` | `CosineGust`),
    `mean_speed` U [m/s] (`wind.mean_speed`: the admittance's linearisation point).
    """

    wind: AbstractWind
    gust: AbstractWind
    mean_speed: jnp.ndarray

    def __init__(self, wind: AbstractWind, gust: AbstractWind):
        self.wind = wind
        self.gust = gust
        self.mean_speed = jnp.asarray(wind.mean_speed, dtype=float)

    def velocity(self, x, t):
        return self.wind.velocity(x, t) + self.gust.velocity(x, t)


def gust_wind(wind: AbstractWind, shape: GustShape, amplitude, speed, start) -> GustOn:
    """`wind` with the gust of `shape` and `amplitude` ΔU [m/s] (peak minus mean) for a car
    centre at `start` [m] at `t = 0` running at `speed` V [m/s] (module docstring)."""
    speed = jnp.asarray(speed, dtype=float)
    if shape.time is not None:
        peak_time = jnp.asarray(shape.time, dtype=float)
    else:
        peak_time = (shape.position - start) / speed
    if shape.model == "chinese_hat":
        gust = ChineseHatGust(
            mean_speed=0.0,
            peak_speed=amplitude,
            peak_time=peak_time,
            time_constant=shape.time_constant,
            tip_width=shape.tip_width,
        )
    else:
        duration = shape.duration if shape.duration is not None else shape.length / speed
        gust = CosineGust(
            mean_speed=0.0,
            amplitude=amplitude,
            start=peak_time - 0.5 * duration,
            duration=duration,
        )
    return GustOn(wind, gust)
