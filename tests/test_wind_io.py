"""Measured wind in, TurbSim full fields in and out (issue 14 item 2, issue 16 item 5).

- `.bts` round trip (`cwjax.io.write_bts` → `read_bts`): the same grid exactly and the
  same velocities within the int16 quantisation `0.5 / slope = (max − min) / 131070` of
  each component, which the error must reach (it is a real int16 file, not a copy);
- an independent reader, `pyconturb.io.bts_to_df` (a dev-only dependency), reads our
  file to the same numbers (with TurbSim's y reversed against the track: docs/wind.md);
  and `read_bts` reads a file built byte by byte here from the format description
  (several heights, tower points, no cwjax tag). (pyconturb's own writer, `df_to_bts`,
  fails under NumPy 2 — an array assigned to a scalar — so it cannot be the writer.)
- `field_from_csv` and `field_from_anemometer`: the values, and one clear error for each
  bad input (naming the column and line), raised before anything is computed.
"""

from __future__ import annotations

import numpy as np
import pytest

import cwjax as cw
from cwjax.io import bts_quantisation, read_bts, write_bts
from cwjax.wind import WindField, field_from_anemometer, field_from_csv


def _field(components: str = "uvw", n_p: int = 6, n_t: int = 400) -> WindField:
    """A random field: U = 20 m/s + turbulence (σ_u 3, σ_v 2, σ_w 1.5 m/s), points 20 m
    apart from 100 m, 0.05 s step."""
    rng = np.random.default_rng(7)
    positions = 100.0 + 20.0 * np.arange(n_p)
    times = 0.05 * np.arange(n_t)
    u = 20.0 + 3.0 * rng.standard_normal((n_p, n_t))
    if components == "u":
        return WindField(positions, times, u, 20.0)
    v = 2.0 * rng.standard_normal((n_p, n_t))
    w = 1.5 * rng.standard_normal((n_p, n_t))
    return WindField(positions, times, u, 20.0, v, w)


def test_bts_round_trip_is_exact_but_for_the_int16_quantisation(tmp_path):
    field = _field()
    path = write_bts(tmp_path / "field.bts", field)
    back = read_bts(path)
    np.testing.assert_array_equal(back.positions, field.positions)
    np.testing.assert_array_equal(back.times, field.times)
    assert float(back.mean_speed) == 20.0
    bound = bts_quantisation(field)
    for c in "uvw":
        a, b = np.asarray(getattr(field, c)), np.asarray(getattr(back, c))
        span = a.max() - a.min()
        assert bound[c] == pytest.approx(span / 131070, rel=1e-6)  # 0.5 / (65535 / span)
        err = np.abs(b - a).max()
        assert err <= bound[c] * (1 + 1e-9)
        assert err > 0.9 * bound[c]  # the file holds int16 steps, not the floats
    # 1.52e-4 m/s for u here (σ_u = 3 m/s, span ≈ 20 m/s)
    assert bound["u"] < 2e-4


def test_a_one_component_field_round_trips_without_v_and_w(tmp_path):
    field = _field("u")
    back = read_bts(write_bts(tmp_path / "u.bts", field, height=4.0))
    assert back.v is None and back.w is None
    err = np.abs(np.asarray(back.u) - np.asarray(field.u)).max()
    assert err <= bts_quantisation(field)["u"] * (1 + 1e-9)
    # with another start along the track
    moved = read_bts(tmp_path / "u.bts", start=0.0)
    np.testing.assert_array_equal(moved.positions, 20.0 * np.arange(6))


def test_uneven_points_and_times_are_refused(tmp_path):
    field = _field()
    bent = WindField(field.positions.at[3].add(1.0), field.times, field.u, 20.0)
    with pytest.raises(ValueError, match="not evenly spaced: 21 m between 140 m and 161 m"):
        write_bts(tmp_path / "x.bts", bent)
    assert not (tmp_path / "x.bts").exists()
    with pytest.raises(ValueError, match="file id 3; allowed: 7 or 8"):
        (tmp_path / "bad.bts").write_bytes(b"\x03\x00" + bytes(100))
        read_bts(tmp_path / "bad.bts")


def test_pyconturb_reads_our_file(tmp_path):
    """pyconturb's `bts_to_df` (its own header struct, float32 arithmetic) gives our
    velocities: TurbSim point p is track point n_p − 1 − p."""
    pio = pytest.importorskip("pyconturb.io")
    field = _field()
    write_bts(tmp_path / "ours.bts", field)
    df = pio.bts_to_df(str(tmp_path / "ours.bts"))
    bound = bts_quantisation(field)
    n_p = field.u.shape[0]
    np.testing.assert_allclose(df.index.values, field.times, atol=1e-6)
    for c in "uvw":
        ours = np.asarray(getattr(field, c))
        theirs = np.stack([df[f"{c}_p{p}"].values for p in range(n_p)])[::-1]
        # pyconturb works in float32: |u| ≤ 35 m/s rounds by ≤ 35 · 2⁻²³ ≈ 4e-6 per step
        assert np.abs(theirs - ours).max() <= bound[c] + 1e-5


def test_we_read_a_foreign_file_with_several_heights_and_tower_points(tmp_path):
    """A file built here byte by byte from the format description (struct, no cwjax
    code): 3 heights × 4 points, 2 tower points, no cwjax tag. `read_bts` takes the row
    at the hub height, skips the tower points, reverses TurbSim's y and starts at 0 m."""
    import struct

    nz, ny, ntower, nt = 3, 4, 2, 5
    slope = np.array([1000.0, 2000.0, 4000.0])
    offset = np.array([-20000.0, 0.0, 100.0])
    rng = np.random.default_rng(1)
    grid = rng.integers(-30000, 30000, size=(nt, nz, ny, 3)).astype("<i2")
    tower = rng.integers(-30000, 30000, size=(nt, ntower, 3)).astype("<i2")
    text = b"generated by hand"
    header = struct.pack("<h4l12fl", 7, nz, ny, ntower, nt, 2.0, 5.0, 0.25, 17.0, 5.0, 3.0,
                         *np.stack([slope, offset], axis=1).ravel(), len(text))  # fmt: skip
    body = b"".join(grid[k].tobytes() + tower[k].tobytes() for k in range(nt))
    (tmp_path / "hand.bts").write_bytes(header + text + body)
    field = read_bts(tmp_path / "hand.bts")  # hub 5 m = bottom 3 m + 1 × dz: row 1
    np.testing.assert_array_equal(field.positions, [0.0, 5.0, 10.0, 15.0])
    np.testing.assert_array_equal(field.times, 0.25 * np.arange(nt))
    assert float(field.mean_speed) == 17.0
    for k, c in enumerate("uvw"):
        want = (grid[:, 1, ::-1, k].T - offset[k]) / slope[k]
        np.testing.assert_allclose(np.asarray(getattr(field, c)), want, rtol=1e-12)
    bottom = read_bts(tmp_path / "hand.bts", row=0, start=100.0)
    np.testing.assert_array_equal(bottom.positions, [100.0, 105.0, 110.0, 115.0])
    np.testing.assert_allclose(bottom.u, (grid[:, 0, ::-1, 0].T + 20000.0) / 1000.0)
    (tmp_path / "cut.bts").write_bytes((header + text + body)[:-2])
    with pytest.raises(ValueError, match="cut short"):
        read_bts(tmp_path / "cut.bts")


# -- CSV and anemometer ------------------------------------------------------------------


def _csv(path, header, rows):
    path.write_text("\n".join([",".join(header)] + [",".join(map(str, r)) for r in rows]) + "\n")
    return path


def test_field_from_csv_reads_positions_times_and_values(tmp_path):
    rows = [[0.5 + 0.1 * k, 20 + k, 21 - k, 19.5] for k in range(4)]
    path = _csv(tmp_path / "w.csv", ["time_s", "u_at_40.0_m", "u_at_0_m", "u_at_20.0_m"], rows)
    field = field_from_csv(path)
    np.testing.assert_array_equal(field.positions, [0.0, 20.0, 40.0])  # sorted
    np.testing.assert_allclose(field.times, [0.0, 0.1, 0.2, 0.3], atol=1e-15)  # from 0
    np.testing.assert_array_equal(field.u[2], [20, 21, 22, 23])
    np.testing.assert_array_equal(field.u[0], [21, 20, 19, 18])
    assert float(field.mean_speed) == pytest.approx(np.mean(np.asarray(rows)[:, 1:]))
    assert field.v is None
    three = _csv(
        tmp_path / "uvw.csv",
        ["time_s", "u_at_0_m", "v_at_0_m", "w_at_0_m"],
        [[0.0, 20, 1, -1], [0.1, 21, 2, -2]],
    )
    f3 = field_from_csv(three, mean_speed=20.0)
    assert float(f3.mean_speed) == 20.0
    np.testing.assert_array_equal(f3.w, [[-1, -2]])


@pytest.mark.parametrize(
    "header, rows, message",
    [
        (["time", "u_at_0_m"], [[0, 1], [1, 1]], "first column 'time'; allowed: time_s"),
        (["time_s", "u_0"], [[0, 1], [1, 1]], "column 2 'u_0'; allowed: u_at_<x>_m"),
        (["time_s", "u_at_0_m"], [[0, 1]], "1 time samples; allowed: at least 2"),
        (["time_s", "u_at_0_m"], [[0, 1], [0.1, 1], [0.1, 1]],
         "time_s at line 4 = 0.1 s is not after .*time_s at line 3 = 0.1 s"),
        (["time_s", "u_at_0_m"], [[0, 1], [0.1, 1], [0.25, 1], [0.3, 1]],
         "time step 0.15 s from .*line 3 to .*line 4 against a mean step of 0.1 s"),
        (["time_s", "u_at_0_m", "u_at_5_m"], [[0, 1, 2], [0.1, 1, "nan"]],
         "u_at_5_m at line 3 = 'nan'; allowed: a finite number"),
        (["time_s", "u_at_0_m"], [[0, 1], [0.1, ""]], "u_at_0_m at line 3 = ''"),
        (["time_s", "u_at_0_m", "v_at_0_m"], [[0, 1, 2], [0.1, 1, 2]],
         "w_at_0_m is missing"),
    ],
)  # fmt: skip
def test_field_from_csv_names_the_bad_column_or_line(tmp_path, header, rows, message):
    path = _csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(ValueError, match=message):
        field_from_csv(path)


def test_anemometer_record_is_the_same_at_every_position():
    t = 10.0 + 0.05 * np.arange(200)
    u = 20.0 + np.sin(t)
    field = field_from_anemometer(t, u, [-50.0, 50.0, 500.0])
    np.testing.assert_allclose(field.times, 0.05 * np.arange(200), atol=1e-12)
    for row in np.asarray(field.u):
        np.testing.assert_array_equal(row, u)
    assert float(field.mean_speed) == pytest.approx(u.mean())
    # the wind a train meets: the record at every place (fully coherent)
    seen = cw.wind.seen_by_train(field, 40.0, stations=np.array([0.0, -20.0]))
    np.testing.assert_allclose(seen.u[:, 0], seen.u[:, 1], rtol=0, atol=1e-12)


@pytest.mark.parametrize(
    "times, u, positions, message",
    [
        ([0.0], [1.0], [0.0], "1 time samples; allowed: at least 2"),
        ([0.0, 0.1, 0.05], [1.0, 1.0, 1.0], [0.0], r"times\[2\] = 0.05 s is not after"),
        ([0.0, 0.1, 0.2], [1.0, np.nan, 1.0], [0.0], r"u\[1\] = nan m/s"),
        ([0.0, 0.1, 0.2], [1.0, 1.0], [0.0], r"u has shape \(2,\); allowed: \(3,\)"),
        ([0.0, 0.1], [1.0, 1.0], [10.0, 5.0], r"positions\[1\] = 5 m is not after"),
        ([0.0, 0.1], [1.0, 1.0], [], r"positions has shape \(0,\)"),
    ],
)
def test_anemometer_input_is_checked_first(times, u, positions, message):
    with pytest.raises(ValueError, match=message):
        field_from_anemometer(np.asarray(times), np.asarray(u), np.asarray(positions))
