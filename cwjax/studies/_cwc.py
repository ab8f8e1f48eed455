"""Characteristic wind curves (CWC): the critical mean wind speed versus train speed.

For each train speed V the critical wind U* is the mean wind speed [m/s] at which the
wheel-unloading criterion reaches its limit, for a mean wind at the angle θ to the track
(`wind_angle`; 90° = normal to it, blowing to `+y`, the default; U* is the speed along the
wind's own direction, so the train sees `U sin θ` across the track and `U cos θ` along it).
Over several angles (`wind_angles`) `wind_angle_envelope` gives, per train speed, the
lowest critical wind and the angle where it occurs (EN 14067-6 evaluates CWCs as a
function of the wind angle to the track; docs/cwc.md, "Wind angles"):

- **criterion** (the customary EN 14067-6 form; an assumption, see docs/cwc.md): per running
  gear (bogie) the mean of ΔQ/Q0 = (Q0 − Q)/Q0 of its two windward (right-hand) wheels,
  averaged along the track by a centred sliding mean (2 m in distance by default, or
  `window_s` in time), and its peak over the run and over both running gears equal to
  `threshold` = 0.9. For the root finding the peak is the log-sum-exp smooth peak with
  temperature `T = 1e-3` (`peak ≤ smooth ≤ peak + T log n`; the hard peak at U* is reported).
- **winds**: the Chinese-hat extreme gust on the mean wind (`GustShape("chinese_hat",
  time=rise·τ)`, uniform along the track, peak `U (1 + g I)` at `t_peak = rise · τ` at
  every train speed; every constant an assumption, see `CWCSettings`), or the pipeline's
  turbulent field (Kaimal/Davenport, Deodatis; `cwjax.pipeline.wind_field`) for a fixed
  seed, whose phases do not depend on U, so the (deterministic, for that seed) peak is a
  smooth function of U.
- **dynamic** (`method="dynamic"`): each evaluation is `cwjax.run(spec, params)` of the
  wind model's `RunSpec` (`cwjax.pipeline.cwc_runs`: straight level track, the wind on from
  the start, started in equilibrium under the loads at `t = 0`, no load ramp); Newton on U
  with the derivative of the smooth peak from `jax.jvp` of the run along U
  (`cwjax.pipeline.criterion`), safeguarded by a bracket (bisection when Newton leaves the
  bracket or fails to halve the residual).
- **quasi-static** (`method="quasi-static"`): the run's load history
  (`cwjax.pipeline.cwc_loads`) fed sample by sample to the NumPy three-mass model
  (`cwjax.vehicle.quasi_static_response`), same averaging and peak; bracket search +
  Illinois (no derivative needed).

Every run of one `cwc_runs` shares one compiled program per wind model (the train speed,
the mean wind and the angle are array leaves; the track and the load time grid are sized
for the fastest and slowest speed).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence

import numpy as np

from .._units import KMH
from ..metrics import running_gear_unloading
from ..parallel import Workers, check_workers, count, enable_compile_cache
from ..pipeline import (
    CWC_WIND_MODELS,
    CWCRuns,
    CWCSettings,
    criterion,
    cwc_loads,
    cwc_runs,
    kaimal_turbulence_intensity,
    peak_yaw,
    quasi_static_peak,
)
from ..roots import NoCrossing, bracket_scan, illinois, newton_bracketed
from ..vehicle import ThreeMassModel
from ._cwc_angles import (
    ENVELOPE_COLUMNS,
    HALF_PI,
    angle_deg,
    check_wind_angle,
    wind_angle_envelope,
)

__all__ = [
    "CWCSettings",
    "CWCRuns",
    "WIND_MODELS",
    "METHODS",
    "CSV_COLUMNS",
    "DETAIL_COLUMNS",
    "kaimal_turbulence_intensity",
    "cwc_runs",
    "running_gear_unloading",
    "quasi_static_peak",
    "critical_wind",
    "dynamic_residual",
    "characteristic_wind_curves",
    "wind_angle_envelope",
    "check_wind_angle",
    "ENVELOPE_COLUMNS",
]

WIND_MODELS = CWC_WIND_MODELS
METHODS = ("dynamic", "quasi-static")
#: `critical_wind_m_s`: the mean wind speed along its direction, at `wind_angle_deg` to
#: the track (90: normal to it).
CSV_COLUMNS = ("train_speed_kmh", "critical_wind_m_s", "wind_model", "method", "wind_angle_deg")
#: Per-root solver details of `cwc_details.csv`, after `CSV_COLUMNS` and the seed;
#: `peak_yaw_deg`: the largest yaw the car sees at U* (above 90°: beyond the coefficients).
DETAIL_FIELDS = (
    "converged",
    "evaluations",
    "newton_steps",
    "bisection_steps",
    "peak",
    "peak_yaw_deg",
    "wall_s",
)
DETAIL_COLUMNS = (*CSV_COLUMNS, "seed", *DETAIL_FIELDS)


def _check_wind_model(wind_model):
    if wind_model not in WIND_MODELS:
        raise ValueError(f"wind_model = {wind_model!r}; allowed: {WIND_MODELS}")


def dynamic_residual(
    runs: CWCRuns,
    speed,
    wind_model,
    *,
    seed=None,
    last=None,
    wind_angle=HALF_PI,
):
    """`r(U) → (smooth peak − threshold, d/dU)` of the dynamic model at train `speed` [m/s]
    for a mean wind U [m/s] at `wind_angle` θ [rad] to the track: `cwjax.pipeline.
    criterion`, i.e. `jax.jvp` of `cwjax.run(spec, params)` along U; a failed run returns
    `(inf, nan)`. The last call's `RunMetrics` is stored in `last["metrics"]` when a dict
    is given."""
    _check_wind_model(wind_model)
    wind_angle = check_wind_angle("wind_angle", wind_angle)
    threshold = runs.settings.threshold

    def r(u):
        params = runs.params(wind_model, speed, u, seed=seed, wind_angle=wind_angle)
        value, dvalue, m = criterion(runs, wind_model, params)
        if last is not None:
            last["metrics"] = m
        if not bool(m.ok):
            return math.inf, math.nan
        return float(value) - threshold, float(dvalue)

    return r


def critical_wind(
    runs: CWCRuns,
    speed: float,
    wind_model: str,
    method: str,
    *,
    model: ThreeMassModel | None = None,
    initial: float | None = None,
    seed: int | None = None,
    wind_angle: float = HALF_PI,
) -> dict:
    """Critical mean wind [m/s] at train `speed` [m/s] for one wind model and method, for a
    mean wind at `wind_angle` θ [rad] to the track (in (0, π); π/2 = normal to it): the
    wind *speed* along its direction (the train sees `U sin θ` across the track).

    `runs`: from `cwc_runs` (reuse it: one compile per wind model); `model`: the oracle's
    `ThreeMassModel` (default from `runs.vehicle`); `initial`: Newton's starting wind
    (default: the quasi-static critical wind). **Returns** a dict with `critical_wind_m_s`,
    `converged`, `evaluations`, `newton_steps`, `bisection_steps`, `peak` (hard peak at the
    root, dynamic), `peak_yaw_deg` (largest yaw seen at the root), `history`, `wall_s`.
    """
    _check_wind_model(wind_model)
    if method not in METHODS:
        raise ValueError(f"method = {method!r}; allowed: {METHODS}")
    wind_angle = check_wind_angle("wind_angle", wind_angle)
    s = runs.settings
    # the speed's range (and every other input) is checked here, before any compile
    runs.params(wind_model, speed, s.wind_min, seed=seed, wind_angle=wind_angle)
    model = model or ThreeMassModel.from_vehicle(runs.vehicle)
    spec = runs.spec(wind_model)

    def params_at(u):
        return runs.params(wind_model, speed, u, seed=seed, wind_angle=wind_angle)

    def yaw_deg(u):
        return math.degrees(peak_yaw(runs, wind_model, params_at(u)))

    t0 = time.perf_counter()
    if method == "quasi-static" or initial is None:

        def g(u):
            loads = cwc_loads(runs, wind_model, params_at(u))
            return quasi_static_peak(model, loads, spec, speed)[0] - s.threshold

        a, fa, b, fb, n_scan = bracket_scan(g, s.wind_min, s.wind_max)
        qs = illinois(g, a, b, xtol=s.xtol, ftol=s.ftol, f_lo=fa, f_hi=fb)
        if method == "quasi-static":
            return {
                "critical_wind_m_s": qs.root,
                "converged": qs.converged,
                "evaluations": qs.evaluations + n_scan,
                "newton_steps": 0,
                "bisection_steps": qs.bisection_steps,
                "peak": math.nan,
                "peak_yaw_deg": yaw_deg(qs.root),
                "history": qs.history,
                "wall_s": time.perf_counter() - t0,
            }
        initial = qs.root
    last = {}
    f = dynamic_residual(runs, speed, wind_model, seed=seed, last=last, wind_angle=wind_angle)
    res = newton_bracketed(
        f,
        initial,
        s.wind_min,
        s.wind_max,
        xtol=s.xtol,
        ftol=s.ftol,
        max_iterations=s.max_iterations,
    )
    return {
        "critical_wind_m_s": res.root,
        "converged": res.converged,
        "evaluations": res.evaluations,
        "newton_steps": res.newton_steps,
        "bisection_steps": res.bisection_steps,
        "peak": float(last["metrics"].peak_running_gear_unloading) if last else math.nan,
        "peak_yaw_deg": yaw_deg(res.root),
        "history": res.history,
        "wall_s": time.perf_counter() - t0,
    }


def _above_wind_max() -> dict:
    """The result of a root search whose criterion stays below the threshold up to
    `wind_max`: U* = inf (above the searched range)."""
    return {
        "critical_wind_m_s": math.inf,
        "converged": False,
        "evaluations": 0,
        "newton_steps": 0,
        "bisection_steps": 0,
        "peak": math.nan,
        "peak_yaw_deg": math.nan,
        "history": [],
        "wall_s": 0.0,
    }


def _cwc_unit(payload) -> list:
    """One unit of `characteristic_wind_curves`: the critical winds of one train speed, wind
    model, seed and wind angle, quasi-static first (its root starts Newton):
    `[(method, result), …]`. With `above_max_ok` (several angles), a criterion that stays
    below the threshold up to `wind_max` gives U* = inf instead of an error (the other
    angles still count; the envelope is their minimum)."""
    runs, model, speed, wind, seed, angle, methods, above_max_ok = payload
    outs, qs = [], None
    for method in ("quasi-static", "dynamic"):
        if method not in methods:
            continue
        try:
            out = critical_wind(
                runs,
                speed,
                wind,
                method,
                model=model,
                initial=qs["critical_wind_m_s"] if qs is not None else None,
                seed=seed,
                wind_angle=angle,
            )
        except NoCrossing:
            if not above_max_ok:
                raise
            out = _above_wind_max()
        # Newton from wind_max (the quasi-static U* was above it) that never saw f ≥ 0
        if above_max_ok and not out["converged"] and all(h["f"] < 0 for h in out["history"]):
            out = _above_wind_max() | {"evaluations": out["evaluations"]}
        if method == "quasi-static":
            qs = out
        outs.append((method, out))
    return outs


def characteristic_wind_curves(
    vehicle,
    speeds_kmh: Sequence[float],
    *,
    wind_models: Sequence[str] = WIND_MODELS,
    methods: Sequence[str] = METHODS,
    seeds: Sequence[int] | None = None,
    settings: CWCSettings | None = None,
    progress: Callable[[str], None] | None = None,
    workers: int = 1,
    wind_angle: float = HALF_PI,
    wind_angles: Sequence[float] | None = None,
) -> tuple[list[dict], list[dict]]:
    """All CWC rows: `(rows, details)`.

    `rows`: dicts with `CSV_COLUMNS` (km/h and degrees at this edge only); `details`: the
    same plus `seed`, `converged`, `evaluations`, `newton_steps`, `bisection_steps`, `peak`,
    `peak_yaw_deg`, `wall_s`. `wind_angle` θ [rad] in (0, π): the mean wind's angle to the
    track (π/2 = normal to it, the default); `wind_angles` [rad]: several angles, one curve
    each (then `wind_angle` is not used; `wind_angle_envelope(rows)` gives the worst one;
    an angle whose criterion stays below the threshold up to `wind_max` gets U* = inf).
    Turbulent wind with several `seeds` gives one row per seed (`wind_model`
    `turbulent_seed<N>`) and their mean (`turbulent_mean`). `workers` processes share the
    (train speed, wind model, seed, angle) units (1: all in this process;
    `cwjax.parallel.Workers`); every unit runs the same compiled criterion on the same layout
    (sized for all speeds; the angle is traced), so the critical winds do not depend on
    `workers` or on the other angles (bit for bit).
    """
    workers = check_workers(workers)
    settings = settings or CWCSettings()
    for w in wind_models:
        if w not in WIND_MODELS:
            raise ValueError(f"wind model {w!r}; allowed: {WIND_MODELS}")
    for m in methods:
        if m not in METHODS:
            raise ValueError(f"method {m!r}; allowed: {METHODS}")
    if wind_angles is None:
        angles = [check_wind_angle("wind_angle", wind_angle)]
    else:
        angles = [check_wind_angle("wind_angles", a) for a in wind_angles]
        if not angles or len(set(angles)) != len(angles):
            raise ValueError(f"wind_angles must be distinct and non-empty [rad]; got {angles}")
    speeds = [float(v) * KMH for v in speeds_kmh]
    seeds = [settings.seed] if not seeds else [int(x) for x in seeds]
    runs = cwc_runs(vehicle, speeds, settings)
    model = ThreeMassModel.from_vehicle(vehicle)
    methods = tuple(methods)
    units = [
        (kmh, v, wind, seed, angle)
        for kmh, v in zip(speeds_kmh, speeds, strict=True)
        for angle in angles
        for wind in wind_models
        for seed in (seeds if wind == "turbulent" else [None])
    ]

    def label(wind, seed):
        if wind == "turbulent" and len(seeds) > 1:
            return f"turbulent_seed{seed}"
        return wind

    def unit_name(kmh, wind, seed, angle):
        name = f"{kmh:g} km/h {label(wind, seed)}"
        return name if len(angles) == 1 else f"{name} {angle_deg(angle):g} deg"

    done = [0]

    def finished(i, outs):
        kmh, _, wind, seed, angle = units[i]
        done[0] += 1
        count(progress, done[0], len(units), "CWC speeds × winds")
        for method, out in outs:
            if progress:
                progress(
                    f"{unit_name(kmh, wind, seed, angle)} {method}: U* = "
                    f"{out['critical_wind_m_s']:.3f} m/s ({out['evaluations']} runs, "
                    f"{out['wall_s']:.1f} s)"
                )

    enable_compile_cache()
    count(progress, 0, len(units), "CWC speeds × winds")
    with Workers(workers) as pool:
        results = pool.map(
            _cwc_unit,
            [
                (runs, model, v, wind, seed, angle, methods, len(angles) > 1)
                for _, v, wind, seed, angle in units
            ],
            [
                f"{kmh:g} km/h {wind}"
                + ("" if seed is None else f" seed {seed}")
                + ("" if len(angles) == 1 else f" {angle_deg(angle):g} deg")
                for kmh, _, wind, seed, angle in units
            ],
            on_result=finished,
        )
    rows, details = [], []
    for kmh in speeds_kmh:
        for angle in angles:
            deg = angle_deg(angle)
            for (u_kmh, _, wind, seed, u_angle), outs in zip(units, results, strict=True):
                if u_kmh != kmh or u_angle != angle:
                    continue
                for method, out in outs:
                    row = {
                        "train_speed_kmh": float(kmh),
                        "critical_wind_m_s": out["critical_wind_m_s"],
                        "wind_model": label(wind, seed),
                        "method": method,
                        "wind_angle_deg": deg,
                    }
                    rows.append(row)
                    details.append(
                        row
                        | {k: out[k] for k in DETAIL_FIELDS}
                        | {"seed": -1 if seed is None else seed}
                    )
            if "turbulent" in wind_models and len(seeds) > 1:
                for method in methods:
                    vals = [
                        r["critical_wind_m_s"]
                        for r in rows
                        if r["train_speed_kmh"] == float(kmh)
                        and r["wind_angle_deg"] == deg
                        and r["method"] == method
                        and r["wind_model"].startswith("turbulent_seed")
                    ]
                    rows.append(
                        {
                            "train_speed_kmh": float(kmh),
                            "critical_wind_m_s": float(np.mean(vals)),
                            "wind_model": "turbulent_mean",
                            "method": method,
                            "wind_angle_deg": deg,
                        }
                    )
    return rows, details
