"""Characteristic wind curves (`cwjax.studies._cwc`, `cwjax cwc`) on the run pipeline
(`cwjax.pipeline.cwc_runs`: each evaluation is `cwjax.run(spec, params)`).

One compiled forward-mode criterion of the Chinese-hat spec (`jax.jvp` of `cwjax.run` along
the mean wind; fixed step, so runs are deterministic and finite differences are clean) is
shared by every dynamic test: Newton vs the bracket-only method on the same function, the
Newton derivative vs central differences at 90° and 60°. The dynamic model under a slowly
ramped steady load vs the quasi-static three-mass oracle runs `cwjax.run_on_loads` on the
same spec. Short runs: 80 m of track (τ = 0.4 s gust) at 40 m/s, 20 m/s for the ramp.
"""

import argparse
import csv
import dataclasses
import math

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import cwjax as cw
from cwjax._math import smooth_step
from cwjax.cli import _cwc as cli
from cwjax.pipeline import at_wind, cwc_loads, cwc_loads_jvp, wind_field
from cwjax.report import write_cwc
from cwjax.studies import _cwc as cwc
from cwjax.vehicle._quasistatic import ThreeMassModel

V_HAT = 40.0  # m/s
V_RAMP = 20.0  # m/s
STEP = 5e-4  # s, fixed Tsit5 step (stable: the adaptive controller settles near 1 ms)


@pytest.fixture(scope="module")
def setup():
    veh = cw.vehicle.class365_like()
    settings = cwc.CWCSettings(gust_time_constant=0.4, constant_step=STEP, xtol=0.005)
    runs = cwc.cwc_runs(veh, [V_RAMP, V_HAT], settings)
    model = ThreeMassModel.from_vehicle(veh)
    return veh, runs, model


@pytest.fixture(scope="module")
def newton(setup):
    veh, runs, model = setup
    qs = cwc.critical_wind(runs, V_HAT, "chinese_hat", "quasi-static", model=model)
    last = {}
    r = cwc.dynamic_residual(runs, V_HAT, "chinese_hat", last=last)
    s = runs.settings
    res = cwc.newton_bracketed(
        r, qs["critical_wind_m_s"], s.wind_min, s.wind_max, xtol=s.xtol, ftol=s.ftol
    )
    return qs, res, r, last


def test_running_gear_signal_definition():
    """Mean ΔQ/Q0 of the right-hand (windward) wheels of each bogie: ws1R, ws2R | ws3R, ws4R."""
    u = np.arange(16.0).reshape(2, 8)
    g = np.asarray(cwc.running_gear_unloading(u))
    np.testing.assert_array_equal(g, [[2.0, 6.0], [10.0, 14.0]])


def test_newton_matches_bracket_only(setup, newton):
    """Newton (autodiff derivative) and Illinois (values only) on the same deterministic
    function converge to the same root: each stops within xtol (bracket) or |f| ≤ ftol
    (|ΔU| ≤ ftol / f′ ≈ 1e-4 / 0.02 = 5e-3 m/s), so they agree to 2·xtol."""
    veh, runs, model = setup
    qs, res, r, last = newton
    s = runs.settings
    assert res.converged
    print(
        f"Newton: U* = {res.root:.4f} m/s, {res.evaluations} runs "
        f"({res.newton_steps} Newton, {res.bisection_steps} bisection); "
        f"quasi-static {qs['critical_wind_m_s']:.4f}"
    )
    lo, hi = res.root - 1.3, res.root + 0.7  # asymmetric: no help from symmetry
    ill = cwc.illinois(lambda u: r(u)[0], lo, hi, xtol=s.xtol, ftol=s.ftol)
    print(f"Illinois: U* = {ill.root:.4f} m/s, {ill.evaluations} runs")
    assert ill.converged
    assert abs(res.root - ill.root) <= 2 * s.xtol
    # the criterion at the root: smooth peak = threshold, hard peak just below it
    # (peak ≤ smooth peak ≤ peak + T log n)
    r(res.root)
    m = last["metrics"]
    n = m.running_gear_unloading.size
    peak = float(m.peak_running_gear_unloading)
    assert s.threshold - s.temperature * math.log(n) - 2 * s.ftol <= peak <= s.threshold + s.ftol
    assert bool(m.ok)
    # the metric is the mean of the windward wheels' ΔQ/Q (both from the same RunMetrics)
    gears = np.asarray(m.running_gear_unloading)
    wheels = np.asarray(m.unloading)
    np.testing.assert_allclose(gears[:, 1], 0.5 * (wheels[:, 5] + wheels[:, 7]), rtol=1e-14)
    assert peak == np.max(gears)


def test_newton_derivative_matches_finite_differences(setup, newton):
    """d(smooth peak)/dU by jax.jvp through loads, solve and metrics vs a central difference
    with h = 1e-3 m/s. Fixed step: the map is smooth, truncation ≈ f‴h²/6 (measured 4e-3
    relative at h = 1e-2, so ~4e-5 here), rounding ~1e-13/h; tolerance 1e-3 relative."""
    qs, res, r, last = newton
    u0 = res.root
    f0, df = r(u0)
    h = 1e-3
    fd = (r(u0 + h)[0] - r(u0 - h)[0]) / (2 * h)
    print(f"dpeak/dU at {u0:.3f} m/s: jvp {df:.6e}, FD {fd:.6e}")
    assert df > 0
    assert df == pytest.approx(fd, rel=1e-3)


def test_slow_steady_wind_matches_the_oracle(setup):
    """A steady wind load ramped in over 2.5 s (C¹ smoothstep, 2.5 periods of the ≈1 Hz car
    sway) and held 1.5 s, on straight track at 20 m/s: the dynamic running-gear ΔQ/Q0 at the
    end vs the three-mass oracle for the same loads. Tolerance 0.02 (absolute), from the
    sources the oracle leaves out: the wheelsets' lateral shift towards the leeward flange
    (≤ 6.3 mm, i.e. ≤ 6.3/753 = 0.008 of ΔQ/Q0 by the moment of the shifted weight), the
    moving contact points and contact angles (same order), residual sway of the ramp
    (≤ 0.005 with the air-spring damping), bump-stop rounding (1 mm, < 0.001)."""
    veh, runs, model = setup
    t = jnp.asarray(runs.hat.load_times)
    F = 60e3 * smooth_step(t, 0.0, 2.5)
    loads = cw.aero.AeroLoads(t, F, 0.27 * F, -1.42 * F, jnp.zeros_like(t))
    m = cw.pipeline.run_on_loads(runs.hat, runs.params("chinese_hat", V_RAMP, 0.0), loads)
    dyn = np.asarray(m.running_gear_unloading)[-5]
    qs_peak, qs_signal = cwc.quasi_static_peak(model, loads, runs.hat, V_RAMP)
    print(f"steady 60 kN: dynamic gears {dyn}, oracle {qs_signal[-5]}")
    assert bool(m.ok)
    assert qs_signal[-5, 0] > 0.3  # a large load transfer, bump stops engaged
    np.testing.assert_allclose(dyn, qs_signal[-5], atol=0.02)


def test_turbulent_loads_smooth_in_wind_and_reproducible(setup):
    """The turbulent loads' derivative w.r.t. U (through the Cholesky factors of the field)
    matches a central difference (the phases do not depend on U), the same seed repeats
    exactly and another seed differs."""
    veh, runs, model = setup

    def params(u, seed=3):
        return runs.params("turbulent", V_HAT, u, seed=seed)

    loads, tangent = cwc_loads_jvp(runs, "turbulent", params(25.0))
    h = 1e-4
    lp = cwc_loads(runs, "turbulent", params(25.0 + h))
    lm = cwc_loads(runs, "turbulent", params(25.0 - h))
    fd = (np.asarray(lp.side_force) - np.asarray(lm.side_force)) / (2 * h)
    d = np.asarray(tangent.side_force)
    np.testing.assert_allclose(d, fd, rtol=1e-6, atol=1e-6 * np.max(np.abs(d)))
    again, _ = cwc_loads_jvp(runs, "turbulent", params(25.0))
    np.testing.assert_array_equal(np.asarray(again.side_force), np.asarray(loads.side_force))
    other = cwc_loads(runs, "turbulent", params(25.0, seed=4))
    assert np.max(np.abs(np.asarray(other.side_force) - np.asarray(loads.side_force))) > 1e3
    assert np.all(np.asarray(tangent.times) == 0.0)


def test_quasi_static_cwc_is_the_oracle_root(setup):
    """The quasi-static critical wind makes the oracle's peak equal the threshold."""
    veh, runs, model = setup
    out = cwc.critical_wind(runs, V_HAT, "chinese_hat", "quasi-static", model=model)
    loads = cwc_loads(
        runs, "chinese_hat", runs.params("chinese_hat", V_HAT, out["critical_wind_m_s"])
    )
    peak, _ = cwc.quasi_static_peak(model, loads, runs.hat, V_HAT)
    assert out["converged"]
    assert peak == pytest.approx(runs.settings.threshold, abs=runs.settings.ftol)


def test_root_finders_on_a_known_function():
    """Safeguarded Newton on atan-shaped f (Newton alone overshoots from far away) and
    Illinois both find the exact root."""
    root = 31.7

    def f(x):
        return math.atan(x - root) / 10.0, 0.1 / (1.0 + (x - root) ** 2)

    res = cwc.newton_bracketed(f, 5.0, 1.0, 60.0, xtol=1e-6, ftol=1e-12)
    assert res.converged and res.root == pytest.approx(root, abs=1e-6)
    assert any(h["step"] in ("bisection", "expand") for h in res.history)
    ill = cwc.illinois(lambda x: f(x)[0], 1.0, 60.0, xtol=1e-6, ftol=1e-12)
    assert ill.converged and ill.root == pytest.approx(root, abs=1e-6)


def test_bad_input_raises_before_compiling(setup):
    veh, runs, model = setup
    with pytest.raises(ValueError, match="threshold"):
        cwc.CWCSettings(threshold=1.5)
    with pytest.raises(ValueError, match="averaging"):
        cwc.CWCSettings(averaging="median")
    with pytest.raises(ValueError, match="speeds"):
        cwc.cwc_runs(veh, [0.0, 30.0])
    with pytest.raises(ValueError, match="wind_model"):
        cwc.critical_wind(runs, V_HAT, "storm", "dynamic")
    with pytest.raises(ValueError, match="speed"):
        cwc.critical_wind(runs, 80.0, "chinese_hat", "dynamic")
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    args = parser.parse_args(["cwc", "--speeds-kmh", "5"])
    with pytest.raises(ValueError, match="speeds-kmh"):
        cli.settings_from_args(args)
    args = parser.parse_args(["cwc", "--threshold", "0"])
    with pytest.raises(ValueError, match="threshold"):
        cli.settings_from_args(args)


def test_outputs_have_the_required_columns(tmp_path):
    rows = [
        {
            "train_speed_kmh": v,
            "critical_wind_m_s": 30.0 - v / 50,
            "wind_model": w,
            "method": m,
            "wind_angle_deg": 90.0,
        }
        for v in (120.0, 160.0)
        for w in cwc.WIND_MODELS
        for m in cwc.METHODS
    ]
    details = [
        r
        | {
            "seed": 0,
            "converged": True,
            "evaluations": 4,
            "newton_steps": 3,
            "bisection_steps": 0,
            "peak": 0.9,
            "peak_yaw_deg": 40.0,
            "wall_s": 1.0,
        }
        for r in rows
    ]
    paths = write_cwc(tmp_path, rows, details, {"threshold": 0.9})
    with open(tmp_path / "cwc.csv") as fh:
        read = list(csv.DictReader(fh))
    assert list(read[0]) == list(cwc.CSV_COLUMNS)
    assert len(read) == len(rows)
    assert float(read[1]["critical_wind_m_s"]) == rows[1]["critical_wind_m_s"]
    assert (tmp_path / "cwc.png").stat().st_size > 1000
    assert len(paths) == 4 and not (tmp_path / "cwc_worst_angle.csv").exists()
    # several wind angles: the envelope file, one row per (speed, wind model, method)
    oblique = [r | {"wind_angle_deg": 60.0, "critical_wind_m_s": r["critical_wind_m_s"] - 1}
               for r in rows]  # fmt: skip
    out = tmp_path / "angles"
    paths = write_cwc(out, rows + oblique, details, {"threshold": 0.9})
    with open(out / "cwc_worst_angle.csv") as fh:
        worst = list(csv.DictReader(fh))
    assert list(worst[0]) == list(cwc.ENVELOPE_COLUMNS) and len(worst) == len(rows)
    assert {float(w["worst_wind_angle_deg"]) for w in worst} == {60.0}
    assert float(worst[0]["critical_wind_m_s"]) == oblique[0]["critical_wind_m_s"]
    assert (out / "cwc.png").stat().st_size > 1000 and len(paths) == 5


# -- wind angles (issue 16 item 2) ---------------------------------------------------------

ANGLES_DEG = (30.0, 60.0, 90.0, 120.0)


@pytest.fixture(scope="module")
def angle_sweep(setup):
    """Quasi-static Chinese-hat CWC at 72 and 144 km/h (the layout's 20 and 40 m/s) over
    four wind angles in one call, and the same at the default angle (90°) alone."""
    veh, runs, model = setup
    kw = dict(wind_models=("chinese_hat",), methods=("quasi-static",), settings=runs.settings)
    speeds = [V_RAMP * 3.6, V_HAT * 3.6]  # km/h
    rows, details = cwc.characteristic_wind_curves(
        veh, speeds, wind_angles=[math.radians(a) for a in ANGLES_DEG], **kw
    )
    plain, _ = cwc.characteristic_wind_curves(veh, speeds, **kw)
    return speeds, rows, details, plain


def _by_angle(rows, kmh):
    return {
        r["wind_angle_deg"]: r["critical_wind_m_s"] for r in rows if r["train_speed_kmh"] == kmh
    }


# The CWC load functions as they were before the CWC moved onto the pipeline (commit
# 5584415, before wind angles a72e7a2): a second implementation of its winds — the hat as a
# `ChineseHatGust` of mean U and peak (1 + g I) U at one station, the turbulence through
# `seen_by_train` directly — against which the pipeline's steps are checked.
@eqx.filter_jit
def _old_hat_loads(coefficients, mean_wind, speed, times, peak_time, settings):
    gust = cw.wind.ChineseHatGust(
        mean_wind,
        mean_wind * settings.gust_peak_ratio,
        peak_time,
        settings.gust_time_constant,
        settings.gust_tip_width,
    )
    seen = cw.wind.seen_by_train(gust, speed, 0.0, times=times)
    return cw.aero.unsteady_loads(coefficients, seen)


@eqx.filter_jit
def _old_turbulent_loads_of_field(coefficients, field, speed, times, nose_start, stations):
    seen = cw.wind.seen_by_train(
        field, speed, nose_start, times=times, stations=stations, beyond_field="hold"
    )
    return cw.aero.unsteady_loads(coefficients, seen)


def test_cwc_loads_are_the_pre_pipeline_loads(setup):
    """At θ = 90° the pipeline's CWC loads and their U-derivative (`cwc_loads_jvp`: the hat
    as the gust scenario's rise `g I U` over the steady wind at the spec's five stations; the
    turbulence as `aero_loads` of `wind_field`) equal those of the CWC's own load functions
    before the pipeline (above) to rounding: relative 1e-14 of each channel's largest value
    (measured ≤ 3.2e-15; the hat's yaw moment is 0 from one station, ≈ 1e-10 N m from five
    uniform ones, so the moments are scaled by the side force × car length); another angle
    changes them."""
    veh, runs, model = setup
    u, v = jnp.asarray(30.0), jnp.asarray(V_HAT)
    times = jnp.asarray(runs.hat.load_times)
    lever = float(runs.coefficients.car_length)
    hat = jax.jvp(
        lambda x: _old_hat_loads(runs.coefficients, x, v, times, runs.hat.gust.time, runs.settings),
        (u,),
        (jnp.ones_like(u),),
    )
    spec = runs.turbulent
    base = runs.params("turbulent", V_HAT, 30.0, seed=3)

    def turbulent(x):
        field = wind_field(spec, at_wind(base, x, None))
        stations = jnp.asarray(spec.stations)
        return _old_turbulent_loads_of_field(
            runs.coefficients, field, v, times, spec.nose_start, stations
        )

    cases = (
        ("chinese_hat", hat),
        ("turbulent", jax.jvp(turbulent, (u,), (jnp.ones_like(u),))),
    )
    for wind_model, (ref, dref) in cases:

        def new(angle, wind_model=wind_model):
            p = runs.params(wind_model, V_HAT, 30.0, seed=3, wind_angle=angle)
            return cwc_loads_jvp(runs, wind_model, p)

        loads, tangent = new(math.pi / 2)
        for name in ("side_force", "lift", "roll_moment", "yaw_moment"):
            for got, want, scale_of in ((loads, ref, ref), (tangent, dref, dref)):
                scale = np.max(np.abs(np.asarray(scale_of.side_force)))
                if name in ("roll_moment", "yaw_moment"):
                    scale *= lever
                np.testing.assert_allclose(
                    np.asarray(getattr(got, name)), getattr(want, name), rtol=0, atol=1e-14 * scale
                )
        oblique, _ = new(math.radians(80.0))
        assert np.max(np.abs(np.asarray(oblique.side_force) - np.asarray(ref.side_force))) > 1e2


def test_wind_angle_sweep_at_90_deg_is_the_plain_curve_and_the_envelope_is_lowest(angle_sweep):
    """The sweep's 90° rows equal the default (no angle) CWC bit for bit; the envelope is
    the minimum over the angles at each speed (≤ every curve) and names its angle."""
    speeds, rows, details, plain = angle_sweep
    assert [r["wind_angle_deg"] for r in plain] == [90.0, 90.0]
    at90 = [r for r in rows if r["wind_angle_deg"] == 90.0]
    assert [r["critical_wind_m_s"] for r in at90] == [r["critical_wind_m_s"] for r in plain]
    envelope = cwc.wind_angle_envelope(rows)
    assert len(envelope) == len(speeds)
    for e in envelope:
        curve = _by_angle(rows, e["train_speed_kmh"])
        assert set(curve) == set(ANGLES_DEG)
        assert all(e["critical_wind_m_s"] <= u for u in curve.values())
        assert e["critical_wind_m_s"] == min(curve.values())
        assert curve[e["worst_wind_angle_deg"]] == e["critical_wind_m_s"]
        print(f"{e['train_speed_kmh']:g} km/h: {curve}, worst {e['worst_wind_angle_deg']:g}°")
    assert all(d["converged"] for d in details)


def test_wind_angle_limits_head_and_tail_wind(angle_sweep, setup):
    """Quasi-static, Chinese hat: a wind at 30° (half its speed across the track) needs a
    stronger mean wind than at 90°; at the same 60° from the track a headwind (60°) is worse
    than a tailwind (120°), as the along-track component V ± U cos θ raises or lowers the
    relative air speed. The peak yaw reported is the velocity triangle's at the hat's peak,
    `atan2(U_p sin θ, V + U_p cos θ)`, `U_p = (1 + g I) U*`."""
    speeds, rows, details, plain = angle_sweep
    veh, runs, model = setup
    for kmh in speeds:
        u = _by_angle(rows, kmh)
        assert u[30.0] > u[90.0] and u[60.0] < u[120.0]
    for d in details:
        theta, v = math.radians(d["wind_angle_deg"]), d["train_speed_kmh"] / 3.6
        up = runs.settings.gust_peak_ratio * d["critical_wind_m_s"]
        expected = math.degrees(math.atan2(up * math.sin(theta), v + up * math.cos(theta)))
        assert d["peak_yaw_deg"] == pytest.approx(expected, rel=1e-9)


def test_steady_oblique_wind_is_a_cross_wind_at_the_relative_train_speed(setup):
    """Steady wind (gust peak factor 0): a wind U at θ on a train at V is, for the loads, a
    cross wind U sin θ on a train at V + U cos θ (the velocity triangle); the quasi-static
    oracle sees no speed on straight track, so the critical wind at θ makes the 90°
    criterion at (U* sin θ, V + U* cos θ) reach the threshold, for a headwind and a
    tailwind part."""
    veh, runs, model = setup
    # the speeds the grids cover span the relative speeds V ± U* cos θ
    steady = cwc.cwc_runs(
        veh,
        [5.0, 2 * V_HAT],
        dataclasses.replace(runs.settings, gust_peak_factor=0.0, wind_max=100.0),
    )
    for deg in (60.0, 120.0):
        theta = math.radians(deg)
        out = cwc.critical_wind(
            steady, V_HAT, "chinese_hat", "quasi-static", model=model, wind_angle=theta
        )
        u = out["critical_wind_m_s"]
        v_rel = V_HAT + u * math.cos(theta)
        cross = steady.params("chinese_hat", v_rel, u * math.sin(theta))
        loads = cwc_loads(steady, "chinese_hat", cross)
        peak, _ = cwc.quasi_static_peak(model, loads, steady.hat, v_rel)
        print(f"{deg:g} deg: U* = {u:.4f} m/s; 90 deg at V' = {v_rel:.3f} m/s: peak {peak:.6f}")
        assert out["converged"]
        assert peak == pytest.approx(steady.settings.threshold, abs=steady.settings.ftol)


def test_dynamic_derivative_at_an_oblique_wind(setup, newton):
    """The dynamic residual at θ = 60° (same compiled criterion; the U sin θ, V + U cos θ
    of the loads differentiated by jvp) vs a central difference (h = 1e-3 m/s, tolerance
    1e-3 relative, as at 90°), near the 90° root (a headwind part: the peak is higher)."""
    veh, runs, model = setup
    qs, res, r90, last = newton
    r = cwc.dynamic_residual(runs, V_HAT, "chinese_hat", wind_angle=math.radians(60.0))
    u0, h = res.root, 1e-3
    f0, df = r(u0)
    fd = (r(u0 + h)[0] - r(u0 - h)[0]) / (2 * h)
    print(f"60 deg at {u0:.3f} m/s: residual {f0:.5f}, jvp {df:.6e}, FD {fd:.6e}")
    assert f0 > r90(u0)[0] and df > 0
    assert df == pytest.approx(fd, rel=1e-3)


def test_an_angle_above_wind_max_is_inf_in_a_sweep(setup):
    """At 150° (tailwind part) the quasi-static hat criterion stays below 0.9 up to
    wind_max = 60 m/s at 40 m/s (U* ≈ 64.5 m/s with a wider search): alone that is the
    "raise wind_max" error; in a sweep over angles U* = inf and the envelope takes the
    other angles' minimum."""
    veh, runs, model = setup
    unit = (runs, model, V_HAT, "chinese_hat", None, math.radians(150.0), ("quasi-static",))
    with pytest.raises(ValueError, match="raise wind_max"):
        cwc._cwc_unit((*unit, False))
    [(method, out)] = cwc._cwc_unit((*unit, True))
    assert method == "quasi-static" and out["critical_wind_m_s"] == math.inf
    assert not out["converged"]
    rows = [
        {"train_speed_kmh": 144.0, "wind_model": "chinese_hat", "method": method,
         "wind_angle_deg": a, "critical_wind_m_s": u}
        for a, u in ((150.0, out["critical_wind_m_s"]), (90.0, 35.8))
    ]  # fmt: skip
    [e] = cwc.wind_angle_envelope(rows)
    assert (e["critical_wind_m_s"], e["worst_wind_angle_deg"]) == (35.8, 90.0)


def test_bad_wind_angles_raise_before_compiling(setup):
    veh, runs, model = setup
    for bad in (0.0, math.pi, -0.1, math.nan):
        with pytest.raises(ValueError, match="wind_angle = .* is outside \\(0, pi\\) rad"):
            cwc.critical_wind(runs, V_HAT, "chinese_hat", "dynamic", wind_angle=bad)
    with pytest.raises(ValueError, match="wind_angles must be distinct"):
        cwc.characteristic_wind_curves(veh, [144.0], wind_angles=[1.0, 1.0])
    parser = argparse.ArgumentParser()
    cli.register(parser.add_subparsers())
    for argv, message in (
        (["--wind-angle-deg", "0"], "--wind-angle-deg value 0.0 deg is outside \\(0, 180\\) deg"),
        (["--wind-angles-deg", "30", "180"], "--wind-angles-deg value 180.0 deg is outside"),
        (["--wind-angles-deg", "30", "30"], "--wind-angles-deg has repeated values"),
        (["--wind-angle-deg", "45", "--wind-angles-deg", "30"], "give one of them"),
    ):
        with pytest.raises(ValueError, match=message):
            cli.settings_from_args(parser.parse_args(["cwc", *argv]))
    args = parser.parse_args(["cwc", "--wind-angles-deg", "30", "60,90"])
    assert cli.wind_angles_from_args(args) == [30.0, 60.0, 90.0]
    assert cli.wind_angles_from_args(parser.parse_args(["cwc"])) == [90.0]
