"""The single-run deck (`kind = "single"`): one run of the pipeline — a vehicle preset and
overrides, a paper track case, a wind, a speed — and `single_run`, the `RunSpec` and
`RunParams` it stands for (`cwjax.RunSpec.paper`, `cwjax.RunParams.paper(...).replace(...)`,
exactly the Python calls of docs/decks.md).

A measured wind (`[wind] model = "file"`, a CSV of time series or a TurbSim `.bts` file)
is checked here (the file exists, its suffix); reading it, checking that it covers the run
and running it is `cwjax.deck._wind_file` (`single_inputs`, `run_single`).

Measured irregularities come from `[track.irregularities]` (`cwjax.deck.deck_irregularities`).
Not covered yet (issue 14, later items): tracks by design segments, a measured curvature/cant
geometry file, the Chinese-hat and 1-cos gusts.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import ValidationInfo, field_validator, model_validator

from .._units import MM
from ..pipeline import RunParams, RunSpec
from ..track import PAPER_CASES, balance_cant
from ._errors import key_paths
from ._keys import DeckTable, key
from ._vehicle import VehicleTable, build_vehicle

__all__ = [
    "WIND_MODELS",
    "WIND_FILE_SUFFIXES",
    "SingleDeck",
    "single_run",
    "applied_cant",
    "vehicle_message",
]

#: `[wind] model` → `(RunSpec.scenario, RunSpec.wind)`: a turbulent or steady wind faded
#: in from the layout's onset, or the paper's sudden (turbulent) wind at a shelter exit; a
#: measured field (`file`) is faded in from the onset as the turbulent one is.
WIND_MODELS = {
    "turbulent": ("constant", "turbulent"),
    "steady": ("constant", "steady"),
    "sudden": ("sudden", "turbulent"),
    "file": ("constant", "turbulent"),
}

#: Measured wind files a deck reads (`[wind] file`): `cwjax.wind.field_from_csv`,
#: `cwjax.io.read_bts`.
WIND_FILE_SUFFIXES = (".csv", ".bts")


def _existing_file(value, info: ValidationInfo, name: str, suffixes) -> str | None:
    """`value` (a path, relative to the deck's folder) resolved, or a `ValueError` naming
    the key `name` for a wrong suffix or a missing file."""
    if value is None:
        return value
    path = Path(value).expanduser()
    folder = (info.context or {}).get("folder")
    if not path.is_absolute() and folder is not None:
        path = Path(folder) / path
    if path.suffix.lower() not in suffixes:
        raise ValueError(
            f"{name} = {value!r} has the suffix {path.suffix!r}; allowed: " + " | ".join(suffixes)
        )
    if not path.is_file():
        raise ValueError(
            f"{name} = {value!r}: no such file ({path.resolve()}); allowed: an existing "
            + " or ".join(suffixes)
            + " file"
        )
    return str(path.resolve())


class IrregularityFileTable(DeckTable):
    """[track.irregularities]: measured irregularities from a recording car's CSV
    (`cwjax.track.read_irregularities_csv`), added to the case's design track."""

    file: str | None = key(
        None,
        "CSV with a header row: a distance column and one column per channel; a relative "
        "path is relative to the deck's folder (left out: no irregularities), e.g. "
        '"recording.csv"',
    )
    distance_column: str = key("distance_m", "name of the distance column (in metres)")
    unit: Literal["m", "mm"] = key("mm", "unit of the channel columns")
    lateral: str | None = key(None, "column of the lateral alignment", example="lateral_mm")
    vertical: str | None = key(None, "column of the vertical level", example="vertical_mm")
    cross_level: str | None = key(None, "column of the cross level", example="cross_level_mm")
    gauge: str | None = key(None, "column of the gauge widening", example="gauge_mm")

    @field_validator("file")
    @classmethod
    def _file_exists(cls, value, info: ValidationInfo):
        return _existing_file(value, info, "track.irregularities.file", (".csv",))

    @model_validator(mode="after")
    def _some_channel(self):
        if self.file is not None and not self.columns():
            raise ValueError(
                "track.irregularities.file is given but no channel column; allowed: one or "
                "more of lateral, vertical, cross_level, gauge (column names)"
            )
        return self

    def columns(self) -> dict[str, str]:
        """cwjax channel → CSV column, for the channels given."""
        names = ("lateral", "vertical", "cross_level", "gauge")
        return {c: getattr(self, c) for c in names if getattr(self, c) is not None}


class TrackTable(DeckTable):
    """[track]: a case of the paper's Table 1 (curve, cant) with its two twist faults."""

    case: Literal["A", "B", "C"] = key(
        "A",
        "paper case: A R = 1000 m, 150 mm deficiency; B R = 500 m, 150 mm deficiency; "
        "C R = 1000 m, 100 mm excess",
    )
    twist_ratio: float = key(126.0, "twist faults 1:N (a +1:N and a -1:N fault)", ge=10.0)
    twist_sign: Literal[1, -1] = key(1, "sign of the first fault (+1: +1:N then -1:N)")
    radius_m: float | None = key(
        None, "curve radius R (left out: the case's)", "m", ge=10.0, le=1e7, example=1000.0
    )
    deficiency_mm: float | None = key(
        None,
        "cant deficiency D, < 0 for excess (left out: the case's); applied cant "
        "E = G V^2/(g R) - D, G = 1.5 m",
        "mm",
        ge=-300.0,
        le=300.0,
        example=150.0,
    )
    cant_mm: float | None = key(
        None,
        "applied cant E instead of deficiency_mm (then D = G V^2/(g R) - E)",
        "mm",
        ge=0.0,
        le=250.0,
        example=100.0,
    )

    irregularities: IrregularityFileTable = key(
        IrregularityFileTable(), "measured irregularities (a recording car's CSV)"
    )

    @model_validator(mode="after")
    def _one_cant(self):
        if self.deficiency_mm is not None and self.cant_mm is not None:
            raise ValueError("give deficiency_mm or cant_mm, not both")
        return self


class WindTable(DeckTable):
    """[wind]: the cross wind (towards +y, the worst side for the case's curve)."""

    model: Literal["turbulent", "steady", "sudden", "file"] = key(
        "turbulent",
        "turbulent (Kaimal/Davenport field) | steady (constant mean wind) | sudden (turbulent "
        "wind at a shelter exit, one twist fault as the car is fully out) | file (a measured "
        "field from wind.file, faded in from the onset)",
    )
    mean_wind_m_s: float = key(
        20.0,
        "mean cross wind U at 3 m (model = file: left out, the file's mean; given, the U "
        "the loads are linearised about)",
        "m/s",
        ge=0.0,
        le=60.0,
    )
    seed: int = key(0, "turbulence seed (the paper study's realisation)", ge=0, le=2**31 - 1)
    file: str | None = key(
        None,
        'with model = "file": the measured wind, a CSV of time series at track positions '
        '(time_s, u_at_<x>_m, ...) or a TurbSim .bts full field, e.g. "wind.csv"; a relative '
        "path is relative to the deck's folder (docs/wind.md)",
    )

    @field_validator("file")
    @classmethod
    def _file_exists(cls, value, info: ValidationInfo):
        return _existing_file(value, info, "wind.file", WIND_FILE_SUFFIXES)

    @model_validator(mode="after")
    def _file_with_its_model(self):
        if self.model == "file" and self.file is None:
            raise ValueError('model = "file" needs wind.file (a .csv or .bts file)')
        if self.model != "file" and self.file is not None:
            raise ValueError(
                f'wind.file is given but model = "{self.model}"; allowed: model = '
                '"file" with wind.file, or no wind.file'
            )
        return self


class RunTable(DeckTable):
    """[run]: speed and layout of the run."""

    speed_m_s: float | None = key(
        None,
        "train speed V (left out: the case's, A 44.704, B 31.2928, C 17.8816)",
        "m/s",
        ge=1.0,
        le=150.0,
        example=44.704,
    )
    quick: bool = key(
        False, "320 m layout (wind from 80 m, twists at 180 and 250 m) instead of 2 km"
    )


class OutputsTable(DeckTable):
    """[outputs]: what `cwjax run` writes besides deck.toml."""

    metrics_csv: bool = key(True, "metrics.csv: the peaks and the inputs, one row")
    metrics_json: bool = key(True, "metrics.json: the same, with the validated deck")
    csv_histories: bool = key(
        False,
        "histories.csv: distance, Q, Y, dQ/Q, Y/Q of the 8 wheels, car roll and lateral "
        "acceleration (units in the column names)",
    )


class SingleDeck(DeckTable):
    """One run of the pipeline (`cw.run`; docs/decks.md)."""

    kind: Literal["single"] = key("single", "deck kind")
    vehicle: VehicleTable = key(VehicleTable(), "vehicle")
    track: TrackTable = key(TrackTable(), "track")
    wind: WindTable = key(WindTable(), "wind")
    run: RunTable = key(RunTable(), "run")
    outputs: OutputsTable = key(OutputsTable(), "outputs")


def applied_cant(deck: SingleDeck) -> tuple[float, float, float, float]:
    """`(speed [m/s], radius [m], cant deficiency D [m], applied cant E [m])` of the run."""
    case = PAPER_CASES[deck.track.case]
    speed = float(case.speed) if deck.run.speed_m_s is None else deck.run.speed_m_s
    radius = float(case.radius) if deck.track.radius_m is None else deck.track.radius_m
    balance = float(balance_cant(radius, speed))
    if deck.track.cant_mm is not None:
        deficiency = balance - deck.track.cant_mm * MM
    elif deck.track.deficiency_mm is not None:
        deficiency = deck.track.deficiency_mm * MM
    else:
        deficiency = float(case.deficiency) - float(case.excess)
    return speed, radius, deficiency, balance - deficiency


def vehicle_message(text: str) -> str:
    """A vehicle check's message (`"car_cg_height = 9.0 m is outside …"`, `"bump_stop.
    height …"`) with the parameter named by its deck key path (`vehicle.car_cg_height`,
    `vehicle.secondary.bump_stop.height`)."""
    name = text.split(" ", 1)[0]
    if name.startswith("bump_stop."):
        name, text = "secondary." + name, "secondary." + text
    if name in key_paths(VehicleTable):
        return f"vehicle.{text}"
    return f"[vehicle] {text}"


def single_run(deck: SingleDeck) -> tuple[RunSpec, RunParams]:
    """The `(RunSpec, RunParams)` of a single-run deck (concrete, checked; nothing
    compiled): `RunSpec.paper(case, quick=, scenario=, wind=, vehicle=)` and
    `RunParams.paper(case, mean_wind=, twist_ratio=, twist_sign=, seed=).replace(speed=,
    vehicle=, radius=, cant_deficiency=)`. A speed below the slowest paper case sizes the
    grids for that speed (`min_speed`). As in `RunParams`, a speed other than the case's
    keeps the case's cant deficiency D (the applied cant E follows), unless `cant_mm` fixes
    E; a negative E is refused.

    A measured wind (`model = "file"`) is refused here: `cw.run(spec, params)` would
    synthesise a turbulent field instead of the file's; `cwjax.deck.single_inputs` and
    `run_single` run it."""
    if deck.wind.model == "file":
        raise ValueError(
            '[wind] model = "file": a measured wind runs through cwjax.deck.single_inputs and '
            "run_single (the loads from the file's field), not cwjax.run"
        )
    return spec_and_params(deck)


def spec_and_params(deck: SingleDeck) -> tuple[RunSpec, RunParams]:
    """`single_run` without its refusal of a measured wind (the spec and params of any
    wind model; for `file` the params' mean wind is the deck's `mean_wind_m_s`)."""
    try:
        vehicle = build_vehicle(deck.vehicle)
    except ValueError as err:
        raise ValueError(vehicle_message(str(err))) from None
    speed, radius, deficiency, cant = applied_cant(deck)
    where = f"at {speed:g} m/s on R = {radius:g} m"
    if not -0.3 <= deficiency <= 0.3:
        raise ValueError(
            f"[track] cant deficiency D = {deficiency / MM:.1f} mm {where} (applied cant "
            f"{cant / MM:.1f} mm); allowed: [-300, 300] mm"
        )
    if cant < 0.0:
        raise ValueError(
            f"[track] applied cant E = {cant / MM:.1f} mm {where} (deficiency "
            f"{deficiency / MM:.1f} mm); allowed: E ≥ 0 mm — give the track's cant_mm, or a "
            "deficiency_mm for this speed"
        )
    scenario, wind = WIND_MODELS[deck.wind.model]
    slowest = min(float(c.speed) for c in PAPER_CASES.values())
    spec = RunSpec.paper(
        deck.track.case,
        quick=deck.run.quick,
        scenario=scenario,
        wind=wind,
        vehicle=vehicle,
        min_speed=min(speed, slowest),
    )
    params = RunParams.paper(
        deck.track.case,
        mean_wind=deck.wind.mean_wind_m_s,
        twist_ratio=deck.track.twist_ratio,
        twist_sign=deck.track.twist_sign,
        seed=deck.wind.seed,
    ).replace(speed=speed, vehicle=vehicle, radius=radius, cant_deficiency=deficiency)
    return spec, params
