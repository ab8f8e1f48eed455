"""The pipeline on the user's own track (`TrackLayout`, `RunSpec.on_track`) and the `"gust"`
scenario (a Chinese-hat or 1-cos gust on the mean wind, its amplitude a `RunParams` leaf).

- a second implementation: the paper curve and twist faults rebuilt as a `TrackLayout` give
  the paper spec's track, timing and solver budget exactly (so the shared solve sees the
  same inputs); the gust wind against the gust formulas written out in NumPy;
- the layout's twist faults scale with the `twist_slope` leaf (`twist_pattern`);
- gradients: the loads' derivative with respect to the gust amplitude against central
  differences;
- one solve program for the module (`run_on_loads` on one 300 m spec): a gust raises the
  peak unloading, and only from where the gust blows;
- bad input (twists off the track or under the car, a gust off the run, a gust spec without
  its amplitude) is a `ValueError` before anything compiles.
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import cwjax as cw
from cwjax.pipeline import GustShape, TrackLayout, aero_loads, exposed_wind, run_track

_evaluate = eqx.filter_jit(lambda track, s: track.evaluate(s))  # one compile, not op by op

V = 44.704  # m/s, 100 mph
U = 15.0  # m/s


def _segments_track():
    """300 m: 40 m straight, 60 m transition, 160 m of a right-hand R = 1000 m curve with
    100 mm cant, 40 m transition back to straight."""
    cant = 0.1
    return cw.track.from_segments(
        [
            cw.track.hold(40.0),
            cw.track.transition(60.0, 1000.0, cant, direction="right"),
            cw.track.hold(160.0),
            cw.track.transition(40.0),
        ]
    )


@pytest.fixture(scope="module")
def layout():
    faults = cw.track.twist_faults([150.0, 200.0], ratio=[126.0, -91.0])
    return TrackLayout.from_track(_segments_track(), faults, onset=40.0)


@pytest.fixture(scope="module")
def gust_spec(layout):
    shape = GustShape("chinese_hat", position=230.0, time_constant=0.5)
    return cw.RunSpec.on_track(layout, min_speed=V, scenario="gust", wind="steady", gust=shape)


@pytest.fixture(scope="module")
def params(layout):
    return cw.RunParams.on_track(layout, mean_wind=U, speed=V, seed=0, gust_amplitude=0.0)


# -- a second implementation: the paper layout as a TrackLayout -------------------------


def test_the_paper_curve_as_a_track_layout_is_the_paper_run(tmp_path):
    paper = cw.RunSpec.paper("A", quick=True, wind="steady")
    p = cw.RunParams.paper("A", mean_wind=U, twist_ratio=91.0)
    lay = paper.layout
    curve = cw.track.curve(
        float(p.radius),
        float(p.applied_cant),
        length=lay.length,
        transition=lay.transition,
        lead_in=lay.lead_in,
        direction=paper.direction,
    )
    faults = cw.track.twist_faults(
        list(paper.twist_positions),
        slope=[float(p.twist_slope) * k for k in paper.twist_pattern],
        length=lay.twist_length,
        dwell=lay.twist_dwell,
        recovery=lay.twist_recovery,
        blend=lay.twist_blend,
    )
    own = TrackLayout.from_track(
        curve, faults, onset=lay.onset, onset_length=lay.onset_length, loads_dt=lay.loads_dt
    )
    spec = cw.RunSpec.on_track(own, min_speed=paper.min_speed, wind="steady")
    for name in ("start", "end", "n_load_times", "field_duration", "config", "leading_offset"):
        assert getattr(spec, name) == getattr(paper, name), name
    np.testing.assert_array_equal(spec.field_positions, paper.field_positions)
    np.testing.assert_array_equal(spec.stations, paper.stations)
    s = np.linspace(-5.0, 330.0, 1341)
    a, b = _evaluate(run_track(spec, p), s), _evaluate(run_track(paper, p), s)
    for name in ("curvature", "cant", "cross_level", "cant_angle", "elevation"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=1e-15)
    # the wind of both (steady, faded in from the same onset) is the same function
    t = jnp.asarray(spec.load_times)
    x = spec.nose_start + V * t
    np.testing.assert_array_equal(
        exposed_wind(spec, p, None).velocity(x, t), exposed_wind(paper, p, None).velocity(x, t)
    )


def test_the_twist_faults_scale_with_the_twist_slope_leaf(layout, gust_spec, params):
    assert layout.twist_pattern == pytest.approx((1.0, -126.0 / 91.0), rel=1e-15)
    assert float(params.twist_slope) == 1.0 / 126.0
    s = np.linspace(140.0, 250.0, 441)
    base = _evaluate(run_track(gust_spec, params), s).cross_level
    doubled = _evaluate(run_track(gust_spec, params.replace(twist_slope=2.0 / 126.0)), s)
    doubled = doubled.cross_level
    np.testing.assert_allclose(doubled, 2.0 * base, rtol=1e-14, atol=1e-17)
    # the plateaux: +3/126 m after the first ramp, -3/91 m after the second
    at = _evaluate(run_track(gust_spec, params), np.array([153.5, 203.5])).cross_level
    np.testing.assert_allclose(at, [3.0 / 126.0, -3.0 / 91.0], rtol=1e-12)


# -- the gust wind against its formulas --------------------------------------------------


def _smoothstep(z):
    z = np.clip(z, 0.0, 1.0)
    return z * z * (3.0 - 2.0 * z)


def test_the_chinese_hat_gust_is_its_formula_on_the_faded_in_mean_wind(gust_spec, params):
    amplitude = 12.0
    t = np.asarray(gust_spec.load_times)
    x = gust_spec.nose_start + V * t
    u = exposed_wind(gust_spec, params.replace(gust_amplitude=amplitude), None).velocity(x, t)
    t_peak = (230.0 - gust_spec.start) / V
    w, tau = 0.05, 0.5
    hat = np.exp(-(np.sqrt((t - t_peak) ** 2 + w**2) - w) / tau)
    mean = U * _smoothstep((x - 40.0) / 50.0)
    np.testing.assert_allclose(np.asarray(u), mean + amplitude * hat, rtol=1e-13, atol=1e-12)
    i = int(np.argmin(np.abs(t - t_peak)))
    assert abs(float(u[i]) - (U + amplitude)) < 0.5  # the peak at the car centre's passage
    # amplitude 0: exactly the constant scenario's wind
    plain = cw.RunSpec.on_track(gust_spec.layout, min_speed=V, wind="steady")
    np.testing.assert_array_equal(
        exposed_wind(gust_spec, params, None).velocity(x, t),
        exposed_wind(plain, params, None).velocity(x, t),
    )


@pytest.mark.parametrize("by", ["duration", "length"])
def test_the_cosine_gust_is_its_formula(layout, params, by):
    duration = 2.0
    shape = (
        GustShape("cosine", position=200.0, duration=duration)
        if by == "duration"
        else GustShape("cosine", position=200.0, length=duration * V)
    )
    spec = cw.RunSpec.on_track(layout, min_speed=V, scenario="gust", wind="steady", gust=shape)
    t = np.asarray(spec.load_times)
    x = spec.nose_start + V * t
    u = exposed_wind(spec, params.replace(gust_amplitude=8.0), None).velocity(x, t)
    t0 = (200.0 - spec.start) / V - 0.5 * duration
    phase = np.clip((t - t0) / duration, 0.0, 1.0)
    expected = U * _smoothstep((x - 40.0) / 50.0) + 4.0 * (1.0 - np.cos(2 * np.pi * phase))
    np.testing.assert_allclose(np.asarray(u), expected, rtol=1e-12, atol=1e-12)


def test_the_loads_gradient_in_the_gust_amplitude_is_the_finite_difference(gust_spec, params):
    def peak_side_force(amplitude):
        loads = aero_loads(gust_spec, params.replace(gust_amplitude=amplitude), None)
        return jnp.max(loads.side_force)

    a, h = 10.0, 1e-3
    g = float(jax.grad(peak_side_force)(a))
    fd = (float(peak_side_force(a + h)) - float(peak_side_force(a - h))) / (2 * h)
    assert g > 0.0
    np.testing.assert_allclose(g, fd, rtol=1e-6)


# -- one solve program ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def gust_runs(gust_spec, params):
    """The run without and with a 10 m/s gust (one `run_on_loads` compile for both)."""
    out = {}
    for amplitude in (0.0, 10.0):
        p = params.replace(gust_amplitude=amplitude)
        out[amplitude] = cw.pipeline.run_on_loads(gust_spec, p, aero_loads(gust_spec, p, None))
    return out


def test_a_gust_raises_the_unloading_where_it_blows(gust_runs, gust_spec):
    calm, gust = gust_runs[0.0], gust_runs[10.0]
    assert bool(calm.ok) and bool(gust.ok)
    assert float(gust.peak_unloading_ratio) > float(calm.peak_unloading_ratio)
    d = np.asarray(gust.distance)
    rise = np.max(np.asarray(gust.unloading) - np.asarray(calm.unloading), axis=1)
    change = np.max(np.abs(np.asarray(gust.unloading) - np.asarray(calm.unloading)), axis=1)
    # the gust unloads the windward wheels most where it peaks (the car is 20 m long, and
    # the admittance and the roll lag behind the wind)
    assert np.max(rise) > 0.1
    assert abs(d[int(np.argmax(rise))] - 230.0) < 30.0
    # a 0.5 s hat at 44.7 m/s: e^-1 at ±22 m; 5 time constants before it the rise is 0.7 %
    before = d < 230.0 - 5 * 0.5 * V
    assert np.max(change[before]) < 0.02 * np.max(change)


# -- bad input before any compile ---------------------------------------------------------


def test_twists_off_the_track_or_under_the_car_are_refused(layout):
    track = _segments_track()
    with pytest.raises(ValueError, match=r"twist_positions\[0\] \(a fault 34 m long\) = 280"):
        TrackLayout.from_track(track, cw.track.twist_faults(280.0, ratio=126.0))
    with pytest.raises(ValueError, match=r"twist_positions\[1\] .* outside the allowed range"):
        TrackLayout.from_track(track, cw.track.twist_faults([100.0, 120.0], ratio=126.0))
    near = TrackLayout.from_track(track, cw.track.twist_faults(12.0, ratio=126.0))
    with pytest.raises(ValueError, match=r"= 12.0 m is outside the allowed range \[21.56, 266\]"):
        cw.RunSpec.on_track(near, min_speed=V)


def test_a_gust_off_the_run_and_a_gust_without_amplitude_are_refused(layout, gust_spec):
    shape = GustShape("chinese_hat", position=295.0)
    with pytest.raises(ValueError, match=r"gust position = 295 m .* \[10.78, 288.78\] m"):
        cw.RunSpec.on_track(layout, min_speed=V, scenario="gust", gust=shape)
    with pytest.raises(ValueError, match="a cosine gust needs its duration"):
        GustShape("cosine", position=100.0)
    p = cw.RunParams.on_track(layout, speed=V)
    with pytest.raises(ValueError, match="gust_amplitude = None for a spec of scenario 'gust'"):
        cw.run(gust_spec, p)
    with pytest.raises(ValueError, match="scenario = 'sudden' on a TrackLayout"):
        cw.RunSpec.on_track(layout, min_speed=V, scenario="sudden")


def test_a_gust_at_a_time_peaks_then_at_every_speed(layout):
    """`GustShape(time=t_p)` (the CWC's gust): the rise over the mean is the amplitude at
    `t_p` on the run's clock whatever the speed (the position-anchored gust peaks at
    `(position − start)/V` instead), and `exp(−(sqrt(s² + w²) − w)/τ)` of it at `s = 3 τ`
    from the peak (the hat's formula with its cusp rounded over the tip width w)."""
    tau, t_p, amp, w = 0.5, 1.5, 6.0, 0.05
    timed = GustShape("chinese_hat", time=t_p, time_constant=tau, tip_width=w)
    placed = GustShape("chinese_hat", position=230.0, time_constant=tau, tip_width=w)
    base = cw.wind.UniformWind(U)
    for v in (20.0, V):
        at = cw.pipeline.gust_wind(base, timed, amp, v, 10.0)
        rise = [float(at.velocity(0.0, t)) - U for t in (t_p, t_p + 3 * tau)]
        far = amp * np.exp(-(np.hypot(3 * tau, w) - w) / tau)
        np.testing.assert_allclose(rise, [amp, far], rtol=1e-12)
        there = cw.pipeline.gust_wind(base, placed, amp, v, 10.0)
        peak = float(there.velocity(0.0, (230.0 - 10.0) / v)) - U
        assert peak == pytest.approx(amp, rel=1e-12)
    with pytest.raises(ValueError, match="exactly one of them"):
        GustShape("chinese_hat", position=230.0, time=1.0)
    with pytest.raises(ValueError, match="exactly one of them"):
        GustShape("chinese_hat")
    late = GustShape("chinese_hat", time=100.0)
    with pytest.raises(
        ValueError, match=r"gust time = 100.0 s is outside the allowed range \[0, 6.21868\] s"
    ):
        cw.RunSpec.on_track(layout, min_speed=V, scenario="gust", gust=late)


def test_no_onset_means_the_wind_blows_from_the_start_and_a_time_window(layout):
    """`TrackLayout(onset=None)`: the exposed wind is the mean wind everywhere, also behind
    the run start (an onset at 40 m fades it to 0 there); `RunSpec(averaging_time=τ_a)`:
    the metrics' moving average spans `τ_a V` metres, else `layout.window`."""
    free = TrackLayout.from_track(_segments_track(), onset=None)
    p = cw.RunParams.on_track(free, speed=V, mean_wind=U)
    spec = cw.RunSpec.on_track(free, min_speed=V, wind="steady", averaging_time=0.5)
    faded = cw.RunSpec.on_track(layout, min_speed=V, wind="steady")
    x = jnp.asarray([0.0, 20.0, 100.0])
    np.testing.assert_array_equal(np.asarray(exposed_wind(spec, p, None).velocity(x, 1.0)), U)
    assert float(exposed_wind(faded, p, None).velocity(x[1], 1.0)) == 0.0
    assert spec.window(V) == pytest.approx(0.5 * V) and faded.window(V) == layout.window
    assert free.attrs()["layout_onset"] == "none"
    with pytest.raises(
        ValueError, match=r"averaging_time = 0.0 s is outside the allowed range \(0, 10\] s"
    ):
        cw.RunSpec.on_track(free, min_speed=V, averaging_time=0.0)
