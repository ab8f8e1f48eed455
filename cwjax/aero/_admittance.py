"""Aerodynamic admittance and weighting functions (docs/method.md §3, Eqs. 6–8).

- Eq. 6, admittance fit: `X² = [(1 − (n̄/n̄′)²)² + (2 ξ n̄/n̄′)²]^(−1/k)`, `n̄ = n L / U`.
- Eq. 7, general weighting function `h(τ) = a sin(bτ) e^(−cτ)`, transform
  `H(n) = a b / ((c + iω)² + b²)`, `ω = 2πn`.
- Eq. 8, simplified dimensional weighting function `h(τ) = c² τ e^(−cτ)`,
  `c = 2π n̄′ U_R / L`, transform `H(n) = 1 / (1 + i n/n₀)²`, `n₀ = n̄′ U_R / L`, i.e.
  `|H|² = 1/(1 + (n/n₀)²)²`: two cascaded first-order lags of time constant `1/c`.
  (Eq. 8 is the `b → 0` limit of Eq. 7 with `a b = c²`; Eq. 6 with `ξ = k = 1` equals its
  `|H|²`.)

Following the issue's anchor, the speed in Eq. 8 is the mean relative wind speed `U_R`
(at U = 22 m/s, V = 100 mph: `U_R = 49.8 m/s`, peaks `c/e` = 2.2 s⁻¹ side, 3.7 s⁻¹ lift).
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_nonnegative, check_positive, check_range
from .._types import Array, Float

#: Yaw [rad] of the paper's Figure 6 anchor: U = 22 m/s, V = 100 mph = 44.704 m/s.
FIGURE6_YAW = float(np.arctan2(22.0, 44.704))


def admittance_model(reduced_frequency, n_bar_prime, damping_ratio, k):
    """Squared aerodynamic admittance `X²(n̄)` [-] of the paper's Eq. 6.

    **Arguments**: `reduced_frequency` n̄ = n L / U [-] (≥ 0, any shape); `n_bar_prime`
    n̄′ [-] > 0; `damping_ratio` ξ [-] > 0; `k` [-] > 0 (broadcasting).
    **Returns** `[(1 − r²)² + (2 ξ r)²]^(−1/k)`, `r = n̄ / n̄′`. The parameters "have no
    physical meaning" (paper); `X² → 1` as `n̄ → 0` (quasi-steady limit).
    """
    check_nonnegative("reduced_frequency", reduced_frequency)
    check_positive("n_bar_prime", n_bar_prime)
    check_positive("damping_ratio", damping_ratio)
    check_positive("k", k)
    r = jnp.asarray(reduced_frequency) / n_bar_prime
    base = (1.0 - r * r) ** 2 + (2.0 * damping_ratio * r) ** 2
    return jnp.exp(-jnp.log(base) / k)


def decay_rate(n_bar_prime, relative_speed, length=20.0):
    """`c = 2π n̄′ U_R / L` [1/s], the decay rate (inverse lag time constant) of Eq. 8."""
    return 2.0 * jnp.pi * jnp.asarray(n_bar_prime) * relative_speed / length


def weighting_function(lag, n_bar_prime, relative_speed, length=20.0):
    """Eq. 8 weighting function `h(τ) = c² τ e^(−cτ)` [1/s] (zero for τ < 0), unit area.

    **Arguments**: `lag` τ [s] (any shape); `n_bar_prime` n̄′ [-] > 0; `relative_speed`
    U_R [m/s] > 0; `length` L [m] > 0 (paper: 20 m). `c = 2π n̄′ U_R / L`. Its peak,
    at τ = 1/c, is `c / e`; `∫₀^∞ h dτ = 1`.
    """
    check_positive("n_bar_prime", n_bar_prime)
    check_positive("relative_speed", relative_speed, "m/s")
    check_positive("length", length, "m")
    tau = jnp.asarray(lag)
    c = decay_rate(n_bar_prime, relative_speed, length)
    tpos = jnp.maximum(tau, 0.0)
    return jnp.where(tau >= 0, c * c * tpos * jnp.exp(-c * tpos), 0.0)


def weighting_function_transform(frequency, n_bar_prime, relative_speed, length=20.0):
    """Fourier transform `H(n) = ∫ h(τ) e^(−2πinτ) dτ = 1/(1 + i n/n₀)²` of Eq. 8 [-].

    **Arguments**: `frequency` n [Hz] (any shape); others as `weighting_function`.
    `n₀ = n̄′ U_R / L`; `|H|² = 1/(1 + (n/n₀)²)²`, phase `−2 atan(n/n₀)`.
    """
    n0 = jnp.asarray(n_bar_prime) * relative_speed / length
    return 1.0 / (1.0 + 1j * jnp.asarray(frequency) / n0) ** 2


def damped_sine_weighting(lag, a, b, c):
    """General weighting function of Eq. 7: `h(τ) = a sin(bτ) e^(−cτ)` for τ ≥ 0, else 0.

    **Arguments**: `lag` τ [s]; `a` [1/s]; `b` [rad/s]; `c` [1/s] > 0. **Returns** [1/s].
    Unit area (quasi-steady limit) when `a b / (b² + c²) = 1`.
    """
    check_positive("c", c, "1/s")
    tau = jnp.asarray(lag)
    tpos = jnp.maximum(tau, 0.0)
    return jnp.where(tau >= 0, a * jnp.sin(b * tpos) * jnp.exp(-c * tpos), 0.0)


def damped_sine_transform(frequency, a, b, c):
    """Analytic Fourier transform of Eq. 7, `H(n) = a b / ((c + iω)² + b²)`, `ω = 2πn` [-].

    From `∫₀^∞ sin(bτ) e^(−sτ) dτ = b / (s² + b²)` with `s = c + iω` (Laplace table).
    """
    s = c + 2j * jnp.pi * jnp.asarray(frequency)
    return a * b / (s * s + b * b)


def along_flow_extent(yaw, car_length, car_width):
    """`D(β) = L |cos β| + W |sin β|` [m]: the car's extent along the relative wind."""
    yaw = jnp.asarray(yaw)
    return car_length * jnp.abs(jnp.cos(yaw)) + car_width * jnp.abs(jnp.sin(yaw))


class AdmittanceParameters(eqx.Module):
    """n̄′ of Eq. 8 as a function of yaw, for side force and lift (the roll moment uses side).

    `n̄′(β) = n̄′_ref · (D(β_ref) / D(β))^p`, `D(β) = L |cos β| + W |sin β|`.

    - Anchors (issue 3, from the paper's Figure 6 at U = 22 m/s, V = 100 mph, β_ref ≈ 26.2°):
      `side_reference = 0.38`, `lift_reference = 0.64`.
    - Yaw dependence (cwjax's modelling assumption; the paper only says n̄′ depends on yaw):
      with frozen turbulence the car averages a gust of wavelength `U_R / n` over its extent
      along the relative flow, `D(β)`, so the cut-off frequency scales as `U_R / D(β)`, i.e.
      `n̄′ ∝ L / D(β)` (p = 1): n̄′ rises from 0.364 (side) at β = 0 to 0.49 at 51°.
      `exponent = 0` gives a yaw-independent n̄′.

    **Fields**: `side_reference`, `lift_reference` [-] > 0; `reference_yaw` [rad];
    `car_length` L [m] (20), `car_width` W [m] (2.81, Class 365 body width,
    docs/vehicle_reference.md); `exponent` p [-].
    """

    side_reference: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=0.38)
    lift_reference: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=0.64)
    reference_yaw: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=FIGURE6_YAW)
    car_length: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=20.0)
    car_width: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=2.81)
    exponent: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=1.0)

    def __check_init__(self):
        check_positive("side_reference", self.side_reference)
        check_positive("lift_reference", self.lift_reference)
        check_range("reference_yaw", self.reference_yaw, "rad", low=-np.pi / 2, high=np.pi / 2)
        check_positive("car_length", self.car_length, "m")
        check_nonnegative("car_width", self.car_width, "m")

    def _scale(self, yaw):
        d = along_flow_extent(yaw, self.car_length, self.car_width)
        d_ref = along_flow_extent(self.reference_yaw, self.car_length, self.car_width)
        return (d_ref / d) ** self.exponent

    def side(self, yaw):
        """n̄′ for side force (and rolling and yaw moments) at yaw `β` [rad]."""
        return self.side_reference * self._scale(yaw)

    def lift(self, yaw):
        """n̄′ for lift at yaw `β` [rad]."""
        return self.lift_reference * self._scale(yaw)
