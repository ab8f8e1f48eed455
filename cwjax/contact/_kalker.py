"""Kalker's creep coefficients of the linear theory of rolling contact, interpolated.

Kalker, *Three-dimensional elastic bodies in rolling contact*, Kluwer 1990, Table E.3 (first
published in Kalker 1967): `C11, C22, C23, C33` vs the semi-axis ratio `a/b` (a along the
rolling direction) for Poisson's ratio `ν = 0, 0.25, 0.5`. With `c = √(ab)` and the shear
modulus `G`, the linear creep forces on the wheel are

    F_x = −G c² C11 ξ,   F_y = −G c² C22 η − G c³ C23 φ,   M_z = G c³ C23 η − G c⁴ C33 φ.

Interpolation: C¹ cubic Hermite in `log(a/b)` through the 19 tabulated ratios (0.1 … 1 … 10,
clamped beyond), and in ν the quadratic through the three columns of `1/C` (the rule used by
Kalker's own CONTACT code, `linrol`). The `C23` value at `a/b = 0.8, ν = 0.25` is 1.25 as in
Kalker's table (a copy in circulation reads 1.15, breaking the smooth column).
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

__all__ = ["KALKER_RATIOS", "KALKER_TABLE", "kalker_coefficients"]

# Rows: a/b = 0.1 … 1.0, then b/a = 0.9 … 0.1. Columns: C11(ν=0, .25, .5), C22(…), C23(…),
# C33(…).
_ROWS = np.array(
    [
        [2.51, 3.31, 4.85, 2.51, 2.52, 2.53, 0.334, 0.473, 0.731, 6.42, 8.28, 11.7],
        [2.59, 3.37, 4.81, 2.59, 2.63, 2.66, 0.483, 0.603, 0.809, 3.46, 4.27, 5.66],
        [2.68, 3.44, 4.80, 2.68, 2.75, 2.81, 0.607, 0.715, 0.889, 2.49, 2.96, 3.72],
        [2.78, 3.53, 4.82, 2.78, 2.88, 2.98, 0.720, 0.823, 0.977, 2.02, 2.32, 2.77],
        [2.88, 3.62, 4.83, 2.88, 3.01, 3.14, 0.827, 0.929, 1.07, 1.74, 1.93, 2.22],
        [2.98, 3.72, 4.91, 2.98, 3.14, 3.31, 0.930, 1.03, 1.18, 1.56, 1.68, 1.86],
        [3.09, 3.81, 4.97, 3.09, 3.28, 3.48, 1.03, 1.14, 1.29, 1.43, 1.50, 1.60],
        [3.19, 3.91, 5.05, 3.19, 3.41, 3.65, 1.13, 1.25, 1.40, 1.34, 1.37, 1.42],
        [3.29, 4.01, 5.12, 3.29, 3.54, 3.82, 1.23, 1.36, 1.51, 1.27, 1.27, 1.27],
        [3.40, 4.12, 5.20, 3.40, 3.67, 3.98, 1.33, 1.47, 1.63, 1.21, 1.19, 1.16],
        [3.51, 4.22, 5.30, 3.51, 3.81, 4.16, 1.44, 1.59, 1.77, 1.16, 1.11, 1.06],
        [3.65, 4.36, 5.42, 3.65, 3.99, 4.39, 1.58, 1.75, 1.94, 1.10, 1.04, 0.954],
        [3.82, 4.54, 5.58, 3.82, 4.21, 4.67, 1.76, 1.95, 2.18, 1.05, 0.965, 0.852],
        [4.06, 4.78, 5.80, 4.06, 4.50, 5.04, 2.01, 2.23, 2.50, 1.01, 0.892, 0.751],
        [4.37, 5.10, 6.11, 4.37, 4.90, 5.56, 2.35, 2.62, 2.96, 0.958, 0.819, 0.650],
        [4.84, 5.57, 6.57, 4.84, 5.48, 6.31, 2.88, 3.24, 3.70, 0.912, 0.747, 0.549],
        [5.57, 6.34, 7.34, 5.57, 6.40, 7.51, 3.79, 4.32, 5.01, 0.868, 0.674, 0.446],
        [6.96, 7.78, 8.82, 6.96, 8.14, 9.79, 5.72, 6.63, 7.89, 0.828, 0.601, 0.341],
        [10.7, 11.7, 12.9, 10.7, 12.8, 16.0, 12.2, 14.6, 18.0, 0.795, 0.526, 0.228],
    ]
)
KALKER_RATIOS = np.concatenate([np.arange(1, 11) / 10.0, 1.0 / (np.arange(9, 0, -1) / 10.0)])
KALKER_TABLE = _ROWS.reshape(19, 4, 3)  # [ratio, coefficient (11, 22, 23, 33), ν (0, .25, .5)]

_X = np.log(KALKER_RATIOS)
_INV = 1.0 / _ROWS  # interpolate 1/C (smoother in ν, as in CONTACT)


def _slopes(x, v):
    s = np.empty_like(v)
    s[1:-1] = (v[2:] - v[:-2]) / (x[2:, None] - x[:-2, None])
    s[0] = (v[1] - v[0]) / (x[1] - x[0])
    s[-1] = (v[-1] - v[-2]) / (x[-1] - x[-2])
    return s


_INV_SLOPES = _slopes(_X, _INV)

# Per-interval Hermite data (18, 50): `[x_i, h_i, v_i (12), s_i (12), v_{i+1} (12),
# s_{i+1} (12)]`, so one query needs a single row gather (the same arithmetic as
# `_interp.hermite`, whose four gathers and interval search it replaces).
_SEGMENTS = np.concatenate(
    [_X[:-1, None], np.diff(_X)[:, None], _INV[:-1], _INV_SLOPES[:-1], _INV[1:], _INV_SLOPES[1:]],
    axis=1,
)


def kalker_coefficients(a_over_b, poisson_ratio=0.3):
    """Kalker coefficients `(C11, C22, C23, C33)` [-] at semi-axis ratio `a/b` and Poisson `ν`.

    **Arguments**: `a_over_b` > 0, any shape (clamped to the table range 0.1 … 10);
    `poisson_ratio` in [0, 0.5], scalar or the shape of `a_over_b`. Pure JAX,
    differentiable in both. **Returns** a tuple of four arrays of the shape of `a_over_b`.
    """
    x = jnp.clip(jnp.log(jnp.asarray(a_over_b, dtype=float)), _X[0], _X[-1])
    # C¹ cubic Hermite in log(a/b) (as `_interp.hermite`; no extrapolation after the clip).
    # Interval by counting interior knots ≤ x (= searchsorted, without a while loop).
    inner = jnp.asarray(_X[1:-1]).reshape((1,) * x.ndim + (-1,))
    i = jnp.sum(inner <= x[..., None], axis=-1, dtype=jnp.int32)
    seg = jnp.asarray(_SEGMENTS)[i]  # (..., 50)
    h = seg[..., 1:2]
    t = (x[..., None] - seg[..., 0:1]) / h
    t2 = t * t
    t3 = t2 * t
    h00 = 2.0 * t3 - 3.0 * t2 + 1.0
    h10 = (t3 - 2.0 * t2 + t) * h
    h01 = -2.0 * t3 + 3.0 * t2
    h11 = (t3 - t2) * h
    inv = (
        h00 * seg[..., 2:14] + h10 * seg[..., 14:26] + h01 * seg[..., 26:38] + h11 * seg[..., 38:50]
    )
    inv = inv.reshape(x.shape + (4, 3))
    nu = jnp.broadcast_to(jnp.asarray(poisson_ratio, dtype=float), x.shape)
    nu = nu.reshape(x.shape + (1,))
    w0 = (nu - 0.25) * (nu - 0.5) * 8.0
    w1 = -nu * (nu - 0.5) * 16.0
    w2 = nu * (nu - 0.25) * 8.0
    c = 1.0 / (w0 * inv[..., 0] + w1 * inv[..., 1] + w2 * inv[..., 2])
    return c[..., 0], c[..., 1], c[..., 2], c[..., 3]
