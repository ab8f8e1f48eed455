"""Study decks (`kind = "paper" | "risk" | "sensitivity" | "cwc"`): the options of the study
command of that name, spelled as its flags (underscored: `--winds-m-s` → `winds_m_s`),
grouped in tables. A deck's values are the command's defaults; `deck_options` gives the
keys the deck sets, flat, for the command line to apply (`cwjax run`, `--deck`).

The ranges below are the commands' own (stated again here so that a bad value is refused
naming its key path); the commands check the combinations (e.g. `--scheduler` with
`--devices`) themselves, still before anything compiles.
"""

from __future__ import annotations

from typing import Annotated, Literal

import annotated_types as at

from .._units import MPH
from ..pipeline import STUDY_SOLVERS
from ..studies import RISK_DEFAULT_SAMPLES as DEFAULT_SAMPLES
from ..studies import RISK_DEFAULT_WINDS as DEFAULT_WINDS
from ..studies import SENSITIVITY_PARAMETERS as PARAMETERS
from ..vehicle import PRESETS
from ._keys import DeckTable, key, table_type

__all__ = ["PaperDeck", "RiskDeck", "SensitivityDeck", "CWCDeck", "deck_options"]

Case = Literal["A", "B", "C"]
Workers = Annotated[int, at.Ge(1)]
Preset = Literal[tuple(PRESETS)]  # type: ignore[valid-type]
Formulation = Literal["reference", "condensed"]
Solver = Literal[tuple(STUDY_SOLVERS)]  # type: ignore[valid-type]


def vehicle_key():
    """The `vehicle` key of the study decks (a preset of `cwjax.vehicle.PRESETS`)."""
    return key(
        "class365_like", "vehicle preset: class365_like (the paper study's), class365_public, ..."
    )


def formulation_key():
    """The `formulation` key of the paper and risk decks."""
    return key(
        "reference",
        "vehicle formulation: reference (wheelsets dynamic on the Hertz contact) or condensed "
        "(wheelset vertical/roll quasi-static, about 3x faster)",
    )


def solver_key():
    """The `solver` key of the paper and risk decks (`cwjax.pipeline.STUDY_SOLVERS`)."""
    return key(
        "tsit5",
        "integrator: tsit5 (Tsit5, rtol 1e-6) or bosh3 (Bogacki-Shampine 3(2), rtol 1e-5, "
        "about 1.3x faster, not accurate enough where a wheel lifts: docs/performance.md)",
    )


class ComputeTable(DeckTable):
    """[compute]: where the independent runs go."""

    workers: Workers | None = key(
        None,
        "worker processes (left out: $CWJAX_WORKERS or the machine's cores; 1 = this "
        "process); results are identical for every number",
        example=2,
    )


# -- paper -------------------------------------------------------------------------------


class PaperStudyTable(DeckTable):
    """[study]: the paper's matrix (cases A-C x U 0, 10, 15, 22 m/s x twists 1:126, 1:91)."""

    quick: bool = key(False, "reduced run: 320 m track, cases A and C, U = 0 and 22 m/s")
    samples: int = key(1, "turbulence realisations (seeds S ... S+N-1) per case", ge=1)
    seed: int = key(0, "first seed S", ge=0)
    gradients: bool = key(False, "also d(peak dQ/Q)/d(mean wind) and /d(twist slope)")
    vehicle: Preset = vehicle_key()
    formulation: Formulation = formulation_key()
    solver: Solver = solver_key()
    track_stiffness_mn_m: float | None = key(
        None,
        "vertical track stiffness per wheel (62 = P2 formula; left out: rigid track)",
        "MN/m",
        ge=1.0,
        le=1e5,
        example=62.0,
    )


class PaperOutputsTable(DeckTable):
    """[outputs]: besides tables.csv, paper.nc, report.md."""

    no_figures: bool = key(False, "skip the PNG figures")
    csv_histories: bool = key(False, "one CSV of time histories per run in histories/")


class PaperDeck(DeckTable):
    """The paper's study, as `cwjax paper` (docs/paper.md)."""

    kind: Literal["paper"] = key("paper", "deck kind")
    study: PaperStudyTable = key(PaperStudyTable(), "study")
    outputs: PaperOutputsTable = key(PaperOutputsTable(), "outputs")
    compute: ComputeTable = key(ComputeTable(), "compute")


# -- risk --------------------------------------------------------------------------------

MeanWind = Annotated[float, at.Gt(0.0), at.Le(60.0)]


class RiskScenarioTable(DeckTable):
    """[scenario]: the constant-wind scenario of the paper study (twists +-1:N)."""

    case: Case = key("A", "case of the paper's Table 1")
    twist_ratio: float = key(126.0, "twist 1:N of the +-faults", ge=10.0)
    wind_angle_deg: float = key(
        90.0, "mean wind's angle to the track (90: the paper's cross wind)", "deg", ge=0.0, le=180.0
    )
    quick: bool = key(False, "a 280 m section (100 m transition) instead of 320 m (a fast look)")
    vehicle: Preset = vehicle_key()
    formulation: Formulation = formulation_key()
    solver: Solver = solver_key()


class RiskStudyTable(DeckTable):
    """[study]: the Monte Carlo sample."""

    winds_m_s: Annotated[list[MeanWind], at.MinLen(1)] = key(
        list(DEFAULT_WINDS), "mean winds, distinct", "m/s"
    )
    samples: int = key(DEFAULT_SAMPLES, "realisations per mean wind", ge=1)
    seed: int = key(0, "first seed (seeds S ... S+N-1)", ge=0)
    confidence: float = key(0.95, "confidence of the Clopper-Pearson intervals", gt=0.0, lt=1.0)


class RiskComputeTable(ComputeTable):
    """[compute]: worker processes, devices, a Dask cluster, the vmap width."""

    width: int | None = key(
        None,
        "realisations vmapped per device per call (left out: 8 CPU, 1024 GPU)",
        ge=1,
        example=8,
    )
    memory_gb: float | None = key(
        None, "memory bound per device for the width", "GB", gt=0.0, example=2.0
    )
    devices: int = key(1, "local devices to shard each block over", ge=1)
    scheduler: str | None = key(
        None, "address of a Dask scheduler (left out: run here)", example="tcp://host:8786"
    )
    local_workers: int = key(0, "Dask LocalCluster worker processes (0: none)", ge=0)


class RiskOutputsTable(DeckTable):
    """[outputs]: besides risk.csv, risk.nc, convergence.csv, failures.csv, timings.txt."""

    no_figures: bool = key(False, "skip the PNG figures")


class RiskDeck(DeckTable):
    """Monte Carlo overturning risk, as `cwjax risk` (docs/risk.md)."""

    kind: Literal["risk"] = key("risk", "deck kind")
    scenario: RiskScenarioTable = key(RiskScenarioTable(), "scenario")
    study: RiskStudyTable = key(RiskStudyTable(), "study")
    compute: RiskComputeTable = key(RiskComputeTable(), "compute")
    outputs: RiskOutputsTable = key(RiskOutputsTable(), "outputs")


# -- sensitivity -------------------------------------------------------------------------

Parameter = Literal[("all", *PARAMETERS)]  # type: ignore[valid-type]
Step = Annotated[float, at.Ge(1e-9), at.Le(0.1)]


class PointTable(DeckTable):
    """[point]: the operating point (a short section of curve around a +1:N twist)."""

    case: Case = key("A", "paper case")
    speed_mph: float | None = key(
        None,
        "train speed (left out: the case's; 5 to 120 m/s)",
        "mph",
        ge=5.0 / MPH,
        le=120.0 / MPH,
        example=100.0,
    )
    deficiency_mm: float | None = key(
        None,
        "cant deficiency, < 0 for excess (left out: the case's)",
        "mm",
        ge=-300.0,
        le=300.0,
        example=150.0,
    )
    mean_wind_m_s: float = key(20.0, "mean wind U", "m/s", gt=0.0, le=60.0)
    twist_ratio: float = key(126.0, "+1:N twist", ge=10.0)
    seed: int = key(0, "turbulence seed", ge=0)
    vehicle: Preset = vehicle_key()
    before_m: float = key(100.0, "run before the twist", "m", ge=0.0, le=5000.0)
    after_m: float = key(60.0, "run after the twist", "m", ge=0.0, le=5000.0)
    temperature: float = key(0.01, "smooth-peak temperature T", gt=0.0, le=1.0)


class GradientsTable(DeckTable):
    """[gradients]: what is differentiated and how it is checked."""

    parameters: Annotated[list[Parameter], at.MinLen(1)] = key(
        ["all"], "parameter names or all (docs/sensitivity.md)"
    )
    mode: Literal["reverse", "forward"] = key("reverse", "autodiff mode")
    fd_step: float | None = key(
        None, "relative central-difference step (left out: 1e-6)", ge=1e-8, le=0.1, example=1e-6
    )
    fd_ladder: list[Step] | None = key(
        None,
        "also central differences over these relative steps ([] = 1e-3 ... 1e-7)",
        example=[1e-3, 1e-5, 1e-7],
    )


class MonteCarloTable(DeckTable):
    """[monte_carlo]: the smoothed exceedance probability over seeds S ... S+N-1."""

    mc_samples: int = key(0, "seeds (0: none)", ge=0)
    mc_threshold: float = key(0.6, "exceedance level c", ge=-10.0, le=10.0)
    mc_tau: float = key(0.02, "sigmoid width tau", gt=0.0)


class SensitivityOutputsTable(DeckTable):
    """[outputs]: besides sensitivity.csv, sensitivity_flange_climb.csv, sensitivity.json."""

    no_figures: bool = key(False, "skip tornado.png")


class SensitivityDeck(DeckTable):
    """Autodiff sensitivities, as `cwjax sensitivity` (docs/sensitivity.md)."""

    kind: Literal["sensitivity"] = key("sensitivity", "deck kind")
    point: PointTable = key(PointTable(), "point")
    gradients: GradientsTable = key(GradientsTable(), "gradients")
    monte_carlo: MonteCarloTable = key(MonteCarloTable(), "monte_carlo")
    compute: ComputeTable = key(ComputeTable(), "compute")
    outputs: SensitivityOutputsTable = key(SensitivityOutputsTable(), "outputs")


# -- cwc ---------------------------------------------------------------------------------

Speed = Annotated[float, at.Ge(10.0), at.Le(500.0)]
WindAngle = Annotated[float, at.Gt(0.0), at.Lt(180.0)]


class CurvesTable(DeckTable):
    """[curves]: which curves (critical mean wind vs train speed)."""

    speeds_kmh: Annotated[list[Speed], at.MinLen(1)] = key(
        [120.0, 140.0, 160.0, 180.0, 200.0], "train speeds, distinct", "km/h"
    )
    vehicle: Preset = vehicle_key()
    wind_models: Annotated[list[Literal["chinese_hat", "turbulent"]], at.MinLen(1)] = key(
        ["chinese_hat", "turbulent"], "wind models, one curve each"
    )
    methods: Annotated[list[Literal["dynamic", "quasi-static"]], at.MinLen(1)] = key(
        ["dynamic", "quasi-static"], "dynamic model and/or the quasi-static oracle"
    )
    seeds: Annotated[list[Annotated[int, at.Ge(0)]], at.MinLen(1)] = key(
        [0], "turbulence seeds (several: one row each plus their mean)"
    )
    threshold: float = key(0.9, "dQ/Q0 limit", gt=0.0, le=1.0)
    wind_angle_deg: float | None = key(
        None,
        "mean wind's angle to the track (left out: 90, across it); the critical wind is the "
        "wind speed along its direction",
        "deg",
        gt=0.0,
        lt=180.0,
        example=90.0,
    )
    wind_angles_deg: Annotated[list[WindAngle], at.MinLen(1)] | None = key(
        None,
        "several wind angles, one curve each, and the worst angle per train speed",
        "deg",
        example=[30.0, 60.0, 90.0, 120.0, 150.0],
    )


class AveragingTable(DeckTable):
    """[averaging]: the sliding mean of dQ/Q."""

    averaging: Literal["distance", "time"] = key("distance", "over window_m or window_s")
    window_m: float = key(2.0, "sliding-mean window", "m", gt=0.0, le=100.0)
    window_s: float = key(0.5, "sliding-mean window", "s", gt=0.0, le=10.0)


class GustTable(DeckTable):
    """[gust]: the Chinese-hat gust."""

    gust_peak_factor: float = key(
        3.0, "peak = U (1 + factor x turbulence intensity)", ge=0.0, le=10.0
    )
    turbulence_intensity: float | None = key(
        None,
        "for the hat's peak (left out: Kaimal at 3 m, z0 = 1 mm: 0.122)",
        ge=0.0,
        le=1.0,
        example=0.122,
    )
    gust_time_constant_s: float = key(1.0, "time constant tau", "s", gt=0.0, le=30.0)


class SearchTable(DeckTable):
    """[search]: the root search on the mean wind and the solver step."""

    wind_min_m_s: float = key(5.0, "low end of the wind search", "m/s", gt=0.0, le=100.0)
    wind_max_m_s: float = key(60.0, "high end of the wind search", "m/s", gt=0.0, le=100.0)
    constant_step_s: float | None = key(
        None, "fixed solver step (left out: adaptive Tsit5)", "s", gt=0.0, example=5e-4
    )


class CWCOutputsTable(DeckTable):
    """[outputs]: besides cwc.csv, cwc_details.csv, cwc_settings.json."""

    no_figures: bool = key(False, "skip cwc.png")


class CWCDeck(DeckTable):
    """Characteristic wind curves, as `cwjax cwc` (docs/cwc.md)."""

    kind: Literal["cwc"] = key("cwc", "deck kind")
    curves: CurvesTable = key(CurvesTable(), "curves")
    averaging: AveragingTable = key(AveragingTable(), "averaging")
    gust: GustTable = key(GustTable(), "gust")
    search: SearchTable = key(SearchTable(), "search")
    compute: ComputeTable = key(ComputeTable(), "compute")
    outputs: CWCOutputsTable = key(CWCOutputsTable(), "outputs")


def deck_options(deck: DeckTable) -> dict:
    """`{option key: value}` of the keys a study deck sets (those written in the file;
    tables flattened, `kind` left out): e.g. `{"samples": 4, "no_figures": True}`."""
    out = {}
    for table in deck.model_fields_set - {"kind"}:
        value = getattr(deck, table)
        if table_type(type(deck).model_fields[table].annotation) is None:
            out[table] = value
            continue
        out |= {k: getattr(value, k) for k in value.model_fields_set}
    return out
