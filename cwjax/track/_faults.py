"""Twist faults: short cross-level ramps of slope 1:N (Baker et al. §4; GM/RT2141 limits).

A twist fault of ratio N over a base length L raises the cross-level (left rail height minus
right rail height) linearly by `L/N`, holds it for a short `dwell`, then lets it return to
zero over a longer `recovery` length, so the fault leaves no permanent cross-level behind.
Positive twist (`slope > 0`): the cross-level *increases* along `s` over the fault base
(left rail rises relative to the right); negative twist the mirror. The paper places
`+1:N` near 600 m and `-1:N` near 1000 m with L = 3 m, N = 126 (14-day intervention
limit) or 91 (36-hour limit).

Every corner of the cross-level trapezoid is rounded with the C² blend of `smooth_ramp`
(default 0.5 m). Because the blend is symmetric and no longer than L or the dwell, the
cross-level on the plateau is still exactly `L/N` above the level before the fault, and the
slope in the middle of the ramp is exactly `1/N`.
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_finite, check_positive, check_range, is_concrete
from ._ramps import smooth_ramp

__all__ = ["TwistFaults", "twist_faults", "paper_twist_faults"]


def _ramp(x, blend):
    return smooth_ramp(x, blend)


class TwistFaults(eqx.Module):
    """A set of k twist faults (array leaves, vmappable and differentiable).

    **Fields**: `position` (k,) [m] start of each ramp; `slope` (k,) [m/m] signed twist
    `±1/N`; `length` (k,) [m] ramp (base) length; `dwell` (k,) [m] plateau length;
    `recovery` (k,) [m] length of the return to zero cross-level; `blend` [m] corner
    rounding (≤ min(length, dwell, recovery)).
    """

    position: jnp.ndarray = eqx.field(converter=jnp.asarray)
    slope: jnp.ndarray = eqx.field(converter=jnp.asarray)
    length: jnp.ndarray = eqx.field(converter=jnp.asarray)
    dwell: jnp.ndarray = eqx.field(converter=jnp.asarray)
    recovery: jnp.ndarray = eqx.field(converter=jnp.asarray)
    blend: jnp.ndarray = eqx.field(converter=jnp.asarray, default=0.5)

    def __check_init__(self):
        if not is_concrete(self):
            return
        k = np.shape(self.position)
        for name in ("slope", "length", "dwell", "recovery"):
            if np.shape(getattr(self, name)) != k:
                raise ValueError(
                    f"TwistFaults.{name} must have the shape of position {k}; "
                    f"got {np.shape(getattr(self, name))}"
                )
        if k[0] == 0:
            return
        check_positive("TwistFaults.blend", self.blend, "m")
        check_range("TwistFaults.slope", self.slope, "m/m", low=-0.1, high=0.1)
        b = float(self.blend)
        check_range("TwistFaults.length", self.length, "m", low=b)
        check_range("TwistFaults.dwell", self.dwell, "m", low=b)
        check_range("TwistFaults.recovery", self.recovery, "m", low=b)

    @classmethod
    def empty(cls) -> TwistFaults:
        z = jnp.zeros((0,))
        return cls(position=z, slope=z, length=z, dwell=z, recovery=z)

    def cross_level(self, s):
        """Cross-level [m] (left minus right rail height) from all faults at `s` [m] (any shape)."""
        s = jnp.asarray(s)
        lead = (1,) * s.ndim + self.position.shape  # explicit broadcasting
        pos, slope, length, dwell, recovery = (
            a.reshape(lead)
            for a in (self.position, self.slope, self.length, self.dwell, self.recovery)
        )
        x = s[..., None] - pos
        rise = slope * (_ramp(x, self.blend) - _ramp(x - length, self.blend))
        x_back = x - length - dwell
        back = (slope * length / recovery) * (
            _ramp(x_back, self.blend) - _ramp(x_back - recovery, self.blend)
        )
        return jnp.sum(rise - back, axis=-1)

    def concatenate(self, other: TwistFaults) -> TwistFaults:
        """The union of two fault sets (blend of `self`)."""
        return TwistFaults(
            position=jnp.concatenate([self.position, other.position]),
            slope=jnp.concatenate([self.slope, other.slope]),
            length=jnp.concatenate([self.length, other.length]),
            dwell=jnp.concatenate([self.dwell, other.dwell]),
            recovery=jnp.concatenate([self.recovery, other.recovery]),
            blend=self.blend,
        )


def twist_faults(
    position, *, ratio=None, slope=None, length=3.0, dwell=1.0, recovery=30.0, blend=0.5
):
    """Twist faults from ramp start `position` [m] and either a signed `ratio` N or `slope`.

    **Arguments**
    - `position` scalar or (k,) [m]: start of each ramp along `s`.
    - `ratio` scalar or (k,) [-]: signed twist ratio, `+126` means +1:126; |N| ≥ 10.
    - `slope` scalar or (k,) [m/m]: alternatively the signed slope `±1/N` (may be 0, which
      makes a twist amplitude sweep through zero possible).
    - `length` [m]: ramp length (default 3 m, paper); `dwell` [m]: plateau (default 1 m);
      `recovery` [m]: return length (default 30 m). Dwell and recovery are assumptions: the
      paper does not say how the cross-level returns. `blend` [m]: corner rounding, ≤ all
      three lengths (default 0.5 m).

    **Returns** `TwistFaults` with k faults. Cross-level change over the ramp: `length/N`.
    """
    if (ratio is None) == (slope is None):
        raise ValueError("twist_faults: give exactly one of ratio (1:N, signed) or slope [m/m]")
    check_finite("position", position, "m")
    if ratio is not None:
        if is_concrete(ratio):
            r = np.abs(np.asarray(ratio, float))
            if np.any(r < 10.0) or not np.all(np.isfinite(r)):
                raise ValueError(
                    f"ratio = {np.asarray(ratio)!r} (twist 1:N, signed) is outside the "
                    "allowed range |N| ≥ 10"
                )
        slope = 1.0 / jnp.asarray(ratio, dtype=float)
    position = jnp.atleast_1d(jnp.asarray(position, dtype=float))
    slope = jnp.atleast_1d(jnp.asarray(slope, dtype=float))
    k = max(position.shape[0], slope.shape[0])
    return TwistFaults(
        position=jnp.broadcast_to(position, (k,)),
        slope=jnp.broadcast_to(slope, (k,)),
        length=jnp.broadcast_to(jnp.asarray(length, dtype=float), (k,)),
        dwell=jnp.broadcast_to(jnp.asarray(dwell, dtype=float), (k,)),
        recovery=jnp.broadcast_to(jnp.asarray(recovery, dtype=float), (k,)),
        blend=blend,
    )


def paper_twist_faults(
    ratio=126.0,
    *,
    positive_at=600.0,
    negative_at=1000.0,
    length=3.0,
    dwell=1.0,
    recovery=30.0,
    blend=0.5,
):
    """The paper's pair: `+1:N` starting at 600 m and `-1:N` at 1000 m, each over 3 m.

    `ratio` N > 0 (126 or 91 in the paper) may be a traced array (vmap over twist level).
    """
    slope = 1.0 / jnp.asarray(ratio, dtype=float)
    if is_concrete(ratio):
        check_range("paper_twist_faults: twist_ratio (1:N)", ratio, "", low=10.0)
    return twist_faults(
        jnp.stack([jnp.asarray(positive_at, float), jnp.asarray(negative_at, float)]),
        slope=jnp.stack([slope, -slope]),
        length=length,
        dwell=dwell,
        recovery=recovery,
        blend=blend,
    )
