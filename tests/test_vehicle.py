"""Vehicle model: static equilibrium, quasi-static curving, symmetry, linear modes, bad input."""

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest
from reference.quasi_static import inner_wheel_unloading, params_from_vehicle, wheel_unloading

import cwjax as cw
from cwjax.vehicle import RunInputs, equilibrium, evaluate, vector_field
from cwjax.vehicle import state as st

V100 = 44.704  # 100 mph


@pytest.fixture(scope="module")
def vehicle():
    return cw.vehicle.manchester_vehicle1()


@pytest.fixture(scope="module")
def solve_eq():
    return jax.jit(lambda inp: equilibrium(inp))


def _steady(solve_eq, vehicle, radius, cant, speed, direction="left"):
    track = cw.track.curve(
        radius, cant, length=400.0, transition=50.0, lead_in=20.0, direction=direction
    )
    inp = RunInputs(vehicle=vehicle, track=track, loads=None, speed=speed, start=250.0)
    q, res = solve_eq(inp)
    ev = evaluate(inp, 0.0, q, jnp.zeros(st.N_DOF))
    phi = float(track.evaluate(250.0).cant_angle)
    return np.asarray(q), np.asarray(ev.wheel.Q), float(res), phi, ev.wheel


def test_static_equilibrium_loads(vehicle, solve_eq):
    inp = RunInputs(
        vehicle=vehicle, track=cw.track.straight(100.0), loads=None, speed=30.0, start=50.0
    )
    q, res = solve_eq(inp)
    Q = np.asarray(evaluate(inp, 0.0, q, jnp.zeros(st.N_DOF)).wheel.Q).reshape(8)
    weight = float(vehicle.total_mass * vehicle.gravity)
    assert res < 1e-8
    np.testing.assert_allclose(Q.sum(), weight, rtol=1e-10)
    np.testing.assert_allclose(Q, weight / 8.0, rtol=1e-10)  # equal per wheel: ΔQ/Q = 0
    # the rest state is also at rest for the ODE (no drift)
    f = jax.jit(vector_field)(0.0, jnp.concatenate([q, jnp.zeros(st.N_DOF)]), inp)
    assert float(jnp.max(jnp.abs(f))) < 1e-8


@pytest.fixture(scope="module")
def curving(vehicle, solve_eq):
    out = {}
    R = 1000.0
    cases = {
        "deficiency": (V100, cw.track.applied_cant(R, V100, deficiency=0.150)),
        "balance": (31.32, cw.track.applied_cant(R, 31.32, deficiency=0.0)),
        "excess": (17.88, cw.track.applied_cant(R, 17.88, excess=0.100)),
    }
    p = params_from_vehicle(vehicle)
    b0 = 0.5 * float(vehicle.wheel_rail.table.contact_distance)
    for name, (v, cant) in cases.items():
        q, Q, res, phi, wheel = _steady(solve_eq, vehicle, R, float(cant), v)
        model = float(
            np.mean(
                (float(vehicle.static_wheel_load()) - Q[:, 0]) / float(vehicle.static_wheel_load())
            )
        )
        # the model's wheelset kinematics: lateral positions and load-weighted contact points
        y_w = q[[st.index(f"wheelset{k}", "y") for k in range(1, 5)]]
        fv = np.asarray(wheel.normal) * np.cos(np.asarray(wheel.contact_angle))
        y_c = np.sum(fv * np.asarray(wheel.contact_y), -1) / np.sum(fv, -1) + y_w[:, None]
        out[name] = dict(
            model=model,
            analytic=inner_wheel_unloading(p, v, R, phi, b0),
            kinematic=wheel_unloading(
                p, v, R, phi, b0, wheelset_y=float(np.mean(y_w)), contact_y=tuple(y_c.mean(0))
            )[0],
            res=res,
            q=q,
            Q=Q,
            cant=float(cant),
            speed=v,
        )
    return out


def test_quasi_static_curving_deficiency(curving):
    """Steady inner-wheel ΔQ/Q in a 1000 m curve at 150 mm cant deficiency (100 mph) against
    the quasi-static statics of tests/reference/quasi_static.py (own code: car body and bogies
    on linear springs, bump stops, P-δ, moment balance at rail level), given the model's
    wheelset kinematics (wheelset lateral positions and load-weighted contact points: in the
    curve the wheelsets run 2.5–6 mm outwards, the outer contacts move to the flange root).

    With the wheelsets held on the centre line and contacts at ±b₀ (the textbook model) the
    reference gives less unloading (printed): the model sits ≈ +0.02 above it at every cant,
    the shifted contact points' lever arms (ΔQ/Q ≈ (b_out − b_in)/(b_out + b_in) ≈ 0.01–0.02
    even at balance). The transfer per unit cant deficiency (150 mm deficiency vs 100 mm
    excess) removes that offset and is checked against the textbook model as well."""
    d, e = curving["deficiency"], curving["excess"]
    assert d["res"] < 1e-8 and e["res"] < 1e-8
    model = (d["model"] - e["model"]) / 0.250
    analytic = (d["analytic"] - e["analytic"]) / 0.250
    print(
        f"D=150 mm: model {d['model']:.4f}, reference with the model's wheelset kinematics "
        f"{d['kinematic']:.4f}, textbook (wheelsets centred) {d['analytic']:.4f}; "
        f"transfer per cant deficiency: model {model:.3f}/m, textbook {analytic:.3f}/m"
    )
    assert d["model"] == pytest.approx(d["kinematic"], rel=0.10)
    assert model == pytest.approx(analytic, rel=0.10)
    assert 0.15 < d["model"] < 0.35


def test_quasi_static_curving_balance_and_excess(curving):
    b, e = curving["balance"], curving["excess"]
    print(
        f"D=0: model {b['model']:.4f}, kinematic reference {b['kinematic']:.4f}, textbook "
        f"{b['analytic']:.4f}; excess 100 mm: model {e['model']:.4f}, kinematic "
        f"{e['kinematic']:.4f}, textbook {e['analytic']:.4f}"
    )
    assert abs(b["model"]) < 0.03
    assert abs(b["analytic"]) < 0.03
    assert abs(b["model"] - b["kinematic"]) < 0.01  # at balance: only the kinematic offset
    # cant excess loads the inner wheel: opposite sign to the deficiency case
    assert e["model"] < -0.05
    assert e["analytic"] < -0.05
    assert e["model"] == pytest.approx(e["kinematic"], rel=0.10)


def test_quasi_static_wind_load_transfer(vehicle):
    """Steady side force + rolling moment on straight track vs the analytic balance."""
    force, h_p = 30e3, 2.0
    t = np.linspace(0.0, 2.0, 21)
    f = force * np.ones_like(t)
    z = np.zeros_like(t)
    loads = cw.aero.AeroLoads(t, f, z, -h_p * f, z)
    inp = RunInputs(
        vehicle=vehicle, track=cw.track.straight(100.0), loads=loads, speed=30.0, start=50.0
    )
    q, res = jax.jit(lambda i: equilibrium(i))(inp)
    Q = np.asarray(evaluate(inp, 0.0, q, jnp.zeros(st.N_DOF)).wheel.Q)
    q0 = float(vehicle.static_wheel_load())
    model_left, model_right = np.mean((q0 - Q) / q0, axis=0)
    b0 = 0.5 * float(vehicle.wheel_rail.table.contact_distance)
    left, right = wheel_unloading(
        params_from_vehicle(vehicle),
        30.0,
        np.inf,
        0.0,
        b0,
        side_force=force,
        roll_moment=-h_p * force,
    )
    print(f"wind: model right {model_right:.4f} analytic {right:.4f}")
    assert res < 1e-8
    assert model_right == pytest.approx(right, rel=0.05)
    assert model_left == pytest.approx(left, rel=0.05)
    assert right > force * h_p / (8 * b0 * q0)  # the leeward body shift adds to the transfer


def test_left_curve_mirrors_right_curve(vehicle, solve_eq, curving):
    c = curving["deficiency"]
    q_r, Q_r, res, _, _ = _steady(solve_eq, vehicle, 1000.0, c["cant"], c["speed"], "right")
    assert res < 1e-8
    np.testing.assert_allclose(Q_r[:, ::-1], c["Q"], rtol=1e-7)
    mirror = np.ones(st.N_DOF)
    for k, name in enumerate(st.DOF_NAMES):  # y, roll, yaw change sign; z, pitch do not
        if name.split(".")[1] in ("y", "roll", "yaw"):
            mirror[k] = -1.0
    np.testing.assert_allclose(q_r * mirror, c["q"], atol=1e-9)


@pytest.fixture(scope="module")
def modes(vehicle, solve_eq):
    track = cw.track.straight(200.0)

    @jax.jit
    def jac_at(speed):
        inp = RunInputs(vehicle=vehicle, track=track, loads=None, speed=speed, start=100.0)
        q, _ = equilibrium(inp)
        y0 = jnp.concatenate([q, jnp.zeros(st.N_DOF)])
        return jax.jacfwd(lambda y: vector_field(0.0, y, inp))(y0)

    return lambda v: np.asarray(jac_at(jnp.asarray(v, dtype=float)))


def _mode_frequency(jac, dof):
    """Damped natural frequency [Hz] of the mode with the largest share of `dof`."""
    lam, vec = np.linalg.eig(jac)
    n = st.N_DOF
    share = np.abs(vec[:n, :]) ** 2
    share = share / share.sum(axis=0, keepdims=True)
    osc = (np.abs(lam.imag) > 1e-3) & (np.abs(lam) < 2 * np.pi * 20)
    k = np.argmax(np.where(osc, share[dof], -1.0))
    return abs(lam[k].imag) / (2 * np.pi), -lam[k].real / abs(lam[k])


def test_linear_car_body_modes(modes):
    jac = modes(30.0)
    bounce, _ = _mode_frequency(jac, st.index("car", "z"))
    pitch, _ = _mode_frequency(jac, st.index("car", "pitch"))
    sway, _ = _mode_frequency(jac, st.index("car", "y"))
    roll, _ = _mode_frequency(jac, st.index("car", "roll"))
    print(f"bounce {bounce:.3f} Hz pitch {pitch:.3f} Hz sway {sway:.3f} Hz roll {roll:.3f} Hz")
    # usual passenger-coach ranges (Iwnicki 2006, ch. 9): bounce/pitch 0.8-1.5 Hz, sway
    # (lower/upper) 0.4-1.5 Hz
    assert 0.7 < bounce < 1.6
    assert 0.7 < pitch < 1.8
    assert 0.3 < sway < 1.6
    assert 0.3 < roll < 2.5
    # analytic undamped bounce on the series secondary + primary springs
    veh = cw.vehicle.manchester_vehicle1()
    ks = 4 * float(veh.secondary.stiffness[2])
    kp = 8 * float(veh.primary.stiffness[2])
    k = ks * kp / (ks + kp)
    f_analytic = np.sqrt(k / float(veh.car_mass)) / (2 * np.pi)
    assert bounce == pytest.approx(f_analytic, rel=0.08)


def test_linear_critical_speed(modes):
    """The least-damped lateral mode changes sign between 20 and 120 m/s (hunting)."""

    def max_real(v):
        lam = np.linalg.eigvals(modes(v))
        return float(np.max(lam.real[np.abs(lam.imag) > 1.0]))

    lo, hi = 20.0, 120.0
    assert max_real(lo) < 0.0
    if max_real(hi) < 0.0:
        pytest.skip("no linear instability below 120 m/s")
    for _ in range(8):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if max_real(mid) < 0.0 else (lo, mid)
    print(f"linear critical speed ≈ {0.5 * (lo + hi):.1f} m/s")
    assert 25.0 < 0.5 * (lo + hi) < 120.0


@pytest.mark.parametrize(
    "path, value, match",
    [
        (lambda v: v.car_mass, -1.0, "car_mass"),
        (lambda v: v.primary.stiffness, jnp.array([-1.0, 1.0, 1.0]), "primary.stiffness"),
        (lambda v: v.secondary.anti_roll_stiffness, -5.0, "anti_roll_stiffness"),
    ],
)
def test_bad_vehicle_raises(vehicle, path, value, match):
    bad = eqx.tree_at(path, vehicle, value)
    with pytest.raises(ValueError, match=match):
        cw.simulate(bad, cw.track.straight(100.0), 30.0)


def test_bad_track_stiffness_raises(vehicle):
    with pytest.raises(
        ValueError, match=r"wheel_rail.track_stiffness = -1.0 N/m is outside .*\[1e\+06"
    ):
        cw.vehicle.with_track_stiffness(vehicle, -1.0)


def test_bump_stop_force_matches_table(vehicle):
    bs = vehicle.secondary.bump_stop
    # midway between knots (≥ 2.5 smoothing widths from every kink) and beyond the table
    x = np.array([0.0, 0.02, 0.0325, 0.0425, 0.0525, 0.07])
    table = np.interp(x, np.asarray(bs.deflection), np.asarray(bs.force))
    slope = (230000.0 - 29200.0) / 0.005
    table[-1] = 230000.0 + slope * 0.005
    f = np.asarray(cw.vehicle.bump_stop_force(jnp.asarray(x), bs))
    np.testing.assert_allclose(f, table, rtol=0.01, atol=100.0)
    np.testing.assert_allclose(np.asarray(cw.vehicle.bump_stop_force(-jnp.asarray(x), bs)), -f)


@pytest.fixture(scope="module")
def flange_root_state():
    """Paper case B (R 500 m, 70 mph, cant excess) at 300 m: the leading wheelset runs
    against its outer flange root (≈ 6.1 mm, contact angle ≈ 30°)."""
    from cwjax.studies import PaperLayout, paper_scenarios, scenario_track
    from cwjax.vehicle._dynamics import expand, station_offsets, track_geometry

    veh = cw.vehicle.class365_like()
    (s,) = paper_scenarios(cases=("B",), winds=(0.0,), twists=(126.0,), sudden_winds=())
    track = scenario_track(s, PaperLayout())
    inp = RunInputs(vehicle=veh, track=track, loads=None, speed=s.speed, start=300.0)
    q, res = jax.jit(lambda i: equilibrium(i, iterations=40))(inp)
    geo, dgeo, _ = track_geometry(track, inp.start + station_offsets(veh))
    return veh, inp, q, float(res), expand(q), geo, dgeo


def test_flange_root_contact_stiffness_is_nearly_symmetric(flange_root_state):
    """Without friction the normal contact is the gradient of a potential (K held fixed),
    so the wheelset's (y, z, φ) contact stiffness is symmetric up to the variation of the
    Hertz factor K = C_h cos^{5/2}γ across the profile, a relative term ≈ (2/3) δ ∂lnK/∂y
    ≈ (2/3) · 1e-4 m · 700 /m ≈ 0.05 at the flange root. (The earlier single-point
    formulation, without the contact-point sway, had K_yz / K_zy ≈ 0.001.)"""
    from cwjax.vehicle._wheelrail import wheel_rail_forces

    veh, inp, q, res, q7, geo, dgeo = flange_root_state
    assert res < 1e-8
    assert 5.5e-3 < float(q7[3, 0]) < 6.5e-3  # the leading wheelset is at its flange root
    frictionless = eqx.tree_at(lambda v: v.wheel_rail.friction, veh, 1e-9)
    idx = jnp.array([0, 1, 2])

    def wrench(x):
        ws = q7[3:].at[0, idx].set(x)
        f = wheel_rail_forces(frictionless, inp.speed, ws, jnp.zeros((4, 5)), geo[3:], dgeo[3:])
        return f.wrench[0, :3]

    k = -np.asarray(jax.jacfwd(wrench)(q7[3, idx]))
    asym = np.abs(k - k.T).max() / np.abs(k).max()
    print(f"contact stiffness asymmetry {asym:.3f}; K_zy {k[1, 0]:.3e}, K_yz {k[0, 1]:.3e}")
    assert asym < 0.06
    assert k[0, 1] / k[1, 0] > 0.8


def test_flange_root_running_is_linearly_stable(flange_root_state):
    """The steady curving state of case B is stable: no eigenvalue of the linearised model
    (all 62 states) has a positive real part. The single-point contact had two unstable
    ≈ 165 Hz wheelset bounce/roll modes here (+46 /s, +29 /s; docs/notes/vehicle_flutter.md)."""
    _, inp, q, _, _, _, _ = flange_root_state
    y0 = jnp.concatenate([q, jnp.zeros(st.N_DOF)])
    jac = np.asarray(jax.jit(jax.jacfwd(lambda y: vector_field(0.0, y, inp)))(y0))
    lam = np.linalg.eigvals(jac)
    worst = lam[np.argmax(lam.real)]
    print(f"least stable eigenvalue {worst.real:.3f} /s at {abs(worst.imag) / 2 / np.pi:.2f} Hz")
    assert np.max(lam.real) < 0.0


def test_rail_deflection_solves_the_series_balance():
    """Compliant track: the rail deflection `w` under a wheel balances the track spring
    against the Hertz forces of both zones, `k_t w = Σ k_v p^{3/2}` (p the softplus-rounded
    penetration after the rail moved): checked against SciPy's brentq, and its derivative
    against central differences."""
    from scipy.optimize import brentq

    from cwjax.vehicle._wheelrail import _PENETRATION_WIDTH as W
    from cwjax.vehicle._wheelrail import rail_deflection

    kt = 62e6
    rng = np.random.default_rng(0)
    delta = np.stack([rng.uniform(-1e-4, 3e-3, 40), rng.uniform(-2e-3, 2e-3, 40)], -1)
    kv = np.stack([rng.uniform(5e10, 2e11, 40), rng.uniform(1e9, 1e11, 40)], -1)
    # two-point contact with equal shares (the slowest case for the Newton iteration)
    share = rng.uniform(1e-5, 3e-3, 10)
    delta = np.concatenate([delta, np.stack([share, share], -1)])
    kv = np.concatenate([kv, np.full((10, 2), 1.2e11)])
    n = delta.shape[0]
    w = np.asarray(rail_deflection(jnp.asarray(delta), jnp.asarray(kv), kt))

    def balance(x, d, k):
        p = W * np.logaddexp(0.0, (d - x) / W)
        return kt * x - np.sum(k * p**1.5)

    ref = [brentq(balance, -1e-3, 1e-2, args=(delta[i], kv[i]), xtol=1e-18) for i in range(n)]
    np.testing.assert_allclose(w, ref, rtol=1e-9, atol=1e-14)
    g_d, g_k = jax.vmap(jax.grad(lambda d, k: rail_deflection(d, k, kt), argnums=(0, 1)))(
        jnp.asarray(delta), jnp.asarray(kv)
    )

    def central(index, step, of_k):
        e = np.zeros(2)
        e[index] = step
        dd, kk = (delta, kv + e) if of_k else (delta + e, kv)
        dm, km = (delta, kv - e) if of_k else (delta - e, kv)
        up = np.asarray(rail_deflection(jnp.asarray(dd), jnp.asarray(kk), kt))
        down = np.asarray(rail_deflection(jnp.asarray(dm), jnp.asarray(km), kt))
        return (up - down) / (2 * step)

    for z in (0, 1):
        np.testing.assert_allclose(np.asarray(g_d)[:, z], central(z, 1e-9, False), atol=1e-6)
        scale = np.max(np.abs(np.asarray(g_k)[:, z])) + 1e-30
        np.testing.assert_allclose(
            np.asarray(g_k)[:, z], central(z, 1e6, True), rtol=1e-4, atol=1e-5 * scale
        )


def test_compliant_track_keeps_the_statics_and_softens_the_wheelset_modes(vehicle, solve_eq):
    """With the P2-formula track stiffness under each wheel the static loads are unchanged
    (M g / 8 per wheel), the wheelsets sit lower by the rail deflection Q0/k_t, and the
    wheelset bounce/roll modes on the contact (|λ| ≈ 1.26e3 s⁻¹ on rigid track, the
    explicit step limit; docs/performance.md) drop to the level of the rest of the
    spectrum: here (30 m/s, straight) the creep modes, ≈ 470 s⁻¹ (≈ 290 s⁻¹ for case A at
    100 mph). Only the compliant Jacobian is compiled here (suite time)."""
    stiff = cw.vehicle.with_track_stiffness(vehicle)
    assert float(stiff.wheel_rail.track_stiffness) == cw.vehicle.TRACK_STIFFNESS
    back = cw.vehicle.with_track_stiffness(stiff, None)  # the rigid reference again
    assert back.wheel_rail.track_stiffness is None
    assert jax.tree_util.tree_structure(back) == jax.tree_util.tree_structure(vehicle)
    track = cw.track.straight(100.0)
    out = {}
    for name, veh in (("rigid", vehicle), ("compliant", stiff)):
        inp = RunInputs(vehicle=veh, track=track, loads=None, speed=30.0, start=50.0)
        q, res = solve_eq(inp)
        assert res < 1e-8
        Q = np.asarray(evaluate(inp, 0.0, q, jnp.zeros(st.N_DOF)).wheel.Q).reshape(8)
        np.testing.assert_allclose(Q, float(veh.total_mass * veh.gravity) / 8.0, rtol=1e-10)
        out[name] = (np.asarray(q), inp)
    z = st.index("wheelset1", "z")
    sink = out["rigid"][0][z] - out["compliant"][0][z]
    q0 = float(vehicle.static_wheel_load())
    assert sink == pytest.approx(q0 / cw.vehicle.TRACK_STIFFNESS, rel=1e-3)
    q, inp = out["compliant"]
    y = jnp.concatenate([jnp.asarray(q), jnp.zeros(st.N_DOF)])
    # jitted: the eager jacfwd dispatched op by op for ≈ 20 s, the compile takes ≈ 5 s
    jac = np.asarray(jax.jit(jax.jacfwd(lambda x: vector_field(0.0, x, inp)))(y))
    radius = np.max(np.abs(np.linalg.eigvals(jac)))
    print(f"spectral radius on the compliant track: {radius:.0f} s⁻¹ (rigid: ≈ 1.26e3)")
    assert radius < 600.0


def test_suspension_matches_the_jvp_implementation(vehicle):
    """The suspension forces with the deflection rates written out by the product rule
    equal the original jvp form (tests/reference/suspension_jvp.py) on random states in
    curves, transitions and twists: same wrenches and deflections to round-off."""
    from reference.suspension_jvp import suspension_wrench_jvp

    from cwjax.vehicle._kinematics import station_offsets, track_geometry
    from cwjax.vehicle._suspension import suspension_wrench

    track = cw.track.paper_track("A", twist_ratio=126)
    rng = np.random.default_rng(3)
    fast = jax.jit(lambda q, v, g, gr: suspension_wrench(vehicle, q, v, g, gr))
    slow = jax.jit(lambda q, v, g, gr: suspension_wrench_jvp(vehicle, q, v, g, gr))
    for s in (120.0, 250.0, 601.5, 1001.0):
        geo, dgeo, _ = track_geometry(track, s + station_offsets(vehicle))
        q7 = jnp.asarray(rng.normal(scale=5e-3, size=(7, 5)))
        v7 = jnp.asarray(rng.normal(scale=5e-2, size=(7, 5)))
        w1, d1 = fast(q7, v7, geo, V100 * dgeo)
        w2, d2 = slow(q7, v7, geo, V100 * dgeo)
        np.testing.assert_allclose(np.asarray(d1), np.asarray(d2), rtol=0, atol=1e-15)
        scale = float(jnp.max(jnp.abs(w2)))
        np.testing.assert_allclose(np.asarray(w1), np.asarray(w2), rtol=0, atol=1e-12 * scale)
