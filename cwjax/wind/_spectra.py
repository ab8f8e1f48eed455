"""Point spectra of the turbulence components u', v', w' (docs/method.md §2, docs/wind.md).

Kaimal forms, `f = n z / U` (Kaimal, Wyngaard, Izumi & Coté 1972, Q. J. R. Meteorol.
Soc. 98, 563–589, neutral surface layer; u in the paper's form):
`n S_u/u*² = 200 f/(1 + 50 f)^(5/3)`, `n S_v/u*² = 17 f/(1 + 9.5 f)^(5/3)`,
`n S_w/u*² = 2 f/(1 + 5.3 f^(5/3))`.

All spectra are **one-sided** in cyclic frequency `n` [Hz]: `σ_u² = ∫_0^∞ S(n) dn`,
`S` in [m²/s²/Hz]. The paper prints the Kaimal spectrum in angular frequency; the cyclic
form used here integrates to `6 u*²` exactly (checked in `tests/test_wind_spectra.py`).
"""

from __future__ import annotations

import abc
import math

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_positive, is_concrete
from .._types import Array, ArrayLike, Float

COMPONENTS = ("u", "v", "w")  # along the mean wind, lateral, vertical
VON_KARMAN_CONSTANT = 0.4  # K in u* = K U / ln(z / z0) (docs/method.md §2)
# ∫_0^∞ 4 dx / (1 + 70.8 x²)^(5/6) = 4 sqrt(π) Γ(1/3) / (2 sqrt(70.8) Γ(5/6)) = 0.99985
# (the customary 70.8 is rounded from 70.78, which would give exactly 1)
VON_KARMAN_NORM = (
    4.0 * math.sqrt(math.pi) * math.gamma(1 / 3) / (2.0 * math.sqrt(70.8) * math.gamma(5 / 6))
)


# ∫_0^∞ of the Kaimal forms / u*²: 6 (u); 17·3/(2·9.5) (v); 2·5.3^(−3/5)·(3π/5)/sin(3π/5) (w)
KAIMAL_V_NORM = 17.0 / (9.5 * 2.0 / 3.0)
KAIMAL_W_NORM = 2.0 * 5.3 ** (-0.6) * (0.6 * math.pi) / math.sin(0.6 * math.pi)


def check_component(component: str) -> None:
    """`ValueError` unless `component` is one of 'u', 'v', 'w'."""
    if component not in COMPONENTS:
        raise ValueError(f"component = {component!r}; allowed: 'u', 'v', 'w'")


def check_height_above_roughness(height, roughness) -> None:
    """`ValueError` unless `0 < roughness < height` [m] (concrete values; the log law
    `ln(z / z0)` needs the height above the roughness length)."""
    check_positive("height", height, "m")
    check_positive("roughness", roughness, "m")
    if not is_concrete((height, roughness)):
        return
    z, z0 = np.asarray(height, float), np.asarray(roughness, float)
    if np.any(z <= z0):
        zb, z0b = np.broadcast_arrays(z, z0)
        i = np.unravel_index(int(np.argmax(zb <= z0b)), zb.shape)
        raise ValueError(
            f"height {float(zb[i]):g} m must be above the roughness {float(z0b[i]):g} m "
            "(log wind profile ln(z / z0); allowed: 0 < roughness < height)"
        )


def friction_velocity(mean_speed, height=3.0, roughness=0.001):
    """Friction velocity `u* = K U / ln(z / z0)` [m/s], K = 0.4 (log law, docs/method.md §2).

    **Arguments**: `mean_speed` U [m/s] at `height` z [m]; `roughness` length z0 [m],
    `0 < z0 < z` (checked for concrete values: `ValueError`).
    """
    check_height_above_roughness(height, roughness)
    return VON_KARMAN_CONSTANT * jnp.asarray(mean_speed) / jnp.log(height / roughness)


def kaimal_psd(frequency, mean_speed, height=3.0, roughness=0.001):
    """One-sided Kaimal spectrum `S(n)` [m²/s²/Hz] of the longitudinal turbulence.

    `n S(n) / u*² = 200 f / (1 + 50 f)^(5/3)`, `f = n z / U`, `u* = 0.4 U / ln(z / z0)`
    (Kaimal et al. 1972, in the form of Baker et al., docs/method.md §2). Written as
    `S = 200 (z/U) u*² / (1 + 50 f)^(5/3)` so it is finite at `n = 0`.

    **Arguments**
    - `frequency` n [Hz], any shape (broadcasts with the others), `n ≥ 0`.
    - `mean_speed` U [m/s] > 0; `height` z [m] > 0; `roughness` z0 [m], `0 < z0 < z`.

    **Returns** `S(n)` [m²/s²/Hz]; `∫_0^∞ S dn = 6 u*²`.
    """
    n = jnp.asarray(frequency)
    u_star = friction_velocity(mean_speed, height, roughness)
    f = n * height / mean_speed
    return 200.0 * (height / mean_speed) * u_star**2 / (1.0 + 50.0 * f) ** (5.0 / 3.0)


def kaimal_v_psd(frequency, mean_speed, height=3.0, roughness=0.001):
    """One-sided Kaimal lateral spectrum `S_v(n)` [m²/s²/Hz]: `n S_v/u*² = 17 f/(1 + 9.5 f)^(5/3)`.

    **Arguments**: as `kaimal_psd` (n [Hz] ≥ 0, U [m/s], z [m], z0 [m]). Finite at 0 Hz;
    `∫ S_v dn = 2.684 u*²` (Kaimal et al. 1972).
    """
    u_star = friction_velocity(mean_speed, height, roughness)
    f = jnp.asarray(frequency) * height / mean_speed
    return 17.0 * (height / mean_speed) * u_star**2 / (1.0 + 9.5 * f) ** (5.0 / 3.0)


def kaimal_w_psd(frequency, mean_speed, height=3.0, roughness=0.001):
    """One-sided Kaimal vertical spectrum `S_w(n)` [m²/s²/Hz]: `n S_w/u*² = 2 f/(1 + 5.3 f^(5/3))`.

    **Arguments**: as `kaimal_psd`. `∫ S_w dn = 1.457 u*²` (Kaimal et al. 1972).
    """
    u_star = friction_velocity(mean_speed, height, roughness)
    f = jnp.asarray(frequency) * height / mean_speed
    return 2.0 * (height / mean_speed) * u_star**2 / (1.0 + 5.3 * f ** (5.0 / 3.0))


def von_karman_psd(frequency, mean_speed, std, length_scale):
    """One-sided von Kármán spectrum `S(n)` [m²/s²/Hz] of the longitudinal turbulence.

    `n S(n) / σ_u² = 4 f_L / (1 + 70.8 f_L²)^(5/6)`, `f_L = n L_u / U` (von Kármán 1948;
    ESDU 85020 / EN 1991-1-4 Annex B style). Integrates to `0.99985 σ_u²` (the
    customary constant 70.8 is rounded; `VON_KARMAN_NORM`).

    **Arguments**: `frequency` n [Hz]; `mean_speed` U [m/s]; `std` σ_u [m/s];
    `length_scale` L_u [m] (integral length scale of u').
    """
    n = jnp.asarray(frequency)
    f_l = n * length_scale / mean_speed
    return 4.0 * std**2 * (length_scale / mean_speed) / (1.0 + 70.8 * f_l**2) ** (5.0 / 6.0)


class AbstractSpectrum(eqx.Module):
    """A one-sided point spectrum `S(n; U)` [m²/s²/Hz] of one turbulence component.

    Subclasses implement `__call__(frequency, mean_speed)` (broadcasting, pure JAX) and
    `variance(mean_speed)` (the full-band integral `∫_0^∞ S dn` [m²/s²]).
    """

    @abc.abstractmethod
    def __call__(self, frequency: ArrayLike, mean_speed: ArrayLike) -> Float[Array, "..."]:
        raise NotImplementedError

    @abc.abstractmethod
    def variance(self, mean_speed: ArrayLike) -> Float[Array, ""]:
        raise NotImplementedError


class Kaimal(AbstractSpectrum):
    """Kaimal spectrum (the paper's, `kaimal_psd`) at `height` z [m] over `roughness` z0 [m].

    Defaults: z = 3 m, z0 = 0.001 m (open country), docs/method.md §2. `component`
    (static): `"u"` (default, the paper's), `"v"` (`kaimal_v_psd`) or `"w"`
    (`kaimal_w_psd`), Kaimal et al. (1972).
    """

    height: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=3.0)
    roughness: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=0.001)
    component: str = eqx.field(static=True, default="u")

    def __check_init__(self):
        check_height_above_roughness(self.height, self.roughness)
        check_component(self.component)

    def __call__(self, frequency, mean_speed):
        psd = {"u": kaimal_psd, "v": kaimal_v_psd, "w": kaimal_w_psd}[self.component]
        return psd(frequency, mean_speed, self.height, self.roughness)

    def variance(self, mean_speed):
        """`6 u*²` (u), `2.684 u*²` (v), `1.457 u*²` (w) [m²/s²]."""
        norm = {"u": 6.0, "v": KAIMAL_V_NORM, "w": KAIMAL_W_NORM}[self.component]
        return norm * friction_velocity(mean_speed, self.height, self.roughness) ** 2


class VonKarman(AbstractSpectrum):
    """von Kármán spectrum (`von_karman_psd`) with `σ_u = intensity · U`.

    **Fields**: `intensity` I_u = σ_u / U [-] (default 0.1225, the Kaimal `sqrt(6) u*/U`
    at z = 3 m, z0 = 0.001 m, so both defaults carry the same variance); `length_scale`
    L_u [m] (default 20 m; EN 1991-1-4 Annex B gives `L = 300 (z/200)^α`, which at
    z = 3 m is clamped to z_min; choose it for the site).
    """

    intensity: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=0.1225)
    length_scale: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=20.0)

    def __check_init__(self):
        check_positive("intensity", self.intensity, "")
        check_positive("length_scale", self.length_scale, "m")

    def __call__(self, frequency, mean_speed):
        return von_karman_psd(frequency, mean_speed, self.intensity * mean_speed, self.length_scale)

    def variance(self, mean_speed):
        """`∫ S dn = 0.99985 (I_u U)²` [m²/s²] (`VON_KARMAN_NORM`)."""
        return VON_KARMAN_NORM * (self.intensity * jnp.asarray(mean_speed)) ** 2
