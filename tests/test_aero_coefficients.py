"""Mean force coefficients, the Class 365 preset and quasi-steady loads."""

import csv
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import least_squares

import cwjax as cw
from cwjax._units import MPH

SEED_CSV = Path(__file__).resolve().parent / "data" / "paper_side_force_levels.csv"


def _seed_levels():
    """The five seed points read from tests/data (levels read off the paper's Figures 7 and
    8, docs/method.md §3), checked against the copy built into the package."""
    with open(SEED_CSV) as fh:
        rows = list(csv.DictReader(line for line in fh if not line.startswith("#")))
    data = np.array(
        [
            [float(r["mean_wind_m_s"]), float(r["train_speed_mph"]), float(r["side_force_N"])]
            for r in rows
        ]
    )
    np.testing.assert_array_equal(data, cw.aero.SEED_SIDE_FORCE_LEVELS)
    return data


def test_seed_side_force_levels_within_3_percent():
    data = _seed_levels()
    c = cw.aero.class365_leading_car()
    force = cw.aero.quasi_steady_side_force(c, data[:, 0], data[:, 1] * MPH)
    rel = np.asarray(force) / data[:, 2] - 1.0
    assert np.max(np.abs(rel)) < 0.03
    assert np.max(np.abs(rel)) < 0.015  # what the fit actually achieves


def test_preset_constants_are_the_least_squares_fit():
    """Re-derive slope and knee with SciPy from the seed points (independent of the preset)."""
    data = _seed_levels()
    u, v, f = data[:, 0], data[:, 1] * MPH, data[:, 2]
    yaw = np.arctan2(u, v)
    cs = f / (0.5 * 1.225 * (u**2 + v**2) * 10.0)
    bp = np.pi / 2

    def model(p):
        s, bk = p
        c = np.clip(yaw, bk, bp)
        return s * np.minimum(yaw, bp) - s * (c - bk) ** 2 / (2 * (bp - bk))

    res = least_squares(lambda p: np.log(model(p) / cs), [7.0, 0.6], xtol=1e-14, ftol=1e-14)
    preset = cw.aero.class365_leading_car().side
    np.testing.assert_allclose(res.x, [float(preset.slope), float(preset.knee_yaw)], rtol=1e-6)


def test_lift_and_roll_ratios_and_signs():
    c = cw.aero.class365_leading_car()
    u, v = np.array([5.0, 15.0, 22.0]), 44.704
    side = cw.aero.quasi_steady_side_force(c, u, v)
    lift = cw.aero.quasi_steady_lift(c, u, v)
    roll = cw.aero.quasi_steady_roll_moment(c, u, v)
    np.testing.assert_allclose(lift / side, 0.27, rtol=1e-12)
    np.testing.assert_allclose(roll / side, -1.42, rtol=1e-12)  # right-handed about +x
    # mirrored wind: side and roll flip, lift stays
    np.testing.assert_allclose(cw.aero.quasi_steady_side_force(c, -u, v), -side, rtol=1e-12)
    np.testing.assert_allclose(cw.aero.quasi_steady_lift(c, -u, v), lift, rtol=1e-12)
    np.testing.assert_allclose(cw.aero.quasi_steady_roll_moment(c, -u, v), -roll, rtol=1e-12)


def test_two_regime_curve_is_c1_and_level():
    curve = cw.aero.TwoRegimeCurve(2.0, 0.5, 1.2)
    d = jax.vmap(jax.grad(curve))
    for x in (0.5, 1.2):
        left, right = d(jnp.array([x - 1e-7, x + 1e-7]))
        assert abs(left - right) < 1e-5
    np.testing.assert_allclose(d(jnp.array([0.2, 1.3, 1.5])), [2.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(curve(0.3), 0.6)
    np.testing.assert_allclose(curve(1.5), 2.0 * (0.5 + 1.2) / 2)
    # mid-blend value against the closed form
    np.testing.assert_allclose(curve(0.9), 2.0 * 0.9 - 2.0 * 0.4**2 / (2 * 0.7))


def test_tabulated_curve_matches_scipy_hermite_and_is_exact_for_quadratics():
    yaw = np.array([0.0, 0.1, 0.25, 0.5, 0.8, 1.2])
    vals = 1.0 + 0.5 * yaw - 2.0 * yaw**2
    curve = cw.aero.TabulatedCurve(yaw, vals)
    x = np.linspace(0.0, 1.2, 101)
    h = np.diff(yaw)
    d = np.diff(vals) / h
    slopes = np.concatenate([[d[0]], (h[1:] * d[:-1] + h[:-1] * d[1:]) / (h[1:] + h[:-1]), [d[-1]]])
    np.testing.assert_allclose(curve(x), CubicHermiteSpline(yaw, vals, slopes)(x), atol=1e-12)
    # 3-point slopes are exact for a quadratic, so the interpolant is exact between interior
    # nodes (the end slopes are one-sided secants)
    inner = x[(x > 0.1) & (x < 0.8)]
    np.testing.assert_allclose(curve(inner), 1.0 + 0.5 * inner - 2.0 * inner**2, atol=1e-12)


def test_table_from_csv_roundtrip_and_symmetry(tmp_path):
    path = tmp_path / "coef.csv"
    path.write_text(
        "# test table\nyaw_deg,C_S,C_L,C_M\n0,0,0.1,0\n15,1.2,0.3,0.5\n30,2.6,0.6,1.1\n"
        "60,4.5,1.0,2.0\n90,5.0,1.1,2.2\n"
    )
    c = cw.aero.AeroCoefficients.from_csv(path)
    np.testing.assert_allclose(c.side_coefficient(np.deg2rad(30.0)), 2.6)
    np.testing.assert_allclose(c.side_coefficient(-np.deg2rad(30.0)), -2.6)
    np.testing.assert_allclose(c.lift_coefficient(-np.deg2rad(15.0)), 0.3)
    # odd side curve: C¹ through 0; even lift: zero slope at 0
    g_side = jax.grad(c.side_coefficient)
    np.testing.assert_allclose(g_side(1e-9), g_side(-1e-9), rtol=1e-9)
    np.testing.assert_allclose(jax.grad(c.lift_coefficient)(0.0), 0.0, atol=1e-14)
    # gradient in yaw versus central finite differences
    y0, eps = 0.4, 1e-6
    fd = (c.side_coefficient(y0 + eps) - c.side_coefficient(y0 - eps)) / (2 * eps)
    np.testing.assert_allclose(g_side(y0), fd, rtol=1e-7)


def test_transfer_roll_moment_matches_cross_product():
    rng = np.random.default_rng(0)
    m_o, fy, fz, py, pz = rng.normal(size=5)
    # M_P = M_O + (O - P) x F, x component
    expected = m_o + np.cross(-np.array([0.0, py, pz]), np.array([0.0, fy, fz]))[0]
    np.testing.assert_allclose(cw.aero.transfer_roll_moment(m_o, fy, fz, py, pz), expected)


def test_bad_inputs_raise_clear_errors(tmp_path):
    with pytest.raises(ValueError, match="area"):
        cw.aero.AeroCoefficients.from_table(
            [0.0, 0.5], [0.0, 1.0], [0.0, 0.1], [0.0, 0.4], area=-1.0
        )
    c = cw.aero.AeroCoefficients.from_table([0.0, 0.5], [0.0, 1.0], [0.0, 0.1], [0.0, 0.4])
    with pytest.raises(ValueError, match=r"\|yaw\|.*rad"):
        cw.aero.quasi_steady_side_force(c, 40.0, 44.704)  # yaw 42° > 28.6° table end
    with pytest.raises(ValueError, match="train_speed"):
        cw.aero.quasi_steady_side_force(c, 10.0, 0.0)
    with pytest.raises(ValueError, match="odd"):
        cw.aero.AeroCoefficients.from_table([0.0, 0.5], [0.1, 1.0], [0.0, 0.1], [0.0, 0.4])
    with pytest.raises(ValueError, match="strictly increasing"):
        cw.aero.TabulatedCurve([0.0, 0.5, 0.4], [0.0, 1.0, 2.0])
    bad = tmp_path / "bad.csv"
    bad.write_text("yaw_deg,C_S,C_L,C_M\n0,0,0,0\n30,nan,0.2,0.3\n")
    with pytest.raises(ValueError, match="finite"):
        cw.aero.AeroCoefficients.from_csv(bad)
    with pytest.raises(ValueError, match="knee_yaw"):
        cw.aero.TwoRegimeCurve(1.0, 2.0)
