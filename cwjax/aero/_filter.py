"""Convolution with the Eq. 8 weighting function: exact state-space recursion and FFT.

`y(t) = ∫₀^∞ h(τ) x(t − τ) dτ` with `h(τ) = c² τ e^(−cτ)` is the output of two cascaded
first-order lags `1/(1 + s/c)²` (docs/method.md §3). For an input that is linear between the
samples (first-order hold) the zero-initial-slope recursion below is exact (standard
exact discretisation of an LTI system, e.g. Franklin, Powell & Workman, *Digital Control of
Dynamic Systems*, §6.3), so the filter has no time-step error beyond the input's own
interpolation. Before `t = 0` the input is held at `x(0)` (the filter starts at steady
state, so there is no start-up transient).

State `z = (z₁, z₂)`: `ż₁ = c (x − z₁)`, `ż₂ = c (z₁ − z₂)`, `y = z₂`. With `h = c Δt`,
`e = e^(−h)`: `Φ = e [[1, 0], [h, 1]]`, `Γ₀ = (1 − e, 1 − e(1 + h))`, and the FOH term
`Γ₁ = ((1 − e) − (1 − e(1+h))/h, (1 − e(1+h)) − (2 − e(h² + 2h + 2))/h)`;
`z_{k+1} = Φ z_k + Γ₀ x_k + Γ₁ (x_{k+1} − x_k)`.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp


def _coefficients(c, dt):
    h = c * dt
    e = jnp.exp(-h)
    one_minus_e = -jnp.expm1(-h)
    g01 = one_minus_e
    g02 = one_minus_e - h * e
    g11 = one_minus_e - g02 / h
    g12 = g02 - (2.0 - e * (h * h + 2.0 * h + 2.0)) / h
    return e, h, g01, g02, g11, g12


@jax.jit
def lag2_filter(x, c, dt):
    """Exact FOH response of `1/(1 + s/c)²` to samples `x` (n_t, ...) at spacing `dt` [s].

    **Arguments**: `x` (n_t, ...) input samples; `c` [1/s] decay rate, broadcastable to
    `x.shape[1:]`; `dt` [s]. **Returns** `y` (n_t, ...), with `y[0] = x[0]` (steady start).
    A sequential `lax.scan` (an `associative_scan` variant ran no faster on the 2-core CPU and
    compiled several times slower under `grad`).
    """
    x = jnp.asarray(x)
    c = jnp.broadcast_to(jnp.asarray(c), x.shape[1:])
    e, h, g01, g02, g11, g12 = _coefficients(c, dt)

    def step(z, xs):
        x0, x1 = xs
        z1, z2 = z
        dx = x1 - x0
        n1 = e * z1 + g01 * x0 + g11 * dx
        n2 = e * (h * z1 + z2) + g02 * x0 + g12 * dx
        return (n1, n2), n2

    _, ys = jax.lax.scan(step, (x[0], x[0]), (x[:-1], x[1:]))
    return jnp.concatenate([x[:1], ys], axis=0)


@jax.jit
def fft_filter(x, c, dt):
    """`y = x(0) + Σ_j w_j (x_{k−j} − x(0))`, `w_j = h(j Δt) Δt` (trapezoid, `h(0) = 0`),
    by zero-padded FFT; second-order accurate in `c Δt`. Same arguments as `lag2_filter`
    (`c` a scalar or broadcastable to `x.shape[1:]`).
    """
    x = jnp.asarray(x)
    n = x.shape[0]
    c = jnp.broadcast_to(jnp.asarray(c), x.shape[1:])[None, ...]
    tau = (jnp.arange(n) * dt).reshape((n,) + (1,) * (x.ndim - 1))
    w = c * c * tau * jnp.exp(-c * tau) * dt
    x0 = x[:1]
    m = 2 * n
    conv = jnp.fft.irfft(jnp.fft.rfft(x - x0, m, axis=0) * jnp.fft.rfft(w, m, axis=0), m, axis=0)
    return x0 + conv[:n]
