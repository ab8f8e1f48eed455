"""The paper's study end to end: scenarios → winds → loads → one compiled run each → results.

`paper_study(options)` runs Baker et al.'s matrix (docs/method.md §4): the constant turbulent
cross wind for cases A, B, C × U = 0, 10, 15, 22 m/s × twists 1:126, 1:91 (24 runs) and the
sudden cross wind (shelter exit) for case A, 1:126, U = 0, 10, 15, 22 m/s, both twist signs
(8 runs). Every run is one call of the same jitted `run_one` (one compile per process for
the whole matrix), the runs spread over `workers` processes, longest first
(`cwjax.studies._pool`; on a CPU a `vmap` of the matrix bought ≈ 5 % over a loop and makes
every member wait for the slowest, issue 12). With several seeds the same compiled
function is called once per seed; `on_seed` gets the results so far after every seed, so
a caller can write them and nothing finished is lost if a later seed fails.

Randomness: the turbulence of every run comes from `wind_key(seed, U)` (`jax.random.fold_in`
of the seed and the mean wind), so a run's result never depends on the batch it is in.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range
from ..aero import class365_leading_car
from ..metrics import RunMetrics
from ..parallel import Heartbeat, Workers, check_workers, count, enable_compile_cache
from ..pipeline import (
    STUDY_SOLVERS,
    PaperLayout,
    RunParams,
    RunSpec,
    Scenario,
    check_study_solver,
    loads_at_distance,
    paper_scenarios,
    run,
    run_one,
    run_timing,
    scenario_loads,
    scenario_params,
    scenario_spec,
    scenario_track,
    settings_for,
    study_field,
)
from ..solve import SimulationConfig, failure_report
from ..vehicle import class365_like

__all__ = [
    "PaperOptions",
    "PaperResult",
    "paper_study",
    "paper_options",
    "prepare_runs",
    "peak_gradients",
]


class PaperOptions(eqx.Module):
    """What the paper study runs (static Python values; SI inside).

    **Fields**: `layout` (`PaperLayout`); `cases` (e.g. `("A", "B", "C")`); `winds` mean
    winds [m/s] of the constant-wind runs; `twists` ratios N (1:N); `sudden_winds` [m/s]
    (empty: no sudden runs); `sudden_case`, `sudden_twist`; `seeds` tuple of ints;
    `single_batch`: kept for old callers, no effect (every run is compiled once and run on
    its own since issue 12); `gradients`: also differentiate every run's peak ΔQ/Q with
    respect to its mean wind and twist slope (`peak_gradients`; about 3× the cost of the
    run, plus one compile per scenario kind and curve hand); `solver`: `SimulationConfig`
    fields of every run as `(name, value)` pairs (`paper_options(formulation=, solver=)`;
    empty: the `SimulationConfig` defaults).
    """

    layout: PaperLayout = eqx.field(static=True, default_factory=PaperLayout)
    cases: tuple = eqx.field(static=True, default=("A", "B", "C"))
    winds: tuple = eqx.field(static=True, default=(0.0, 10.0, 15.0, 22.0))
    twists: tuple = eqx.field(static=True, default=(126.0, 91.0))
    sudden_winds: tuple = eqx.field(static=True, default=(0.0, 10.0, 15.0, 22.0))
    sudden_case: str = eqx.field(static=True, default="A")
    sudden_twist: float = eqx.field(static=True, default=126.0)
    seeds: tuple = eqx.field(static=True, default=(0,))
    single_batch: bool = eqx.field(static=True, default=False)
    quick: bool = eqx.field(static=True, default=False)
    gradients: bool = eqx.field(static=True, default=False)
    solver: tuple = eqx.field(static=True, default=())

    @property
    def formulation(self) -> str:
        """The vehicle formulation of every run (`SimulationConfig.formulation`)."""
        return dict(self.solver).get("formulation", "reference")

    @property
    def solver_text(self) -> str:
        """The integrator of every run, e.g. `"bosh3, rtol 1e-05, atol 1e-07"` (the
        `SimulationConfig` defaults where `solver` does not set them)."""
        config = SimulationConfig(**dict(self.solver))
        name = config.solver if isinstance(config.solver, str) else type(config.solver).__name__
        return f"{name}, rtol {config.rtol:g}, atol {config.atol:g}"

    def scenarios(self, seed: int) -> list[Scenario]:
        return paper_scenarios(
            cases=self.cases,
            winds=self.winds,
            twists=self.twists,
            sudden_winds=self.sudden_winds,
            sudden_case=self.sudden_case,
            sudden_twist=self.sudden_twist,
            seed=seed,
        )


def paper_options(
    *,
    quick: bool = False,
    seeds: int = 1,
    seed: int = 0,
    gradients: bool = False,
    formulation: str = "reference",
    solver: str = "tsit5",
) -> PaperOptions:
    """Default options: the full study, or `quick` (cases A and C, U = 0 and 22 m/s, twist
    1:126, sudden wind at 22 m/s, on `PaperLayout.quick()`, one batch); `seeds` realisations
    starting at `seed` (seeds `seed, seed + 1, …`); `formulation` of the vehicle
    (`"reference"` | `"condensed"`, `SimulationConfig.formulation`); `solver` the
    integrator (`cwjax.pipeline.STUDY_SOLVERS`: `"tsit5"` at rtol 1e-6, the default, or
    `"bosh3"` at rtol 1e-5, ≈ 1.3× faster but not accurate enough on lifted-wheel runs:
    docs/performance.md §9)."""
    check_range("seeds", seeds, "", low=1, high=1000)
    check_range("seed", seed, "", low=0, high=2**31 - 1)
    SimulationConfig(formulation=formulation)  # refuses a bad name, before any compile
    check_study_solver(solver)
    solver = (() if formulation == "reference" else (("formulation", formulation),)) + (
        STUDY_SOLVERS[solver]
    )
    seed_list = tuple(range(int(seed), int(seed) + int(seeds)))
    if quick:
        return PaperOptions(
            layout=PaperLayout.quick(),
            cases=("A", "C"),
            winds=(0.0, 22.0),
            twists=(126.0,),
            sudden_winds=(22.0,),
            seeds=seed_list,
            single_batch=True,
            quick=True,
            gradients=gradients,
            solver=solver,
        )
    return PaperOptions(seeds=seed_list, gradients=gradients, solver=solver)


@dataclasses.dataclass
class PaperResult:
    """Results of `paper_study` (NumPy, concrete).

    **Attributes**: `options`; `scenarios` (list of `Scenario`, one per run, seeds
    concatenated); `metrics` (`RunMetrics` of NumPy arrays, leading axis = run);
    `side_force`, `roll_moment` (runs, n) [N, N m] aerodynamic loads at the body-centre
    distance grid; `failures` list of dicts (`run`, `label`, `case`, `distance_reached` [m],
    `reason`); `timings` dict [s] (`fields`, `loads`, `compile_and_solve` per batch, `total`);
    `timing` the `RunTiming` (start, end, grids); `track_model` text: rigid or compliant
    track (`vehicle.wheel_rail.track_stiffness`), echoed in report.md and paper.nc;
    `vehicle` the name of the vehicle (a `cwjax.vehicle.PRESETS` key, or the caller's
    `vehicle_name`), echoed there too.
    """

    options: PaperOptions
    scenarios: list
    metrics: RunMetrics
    side_force: np.ndarray
    roll_moment: np.ndarray
    failures: list
    timings: dict
    timing: object
    track_model: str = "rigid track (Hertz contact alone)"
    gradients: np.ndarray | None = None
    vehicle: str = "class365_like"

    @property
    def distance(self) -> np.ndarray:
        return np.asarray(self.metrics.distance[0])


def _track_model(vehicle, formulation: str = "reference") -> str:
    kt = vehicle.wheel_rail.track_stiffness
    if kt is None:
        text = "rigid track (Hertz contact alone)"
    else:
        text = f"compliant track, {float(kt) / 1e6:g} MN/m per wheel in series with the contact"
    if formulation == "condensed":
        text += "; condensed wheelset vertical/roll (quasi-static on the contact)"
    return text


def _to_numpy(tree):
    return jax.tree.map(np.asarray, tree)


def _duration(timing, scenario) -> float:
    """Simulated time [s] of a run (the longest runs are started first)."""
    return (timing.end - timing.start) / scenario.speed


GRADIENT_NAMES = ("mean_wind", "twist_slope")


@eqx.filter_jit
def _peak_gradient(spec: RunSpec, params: RunParams, x):
    def peak(x):
        q = params.replace(**dict(zip(GRADIENT_NAMES, x, strict=True)))
        return run(spec, q).peak_unloading_ratio

    return jax.grad(peak)(x)


def peak_gradients(spec: RunSpec, params: RunParams) -> np.ndarray:
    """(2,) d(peak ΔQ/Q)/d(mean wind) [1/(m/s)] and d(peak ΔQ/Q)/d(twist slope) [-] of one
    run by reverse-mode autodiff of `cwjax.run` — wind field, loads, track and solve — at
    the run's parameters (with the study's adaptive step: the derivative of the computed
    solution, step-size decisions included). The peak is the 2 m-mean maximum, so this is
    the derivative at the peak's sample and wheel. At U = 0 the field is masked to zero
    (`cwjax.pipeline.wind_field`), so d/dU is not defined there: NaN."""
    x = jnp.stack([params.mean_wind, params.twist_slope])
    g = np.array(jax.block_until_ready(_peak_gradient(spec, params, x)), dtype=float)
    if float(params.mean_wind) <= 0.0:
        g[0] = np.nan
    return g


def _paper_run(payload):
    """One run of the study (a unit of `Workers.map`): `(vehicle, track, loads, speed,
    settings, grad_job)` → `(RunMetrics as NumPy with a leading axis of 1, gradients)`;
    `grad_job` is `(spec, params)` for `peak_gradients`, or `None` (gradients `None`)."""
    vehicle, track, loads, speed, settings, grad_job = payload
    out = jax.block_until_ready(run_one(vehicle, track, loads, speed, settings))
    out = jax.tree.map(lambda x: np.asarray(x)[None], out)
    grads = None
    if grad_job is not None:
        grads = peak_gradients(*grad_job) if bool(out.ok[0]) else np.full(2, np.nan)
    return out, grads


def _concat(results: list[RunMetrics]) -> RunMetrics:
    return jax.tree.map(lambda *xs: np.concatenate(xs, axis=0), *results)


def prepare_runs(options, scenarios, timing, coefficients, *, seed: int, progress=None):
    """Tracks and `AeroLoads` of `scenarios` (one turbulent field per mean wind, shared by
    every run at that wind). **Returns** `(tracks, loads, fields_s, loads_s)`, the lists in
    the order of `scenarios` and the wall times [s] of the two stages."""
    say = progress or (lambda msg: None)
    layout = options.layout
    t0 = time.perf_counter()
    fields = {}
    for u in sorted({s.mean_wind for s in scenarios}):
        say(f"seed {seed}: turbulent field U = {u:g} m/s")
        fields[u] = study_field(layout, timing, seed, u)
    jax.block_until_ready([f.u for f in fields.values() if f is not None])
    t_fields = time.perf_counter() - t0
    t0 = time.perf_counter()
    say(f"seed {seed}: aerodynamic loads for {len(scenarios)} runs")
    loads = [
        scenario_loads(s, layout, timing, fields[s.mean_wind], coefficients) for s in scenarios
    ]
    tracks = [scenario_track(s, layout) for s in scenarios]
    jax.block_until_ready([lo.side_force for lo in loads])
    return tracks, loads, t_fields, time.perf_counter() - t0


def paper_study(
    options: PaperOptions | None = None,
    *,
    vehicle=None,
    coefficients=None,
    progress: Callable[[str], None] | None = None,
    on_seed: Callable[[PaperResult], None] | None = None,
    workers: int = 1,
    vehicle_name: str | None = None,
) -> PaperResult:
    """Run the paper study (module docstring) and return a `PaperResult`.

    **Arguments**: `options` (`paper_options()` by default); `vehicle` (default
    `cwjax.vehicle.class365_like()`); `vehicle_name` its name in the report and paper.nc
    (default `"class365_like"` without a `vehicle`, else `"vehicle given by the caller"`);
    `coefficients` (default
    `cwjax.aero.class365_leading_car()`); `progress` callable receiving one-line status
    messages (one that also counts gets the runs done and a heartbeat during the solves:
    `cwjax.studies._progress`); `on_seed` called with the accumulated `PaperResult` after
    every seed; `workers` processes to spread the runs over (1: all in this process;
    `cwjax.studies._pool`). Every run is its own unit (one jitted `run_one`, longest runs
    first), so its result depends on nothing else — not on the other runs, the order or
    the number of workers (bit for bit, tested).

    A run at U = 0 has no turbulence, so its result is the same for every seed: after the
    first seed those runs are copied from it, not solved again (a quarter of the runs of
    every further seed of the default matrix; tested against solving them).

    Failed runs do not abort the study: they are listed in `PaperResult.failures` (run,
    case, distance reached, reason) and their peaks are NaN (computed tables must not
    pretend a failed run is fine).
    """
    options = paper_options() if options is None else options
    workers = check_workers(workers)
    if vehicle_name is None:
        vehicle_name = "class365_like" if vehicle is None else "vehicle given by the caller"
    vehicle = class365_like() if vehicle is None else vehicle
    coefficients = class365_leading_car() if coefficients is None else coefficients
    say = progress or (lambda msg: None)
    layout = options.layout
    t_start = time.perf_counter()
    first = options.scenarios(options.seeds[0])
    timing = run_timing(layout, vehicle, coefficients, first)
    settings = settings_for(timing, layout, **dict(options.solver))
    n_runs = len(first)
    total_runs = n_runs * len(options.seeds)
    say(
        f"paper study: {n_runs} runs per seed × {len(options.seeds)} seed(s), track "
        f"{layout.length:g} m, run {timing.start:g}–{timing.end:g} m, slowest run "
        f"{timing.max_duration:.1f} s simulated"
    )
    timings: dict = {"fields": 0.0, "loads": 0.0, "batches": []}
    all_scen, all_metrics, all_side, all_roll, failures = [], [], [], [], []
    all_grads: list = []
    result = None
    first_outs = first_grads = None  # the first seed's runs: its U = 0 runs serve every seed
    enable_compile_cache()
    with Workers(workers) as pool:
        for seed in options.seeds:
            scenarios = options.scenarios(seed)
            tracks, loads, t_fields, t_loads = prepare_runs(
                options, scenarios, timing, coefficients, seed=seed, progress=say
            )
            timings["fields"] += t_fields
            timings["loads"] += t_loads
            # A run at U = 0 has no turbulence: its result is the same for every seed (bit for
            # bit), so after the first seed it is copied, not solved again.
            todo = [i for i, s in enumerate(scenarios) if first_outs is None or s.mean_wind > 0.0]
            order = sorted(range(len(todo)), key=lambda j: -_duration(timing, scenarios[todo[j]]))
            seed_metrics: list = [None] * len(scenarios)
            t0 = time.perf_counter()
            done = [len(scenarios) - len(todo)]
            before = len(all_scen)  # runs of the earlier seeds
            count(progress, before + done[0], total_runs, "paper runs")

            def finished(j, res, scenarios=scenarios, todo=todo, t0=t0, done=done, before=before):
                out = res[0]
                done[0] += 1
                say(
                    f"{scenarios[todo[j]].label} done ({done[0]}/{len(scenarios)}, "
                    f"{int(out.num_steps[0])} solver steps, {time.perf_counter() - t0:.1f} s)"
                )
                count(progress, before + done[0], total_runs, "paper runs")

            msg = f"seed {seed}: solving {len(todo)} runs on {pool.n} worker(s)"
            if len(todo) < len(scenarios):
                msg += (
                    f" ({len(scenarios) - len(todo)} runs at U = 0 m/s are seed "
                    f"{options.seeds[0]}'s: no turbulence)"
                )
            say(msg + " (the first run of every worker compiles)")
            with Heartbeat(progress, msg):
                results = pool.map(
                    _paper_run,
                    [
                        (
                            vehicle,
                            tracks[i],
                            loads[i],
                            jnp.asarray(s.speed, float),
                            settings,
                            _grad_job(options, s, layout, timing, vehicle, coefficients),
                        )
                        for i, s in ((i, scenarios[i]) for i in todo)
                    ],
                    [f"run {scenarios[i].label}" for i in todo],
                    order=order,
                    on_result=finished,
                )
            outs = [None] * len(scenarios) if first_outs is None else list(first_outs)
            grads = [None] * len(scenarios) if first_grads is None else list(first_grads)
            for j, r in enumerate(results):
                outs[todo[j]], grads[todo[j]] = r
            if first_outs is None:
                first_outs, first_grads = list(outs), list(grads)
            if options.gradients:
                all_grads.extend(grads)
            dt = time.perf_counter() - t0
            kinds = "+".join(sorted({s.scenario for s in scenarios}))
            timings["batches"].append(
                {"seed": seed, "runs": len(todo), "kind": kinds, "s": dt, "workers": pool.n}
            )
            steps = np.concatenate([np.asarray(o.num_steps) for o in outs])
            say(
                f"seed {seed}: {len(scenarios)} runs done in {dt:.1f} s "
                f"({int(steps.max())} solver steps in the longest run)"
            )
            for i, out in enumerate(outs):
                seed_metrics[i] = out
                for f in failure_report(out):
                    failures.append(
                        {
                            "run": len(all_scen) + i,
                            "label": scenarios[i].label,
                            "case": scenarios[i].case,
                            "distance_reached": f["distance_reached"],
                            "reason": f["reason"],
                        }
                    )
                    say(
                        f"FAILED {scenarios[i].label}: reached {f['distance_reached']:.1f} m "
                        f"({f['reason']})"
                    )
            dist = np.asarray(seed_metrics[0].distance[0])
            for s, lo in zip(scenarios, loads, strict=True):
                all_side.append(loads_at_distance(lo, timing, s.speed, dist))
                t = (dist - timing.start) / s.speed
                all_roll.append(np.interp(t, np.asarray(lo.times), np.asarray(lo.roll_moment)))
            all_scen.extend(scenarios)
            all_metrics.extend(seed_metrics)
            timings["total"] = time.perf_counter() - t_start
            result = PaperResult(
                options=options,
                scenarios=list(all_scen),
                metrics=_mask_failed(_concat(all_metrics)),
                side_force=np.stack(all_side),
                roll_moment=np.stack(all_roll),
                failures=list(failures),
                timings=dict(timings),
                timing=timing,
                track_model=_track_model(vehicle, options.formulation),
                gradients=np.stack(all_grads) if options.gradients else None,
                vehicle=str(vehicle_name),
            )
            if on_seed is not None:
                on_seed(result)
    say(f"paper study finished in {time.perf_counter() - t_start:.1f} s, {len(failures)} failed")
    return result


def _grad_job(options, s, layout, timing, vehicle, coefficients):
    """`(spec, params)` of run `s` for `peak_gradients`, or `None` without `gradients`."""
    if not options.gradients:
        return None
    spec = scenario_spec(s, layout, timing, **dict(options.solver))
    return spec, scenario_params(s, vehicle, coefficients)


def _mask_failed(m: RunMetrics) -> RunMetrics:
    """NaN peaks for failed runs (their histories keep the finite part)."""
    bad = ~np.asarray(m.ok, bool)
    if not bad.any():
        return m
    fields = {}
    for name in (
        "peak_unloading_ratio",
        "peak_unloading_at",
        "full_unloading_length",
        "peak_flange_climb_ratio",
        "peak_flange_climb_at",
    ):
        v = np.array(getattr(m, name), dtype=float)
        v[bad] = np.nan
        fields[name] = v
    return dataclasses.replace(m, **fields)
