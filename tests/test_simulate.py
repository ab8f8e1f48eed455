"""`cwjax.simulate`: short runs, mirrored wind, vmap == loop, gradients vs finite differences,
failure reporting and bad input."""

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import cwjax as cw
from cwjax.solve import SimulationConfig, SimulationError, failure_report

LENGTH = 80.0
SPEED = 40.0
H_PRESSURE = 2.0  # m, assumed centre of pressure for the test loads (roll = -F h)


@pytest.fixture(scope="module")
def vehicle():
    return cw.vehicle.manchester_vehicle1()


# One configuration and one input structure for (almost) every run, so the compiled solve
# is shared: a fixed step (stable for this model, no accept/reject decisions, so results are
# smooth in the inputs and bitwise reproducible under vmap).
# The step budget is explicit (the 40 m/s runs need ≈ 2 900 steps) so that the batched
# program of test_vmap_equals_loop also serves test_failure_report_in_a_batch, where an
# 8 m/s member runs out of it.
CONFIG = SimulationConfig(constant_step=5e-4, load_ramp=10.0, max_steps=5000)


STRAIGHT = cw.track.straight(LENGTH)  # built outside any trace: its length stays concrete


def make_track(twist_slope=0.0):
    twist = cw.track.twist_faults(35.0, slope=twist_slope, length=3.0, recovery=10.0)
    return cw.track.with_twist_faults(STRAIGHT, twist)


@pytest.fixture(scope="module")
def track():
    return make_track(0.0)


def side_loads(force, duration=8.0, dt=0.01):
    t = np.arange(int(round(duration / dt)) + 1) * dt
    f = jnp.asarray(force, dtype=float) * jnp.ones(t.shape)
    z = jnp.zeros(t.shape)
    return cw.aero.AeroLoads(t, f, z, -H_PRESSURE * f, z)


@pytest.fixture(scope="module")
def windy(vehicle, track):
    plus = cw.simulate(vehicle, track, SPEED, side_loads(30e3), config=CONFIG)
    minus = cw.simulate(vehicle, track, SPEED, side_loads(-30e3), config=CONFIG)
    return plus, minus


def test_short_run_static_start_and_wind_response(vehicle, windy):
    plus, _ = windy
    assert bool(plus.ok) and int(plus.result) == 0
    n = plus.distance.shape[0]
    assert plus.Q.shape == (n, 8) and plus.unloading_ratio.shape == (n, 8)
    np.testing.assert_allclose(plus.distance[1] - plus.distance[0], 0.5)
    # at the start: static equilibrium, ΔQ/Q = 0 (before the loads ramp in)
    np.testing.assert_allclose(np.asarray(plus.unloading_ratio[0]), 0.0, atol=1e-3)
    np.testing.assert_allclose(
        float(jnp.sum(plus.Q[0])), float(vehicle.total_mass * 9.80665), rtol=1e-4
    )
    # wind in +y unloads the windward (right) wheels; the level is that of the rigid
    # moment balance F h_p / (8 b0 Q0) up to the (still oscillating) body roll response
    end = np.asarray(plus.unloading_ratio[-1])
    right, left = end[1::2], end[0::2]
    assert np.all(right > 0) and np.all(left < 0)
    b0 = 0.5 * float(vehicle.wheel_rail.table.contact_distance)
    rigid = 30e3 * H_PRESSURE / (8 * b0) / float(vehicle.static_wheel_load())
    assert 0.5 * rigid < np.mean(right) < 1.5 * rigid


def test_running_integrals_are_the_integrals_of_the_wheel_loads(windy):
    """`cumulative_Q` and `cumulative_flange_climb` (integrated with the state) grow between
    samples by the integral of the sampled Q and Y/Q: on this run without twist the loads
    are smooth on 0.5 m, so the trapezoid rule of the samples agrees to ≪ 1e-3 Q0 per metre."""
    plus, _ = windy
    d = np.asarray(plus.distance)
    ds = np.diff(d)[:, None]
    q = np.asarray(plus.Q)
    yq = np.asarray(plus.flange_climb_ratio)
    q0 = float(plus.Q0[0])
    np.testing.assert_allclose(np.asarray(plus.cumulative_Q)[0], 0.0, atol=1e-9)
    grow_q = np.diff(np.asarray(plus.cumulative_Q), axis=0)
    grow_y = np.diff(np.asarray(plus.cumulative_flange_climb), axis=0)
    trap_q = 0.5 * ds * (q[1:] + q[:-1])
    trap_y = 0.5 * ds * (yq[1:] + yq[:-1])
    np.testing.assert_allclose(grow_q / 0.5, trap_q / 0.5, rtol=0, atol=1e-3 * q0)
    np.testing.assert_allclose(grow_y / 0.5, trap_y / 0.5, rtol=0, atol=1e-3)


def test_mirrored_wind_mirrors_response(windy):
    plus, minus = windy
    qm = np.asarray(minus.Q).reshape(-1, 4, 2)[:, :, ::-1]  # swap left/right
    np.testing.assert_allclose(qm, np.asarray(plus.Q).reshape(-1, 4, 2), rtol=1e-8)
    np.testing.assert_allclose(
        np.asarray(minus.wheelset_lateral), -np.asarray(plus.wheelset_lateral), atol=1e-12
    )
    np.testing.assert_allclose(np.asarray(minus.car_roll), -np.asarray(plus.car_roll), atol=1e-12)


def _batch(vehicle, track, speeds, forces):
    """Runs vmapped over (speed, side force): one compiled program for the batch tests."""
    run = lambda v, f: cw.simulate(vehicle, track, v, side_loads(f), config=CONFIG)  # noqa: E731
    return jax.vmap(run)(jnp.asarray(speeds, dtype=float), jnp.asarray(forces, dtype=float))


def test_vmap_equals_loop(vehicle, track):
    forces = jnp.array([-20e3, 10e3, 35e3])
    batch = _batch(vehicle, track, [SPEED] * 3, forces)
    assert failure_report(batch) == []
    assert batch.Q.shape[0] == 3
    for i, f in enumerate(forces):
        single = cw.simulate(vehicle, track, SPEED, side_loads(float(f)), config=CONFIG)
        np.testing.assert_allclose(np.asarray(batch.Q[i]), np.asarray(single.Q), rtol=1e-9)
        assert int(batch.num_steps[i]) == int(single.num_steps)


def test_failure_report_in_a_batch(vehicle, track):
    # the slow run lasts 7.3 s and needs 14 600 steps of the 5 000 in CONFIG
    batch = _batch(vehicle, track, [SPEED, 8.0, SPEED], [0.0, 0.0, 0.0])
    report = failure_report(batch)
    assert [r["case"] for r in report] == [1]
    assert report[0]["result"] == 1 and "maximum number" in report[0]["reason"]
    # 5000 steps of 0.5 ms at 8 m/s: 20 m from the start at 10.78 m
    assert 10.78 + 19.0 <= report[0]["distance_reached"] <= 10.78 + 20.5
    assert bool(batch.ok[0]) and not bool(batch.ok[1]) and bool(batch.ok[2])


def test_single_failed_run_raises(vehicle, track, monkeypatch):
    import cwjax.solve._simulate as sim

    real = sim._solve

    def failing(*args, **kwargs):  # the real solve, marked as failed after 5 m
        traj = real(*args, **kwargs)
        return eqx.tree_at(
            lambda t: (t.ok, t.result, t.distance_reached),
            traj,
            (jnp.asarray(False), jnp.asarray(1), traj.distance[10]),
        )

    monkeypatch.setattr(sim, "_solve", failing)
    with pytest.raises(SimulationError, match=r"failed at distance 15\.78 m .*maximum number"):
        cw.simulate(vehicle, track, SPEED, side_loads(0.0), config=CONFIG)


def test_bad_input_raises_before_compiling(vehicle, track, monkeypatch):
    import cwjax.solve._simulate as sim

    def no_compile(*args, **kwargs):
        raise AssertionError("compiled despite bad input")

    monkeypatch.setattr(sim, "_solve", no_compile)
    with pytest.raises(ValueError, match="speed"):
        cw.simulate(vehicle, track, 0.0)
    with pytest.raises(ValueError, match="speed"):
        cw.simulate(vehicle, track, -3.0)
    with pytest.raises(ValueError, match="shorter than the vehicle"):
        cw.simulate(vehicle, cw.track.straight(20.0), SPEED)
    with pytest.raises(ValueError, match="loads.times"):
        cw.simulate(vehicle, track, SPEED, side_loads(1e3, duration=1.0))
    with pytest.raises(ValueError, match="wheelset_mass"):
        cw.simulate(eqx.tree_at(lambda v: v.wheelset_mass, vehicle, 0.0), track, SPEED)
    # 10 km/s ran and returned ok=True before (issue 14): now refused, range named
    msg = r"speed = 10000.0 m/s is outside the allowed range \(0, 150\] m/s"
    with pytest.raises(ValueError, match=msg):
        cw.simulate(vehicle, track, 1e4)
    with pytest.raises(TypeError, match=r"vehicle is a NoneType; allowed: a cwjax.vehicle.Vehicle"):
        cw.simulate(None, track, SPEED)


FORWARD = SimulationConfig(constant_step=5e-4, load_ramp=10.0, adjoint="forward")


def _peak_unloading(vehicle, force, twist_slope, anti_roll, config=CONFIG):
    veh = eqx.tree_at(lambda v: v.secondary.anti_roll_stiffness, vehicle, anti_roll)
    traj = cw.simulate(veh, make_track(twist_slope), SPEED, side_loads(force), config=config)
    return cw.metrics.smooth_peak(traj.unloading_ratio.reshape(-1), 0.01)


def _central_difference(vehicle, x0, i, rel):
    """Central difference of the smooth peak w.r.t. parameter i, step `rel·x0[i]`."""
    h = rel * x0[i]
    up, down = x0.copy(), x0.copy()
    up[i] += h
    down[i] -= h
    return (float(_peak_unloading(vehicle, *up)) - float(_peak_unloading(vehicle, *down))) / (2 * h)


@pytest.fixture(scope="module")
def gradient(vehicle):
    """d(smooth peak ΔQ/Q)/d(side force, twist slope, anti-roll stiffness), forward mode:
    one compiled function for both gradient tests (the vehicle stays concrete)."""
    return jax.jit(jax.jacfwd(lambda x: _peak_unloading(vehicle, x[0], x[1], x[2], FORWARD)))


def test_gradients_match_central_differences(vehicle, gradient):
    """Forward-mode autodiff (diffrax ForwardMode, `jax.jacfwd`) vs central differences.

    Reverse mode (RecursiveCheckpointAdjoint) is the same derivative and is exercised in
    benchmarks/vehicle.py; forward mode is used here because it compiles much faster.
    """
    # a 1:300 twist and 10 kN: no wheel lift, so the peak is a smooth function of the inputs
    # (with 1:126 a wheel lifts, the peak saturates and central differences need h < 1e-5)
    x0 = np.array([10e3, 1.0 / 300.0, 940e3])
    grad = np.asarray(gradient(jnp.asarray(x0)))
    # steps checked by a scan over 1e-3 … 1e-5 (the derivative is flat to 1e-6 there; the
    # twist slope needs the smaller step, the others lose digits to round-off below 1e-4)
    for i, rel in enumerate((1e-4, 1e-5, 1e-4)):
        fd = _central_difference(vehicle, x0, i, rel)
        print(f"param {i}: autodiff {grad[i]:.8e} central FD {fd:.8e}")
        assert grad[i] == pytest.approx(fd, rel=1e-4, abs=0.0)
    assert np.all(np.abs(grad) > 0)


def test_lifted_wheel_lands_and_the_loads_settle(vehicle):
    """A 1:100 twist under a 50 kN side force lifts wheels (Q → 0). With the presets'
    Hunt–Crossley contact damping (α = C_t/Q0, docs/vehicle.md) the wheels land and the
    loads settle: over the last 15 m (≥ 20 m after the twist) the wheelset loads vary by
    < 2 % of 2 Q0 (measured ≈ 0.7 %, the slowly decaying car-body transient). With α = 0
    the landing is elastic and the creep forces keep the wheelset hopping (≈ 26 % here):
    the check tells the two apart."""
    assert float(vehicle.wheel_rail.contact_damping) == pytest.approx(
        float(cw.vehicle.TRACK_DAMPING / vehicle.static_wheel_load()), rel=1e-12
    )
    q0 = float(vehicle.static_wheel_load())
    spread = {}
    for name, veh in (
        ("damped", vehicle),
        ("elastic", eqx.tree_at(lambda v: v.wheel_rail.contact_damping, vehicle, 0.0)),
    ):
        traj = cw.simulate(veh, make_track(1.0 / 100.0), SPEED, side_loads(50e3), config=CONFIG)
        assert bool(traj.ok)
        d, q = np.asarray(traj.distance), np.asarray(traj.Q)
        assert q.min() <= 0.01 * q0  # a wheel did lift
        wheelset = (q[:, 0::2] + q[:, 1::2]) / (2.0 * q0)
        spread[name] = float(np.max(np.std(wheelset[d > d[-1] - 15.0], axis=0)))
    print(f"wheelset-load std over the last 15 m: {spread}")
    assert spread["damped"] < 0.02
    assert spread["elastic"] > 0.05


def test_gradients_through_a_wheel_lift(vehicle, gradient):
    """Through a wheel lift (35 kN, 1:110 twist: a wheel reaches Q = 0) the central
    differences still converge to the autodiff gradient like r² (10× smaller step, ≈ 100×
    smaller error; ≥ 30× required, or already at the ≈ 1e-6 round-off floor), reaching
    ≤ 1e-4 at r = 1e-5. With the earlier 10 nm rounding of the contact approach the
    derivative after a lift was wrong by factors of 1e2–1e5 and no step converged
    (docs/vehicle.md, "Derivatives through a wheel lift")."""
    x0 = np.array([35e3, 1.0 / 110.0, 940e3])
    traj = cw.simulate(vehicle, make_track(x0[1]), SPEED, side_loads(x0[0]), config=CONFIG)
    assert float(jnp.min(traj.Q)) <= 0.01 * float(vehicle.static_wheel_load())  # a wheel lifts
    grad = np.asarray(gradient(jnp.asarray(x0)))
    for i in range(3):
        errors = []
        for rel in (1e-4, 1e-5):
            fd = _central_difference(vehicle, x0, i, rel)
            errors.append(abs(grad[i] - fd) / abs(fd))
        print(f"param {i}: autodiff {grad[i]:.8e}, FD rel. errors at r = 1e-4, 1e-5: {errors}")
        assert errors[1] <= 1e-4
        assert errors[1] <= 1e-6 or errors[1] <= errors[0] / 30.0


def test_a_diffrax_solver_object_is_the_named_solver(vehicle, track):
    """`SimulationConfig(solver=diffrax.Tsit5())` (what `RunSpec.paper(solver=...)` passes)
    runs the same solver as `"tsit5"`: the same trajectory bit for bit."""
    import dataclasses

    import diffrax

    cfg = dataclasses.replace(CONFIG, solver=diffrax.Tsit5())
    a = cw.simulate(vehicle, track, SPEED, side_loads(2e4), config=CONFIG)
    b = cw.simulate(vehicle, track, SPEED, side_loads(2e4), config=cfg)
    np.testing.assert_array_equal(np.asarray(a.Q), np.asarray(b.Q))
    assert cw.RunSpec.paper("A", quick=True, solver=diffrax.Dopri5()).config.solver == (
        diffrax.Dopri5()
    )
    with pytest.raises(ValueError, match=r"solver = 'rk4'; allowed"):
        SimulationConfig(solver="rk4")


def test_bosh3_solves_the_same_equations(vehicle, track):
    """`solver="bosh3"` (Bogacki–Shampine 3(2), docs/performance.md §9) integrates the same
    right-hand side as Tsit5: at the shared fixed step (5e-4 s, inside its stability
    interval: h |λ| ≤ 0.62 against 2.5) the wheel loads differ by its truncation error only,
    measured 1.9e-8 Q0 (3.6e-7 Q0 at 1 ms: the difference falls faster than h³, as a 3rd-
    order method's must); bound 1e-6 Q0."""
    import dataclasses

    cfg = dataclasses.replace(CONFIG, solver="bosh3")
    a = cw.simulate(vehicle, track, SPEED, side_loads(2e4), config=CONFIG)
    b = cw.simulate(vehicle, track, SPEED, side_loads(2e4), config=cfg)
    err = float(np.max(np.abs(np.asarray(b.Q) - np.asarray(a.Q))))
    q0 = float(vehicle.static_wheel_load())
    print(f"bosh3 vs tsit5 at 0.5 ms: max |dQ| = {err / q0:.2e} Q0")
    assert err < 1e-6 * q0
