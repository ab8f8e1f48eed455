"""Static / steady-state equilibrium by plain Newton iteration with an autodiff Jacobian.

Solves `a(q) = 0` for the generalised accelerations of `evaluate(inputs, t, q, v = 0)`: on
straight level track at rest this is the static equilibrium (wheel loads `Q0`); on a uniform
curve it is the quasi-static (steady) curving state in the track-following frame, where all
body coordinates are constant. Newton: `q ← q − J⁻¹ a(q)`, `J = ∂a/∂q` by `jax.jacfwd`, a
fixed number of iterations with the update scaled down where it exceeds a per-coordinate
limit (a trust region that carries it through the creep saturation and the bump-stop
clearance), so it is `jit`/`vmap`-able; derivatives (forward and reverse) are those of the
implicit function `a(q*(θ), θ) = 0` (one linear solve at the solution, `_newton_jvp`), not
of the unrolled iterations. The initial guess lowers every body by the Hertz approach of the
nominal wheel load, so the contact starts loaded (at zero approach the Hertz stiffness is 0).
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from ._dynamics import RunInputs, evaluate
from ._state import N_DOF, index
from ._wheelrail import nominal_contact

__all__ = ["initial_guess", "equilibrium", "residual"]

_Z_INDICES = [index(b, "z") for b in ("car", "bogie1", "bogie2")] + [
    index(f"wheelset{w}", "z") for w in range(1, 5)
]


# Largest Newton update per coordinate (the whole step is scaled down uniformly to respect
# it): wheelset lateral/yaw 1 mm / 1 mrad, wheelset roll 0.1 mrad, wheelset vertical 20 µm
# (the Hertz approach is ~70 µm), everything else 50 mm / 50 mrad. Near the solution the
# steps are far smaller, so the iteration ends as plain Newton (quadratic convergence).
_STEP_LIMIT = np.full(N_DOF, 0.05)
for _w in range(1, 5):
    _b = f"wheelset{_w}"
    _STEP_LIMIT[index(_b, "y")] = 1e-3
    _STEP_LIMIT[index(_b, "z")] = 2e-5
    _STEP_LIMIT[index(_b, "roll")] = 1e-4
    _STEP_LIMIT[index(_b, "yaw")] = 1e-3


def initial_guess(vehicle):
    """All bodies lowered by the normal approach of the nominal wheel load [m] (31,): the
    Hertz approach, plus the track deflection where the track is compliant."""
    c, gamma = nominal_contact(vehicle.wheel_rail.table)
    cg = jnp.cos(gamma)
    q0 = vehicle.static_wheel_load()
    approach = (q0 / (c * cg)) ** (2.0 / 3.0) / cg  # Hertz, vertical
    kt = vehicle.wheel_rail.track_stiffness
    if kt is not None:
        approach = approach + q0 / kt  # rail deflection of a compliant track
    q = jnp.zeros(N_DOF)
    return q.at[jnp.asarray(_Z_INDICES)].set(-approach)


def residual(inputs: RunInputs, q, t=0.0):
    """Generalised accelerations at rest (`v = 0`) at time `t` [s] (31,)."""
    return evaluate(inputs, jnp.asarray(t, dtype=float), q, jnp.zeros_like(q)).acceleration


def equilibrium(inputs: RunInputs, q=None, *, t=0.0, iterations=25):
    """Newton solution of `residual(inputs, q, t) = 0`.

    **Arguments**: `inputs` (`RunInputs`); `q` (31,) initial guess (default
    `initial_guess`); `t` [s]; `iterations` (static) Newton steps.
    **Returns** `(q, residual_norm)`: the equilibrium positions and the max-norm of the
    residual accelerations [m/s², rad/s²] at the last Newton iterate before its final step
    (the residual comes out of the same forward-mode pass as the Jacobian, so the program
    evaluates the model once per iteration and never again after the loop: 2 instead of 4
    copies of it in the compiled program; once Newton has converged this bounds the
    residual of the returned `q`).
    """
    if q is None:
        q = initial_guess(inputs.vehicle)
    return _newton(inputs, q, t=t, iterations=iterations)


@eqx.filter_custom_jvp
def _newton(inputs, q, *, t, iterations):
    limit = jnp.asarray(_STEP_LIMIT)

    def value_and_jacobian(x):
        r = residual(inputs, x, t)
        return r, r

    def step(carry, _):
        q, _ = carry
        jac, r = jax.jacfwd(value_and_jacobian, has_aux=True)(q)
        dq = jnp.linalg.solve(jac, r)
        scale = jnp.minimum(1.0, jnp.min(limit / (jnp.abs(dq) + 1e-300)))
        return (q - scale * dq, r), None

    (q, r), _ = jax.lax.scan(step, (q, jnp.zeros_like(q)), None, length=iterations)
    return q, jnp.max(jnp.abs(r))


@_newton.def_jvp
def _newton_jvp(primals, tangents, *, t, iterations):
    """Implicit-function derivative of the converged solution: `a(q*(θ), θ) = 0` gives
    `J q̇* = −∂a/∂θ · θ̇` with `J = ∂a/∂q` at `q*` — one linear solve instead of
    differentiating through the unrolled Newton iterations (which would need second
    derivatives of the vector field and compiles far slower). The initial guess has no
    influence on the solution, so its tangent is ignored; the residual norm (a diagnostic)
    gets a zero tangent."""
    inputs, q0 = primals
    t_inputs, _ = tangents
    q, res = _newton(inputs, q0, t=t, iterations=iterations)
    if t_inputs is None:
        dq = jnp.zeros_like(q)
    else:
        jac = jax.jacfwd(lambda x: residual(inputs, x, t))(q)
        _, da = eqx.filter_jvp(lambda inp: residual(inp, q, t), (inputs,), (t_inputs,))
        dq = -jnp.linalg.solve(jac, da)
    return (q, res), (dq, jnp.zeros_like(res))
