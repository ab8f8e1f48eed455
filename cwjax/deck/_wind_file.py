"""A single run on a measured wind (`[wind] model = "file"`): the deck's file read as a
`WindField` (`cwjax.wind.field_from_csv` for `.csv`, `cwjax.io.read_bts` for `.bts`),
checked to cover the run, and the run computed from it with the pipeline's public steps:

```python
field = cw.wind.field_from_csv("wind.csv")             # or cw.io.read_bts("wind.bts")
loads = cw.pipeline.aero_loads(spec, params, field)    # faded in from the layout's onset
metrics = cw.pipeline.run_on_loads(spec, params, loads)
```

**Coverage.** The field is faded in from the layout's onset (`WithOnset`, as the turbulent
model), so it must reach from the onset to the car's nose at the end of the run, `end +
L/2` [m], and last the run, `(end − start) / V` [s] (the car centre runs from `start` to
`end` at speed V); a `WindField` holds its end values outside, which would be a silent
steady wind, so a shorter field is refused with the distance or time it lacks. A field of
one position applies along the whole track (as `cwjax.wind.field_from_anemometer`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io import read_bts
from ..metrics import RunMetrics
from ..pipeline import RunParams, RunSpec, aero_loads, run, run_on_loads, wind_field
from ..wind import WindField, field_from_csv
from ._single import SingleDeck, spec_and_params

__all__ = ["deck_field", "check_coverage", "single_inputs", "run_single"]


def deck_field(deck: SingleDeck) -> WindField:
    """The measured `WindField` of a `model = "file"` deck (its `mean_speed` the deck's
    `mean_wind_m_s` where the deck gives it, else the file's). `ValueError` naming
    `wind.file` for a file that cannot be read."""
    path = Path(deck.wind.file)
    try:
        field = read_bts(path) if path.suffix.lower() == ".bts" else field_from_csv(path)
    except (OSError, ValueError) as err:
        raise ValueError(f"wind.file = {deck.wind.file!r}: {err}") from None
    if "mean_wind_m_s" in deck.wind.model_fields_set:
        field = WindField(
            field.positions, field.times, field.u, deck.wind.mean_wind_m_s, field.v, field.w
        )
    return field


def check_coverage(spec: RunSpec, params: RunParams, field: WindField, source="wind.file"):
    """A `ValueError` naming `source`, the distance or time and what the run needs, unless
    `field` covers the run of `spec` at `params.speed` (module docstring)."""
    speed = float(np.asarray(params.speed))
    onset = spec.layout.onset
    # without an onset the wind blows from the car's rear end at the start
    rear = spec.nose_start - spec.car_length
    need_from = max(0.0, rear) if onset is None else float(onset)
    need_to = spec.end + 0.5 * spec.car_length
    need_time = (spec.end - spec.start) / speed
    x = np.asarray(field.positions, float)
    t = np.asarray(field.times, float)
    tol = 1e-9
    if x.size > 1 and x[0] > need_from + tol:
        raise ValueError(
            f"{source}: the field starts at {x[0]:g} m along the track; the run needs wind "
            f"from the onset at {need_from:g} m to {need_to:g} m"
        )
    if x.size > 1 and x[-1] < need_to - tol:
        raise ValueError(
            f"{source}: the field ends at {x[-1]:g} m along the track; the run needs wind "
            f"up to {need_to:g} m (the car's nose at the end of the run, {spec.end:g} m + "
            f"half the {spec.car_length:g} m car)"
        )
    if t[-1] < need_time - tol:
        raise ValueError(
            f"{source}: the field lasts {t[-1]:g} s; the run needs {need_time:g} s "
            f"({spec.end - spec.start:g} m at {speed:g} m/s)"
        )


def single_inputs(deck: SingleDeck) -> tuple[RunSpec, RunParams, WindField | None]:
    """`(spec, params, field)` of a single-run deck, every check done, nothing compiled:
    `field` is the measured field of a `model = "file"` deck (read, covering the run; the
    params' `mean_wind` its mean speed), `None` for the other models (`single_run`)."""
    spec, params = spec_and_params(deck)
    if deck.wind.model != "file":
        return spec, params, None
    field = deck_field(deck)
    check_coverage(spec, params, field)
    return spec, params.replace(mean_wind=float(field.mean_speed)), field


def run_single(
    spec: RunSpec, params: RunParams, field: WindField | None = None, irregularities=None
) -> RunMetrics:
    """The `RunMetrics` of `single_inputs`' result: `cw.run(spec, params)`, or with a
    measured `field` `run_on_loads(spec, params, aero_loads(spec, params, field))`; with
    measured track `irregularities` (`deck_irregularities`) the loads of the run's own wind
    (the synthesised field, or `field`) on the track with them."""
    if field is None and irregularities is None:
        return run(spec, params)
    if field is None:
        field = wind_field(spec, params)
    return run_on_loads(spec, params, aero_loads(spec, params, field), irregularities)
