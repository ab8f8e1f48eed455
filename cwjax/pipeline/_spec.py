"""`RunSpec`: everything static about a run — what fixes shapes, grids and control flow.

A run of the pipeline (`cwjax.run`) is `spec` (static, hashable: one compile per distinct
spec) plus `params` (`RunParams`, array leaves: what may be vmapped and differentiated).
The spec holds the track layout and the places of the twist faults (the paper's,
`PaperLayout`, or the user's own track, `TrackLayout`), the wind scenario (constant wind
faded in from the onset, a sudden wind at a shelter exit, or a deterministic gust on the
mean wind; turbulent or steady), the wind-field and load grids, the output grid, the
solver configuration and the step budget — sized here, in one place, for the slowest speed
the spec must serve (`min_speed`), so that every speed ≥ `min_speed` runs with the same
compiled function.

Timing (`RunTiming`): the car-body centre runs from `start = a + l` (the vehicle just fully
on the track) to `end`, the last output sample at or before `length − (a + l) −
end_margin`; the load grid `0, Δt_L, …` covers the run at `min_speed` plus one step; the
turbulent field covers the load grid plus one field step.
"""

from __future__ import annotations

import math

import equinox as eqx
import numpy as np

from .._checks import check_range
from ..aero import class365_leading_car
from ..solve import SimulationConfig, step_budget
from ..track import PAPER_CASES
from ..vehicle import class365_like
from ._gust import GustShape
from ._layout import CASE_DIRECTION, PaperLayout, shelter_end, twist_places
from ._track_layout import TrackLayout

__all__ = ["RunSpec", "RunTiming", "SCENARIOS", "WINDS"]

#: Wind scenarios: the paper's constant wind faded in from `layout.onset`, its sudden
#: wind at the exit of a shelter (the car's tail fully out as the leading wheelset reaches
#: the twist; `shelter_end`), and a gust (`RunSpec.gust`, `cwjax.pipeline.GustShape`) on the
#: constant wind, its amplitude `RunParams.gust_amplitude`.
SCENARIOS = ("constant", "sudden", "gust")
#: Wind models: turbulent (Kaimal spectrum, Davenport coherence, Deodatis synthesis at the
#: run's mean wind) or steady (the mean wind alone, no turbulence).
WINDS = ("turbulent", "steady")


class RunTiming:
    """Where a run starts and ends and the shared time grids (concrete, SI).

    **Attributes**: `start`, `end` [m] track positions of the car-body centre; `leading_offset`
    `a + l` [m]; `car_length` L [m] (aerodynamic); `min_speed` [m/s] the slowest speed
    (of `speeds`); `max_duration` [s] of the slowest run;
    `load_times` (n_t,) [s] shared by every run (so all loads stack); `field_duration` [s].
    """

    def __init__(self, layout: PaperLayout | TrackLayout, vehicle, coefficients, speeds):
        self.leading_offset = float(vehicle.bogie_semi_spacing + vehicle.semi_wheelbase)
        self.car_length = float(coefficients.car_length)
        self.start = self.leading_offset
        self.end = layout.length - self.leading_offset - layout.end_margin
        n = int(math.floor((self.end - self.start) / layout.output_spacing + 1e-9))
        self.end = self.start + n * layout.output_spacing
        self.min_speed = float(min(speeds))
        self.max_duration = (self.end - self.start) / self.min_speed
        n_t = int(math.ceil(self.max_duration / layout.loads_dt)) + 2
        self.load_times = np.arange(n_t) * layout.loads_dt
        self.field_duration = float(self.load_times[-1]) + layout.wind_dt

    @property
    def nose_start(self) -> float:
        """Track position [m] of the car's front end at `t = 0`."""
        return self.start + 0.5 * self.car_length


def car_stations(car_length: float, n: int) -> np.ndarray:
    """(n,) [m] wind stations relative to the nose, spread evenly over `[−car_length, 0]`
    (one station: the nose). The one definition of the car's stations (paper, risk,
    sensitivity and CWC runs)."""
    return -np.linspace(0.0, float(car_length), int(n)) if int(n) > 1 else np.zeros(1)


class RunSpec(eqx.Module):
    """The static part of a run (every field static; build with `RunSpec.paper` or
    `RunSpec.on_track`).

    **Fields**
    - `layout` (`PaperLayout`, or `TrackLayout` for the user's own track): track, twist
      places, wind onset, grids, window.
    - `scenario` `"constant"` | `"sudden"` | `"gust"` (`SCENARIOS`; `"sudden"` on a
      `PaperLayout` only); `wind` `"turbulent"` | `"steady"` (`WINDS`): the mean wind of the
      constant and gust scenarios, the exposed wind of the sudden one; `direction` `"left"` |
      `"right"`: hand of the paper curve (the wind blows towards `+y`; docs/conventions.md;
      not read on a `TrackLayout`, whose curves carry their own signs).
    - `start`, `end` [m]: body-centre positions of the first and last output sample;
      `leading_offset` `a + l` [m]; `car_length` L [m]; `min_speed` [m/s]: the slowest speed
      the grids cover; `max_duration` [s] = `(end − start)/min_speed`.
    - `n_load_times`, `field_duration` [s]: the load grid `k · layout.loads_dt`,
      `k < n_load_times`, and the turbulent field's length.
    - `config` (`SimulationConfig` with `start`, `end`, `max_steps` set): solver, tolerances,
      output spacing, adjoint.
    - `temperature` [-]: of the smooth peaks in `RunMetrics` (0.01).
    - `gust` (`GustShape`, scenario `"gust"` only, else `None`): the gust's static shape.
    - `averaging_time` [s] or `None`: the moving average of `RunMetrics` spans
      `averaging_time · V` metres (an average in time, e.g. 0.5 s), instead of
      `layout.window` metres (`None`, the paper's 2 m); see `window`.
    """

    layout: PaperLayout = eqx.field(static=True)
    scenario: str = eqx.field(static=True)
    wind: str = eqx.field(static=True)
    direction: str = eqx.field(static=True)
    start: float = eqx.field(static=True)
    end: float = eqx.field(static=True)
    leading_offset: float = eqx.field(static=True)
    car_length: float = eqx.field(static=True)
    min_speed: float = eqx.field(static=True)
    max_duration: float = eqx.field(static=True)
    n_load_times: int = eqx.field(static=True)
    field_duration: float = eqx.field(static=True)
    config: SimulationConfig = eqx.field(static=True)
    temperature: float = eqx.field(static=True, default=0.01)
    gust: GustShape | None = eqx.field(static=True, default=None)
    averaging_time: float | None = eqx.field(static=True, default=None)

    def __check_init__(self):
        if self.scenario not in SCENARIOS:
            raise ValueError(f"scenario = {self.scenario!r}; allowed: {', '.join(SCENARIOS)}")
        if (self.scenario == "gust") != (self.gust is not None):
            raise ValueError(
                f"scenario = {self.scenario!r} with gust = {self.gust!r}; allowed: a "
                "GustShape with scenario 'gust', none otherwise"
            )
        if isinstance(self.layout, TrackLayout) and self.scenario == "sudden":
            raise ValueError(
                "scenario = 'sudden' on a TrackLayout; allowed: constant, gust (the shelter "
                "exit is placed by the paper layout's sudden_twist_at)"
            )
        if (
            self.gust is not None
            and self.gust.position is not None
            and not self.start <= self.gust.position <= self.end
        ):
            raise ValueError(
                f"gust position = {self.gust.position:g} m is outside the allowed range "
                f"[{self.start:g}, {self.end:g}] m (the car-body centre's run)"
            )
        if self.gust is not None and self.gust.time is not None:
            check_range("gust time", self.gust.time, "s", low=0.0, high=self.max_duration)
        if self.wind not in WINDS:
            raise ValueError(f"wind = {self.wind!r}; allowed: {', '.join(WINDS)}")
        if self.direction not in ("left", "right"):
            raise ValueError(f"direction = {self.direction!r}; allowed: left, right")
        check_range("temperature", self.temperature, "", low=0.0, low_inclusive=False, high=1.0)
        if self.averaging_time is not None:
            check_range(
                "averaging_time", self.averaging_time, "s", low=0.0, low_inclusive=False, high=10.0
            )

    @classmethod
    def paper(
        cls,
        case: str = "A",
        *,
        quick: bool = False,
        scenario: str = "constant",
        wind: str = "turbulent",
        layout: PaperLayout | None = None,
        vehicle=None,
        coefficients=None,
        min_speed: float | None = None,
        temperature: float = 0.01,
        gust: GustShape | None = None,
        **solver_options,
    ) -> RunSpec:
        """The spec of a run of the paper study (docs/paper.md).

        **Arguments**
        - `case` `"A"` | `"B"` | `"C"`: sets the curve hand (`CASE_DIRECTION`, the worst
          one for the case's cant condition); the case's radius, speed and cant are
          `RunParams.paper`'s.
        - `quick`: the short layout (`PaperLayout.quick()`, 320 m) instead of the 2 km one;
          `layout` overrides both.
        - `scenario`, `wind`: see the class docstring.
        - `vehicle`, `coefficients`: only their geometry is read (`a + l`, car length L;
          defaults `class365_like()`, `class365_leading_car()`).
        - `min_speed` [m/s]: the slowest speed to cover; default the slowest paper case
          (C, 40 mph), so that every case shares the grids (and one turbulence realisation
          per seed and mean wind, as in the paper study).
        - `temperature`: of the smooth peaks.
        - `gust`: the `GustShape` of `scenario = "gust"` (a gust on the constant wind).
        - `solver_options`: `SimulationConfig` fields (`solver` — a name or a diffrax
          solver object —, `rtol`, `atol`, `constant_step`, `adjoint`, `checkpoints`, …);
          `output_spacing` comes from the layout.
        """
        if case not in PAPER_CASES:
            raise ValueError(f"case = {case!r}; allowed: {', '.join(PAPER_CASES)}")
        if layout is None:
            layout = PaperLayout.quick() if quick else PaperLayout()
        vehicle = class365_like() if vehicle is None else vehicle
        coefficients = class365_leading_car() if coefficients is None else coefficients
        if min_speed is None:
            min_speed = min(float(c.speed) for c in PAPER_CASES.values())
        check_range("min_speed", min_speed, "m/s", low=1.0, high=150.0)
        timing = RunTiming(layout, vehicle, coefficients, [min_speed])
        return cls.from_timing(
            timing,
            layout,
            scenario=scenario,
            direction=CASE_DIRECTION[case],
            wind=wind,
            temperature=temperature,
            gust=gust,
            **solver_options,
        )

    @classmethod
    def on_track(
        cls,
        layout: TrackLayout,
        *,
        min_speed: float,
        scenario: str = "constant",
        wind: str = "turbulent",
        vehicle=None,
        coefficients=None,
        temperature: float = 0.01,
        gust: GustShape | None = None,
        averaging_time: float | None = None,
        **solver_options,
    ) -> RunSpec:
        """The spec of a run on the user's own track (`TrackLayout`, docs/track.md).

        **Arguments**
        - `layout`: `TrackLayout.from_track(track, twists, onset=..., ...)`.
        - `min_speed` [m/s]: the slowest speed the spec serves (the load and field grids
          cover the run at that speed; every faster run shares the compiled function).
        - `scenario` `"constant"` | `"gust"` (with `gust`), `wind`, `vehicle`,
          `coefficients`, `temperature`, `solver_options`: as in `RunSpec.paper`;
          `averaging_time` [s]: see the class docstring.

        The twist faults must lie ahead of the leading wheelset at the start (the car
        starts on untwisted track): a `ValueError` names the fault and the allowed range.
        """
        if not isinstance(layout, TrackLayout):
            raise TypeError(
                f"layout is a {type(layout).__name__}; allowed: cwjax.pipeline.TrackLayout "
                "(RunSpec.paper for the paper layout)"
            )
        vehicle = class365_like() if vehicle is None else vehicle
        coefficients = class365_leading_car() if coefficients is None else coefficients
        check_range("min_speed", min_speed, "m/s", low=1.0, high=150.0)
        timing = RunTiming(layout, vehicle, coefficients, [min_speed])
        if timing.end <= timing.start:
            raise ValueError(
                f"track length = {layout.length:g} m is too short for the vehicle; allowed: "
                f"> {2 * timing.leading_offset + layout.end_margin:g} m (the car on the track "
                "at both ends of the run, plus end_margin)"
            )
        first = timing.start + timing.leading_offset  # the leading wheelset at t = 0
        for i, (p, e) in enumerate(zip(layout.twist_positions, layout.twist_ends, strict=True)):
            check_range(
                f"twist_positions[{i}] (a fault {e - p:g} m long)",
                p,
                "m",
                low=first,
                high=layout.length - (e - p),
            )
        return cls.from_timing(
            timing,
            layout,
            scenario=scenario,
            direction="left",
            wind=wind,
            temperature=temperature,
            gust=gust,
            averaging_time=averaging_time,
            **solver_options,
        )

    @classmethod
    def from_timing(
        cls,
        timing,
        layout: PaperLayout | TrackLayout,
        *,
        scenario: str = "constant",
        direction: str = "left",
        wind: str = "turbulent",
        temperature: float = 0.01,
        gust: GustShape | None = None,
        averaging_time: float | None = None,
        **solver_options,
    ) -> RunSpec:
        """The spec of a run on `layout` with the grids of `timing` (a `RunTiming`, or
        anything with its attributes); the other arguments as in `RunSpec.paper`."""
        for name in ("start", "end", "max_steps", "output_spacing"):
            if name in solver_options:
                raise ValueError(
                    f"{name} is set by the spec (layout and min_speed), not a solver option"
                )
        steps_per_second = solver_options.pop("steps_per_second", 4000.0)
        config = SimulationConfig(
            start=float(timing.start),
            end=float(timing.end),
            output_spacing=layout.output_spacing,
            max_steps=_budget(timing.max_duration, steps_per_second, solver_options),
            **solver_options,
        )
        return cls(
            layout=layout,
            scenario=scenario,
            wind=wind,
            direction=direction,
            start=float(timing.start),
            end=float(timing.end),
            leading_offset=float(timing.leading_offset),
            car_length=float(timing.car_length),
            min_speed=float(timing.min_speed),
            max_duration=float(timing.max_duration),
            n_load_times=int(np.asarray(timing.load_times).shape[0]),
            field_duration=float(timing.field_duration),
            config=config,
            temperature=float(temperature),
            gust=gust,
            averaging_time=None if averaging_time is None else float(averaging_time),
        )

    # ----- derived grids (concrete NumPy) -----------------------------------------------
    @property
    def load_times(self) -> np.ndarray:
        """(n_t,) [s] the time grid of the aerodynamic loads (clock 0 at the run start)."""
        return np.arange(self.n_load_times) * self.layout.loads_dt

    def window(self, speed):
        """Length [m] of the moving average of `RunMetrics` at train `speed` V [m/s] (traced
        or concrete): `averaging_time · V`, or `layout.window` without an averaging time."""
        if self.averaging_time is None:
            return self.layout.window
        return self.averaging_time * speed

    @property
    def nose_start(self) -> float:
        """Track position [m] of the car's front end at `t = 0` (nose `L/2` ahead)."""
        return self.start + 0.5 * self.car_length

    @property
    def field_positions(self) -> np.ndarray:
        """(n_p,) [m] the turbulent field's points, `wind_spacing` apart below `length`."""
        return np.arange(0.0, self.layout.length - 1e-9, self.layout.wind_spacing)

    @property
    def n_field_times(self) -> int:
        """Samples of the turbulent field (`0, wind_dt, …, field_duration`)."""
        return int(round(self.field_duration / self.layout.wind_dt)) + 1

    @property
    def stations(self) -> np.ndarray:
        """(k,) [m] wind stations relative to the nose, spread evenly over `[−L, 0]`:
        `layout.sudden_stations` for a sudden wind, `layout.stations` otherwise."""
        n = self.layout.sudden_stations if self.scenario == "sudden" else self.layout.stations
        return car_stations(self.car_length, n)

    @property
    def twist_positions(self) -> tuple[float, ...]:
        """Ramp starts [m] of the twist faults (`twist_places`; a `TrackLayout`'s own)."""
        if isinstance(self.layout, TrackLayout):
            return self.layout.twist_positions
        return twist_places(self.layout, self.scenario)[0]

    @property
    def twist_pattern(self) -> tuple[float, ...]:
        """Slope multipliers of the faults (`twist_places`): `(+1, −1)` or `(+1, 0)` on the
        paper layout, `TrackLayout.twist_pattern` on the user's track."""
        if isinstance(self.layout, TrackLayout):
            return self.layout.twist_pattern
        return twist_places(self.layout, self.scenario)[1]

    @property
    def shelter_end(self) -> float:
        """Shelter end [m] of a sudden-wind run (`shelter_end` of the layout)."""
        return shelter_end(self.layout, self.car_length, self.leading_offset)

    @property
    def run_length(self) -> float:
        """Distance [m] the body centre travels, `end − start`."""
        return self.end - self.start


def _budget(max_duration: float, steps_per_second: float, solver_options: dict) -> int:
    step = solver_options.get("constant_step")
    if step is not None:
        return int(math.ceil(max_duration / float(step))) + 10
    return step_budget(max_duration, steps_per_second)
