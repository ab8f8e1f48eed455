"""Sensitivities of the derailment peaks by automatic differentiation (issue 7 §2), as a
gradient over a partition of `RunParams` (issue 13).

At one operating point (`SensitivityPoint`: a paper case, a short section of curve around
a `+1:N` twist, a turbulent cross wind of one seed) the smooth peaks of the exact 2 m
moving-average ΔQ/Q and Y/Q (`cwjax.metrics.run_metrics`, temperature `T`) are
differentiated with respect to the leaves of the point's `RunParams` that the study varies
(`LEAVES`: `mean_wind`, `twist_slope`, `speed`, `cant_deficiency`, `vehicle.car_mass`,
`vehicle.primary.stiffness`, …): `eqx.partition` splits the params into the selected
leaves and the rest, and `eqx.filter_value_and_grad` (reverse mode, diffrax
`RecursiveCheckpointAdjoint`) or `jax.jvp` (forward mode, diffrax `ForwardMode`) runs
through the pipeline's steps — `cwjax.pipeline.aero_loads` → `run_on_loads` (track,
`simulate`, `run_metrics`). Every gradient is checked against a central finite difference
of the same compiled function on the same partition (`shifted`: `RunParams.replace`).

**Static grids, traced speed.** The `RunSpec` of the point (`SensitivityPoint.spec`) fixes
the output grid `start, start + Δs, …, end` and a load grid that covers the run at the
lowest speed `(1 − speed_margin) V₀`; the speed only enters as a traced leaf (output
times, train position in the wind, relative wind and yaw, the applied cant
`E = G V²/(g R) − D`, kinematics). A constant solver step makes the discrete solution a
smooth function of the leaves: the autodiff gradient is the exact derivative of what is
computed, and central differences converge to it as O(h²).

**Mean wind.** The realisation is drawn once at the reference mean wind `U₀` (Kaimal,
Davenport, Deodatis: `cwjax.wind.simulate_field`, key `wind_key(seed, U₀)` = the point's
`RunParams.key`) and stored normalised, `r(x, t) = u₀(x, t)/U₀`; the wind at the leaf
`mean_wind = U` is `U · r(x, t)` (`SensitivityProblem.field`): the turbulence scales with
the mean (fixed intensity, Kaimal `σ_u ∝ U`) with its time structure frozen. So `∂/∂U` is
the derivative *at a fixed normalised turbulence realisation*, not that of
`cwjax.pipeline.wind_field` (which re-synthesises the field at each U).

**Monte Carlo exceedance** of the smooth peak and its gradient: `cwjax.studies._exceedance`.
The point and the parameter table: `cwjax.pipeline._sensitivity_point`; the files (CSV rows,
JSON, Dataset, tornado): `cwjax.report.write_sensitivity`.
"""

from __future__ import annotations

import time

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range
from .._types import Array, Float
from ..parallel import Workers, check_workers, count, enable_compile_cache
from ..pipeline import SENSITIVITY_DEFAULT_PARAMETERS as DEFAULT_PARAMETERS
from ..pipeline import SENSITIVITY_LEAVES as LEAVES
from ..pipeline import SENSITIVITY_PARAMETERS as PARAMETERS
from ..pipeline import RunParams, RunSpec, SensitivityPoint, aero_loads, run_on_loads, wind_key
from ..pipeline import sensitivity_leaf as leaf
from ..solve import strongly_typed
from ..wind import WindField, simulate_field

__all__ = [
    "OUTPUTS",
    "SensitivityProblem",
    "SensitivityResult",
    "sensitivity_problem",
    "sensitivity_study",
    "relative_error",
]

#: Components of `SensitivityProblem.response` (the first two are differentiated).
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


# --- the partition of RunParams ----------------------------------------------------------


def selection(params: RunParams, names) -> RunParams:
    """The filter of `eqx.partition`: `True` at the leaves of `names` (`LEAVES`)."""
    paths = sorted({LEAVES[n][0] for n in names})
    spec = jax.tree.map(lambda _: False, params)
    return eqx.tree_at(lambda p: [leaf(q)(p) for q in paths], spec, replace=[True] * len(paths))


def component(tree, name: str) -> float:
    """The value of parameter `name` in `tree` (a `RunParams`, its gradient or tangent)."""
    path, i = LEAVES[name]
    x = np.asarray(leaf(path)(tree))
    return float(x if i is None else x[i])


def shifted(params: RunParams, name: str, h: float) -> RunParams:
    """`params` with parameter `name` moved by `h` (its unit), via `RunParams.replace`."""
    path, i = LEAVES[name]
    top, _, rest = path.partition(".")
    x = leaf(path)(params)
    new = x + h if i is None else x.at[i].add(h)
    if not rest:
        return params.replace(**{top: new})
    return params.replace(**{top: eqx.tree_at(leaf(rest), getattr(params, top), new)})


def tangent(diff, name: str):
    """A tangent of the selected leaves `diff`: 1 at parameter `name`, 0 elsewhere."""
    path, i = LEAVES[name]
    zero = jax.tree.map(jnp.zeros_like, diff)
    one = leaf(path)(zero)
    return eqx.tree_at(leaf(path), zero, one + 1.0 if i is None else one.at[i].set(1.0))


#: Differentiated outputs: name → row of `SensitivityResult.gradient` (and `elasticity`).
DIFFERENTIATED = {"unloading": 0, "flange_climb": 1}


def ranking(elasticity) -> list[int]:
    """Indices by decreasing |elasticity| (ties keep the input order)."""
    e = np.abs(np.asarray(elasticity, dtype=float))
    return [int(i) for i in np.argsort(-e, kind="stable")]


# --- the problem ---------------------------------------------------------------------------


class SensitivityProblem(eqx.Module):
    """A sensitivity run (build it with `sensitivity_problem`).

    **Fields**
    - `point` (`SensitivityPoint`), `names` (tuple of `PARAMETERS` names): static.
    - `spec`, `forward_spec` (`RunSpec`, static): the point's run, reverse-mode and
      forward-mode adjoint.
    - `params` (`RunParams`): the leaves at the point.
    - `realisation` (n_p, n_t) [-]: normalised wind `u₀/U₀` on `field_positions` (n_p,)
      [m] × `field_times` (n_t,) [s].
    """

    point: SensitivityPoint = eqx.field(static=True)
    names: tuple = eqx.field(static=True)
    spec: RunSpec = eqx.field(static=True)
    forward_spec: RunSpec = eqx.field(static=True)
    params: RunParams
    realisation: Float[Array, "n_p n_t"]
    field_positions: Float[Array, " n_p"]
    field_times: Float[Array, " n_t"]

    @property
    def values(self) -> np.ndarray:
        """(k,) the parameters' values at the point, in the order of `names`."""
        return np.array([component(self.params, n) for n in self.names])

    @property
    def units(self) -> tuple:
        return tuple(PARAMETERS[n][0] for n in self.names)

    @property
    def filter(self) -> RunParams:
        """The partition of `params` into the varied leaves (`True`) and the rest."""
        return selection(self.params, self.names)

    def field(self, mean_wind, realisation=None) -> WindField:
        """The turbulent field `U · r(x, t)` at mean wind `U` (module docstring)."""
        r = self.realisation if realisation is None else realisation
        return WindField(self.field_positions, self.field_times, mean_wind * r, mean_wind)

    def response(self, params: RunParams, realisation=None, *, forward: bool = False):
        """Response (`OUTPUTS` order) of `params`: smooth and hard peaks of ΔQ/Q and Y/Q [-]
        over all samples and wheels, the wheel positions [m] of the hard peaks, `ok`
        (1.0/0.0), distance reached [m]; the pipeline's loads → track → solve → metrics."""
        spec = self.forward_spec if forward else self.spec
        loads = aero_loads(spec, params, self.field(params.mean_wind, realisation))
        m = run_on_loads(spec, params, loads)
        at = jax.lax.stop_gradient((m.peak_unloading_at, m.peak_flange_climb_at))
        peaks = (m.smooth_peak_unloading_ratio, m.smooth_peak_flange_climb_ratio)
        peaks += (m.peak_unloading_ratio, m.peak_flange_climb_ratio)
        done = (m.ok.astype(float), jax.lax.stop_gradient(m.distance_reached))
        return jnp.stack([*peaks, *at, *done])


def sensitivity_problem(
    point: SensitivityPoint | None = None, parameters=DEFAULT_PARAMETERS
) -> SensitivityProblem:
    """The `SensitivityProblem` of `point` for `parameters` (names of `PARAMETERS`): its
    spec and params (`SensitivityPoint.spec`, `.params`) and the realisation of
    `point.seed` at U₀. `ValueError` for an unknown or repeated name or a point outside
    the layout's limits (before anything is compiled)."""
    point = SensitivityPoint() if point is None else point
    names = tuple(parameters)
    if not names:
        raise ValueError("parameters must name at least one of: " + ", ".join(PARAMETERS))
    for n in names:
        if n not in PARAMETERS:
            raise ValueError(f"parameter {n!r} is unknown; allowed: {', '.join(PARAMETERS)}")
    if len(set(names)) != len(names):
        raise ValueError(f"parameters contain a repeated name: {names}")
    params = point.params()
    spec = point.spec(params)
    positions = point.field_positions(spec)
    field = _draw(point, positions, spec.field_duration, point.seed)
    return SensitivityProblem(
        point=point,
        names=names,
        spec=spec,
        forward_spec=point.spec(params, adjoint="forward"),
        params=params,
        realisation=jnp.asarray(field.u) / point.mean_wind,
        field_positions=jnp.asarray(field.positions),
        field_times=jnp.asarray(field.times),
    )


def _draw(point: SensitivityPoint, positions, duration: float, seed: int) -> WindField:
    """The field of `seed` at U₀ (`wind_key(seed, U₀)`, as the paper study)."""
    return simulate_field(
        wind_key(int(seed), point.mean_wind),
        np.asarray(positions),
        duration,
        point.wind_dt,
        point.mean_wind,
        max_frequency=point.max_frequency,
    )


def realisation(problem: SensitivityProblem, seed: int):
    """Normalised realisation `u₀/U₀` (n_p, n_t) of `seed` on the problem's field grid."""
    pt = problem.point
    field = _draw(pt, problem.field_positions, float(problem.field_times[-1]), seed)
    return jnp.asarray(field.u) / pt.mean_wind


# --- compiled kernels (one compile per problem structure, reused for every call) ----------


@eqx.filter_jit
def _response(problem, params, r):
    return problem.response(params, r)


@eqx.filter_jit
def _jvp(problem, diff, rest, r, tangent):
    """Response and its directional derivative along `tangent` (forward mode)."""
    return jax.jvp(
        lambda d: problem.response(eqx.combine(d, rest), r, forward=True), (diff,), (tangent,)
    )


@eqx.filter_jit
def _grad(problem, diff, rest, r, weights):
    """Response and the gradient of `weights · (smooth ΔQ/Q, smooth Y/Q)` w.r.t. `diff`."""

    def loss(d):
        out = problem.response(eqx.combine(d, rest), r)
        return jnp.dot(weights, out[:2]), out

    (_, out), grads = eqx.filter_value_and_grad(loss, has_aux=True)(diff)
    return out, grads


class Evaluator:
    """Response values and gradients of a `SensitivityProblem` with the compiled kernels.

    `mode="reverse"`: gradients by `eqx.filter_value_and_grad` over the selected leaves
    (one backward pass per differentiated output, all parameters at once), values by the
    primal kernel. `mode="forward"`: derivatives by `jax.jvp` (one pass per parameter,
    both outputs at once) and values by the same kernel with a zero tangent, so one
    compile serves everything (the tests' choice: it compiles several times faster on CPU).
    """

    def __init__(self, problem: SensitivityProblem, mode: str = "reverse"):
        if mode not in ("reverse", "forward"):
            raise ValueError(f"mode = {mode!r}; allowed: 'reverse', 'forward'")
        self.problem, self.mode = problem, mode

    def _split(self, params, r):
        params = self.problem.params if params is None else params
        r = self.problem.realisation if r is None else r
        # strongly typed: the presets' weakly typed leaves and the FD runs' shifted ones
        # (`x + np.float64(h)`) must not give the kernels new signatures (one compile)
        return (*eqx.partition(strongly_typed(params), self.problem.filter), r)

    def value(self, params=None, r=None) -> np.ndarray:
        """Response (`OUTPUTS`) of `params` (default the point's) and realisation `r`."""
        diff, rest, r = self._split(params, r)
        if self.mode == "forward":
            out, _ = _jvp(self.problem, diff, rest, r, jax.tree.map(jnp.zeros_like, diff))
        else:
            out = _response(self.problem, eqx.combine(diff, rest), r)
        return np.asarray(out)

    def gradients(self, params=None, r=None, which=None) -> tuple[np.ndarray, np.ndarray]:
        """`(response, G)`: G (2, k) gradients of the smooth ΔQ/Q and Y/Q peaks with
        respect to the problem's `names`. `which` (forward mode only): indices into `names`
        to differentiate (one jvp each); the other columns are NaN."""
        diff, rest, r = self._split(params, r)
        names = self.problem.names
        grads = np.full((2, len(names)), np.nan)
        if self.mode == "forward":
            for i in range(len(names)) if which is None else which:
                out, dot = _jvp(self.problem, diff, rest, r, tangent(diff, names[i]))
                grads[:, i] = np.asarray(dot)[:2]
        else:
            for j in range(2):
                out, g = _grad(self.problem, diff, rest, r, jnp.zeros(2).at[j].set(1.0))
                grads[j] = [component(g, n) for n in names]
        return np.asarray(out), grads


def fd_quotient(f_up, f_down, h: float, *, what: str) -> np.ndarray:
    """`(f_up − f_down) / 2h` of the two differentiated outputs (2,) from two responses;
    `RuntimeError` naming `what` if either run failed."""
    if f_up[OUTPUTS.index("ok")] != 1.0 or f_down[OUTPUTS.index("ok")] != 1.0:
        raise RuntimeError(f"a finite-difference run for {what} failed")
    return (f_up[:2] - f_down[:2]) / (2.0 * h)


def central_difference(ev: Evaluator, name: str, h: float, *, what: str) -> np.ndarray:
    """`(f(p + h e) − f(p − h e)) / 2h` of the two differentiated outputs (2,) at the point,
    `e` the leaf of `name` (`shifted`), with the evaluator's compiled kernel."""
    p = ev.problem.params
    return fd_quotient(ev.value(shifted(p, name, h)), ev.value(shifted(p, name, -h)), h, what=what)


def _evaluation(payload):
    """One unit of `sensitivity_study`: `(problem, mode, kind, params)` → `gradients`
    (`kind = "gradients"`) or `value` of an `Evaluator(problem, mode)`."""
    problem, mode, kind, params = payload
    ev = Evaluator(problem, mode)
    return ev.gradients(params) if kind == "gradients" else ev.value(params)


#: Relative central-difference steps `h = r·|x|` (docs/sensitivity.md), 1e-6 for every
#: parameter: at the default (paper) point the smooth peak ΔQ/Q is smooth but strongly
#: curved (leading wheelset on its flange), so larger steps measure the curvature; the
#: round-off `ε_f/(r·|elasticity|)` (ε_f ≈ 1e-12, fixed-step solve) stays ≤ 1e-3 at 1e-6
#: for elasticities ≥ 1e-3; the speed also moves every output time and wind sample across
#: the solver's dense-output steps and the field's 20 m cells (kinks, O(r) error).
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
    values: Float[np.ndarray, " k"]
    response: Float[np.ndarray, " n_out"]
    gradient: Float[np.ndarray, "2 k"]
    finite_difference: Float[np.ndarray, "2 k"]
    relative_error: Float[np.ndarray, "2 k"]
    elasticity: Float[np.ndarray, "2 k"]
    steps: Float[np.ndarray, " k"]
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
    (`Evaluator`); `relative_steps` {name: r}: FD step `h = r·|x|` (default 1e-6 each);
    `progress` callable for one-line status messages (`cwjax.parallel.count`);
    `workers` processes sharing the gradient and the 2k FD runs (1: all here, the gradient
    first; `cwjax.parallel.Workers`). Every evaluation is a pure function of its params with
    the same compiled kernels, so the result does not depend on `workers` (bit for bit).

    **Returns** `SensitivityResult`. `ValueError` for bad steps or mode, `RuntimeError` if
    the run at the point fails (a gradient of a failed run means nothing).
    """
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
    x0 = problem.values
    h = np.array([steps_rel[n] * abs(x0[i]) for i, n in enumerate(names)])
    for i, n in enumerate(names):
        if h[i] == 0.0:
            raise ValueError(f"{n} = 0 at the point: a relative FD step is undefined")
    p0 = problem.params
    payloads = [(problem, mode, "gradients", p0)]
    payloads += [
        (problem, mode, "value", shifted(p0, n, s * h[i]))
        for i, n in enumerate(names)
        for s in (1.0, -1.0)
    ]
    labels = [f"{mode}-mode gradient at the point"]
    labels += [f"FD run {n} {sign}h" for n in names for sign in ("+", "−")]
    timings = {}
    t0 = time.perf_counter()
    enable_compile_cache()

    def check_point(resp):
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
            check_point(resp)
            t_fd = time.perf_counter()
            values = pool.map(_evaluation, payloads[1:], labels[1:], on_result=evaluated)
        else:
            t_fd = t0
            out = pool.map(_evaluation, payloads, labels, on_result=evaluated)
            (resp, grads), values = out[0], out[1:]
            check_point(resp)
    fd = np.zeros((2, len(names)))
    for i, n in enumerate(names):
        fd[:, i] = fd_quotient(values[2 * i], values[2 * i + 1], h[i], what=n)
        say(f"FD {n}: {fd[0, i]:.6e} (autodiff {grads[0, i]:.6e})")
    timings["finite_differences"] = time.perf_counter() - t_fd
    if pool.n > 1:
        timings["workers"] = pool.n
    rel = np.vectorize(relative_error)(grads, fd)
    return SensitivityResult(
        names=names,
        units=problem.units,
        values=x0,
        response=resp,
        gradient=grads,
        finite_difference=fd,
        relative_error=rel,
        elasticity=grads * x0[None, :] / resp[:2, None],
        steps=h,
        mode=mode,
        timings=timings,
        point=problem.point,
    )
