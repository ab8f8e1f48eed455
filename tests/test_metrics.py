"""Derailment metrics against independent NumPy/SciPy implementations and analytic cases."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad

import cwjax.metrics as m

DS = 0.5
S = np.arange(0.0, 60.0 + DS / 2, DS)


def _signal(n_cols=3, seed=0):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(size=(S.size, n_cols)), axis=0) * 0.05


def test_ratios_analytic():
    Y = np.array([10e3, -5e3, 3e3])
    Q = np.array([50e3, 40e3, 0.0])
    np.testing.assert_allclose(np.asarray(m.flange_climb_ratio(Y, Q)), [0.2, -0.125, 3e3])
    np.testing.assert_allclose(np.asarray(m.unloading_ratio(Q, 50e3)), [0.0, 0.2, 1.0])
    with pytest.raises(ValueError, match=r"Q0 = -1\.0 N"):
        m.unloading_ratio(Q, -1.0)
    q = np.array([[40e3, 60e3], [50e3, 0.0]])
    np.testing.assert_allclose(
        np.asarray(m.unloading_ratio(q, np.array([50e3, 60e3]))), [[0.2, 0.0], [0.0, 1.0]]
    )
    with pytest.raises(ValueError, match="trailing axes"):
        m.unloading_ratio(q, np.ones(3))


def _numpy_window_mean(s, x, i, window):
    """Mean of the linear interpolant over [s_i - w/2, s_i + w/2] ∩ record (scipy quad)."""
    lo, hi = max(s[0], s[i] - window / 2), min(s[-1], s[i] + window / 2)
    val, _ = quad(lambda u: np.interp(u, s, x), lo, hi, points=s[(s > lo) & (s < hi)], limit=200)
    return val / (hi - lo)


@pytest.mark.parametrize("window", [2.0, 1.3, 7.75])
def test_sliding_mean_against_quadrature(window):
    x = _signal()
    got = np.asarray(m.sliding_mean(x, S, window))
    for i in (0, 1, 2, 17, 60, S.size - 2, S.size - 1):
        for j in range(3):
            assert got[i, j] == pytest.approx(
                _numpy_window_mean(S, x[:, j], i, window), rel=1e-10, abs=1e-13
            )


def test_sliding_mean_two_metre_window_is_trapezoid_convolution():
    x = _signal(1)[:, 0]
    w = np.array([0.5, 1, 1, 1, 0.5]) / 4.0  # 2 m over 0.5 m samples
    ref = np.convolve(x, w, mode="same")
    got = np.asarray(m.sliding_mean(x, S, 2.0))
    np.testing.assert_allclose(got[2:-2], ref[2:-2], rtol=1e-12, atol=1e-14)


def test_sliding_mean_checks_grid_and_jits():
    bad = S.copy()
    bad[5] += 0.1
    with pytest.raises(ValueError, match="uniform"):
        m.sliding_mean(np.zeros(S.size), bad)
    with pytest.raises(ValueError, match=r"window = -2\.0 m"):
        m.sliding_mean(np.zeros(S.size), S, -2.0)
    x = _signal()
    jitted = jax.jit(m.sliding_mean)(jnp.asarray(x), jnp.asarray(S), 2.0)
    np.testing.assert_allclose(np.asarray(jitted), np.asarray(m.sliding_mean(x, S)), rtol=1e-14)


def _numpy_longest_run(x, ds, thr, interpolated):
    best, i, n = 0.0, 0, len(x)
    while i < n:
        if x[i] >= thr:
            j = i
            while j + 1 < n and x[j + 1] >= thr:
                j += 1
            if interpolated:
                length = (j - i) * ds
                if i > 0:
                    length += ds * (x[i] - thr) / (x[i] - x[i - 1])
                if j < n - 1:
                    length += ds * (x[j] - thr) / (x[j] - x[j + 1])
            else:
                length = (j - i + 1) * ds
            best = max(best, length)
            i = j + 1
        else:
            i += 1
    return best


@pytest.mark.parametrize("convention", ["samples", "interpolated"])
def test_exceedance_length_against_numpy(convention):
    x = 1.0 + _signal(4, seed=2) * 3
    got = np.asarray(m.exceedance_length(x, S, 1.0, convention=convention))
    for j in range(4):
        want = _numpy_longest_run(x[:, j], DS, 1.0, convention == "interpolated")
        assert got[j] == pytest.approx(want, rel=1e-12, abs=1e-12)


def test_exceedance_length_analytic_triangle_and_paper_plateau():
    # triangle peak 1.5 at 30.2 m, slope 0.5/m: x ≥ 1 for |s - 30.2| ≤ 1 → exactly 2 m
    x = 1.5 - 0.5 * np.abs(S - 30.2)
    assert float(m.exceedance_length(x, S, convention="interpolated")) == pytest.approx(2.0)
    assert float(m.exceedance_length(x, S)) == pytest.approx(2.0)  # 4 samples × 0.5 m
    # fully unloaded plateau of 4 samples: the paper's "1 (2 m)" under the samples rule
    dq = np.where((S >= 10.0) & (S <= 11.5), 1.0, 0.3)
    assert float(m.exceedance_length(dq, S, threshold=1.0)) == 2.0
    assert float(m.exceedance_length(np.zeros(S.size), S)) == 0.0
    with pytest.raises(ValueError, match="convention"):
        m.exceedance_length(dq, S, convention="cells")


def test_smooth_peak_converges_and_is_differentiable():
    x = jnp.asarray(_signal(1)[:, 0])
    hard = float(m.peak(x))
    assert hard == float(np.max(np.asarray(x)))
    n = x.shape[0]
    errs = []
    for T in (1e-1, 1e-2, 1e-3, 1e-4):
        sp = float(m.smooth_peak(x, T))
        assert hard <= sp <= hard + T * np.log(n) + 1e-15
        errs.append(sp - hard)
    assert errs[-1] < 1e-3 * errs[0] and errs[-1] < 1e-4 * np.log(n)
    # gradient = softmax weights, against central finite differences
    T = 0.05
    g = np.asarray(jax.grad(lambda v: m.smooth_peak(v, T))(x))
    assert g.sum() == pytest.approx(1.0, rel=1e-12)
    for i in (int(np.argmax(np.asarray(x))), 3):
        e = np.zeros(n)
        e[i] = 1e-6
        fd = (float(m.smooth_peak(x + e, T)) - float(m.smooth_peak(x - e, T))) / 2e-6
        assert g[i] == pytest.approx(fd, rel=1e-6, abs=1e-9)  # FD round-off ~ eps·|x|/h
    with pytest.raises(ValueError, match="temperature"):
        m.smooth_peak(x, 0.0)


def test_en14363_percentiles_against_numpy():
    x = _signal(2, seed=5)
    lo, hi = m.en14363_percentiles(x, S, window=2.0)
    filt = np.stack(
        [[_numpy_window_mean(S, x[:, j], i, 2.0) for i in range(S.size)] for j in range(2)], axis=1
    )
    np.testing.assert_allclose(np.asarray(lo), np.quantile(filt, 0.0015, axis=0), rtol=1e-9)
    np.testing.assert_allclose(np.asarray(hi), np.quantile(filt, 0.9985, axis=0), rtol=1e-9)


@pytest.mark.parametrize("window", [2.0, 1.0, 3.0])
def test_window_mean_of_an_oscillation_is_exact_and_sampled_means_alias(window):
    """A 4 m⁻¹ oscillation (period 0.25 m, the wheelset modes at 100 mph) on 0.5 m samples:
    from its exact running integral `window_mean` gives the analytic moving average,
    `sin(k s) · sin(k w/2)/(k w/2)` (windows whose half is a whole number of samples);
    `sliding_mean` of the samples sees only an alias."""
    s = 0.5 * np.arange(80)
    k = 2.0 * np.pi * 4.0 + 0.3  # rad/m
    cumulative = (1.0 - np.cos(k * s)) / k  # ∫_0^s sin(k u) du
    got = np.asarray(m.window_mean(cumulative, s, window))
    h = 0.5 * window
    inner = (s - h >= s[0]) & (s + h <= s[-1])
    exact = np.sin(k * s) * np.sin(k * h) / (k * h)
    np.testing.assert_allclose(got[inner], exact[inner], rtol=0, atol=1e-12)
    sampled = np.asarray(m.sliding_mean(np.sin(k * s), s, window))
    assert np.max(np.abs(sampled[inner] - exact[inner])) > 0.1  # aliased
    if window == 2.0:  # cut window at the start: the mean over [0, 1 m] inside the record
        assert got[0] == pytest.approx((1.0 - np.cos(k * h)) / (k * h), abs=1e-12)


def test_window_mean_of_a_piecewise_linear_signal_equals_sliding_mean():
    x = _signal(3, seed=2)
    ds = S[1] - S[0]
    c = np.concatenate([np.zeros((1, 3)), np.cumsum(0.5 * ds * (x[1:] + x[:-1]), 0)], 0)
    np.testing.assert_allclose(
        np.asarray(m.window_mean(c, S, 2.0)), np.asarray(m.sliding_mean(x, S, 2.0)), rtol=1e-11
    )
    with pytest.raises(ValueError, match="window"):
        m.window_mean(c, S, 0.0)


def test_running_gear_unloading_of_linear_wheel_loads():
    """`RunMetrics.running_gear_unloading`: per running gear the mean ΔQ/Q of its windward
    (right-hand) wheels ws1R, ws2R | ws3R, ws4R. Wheel loads linear in distance have a 2 m
    window mean equal to their value at the window's centre (exact, from the trapezoid
    running integral), so inside the record the criterion is `(Q0 − Q(s))/Q0` averaged over
    the two wheels, written out here; its peak, gear and place, and the smooth peak within
    `[peak, peak + T log(2 n)]`."""
    from types import SimpleNamespace

    d = np.arange(0.0, 40.0 + 1e-9, 0.5)
    n = d.size
    q0 = np.full(8, 60e3)
    slope = np.linspace(-400.0, 500.0, 8)  # N/m, every wheel its own
    Q = q0 - slope * (d[:, None] - d[0])
    cum = np.concatenate([np.zeros((1, 8)), np.cumsum(0.5 * (Q[1:] + Q[:-1]) * 0.5, axis=0)])
    traj = SimpleNamespace(
        distance=jnp.asarray(d),
        Q=jnp.asarray(Q),
        Y=jnp.zeros((n, 8)),
        Q0=jnp.asarray(q0),
        cumulative_Q=jnp.asarray(cum),
        cumulative_flange_climb=jnp.zeros((n, 8)),
        distance_reached=jnp.asarray(d[-1]),
        ok=jnp.asarray(True),
        wheelset_offset=jnp.asarray([9.0, 6.0, -6.0, -9.0]),
        car_roll=jnp.zeros(n),
        car_lateral_acceleration=jnp.zeros(n),
        result=jnp.asarray(0),
        num_steps=jnp.asarray(100),
    )
    T = 1e-3
    rm = m.run_metrics(traj, window=2.0, temperature=T)
    inside = (d >= d[0] + 1.0) & (d <= d[-1] - 1.0)
    dq = (q0 - Q) / q0
    want = np.stack([0.5 * (dq[:, a] + dq[:, b]) for a, b in m.WINDWARD_WHEELS], axis=-1)
    gears = np.asarray(rm.running_gear_unloading)
    np.testing.assert_allclose(gears[inside], want[inside], rtol=0, atol=1e-12)
    assert m.WINDWARD_WHEELS == ((1, 3), (5, 7))
    peak = float(rm.peak_running_gear_unloading)
    assert peak == np.max(gears)
    i, g = np.unravel_index(np.argmax(gears), gears.shape)
    assert int(rm.peak_running_gear) == g == 1  # the steepest unloading slopes are ws3R, ws4R
    assert float(rm.peak_running_gear_at) == d[i]
    assert peak <= float(rm.smooth_peak_running_gear_unloading) <= peak + T * np.log(2 * n)
