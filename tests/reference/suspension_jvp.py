"""Second implementation of the suspension forces: the jvp-based form of cwjax ≤ 2026-12-17.

`cwjax.vehicle._suspension.suspension_wrench` writes the deflection rates out by the product
rule on (14,) arrays (fewer XLA kernels); this is the original, which gets the rates from
`jax.jvp` of the deflections and sums the element wrenches with one-hot matrices. The tests
compare the two (tests/test_vehicle.py::test_suspension_matches_the_jvp_implementation).
"""

import jax
import jax.numpy as jnp
import numpy as np

from cwjax.vehicle._kinematics import (
    CANT,
    KAPPA,
    body_heights,
    frame_change,
    from_frame,
    point_position,
    station_offsets,
    to_frame,
)
from cwjax.vehicle._suspension import bump_stop_force, elements

_IA = np.array([1, 1, 1, 1, 2, 2, 2, 2, 0, 0, 0, 0, 0, 0])
_IB = np.array([3, 3, 4, 4, 5, 5, 6, 6, 1, 1, 2, 2, 1, 2])
_BUMP = np.array([0.0] * 12 + [1.0, 1.0])
_ONEHOT_A = np.eye(7)[_IA]
_ONEHOT_B = np.eye(7)[_IB]
_ROT_B = np.array([1, 2])
_ONEHOT_ROT = np.eye(7)[_ROT_B]


def _relative(vehicle, el, q7, geo):
    """Relative displacements of the translational and rotational elements."""
    ia, ib = _IA, _IB
    h = body_heights(vehicle)
    pos_a, _ = point_position(q7[ia], h[ia], el.p_a)
    pos_b, _ = point_position(q7[ib], h[ib], el.p_b)
    y_cl, dpsi, dphi = frame_change(
        el.d, geo[ia, KAPPA], geo[ib, KAPPA], geo[ia, CANT], geo[ib, CANT]
    )
    delta = to_frame(pos_a, el.d, y_cl, dpsi, dphi) - pos_b
    # rotational elements: car (0) vs bogies 1, 2
    x = station_offsets(vehicle)
    dr = x[_ROT_B]
    _, dpsi_r, dphi_r = frame_change(
        dr, geo[0, KAPPA], geo[_ROT_B, KAPPA], geo[0, CANT], geo[_ROT_B, CANT]
    )
    yaw = q7[0, 4] - dpsi_r - q7[_ROT_B, 4]
    roll = q7[0, 2] + dphi_r - q7[_ROT_B, 2]
    return delta, jnp.stack([roll, yaw], axis=-1)


def suspension_wrench_jvp(vehicle, q7, v7, geo, geo_rate):
    """Generalised suspension forces on the 7 bodies.

    **Arguments**: `q7`, `v7` (7, 5) body coordinates and rates; `geo`, `geo_rate` (7, 6)
    track geometry at the body stations and its time derivative (`V · d/ds`).
    **Returns** `(W, delta)`: `W` (7, 5) `[F_y, F_z, M_x, M_y, M_z]` [N, N m] and the
    element deflections `delta` (14, 3) [m].
    """
    el = elements(vehicle)
    (delta, rot), (delta_dot, rot_dot) = jax.jvp(
        lambda q, g: _relative(vehicle, el, q, g), (q7, geo), (v7, geo_rate)
    )
    force = -el.k * delta - el.c * delta_dot + el.f0
    bump = bump_stop_force(delta[:, 1], vehicle.secondary.bump_stop) * jnp.asarray(_BUMP)
    force = force - jnp.stack([jnp.zeros_like(bump), bump, jnp.zeros_like(bump)], axis=-1)

    h = body_heights(vehicle)
    y_cl, dpsi, dphi = frame_change(
        el.d, geo[_IA, KAPPA], geo[_IB, KAPPA], geo[_IA, CANT], geo[_IB, CANT]
    )
    del y_cl
    f_a = from_frame(force, dpsi, dphi)
    _, r_a = point_position(q7[_IA], h[_IA], el.p_a)
    _, r_b = point_position(q7[_IB], h[_IB], el.p_b)
    m_a = jnp.cross(r_a, f_a)
    # The reaction acts on B at A's (displaced) point, collinear with the force on A, so a
    # sheared element exerts no spurious couple: the preload's P-δ moment of a lateral
    # shear deflection is passed on to the lower body.
    m_b = jnp.cross(r_b + delta, -force)
    w_a = jnp.stack([f_a[:, 1], f_a[:, 2], m_a[:, 0], m_a[:, 1], m_a[:, 2]], axis=-1)
    w_b = jnp.stack([-force[:, 1], -force[:, 2], m_b[:, 0], m_b[:, 1], m_b[:, 2]], axis=-1)
    w = jnp.asarray(_ONEHOT_A).T @ w_a + jnp.asarray(_ONEHOT_B).T @ w_b

    sec = vehicle.secondary
    moment = (
        -jnp.stack([sec.anti_roll_stiffness, sec.yaw_stiffness])[None, :] * rot
    )  # (2, 2) on car
    zeros2 = jnp.zeros((2,))
    w_rot = jnp.stack([zeros2, zeros2, moment[:, 0], zeros2, moment[:, 1]], axis=-1)  # (2, 5)
    w = w + jnp.sum(w_rot, axis=0)[None, :] * jnp.asarray(np.eye(7)[0])[:, None]
    w = w - jnp.asarray(_ONEHOT_ROT).T @ w_rot
    del rot_dot
    return w, delta
