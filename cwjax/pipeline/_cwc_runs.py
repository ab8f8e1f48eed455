"""The runs of a characteristic-wind-curve (CWC) study on the pipeline: each evaluation of
the criterion is `cwjax.run(spec, params)` (docs/cwc.md, docs/architecture.md).

`cwc_runs` builds, for the train speeds of a CWC, one `RunSpec` per wind model on a
straight, level `TrackLayout` just long enough for the gust at the fastest speed, with the
load grid of the slowest, so every run of a CWC (every speed, mean wind and wind angle)
shares one compiled program per wind model (the speed, the mean wind and the angle are
array leaves of `RunParams`):

- `"chinese_hat"`: scenario `"gust"` on the steady mean wind — the Chinese-hat gust
  (`GustShape("chinese_hat", time=rise·τ)`: it peaks at the same *time* after the run
  start at every train speed) with amplitude `RunParams.gust_amplitude = g I U`, so that the
  peak is `(1 + g I) U` (constants in `CWCSettings`, assumptions in docs/cwc.md);
- `"turbulent"`: the pipeline's Kaimal/Davenport field (`cwjax.pipeline.wind_field`) of a
  fixed seed whose key does not depend on U (`turbulence_key`), so that the peak is a
  smooth function of U.

The wind blows over the whole track from the start (`TrackLayout(onset=None)`) and the run
starts in equilibrium under the loads at `t = 0` (`load_ramp = 0`). The criterion is
`RunMetrics.smooth_peak_running_gear_unloading` — per running gear the mean ΔQ/Q0 of its
two windward wheels, after the moving average of the spec (2 m, or `window_s` in time:
`RunSpec.averaging_time`), log-sum-exp peak at `temperature` — and `criterion` gives it with
its derivative along U by `jax.jvp` through the whole run (field, loads, `simulate` with
diffrax `ForwardMode`, metrics). `quasi_static_peak` is the same criterion of the NumPy
three-mass model (`cwjax.vehicle.quasi_static_response`) under the run's loads.
"""

from __future__ import annotations

import dataclasses
import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np

from .. import metrics
from ..aero import AeroCoefficients, AeroLoads, class365_leading_car
from ..metrics import RunMetrics
from ..track import straight
from ..vehicle import ThreeMassModel, Vehicle, quasi_static_response
from ._cwc_settings import CWCSettings
from ._gust import GustShape
from ._params import HALF_PI, RunParams, key_leaf
from ._run import check_run, run
from ._spec import RunSpec
from ._steps import aero_loads, seen_wind, wind_field
from ._track_layout import TrackLayout

__all__ = [
    "CWC_WIND_MODELS",
    "CWCRuns",
    "cwc_runs",
    "turbulence_key",
    "cwc_loads",
    "cwc_loads_jvp",
    "at_wind",
    "output_distance",
    "peak_yaw",
    "criterion",
    "quasi_static_peak",
]

#: Wind models of a CWC: the Chinese-hat gust on the steady mean wind, or turbulence.
CWC_WIND_MODELS = ("chinese_hat", "turbulent")


def turbulence_key(seed: int):
    """Key of the CWC turbulence: `fold_in(key(seed), 1)`, independent of U (unlike
    `cwjax.pipeline.wind_key`, which folds U in), so the peak is smooth in U."""
    return jax.random.fold_in(jax.random.key(int(seed)), 1)


@dataclasses.dataclass(frozen=True)
class CWCRuns:
    """The runs of a CWC (concrete, SI): one `RunSpec` per wind model and what a run's
    `RunParams` are made of.

    **Fields**: `hat`, `turbulent` (`RunSpec`s of the `"chinese_hat"` and `"turbulent"`
    wind models, on one `TrackLayout`); `vehicle`, `coefficients`; `settings`
    (`CWCSettings`); `min_speed`, `max_speed` [m/s] the train speeds the grids cover.
    """

    hat: RunSpec
    turbulent: RunSpec
    vehicle: Vehicle
    coefficients: AeroCoefficients
    settings: CWCSettings
    min_speed: float
    max_speed: float

    def spec(self, wind_model: str) -> RunSpec:
        """The `RunSpec` of `wind_model` (`CWC_WIND_MODELS`)."""
        if wind_model not in CWC_WIND_MODELS:
            raise ValueError(f"wind_model = {wind_model!r}; allowed: {CWC_WIND_MODELS}")
        return self.hat if wind_model == "chinese_hat" else self.turbulent

    @property
    def gust_rise(self) -> float:
        """The Chinese hat's peak above the mean over the mean, `g I` [-]."""
        return self.settings.gust_peak_ratio - 1.0

    def params(
        self,
        wind_model: str,
        speed: float,
        mean_wind: float,
        *,
        seed: int | None = None,
        wind_angle: float = HALF_PI,
    ) -> RunParams:
        """`RunParams` of one run: train `speed` V [m/s] (in `[min_speed, max_speed]`),
        mean wind U [m/s] at `wind_angle` θ [rad] to the track, the turbulence of `seed`
        (`turbulence_key`; default `settings.seed`; not read by the hat), the hat's
        amplitude `g I U` (`"chinese_hat"`)."""
        self.spec(wind_model)
        if not self.min_speed * (1 - 1e-9) <= speed <= self.max_speed * (1 + 1e-9):
            raise ValueError(
                f"speed = {speed!r} m/s is outside the layout's range "
                f"[{self.min_speed:g}, {self.max_speed:g}] m/s"
            )
        seed = self.settings.seed if seed is None else int(seed)
        hat = wind_model == "chinese_hat"
        return RunParams(
            mean_wind=float(mean_wind),
            twist_slope=0.0,
            speed=float(speed),
            cant_deficiency=0.0,
            radius=1e7,
            vehicle=self.vehicle,
            coefficients=self.coefficients,
            key=key_leaf(turbulence_key(seed)),
            wind_angle=wind_angle,
            gust_amplitude=self.gust_rise * float(mean_wind) if hat else None,
        )


def at_wind(params: RunParams, u, gust_rise: float | None) -> RunParams:
    """`params` at mean wind `u` [m/s] (traced or concrete), with the hat's amplitude
    `gust_rise · u` when `gust_rise` is given (the peak scales with the mean)."""
    if gust_rise is None:
        return params.replace(mean_wind=u)
    return params.replace(mean_wind=u, gust_amplitude=gust_rise * u)


def cwc_runs(
    vehicle: Vehicle,
    speeds,
    settings: CWCSettings | None = None,
    coefficients: AeroCoefficients | None = None,
) -> CWCRuns:
    """`CWCRuns` for train `speeds` [m/s] (all > 0): a straight, level track of length
    `2 (a + l) + run + Δs`, where the car-body centre runs `run = V_max (rise + after) τ`
    (rounded up to the output spacing Δs) from `a + l`, and a load grid long enough for the
    slowest speed (`RunSpec.on_track`)."""
    settings = settings or CWCSettings()
    coefficients = coefficients if coefficients is not None else class365_leading_car()
    v = np.asarray(speeds, float).reshape(-1)
    if v.size == 0 or not np.all(np.isfinite(v)) or np.any(v <= 0):
        raise ValueError(f"speeds must be finite and > 0 [m/s]; got {v.tolist()}")
    half = float(vehicle.bogie_semi_spacing + vehicle.semi_wheelbase)
    s = settings
    tau, ds = s.gust_time_constant, s.output_spacing
    run_length = ds * math.ceil(float(v.max()) * (s.gust_rise + s.gust_after) * tau / ds)
    layout = TrackLayout.from_track(
        straight(2.0 * half + run_length + ds),
        onset=None,
        wind_spacing=s.wind_spacing,
        wind_dt=s.wind_dt,
        max_frequency=s.max_frequency,
        loads_dt=s.loads_dt,
        stations=s.stations,
        output_spacing=ds,
        window=s.window_m,
        end_margin=ds,
    )
    common = dict(
        min_speed=float(v.min()),
        vehicle=vehicle,
        coefficients=coefficients,
        temperature=s.temperature,
        averaging_time=s.window_s if s.averaging == "time" else None,
        rtol=s.rtol,
        atol=s.atol,
        constant_step=s.constant_step,
        steps_per_second=s.steps_per_second,
        load_ramp=0.0,
        adjoint="forward",
    )
    gust = GustShape(
        "chinese_hat", time=s.gust_rise * tau, time_constant=tau, tip_width=s.gust_tip_width
    )
    return CWCRuns(
        hat=RunSpec.on_track(layout, scenario="gust", wind="steady", gust=gust, **common),
        turbulent=RunSpec.on_track(layout, scenario="constant", wind="turbulent", **common),
        vehicle=vehicle,
        coefficients=coefficients,
        settings=settings,
        min_speed=float(v.min()),
        max_speed=float(v.max()),
    )


@eqx.filter_jit
def _loads(spec: RunSpec, params: RunParams) -> AeroLoads:
    return aero_loads(spec, params, wind_field(spec, params))


def cwc_loads(runs: CWCRuns, wind_model: str, params: RunParams) -> AeroLoads:
    """`AeroLoads` of the run (`cwjax.pipeline.aero_loads` of its `wind_field`), jitted."""
    spec = runs.spec(wind_model)
    check_run(spec, params)
    return _loads(spec, params)


@eqx.filter_jit
def _loads_jvp(spec: RunSpec, params: RunParams, gust_rise):
    def f(u):
        return _loads(spec, at_wind(params, u, gust_rise))

    u = params.mean_wind
    return jax.jvp(f, (u,), (jnp.ones_like(u),))


def cwc_loads_jvp(runs: CWCRuns, wind_model: str, params: RunParams):
    """`(loads, d loads / dU)` of the run: `jax.jvp` of `cwc_loads` along the mean wind
    (with the hat's amplitude scaling with it); the times' tangent is zero."""
    spec = runs.spec(wind_model)
    check_run(spec, params)
    rise = runs.gust_rise if wind_model == "chinese_hat" else None
    return _loads_jvp(spec, params, rise)


@eqx.filter_jit
def _peak_yaw(spec: RunSpec, params: RunParams):
    seen = seen_wind(spec, params, wind_field(spec, params))
    return jnp.max(jnp.abs(seen.yaw))


def peak_yaw(runs: CWCRuns, wind_model: str, params: RunParams) -> float:
    """Largest yaw angle [rad] of the relative wind the car sees over the run (every
    station, every load time). Beyond the coefficients' table (90°: a tail wind faster than
    the train) the curves hold their end value."""
    spec = runs.spec(wind_model)
    check_run(spec, params)
    return float(_peak_yaw(spec, params))


@eqx.filter_jit
def _criterion(spec: RunSpec, params: RunParams, gust_rise):
    def f(u):
        m = run(spec, at_wind(params, u, gust_rise))
        return m.smooth_peak_running_gear_unloading, m

    u = params.mean_wind
    return jax.jvp(f, (u,), (jnp.ones_like(u),), has_aux=True)


def criterion(
    runs: CWCRuns, wind_model: str, params: RunParams
) -> tuple[jax.Array, jax.Array, RunMetrics]:
    """`(smooth peak, its derivative d/dU [1/(m/s)], RunMetrics)` of `cwjax.run(spec,
    params)` for the spec of `wind_model`: the CWC criterion
    (`RunMetrics.smooth_peak_running_gear_unloading`) and `jax.jvp` of it along the mean
    wind (the hat's amplitude scaling with it), one compiled program per spec for every
    speed, mean wind and angle. A failed run is `RunMetrics.ok = False` (no exception)."""
    spec = runs.spec(wind_model)
    check_run(spec, params)
    rise = runs.gust_rise if wind_model == "chinese_hat" else None
    return _criterion(spec, params, rise)


def output_distance(spec: RunSpec) -> np.ndarray:
    """(n,) [m] the run's body-centre output grid (`cwjax.simulate`'s, from `spec.config`)."""
    ds = spec.config.output_spacing
    n = int(math.floor((spec.end - spec.start) / ds + 1e-9)) + 1
    return spec.start + ds * np.arange(n)


def quasi_static_peak(model: ThreeMassModel, loads: AeroLoads, spec: RunSpec, speed: float):
    """Peak of the running-gear criterion of the three-mass model under `loads` [-].

    The loads are sampled at the times the body centre passes the run's output grid
    (`t = (s − start)/V`, C¹ interpolation as in the dynamic model), the windward (right)
    ΔQ/Q0 of the oracle is averaged like the dynamic signal (sliding mean over
    `spec.window(V)`) and its hard peak returned with the signal: `(peak, signal (n, 2))`.
    """
    d = output_distance(spec)
    t = (d - spec.start) / float(speed)
    vals = np.asarray(jax.vmap(loads.evaluate_all)(jnp.asarray(t)))
    r = quasi_static_response(model, vals[:, 0], vals[:, 1], vals[:, 2])
    gear = r.running_gear_unloading[..., 1]  # right = windward
    sm = np.asarray(
        metrics.sliding_mean(jnp.asarray(gear), jnp.asarray(d), spec.window(float(speed)))
    )
    return float(np.max(sm)), sm
