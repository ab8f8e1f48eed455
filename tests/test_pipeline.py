"""The run pipeline `cw.run(spec, params)`: input checks, agreement with the studies' path,
vmap against single runs, and autodiff gradients against central finite differences.

The single, eager and batched runs are on the quick paper spec (`RunSpec.paper("A",
quick=True)`, 320 m): the spec and leaf shapes of tests/test_deck.py's and
tests/test_paper.py's runs, so `cw.run`'s program is compiled once for the three files (the
session's persistent cache). The gradient check runs on a shorter layout (200 m, the
paper's events scaled down) with a constant step, its own programs.
"""

from __future__ import annotations

import equinox as eqx
import jax
import jax.numpy as jnp
import numpy as np
import pytest

import cwjax as cw
from cwjax.pipeline import (
    PaperLayout,
    aero_loads,
    run_on_loads,
    run_track,
    wind_field,
)
from cwjax.studies import paper_scenarios, run_timing, scenario_loads, scenario_track, study_field

LAYOUT = PaperLayout(
    length=200.0,
    lead_in=20.0,
    transition=40.0,
    onset=30.0,
    onset_length=20.0,
    twist_positive_at=110.0,
    twist_negative_at=150.0,
    twist_recovery=20.0,
    sudden_twist_at=110.0,
    loads_dt=0.025,
    sudden_stations=11,
)
MIN_SPEED = 30.0


@pytest.fixture(scope="module")
def spec():
    return cw.RunSpec.paper("A", quick=True)


@pytest.fixture(scope="module")
def params():
    return cw.RunParams.paper("A", mean_wind=12.0, seed=3)


@pytest.fixture(scope="module")
def single(spec, params):
    return jax.block_until_ready(cw.run(spec, params))


def test_bad_input_is_refused_before_compiling(params):
    spec = cw.RunSpec.paper("A", layout=LAYOUT, min_speed=MIN_SPEED)
    with pytest.raises(ValueError, match=r"mean_wind = -1.0 m/s is outside the allowed range"):
        cw.RunParams.paper("A", mean_wind=-1.0)
    with pytest.raises(ValueError, match=r"speed = 200.0 m/s is outside"):
        params.replace(speed=200.0)
    with pytest.raises(ValueError, match=r"twist_ratio = 5.0 is outside"):
        cw.RunParams.paper("A", twist_ratio=5.0)
    with pytest.raises(ValueError, match=r"case = 'D'; allowed: A, B, C"):
        cw.RunSpec.paper("D")
    with pytest.raises(ValueError, match=r"max_steps is set by the spec"):
        cw.RunSpec.paper("A", max_steps=10)
    with pytest.raises(ValueError, match=r"unknown field\(s\) \['wind'\]"):
        params.replace(wind=3.0)
    with pytest.raises(ValueError, match=r"RunParams.stack: params is empty"):
        cw.RunParams.stack([])
    # a speed the spec's grids do not cover, a spec that is not one: before any tracing
    with pytest.raises(
        ValueError, match=r"speed = 20 m/s is outside the allowed range \[30, 150\]"
    ):
        cw.run(spec, params.replace(speed=20.0))
    # case A's 150 mm deficiency at 30 m/s: balance cant 1.5·30²/(g·1000) = 137.7 mm, so
    # the applied cant would be −12.3 mm (the curve canted outwards)
    with pytest.raises(ValueError, match=r"applied cant = -12\.3 mm .* is negative"):
        cw.run(spec, params.replace(speed=30.0))
    with pytest.raises(TypeError, match=r"spec is a NoneType; allowed: cwjax.RunSpec"):
        cw.run(None, params)
    # a turbulent run needs its field unless it is calm
    with pytest.raises(ValueError, match=r"field = None for a turbulent wind"):
        aero_loads(spec, params, None)


def test_study_steps_are_the_pipeline_steps():
    """The paper study's tracks, fields and loads are the pipeline's steps, bit for bit."""
    layout = PaperLayout.quick()
    vehicle, coeff = cw.vehicle.class365_like(), cw.aero.class365_leading_car()
    scen = paper_scenarios(cases=("A", "C"), winds=(15.0,), twists=(91.0,), sudden_winds=(15.0,))
    timing = run_timing(layout, vehicle, coeff, scen)
    spec_c = cw.RunSpec.paper("A", quick=True)  # sized for case C, as the study is
    field = study_field(layout, timing, 0, 15.0)
    for s in scen:
        spec = cw.RunSpec.paper(s.case, quick=True, scenario=s.scenario)
        assert spec.config == spec_c.config and spec.n_load_times == timing.load_times.size
        p = cw.RunParams.paper(
            s.case, mean_wind=15.0, twist_ratio=s.twist_ratio, twist_sign=s.twist_sign or 1
        )
        tracks = (scenario_track(s, layout), run_track(spec, p))
        for a, b in zip(*map(jax.tree.leaves, tracks), strict=True):
            np.testing.assert_array_equal(np.asarray(a), np.asarray(b))
        f = wind_field(spec, p)
        np.testing.assert_array_equal(np.asarray(f.u), np.asarray(field.u))
        lo_s = scenario_loads(s, layout, timing, field, coeff)
        lo_p = aero_loads(spec, p, f)
        np.testing.assert_array_equal(np.asarray(lo_s.side_force), np.asarray(lo_p.side_force))
        np.testing.assert_array_equal(np.asarray(lo_s.roll_moment), np.asarray(lo_p.roll_moment))


def test_calm_field_is_zero(spec, params):
    f = wind_field(spec, params.replace(mean_wind=0.0))
    assert np.all(np.asarray(f.u) == 0.0)


def test_run_equals_the_study_path(spec, params, single):
    """`cw.run` (everything in one jit) against the studies' path (track, field and loads
    evaluated eagerly, the solve jitted on its own). The field differs by ≈ 4e-15 m/s and
    the loads by ≈ 3e-16 relative between the two compilations (XLA fuses differently);
    the adaptive step control amplifies that to ≈ 1e-5 in the peaks (measured 8.5e-6 on
    the quick paper matrix), far below any physical resolution."""
    loads = aero_loads(spec, params, wind_field(spec, params))
    eager = run_on_loads(spec, params, loads)
    assert bool(single.ok) and bool(eager.ok)
    for name in ("peak_unloading_ratio", "peak_flange_climb_ratio"):
        assert abs(float(getattr(single, name)) - float(getattr(eager, name))) < 1e-4, name
    np.testing.assert_allclose(
        np.asarray(single.unloading), np.asarray(eager.unloading), atol=1e-3, rtol=0
    )
    # the peaks are the maxima of the histories they come with
    dq = np.asarray(single.unloading)
    assert float(single.peak_unloading_ratio) == pytest.approx(np.nanmax(dq), rel=1e-14)
    n = dq.size
    t = spec.temperature
    sp = float(single.smooth_peak_unloading_ratio)
    assert np.nanmax(dq) <= sp <= np.nanmax(dq) + t * np.log(n) + 1e-12


def test_vmap_equals_single_runs(spec, params, single):
    other = params.replace(mean_wind=16.0)
    batch = cw.RunParams.stack([params, other])
    ms = jax.vmap(cw.run, in_axes=(None, 0))(spec, batch)
    m2 = cw.run(spec, other)
    assert ms.peak_unloading_ratio.shape == (2,)
    for i, m in enumerate((single, m2)):
        assert bool(ms.ok[i]) and bool(m.ok)
        for name in ("peak_unloading_ratio", "peak_flange_climb_ratio"):
            # batched and single programs are compiled separately: rounding, amplified by
            # the adaptive step control (as in test_run_equals_the_study_path)
            assert abs(float(getattr(ms, name)[i]) - float(getattr(m, name))) < 1e-4, name
    # the two winds do give different runs
    assert abs(float(ms.peak_unloading_ratio[1]) - float(ms.peak_unloading_ratio[0])) > 1e-3


NAMES = ("mean_wind", "twist_slope", "speed", "cant_deficiency", "wind_angle")
#: relative central-difference step. The smooth peak is strongly curved where a wheel runs
#: on its flange; the step ladder at this point (2026-12-18, r = 1e-4, 1e-5, 1e-6, 1e-7):
#: twist slope FD 81.2, −2.85, −2.077, −2.0695 (AD −2.06945); speed 0.0354, 0.00099,
#: 0.00529, 0.0053966 (AD 0.0053976); mean wind and cant deficiency within 2e-4 from
#: r = 1e-5. So r = 1e-6 is still on the curvature for twist and speed, and r = 1e-7 is
#: the derivative (round-off of the fixed-step solve ≈ 1e-15 stays far below).
RELATIVE_STEP = 1e-7


def test_gradients_match_central_differences():
    """`jax.grad` of the smooth peak ΔQ/Q through wind field, loads, track and solve
    against central differences of the same compiled function (a constant solver step, so
    that the discrete solution is a smooth function of the parameters)."""
    spec = cw.RunSpec.paper("A", layout=LAYOUT, min_speed=MIN_SPEED, constant_step=5e-4)
    p = cw.RunParams.paper("A", mean_wind=12.0, seed=0)

    def response(x):
        q = p.replace(**dict(zip(NAMES, x, strict=True)))
        return cw.run(spec, q).smooth_peak_unloading_ratio

    x0 = jnp.stack([getattr(p, n) for n in NAMES])
    value = eqx.filter_jit(response)
    grad = jax.jit(jax.grad(response))(x0)
    # not at lift-off (the smooth peak bounds the peak from above; `value` is compiled for
    # the differences anyway, a separate `cw.run(spec, p)` would be a third program)
    assert float(value(x0)) < 0.95
    for i, name in enumerate(NAMES):
        h = RELATIVE_STEP * abs(float(x0[i]))
        e = jnp.zeros(len(NAMES)).at[i].set(h)
        fd = (float(value(x0 + e)) - float(value(x0 - e))) / (2 * h)
        g = float(grad[i])
        print(f"{name}: AD {g:.8e} FD {fd:.8e} rel {abs(g - fd) / abs(fd):.1e}")
        assert np.isfinite(g) and g != 0.0
        assert abs(g - fd) <= 1e-3 * abs(fd), (name, g, fd)
