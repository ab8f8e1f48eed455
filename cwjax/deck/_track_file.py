"""Measured track irregularities in a single-run deck (`[track.irregularities]`): the
recording car's CSV read with `cwjax.track.read_irregularities_csv` and added to the case's
design track (`cwjax.pipeline.run_on_loads(..., irregularities=...)`).

The record must cover the wheels over the whole run: from the last wheelset at the start
(`spec.start − spec.leading_offset`) to the leading one at the end (`spec.end +
spec.leading_offset`); beyond its ends the channels would be held constant, so a shorter
record is refused, naming the distance it lacks.
"""

from __future__ import annotations

import numpy as np

from ..pipeline import RunSpec
from ..track import IrregularityChannels, read_irregularities_csv
from ._single import SingleDeck

__all__ = ["deck_irregularities"]

_KEY = "track.irregularities.file"


def deck_irregularities(deck: SingleDeck, spec: RunSpec) -> IrregularityChannels | None:
    """The measured irregularities of the deck (`None` without `[track.irregularities]
    file`), read and checked to cover the run of `spec`; a `ValueError` naming the key for
    an unreadable file or a record that does not cover the run."""
    table = deck.track.irregularities
    if table.file is None:
        return None
    columns = table.columns()
    units = {col: table.unit for col in columns.values()}
    try:
        irr = read_irregularities_csv(
            table.file, columns, distance=table.distance_column, units=units
        )
    except (OSError, ValueError) as err:
        raise ValueError(f"{_KEY} = {table.file!r}: {err}") from None
    d = np.asarray(irr.distance, float)
    need_from = spec.start - spec.leading_offset
    need_to = spec.end + spec.leading_offset
    if d[0] > need_from + 1e-9 or d[-1] < need_to - 1e-9:
        raise ValueError(
            f"{_KEY}: the record covers {d[0]:g} … {d[-1]:g} m; the run needs {need_from:g} … "
            f"{need_to:g} m (the wheelsets from the start to the end of the run)"
        )
    return irr
