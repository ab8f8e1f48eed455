"""`AeroLoads`: the aerodynamic load history that the vehicle model consumes.

Interface fixed in `docs/conventions.md` (Aero → vehicle). The loads are a wrench on the car
body expressed at two points:

- `side_force`, `lift`, `roll_moment` at the **moment reference point**: the track centre
  line at rail level, in the track-following frame (`y` left, `z` up, roll right-handed
  about `+x`);
- `yaw_moment` (and `pitch_moment`) about the car-body centre (mid-length of the car).

Sign of the rolling moment: right-handed about `+x`. A wind blowing in `+y` pushes the car in
`+y` and overturns it towards `+y` (left side goes *down*), so `roll_moment < 0` when
`side_force > 0`; its magnitude is the classical leeward overturning moment about the track
centre.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp

from .._checks import check_increasing, check_positive, check_range, is_concrete
from .._types import Array, Float


def _hermite_slopes(values: Float[Array, "n_t ..."], dt) -> Float[Array, "n_t ..."]:
    """Catmull-Rom node slopes (central differences) with zero slope at both end nodes.

    Zero end slopes make the interpolant join the constant extrapolation with a continuous
    first derivative, so the whole curve is C¹ on the real line.
    """
    interior = (values[2:] - values[:-2]) / (2.0 * dt)
    zero = jnp.zeros_like(values[:1])
    return jnp.concatenate([zero, interior, zero], axis=0)


def hermite_evaluate(t, t0, dt, values, slopes):
    """Cubic Hermite interpolation on a uniform grid, constant beyond the ends.

    **Arguments**: `t` scalar [s]; `t0`, `dt` grid start and step [s]; `values`, `slopes`
    (n_t, ...) node values and derivatives. **Returns** the interpolated value (...).
    C¹ in `t` and differentiable in `values` (cubic Hermite basis, e.g. de Boor, *A Practical
    Guide to Splines*, ch. IV).
    """
    n = values.shape[0]
    s = (jnp.asarray(t) - t0) / dt
    s = jnp.clip(s, 0.0, n - 1.0)
    i = jnp.clip(jnp.floor(s), 0, n - 2).astype(jnp.int32)
    x = s - i
    h00 = (1.0 + 2.0 * x) * (1.0 - x) ** 2
    h10 = x * (1.0 - x) ** 2
    h01 = x * x * (3.0 - 2.0 * x)
    h11 = x * x * (x - 1.0)
    return h00 * values[i] + h10 * dt * slopes[i] + h01 * values[i + 1] + h11 * dt * slopes[i + 1]


class AeroLoads(eqx.Module):
    """Aerodynamic loads on the car body as time histories on a uniform grid.

    **Fields** (docs/conventions.md, Aero → vehicle)
    - `times` (n_t,) [s], uniform from 0, same clock as the vehicle.
    - `side_force` (n_t,) [N], along `+y`, at the track centre line, rail level.
    - `lift` (n_t,) [N], along `+z`.
    - `roll_moment` (n_t,) [N m], right-handed about `+x` at the track centre, rail level
      (negative for a positive side force, see the module docstring).
    - `yaw_moment` (n_t,) [N m], about `+z` at the car-body centre (nose to the left is
      positive); non-zero only for partial exposure.
    - `pitch_moment` (n_t,) [N m], about `+y` at the car-body centre; zeros unless given.

    `evaluate(t)` interpolates all of them C¹ in `t` (cubic Hermite, Catmull-Rom slopes),
    differentiably in `t` and in every leaf, constant beyond the ends.
    """

    times: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    side_force: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    lift: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    roll_moment: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    yaw_moment: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)
    pitch_moment: Float[Array, " n_t"] = eqx.field(converter=jnp.asarray)

    def __init__(self, times, side_force, lift, roll_moment, yaw_moment, pitch_moment=None):
        self.times = jnp.asarray(times, dtype=float)
        self.side_force = jnp.asarray(side_force, dtype=float)
        self.lift = jnp.asarray(lift, dtype=float)
        self.roll_moment = jnp.asarray(roll_moment, dtype=float)
        self.yaw_moment = jnp.asarray(yaw_moment, dtype=float)
        if pitch_moment is None:
            pitch_moment = jnp.zeros_like(self.side_force)
        self.pitch_moment = jnp.asarray(pitch_moment, dtype=float)

    def __check_init__(self):
        n_t = self.times.shape[0] if self.times.ndim == 1 else -1
        if n_t < 2:
            raise ValueError(
                f"times must be 1-D with at least 2 samples [s]; got shape {self.times.shape}"
            )
        for name in ("side_force", "lift", "roll_moment", "yaw_moment", "pitch_moment"):
            shape = getattr(self, name).shape
            if shape != (n_t,):
                raise ValueError(f"{name} must have shape ({n_t},) like times; got {shape}")
        if is_concrete(self.times):
            check_increasing("times", self.times, "s")
            check_range("times[0]", self.times[0], "s", low=0.0, high=0.0)
            steps = jnp.diff(self.times)
            if float(jnp.max(jnp.abs(steps - steps[0]))) > 1e-9 * max(float(steps[0]), 1.0):
                raise ValueError("times must be uniformly spaced [s]")

    @property
    def dt(self) -> Float[Array, ""]:
        """Time step [s]."""
        return self.times[1] - self.times[0]

    @property
    def duration(self) -> Float[Array, ""]:
        """Last time [s]."""
        return self.times[-1]

    def _stacked(self) -> Float[Array, "n_t 5"]:
        return jnp.stack(
            [self.side_force, self.lift, self.roll_moment, self.yaw_moment, self.pitch_moment],
            axis=-1,
        )

    def evaluate_all(self, t) -> Float[Array, " 5"]:
        """`[side_force, lift, roll_moment, yaw_moment, pitch_moment]` at time `t` [s].

        The same interpolant as `hermite_evaluate` with the `_hermite_slopes` of the whole
        history, but only the four nodes `i − 1 … i + 2` around `t` are read (the two
        Catmull-Rom slopes it needs are formed from them), so the cost does not grow with
        the length of the history (this is evaluated at every vector-field call).
        """
        n = self.times.shape[0]
        dt = self.dt
        s = jnp.clip((jnp.asarray(t) - self.times[0]) / dt, 0.0, n - 1.0)
        i = jnp.clip(jnp.floor(s), 0, n - 2).astype(jnp.int32)
        idx = jnp.clip(i + jnp.arange(-1, 3, dtype=jnp.int32), 0, n - 1)
        nodes = jnp.stack(
            [
                a[idx]
                for a in (
                    self.side_force,
                    self.lift,
                    self.roll_moment,
                    self.yaw_moment,
                    self.pitch_moment,
                )
            ],
            axis=-1,
        )  # (4, 5): nodes i-1, i, i+1, i+2 (clamped; the end slopes are zero)
        v_m, v0, v1, v_p = nodes[0], nodes[1], nodes[2], nodes[3]
        slope0 = jnp.where(i > 0, (v1 - v_m) / (2.0 * dt), 0.0)
        slope1 = jnp.where(i + 1 < n - 1, (v_p - v0) / (2.0 * dt), 0.0)
        x = s - i
        h00 = (1.0 + 2.0 * x) * (1.0 - x) ** 2
        h10 = x * (1.0 - x) ** 2
        h01 = x * x * (3.0 - 2.0 * x)
        h11 = x * x * (x - 1.0)
        return h00 * v0 + h10 * dt * slope0 + h01 * v1 + h11 * dt * slope1

    def evaluate(self, t):
        """`(side_force [N], lift [N], roll_moment [N m], yaw_moment [N m])` at time `t` [s].

        C¹ cubic Hermite interpolation (constant beyond the ends); differentiable in `t`
        and in every leaf.
        """
        v = self.evaluate_all(t)
        return v[0], v[1], v[2], v[3]

    @classmethod
    def zeros(cls, duration, dt) -> AeroLoads:
        """Zero loads on `0, dt, …` up to at least `duration` [s] (`dt` [s] > 0)."""
        check_positive("dt", dt, "s")
        check_positive("duration", duration, "s")
        n = int(jnp.ceil(float(duration) / float(dt) - 1e-9)) + 1
        times = jnp.arange(n) * float(dt)
        z = jnp.zeros(n)
        return cls(times, z, z, z, z)
