"""Spatial coherence of u' between two points on the track (docs/method.md §2).

A coherence here is the real root-coherence `γ_jk(n)` that builds the one-sided
cross-spectral matrix `S_jk(n) = sqrt(S_j S_k) γ_jk(n)`; it must make that matrix positive
(semi-)definite for every frequency (see `cwjax.wind.spectral_factors` for the guard).
"""

from __future__ import annotations

import abc
from collections.abc import Callable

import equinox as eqx
import jax.numpy as jnp

from .._checks import check_positive
from .._types import Array, ArrayLike, Float


def davenport_coherence(frequency, separation, mean_speed, decay=10.0):
    """Davenport coherence `γ = exp(-C n |Δ| / U)` [-].

    (Davenport 1961; docs/method.md §2 with `C = Cz = 10`.) In angular form
    `exp(-C ω |Δ| / (2π U))`.

    **Arguments** (broadcasting): `frequency` n [Hz] ≥ 0; `separation` Δ [m] (sign ignored);
    `mean_speed` U [m/s] > 0; `decay` C [-] > 0.
    """
    n = jnp.asarray(frequency)
    return jnp.exp(-decay * n * jnp.abs(jnp.asarray(separation)) / mean_speed)


def iec_coherence(frequency, separation, mean_speed, decay=12.0, coherence_scale=17.01):
    """IEC 61400-1 (ed. 3, Annex B, eq. B.13) exponential coherence [-].

    `γ = exp(-a sqrt((n Δ / U)² + (0.12 Δ / L_c)²))`, `a = 12`, `L_c = 8.1 Λ_1` with
    `Λ_1 = 0.7 z` for z ≤ 60 m (so `L_c = 17.01 m` at z = 3 m). Unlike Davenport it stays
    below 1 at n = 0, which keeps the cross-spectral matrix well conditioned.

    **Arguments**: `frequency` n [Hz]; `separation` Δ [m]; `mean_speed` U [m/s];
    `decay` a [-]; `coherence_scale` L_c [m].
    """
    n = jnp.asarray(frequency)
    d = jnp.abs(jnp.asarray(separation))
    arg = (n * d / mean_speed) ** 2 + (0.12 * d / coherence_scale) ** 2
    # sqrt at d = 0 is 0 with an infinite derivative; arg + tiny keeps gradients finite.
    return jnp.exp(-decay * (jnp.sqrt(arg + 1e-300) - 1e-150))


class AbstractCoherence(eqx.Module):
    """Root-coherence `γ(n, Δ; U)` [-] between two points `Δ` [m] apart.

    Subclasses implement `__call__(frequency, separation, mean_speed)` (broadcasting,
    pure JAX, `γ(n, 0) = 1`). A coherence that is exponential in the separation,
    `γ = exp(−κ(n, U) |Δ|)`, also returns `κ` [1/m] from `decay_rate`; on evenly spaced
    points its matrix then has explicit Cholesky factors (`cwjax.wind._uniform`), which
    `spectral_factors` uses.
    """

    @abc.abstractmethod
    def __call__(
        self, frequency: ArrayLike, separation: ArrayLike, mean_speed: ArrayLike
    ) -> Float[Array, "..."]:
        raise NotImplementedError

    def decay_rate(self, frequency: ArrayLike, mean_speed: ArrayLike) -> Float[Array, "..."] | None:
        """`κ(n, U)` [1/m] ≥ 0 if `γ = exp(−κ |Δ|)` for every separation, else `None`."""
        return None


class Davenport(AbstractCoherence):
    """Davenport coherence (`davenport_coherence`) with decay `Cz` (default 10, paper)."""

    decay: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=10.0)

    def __check_init__(self):
        check_positive("decay", self.decay, "")

    def __call__(self, frequency, separation, mean_speed):
        return davenport_coherence(frequency, separation, mean_speed, self.decay)

    def decay_rate(self, frequency, mean_speed):
        """`κ = C n / U` [1/m]."""
        return self.decay * jnp.asarray(frequency) / mean_speed


class IECCoherence(AbstractCoherence):
    """IEC 61400-1 exponential coherence (`iec_coherence`); `coherence_scale` L_c [m]."""

    decay: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=12.0)
    coherence_scale: Float[Array, ""] = eqx.field(converter=jnp.asarray, default=17.01)

    def __check_init__(self):
        check_positive("decay", self.decay, "")
        check_positive("coherence_scale", self.coherence_scale, "m")

    def __call__(self, frequency, separation, mean_speed):
        return iec_coherence(frequency, separation, mean_speed, self.decay, self.coherence_scale)

    def decay_rate(self, frequency, mean_speed):
        """`κ = a sqrt((n / U)² + (0.12 / L_c)²)` [1/m] (B.13 is linear in `|Δ|`)."""
        n = jnp.asarray(frequency)
        return self.decay * jnp.sqrt((n / mean_speed) ** 2 + (0.12 / self.coherence_scale) ** 2)


class CallableCoherence(AbstractCoherence):
    """A user-defined coherence: `function(frequency [Hz], separation [m], mean_speed [m/s])`.

    The function must be pure JAX, broadcast its arguments and return 1 at zero separation.
    Array parameters it closes over are constants (not swept leaves); to sweep them, write
    a small `AbstractCoherence` subclass with array fields instead.
    """

    function: Callable = eqx.field(static=True)

    def __call__(self, frequency, separation, mean_speed):
        return jnp.asarray(self.function(frequency, separation, mean_speed))
