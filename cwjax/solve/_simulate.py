"""`simulate`: one run of the vehicle over a track at constant speed, solved with diffrax.

The run starts from the Newton equilibrium of the vehicle at the start position (no drop
test), integrates the 62-state ODE of `cwjax.vehicle` (plus 16 running integrals of the
wheel loads) with `throw=False`, samples the state on a uniform distance grid and
evaluates the wheel forces there. One compiled function serves every call with the same
shapes and configuration; `jax.vmap` over any array leaf (speed, a stiffness, a twist
amplitude, the loads) gives a whole sweep in one call, and `jax.grad`/`jax.jacfwd`
differentiate it (diffrax adjoints, see `SimulationConfig`).
"""

from __future__ import annotations

import contextlib
import math
import sys

import diffrax
import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range, is_concrete
from .._math import safe_sqrt
from .._types import Array, Bool, Float, Int
from ..metrics import flange_climb_ratio as _flange_climb_ratio
from ..vehicle import (
    RunInputs,
    Vehicle,
    condensed_evaluate,
    equilibrium,
    evaluate,
    kinematics,
    state,
)
from ._config import SimulationConfig, step_budget

__all__ = [
    "Trajectory",
    "SimulationError",
    "simulate",
    "failure_report",
    "validate_vehicle",
    "strongly_typed",
]

N_DOF = state.N_DOF
_WHEELSETS = tuple(f"wheelset{w}" for w in range(1, 5))
#: positions in the state of the wheelsets' lateral shifts and yaw angles (velocities follow)
_WHEELSET_LATERAL = np.array([state.index(w, "y") for w in _WHEELSETS])
_WHEELSET_YAW = np.array([state.index(w, "yaw") for w in _WHEELSETS])
_CAR_ROLL = state.index("car", "roll")

#: the outcomes a `diffeqsolve` of an ODE can report, by their public diffrax names; the
#: run's `result` is the position in this tuple (0 = success), its message
#: `diffrax.RESULTS[item]`; anything else is reported as `len(_OUTCOMES)`
_OUTCOMES = tuple(
    getattr(diffrax.RESULTS, name)
    for name in (
        "successful",
        "max_steps_reached",
        "singular",
        "breakdown",
        "nonlinear_divergence",
        "nonlinear_max_steps_reached",
        "dt_min_reached",
        "event_occurred",
    )
    if hasattr(diffrax.RESULTS, name)
)
_RESULT_MESSAGES = tuple(diffrax.RESULTS[item] for item in _OUTCOMES) + (
    "the solver reported an unlisted outcome",
)


def _result_code(result):
    """Position of a diffrax `RESULTS` item in `_OUTCOMES` (int array; public API only)."""
    hits = jnp.stack([result == item for item in _OUTCOMES])
    return jnp.where(jnp.any(hits), jnp.argmax(hits), len(_OUTCOMES))


class SimulationError(RuntimeError):
    """A single run failed (solver error or non-finite state); the message says where/why."""


class Trajectory(eqx.Module):
    """Result of `simulate` (arrays; a leading batch axis when vmapped).

    **Fields** (n = number of distance samples; wheels ordered ws1 L, ws1 R, ws2 L, …)
    - `distance` (n,) [m]: track position of the car-body centre (wheelset `w` is at
      `distance + wheelset_offset[w]`).
    - `wheelset_offset` (4,) [m]: `a + l, a − l, −a + l, −a − l`.
    - `Q` (n, 8) [N]: vertical wheel forces (normal to the track plane); `Q0` (8,) [N] the
      static wheel loads on level track.
    - `Y` (n, 8) [N]: lateral wheel-on-rail forces, positive towards the field side.
    - `flange_climb_ratio` (n, 8) `Y/Q` [-]; `unloading_ratio` (n, 8) `(Q0 − Q)/Q0` [-].
    - `wheelset_lateral` (n, 4) [m]: wheelset lateral shifts relative to the design track;
      `angle_of_attack` (n, 4) [rad]: wheelset yaw relative to the track (nose left +).
    - `car_lateral_acceleration` (n,) [m/s²]: lateral acceleration of the car-body CoG in the
      track plane including the uncompensated (cant-deficiency) part, `ÿ + V²κ cos φ_t +
      g sin φ_t`; `car_vertical_acceleration` (n,) [m/s²] `z̈` (normal to the track plane);
      `car_roll` (n,) [rad] car-body roll relative to the track plane.
    - `state` (n, 62): the ODE state `[q, v]` (index map in `cwjax.vehicle.state`); with
      `formulation="condensed"` the wheelset z/roll slots hold the quasi-static predictor
      and its rate (`cwjax.vehicle.condensed_evaluate`), `Q`, `Y` are at the balanced
      position.
    - `cumulative_Q` (n, 8) [N m] and `cumulative_flange_climb` (n, 8) [m]: the running
      integrals `∫ Q ds`, `∫ Y/Q ds` from the start of the run (integrated with the
      state), from which `cwjax.metrics.window_mean` gives exact, alias-free moving
      averages (the paper's 2 m filter) at every output sample.
    - `ok` bool: solver succeeded and every sample is finite; `result` int: the solver's
      outcome (0 = success, 1 = step budget exhausted, …: `_OUTCOMES`, messages in
      `failure_report`); `num_steps`, `num_accepted_steps`, `num_rejected_steps` int;
      `distance_reached` [m]: last distance with a finite state;
      `equilibrium_residual` [m/s²]: max-norm of the initial-equilibrium residual.
    """

    distance: Float[Array, "*b n"]
    wheelset_offset: Float[Array, "*b 4"]
    Q: Float[Array, "*b n 8"]
    Q0: Float[Array, "*b 8"]
    Y: Float[Array, "*b n 8"]
    flange_climb_ratio: Float[Array, "*b n 8"]
    unloading_ratio: Float[Array, "*b n 8"]
    wheelset_lateral: Float[Array, "*b n 4"]
    angle_of_attack: Float[Array, "*b n 4"]
    car_lateral_acceleration: Float[Array, "*b n"]
    car_vertical_acceleration: Float[Array, "*b n"]
    car_roll: Float[Array, "*b n"]
    state: Float[Array, "*b n 62"]
    cumulative_Q: Float[Array, "*b n 8"]
    cumulative_flange_climb: Float[Array, "*b n 8"]
    ok: Bool[Array, "*b"]
    result: Int[Array, "*b"]
    num_steps: Int[Array, "*b"]
    num_accepted_steps: Int[Array, "*b"]
    num_rejected_steps: Int[Array, "*b"]
    distance_reached: Float[Array, "*b"]
    equilibrium_residual: Float[Array, "*b"]


#: Highest train speed `simulate` accepts [m/s] (540 km/h: above any passenger service;
#: the contact tables and the creep law have not been checked beyond it).
MAX_SPEED = 150.0


def validate_vehicle(vehicle) -> None:
    """Re-run the construction checks of `vehicle` and its sub-Modules (after `tree_at`)."""
    if not isinstance(vehicle, Vehicle):
        raise TypeError(
            f"vehicle is a {type(vehicle).__name__}; allowed: a cwjax.vehicle.Vehicle "
            "(e.g. cwjax.vehicle.class365_like())"
        )
    if not is_concrete(vehicle):
        return
    for module in (
        vehicle,
        vehicle.primary,
        vehicle.secondary,
        vehicle.secondary.bump_stop,
        vehicle.wheel_rail,
    ):
        module.__check_init__()


def _solver(name):
    if isinstance(name, diffrax.AbstractSolver):
        return name
    return {
        "tsit5": diffrax.Tsit5,
        "dopri5": diffrax.Dopri5,
        "dopri8": diffrax.Dopri8,
        "bosh3": diffrax.Bosh3,
        "kvaerno5": diffrax.Kvaerno5,
        "kvaerno3": diffrax.Kvaerno3,
    }[name]()


def _adjoint(config):
    if config.adjoint == "forward":
        return diffrax.ForwardMode()
    if config.adjoint == "direct":
        return diffrax.DirectAdjoint()
    return diffrax.RecursiveCheckpointAdjoint(checkpoints=config.checkpoints)


@contextlib.contextmanager
def _input_checks_without_callbacks():
    """Trace `diffeqsolve`'s own input checks as pure code, so the program is cacheable.

    With traced `t1` and `ts` (they depend on the traced speed), diffrax checks its inputs
    at run time with `eqx.error_if` — `(t1 − t0)·dt0 ≥ 0`, `saveat.ts` increasing, `ts` in
    `[t0, t1]` — and equinox's default `EQX_ON_ERROR=raise` compiles each check to host
    callbacks (`jax.pure_callback`). JAX never writes a program with host callbacks to its
    persistent compilation cache, so without this every process recompiled the solve.
    Here those checks use equinox's `"nan"` mode instead (a `lax.cond` that turns the
    checked value into NaN): no callback, and a violated check — impossible by
    construction (`ts = (distance − start)/V`, `V > 0`, `ts[0] = t0`, `ts[-1] = t1`) — still
    ends as a failed run (`ok = False`, non-finite state) instead of a wrong one. Solver
    failures never used callbacks (`throw=False`; `Trajectory.result`). A user's own
    `EQX_ON_ERROR` other than `raise` is left alone.
    """
    errors = sys.modules.get("equinox._errors")
    if getattr(errors, "EQX_ON_ERROR", None) != "raise":
        yield
        return
    errors.EQX_ON_ERROR = "nan"
    try:
        yield
    finally:
        errors.EQX_ON_ERROR = "raise"


_N_INTEGRALS = 16  # ∫ Q ds and ∫ Y/Q ds of the 8 wheels, after the 62 vehicle states


def _augmented_field(t, y, inputs: RunInputs):
    """The vehicle ODE (`vector_field`, first 62 entries) plus the rates of the running
    distance integrals `∫ Q ds` [N m] and `∫ Y/Q ds` [m] of the 8 wheels (`V Q`, `V Y/Q`).

    Integrating them with the solver gives the exact moving averages of the wheel loads and
    ratios over any window (`cwjax.metrics.window_mean`) whatever the output spacing: a
    moving average of *samples* aliases the wheelset modes (160–196 Hz, periods of
    0.2–0.3 m at 100 mph) that the twist faults excite, and with 0.5 m samples moved the
    2 m peak ΔQ/Q by up to ±0.1 (docs/performance.md, "Exact moving averages").
    """
    n = 2 * N_DOF
    q, v = y[:N_DOF], y[N_DOF:n]
    ev = evaluate(inputs, t, q, v)
    return jnp.concatenate([v, ev.acceleration, _integral_rates(inputs, ev)])


def _integral_rates(inputs, ev):
    Q = ev.wheel.Q.reshape(8)
    Y = ev.wheel.Y.reshape(8)
    V = inputs.speed
    return jnp.concatenate([V * Q, V * _flange_climb_ratio(Y, Q)])


def _condensed_field(t, y, inputs: RunInputs):
    """`_augmented_field` for `formulation="condensed"` (`cwjax.vehicle.condensed_evaluate`:
    the wheelset z/φ slots hold the quasi-static predictor and its rate)."""
    n = 2 * N_DOF
    q, v = y[:N_DOF], y[N_DOF:n]
    ev, qdot, vdot = condensed_evaluate(inputs, t, q, v)
    return jnp.concatenate([qdot, vdot, _integral_rates(inputs, ev)])


def _dynamic_state_norm(scaled_error):
    """RMS of the scaled error over the 62 vehicle states only: the 16 running integrals are
    quadratures that feed nothing back (they grow to ≈ 1e8 N m over a run, so under
    `rtol·|y|` they would only dilute the norm); the steps are those of the vehicle ODE."""
    e = scaled_error[: 2 * N_DOF]
    return safe_sqrt(jnp.mean(e * e))


@eqx.filter_jit
def _solve(inputs: RunInputs, distance, config: SimulationConfig, max_steps: int):
    veh = inputs.vehicle
    V = inputs.speed
    ts = (distance - inputs.start) / V
    t1 = ts[-1]
    condensed = config.formulation == "condensed"

    # Q0: static wheel loads on level track. The model is left/right and fore/aft
    # symmetric by construction, so they are exactly M g / 8 (checked in the tests against
    # the Newton equilibrium on straight level track).
    q0_wheels = jnp.broadcast_to(veh.static_wheel_load(), (8,))

    q_init, eq_res = equilibrium(inputs, iterations=config.equilibrium_iterations)
    # state [q, v] plus the running distance integrals of Q and Y/Q (_augmented_field)
    y0 = jnp.concatenate([q_init, jnp.zeros(N_DOF + _N_INTEGRALS)])

    if config.constant_step is not None:
        controller = diffrax.ConstantStepSize()
        dt0 = config.constant_step
    else:
        controller = diffrax.PIDController(
            rtol=config.rtol,
            atol=config.atol,
            pcoeff=config.pcoeff,
            icoeff=config.icoeff,
            norm=_dynamic_state_norm,
        )
        dt0 = config.dt0
    with _input_checks_without_callbacks():
        sol = diffrax.diffeqsolve(
            diffrax.ODETerm(_condensed_field if condensed else _augmented_field),
            _solver(config.solver),
            t0=0.0,
            t1=t1,
            dt0=dt0,
            y0=y0,
            args=inputs,
            saveat=diffrax.SaveAt(ts=ts),
            stepsize_controller=controller,
            max_steps=max_steps,
            adjoint=_adjoint(config),
            throw=False,
        )
    ys = sol.ys[:, : 2 * N_DOF]
    integrals = sol.ys[:, 2 * N_DOF :]

    def sample(t, y):
        if condensed:
            ev = condensed_evaluate(inputs, t, y[:N_DOF], y[N_DOF:])[0]
        else:
            ev = evaluate(inputs, t, y[:N_DOF], y[N_DOF:])
        geo, _, _ = kinematics.track_geometry(inputs.track, (inputs.start + V * t)[None])
        return ev, geo[0]

    ev, geo = jax.vmap(sample)(ts, ys)
    n = ts.shape[0]
    Q = ev.wheel.Q.reshape(n, 8)
    Y = ev.wheel.Y.reshape(n, 8)
    q0b = jnp.broadcast_to(q0_wheels[None, :], (n, 8))
    finite = jnp.all(jnp.isfinite(sol.ys), axis=-1)
    reached = jnp.max(jnp.where(finite, distance, distance[0]))
    code = _result_code(sol.result)
    ok = (code == 0) & jnp.all(finite)
    kappa, cant = geo[:, kinematics.KAPPA], geo[:, kinematics.CANT]
    lat = ev.acceleration[:, 0] + V * V * kappa * jnp.cos(cant) + veh.gravity * jnp.sin(cant)
    a, l = veh.bogie_semi_spacing, veh.semi_wheelbase
    return Trajectory(
        distance=distance,
        wheelset_offset=jnp.stack([a + l, a - l, -a + l, -a - l]),
        Q=Q,
        Q0=q0_wheels,
        Y=Y,
        flange_climb_ratio=_flange_climb_ratio(Y, Q),
        unloading_ratio=(q0b - Q) / q0b,
        wheelset_lateral=ys[:, _WHEELSET_LATERAL],
        angle_of_attack=ys[:, _WHEELSET_YAW],
        car_lateral_acceleration=lat,
        car_vertical_acceleration=ev.acceleration[:, 1],
        car_roll=ys[:, _CAR_ROLL],
        state=ys,
        cumulative_Q=integrals[:, :8],
        cumulative_flange_climb=integrals[:, 8:],
        ok=ok,
        result=code,
        num_steps=sol.stats["num_steps"],
        num_accepted_steps=sol.stats["num_accepted_steps"],
        num_rejected_steps=sol.stats["num_rejected_steps"],
        distance_reached=reached,
        equilibrium_residual=eq_res,
    )


def strongly_typed(tree, *, python_floats=False):
    """`tree` with its floating-point array leaves strongly typed (`weak_type=False`), and,
    with `python_floats`, its Python `float` leaves as float64 arrays.

    The compiled solve is keyed on the static leaves and on each array's dtype *and* weak
    type: without this, a vehicle built from Python scalars (weakly typed arrays) and the
    same vehicle with one parameter replaced by `np.float64(…)` or by a Python `0.0` (a
    static leaf to `eqx.filter_jit`) compiled three programs for one model. Values are
    unchanged (float64 → float64); inside a trace this is one `convert_element_type`.
    """

    def one(x):
        if python_floats and isinstance(x, float):
            return jnp.asarray(x, dtype=float)
        if isinstance(x, jax.Array) and jnp.issubdtype(x.dtype, jnp.floating):
            return jnp.asarray(x, dtype=x.dtype)
        return x

    return jax.tree_util.tree_map(one, tree)


def _concrete_float(x):
    return float(np.asarray(x)) if is_concrete(x) else None


_DEFAULT_CONFIG = SimulationConfig()


def simulate(vehicle, track, speed, loads=None, *, config: SimulationConfig = _DEFAULT_CONFIG):
    """Run `vehicle` over `track` at constant `speed` [m/s] under aerodynamic `loads`.

    **Arguments**
    - `vehicle`: `cwjax.vehicle.Vehicle` (e.g. `manchester_vehicle1()`).
    - `track`: `cwjax.track.Track` (anything with `evaluate(s)` and `length`).
    - `speed` [m/s] > 0 (scalar; may be traced inside `vmap`).
    - `loads`: `cwjax.aero.AeroLoads` on the car body, or `None` (no wind). Their clock is
      `t = 0` at the start of the run; they must cover the run duration.
    - `config`: `SimulationConfig`.

    **Returns** a `Trajectory` on the distance grid `start, start + Δs, …` (Δs =
    `config.output_spacing`). Called with concrete inputs, a failed run raises
    `SimulationError` (distance reached, reason); inside `vmap`/`jit` nothing raises and
    `failure_report` lists the failed members.

    **Raises** `ValueError` before compiling for bad input: non-positive speed, negative
    masses or stiffnesses, a track shorter than the vehicle or than the run, loads whose
    time grid does not cover the run.
    """
    check_range("speed", speed, "m/s", low=0.0, high=MAX_SPEED, low_inclusive=False)
    validate_vehicle(vehicle)
    # Sizes are static: read them from the concrete leaves (arithmetic inside a trace would
    # give tracers even for constants).
    a_conc = _concrete_float(vehicle.bogie_semi_spacing)
    l_conc = _concrete_float(vehicle.semi_wheelbase)
    length = _concrete_float(track.length)
    if a_conc is None or l_conc is None:
        if config.start is None or config.end is None:
            raise ValueError(
                "config.start and config.end [m] must be given when the vehicle geometry "
                "(bogie_semi_spacing, semi_wheelbase) is traced"
            )
        half = 0.0
    else:
        half = a_conc + l_conc
    if length is not None and length <= 2.0 * half:
        raise ValueError(
            f"track.length = {length:g} m is shorter than the vehicle "
            f"(wheelset 1 to wheelset 4: {2.0 * half:g} m); allowed: > {2.0 * half:g} m"
        )
    start = config.start if config.start is not None else half
    if config.end is not None:
        end = config.end
    elif length is not None:
        end = length - half
    else:
        raise ValueError("config.end [m] must be given when track.length is traced")
    if length is not None:
        check_range("config.start", start, "m", low=half, high=length - half)
        check_range("config.end", end, "m", low=start, high=length - half, low_inclusive=False)
    n = int(math.floor((end - start) / config.output_spacing + 1e-9)) + 1
    if n < 2:
        raise ValueError(
            f"run from {start:g} m to {end:g} m is shorter than one output_spacing "
            f"({config.output_spacing:g} m)"
        )
    distance = start + config.output_spacing * jnp.arange(n, dtype=float)
    run_length = float(config.output_spacing * (n - 1))
    v_conc = float(np.min(np.asarray(speed))) if is_concrete(speed) else None
    duration = run_length / (v_conc if v_conc is not None else config.min_speed)
    if loads is not None and is_concrete(loads.times):
        covered = float(np.asarray(loads.times)[-1])
        if covered < duration * (1.0 - 1e-9):
            raise ValueError(
                f"loads.times ends at {covered:g} s but the run lasts {duration:g} s "
                f"({run_length:g} m at {run_length / duration:g} m/s); allowed: loads "
                f"covering [0, {duration:g}] s"
            )
    if config.max_steps is not None:
        max_steps = int(config.max_steps)
    else:
        max_steps = step_budget(duration, config.steps_per_second, config.constant_step)
    inputs = RunInputs(
        vehicle=strongly_typed(vehicle, python_floats=True),
        track=strongly_typed(track),
        loads=strongly_typed(loads),
        speed=jnp.asarray(speed, dtype=float),
        start=jnp.asarray(start, dtype=float),
        ramp=config.load_ramp,
    )
    traj = _solve(inputs, distance, config, max_steps)
    if is_concrete(traj.ok) and np.ndim(traj.ok) == 0 and not bool(traj.ok):
        report = failure_report(traj)[0]
        raise SimulationError(
            f"simulation failed at distance {report['distance_reached']:g} m "
            f"(run {start:g}–{end:g} m): {report['reason']}"
        )
    return traj


def failure_report(traj: Trajectory) -> list[dict]:
    """Failed members of a (possibly batched) `Trajectory`.

    **Returns** a list of `{"case": flat batch index, "distance_reached": m, "result": code,
    "reason": text}`, one per failed member (empty when all succeeded).
    """
    ok = np.asarray(traj.ok).reshape(-1)
    result = np.asarray(traj.result).reshape(-1)
    reached = np.asarray(traj.distance_reached).reshape(-1)
    out = []
    for i in np.flatnonzero(~ok):
        code = int(result[i])
        reason = _RESULT_MESSAGES[code] if code else "non-finite state (the solution diverged)"
        out.append(
            {
                "case": int(i),
                "distance_reached": float(reached[i]),
                "result": code,
                "reason": reason.split("\n")[0],
            }
        )
    return out
