"""`RunParams`: the array leaves of a run — what a study varies, vmaps or differentiates.

Every field is an array (or a pytree of arrays: the vehicle, the aerodynamic
coefficients), so `jax.vmap(cwjax.run, in_axes=(None, 0))(spec, RunParams.stack([...]))`
is a sweep in one compiled call and `jax.grad(lambda p: cwjax.run(spec, p).
smooth_peak_unloading_ratio)(params)` gives the sensitivity to every leaf at once.

The turbulence key is stored as its raw key data in float64 (`key`, shape (2,)): the
values are 32-bit integers, exact in float64, and a float leaf lets `jax.grad` take a whole
`RunParams` (its cotangent is zero; the realisation is not a differentiable quantity).
`prng_key` turns it back into a `jax.random` key. Keys come from `wind_key(seed, U)` of the
paper study, derived outside any trace, so that a run's turbulence is the same as the
paper study's for the same seed and mean wind.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range, is_concrete
from .._types import Array, Float
from ..aero import AeroCoefficients, class365_leading_car
from ..track import PAPER_CASES, balance_cant
from ..vehicle import Vehicle, class365_like
from ._layout import wind_key

__all__ = ["RunParams", "key_leaf"]

HALF_PI = math.pi / 2.0  # the paper's cross wind (cwjax.wind.WindSeen's default angle)


def key_leaf(key) -> Float[Array, " 2"]:
    """The float64 leaf of a `jax.random` key (its raw threefry key data, exact)."""
    return jnp.asarray(jax.random.key_data(key), dtype=jnp.float64)


def _f(x):
    return jnp.asarray(x, dtype=float)


def _f_or_none(x):
    return None if x is None else jnp.asarray(x, dtype=float)


class RunParams(eqx.Module):
    """Array leaves of a run (SI; a leading batch axis on every leaf for a stacked batch).

    **Fields**
    - `mean_wind` U [m/s] in [0, 100]: mean cross wind at the reference height (0: no
      wind, and no turbulence — the Kaimal turbulence scales with U).
    - `twist_slope` [m/m]: signed slope `1/N` of the first twist fault (the second is
      `RunSpec.twist_pattern[1]` times it: `−1/N` for the constant-wind pair, 0 for the
      single fault of a sudden-wind run).
    - `speed` V [m/s] > 0 (≥ `RunSpec.min_speed`).
    - `cant_deficiency` D [m] (negative = excess): the applied cant is
      `E = G V²/(g R) − D` (G = 1.5 m), so at a fixed D a change of speed changes E.
    - `radius` R [m] of the full curve (≥ 10 m).
    - `vehicle` (`cwjax.vehicle.Vehicle`), `coefficients` (`cwjax.aero.AeroCoefficients`).
    - `key` (2,) float64: raw key data of the turbulence realisation (module docstring).
    - `wind_angle` θ [rad] in [0, π]: the mean wind's angle to the track (π/2, the paper's
      cross wind, by default; 0 = from straight ahead; `cwjax.wind.WindSeen`).
    - `gust_amplitude` ΔU [m/s] in [0, 100], or `None` (no leaf): the gust's peak above the
      mean wind, for a spec of scenario `"gust"` (`RunSpec.gust` holds its shape).

    On a `TrackLayout` spec (the user's own track) `radius` and `cant_deficiency` are not
    read (the curves and their cant are the layout's); `twist_slope` is the first fault's
    slope (`TrackLayout.twist_slope`), the others scale with it.
    """

    mean_wind: Float[Array, "*b"] = eqx.field(converter=_f)
    twist_slope: Float[Array, "*b"] = eqx.field(converter=_f)
    speed: Float[Array, "*b"] = eqx.field(converter=_f)
    cant_deficiency: Float[Array, "*b"] = eqx.field(converter=_f)
    radius: Float[Array, "*b"] = eqx.field(converter=_f)
    vehicle: Vehicle
    coefficients: AeroCoefficients
    key: Float[Array, "*b 2"] = eqx.field(converter=_f)
    wind_angle: Float[Array, "*b"] = eqx.field(converter=_f, default=HALF_PI)
    gust_amplitude: Float[Array, "*b"] | None = eqx.field(converter=_f_or_none, default=None)

    def __check_init__(self):
        leaves = (self.mean_wind, self.twist_slope, self.speed, self.cant_deficiency)
        if not is_concrete((*leaves, self.radius)):
            return
        # 100 m/s: the CWC's root search at oblique angles (`CWCSettings.wind_max` ≤ 100);
        # the studies' own inputs stop at 60 m/s
        check_range("mean_wind", np.asarray(self.mean_wind), "m/s", low=0.0, high=100.0)
        check_range("twist_slope", np.asarray(self.twist_slope), "m/m", low=-0.1, high=0.1)
        check_range(
            "speed", np.asarray(self.speed), "m/s", low=0.0, high=150.0, low_inclusive=False
        )
        check_range("cant_deficiency", np.asarray(self.cant_deficiency), "m", low=-0.3, high=0.3)
        check_range("radius", np.asarray(self.radius), "m", low=10.0, high=1e7)
        if is_concrete(self.wind_angle):
            check_range("wind_angle", np.asarray(self.wind_angle), "rad", low=0.0, high=math.pi)
        if self.gust_amplitude is not None and is_concrete(self.gust_amplitude):
            check_range("gust_amplitude", np.asarray(self.gust_amplitude), "m/s", low=0, high=100)
        if self.key.shape[-1:] != (2,):
            raise ValueError(
                f"key has shape {self.key.shape}; allowed: (..., 2), the raw key data "
                "(`key_leaf(jax.random.key(seed))`)"
            )

    @property
    def prng_key(self):
        """The turbulence key as a `jax.random` key (threefry)."""
        data = jax.lax.stop_gradient(self.key).astype(jnp.uint32)
        return jax.random.wrap_key_data(data)

    @property
    def applied_cant(self):
        """Applied cant magnitude E = G V²/(g R) − D [m] (`cwjax.track.balance_cant`)."""
        return balance_cant(self.radius, self.speed) - self.cant_deficiency

    @classmethod
    def paper(
        cls,
        case: str = "A",
        *,
        mean_wind: float = 0.0,
        twist_ratio: float = 126.0,
        twist_sign: int = 1,
        seed: int = 0,
        speed: float | None = None,
        cant_deficiency: float | None = None,
        vehicle=None,
        coefficients=None,
        wind_angle: float = HALF_PI,
        gust_amplitude: float | None = None,
    ) -> RunParams:
        """The parameters of a paper-study run: case `A`/`B`/`C` of Table 1 (radius, speed,
        cant deficiency or excess unless given), mean wind U [m/s], twist 1:N of sign
        `twist_sign` (+1/−1), the turbulence of `seed` (`wind_key(seed, U)`, as in the paper
        study), `vehicle` (default `class365_like()`), `coefficients` (default
        `class365_leading_car()`), the mean wind at `wind_angle` θ [rad] to the track (π/2,
        the paper's cross wind), a gust `gust_amplitude` ΔU [m/s] above it (scenario
        `"gust"`)."""
        if case not in PAPER_CASES:
            raise ValueError(f"case = {case!r}; allowed: {', '.join(PAPER_CASES)}")
        check_range("twist_ratio", twist_ratio, "", low=10.0)
        if twist_sign not in (1, -1):
            raise ValueError(f"twist_sign = {twist_sign!r}; allowed: +1, -1")
        check_range("mean_wind", mean_wind, "m/s", low=0.0, high=60.0)
        check_range("seed", seed, "", low=0, high=2**31 - 1)
        c = PAPER_CASES[case]
        slope = 1.0 / float(twist_ratio)
        return cls(
            mean_wind=float(mean_wind),
            twist_slope=twist_sign * slope,
            speed=float(c.speed) if speed is None else speed,
            cant_deficiency=(
                float(c.deficiency) - float(c.excess)
                if cant_deficiency is None
                else cant_deficiency
            ),
            radius=float(c.radius),
            vehicle=class365_like() if vehicle is None else vehicle,
            coefficients=class365_leading_car() if coefficients is None else coefficients,
            key=key_leaf(wind_key(int(seed), float(mean_wind))),
            wind_angle=wind_angle,
            gust_amplitude=gust_amplitude,
        )

    @classmethod
    def on_track(
        cls,
        layout,
        *,
        speed: float,
        mean_wind: float = 0.0,
        seed: int = 0,
        vehicle=None,
        coefficients=None,
        wind_angle: float = HALF_PI,
        gust_amplitude: float | None = None,
    ) -> RunParams:
        """The parameters of a run on the user's own track (`TrackLayout`, with
        `RunSpec.on_track`): speed V [m/s], mean wind U [m/s], the turbulence of `seed`
        (`wind_key(seed, U)`, as `RunParams.paper`), the layout's own twist level
        (`twist_slope = layout.twist_slope`; 0 without faults), `vehicle`, `coefficients`,
        `wind_angle` and `gust_amplitude` as in `RunParams.paper`. `radius` and
        `cant_deficiency`, which a `TrackLayout` does not read, are set to a straight
        track's (1e7 m, 0 m)."""
        check_range("mean_wind", mean_wind, "m/s", low=0.0, high=60.0)
        check_range("seed", seed, "", low=0, high=2**31 - 1)
        return cls(
            mean_wind=float(mean_wind),
            twist_slope=float(layout.twist_slope),
            speed=speed,
            cant_deficiency=0.0,
            radius=1e7,
            vehicle=class365_like() if vehicle is None else vehicle,
            coefficients=class365_leading_car() if coefficients is None else coefficients,
            key=key_leaf(wind_key(int(seed), float(mean_wind))),
            wind_angle=wind_angle,
            gust_amplitude=gust_amplitude,
        )

    @staticmethod
    def stack(params: Sequence[RunParams]) -> RunParams:
        """Stack runs of equal structure along a new leading axis (a batch for `vmap`)."""
        if len(params) == 0:
            raise ValueError("RunParams.stack: params is empty; allowed: one or more RunParams")
        return jax.tree.map(lambda *xs: jnp.stack([jnp.asarray(x) for x in xs]), *params)

    def replace(self, **changes) -> RunParams:
        """A copy with the named leaves replaced (`mean_wind=10.0`, `vehicle=…`). The key is
        kept unless given, so a replaced mean wind scales the same realisation (common
        random numbers; `RunParams.paper` derives a new key per U)."""
        unknown = set(changes) - {f for f in self.__dataclass_fields__}
        if unknown:
            raise ValueError(
                f"RunParams.replace: unknown field(s) {sorted(unknown)}; allowed: "
                + ", ".join(self.__dataclass_fields__)
            )
        fields = {f: getattr(self, f) for f in self.__dataclass_fields__}
        fields.update(changes)
        return RunParams(**fields)
