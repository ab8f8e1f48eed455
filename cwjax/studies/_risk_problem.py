"""What the Monte Carlo risk study runs: `RiskSpec`, its default winds, samples and
layouts (`risk_layout`, `quick_risk_layout`); `cwjax.pipeline.risk_problem` builds a mean
wind's `RiskProblem` from it. One realisation as a pure function of its
key (`RiskProblem`, `Peaks`, `realisation_peaks`, …): `cwjax.pipeline`; the study around
it (blocks, workers, statistics): `cwjax.studies._monte_carlo`.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._checks import check_range
from ..pipeline import PaperLayout, check_study_solver, paper_scenarios
from ..solve import SimulationConfig
from ..track import PAPER_CASES
from ..vehicle import PRESETS

__all__ = [
    "DEFAULT_WINDS",
    "DEFAULT_SAMPLES",
    "risk_layout",
    "quick_risk_layout",
    "RiskSpec",
]

#: Default mean winds [m/s] and realisations per wind of `cwjax risk` (docs/risk.md).
DEFAULT_WINDS = (10.0, 15.0, 20.0, 25.0)
DEFAULT_SAMPLES = 100


def risk_layout() -> PaperLayout:
    """Default layout of the risk study: a 320 m section of the case-A track.

    The events of the 2 km paper layout, shortened (a run's cost is proportional to the
    simulated distance): 40 m tangent, 40 m transition into the full curve, the constant
    wind faded in over 80–100 m, the `+1:N` twist at 180 m and the `−1:N` twist at 250 m
    with the paper layout's twist shape (3 m ramp, 1 m dwell, 30 m return), loads every
    0.02 s, 5 wind stations, 11 stations for the shelter exit. (The values of
    `PaperLayout.quick()` before 2026-12-18, kept so that the study's numbers in
    docs/risk.md stay what this layout gives; its 40 m transition is 2.5× steeper than the
    paper layout's 100 m.)
    """
    return PaperLayout(
        length=320.0,
        lead_in=40.0,
        transition=40.0,
        onset=80.0,
        onset_length=20.0,
        twist_positive_at=180.0,
        twist_negative_at=250.0,
        sudden_twist_at=180.0,
        sudden_stations=11,
    )


def quick_risk_layout() -> PaperLayout:
    """A 280 m section for a fast look and the tests (`cwjax risk --quick`).

    The paper layout's 100 m transition (the same cant rate), 50 m wind onset ramp and
    twist shape (3 m ramp, 1 m dwell, 30 m return); shorter tangent and full curve: 25 m
    tangent, transition 25–125 m, the wind faded in over 75–125 m (in the second half of
    the transition, so that it is full where the curve is), `+1:N` twist at 155 m, `−1:N`
    twist at 215 m (the trailing wheelset is out of the first return before the leading
    one meets the second), loads every 0.025 s, 3 wind stations.
    """
    return PaperLayout(
        length=280.0,
        lead_in=25.0,
        onset=75.0,
        twist_positive_at=155.0,
        twist_negative_at=215.0,
        sudden_twist_at=155.0,
        loads_dt=0.025,
        stations=3,
    )


@dataclasses.dataclass(frozen=True)
class RiskSpec:
    """What a risk study runs (static, hashable, picklable: it travels to Dask workers).

    **Fields**: `case` of Table 1 (`"A"`); `twist_ratio` N of the ±1:N twists (126);
    `mean_winds` tuple [m/s], each in (0, 60] (U = 0 has no turbulence, nothing to
    sample); `samples` N realisations per mean wind; `seed` first seed (seeds
    `seed … seed + N − 1`); `layout` (`risk_layout()`); `wind_angle` θ [rad] in [0, π], the
    mean wind's angle to the track (π/2: the paper's cross wind; `cwjax.wind.WindSeen`);
    `vehicle` the name of a `cwjax.vehicle.PRESETS` preset (`"class365_like"`), used unless
    `risk_study` is given a vehicle object; `formulation` of the vehicle
    (`"reference"` | `"condensed"`, `SimulationConfig.formulation`); `solver` the
    integrator (`cwjax.pipeline.STUDY_SOLVERS`: `"tsit5"` at rtol 1e-6, the default, or
    `"bosh3"` at rtol 1e-5, faster but off by up to 0.094 in Y/Q on a lifted-wheel
    realisation; docs/performance.md §9).
    """

    case: str = "A"
    twist_ratio: float = 126.0
    mean_winds: tuple = DEFAULT_WINDS
    samples: int = DEFAULT_SAMPLES
    seed: int = 0
    layout: PaperLayout = dataclasses.field(default_factory=risk_layout)
    wind_angle: float = math.pi / 2.0
    vehicle: str = "class365_like"
    formulation: str = "reference"
    solver: str = "tsit5"

    def __post_init__(self):
        if self.vehicle not in PRESETS:
            raise ValueError(f"vehicle = {self.vehicle!r}; allowed: {', '.join(sorted(PRESETS))}")
        SimulationConfig(formulation=self.formulation)  # refuses a bad name, naming it
        check_study_solver(self.solver)
        if self.case not in PAPER_CASES:
            raise ValueError(f"case = {self.case!r}; allowed: {', '.join(PAPER_CASES)}")
        check_range("twist_ratio", self.twist_ratio, "", low=10.0)
        winds = tuple(float(u) for u in self.mean_winds)
        if not winds:
            raise ValueError("mean_winds = (); allowed: one or more mean winds in (0, 60] m/s")
        check_range("mean_winds", np.asarray(winds), "m/s", low=0.0, high=60.0, low_inclusive=False)
        if len(set(winds)) != len(winds):
            raise ValueError(f"mean_winds = {winds} m/s contains duplicates")
        check_range("samples", self.samples, "", low=1, high=10**7)
        check_range("seed", self.seed, "", low=0, high=2**31 - 1 - int(self.samples))
        check_range("wind_angle", self.wind_angle, "rad", low=0.0, high=math.pi)
        object.__setattr__(self, "wind_angle", float(self.wind_angle))
        object.__setattr__(self, "mean_winds", winds)
        object.__setattr__(self, "twist_ratio", float(self.twist_ratio))
        object.__setattr__(self, "samples", int(self.samples))
        object.__setattr__(self, "seed", int(self.seed))

    @property
    def quick(self) -> bool:
        """True on `quick_risk_layout()` (a fast look: its numbers are not the study's)."""
        return self.layout == quick_risk_layout()

    @property
    def seeds(self) -> np.ndarray:
        return np.arange(self.seed, self.seed + self.samples, dtype=np.int64)

    def scenario(self, mean_wind: float):
        """The paper-study `Scenario` of a realisation at `mean_wind` [m/s]."""
        return paper_scenarios(
            cases=(self.case,), winds=(mean_wind,), twists=(self.twist_ratio,), sudden_winds=()
        )[0]
