"""Measured wind as a `WindField`: time series at track positions from a CSV file, or one
anemometer record applied along the track.

**CSV format** (wide, one row per sample; `field_from_csv`):

```
time_s,u_at_0.0_m,u_at_20.0_m,u_at_40.0_m
0.00,19.8,20.4,21.1
0.05,19.9,20.2,21.3
```

- the first column is `time_s` [s], strictly increasing with a uniform step (within
  `time_tolerance` of the mean step, relative); at least 2 samples;
- then one column per track position `x` [m], named `u_at_<x>_m` [m/s]: the wind
  component normal to the track (towards the track's +y, docs/conventions.md), mean
  included. Columns `v_at_<x>_m` and `w_at_<x>_m` add the lateral and vertical turbulence
  (all three at every position, or none). Positions may come in any order and must differ;
- every cell a finite number (no empty cells, no `nan`).

The field's clock starts at the first sample (`times = t − t₀`, on the exact uniform grid
`k Δt`, `Δt` the mean step), as every `WindField` does.

**One anemometer** (`field_from_anemometer`): Taylor's frozen turbulence convects a record
with the mean wind, i.e. *along the wind direction*; for a cross wind that direction is
normal to the track, so it says nothing about how the record changes *along* the track.
The record is applied unchanged at every position: a fully coherent wind (coherence 1 at
every separation), the conservative choice — the whole car sees each gust at once, with no
spatial averaging over its length (Baker et al.'s admittance still filters it in time).
"""

from __future__ import annotations

import csv
import math
import os
import re
from pathlib import Path

import numpy as np

from ._field import WindField

__all__ = ["field_from_csv", "field_from_anemometer", "check_times"]

_COLUMN = re.compile(r"^([uvw])_at_([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)_m$")


def check_times(times: np.ndarray, name, tolerance: float = 1e-3) -> float:
    """The uniform step Δt [s] of sample times `times` (n,), or a `ValueError` naming the
    first bad sample by `name(i)` (a function of the sample index: `"times[3]"`, `"time_s at
    line 5"`): fewer than 2 samples, a non-finite time, a time not above the previous one,
    a step off the mean step by more than `tolerance` (relative)."""
    times = np.asarray(times, float)
    if times.ndim != 1 or times.size < 2:
        raise ValueError(
            f"{times.size if times.ndim == 1 else times.shape} time samples; allowed: at "
            "least 2 (a time series)"
        )
    for i, t in enumerate(times):
        if not math.isfinite(t):
            raise ValueError(f"{name(i)} = {float(t)!r} s; allowed: a finite time")
    steps = np.diff(times)
    for i, d in enumerate(steps):
        if d <= 0.0:
            raise ValueError(
                f"{name(i + 1)} = {times[i + 1]:g} s is not after {name(i)} = {times[i]:g} s; "
                "allowed: strictly increasing times"
            )
    dt = float((times[-1] - times[0]) / (times.size - 1))
    off = np.abs(steps - dt) > tolerance * dt
    if np.any(off):
        i = int(np.flatnonzero(off)[0])
        raise ValueError(
            f"time step {steps[i]:g} s from {name(i)} to {name(i + 1)} against a mean step of "
            f"{dt:g} s (more than {tolerance:g} of it); allowed: a uniform time step "
            "(resample the record first)"
        )
    return dt


def field_from_csv(
    path: str | os.PathLike, *, mean_speed: float | None = None, time_tolerance: float = 1e-3
) -> WindField:
    """A `WindField` from a CSV of time series at track positions (module docstring).

    **Arguments**
    - `path`: the CSV file (comma-separated, one header line).
    - `mean_speed` [m/s]: the mean wind `U` the loads are linearised about; `None`: the
      mean of all `u` values.
    - `time_tolerance` [-]: largest relative deviation of a time step from the mean step.

    **Returns** `WindField(positions (n_p,) [m] sorted, times (n_t,) [s] from 0, u (n_p,
    n_t) [m/s], mean_speed, v, w)`. Bad input is a `ValueError` naming the file, the
    column and the line (line 1 is the header).
    """
    path = Path(path)
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty file; allowed: a header time_s,u_at_<x>_m,…")
    header = [h.strip() for h in rows[0]]
    if header[0] != "time_s":
        raise ValueError(
            f"{path}: first column {header[0]!r}; allowed: time_s (then u_at_<x>_m columns)"
        )
    columns: dict[str, dict[float, int]] = {"u": {}, "v": {}, "w": {}}
    for j, name in enumerate(header[1:], start=1):
        m = _COLUMN.match(name)
        if m is None:
            raise ValueError(
                f"{path}: column {j + 1} {name!r}; allowed: u_at_<x>_m, v_at_<x>_m or "
                "w_at_<x>_m with the track position x in metres (e.g. u_at_120.0_m)"
            )
        comp, x = m[1], float(m[2])
        if x in columns[comp]:
            raise ValueError(f"{path}: column {name!r} repeats position {x:g} m of {comp}")
        columns[comp][x] = j
    positions = sorted(columns["u"])
    if not positions:
        raise ValueError(f"{path}: no u_at_<x>_m column; allowed: at least one position")
    three = bool(columns["v"] or columns["w"])
    for comp in ("v", "w") if three else ():
        if sorted(columns[comp]) != positions:
            missing = sorted(set(positions) ^ set(columns[comp]))
            raise ValueError(
                f"{path}: {comp}_at_{missing[0]:g}_m is missing or has no u column; allowed: "
                "v and w at every position of u, or neither"
            )
    body = rows[1:]
    values = np.empty((len(body), len(header)))
    for r, row in enumerate(body):
        line = r + 2
        if len(row) != len(header):
            raise ValueError(
                f"{path}: line {line} has {len(row)} cells; allowed: {len(header)} (the header's)"
            )
        for j, cell in enumerate(row):
            try:
                v = float(cell)
            except ValueError:
                v = None
            if v is None or not math.isfinite(v):
                raise ValueError(
                    f"{path}: {header[j]} at line {line} = {cell.strip()!r}; allowed: a finite "
                    "number"
                )
            values[r, j] = v
    times = values[:, 0]
    dt = check_times(times, lambda i: f"{path}: time_s at line {i + 2}", time_tolerance)

    def block(comp):
        return np.stack([values[:, columns[comp][x]] for x in positions])

    u = block("u")
    return WindField(
        np.asarray(positions),
        dt * np.arange(times.size),
        u,
        float(u.mean()) if mean_speed is None else mean_speed,
        v=block("v") if three else None,
        w=block("w") if three else None,
    )


def field_from_anemometer(times, u, positions, mean_speed: float | None = None) -> WindField:
    """One anemometer record applied at every track position (fully coherent; module
    docstring: why not Taylor's frozen turbulence).

    **Arguments**
    - `times` (n_t,) [s]: sample times, strictly increasing, uniform step (relative
      tolerance 1e-3), n_t ≥ 2.
    - `u` (n_t,) [m/s]: the wind component normal to the track, mean included.
    - `positions` (n_p,) [m]: track positions, strictly increasing, n_p ≥ 1.
    - `mean_speed` [m/s]: `U` of the loads' linearisation; `None`: the mean of `u`.

    **Returns** `WindField(positions, times − times[0] (uniform), u tiled to (n_p, n_t))`.
    Every check runs before anything is computed (`ValueError` naming the argument).
    """
    times = np.asarray(times, float)
    u = np.asarray(u, float)
    positions = np.asarray(positions, float)
    dt = check_times(times, lambda i: f"times[{i}]")
    if u.shape != times.shape:
        raise ValueError(f"u has shape {u.shape}; allowed: {times.shape}, the shape of times")
    bad = np.flatnonzero(~np.isfinite(u))
    if bad.size:
        raise ValueError(f"u[{bad[0]}] = {float(u[bad[0]])!r} m/s; allowed: finite values")
    if positions.ndim != 1 or positions.size < 1 or not np.all(np.isfinite(positions)):
        raise ValueError(
            f"positions has shape {positions.shape}; allowed: (n_p,) finite track positions "
            "[m], n_p ≥ 1"
        )
    if np.any(np.diff(positions) <= 0.0):
        i = int(np.flatnonzero(np.diff(positions) <= 0.0)[0])
        raise ValueError(
            f"positions[{i + 1}] = {positions[i + 1]:g} m is not after positions[{i}] = "
            f"{positions[i]:g} m; allowed: strictly increasing"
        )
    if mean_speed is not None and not math.isfinite(float(mean_speed)):
        raise ValueError(f"mean_speed = {mean_speed!r} m/s; allowed: a finite speed")
    return WindField(
        positions,
        dt * np.arange(times.size),
        np.broadcast_to(u, (positions.size, u.size)).copy(),
        float(u.mean()) if mean_speed is None else mean_speed,
    )
