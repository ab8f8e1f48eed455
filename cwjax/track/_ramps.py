"""C² rounded ramps: the blend of every corner of the track layout and the twist faults.

`smooth_ramp` is `max(x, 0)` with its corner replaced by the integral of the cubic
smoothstep over a blend zone; `smooth_ramp_integral` is its integral (for grades). Both
are used by `cwjax.track._layout` (knots of curvature, cant, gradient) and
`cwjax.track._faults` (corners of the twist trapezoid); docs/track.md.
"""

from __future__ import annotations

import jax.numpy as jnp

__all__ = ["smooth_ramp", "smooth_ramp_integral"]


def smooth_ramp(x, blend):
    """C² rounded ramp `max(x, 0)` with a blend zone of total length `blend` centred on 0.

    `R(x) = 0` for `x ≤ -h`, `R(x) = x` for `x ≥ h` (h = blend/2), and in between
    `R = 2h (t³ - t⁴/2)` with `t = (x + h)/(2h)`: the integral of the cubic smoothstep, so
    `R' = 3t² - 2t³` (C¹) and `R'' = 3t(1-t)/h` (continuous, zero at both ends).

    **Arguments**: `x` [m] any shape; `blend` [m] > 0 scalar.
    **Returns**: `R(x)` [m], same shape as `x`.
    """
    x = jnp.asarray(x)
    h = 0.5 * blend
    t = jnp.clip((x + h) / (2.0 * h), 0.0, 1.0)
    inner = 2.0 * h * (t**3 - 0.5 * t**4)
    return jnp.where(x >= h, x, inner)


def smooth_ramp_integral(x, blend):
    """`∫_{-∞}^{x} R(u) du` for `smooth_ramp` R (the C³ rounded `max(x, 0)²/2`).

    Inside the blend `4h² (t⁴/4 - t⁵/10)`; beyond it `0.6 h² + (x² - h²)/2`. [m²]
    """
    x = jnp.asarray(x)
    h = 0.5 * blend
    t = jnp.clip((x + h) / (2.0 * h), 0.0, 1.0)
    inner = 4.0 * h * h * (0.25 * t**4 - 0.1 * t**5)
    outer = 0.6 * h * h + 0.5 * (x * x - h * h)
    return jnp.where(x >= h, outer, inner)
