"""Design layout of a track along its distance `s`: curvature, cant, gradient; `Track.evaluate`.

The layout is piecewise linear in `s` between knots (tangents, linear transitions, circular
curves; constant-gradient grades and parabolic vertical curves through the gradient), which
is what railway design uses (clothoid transitions with linear cant ramps). A piecewise-linear
function has slope kinks at its knots, and a kink in curvature or cant would make the
vehicle's kinematic terms jump and stall an adaptive ODE solver. Every kink is therefore
rounded by a short symmetric **C² blend** of length `blend` centred on the knot
(see `smooth_ramp`): outside the blend zones the smoothed layout equals the design layout
exactly; inside, the slope passes from one value to the next along a cubic smoothstep.

Sign conventions (docs/conventions.md): curvature `κ > 0` for a left-hand curve; `cant` is
the applied cant [m of cross-level] stored with the sign of the curve it serves, so a
left-hand curve has `cant > 0` (right rail raised) and the track-plane roll angle
`cant_angle = -arcsin(cant / contact_spacing)` is negative. The cant angle uses the
distance between the rail contact points, `contact_spacing ≈ 1.5 m` for standard gauge
(nominal gauge 1.435 m plus a rail-head width), as the paper does (Baker et al., §4).
"""

from __future__ import annotations

import equinox as eqx
import jax.numpy as jnp
import numpy as np

from .._checks import check_positive, check_range, is_concrete
from ._faults import TwistFaults
from ._irregularities import IrregularityChannels
from ._ramps import smooth_ramp, smooth_ramp_integral

__all__ = [
    "Track",
    "TrackPoint",
    "smooth_ramp",
    "smooth_ramp_integral",
    "straight",
    "curve",
    "with_twist_faults",
    "with_irregularities",
]

NOMINAL_GAUGE = 1.435  # m, standard gauge
CONTACT_SPACING = 1.5  # m, distance between the wheel-rail contact points (paper §4)


def _piecewise_linear(s, knots, values, blend):
    """Smoothed piecewise-linear interpolant, constant beyond the end knots.

    `f(s) = f_0 + Σ_i (g_i - g_{i-1}) R(s - s_i)` with `g_i` the slope after knot `i`
    (`g_{-1} = g_{m-1} = 0`). Returns `(f, F)` where `F(s) = ∫_{s_0}^{s} f` (for grades).
    """
    slopes = jnp.diff(values) / jnp.diff(knots)
    zero = jnp.zeros((1,), values.dtype)
    jumps = jnp.concatenate([slopes, zero]) - jnp.concatenate([zero, slopes])
    s = jnp.asarray(s)
    lead = (1,) * s.ndim + knots.shape  # explicit broadcasting (no rank promotion)
    x = s[..., None] - knots.reshape(lead)
    jumps_b = jumps.reshape(lead)
    f = values[0] + jnp.sum(jumps_b * smooth_ramp(x, blend), axis=-1)
    x0 = (knots[0] - knots).reshape(lead)
    big_f = values[0] * (s - knots[0]) + jnp.sum(
        jumps_b * (smooth_ramp_integral(x, blend) - smooth_ramp_integral(x0, blend)), axis=-1
    )
    return f, big_f


class TrackPoint(eqx.Module):
    """Track geometry at one distance `s` (see docs/conventions.md, Track → vehicle).

    All fields are arrays with the shape of `s`, SI units.
    """

    curvature: jnp.ndarray  # [1/m], > 0 left-hand curve
    cant_angle: jnp.ndarray  # [rad], roll of the track plane about x (< 0 in a left curve)
    gauge: jnp.ndarray  # [m], nominal gauge + gauge irregularity
    lateral: jnp.ndarray  # [m], alignment irregularity (+y, left)
    vertical: jnp.ndarray  # [m], level irregularity (+z, up)
    cross_level: jnp.ndarray  # [m], left minus right rail height beyond design cant
    gauge_irregularity: jnp.ndarray  # [m], gauge widening
    elevation: jnp.ndarray  # [m], design height of the centre line (vertical curves)
    length: jnp.ndarray  # [m], length of the track (scalar)
    cant: jnp.ndarray  # [m], applied design cant, signed like the curvature
    grade: jnp.ndarray  # [m/m], design gradient dz/ds of the centre line


class Track(eqx.Module):
    """A track: design layout (knots in `s`) plus irregularity channels.

    Every float field is an array leaf, so a radius, cant or twist amplitude can be swept
    with `vmap` and differentiated.

    **Fields**
    - `knots` (m,) [m]: strictly increasing distances where the layout slope changes.
    - `curvature` (m,) [1/m], `cant` (m,) [m], `gradient` (m,) [m/m]: design values at the
      knots, linear in between, constant beyond the ends.
    - `length` [m]: length of the track (`s ∈ [0, length]`).
    - `blend` [m]: length of the C² blend at every layout knot (default 5 m).
    - `gauge` [m]: nominal gauge (1.435 m); `contact_spacing` [m]: 1.5 m, for the cant angle.
    - `twists`: `TwistFaults` (deterministic cross-level ramps; may be empty).
    - `irregularities`: `IrregularityChannels` or `None` (sampled random/measured channels).
    """

    knots: jnp.ndarray = eqx.field(converter=jnp.asarray)
    curvature: jnp.ndarray = eqx.field(converter=jnp.asarray)
    cant: jnp.ndarray = eqx.field(converter=jnp.asarray)
    gradient: jnp.ndarray = eqx.field(converter=jnp.asarray)
    length: jnp.ndarray = eqx.field(converter=jnp.asarray)
    blend: jnp.ndarray = eqx.field(converter=jnp.asarray, default=5.0)
    gauge: jnp.ndarray = eqx.field(converter=jnp.asarray, default=NOMINAL_GAUGE)
    contact_spacing: jnp.ndarray = eqx.field(converter=jnp.asarray, default=CONTACT_SPACING)
    twists: TwistFaults = eqx.field(default_factory=TwistFaults.empty)
    irregularities: IrregularityChannels | None = None

    def __check_init__(self):
        if not is_concrete((self.knots, self.curvature, self.cant, self.length, self.blend)):
            return
        knots = np.asarray(self.knots, float)
        m = knots.shape
        if len(m) != 1 or m[0] < 2:
            raise ValueError(f"Track.knots must be 1-D with at least 2 knots; got shape {m}")
        for name in ("curvature", "cant", "gradient"):
            if np.shape(getattr(self, name)) != m:
                raise ValueError(
                    f"Track.{name} must have the shape of knots {m}; "
                    f"got {np.shape(getattr(self, name))}"
                )
        check_positive("Track.length", self.length, "m")
        check_positive("Track.blend", self.blend, "m")
        check_range("Track.gauge", self.gauge, "m", low=0.5, high=2.0)
        check_range("Track.contact_spacing", self.contact_spacing, "m", low=0.5, high=2.5)
        check_range(
            "Track.cant",
            self.cant,
            "m",
            low=-0.5 * float(self.contact_spacing),
            high=0.5 * float(self.contact_spacing),
        )
        gaps = np.diff(knots)
        if np.any(gaps < float(self.blend)):
            i = int(np.argmin(gaps))
            raise ValueError(
                f"Track.knots: segment {i} is {gaps[i]:g} m long, shorter than "
                f"blend = {float(self.blend):g} m; allowed: every segment ≥ blend "
                "(so the C² blends at neighbouring knots do not overlap)"
            )

    def evaluate(self, s) -> TrackPoint:
        """Geometry at distance `s` [m] (any shape; the contract uses a scalar).

        C² in `s` for the layout and twist faults, and for sampled channels inside their
        record (C¹ at its ends); differentiable in every leaf.

        **Outside `[0, length]`** nothing is raised (the wheelsets of a car at either end
        of the track lie beyond it, and traced `s` cannot be checked): the design curvature,
        cant and gradient hold their end-knot values, the elevation continues along the end
        gradient, twist faults keep their ramps and sampled irregularity channels hold their
        end values. Check a distance yourself with `0 <= s <= track.length` when it matters.
        """
        s = jnp.asarray(s, dtype=self.knots.dtype)
        kappa, _ = _piecewise_linear(s, self.knots, self.curvature, self.blend)
        cant, _ = _piecewise_linear(s, self.knots, self.cant, self.blend)
        grade, elevation = _piecewise_linear(s, self.knots, self.gradient, self.blend)
        cross = self.twists.cross_level(s)
        zeros = jnp.zeros_like(s)
        lateral = vertical = gauge_irr = zeros
        if self.irregularities is not None:
            lateral, vertical, cl, gauge_irr = self.irregularities.evaluate(s)
            cross = cross + cl
        return TrackPoint(
            curvature=kappa,
            cant_angle=-jnp.arcsin(cant / self.contact_spacing),
            gauge=self.gauge + gauge_irr,
            lateral=lateral,
            vertical=vertical,
            cross_level=cross,
            gauge_irregularity=gauge_irr,
            elevation=elevation,
            length=self.length,
            cant=cant,
            grade=grade,
        )


def _direction_sign(direction: str) -> float:
    if direction not in ("left", "right"):
        raise ValueError(f"direction = {direction!r}; allowed: 'left' or 'right'")
    return 1.0 if direction == "left" else -1.0


def straight(length, *, blend=5.0) -> Track:
    """A straight, level track of `length` [m] (> 0) with no irregularities."""
    check_positive("length", length, "m")
    length = jnp.asarray(length, dtype=float)
    zero = jnp.zeros((2,))
    return Track(
        knots=jnp.stack([jnp.zeros(()), length]),
        curvature=zero,
        cant=zero,
        gradient=zero,
        length=length,
        blend=blend,
    )


def curve(
    radius,
    cant,
    *,
    length,
    transition,
    lead_in,
    direction: str = "left",
    blend=5.0,
) -> Track:
    """A tangent lead-in, a linear transition, then the full circular curve to the end.

    Curvature rises linearly from 0 to `1/radius` and the applied cant from 0 to `cant`
    along the transition (clothoid with a linear cant ramp, the usual design rule).

    **Arguments**
    - `radius` [m] > 0 (at least 10 m): radius of the full curve.
    - `cant` [m] in [0, 0.2]: applied cant (cross-level of the outer over the inner rail).
    - `length` [m]: total track length; must exceed `lead_in + transition + blend`.
    - `transition` [m] ≥ `blend`; `lead_in` [m] ≥ `blend` (straight before the transition).
    - `direction`: `'left'` (κ > 0, default) or `'right'`.
    - `blend` [m] > 0: C² blend length at the transition ends (default 5 m).

    **Returns** a `Track` (knots at 0, lead_in, lead_in + transition, length).
    """
    check_range("radius", radius, "m", low=10.0, high=1e7)
    check_range("cant", cant, "m", low=0.0, high=0.2)
    check_positive("blend", blend, "m")
    check_range(
        "transition", transition, "m", low=float(np.asarray(blend)) if is_concrete(blend) else 0.0
    )
    check_range(
        "lead_in", lead_in, "m", low=float(np.asarray(blend)) if is_concrete(blend) else 0.0
    )
    if is_concrete((length, lead_in, transition, blend)):
        minimum = float(lead_in) + float(transition) + float(blend)
        check_range("length", length, "m", low=minimum)
    sign = _direction_sign(direction)
    radius = jnp.asarray(radius, dtype=float)
    cant = jnp.asarray(cant, dtype=float)
    length = jnp.asarray(length, dtype=float)
    s1 = jnp.asarray(lead_in, dtype=float)
    s2 = s1 + jnp.asarray(transition, dtype=float)
    zero = jnp.zeros(())
    kappa = sign / radius
    return Track(
        knots=jnp.stack([zero, s1, s2, length]),
        curvature=jnp.stack([zero, zero, kappa, kappa]),
        cant=jnp.stack([zero, zero, sign * cant, sign * cant]),
        gradient=jnp.zeros((4,)),
        length=length,
        blend=blend,
    )


def with_twist_faults(track: Track, twists: TwistFaults) -> Track:
    """Return `track` with its twist faults replaced by `twists`."""
    return eqx.tree_at(lambda t: t.twists, track, twists)


def with_irregularities(track: Track, channels: IrregularityChannels | None) -> Track:
    """Return `track` with its sampled irregularity channels replaced by `channels`."""
    return eqx.tree_at(lambda t: t.irregularities, track, channels, is_leaf=lambda x: x is None)
