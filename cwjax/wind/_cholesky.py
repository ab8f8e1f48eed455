"""Cholesky factors of the cross-spectral matrix: the general path of `spectral_factors`.

For any positions and any coherence (`cwjax.wind._uniform` covers evenly spaced points
with an exponential coherence without a Cholesky): `S(n) = sqrt(S_j S_k) Γ_jk(n)` is
factorised per frequency as `(Γ + εI)/(1 + ε)` (or first projected on the positive
semi-definite cone, `"clip"`), on the grid and, for the lowest bins, at every
double-indexed frequency `n_ml` (only column m is kept there). Module docstring of
`cwjax.wind._field` and docs/wind.md ("Cholesky guard") for the choices.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp


def _coherence_matrix(coherence, frequency, positions, mean_speed):
    sep = positions[:, None] - positions[None, :]
    return coherence(frequency[:, None, None], sep[None, :, :], mean_speed)


def _factor_grid(positions, frequency, mean_speed, spectrum, coherence, regularization, jitter):
    """Cholesky factors `(n_p, n_p, n_f)` and a per-frequency ok flag `(n_f,)`."""
    n_p = positions.shape[0]
    gamma = _coherence_matrix(coherence, frequency, positions, mean_speed)
    eye = jnp.eye(n_p)
    if regularization == "clip":
        w, v = jnp.linalg.eigh(gamma)
        floor = jitter * jnp.max(w, axis=-1, keepdims=True)
        w = jnp.maximum(w, floor)
        gamma = jnp.einsum("fij,fj,fkj->fik", v, w, v)
        d = jnp.sqrt(jnp.diagonal(gamma, axis1=-2, axis2=-1))
        gamma = gamma / (d[:, :, None] * d[:, None, :])
    gamma = (gamma + jitter * eye[None]) / (1.0 + jitter)
    chol = jnp.linalg.cholesky(gamma)
    ok = jnp.all(jnp.isfinite(chol), axis=(-2, -1))
    chol = jnp.where(ok[:, None, None], chol, 0.0)
    s = spectrum(frequency, mean_speed)
    h = jnp.sqrt(s)[:, None, None] * chol
    return jnp.transpose(h, (1, 2, 0)), ok


@eqx.filter_jit
def grid_cholesky_factors(positions, df, n_freq, mean_speed, spectrum, coherence, reg, jitter):
    """Factors `(n_p, n_p, N + 1)` on the grid `l Δn` and an ok flag per frequency."""
    frequency = jnp.arange(n_freq + 1, dtype=float) * df
    return _factor_grid(positions, frequency, mean_speed, spectrum, coherence, reg, jitter)


@eqx.filter_jit
def _low_columns(positions, df, n_low, ms, mean_speed, spectrum, coherence, reg, jitter):
    """Exact factor columns `H[:, m](n_ml)`, `l < n_low`, for the m in `ms` → (j, m, l)."""
    n_p = positions.shape[0]
    f = (jnp.arange(n_low, dtype=float)[None, :] + (ms[:, None] + 1.0) / n_p) * df
    h, ok = _factor_grid(
        positions, f.reshape(-1), mean_speed, spectrum, coherence, reg, jitter
    )  # (j, m', ms·l)
    h = h.reshape(n_p, n_p, ms.shape[0], n_low)
    cols = jnp.take_along_axis(h, ms[None, None, :, None], axis=1)[:, 0]  # (j, ms, l)
    return cols, jnp.all(ok)


def low_cholesky_factors(positions, df, n_low, mean_speed, spectrum, coherence, reg, jitter):
    """Exact columns `H[:, m](n_ml)`, `l < n_low`, all m → `(n_p, n_p, n_low)`, and ok."""
    # Chunks of m in a Python loop rather than lax.map: a batched Cholesky inside an XLA
    # while loop was seen to wedge the XLA CPU thread pool (jax 0.10, 2 cores).
    n_p = positions.shape[0]
    chunk = max(1, min(n_p, (2**22) // max(1, n_low * n_p * n_p)))
    cols, oks = [], []
    for m0 in range(0, n_p, chunk):
        ms = jnp.arange(m0, min(n_p, m0 + chunk))
        if ms.shape[0] < chunk:  # pad to a fixed chunk so one compile serves all
            ms = jnp.concatenate([ms, jnp.full(chunk - ms.shape[0], ms[-1])])
        c, ok = _low_columns(positions, df, n_low, ms, mean_speed, spectrum, coherence, reg, jitter)
        cols.append(c[:, : min(n_p, m0 + chunk) - m0])
        oks.append(ok)
    return jnp.concatenate(cols, axis=1), jnp.all(jnp.stack(oks))
