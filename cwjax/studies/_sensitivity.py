"""Sensitivities of the derailment peaks by automatic differentiation (issue 7 §2).

At one operating point (a paper case, a short section of curve around a `+1:N` twist, a
turbulent cross wind of one seed) the smooth peaks of the exact 2 m moving-average ΔQ/Q
and Y/Q (`cwjax.metrics.run_metrics`, as in the paper study: log-sum-exp over all samples
and wheels, temperature `T`)
are differentiated with respect to a flat parameter vector `x`: mean wind, twist
amplitude, train speed, cant deficiency and vehicle parameters. The map `x → (vehicle,
track, loads, speed)` is one pure JAX function (`SensitivityProblem.inputs`), so reverse
mode (`jax.vjp`, diffrax `RecursiveCheckpointAdjoint`) or forward mode (`jax.jvp`, diffrax
`ForwardMode`) run through track, wind, aerodynamics, equilibrium and solve alike. Every
gradient is checked against a central finite difference of the same compiled function.

**Static grids, traced speed.** The output is on a fixed body-centre distance grid
`start, start + Δs, …, end`; the loads are on a fixed time grid that covers the run at the
lowest speed `(1 − speed_margin) V₀`. The speed only enters as a traced value: the time of
each output sample `(s − start)/V`, the train position `start + V t` where the wind is
sampled, the relative wind speed and yaw, the applied cant `E = G V²/(g R) − D`, and the
vehicle's kinematics. A constant solver step (`SensitivityPoint.step`) is used so that the
discrete solution is a smooth function of `x` (no accept/reject decisions): the autodiff
gradient is then the exact derivative of what is computed, and central differences
converge to it as O(h²).

**Mean wind.** The realisation is drawn once at the reference mean wind `U₀` (Kaimal,
Davenport, Deodatis: `cwjax.wind.simulate_field`) and stored normalised, `r(x, t) =
u₀(x, t)/U₀` (mean 1). The wind at mean speed `U` is `U · r(x, t)`: the mean and the
turbulence scale together (turbulence intensity fixed, as the Kaimal `σ_u ∝ u* ∝ U`
implies), while the time structure of the realisation is frozen (the Kaimal reduced
frequency `n z/U` would also shift with `U`; that part is not in the derivative). So
`∂/∂U` is the derivative *at a fixed normalised turbulence realisation*.

**Monte Carlo exceedance** of the smooth peak and its gradient: `cwjax.studies._exceedance`.

Operating point and parameters: `cwjax.studies._sensitivity_point`; ranking and CSV rows:
`cwjax.studies._sensitivity_outputs`.
"""

from __future__ import annotations

import dataclasses
import math
import time
from typing import Any

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .. import metrics
from .._checks import check_range
from ..aero import class365_leading_car, unsteady_loads
from ..solve import SimulationConfig, simulate
from ..track import PAPER_CASES, balance_cant, curve, twist_faults, with_twist_faults
from ..wind import WindField, seen_by_train, simulate_field
from ._compile_cache import enable_compile_cache
from ._scenarios import CASE_DIRECTION, wind_key
from ._sensitivity_outputs import DIFFERENTIATED, ranking
from ._sensitivity_point import (
    _VEHICLES,
    DEFAULT_PARAMETERS,
    PARAMETERS,
    SensitivityPoint,
    _set_vehicle,
    _vehicle_value,
)

__all__ = [
    "OUTPUTS",
    "SensitivityProblem",
    "SensitivityResult",
    "sensitivity_problem",
    "sensitivity_study",
    "relative_error",
]

#: Components of the response vector of `SensitivityProblem.response` (only the first two
#: are differentiated; the others are reported).
OUTPUTS = (
    "smooth_unloading",
    "smooth_flange_climb",
    "peak_unloading",
    "peak_flange_climb",
    "peak_unloading_at",
    "peak_flange_climb_at",
    "ok",
    "distance_reached",
)


def relative_error(a, b) -> float:
    """`|a − b| / max(|a|, |b|)` (0 when both are 0)."""
    a, b = float(a), float(b)
    scale = max(abs(a), abs(b))
    return 0.0 if scale == 0.0 else abs(a - b) / scale


class SensitivityProblem(eqx.Module):
    """Everything a sensitivity run needs: arrays (vehicle, aerodynamics, realisation) and
    the static geometry derived from a `SensitivityPoint` (build it with
    `sensitivity_problem`).

    **Fields**
    - `point`: the `SensitivityPoint`; `names` (static tuple): the parameters in `x`.
    - `base` (static tuple of floats): every parameter's value at the point (`PARAMETERS`
      order), used for the parameters not in `names`.
    - `vehicle`, `coefficients`: the vehicle and aerodynamic coefficients at the point.
    - `realisation` (n_p, n_t) [-]: normalised wind `u₀/U₀` on `field_positions` (n_p,)
      [m] × `field_times` (n_t,) [s].
    - `start`, `end`, `twist_at`, `track_length`, `nose_start` [m] (static); `n_load_times`
      (static); `config`, `forward_config` (`SimulationConfig`, static).
    """

    point: SensitivityPoint = eqx.field(static=True)
    names: tuple = eqx.field(static=True)
    base: tuple = eqx.field(static=True)
    vehicle: Any
    coefficients: Any
    realisation: Any
    field_positions: Any
    field_times: Any
    start: float = eqx.field(static=True)
    end: float = eqx.field(static=True)
    twist_at: float = eqx.field(static=True)
    track_length: float = eqx.field(static=True)
    nose_start: float = eqx.field(static=True)
    n_load_times: int = eqx.field(static=True)
    config: SimulationConfig = eqx.field(static=True)
    forward_config: SimulationConfig = eqx.field(static=True)

    @property
    def x0(self) -> np.ndarray:
        """Parameter values at the point, in the order of `names`."""
        full = dict(zip(DEFAULT_PARAMETERS, self.base, strict=True))
        return np.array([full[n] for n in self.names], dtype=float)

    @property
    def units(self) -> tuple:
        return tuple(PARAMETERS[n][0] for n in self.names)

    def inputs(self, x, realisation=None):
        """`(vehicle, track, loads, speed)` for parameter vector `x` (pure, differentiable).

        **Arguments**: `x` (len(names),) in the units of `PARAMETERS`; `realisation`
        (n_p, n_t) normalised wind (default: the problem's).
        """
        r = self.realisation if realisation is None else realisation
        p = dict(zip(DEFAULT_PARAMETERS, self.base, strict=True))
        p.update({n: x[i] for i, n in enumerate(self.names)})
        pt = self.point
        case = PAPER_CASES[pt.case]
        vehicle = self.vehicle
        for name in DEFAULT_PARAMETERS[4:]:
            if name in self.names:
                vehicle = _set_vehicle(vehicle, name, p[name])
        speed = p["speed"]
        cant = balance_cant(float(case.radius), speed) - p["cant_deficiency"]
        track = curve(
            float(case.radius),
            cant,
            length=self.track_length,
            transition=pt.transition,
            lead_in=pt.lead_in,
            direction=CASE_DIRECTION[pt.case],
        )
        faults = twist_faults(
            self.twist_at,
            slope=p["twist_slope"],
            length=pt.twist_length,
            dwell=pt.twist_dwell,
            recovery=pt.twist_recovery,
        )
        track = with_twist_faults(track, faults)
        u_mean = p["mean_wind"]
        field = WindField(self.field_positions, self.field_times, u_mean * r, u_mean)
        length = self.coefficients.car_length
        st = -jnp.linspace(0.0, 1.0, pt.stations) * length if pt.stations > 1 else jnp.zeros(1)
        load_times = jnp.arange(self.n_load_times, dtype=float) * pt.loads_dt
        # the load grid outlasts the run (sized for the slowest speed): hold, as the pipeline
        seen = seen_by_train(
            field, speed, self.nose_start, times=load_times, stations=st, beyond_field="hold"
        )
        loads = unsteady_loads(self.coefficients, seen)
        return vehicle, track, loads, speed

    def response(self, x, realisation=None, *, forward: bool = False):
        """Response vector (`OUTPUTS` order) at `x`: smooth and hard peaks of the exact 2 m
        moving-average ΔQ/Q and Y/Q [-] over all samples and wheels, the wheel track
        positions [m] of the hard peaks, `ok` (1.0/0.0), distance reached [m]."""
        vehicle, track, loads, speed = self.inputs(x, realisation)
        config = self.forward_config if forward else self.config
        traj = simulate(vehicle, track, speed, loads, config=config)
        # the exact 2 m moving averages of the paper study (running integrals of the
        # solve: no aliasing of the wheelset ringing at the twist; docs/metrics.md)
        m = metrics.run_metrics(traj, self.point.window, self.point.temperature)
        return jnp.stack(
            [
                m.smooth_peak_unloading_ratio,
                m.smooth_peak_flange_climb_ratio,
                m.peak_unloading_ratio,
                m.peak_flange_climb_ratio,
                jax.lax.stop_gradient(m.peak_unloading_at),
                jax.lax.stop_gradient(m.peak_flange_climb_at),
                traj.ok.astype(float),
                jax.lax.stop_gradient(traj.distance_reached),
            ]
        )


def sensitivity_problem(
    point: SensitivityPoint | None = None, parameters=DEFAULT_PARAMETERS
) -> SensitivityProblem:
    """Build the `SensitivityProblem` of `point` for `parameters` (names of `PARAMETERS`).

    Draws the turbulence realisation (seed `point.seed`, `wind_key(seed, U₀)` as in the
    paper study) and sizes all grids. Raises `ValueError` for an unknown or repeated
    parameter name or an operating point outside the layout's limits.
    """
    point = SensitivityPoint() if point is None else point
    names = tuple(parameters)
    if not names:
        raise ValueError("parameters must name at least one of: " + ", ".join(PARAMETERS))
    for n in names:
        if n not in PARAMETERS:
            raise ValueError(f"parameter {n!r} is unknown; allowed: {', '.join(PARAMETERS)}")
    if len(set(names)) != len(names):
        raise ValueError(f"parameters contain a repeated name: {names}")
    vehicle = _VEHICLES[point.vehicle]()
    coefficients = class365_leading_car()
    case = PAPER_CASES[point.case]
    v0, d0 = point.reference_speed, point.reference_deficiency
    cant = float(balance_cant(float(case.radius), v0)) - d0
    check_range("applied cant G V²/(g R) − D at the point", cant, "m", low=0.0, high=0.2)
    half = float(vehicle.bogie_semi_spacing + vehicle.semi_wheelbase)
    start = point.lead_in + point.transition + 5.0 + half
    twist_at = start + half + point.before
    end = twist_at + half + point.after
    n = int(math.floor((end - start) / point.output_spacing + 1e-9))
    end = start + n * point.output_spacing
    track_length = end + half + 5.0
    car_length = float(coefficients.car_length)
    nose_start = start + 0.5 * car_length
    min_speed = (1.0 - point.speed_margin) * v0
    max_duration = (end - start) / min_speed
    n_load_times = int(math.ceil(max_duration / point.loads_dt)) + 2
    field_duration = (n_load_times - 1) * point.loads_dt + point.wind_dt
    lo = nose_start - car_length - point.wind_spacing
    hi = nose_start + (end - start) + point.wind_spacing
    positions = lo + point.wind_spacing * np.arange(
        int(math.ceil((hi - lo) / point.wind_spacing)) + 1
    )
    field = simulate_field(
        wind_key(point.seed, point.mean_wind),
        positions,
        field_duration,
        point.wind_dt,
        point.mean_wind,
        max_frequency=point.max_frequency,
    )
    base = {
        "mean_wind": float(point.mean_wind),
        "twist_slope": 1.0 / float(point.twist_ratio),
        "speed": v0,
        "cant_deficiency": d0,
    }
    base.update({k: _vehicle_value(vehicle, k) for k in DEFAULT_PARAMETERS[4:]})
    steps = int(math.ceil(max_duration / point.step)) + 10
    config = SimulationConfig(
        constant_step=point.step,
        output_spacing=point.output_spacing,
        start=start,
        end=end,
        load_ramp=0.0,
        max_steps=steps,
        min_speed=min_speed,
    )
    return SensitivityProblem(
        point=point,
        names=names,
        base=tuple(base[k] for k in DEFAULT_PARAMETERS),
        vehicle=vehicle,
        coefficients=coefficients,
        realisation=jnp.asarray(field.u) / point.mean_wind,
        field_positions=jnp.asarray(field.positions),
        field_times=jnp.asarray(field.times),
        start=start,
        end=end,
        twist_at=twist_at,
        track_length=track_length,
        nose_start=nose_start,
        n_load_times=n_load_times,
        config=config,
        forward_config=dataclasses.replace(config, adjoint="forward"),
    )


def realisation(problem: SensitivityProblem, seed: int):
    """Normalised realisation `u₀/U₀` (n_p, n_t) of `seed` on the problem's field grid."""
    pt = problem.point
    times = np.asarray(problem.field_times)
    field = simulate_field(
        wind_key(int(seed), pt.mean_wind),
        np.asarray(problem.field_positions),
        float(times[-1]),
        pt.wind_dt,
        pt.mean_wind,
        max_frequency=pt.max_frequency,
    )
    return jnp.asarray(field.u) / pt.mean_wind


# --- compiled kernels (one compile per problem structure, reused for every call) ----------


@eqx.filter_jit
def _response(problem, x, r):
    return problem.response(x, r)


@eqx.filter_jit
def _jvp(problem, x, r, tangent):
    """Response and its directional derivative along `tangent` (forward mode)."""
    return jax.jvp(lambda y: problem.response(y, r, forward=True), (x,), (tangent,))


@eqx.filter_jit
def _vjp(problem, x, r, cotangent):
    """Response and the gradient of `cotangent · response` (reverse mode)."""
    out, pullback = jax.vjp(lambda y: problem.response(y, r), x)
    return out, pullback(cotangent)[0]


class Evaluator:
    """Response values and gradients of a `SensitivityProblem` with the compiled kernels.

    `mode="reverse"`: gradients by `jax.vjp` (one backward pass per differentiated output,
    all parameters at once), values by the primal kernel. `mode="forward"`: derivatives by
    `jax.jvp` (one pass per parameter, both outputs at once) and values by the same jvp
    kernel with a zero tangent, so a single compile serves everything (the tests' choice:
    forward mode compiles several times faster than reverse mode on CPU).
    """

    def __init__(self, problem: SensitivityProblem, mode: str = "reverse"):
        if mode not in ("reverse", "forward"):
            raise ValueError(f"mode = {mode!r}; allowed: 'reverse', 'forward'")
        self.problem, self.mode = problem, mode
        self.calls = 0

    def value(self, x, r=None) -> np.ndarray:
        r = self.problem.realisation if r is None else r
        x = jnp.asarray(x, dtype=float)
        self.calls += 1
        if self.mode == "forward":
            out, _ = _jvp(self.problem, x, r, jnp.zeros_like(x))
        else:
            out = _response(self.problem, x, r)
        return np.asarray(out)

    def gradients(self, x, r=None, which=None) -> tuple[np.ndarray, np.ndarray]:
        """`(response, G)`: G (2, len(x)) gradients of the smooth ΔQ/Q and Y/Q peaks.

        `which` (forward mode only): indices of the parameters to differentiate (one jvp
        each); the other columns are NaN. Reverse mode always gives all columns.
        """
        r = self.problem.realisation if r is None else r
        x = jnp.asarray(x, dtype=float)
        k = x.shape[0]
        grads = np.zeros((2, k))
        if self.mode == "forward":
            which = range(k) if which is None else which
            grads[:] = np.nan
            for i in which:
                out, dot = _jvp(self.problem, x, r, jnp.zeros(k).at[i].set(1.0))
                self.calls += 1
                grads[:, i] = np.asarray(dot)[:2]
        else:
            for j in range(2):
                ct = jnp.zeros(len(OUTPUTS)).at[j].set(1.0)
                out, g = _vjp(self.problem, x, r, ct)
                self.calls += 1
                grads[j] = np.asarray(g)
        return np.asarray(out), grads


def fd_points(x0, i: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """`(x0 + h e_i, x0 − h e_i)`, the two runs of a central difference."""
    up, down = np.array(x0, dtype=float), np.array(x0, dtype=float)
    up[i] += h
    down[i] -= h
    return up, down


def fd_quotient(f_up, f_down, h: float, *, what: str) -> np.ndarray:
    """`(f_up − f_down) / 2h` of the two differentiated outputs (2,) from two responses;
    `RuntimeError` naming `what` if either run failed."""
    if f_up[OUTPUTS.index("ok")] != 1.0 or f_down[OUTPUTS.index("ok")] != 1.0:
        raise RuntimeError(f"a finite-difference run for {what} failed")
    return (f_up[:2] - f_down[:2]) / (2.0 * h)


def central_difference(ev: "Evaluator", x0, i: int, h: float, *, what: str) -> np.ndarray:
    """`(f(x0 + h e_i) − f(x0 − h e_i)) / 2h` of the two differentiated outputs (2,) with the
    evaluator's compiled kernel; `RuntimeError` naming `what` if either run fails."""
    up, down = fd_points(x0, i, h)
    return fd_quotient(ev.value(up), ev.value(down), h, what=what)


def _evaluation(payload):
    """One unit of `sensitivity_study`: `(problem, mode, kind, x)` → `ev.gradients(x)`
    (`kind = "gradients"`) or `ev.value(x)` (`"value"`) of an `Evaluator(problem, mode)`."""
    problem, mode, kind, x = payload
    ev = Evaluator(problem, mode)
    return ev.gradients(x) if kind == "gradients" else ev.value(x)


#: Relative central-difference steps `h = r·|x|` (docs/sensitivity.md), 1e-6 for every
#: parameter. The step ladder at the default (paper) point (`fd_ladder`, 2026-12-16) showed
#: the smooth peak ΔQ/Q to be smooth but very strongly curved there (leading wheelset on
#: its flange): central differences reach the autodiff value only for r ≲ 3e-6 (relative
#: error 0.18 at r = 1e-4, 1.6e-4 at 3e-6, 6e-6 at 1e-6 for the twist slope), so r = 1e-4
#: measured the curvature, not the derivative. The round-off `ε_f/(r·|elasticity|)`
#: (ε_f ≈ 1e-12, fixed-step solve) stays ≤ 1e-3 at r = 1e-6 for elasticities ≥ 1e-3. The
#: speed also moves every output time `(s − start)/V` and wind sample position across the
#: solver's dense-output steps and the field's 20 m cells (kinks, O(r) error): 1e-6 as well.
RELATIVE_STEPS = {name: 1e-6 for name in PARAMETERS}


def default_relative_steps(names) -> dict:
    """Relative FD steps for `names` (`RELATIVE_STEPS`)."""
    return {n: RELATIVE_STEPS[n] for n in names}


class SensitivityResult(eqx.Module):
    """Outcome of `sensitivity_study` (NumPy arrays, concrete).

    **Fields**: `names`, `units` (tuples); `values` (k,) parameter values; `response`
    (len(OUTPUTS),) at the point; `gradient`, `finite_difference`, `relative_error`,
    `elasticity` (2, k) for rows (smooth ΔQ/Q, smooth Y/Q); `steps` (k,) absolute FD steps;
    `mode`; `timings` dict [s]; `point` (`SensitivityPoint`).
    """

    names: tuple
    units: tuple
    values: Any
    response: Any
    gradient: Any
    finite_difference: Any
    relative_error: Any
    elasticity: Any
    steps: Any
    mode: str
    timings: dict
    point: SensitivityPoint

    def output_row(self, output: str) -> int:
        """Row of `gradient`/`elasticity` of `output` (`"unloading"`, `"flange_climb"`)."""
        if output not in DIFFERENTIATED:
            raise ValueError(f"output = {output!r}; allowed: {', '.join(DIFFERENTIATED)}")
        return DIFFERENTIATED[output]

    def ranked(self, output: str) -> list[int]:
        """Parameter indices by decreasing |elasticity| of `output` (`ranking`)."""
        return ranking(self.elasticity[self.output_row(output)])

    def summary(self) -> dict:
        """JSON-ready summary: point, smooth and hard peaks, temperature, rankings."""
        resp = dict(zip(OUTPUTS, (float(v) for v in self.response), strict=True))
        return {
            "point": self.point.attrs(),
            "response": resp,
            "temperature": self.point.temperature,
            "mode": self.mode,
            "fd_steps": dict(zip(self.names, (float(s) for s in self.steps), strict=True)),
            "timings_s": self.timings,
            "ranking_unloading": [self.names[i] for i in ranking(self.elasticity[0])],
            "ranking_flange_climb": [self.names[i] for i in ranking(self.elasticity[1])],
        }


def sensitivity_study(
    problem: SensitivityProblem,
    *,
    mode: str = "reverse",
    relative_steps: dict | None = None,
    progress=None,
    workers: int = 1,
) -> SensitivityResult:
    """Gradients of the smooth ΔQ/Q and Y/Q peaks at the point, checked by central FD.

    **Arguments**: `problem` (`sensitivity_problem`); `mode` `"reverse"` | `"forward"`
    (see `Evaluator`); `relative_steps` {name: r}: FD step `h = r·|x|` (default 1e-6 each,
    `default_relative_steps`); `progress` callable for one-line status messages (if it
    counts, also the evaluations done: `cwjax.studies._progress`); `workers`
    processes sharing the gradient evaluation and the 2k FD runs (1: all in this process,
    the gradient first; `cwjax.studies._pool`). Every evaluation is a pure function of `x`
    with the same compiled kernels, so the result does not depend on `workers` (bit for
    bit; the worker that takes the gradient compiles its kernel while another compiles
    the FD kernel).

    **Returns** `SensitivityResult`. Raises `ValueError` for bad steps and
    `RuntimeError` if the run at the point fails (a gradient of a failed run means nothing).
    """
    from ._pool import Workers, check_workers
    from ._progress import count

    workers = check_workers(workers)
    say = progress or (lambda msg: None)
    names = problem.names
    steps_rel = default_relative_steps(names)
    steps_rel.update(relative_steps or {})
    for n, r in steps_rel.items():
        if n not in names:
            raise ValueError(f"relative_steps names {n!r}, not one of the parameters {names}")
        check_range(f"relative step of {n}", r, "", low=1e-8, high=0.1)
    if mode not in ("reverse", "forward"):
        raise ValueError(f"mode = {mode!r}; allowed: 'reverse', 'forward'")
    x0 = problem.x0
    k = len(names)
    h = np.array([steps_rel[n] * abs(x0[i]) for i, n in enumerate(names)])
    for i, n in enumerate(names):
        if h[i] == 0.0:
            raise ValueError(f"{n} = 0 at the point: a relative FD step is undefined")
    points = [p for i in range(k) for p in fd_points(x0, i, h[i])]
    payloads = [(problem, mode, "gradients", x0)]
    payloads += [(problem, mode, "value", p) for p in points]
    labels = [f"{mode}-mode gradient at the point"]
    labels += [f"FD run {n} {sign}h" for n in names for sign in ("+", "−")]
    timings = {}
    t0 = time.perf_counter()
    enable_compile_cache()

    def check_point(resp, grads):
        timings["gradient_first_call"] = time.perf_counter() - t0
        if resp[OUTPUTS.index("ok")] != 1.0:
            raise RuntimeError(
                f"the run at the operating point failed at "
                f"{resp[OUTPUTS.index('distance_reached')]:g} m; no sensitivities"
            )
        say(f"{mode}-mode gradients in {timings['gradient_first_call']:.1f} s (incl. compile)")

    done = [0]

    def evaluated(i, res):
        done[0] += 1
        count(progress, done[0], len(payloads), "gradient + FD runs")

    count(progress, 0, len(payloads), "gradient + FD runs")
    with Workers(workers) as pool:
        if pool.n == 1:  # the gradient first: a failed point stops before any FD run
            resp, grads = pool.map(_evaluation, payloads[:1], labels[:1], on_result=evaluated)[0]
            check_point(resp, grads)
            t_fd = time.perf_counter()
            values = pool.map(_evaluation, payloads[1:], labels[1:], on_result=evaluated)
        else:
            t_fd = t0
            out = pool.map(_evaluation, payloads, labels, on_result=evaluated)
            resp, grads = out[0]
            check_point(resp, grads)
            values = out[1:]
    fd = np.zeros((2, k))
    for i, n in enumerate(names):
        fd[:, i] = fd_quotient(values[2 * i], values[2 * i + 1], h[i], what=n)
        say(f"FD {n}: {fd[0, i]:.6e} (autodiff {grads[0, i]:.6e})")
    timings["finite_differences"] = time.perf_counter() - t_fd
    if pool.n > 1:
        timings["workers"] = pool.n
    rel = np.array([[relative_error(grads[j, i], fd[j, i]) for i in range(k)] for j in range(2)])
    elasticity = grads * x0[None, :] / resp[:2, None]
    return SensitivityResult(
        names=names,
        units=problem.units,
        values=x0,
        response=resp,
        gradient=grads,
        finite_difference=fd,
        relative_error=rel,
        elasticity=elasticity,
        steps=h,
        mode=mode,
        timings=timings,
        point=problem.point,
    )
