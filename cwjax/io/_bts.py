"""TurbSim full-field binary files (`.bts`): a cwjax `WindField` written as, and read from,
one row of TurbSim grid points along the track.

**The format** (TurbSim v2 `WrBinTURBSIM`, "FF binary" output; as read by OpenFAST
InflowWind, `openfast_toolbox.io.turbsim_file.TurbSimFile` and `pyconturb.io.bts_to_df`,
whose header layout `<h4l12fl` and data order we follow). Little endian, 70-byte header:

| bytes | type | what |
|---|---|---|
| 2 | int16 | file id: 7 (non-periodic) or 8 (periodic) |
| 4 × 4 | int32 | `nz`, `ny`, `ntower` (tower points below the grid), `nt` |
| 6 × 4 | float32 | `dz`, `dy` [m], `dt` [s], mean (hub) speed [m/s], hub height, grid bottom [m] |
| 6 × 4 | float32 | slope, offset of u, then of v, then of w |
| 4 | int32 | `nchar`, then `nchar` bytes of ASCII description |

then `nt` records of int16, one per time step: the grid (`nz` heights, bottom first, each
`ny` points in order of increasing y, each point `u, v, w`), then the `ntower` tower points
(`u, v, w`). A velocity is `(integer − offset) / slope` [m/s]; the writer chooses
`slope = 65535 / (max − min)`, `offset = −32768 − slope · min` per component (TurbSim's
scaling) and rounds to the nearest integer, so the quantisation error of a component is at
most `0.5 / slope = (max − min) / 131070` [m/s] (1.5e-4 m/s for a 20 m/s range).

**The mapping.** cwjax's `u, v, w` are TurbSim's (x downwind, y to the left looking
downwind, z up; the same right-handed wind frame). A cwjax cross wind blows towards the
track's `+y` (docs/conventions.md: track x forward, y left, z up), so TurbSim's `+y` points
*backwards* along the track: track point `j` of `n_p` is TurbSim grid column
`ny − 1 − j`, `ny = n_p`, `nz = 1`, `dy` = the point spacing, `dz = dy` (unused with one
height), hub height and grid bottom = `height` (default 3 m, the paper's). Limits: the
points must be evenly spaced (a TurbSim grid is), the time step uniform; a TurbSim file
with `nz > 1` is read at one height (`row`, default the one nearest the hub); tower points
are skipped. TurbSim's y grid is centred on the hub and says nothing of where the track
is: the writer records the first track position, the exact `dy`, `dt` and the components
in the description (`cwjax: x0_m=… dx_m=… dt_s=… components=…`), which `read_bts` uses
when present (float32 header values otherwise; a foreign file's first point is then at
`start`, default 0 m).
"""

from __future__ import annotations

import os
import re
import struct
from pathlib import Path

import numpy as np

from .._version import __version__
from ..wind import WindField
from ._atomic import atomic_path

__all__ = ["write_bts", "read_bts", "bts_quantisation"]

HEADER = struct.Struct("<h4l12fl")  # id, nz, ny, ntower, nt, 12 float32, nchar: 70 bytes
INT_MIN, INT_RANGE = -32768, 65535
_TAG = re.compile(r"cwjax: x0_m=(\S+) dx_m=(\S+) dt_s=(\S+) components=(u|uvw)(?:\s|$)")


def _scaling(values: np.ndarray) -> tuple[np.float32, np.float32]:
    """TurbSim's `(slope, offset)` of one component, as float32 (what the file stores)."""
    lo, hi = float(values.min()), float(values.max())
    if hi - lo <= 1e-9 * max(1.0, abs(lo)):
        return np.float32(1.0), np.float32(-lo)  # constant: stored as 0, read back exactly
    slope = np.float32(INT_RANGE / (hi - lo))
    return slope, np.float32(INT_MIN - float(slope) * lo)


def bts_quantisation(field: WindField) -> dict[str, float]:
    """The largest int16 quantisation error [m/s] of each component of `field` written as
    `.bts` (`0.5 / slope`; module docstring); `v`, `w` only for a three-component field."""
    out = {}
    for name in ("u", "v", "w"):
        arr = getattr(field, name)
        if arr is not None:
            slope, _ = _scaling(np.asarray(arr, float))
            out[name] = 0.5 / float(slope)
    return out


def _even_spacing(positions: np.ndarray) -> float:
    if positions.ndim != 1 or positions.size < 2:
        raise ValueError(
            f"field.positions has shape {positions.shape}; allowed: at least 2 points along "
            "the track (a TurbSim grid row)"
        )
    steps = np.diff(positions)
    spacing = float(steps.mean())
    bad = np.flatnonzero(np.abs(steps - spacing) > 1e-6 * max(spacing, 1.0))
    if spacing <= 0.0 or bad.size:
        i = int(bad[0]) if bad.size else 0
        raise ValueError(
            f"field.positions are not evenly spaced: {positions[i + 1] - positions[i]:g} m "
            f"between {positions[i]:g} m and {positions[i + 1]:g} m against a mean spacing of "
            f"{spacing:g} m; allowed: evenly spaced points (a TurbSim grid, dy = spacing)"
        )
    return spacing


def write_bts(
    path: str | os.PathLike,
    field: WindField,
    *,
    height: float = 3.0,
    periodic: bool = False,
    description: str = "",
) -> Path:
    """Write `field` as a TurbSim full-field binary file (module docstring), atomically.

    **Arguments**
    - `path`: the file (`.bts`).
    - `field`: a `cwjax.wind.WindField`, `positions` (n_p,) [m] evenly spaced, `times`
      (n_t,) [s] uniform, `u` (n_p, n_t) [m/s] and, for a three-component field, `v`, `w`
      (n_p, n_t) [m/s]; a one-component field is written with `v = w = 0`.
    - `height` [m] > 0: the height of the row (hub height and grid bottom in the header).
    - `periodic`: file id 8 (periodic in time) instead of 7.
    - `description`: text put before the cwjax tag in the description string (ASCII).

    **Returns** the path. The int16 quantisation error is at most `bts_quantisation(field)`
    per component.

    Source: the TurbSim v2 binary layout (module docstring).
    """
    positions = np.asarray(field.positions, float)
    times = np.asarray(field.times, float)
    u = np.asarray(field.u, float)
    spacing = _even_spacing(positions)
    n_p, n_t = u.shape
    if n_t < 2 or times.shape != (n_t,):
        raise ValueError(f"field.times has shape {times.shape}; allowed: ({n_t},), n_t ≥ 2")
    dt = float(times[1] - times[0])
    if np.any(np.abs(np.diff(times) - dt) > 1e-6 * dt):
        raise ValueError("field.times is not uniform; allowed: a uniform time step (TurbSim dt)")
    if not height > 0.0:
        raise ValueError(f"height = {height!r} m; allowed: > 0 m")
    three = field.v is not None and field.w is not None
    comps = (
        [u, np.asarray(field.v, float), np.asarray(field.w, float)]
        if three
        else [
            u,
            np.zeros_like(u),
            np.zeros_like(u),
        ]
    )
    for name, arr in zip("uvw", comps, strict=True):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"field.{name} has non-finite values; allowed: finite [m/s]")
    scales = [_scaling(a) for a in comps]
    # (n_t, ny, 3) with TurbSim's y reversed against the track (module docstring)
    data = np.empty((n_t, n_p, 3), dtype=np.int16)
    for k, (arr, (slope, offset)) in enumerate(zip(comps, scales, strict=True)):
        ints = np.rint(arr[::-1].T * float(slope) + float(offset))
        data[:, :, k] = np.clip(ints, INT_MIN, INT_MIN + INT_RANGE).astype(np.int16)
    tag = (
        f"cwjax: x0_m={float(positions[0])!r} dx_m={spacing!r} dt_s={dt!r} "
        f"components={'uvw' if three else 'u'}"
    )
    text = (f"{description.strip()} " if description.strip() else "") + (
        f"Written by cwjax {__version__}; track points along -y. {tag}"
    )
    desc = text.encode("ascii")
    header = HEADER.pack(
        8 if periodic else 7,
        1,
        n_p,
        0,
        n_t,
        spacing,
        spacing,
        dt,
        float(field.mean_speed),
        height,
        height,
        *[x for s in scales for x in s],
        len(desc),
    )
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        f.write(header)
        f.write(desc)
        f.write(data.astype("<i2").tobytes())
    return Path(path)


def read_bts(
    path: str | os.PathLike, *, start: float | None = None, row: int | None = None
) -> WindField:
    """Read a TurbSim full-field binary file as a `WindField` along the track.

    **Arguments**
    - `path`: a `.bts` file (TurbSim v2, id 7 or 8; module docstring).
    - `start` [m]: track position of the first point (TurbSim's largest y); `None`: the
      cwjax tag's `x0_m` if the file has one, else 0 m.
    - `row`: which grid height (0 = bottom) to read from a file with `nz > 1`; `None`: the
      one nearest the hub height.

    **Returns** `WindField(positions (ny,) [m], times (nt,) [s], u (ny, nt) [m/s],
    mean_speed = the header's mean speed, v, w)`; `v` and `w` are `None` for a file cwjax
    wrote from a one-component field (tag `components=u`).
    """
    path = Path(path)
    raw = path.read_bytes()
    if len(raw) < HEADER.size:
        raise ValueError(f"{path}: {len(raw)} bytes, shorter than a TurbSim header (70 bytes)")
    ident, nz, ny, ntower, nt, dz, dy, dt, uhub, zhub, zbottom, *rest = HEADER.unpack_from(raw)
    scales, nchar = np.asarray(rest[:6], float).reshape(3, 2), rest[6]
    if ident not in (7, 8):
        raise ValueError(f"{path}: file id {ident}; allowed: 7 or 8 (TurbSim v2 full field)")
    if min(nz, ny, nt) < 1 or ntower < 0 or nchar < 0:
        raise ValueError(f"{path}: grid nz={nz} ny={ny} ntower={ntower} nt={nt}: not a .bts file")
    desc = raw[HEADER.size : HEADER.size + nchar].decode("ascii", errors="replace")
    body = HEADER.size + nchar
    per_step = 3 * (nz * ny + ntower)
    need = body + 2 * per_step * nt
    if len(raw) < need:
        raise ValueError(f"{path}: {len(raw)} bytes; the header needs {need} (file cut short?)")
    ints = np.frombuffer(raw, dtype="<i2", count=per_step * nt, offset=body).reshape(nt, -1)
    grid = ints[:, : 3 * nz * ny].reshape(nt, nz, ny, 3).astype(float)
    vel = (grid - scales[:, 1]) / scales[:, 0]  # (nt, nz, ny, 3) [m/s]
    if row is None:
        row = int(np.argmin(np.abs(zbottom + dz * np.arange(nz) - zhub)))
    if not 0 <= row < nz:
        raise ValueError(f"row = {row}; allowed: 0 … {nz - 1} (the file's heights)")
    tag = _TAG.search(desc)
    x0, dx, step = (float(tag[1]), float(tag[2]), float(tag[3])) if tag else (0.0, dy, dt)
    if tag and not (np.isclose(dx, dy, rtol=1e-6) and np.isclose(step, dt, rtol=1e-6)):
        x0, dx, step = x0, float(dy), float(dt)  # tag from another grid: trust the header
    x0 = x0 if start is None else float(start)
    if ny > 1 and not dx > 0.0:
        raise ValueError(f"{path}: dy = {dy} m; allowed: > 0 m for ny = {ny} points")
    if not step > 0.0:
        raise ValueError(f"{path}: dt = {dt} s; allowed: > 0 s")
    track = vel[:, row, ::-1, :]  # (nt, n_p, 3): TurbSim's y reversed (module docstring)
    one = tag is not None and tag[4] == "u"
    return WindField(
        x0 + dx * np.arange(ny),
        step * np.arange(nt),
        track[:, :, 0].T.copy(),
        float(uhub),
        v=None if one else track[:, :, 1].T.copy(),
        w=None if one else track[:, :, 2].T.copy(),
    )
