"""C¹ cubic Hermite interpolation on a strictly increasing grid (pure JAX, differentiable).

Used by `ContactTable.at` and by the Kalker coefficient table. Values and slopes at the knots
are supplied by the caller (pre-processing in NumPy), so the interpolant is C¹ in `x` and
linear in the tabulated data (gradients flow to every leaf).
"""

from __future__ import annotations

import jax.numpy as jnp


def hermite(x, knots, values, slopes, uniform=False):
    """Cubic Hermite interpolant at `x`; linear (C¹) extrapolation beyond the ends.

    **Arguments**: `x` any shape; `knots` (n,) strictly increasing; `values`, `slopes` (n, ...)
    value and derivative d/dx at each knot; `uniform` (static): the knots are equally spaced,
    so the interval is found by arithmetic instead of by counting knots (faster still).
    **Returns** the interpolated values, shape `x.shape + values.shape[1:]`.
    """
    x = jnp.asarray(x, dtype=float)
    n = knots.shape[0]
    xc = jnp.clip(x, knots[0], knots[-1])
    if uniform:
        u = (xc - knots[0]) * ((n - 1) / (knots[-1] - knots[0]))
        i = jnp.clip(jnp.floor(u).astype(jnp.int32), 0, n - 2)
    else:
        # Interval index by counting the interior knots at or below `xc`: identical to
        # `searchsorted(knots, xc, side="right") − 1` clipped to [0, n − 2], but one fused
        # comparison instead of a binary-search while loop (small tables, XLA:CPU).
        inner = knots[1:-1].reshape((1,) * xc.ndim + (n - 2,))
        i = jnp.sum(inner <= xc[..., None], axis=-1, dtype=jnp.int32)
    x0 = knots[i]
    h = knots[i + 1] - x0
    t = (xc - x0) / h
    t2 = t * t
    t3 = t2 * t
    extra = (1,) * (values.ndim - 1)

    def ex(u):
        return u.reshape(u.shape + extra)

    h00 = ex(2.0 * t3 - 3.0 * t2 + 1.0)
    h10 = ex((t3 - 2.0 * t2 + t) * h)
    h01 = ex(-2.0 * t3 + 3.0 * t2)
    h11 = ex((t3 - t2) * h)
    v = h00 * values[i] + h10 * slopes[i] + h01 * values[i + 1] + h11 * slopes[i + 1]
    end_slope = jnp.where(ex(x < knots[0]), slopes[0], slopes[-1])
    return v + end_slope * ex(x - xc)
