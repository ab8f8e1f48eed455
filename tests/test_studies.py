"""Paper-study building blocks without the vehicle solve: scenarios, layout choices, wind →
loads wiring, derailment metrics (against NumPy references), table/CLI edges."""

from __future__ import annotations

import math
import types

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import cwjax as cw
from cwjax.cli import main as cli_main
from cwjax.pipeline import scenario_wind, shelter_end
from cwjax.studies import (
    PaperLayout,
    derailment_metrics,
    paper_options,
    paper_scenarios,
    run_timing,
    scenario_loads,
    scenario_track,
    wind_key,
)

G = 9.80665
MPH = 0.44704


# the two dimensions of `cwjax.vehicle.class365_like()` the scenarios use (Manchester
# vehicle 1: bogie semi-spacing 9.5 m, semi-wheelbase 1.28 m); building the full preset (its
# contact table) is left to tests/test_paper.py
VEHICLE = types.SimpleNamespace(bogie_semi_spacing=9.5, semi_wheelbase=1.28)


@pytest.fixture(scope="module")
def setup():
    vehicle = VEHICLE
    coeff = cw.aero.class365_leading_car()
    layout = PaperLayout.quick()
    scen = paper_scenarios(
        cases=("A", "B", "C"), winds=(0.0, 15.0), twists=(126.0,), sudden_winds=(15.0,)
    )
    return vehicle, coeff, layout, scen, run_timing(layout, vehicle, coeff, scen)


def test_matrix_is_the_papers():
    runs = paper_scenarios()
    const = [s for s in runs if s.scenario == "constant"]
    sudden = [s for s in runs if s.scenario == "sudden"]
    assert len(const) == 24 and len(sudden) == 8
    assert {(s.case, s.mean_wind, s.twist_ratio) for s in const} == {
        (c, u, n) for c in "ABC" for u in (0.0, 10.0, 15.0, 22.0) for n in (126.0, 91.0)
    }
    assert {(s.mean_wind, s.twist_sign) for s in sudden} == {
        (u, g) for u in (0.0, 10.0, 15.0, 22.0) for g in (1, -1)
    }
    assert all(s.case == "A" and s.twist_ratio == 126.0 for s in sudden)
    # Table 1 by hand: balance cant G V²/(g R) with G = 1.5 m, then ∓ deficiency/excess
    hand = {
        "A": 1.5 * (100 * MPH) ** 2 / (G * 1000.0) - 0.150,
        "B": 1.5 * (70 * MPH) ** 2 / (G * 500.0) - 0.150,
        "C": 1.5 * (40 * MPH) ** 2 / (G * 1000.0) + 0.100,
    }
    for s in const:
        assert s.cant == pytest.approx(hand[s.case], rel=1e-12)
    a = next(s for s in const if s.case == "A")
    assert a.speed_mph == pytest.approx(100.0, rel=1e-12)
    assert a.cant_condition == "deficiency 150 mm"
    assert next(s for s in const if s.case == "C").cant_condition == "excess 100 mm"


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="winds"):
        paper_scenarios(winds=(-1.0,))
    with pytest.raises(ValueError, match="case"):
        paper_scenarios(cases=("D",))
    with pytest.raises(ValueError, match="seeds"):
        paper_options(seeds=0)
    with pytest.raises(ValueError, match="solver = 'rk4'; allowed: bosh3, tsit5"):
        paper_options(solver="rk4")
    with pytest.raises(ValueError, match="wind_dt"):
        PaperLayout(wind_dt=0.2)


@pytest.mark.parametrize("case", ["A", "B", "C"])
def test_wind_pushes_with_the_uncompensated_force(case):
    """In the full curve, the uncompensated inertial force −m(V²κ cos φ + g sin φ) on the car
    points to +y, the direction of the wind force: the worst orientation."""
    layout = PaperLayout()
    s = next(r for r in paper_scenarios(cases=(case,), sudden_winds=()))
    p = scenario_track(s, layout).evaluate(jnp.asarray(1500.0))
    V = s.speed
    phi = float(p.cant_angle)
    uncompensated = -(V**2 * float(p.curvature) * math.cos(phi) + G * math.sin(phi))
    # magnitude: g · (deficiency or excess) / G in the small-angle design form
    expected = G * (s.deficiency + s.excess) / 1.5
    assert uncompensated > 0
    assert uncompensated == pytest.approx(expected, rel=0.03)


def test_twists_where_the_paper_puts_them():
    layout = PaperLayout()
    const, sudden = (
        paper_scenarios(winds=(0.0,), twists=(91.0,), cases=("A",), sudden_winds=(0.0,))[i]
        for i in (0, 1)
    )
    tr = scenario_track(const, layout)
    # ramp 600–603 m, dwell 603–604 m (corners rounded over ±0.25 m)
    s = jnp.asarray([599.0, 603.3, 603.7, 999.0, 1003.5])
    cl = np.asarray(tr.twists.cross_level(s))
    assert cl[0] == pytest.approx(0.0, abs=1e-12)
    assert cl[1] == pytest.approx(3.0 / 91.0, rel=1e-9)  # rise L/N over 3 m
    assert cl[2] == pytest.approx(3.0 / 91.0, rel=1e-9)  # dwell
    assert cl[3] == pytest.approx(0.0, abs=1e-12)
    assert cl[4] == pytest.approx(-3.0 / 91.0, rel=1e-9)
    # slope in the middle of the positive ramp is exactly 1/N
    slope = jax.grad(lambda x: tr.twists.cross_level(x))(jnp.asarray(601.5))
    assert float(slope) == pytest.approx(1.0 / 91.0, rel=1e-9)
    tr_s = scenario_track(sudden, layout)  # +1:126 at 600 m only
    assert float(tr_s.twists.cross_level(jnp.asarray(603.5))) == pytest.approx(3.0 / 126.0)
    assert float(tr_s.twists.cross_level(jnp.asarray(1003.5))) == pytest.approx(0.0, abs=1e-12)


def test_shelter_synchronised_with_leading_wheelset(setup):
    vehicle, coeff, layout, scen, timing = setup
    end = shelter_end(layout, timing.car_length, timing.leading_offset)
    # the tail (nose − L) passes the shelter end when the body centre is at end + L/2;
    # the leading wheelset is then a + l further on: exactly at the twist
    centre = end + 0.5 * timing.car_length
    assert centre + float(vehicle.bogie_semi_spacing + vehicle.semi_wheelbase) == pytest.approx(
        layout.sudden_twist_at, abs=1e-12
    )


def test_wind_keys_depend_on_identity_only():
    k = wind_key(3, 15.0)
    assert np.array_equal(jax.random.key_data(k), jax.random.key_data(wind_key(3, 15.0)))
    others = [wind_key(3, 22.0), wind_key(4, 15.0)]
    for o in others:
        assert not np.array_equal(jax.random.key_data(k), jax.random.key_data(o))
    ref = jax.random.fold_in(jax.random.fold_in(jax.random.key(3), 0), 15000)
    assert np.array_equal(jax.random.key_data(k), jax.random.key_data(ref))


def _quasi_steady_side(coeff, U, V):
    """½ ρ A C_S(β) (U² + V²), ρ = 1.225 kg/m³, with the preset's two-regime C_S."""
    beta = np.arctan2(U, V)
    cs = float(coeff.side_coefficient(jnp.asarray(beta)))
    return 0.5 * 1.225 * float(coeff.area) * cs * (U**2 + V**2)


def test_steady_wind_loads_are_wired_per_run(setup):
    """A steady wind in place of the turbulent field: zero side force before the onset,
    the quasi-steady level after it (filter has unit gain), at each case's own speed; the
    sudden run is zero while the car is sheltered and full once the tail is out."""
    vehicle, coeff, layout, scen, timing = setup
    U = 15.0
    steady = cw.wind.UniformWind(U)
    for s in scen:
        loads = scenario_loads(s, layout, timing, steady if s.mean_wind > 0 else None, coeff)
        t = np.asarray(loads.times)
        nose = timing.nose_start + s.speed * t
        f = np.asarray(loads.side_force)
        if s.mean_wind == 0:
            assert np.all(f == 0.0)
            continue
        level = _quasi_steady_side(coeff, U, s.speed)
        # the admittance lag (decay rate c = 2π n̄′ Ū_R / L, n̄′ ≥ 0.38) has settled to
        # (1 + ct) e^(−ct) < 1e-4 after ct = 12
        c = 2.0 * np.pi * 0.38 * np.hypot(U, s.speed) / timing.car_length
        settle = 12.0 / c * s.speed
        if s.scenario == "constant":
            before = nose < layout.onset
            full = layout.onset + layout.onset_length
        else:
            end = shelter_end(layout, timing.car_length, timing.leading_offset)
            before = nose < end - layout.shelter_transition
            full = end
        after = (nose - timing.car_length > full + settle) & (nose < layout.length - 5.0)
        assert after.sum() > 10
        assert np.max(np.abs(f[before])) < 1e-9 * level
        np.testing.assert_allclose(f[after], level, rtol=2e-3)


def test_constant_wind_wraps_the_field(setup):
    vehicle, coeff, layout, scen, timing = setup
    field = cw.wind.UniformWind(10.0)
    w = scenario_wind(scen[1], layout, timing, field)
    x = np.array([layout.onset - 1.0, layout.onset + layout.onset_length + 1.0])
    np.testing.assert_allclose(np.asarray(w.velocity(x, 0.0)), [0.0, 10.0], atol=1e-12)


def _trapezoid_cumulative(x, d):
    ds = np.diff(np.asarray(d))[:, None]
    steps = 0.5 * ds * (x[1:] + x[:-1])
    return np.concatenate([np.zeros_like(x[:1]), np.cumsum(steps, axis=0)], axis=0)


class _FakeTraj:
    """The fields of `cwjax.solve.Trajectory` that `derailment_metrics` reads."""

    def __init__(self, distance, Q, Y, Q0, ok=True, reached=None):
        self.distance = jnp.asarray(distance)
        self.Q, self.Y, self.Q0 = jnp.asarray(Q), jnp.asarray(Y), jnp.asarray(Q0)
        self.unloading_ratio = (self.Q0[None, :] - self.Q) / self.Q0[None, :]
        self.flange_climb_ratio = self.Y / self.Q
        # running integrals ∫ Q ds, ∫ Y/Q ds of the piecewise-linear signal (trapezoid, the
        # solve integrates them with the ODE); their window means are the trapezoid
        # sliding means of `_numpy_sliding_mean`
        self.cumulative_Q = jnp.asarray(_trapezoid_cumulative(np.asarray(Q), distance))
        self.cumulative_flange_climb = jnp.asarray(
            _trapezoid_cumulative(np.asarray(Y) / np.asarray(Q), distance)
        )
        self.wheelset_offset = jnp.asarray([10.78, 8.22, -8.22, -10.78])
        self.car_roll = jnp.zeros(self.distance.shape)
        self.car_lateral_acceleration = jnp.zeros(self.distance.shape)
        self.ok = jnp.asarray(ok)
        self.result = jnp.asarray(0 if ok else 4)
        self.distance_reached = jnp.asarray(distance[-1] if reached is None else reached)
        self.num_steps = jnp.asarray(100)


def _numpy_sliding_mean(x, k):
    """2 m window on a 0.5 m grid = trapezoid weights (0.5, 1, 1, 1, 0.5)/4; ends renormalised
    over the part inside (an independent NumPy implementation)."""
    w = np.array([0.5, 1.0, 1.0, 1.0, 0.5])
    out = np.empty_like(x)
    n = x.shape[0]
    for i in range(n):
        lo, hi = max(0, i - k), min(n - 1, i + k)
        # piecewise-linear mean over [i−2, i+2] cut to the record
        ww = w[lo - i + k : hi - i + k + 1].copy()
        if lo > i - k:
            ww[0] = 0.5
        if hi < i + k:
            ww[-1] = 0.5
        out[i] = (ww[:, None] * x[lo : hi + 1]).sum(0) / ww.sum()
    return out


def test_metrics_against_numpy():
    rng = np.random.default_rng(0)
    d = 100.0 + 0.5 * np.arange(400)
    Q0 = np.full(8, 50e3)
    Q = 50e3 * (1.0 - 0.3 * rng.random((400, 8)))
    # wheel 5 (ws3 R) lifted over 6.5 m with a unique top: ΔQ/Q from 1.02 to 1.032
    Q[200:213, 5] = -1e3 * (1.0 + 0.1 * (6 - np.abs(np.arange(13) - 6)))
    Y = 10e3 * rng.random((400, 8))
    Y[50, 2] = 60e3
    m = derailment_metrics(_FakeTraj(d, Q, Y, Q0), 2.0)
    dq = _numpy_sliding_mean((Q0 - Q) / Q0, 2)
    yq = _numpy_sliding_mean(Y / Q, 2)
    np.testing.assert_allclose(np.asarray(m.unloading), dq, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(m.flange_climb), yq, rtol=1e-12)
    i, w = np.unravel_index(np.argmax(dq), dq.shape)
    assert float(m.peak_unloading_ratio) == pytest.approx(dq.max(), rel=1e-12)
    assert int(m.peak_unloading_wheel) == w == 5
    assert float(m.peak_unloading_at) == pytest.approx(d[i] - 8.22, abs=1e-12)
    above = dq[:, 5] >= 1.0
    assert float(m.full_unloading_length) == pytest.approx(0.5 * above.sum(), abs=1e-12)
    assert float(m.full_unloading_length) > 0 and int(m.full_unloading_wheel) == 5
    i, w = np.unravel_index(np.argmax(yq), yq.shape)
    assert int(m.peak_flange_climb_wheel) == w == 2
    assert float(m.peak_flange_climb_at) == pytest.approx(d[i] + 8.22, abs=1e-12)


def test_metrics_of_a_failed_run_use_the_finite_part_only():
    d = 0.5 * np.arange(200)
    Q0 = np.full(8, 50e3)
    Q = np.full((200, 8), 40e3)
    Q[150:] = np.nan  # the solver stopped at 74.5 m
    Y = np.full((200, 8), 4e3)
    m = derailment_metrics(_FakeTraj(d, Q, Y, Q0, ok=False, reached=74.5), 2.0)
    assert np.isfinite(float(m.peak_unloading_ratio))
    assert float(m.peak_unloading_ratio) == pytest.approx(0.2, rel=1e-12)
    assert float(m.peak_flange_climb_ratio) == pytest.approx(0.1, rel=1e-12)
    assert np.all(np.isnan(np.asarray(m.unloading)[150:]))
    assert not bool(m.ok)


def test_cli_rejects_bad_seeds(capsys):
    assert cli_main(["paper", "--seeds", "0", "--out", "/nonexistent/never"]) == 2
    assert "--seeds" in capsys.readouterr().err


def _synthetic_result(layout, seeds=(0, 1), fail=None, flip_seed=None):
    """A `PaperResult` with designed numbers (no solve): peak ΔQ/Q = 0.3 + 0.02 U (+0.1 for
    1:91 — −0.1 in seed `flip_seed` —, +0.3 for deficiency, +0.01 per seed), Y/Q = 0.2 +
    0.001 U; run `fail` failed."""
    from cwjax.studies import PaperOptions, PaperResult, RunMetrics
    from cwjax.studies._paper import _mask_failed

    opts = PaperOptions(
        layout=layout,
        cases=("A", "C"),
        winds=(0.0, 22.0),
        twists=(126.0, 91.0),
        sudden_winds=(22.0,),
        seeds=tuple(seeds),
    )
    scen = [s for seed in seeds for s in opts.scenarios(seed)]
    n, k = len(scen), 40
    d = 100.0 + 0.5 * np.arange(k)
    dq = np.array(
        [
            0.3
            + 0.02 * s.mean_wind
            + ((-0.1 if s.seed == flip_seed else 0.1) if s.twist_ratio == 91 else 0.0)
            + (0.3 if s.deficiency > 0 else 0.0)
            + 0.01 * s.seed
            + (0.05 if s.scenario == "sudden" else 0.0)
            for s in scen
        ]
    )
    yq = np.array([0.2 + 0.001 * s.mean_wind for s in scen])
    hist = np.broadcast_to(dq[:, None, None], (n, k, 8)).copy()
    ok = np.ones(n, bool)
    if fail is not None:
        ok[fail] = False
    m = RunMetrics(
        distance=np.broadcast_to(d, (n, k)),
        wheel_offset=np.zeros((n, 8)),
        unloading=hist,
        flange_climb=np.broadcast_to(yq[:, None, None], (n, k, 8)),
        Q=np.full((n, k, 8), 4e4),
        Y=np.full((n, k, 8), 4e3),
        Q0=np.full((n, 8), 5e4),
        car_roll=np.zeros((n, k)),
        car_lateral_acceleration=np.zeros((n, k)),
        peak_unloading_ratio=dq,
        peak_unloading_wheel=np.full(n, 3),
        peak_unloading_at=np.full(n, 1.0),
        full_unloading_length=np.where(dq >= 1.0, 2.0, 0.0),
        full_unloading_wheel=np.zeros(n),
        peak_flange_climb_ratio=yq,
        peak_flange_climb_wheel=np.zeros(n, int),
        peak_flange_climb_at=np.zeros(n),
        smooth_peak_unloading_ratio=dq,
        smooth_peak_flange_climb_ratio=yq,
        running_gear_unloading=hist[..., :2],
        peak_running_gear_unloading=dq,
        peak_running_gear=np.zeros(n, int),
        peak_running_gear_at=np.zeros(n),
        smooth_peak_running_gear_unloading=dq,
        ok=ok,
        result=np.where(ok, 0, 4),
        distance_reached=np.where(ok, d[-1], 110.0),
        num_steps=np.full(n, 10),
    )
    timing = run_timing(layout, VEHICLE, cw.aero.class365_leading_car(), scen)
    failures = (
        []
        if fail is None
        else [
            {
                "run": fail,
                "label": scen[fail].label,
                "case": scen[fail].case,
                "distance_reached": 110.0,
                "reason": "max_steps",
            }
        ]
    )
    return PaperResult(
        options=opts,
        scenarios=scen,
        metrics=_mask_failed(m),
        side_force=np.zeros((n, k)),
        roll_moment=np.zeros((n, k)),
        failures=failures,
        timings={"fields": 1.0, "loads": 1.0, "batches": [], "total": 3.0},
        timing=timing,
    )


def test_report_aggregates_seeds_and_checks_findings():
    from cwjax.report import findings, report_markdown, table_rows

    res = _synthetic_result(PaperLayout.quick())
    rows = table_rows(res)
    assert len(rows) == 2 * 10 and {r["seed"] for r in rows} == {"0", "1"}
    text = report_markdown(res, "layout")
    assert "Vehicle: class365_like (docs/vehicle.md)." in text  # the PaperResult default
    # A 1:91 at 22 m/s: 0.3 + 0.44 + 0.1 + 0.3 = 1.14 → "1 (2.0 m)"; C 1:126 at 0: 0.3 and
    # 0.31 over the two seeds → mean 0.305 ± 0.005
    assert "| 22 | 1 ± 0.005 (2.0 m) |" in text
    assert "0.305 ± 0.005" in text
    verdict = {f["finding"].split(" (")[0]: f["verdict"] for f in findings(res)}
    assert verdict["Higher mean wind raises the risk"] == "yes"
    assert verdict["Cant deficiency is much worse than cant excess"] == "yes"
    assert verdict["1:91 twist gives higher ratios than 1:126"] == "yes"
    assert verdict["Roll-over"] == "yes"
    sudden = next(f for f in findings(res) if f["finding"].startswith("A sudden wind"))
    assert sudden["verdict"] == "yes" and "+" in sudden["numbers"]


def test_findings_count_the_seeds_that_agree():
    """Three seeds, the 1:91 effect reversed in seed 1 only: the verdict on the seed means
    holds (mean rise +0.033) with 2/3 seeds agreeing, every other finding 3/3; the seed-1
    subset gives the same verdicts as a result built from seed 1 alone."""
    from cwjax.report import findings, report_markdown, seed_result

    layout = PaperLayout.quick()
    res = _synthetic_result(layout, seeds=(0, 1, 2), flip_seed=1)
    out = {f["finding"].split(" (")[0]: f for f in findings(res)}
    twist = out["1:91 twist gives higher ratios than 1:126"]
    assert twist["verdict"] == "yes" and twist["seeds_agree"] == "2/3"
    others = [f for k, f in out.items() if not k.startswith("1:91") and f["verdict"] != "n/a"]
    assert others and all(f["seeds_agree"] == "3/3" for f in others)
    # the twist-transient finding is on the seed means too: A at U = 0, 1:126 has peaks
    # 0.60, 0.61, 0.62 in seeds 0, 1, 2 (mean 0.61), not seed 0's 0.60 alone
    six = next(f for k, f in out.items() if k.startswith("Twists give short transients"))
    assert "A U=0: level" in six["numbers"] and "peak 0.610;" in six["numbers"]
    alone = _synthetic_result(layout, seeds=(1,), flip_seed=1)
    subset = seed_result(res, 1)
    assert [f["verdict"] for f in findings(subset)] == [f["verdict"] for f in findings(alone)]
    assert findings(alone)[4]["verdict"] == "no" and findings(alone)[4]["seeds_agree"] == ""
    assert "| seeds agreeing |" in report_markdown(res, "layout")
    assert "| seeds agreeing |" not in report_markdown(alone, "layout")
    assert "Verdicts from one turbulence record per cell" in report_markdown(alone, "layout")
    assert "Verdicts from one turbulence record" not in report_markdown(res, "layout")


def test_failed_run_is_reported_not_hidden(tmp_path):
    from cwjax.report import table_rows, write_study

    res = _synthetic_result(PaperLayout.quick(), seeds=(0,), fail=2)
    rows = table_rows(res)
    assert rows[2]["peak_unloading_ratio"] == "nan" and rows[1]["peak_unloading_ratio"] != "nan"
    write_study(res, tmp_path, figures=False)
    report = (tmp_path / "report.md").read_text()
    assert "failed at 110.0 m" in report and "max_steps" in report
    fails = (tmp_path / "failures.csv").read_text().splitlines()
    assert len(fails) == 2 and "110.0" in fails[1]


def test_gradients_reach_tables_netcdf_and_report(tmp_path):
    """With `gradients`, the per-run derivatives land in the last columns of tables.csv,
    in paper.nc and in a report table, run by run (values from the result, not recomputed)."""
    import csv
    import dataclasses

    import xarray as xr

    from cwjax.report import GRADIENT_COLUMNS, TABLE_COLUMNS, write_study

    res = _synthetic_result(PaperLayout.quick(), seeds=(0,))
    n = len(res.scenarios)
    grads = np.stack([0.01 * np.arange(n), -2.0 - np.arange(n)], axis=1)
    grads[0, 0] = np.nan  # U = 0: d/dU undefined
    res = dataclasses.replace(res, gradients=grads)
    write_study(res, tmp_path, figures=False)
    with open(tmp_path / "tables.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == list(TABLE_COLUMNS) + list(GRADIENT_COLUMNS)
    assert rows[0][GRADIENT_COLUMNS[0]] == "nan"
    assert float(rows[3][GRADIENT_COLUMNS[0]]) == pytest.approx(0.03)
    assert float(rows[3][GRADIENT_COLUMNS[1]]) == pytest.approx(-5.0)
    ds = xr.open_dataset(tmp_path / "paper.nc")
    np.testing.assert_allclose(ds["d_peak_unloading_d_twist_slope"].values, grads[:, 1])
    ds.close()
    report = (tmp_path / "report.md").read_text()
    assert "Sensitivities of the peak ΔQ/Q" in report
    assert f"| {res.scenarios[3].label} |" in report and "| 0.03 | -5 |" in report
    # without gradients the table keeps exactly its columns
    write_study(dataclasses.replace(res, gradients=None), tmp_path / "plain", figures=False)
    header = (tmp_path / "plain" / "tables.csv").read_text().splitlines()[0].split(",")
    assert header == list(TABLE_COLUMNS)


# --- --workers (issue 12 §4): checks before any computing, failures named in one line ------


@pytest.mark.parametrize("command", ["paper", "risk", "cwc", "sensitivity"])
@pytest.mark.parametrize("value", ["0", "-1", "999", "two"])
def test_cli_rejects_bad_workers(command, value, capsys, tmp_path):
    assert cli_main([command, "--workers", value, "--out", str(tmp_path / "never")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1  # one line, no traceback
    assert f"--workers = {value!r}" in err or f"--workers = {value}" in err
    assert "allowed: an integer from 1 to" in err
    assert not (tmp_path / "never").exists()  # nothing ran, nothing written


def test_default_workers_and_env(monkeypatch):
    import os

    from cwjax.parallel import check_workers, default_workers

    monkeypatch.delenv("CWJAX_WORKERS", raising=False)
    assert default_workers() == (os.cpu_count() or 1)
    monkeypatch.setenv("CWJAX_WORKERS", "1")
    assert default_workers() == 1
    monkeypatch.setenv("CWJAX_WORKERS", "0")
    with pytest.raises(ValueError, match="CWJAX_WORKERS = 0"):
        default_workers()
    for bad in (0, 1.5, True, "2"):
        with pytest.raises(ValueError, match="workers"):
            check_workers(bad)


def test_failed_unit_is_named_in_one_line():
    """A unit that raises — here or in a worker process — or a worker that dies ends the
    study with a `WorkerError` naming the unit (builtin functions as units: no compile)."""
    import math
    import os

    from cwjax.parallel import WorkerError, Workers

    with Workers(1) as pool:
        assert pool.map(math.sqrt, [4.0], ["unit 4"]) == [2.0]
        with pytest.raises(WorkerError, match=r"^unit -1 failed: ValueError: math domain error$"):
            pool.map(math.sqrt, [-1.0], ["unit -1"])
    with Workers(2) as pool:
        assert pool.map(math.sqrt, [4.0, 9.0], ["a", "b"], order=[1, 0]) == [2.0, 3.0]
        assert len(pool.pids) >= 1 and os.getpid() not in pool.pids
        with pytest.raises(WorkerError, match=r"^run B failed in a worker process: ValueError"):
            pool.map(math.sqrt, [1.0, -1.0], ["run A", "run B"])
    with Workers(2) as pool, pytest.raises(WorkerError, match="run X failed: a worker process"):
        pool.map(os._exit, [3], ["run X"])


def test_cli_reports_a_failed_worker_without_traceback(monkeypatch, capsys, tmp_path):
    import cwjax.studies
    from cwjax.parallel import WorkerError

    def boom(*args, **kwargs):
        raise WorkerError("run constant A U=22 m/s twist 1:126 seed 0 failed in a worker process")

    monkeypatch.setattr(cwjax.studies, "paper_study", boom)
    assert cli_main(["paper", "--quick", "--workers", "1", "--out", str(tmp_path)]) == 1
    err = capsys.readouterr().err.strip()
    assert err.splitlines() == [
        "cwjax paper: error: run constant A U=22 m/s twist 1:126 seed 0 failed in a worker process"
    ]


# --- compile once, ever (issue 12 §5) -------------------------------------------------


def test_solve_program_has_no_host_callbacks():
    """JAX does not write programs with host callbacks to its persistent cache: the solve
    (forward and forward-mode derivative) must have none (trace only, nothing compiles)."""
    import equinox as eqx

    vehicle = cw.vehicle.manchester_vehicle1()
    track = cw.track.straight(40.0)

    def callbacks(jaxpr) -> list:
        found = []
        for eqn in jaxpr.eqns:
            if "callback" in eqn.primitive.name:
                found.append(eqn.primitive.name)
            for p in eqn.params.values():
                for q in p if isinstance(p, (list, tuple)) else [p]:
                    if isinstance(q, jax.extend.core.ClosedJaxpr):
                        found += callbacks(q.jaxpr)
                    elif isinstance(q, jax.extend.core.Jaxpr):
                        found += callbacks(q)
        return found

    def run(speed):
        return cw.simulate(vehicle, track, speed).unloading_ratio

    forward = eqx.filter_make_jaxpr(run)(jnp.asarray(30.0))[0]
    assert callbacks(forward.jaxpr) == []
    tangent = eqx.filter_make_jaxpr(lambda v: jax.jvp(run, (v,), (jnp.ones(()),)))(
        jnp.asarray(30.0)
    )[0]
    assert callbacks(tangent.jaxpr) == []
    import equinox._errors as errors

    assert errors.EQX_ON_ERROR == "raise"  # the user's setting is restored after tracing


def test_compile_cache_directory_from_env(monkeypatch, tmp_path):
    from cwjax.parallel import cache_dir_from_env

    monkeypatch.setenv("CWJAX_CACHE_DIR", str(tmp_path / "c"))
    assert cache_dir_from_env() == str(tmp_path / "c")
    for off in ("off", "OFF", "0", "none"):
        monkeypatch.setenv("CWJAX_CACHE_DIR", off)
        assert cache_dir_from_env() is None
    monkeypatch.delenv("CWJAX_CACHE_DIR")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache_dir_from_env() == str(tmp_path / "xdg" / "cwjax" / "jax")
    # the test session's own cache is on (conftest), shared by the xdist workers
    assert jax.config.jax_compilation_cache_dir


def test_open_study_selects_runs_by_description(tmp_path):
    """`cwjax.io.open_study` reopens paper.nc with the runs selectable by label (issue 14:
    `ds.sel(mean_wind=22)`), each selection the rows of tables.csv with those labels."""
    import csv

    from cwjax.io import open_study
    from cwjax.report import write_study

    res = _synthetic_result(PaperLayout.quick(), seeds=(0,))
    write_study(res, tmp_path, figures=False)
    ds = open_study(tmp_path / "paper.nc")
    with open(tmp_path / "tables.csv") as fh:
        rows = list(csv.DictReader(fh))
    want = [float(r["peak_unloading_ratio"]) for r in rows if r["mean_wind_m_s"] == "22"]
    got = ds.sel(mean_wind=22.0).peak_unloading_ratio.values
    np.testing.assert_allclose(got, want, rtol=1e-5)
    sel = ds.sel(paper_case="A", twist="1:91", scenario="constant")
    assert sel.sizes["case"] >= 2 and len(want) >= 2
    assert sorted(sel.mean_wind.values.tolist()) == sorted(
        float(r["mean_wind_m_s"])
        for r in rows
        if r["case"] == "A" and r["twist"] == "1:91" and r["scenario"] == "constant"
    )
    assert ds.run.values.tolist() == list(range(len(rows)))
    assert ds.unloading_ratio.dims == ("case", "distance", "wheel")


def test_csv_histories_are_the_netcdf_histories(tmp_path):
    """`--csv-histories` (issue 14 §3): one CSV per run, units in the header, the same
    numbers as paper.nc."""
    import csv
    import dataclasses

    import equinox as eqx

    from cwjax.io import open_study
    from cwjax.report import history_columns, write_study

    res = _synthetic_result(PaperLayout.quick(), seeds=(0,))
    rng = np.random.default_rng(0)  # every wheel and sample different: a mix-up shows
    m = eqx.tree_at(
        lambda m: (m.unloading, m.Q),
        res.metrics,
        (rng.uniform(size=res.metrics.unloading.shape), rng.uniform(4e4, 6e4, res.metrics.Q.shape)),
    )
    res = dataclasses.replace(res, metrics=m)
    write_study(res, tmp_path, figures=False, histories=True)
    files = sorted((tmp_path / "histories").glob("run*.csv"))
    assert len(files) == len(res.scenarios)
    ds = open_study(tmp_path / "paper.nc")
    k = 3
    with open(files[k]) as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == list(history_columns())
    assert "vertical_wheel_force_ws1L_N" in rows[0] and "car_roll_rad" in rows[0]
    assert len(rows) == ds.sizes["distance"]
    run = ds.isel(case=k)
    np.testing.assert_allclose([float(r["distance_m"]) for r in rows], ds.distance.values)
    np.testing.assert_allclose(
        [float(r["unloading_ratio_ws2R_1"]) for r in rows],
        run.unloading_ratio.sel(wheel="ws2R").values,
        rtol=1e-8,
    )
    np.testing.assert_allclose(
        [float(r["vertical_wheel_force_ws4L_N"]) for r in rows],
        run.vertical_wheel_force.sel(wheel="ws4L").values,
        rtol=1e-8,
    )
    assert res.scenarios[k].case in files[k].name


def test_quick_outputs_say_quick(tmp_path):
    """Every output of a quick run says so (issue 14 §6): report title, NetCDF title and
    attrs; a full run's do not. The risk study's quick layout is flagged the same way."""
    import dataclasses

    import xarray as xr

    from cwjax.report import write_study
    from cwjax.studies import RiskSpec, quick_risk_layout

    res = _synthetic_result(PaperLayout.quick(), seeds=(0,))
    for quick in (True, False):
        r = dataclasses.replace(res, options=dataclasses.replace(res.options, quick=quick))
        out = tmp_path / str(quick)
        write_study(r, out, figures=False)
        title = (out / "report.md").read_text().splitlines()[0]
        with xr.open_dataset(out / "paper.nc") as ds:
            nc_title, nc_quick = ds.attrs["title"], int(ds.attrs["quick"])
        assert ("QUICK" in title) == quick and ("QUICK" in nc_title) == quick
        assert nc_quick == int(quick)
    assert RiskSpec(layout=quick_risk_layout()).quick and not RiskSpec().quick


def test_peak_gradients_mark_the_calm_mean_wind_derivative(monkeypatch):
    """`peak_gradients` returns writable NumPy, d/dU NaN at U = 0 (the turbulence is masked
    there), both values as computed otherwise (the autodiff itself: tests/test_pipeline.py)."""
    import jax.numpy as jnp

    from cwjax.studies import _paper

    monkeypatch.setattr(_paper, "_peak_gradient", lambda spec, p, x: jnp.asarray([0.5, -2.0]))
    calm = types.SimpleNamespace(mean_wind=jnp.asarray(0.0), twist_slope=jnp.asarray(0.01))
    windy = types.SimpleNamespace(mean_wind=jnp.asarray(22.0), twist_slope=jnp.asarray(0.01))
    g0 = _paper.peak_gradients(None, calm)
    assert np.isnan(g0[0]) and g0[1] == -2.0
    np.testing.assert_array_equal(_paper.peak_gradients(None, windy), [0.5, -2.0])


def _fake_paper_run(calls):
    """A stand-in for one solve of the paper study (no compile): its peaks are a function of
    the run's inputs (the largest side force and the speed), so a copied result and a
    solved one can be told apart only if their inputs differ."""
    from cwjax.studies import RunMetrics

    def run(payload):
        vehicle, track, loads, speed, settings, grad_job = payload
        f = float(np.max(np.abs(np.asarray(loads.side_force))))
        calls.append((f, float(speed)))
        k = 40
        d = np.linspace(settings.config.start, settings.config.end, k)
        peak = np.array([0.3 + f / 1e5 + 0.001 * float(speed)])
        one = lambda x, shape=(): np.full((1, *shape), x)  # noqa: E731
        m = RunMetrics(
            distance=d[None],
            wheel_offset=one(0.0, (8,)),
            unloading=np.broadcast_to(peak[:, None, None], (1, k, 8)).copy(),
            flange_climb=one(0.2, (k, 8)),
            Q=one(4e4, (k, 8)),
            Y=one(4e3, (k, 8)),
            Q0=one(5e4, (8,)),
            car_roll=one(0.0, (k,)),
            car_lateral_acceleration=one(0.0, (k,)),
            peak_unloading_ratio=peak,
            peak_unloading_wheel=one(3),
            peak_unloading_at=one(1.0),
            full_unloading_length=one(0.0),
            full_unloading_wheel=one(0),
            peak_flange_climb_ratio=one(0.2),
            peak_flange_climb_wheel=one(0),
            peak_flange_climb_at=one(0.0),
            smooth_peak_unloading_ratio=peak,
            smooth_peak_flange_climb_ratio=one(0.2),
            running_gear_unloading=np.broadcast_to(peak[:, None, None], (1, k, 2)).copy(),
            peak_running_gear_unloading=peak,
            peak_running_gear=one(0),
            peak_running_gear_at=one(0.0),
            smooth_peak_running_gear_unloading=peak,
            ok=np.ones(1, bool),
            result=np.zeros(1, int),
            distance_reached=d[-1:],
            num_steps=np.full(1, 10),
        )
        return m, None

    return run


def test_runs_at_zero_wind_are_solved_once_for_all_seeds(monkeypatch):
    """Two seeds of the quick matrix (6 runs each, 2 at U = 0): the second seed solves only
    its 4 windy runs and takes the U = 0 runs from the first seed. That is exact because
    every input of a U = 0 solve is the same for both seeds: the loads the study prepares
    for seed 1 at U = 0 equal seed 0's bit for bit (the track, speed and vehicle do not
    depend on the seed), while at U = 22 m/s they differ."""
    import cwjax.studies._paper as paper

    calls: list = []
    monkeypatch.setattr(paper, "_paper_run", _fake_paper_run(calls))
    opts = paper.paper_options(quick=True, seeds=2)
    res = paper.paper_study(opts, workers=1)
    assert len(calls) == 6 + 4
    runs = {(s.seed, s.label.replace(f"seed {s.seed}", "")): i for i, s in enumerate(res.scenarios)}
    zero = [k for k in runs if k[0] == 0 and res.scenarios[runs[k]].mean_wind == 0.0]
    assert len(zero) == 2
    for _, label in zero:
        a, b = runs[(0, label)], runs[(1, label)]
        assert res.metrics.peak_unloading_ratio[a] == res.metrics.peak_unloading_ratio[b]
    assert [b["runs"] for b in res.timings["batches"]] == [6, 4]
    # the justification: the prepared inputs at U = 0 are the same for both seeds
    timing = run_timing(opts.layout, VEHICLE, cw.aero.class365_leading_car(), opts.scenarios(0))
    coef = cw.aero.class365_leading_car()
    prepared = [
        paper.prepare_runs(opts, opts.scenarios(seed), timing, coef, seed=seed) for seed in (0, 1)
    ]
    for i, s in enumerate(opts.scenarios(0)):
        same = all(
            np.array_equal(np.asarray(x), np.asarray(y))
            for x, y in zip(
                jax.tree.leaves(prepared[0][1][i]), jax.tree.leaves(prepared[1][1][i]), strict=True
            )
        )
        assert same == (s.mean_wind == 0.0), s.label


def test_a_wheel_off_the_rail_for_a_whole_window_is_fully_unloaded():
    """Wheel 3 carries no load (Q = 0 exactly) on samples 200–212 (6 m) of a randomly loaded
    run: the 2 m windows wholly inside that stretch — samples 202–210, 9 × 0.5 m = 4.5 m by
    geometry — have ΔQ/Q = 1 in exact arithmetic, but the exact means are differences of
    running integrals ∫Q ds and come out 1 only to rounding. Full unloading counts them all
    (`UNLOADING_TOLERANCE`); the peak is 1 to 1e-12."""
    from cwjax.metrics import UNLOADING_TOLERANCE

    rng = np.random.default_rng(3)
    d = 100.0 + 0.5 * np.arange(400)
    Q0 = np.full(8, 48_052.585)
    Q = Q0 * (1.0 - 0.4 * rng.random((400, 8)))
    Q[200:213, 3] = 0.0
    with np.errstate(divide="ignore"):  # Y/Q of the unloaded wheel is inf, and not used
        traj = _FakeTraj(d, Q, np.full((400, 8), 1e3), Q0)
    m = derailment_metrics(traj, 2.0)
    dq = np.asarray(m.unloading)[:, 3]
    assert np.all(np.abs(dq[202:211] - 1.0) < 1e-12)
    assert np.all(dq[:200] < 1.0 - 1e-3) and dq[201] < 1.0 - UNLOADING_TOLERANCE
    assert float(m.full_unloading_length) == pytest.approx(4.5, abs=1e-12)
    assert int(m.full_unloading_wheel) == 3
    assert float(m.peak_unloading_ratio) == pytest.approx(1.0, abs=1e-12)


def test_risk_statistics_count_a_peak_of_one_to_rounding():
    """Peaks 1 − 1.1e-16 and 1 + 3e-11 (a lifted wheel's mean, rounded either way) both reach
    ΔQ/Q = 1; 1 − 1e-6 (a wheel with 50 mN left) does not."""
    from cwjax.metrics import risk_statistics

    peaks = types.SimpleNamespace(
        ok=np.ones(4, bool),
        peak_unloading=np.array([1.0 - 1.1e-16, 1.0 + 3e-11, 1.0 - 1e-6, 0.95]),
        peak_flange_climb=np.full(4, 0.3),
    )
    st = risk_statistics(peaks)
    assert st.p_exceed_1_0 == 2 / 4 and st.p_exceed_0_9 == 4 / 4
