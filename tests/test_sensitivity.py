"""Sensitivities by autodiff (issue 7 §2): gradients vs central differences, the CSV schema,
the ranking, the smoothed Monte Carlo exceedance gradient, bad input.

Cost: every test shares ONE compiled kernel, the forward-mode `jax.jvp` of the response
(`_sensitivity._jvp`; values come from the same kernel with a zero tangent), on a 62 m run
(45 m at 100 mph before the trailing wheelset has crossed the twist). Forward mode is used
because it compiles several times faster than reverse mode on CPU; the reverse-mode path
(`cwjax sensitivity`, default) writes its own FD check into every `sensitivity.csv`.
"""

import csv
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

import cwjax.studies._exceedance as exc
import cwjax.studies._fd_ladder as ladder
import cwjax.studies._sensitivity as sens
from cwjax.studies._sensitivity import OUTPUTS, sensitivity_problem, sensitivity_study
from cwjax.studies._sensitivity_outputs import SENSITIVITY_COLUMNS, sensitivity_rows
from cwjax.studies._sensitivity_point import SensitivityPoint

# Case A geometry and speed (R 1000 m, 100 mph), a milder cant deficiency, wind and twist
# than the paper's so that no wheel reaches flange-contact flutter (docs/notes/
# vehicle_flutter.md) on this short run; the derivative check is about the chain, not the
# severity. The cant deficiency is 120 mm so that the applied cant stays below 0.2 m.
POINT = SensitivityPoint(
    case="A",
    cant_deficiency=0.12,
    mean_wind=15.0,
    twist_ratio=200.0,
    twist_recovery=10.0,
    before=15.0,
    after=15.0,
)
NAMES = (
    "mean_wind",
    "twist_slope",
    "speed",
    "cant_deficiency",
    "car_cg_height",
    "anti_roll_stiffness",
)

# Error budget of a central difference with relative step r (x the parameter, f the
# response, e = x f'/f the elasticity):
#   truncation  (r²/6)·|x³ f'''/(x f')| ≤ (r²/6)·K,  K = 1e4: a response whose slope changes
#               by O(1) over a 1 % change of the parameter (a wheel near lift-off)
#   round-off   ε_f / (r·|e|),  ε_f = 1e-12: relative noise of a fixed-step solve of a few
#               thousand steps in float64 (bitwise reproducible, so no solver noise)
# and a factor 5 margin. Speed (r = 1e-6, see `RELATIVE_STEPS`) is only piecewise smooth
# (the output times cross solver steps, the wind samples cross the 20 m field cells), so
# its central difference has an O(r) error from stencils straddling kinks: budget
# `KINKS · r` with KINKS = 100 (kinks of relative slope jump ~1 at a density of ~100 per
# unit relative speed change; 40·r was seen at r = 1e-4 on this run) plus round-off.
K_TRUNCATION = 1e4
EPS_F = 1e-12
KINKS = 100.0


def tolerance(r, elasticity, kinks=0.0):
    return 5.0 * (r * r * K_TRUNCATION / 6.0 + EPS_F / (r * abs(elasticity))) + kinks * r


@pytest.fixture(scope="module")
def problem():
    return sensitivity_problem(POINT, NAMES)


@pytest.fixture(scope="module")
def result(problem):
    return sensitivity_study(problem, mode="forward")


def test_gradients_match_central_differences(result):
    steps = sens.default_relative_steps(NAMES)
    assert result.response[OUTPUTS.index("ok")] == 1.0
    for j, output in enumerate(("unloading", "flange_climb")):
        for i, name in enumerate(NAMES):
            g, fd = result.gradient[j, i], result.finite_difference[j, i]
            e = result.elasticity[j, i]
            tol = tolerance(steps[name], e, KINKS if name == "speed" else 0.0)
            print(f"{output:12s} {name:20s} AD {g:.8e} FD {fd:.8e} rel {abs(g - fd) / abs(fd):.1e}")
            assert np.isfinite(g) and g != 0.0
            assert result.relative_error[j, i] <= tol, (output, name, g, fd, tol)


def test_smooth_peak_brackets_hard_peak(result, problem):
    """`peak ≤ smooth_peak ≤ peak + T log n` for both ratios (n samples × 8 wheels)."""
    n = 8 * (round((problem.end - problem.start) / POINT.output_spacing) + 1)
    r = dict(zip(OUTPUTS, result.response, strict=True))
    for smooth, hard in (
        ("smooth_unloading", "peak_unloading"),
        ("smooth_flange_climb", "peak_flange_climb"),
    ):
        assert r[hard] <= r[smooth] <= r[hard] + POINT.temperature * math.log(n)


def test_csv_schema_ranking_and_elasticity(result, tmp_path):
    from cwjax.io import write_csv

    for output, j in (("unloading", 0), ("flange_climb", 1)):
        path = write_csv(
            tmp_path / f"{output}.csv", sensitivity_rows(result, output), SENSITIVITY_COLUMNS
        )
        with open(path) as fh:
            reader = csv.DictReader(fh)
            assert tuple(reader.fieldnames) == SENSITIVITY_COLUMNS
            rows = list(reader)
        assert sorted(r["parameter"] for r in rows) == sorted(NAMES)
        e = np.array([float(r["elasticity"]) for r in rows])
        assert np.all(np.diff(np.abs(e)) <= 0.0)  # ranked by |elasticity|
        for r in rows:
            i = NAMES.index(r["parameter"])
            assert r["unit"] == sens.PARAMETERS[r["parameter"]][0]
            value, grad, fd = float(r["value"]), float(r["gradient"]), float(r["finite_difference"])
            assert value == result.values[i]
            # elasticity = gradient · value / output, recomputed from the table itself
            assert float(r["elasticity"]) == pytest.approx(
                grad * value / float(result.response[j]), rel=1e-12
            )
            assert float(r["relative_error"]) == pytest.approx(
                abs(grad - fd) / max(abs(grad), abs(fd)), rel=1e-12
            )


def test_tornado_plot_order(result):
    from cwjax.plot._sensitivity import plot_tornado

    fig = plot_tornado(result)
    for ax, j in zip(fig.axes, (0, 1), strict=True):
        labels = [t.get_text() for t in ax.get_yticklabels()]
        # the order recomputed here (not the ranking() the plot uses): decreasing |e|
        e = np.abs(np.asarray(result.elasticity[j], float))
        expected = [NAMES[i] for i in sorted(range(len(NAMES)), key=lambda i: -e[i])]
        assert labels[::-1] == expected  # largest |elasticity| on top


def test_cli_writes_outputs(result, problem, tmp_path, monkeypatch, capsys):
    from cwjax.cli import _sensitivity as cli

    # the study itself is covered above; here the command's wiring and files
    monkeypatch.setattr(sens, "sensitivity_problem", lambda point, names: problem)
    monkeypatch.setattr(sens, "sensitivity_study", lambda *a, **k: result)
    real_ladder = ladder.fd_ladder  # the wiring only: one parameter (the ladder is tested below)
    monkeypatch.setattr(
        ladder, "fd_ladder", lambda *a, **k: real_ladder(*a, **{**k, "names": NAMES[:1]})
    )
    args = SimpleNamespace(
        out=str(tmp_path),
        parameters=",".join(NAMES),
        mode="forward",
        fd_step=None,
        fd_ladder="1e-4",
        mc_seeds=0,
        mc_threshold=0.6,
        mc_tau=0.02,
        no_figures=False,
        workers=1,
    )
    assert cli.run(args, point=POINT) == 0
    for name in (
        "sensitivity.csv",
        "sensitivity_flange_climb.csv",
        "sensitivity.json",
        "tornado.png",
        "fd_ladder.csv",
    ):
        assert (tmp_path / name).stat().st_size > 0
    with open(tmp_path / "fd_ladder.csv") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames) == ladder.LADDER_COLUMNS
        assert [r["parameter"] for r in reader] == [NAMES[0]]  # one step, one parameter
    summary = json.loads((tmp_path / "sensitivity.json").read_text())
    assert summary["ranking_unloading"] == [NAMES[i] for i in sens.ranking(result.elasticity[0])]
    assert summary["response"]["smooth_unloading"] == float(result.response[0])
    assert summary["temperature"] == POINT.temperature
    assert "speed" in capsys.readouterr().out


def test_fd_ladder_converges_to_autodiff(problem, result):
    """The step ladder reproduces the study's own central difference at the default step
    bit for bit, and at r = 1e-4 (100× larger) still meets that step's error budget
    (truncation (r²/6)·K + round-off) at this mild point."""
    names = ("mean_wind", "car_cg_height")
    rows = ladder.fd_ladder(problem, result, (1e-4, 1e-6), names=names)
    assert [(r["parameter"], r["relative_step"]) for r in rows] == [
        (n, s) for n in names for s in (1e-4, 1e-6)
    ]
    for row in rows:
        i = NAMES.index(row["parameter"])
        assert row["step"] == row["relative_step"] * abs(problem.x0[i])
        for j, out in enumerate(("unloading", "flange_climb")):
            g, fd = row[f"gradient_{out}"], row[f"fd_{out}"]
            assert g == result.gradient[j, i]
            if row["relative_step"] == sens.RELATIVE_STEPS[row["parameter"]]:
                assert fd == result.finite_difference[j, i]
            tol = tolerance(row["relative_step"], result.elasticity[j, i])
            assert row[f"relative_error_{out}"] <= tol, (row, tol)


def test_monte_carlo_exceedance_gradient_matches_fd(problem, result):
    """Smoothed estimator P = mean σ((p̃ᵢ − c)/τ) over 2 realisations: its autodiff gradient
    (chain rule through the per-member jvp) equals the central difference of the same
    estimator. c is put at the seed-0 smooth peak so the sigmoid weights are not negligible."""
    reals = [problem.realisation, sens.realisation(problem, POINT.seed + 1)]
    i = NAMES.index("mean_wind")
    c, tau = float(result.response[0]), 0.05
    mc = exc.exceedance_probability(problem, reals, c, tau, mode="forward", which=[i])
    assert 0.0 < mc["probability"] < 1.0
    np.testing.assert_allclose(mc["member_gradients"][0, i], result.gradient[0, i], rtol=1e-12)
    x0 = problem.x0
    r = sens.RELATIVE_STEPS["mean_wind"]
    h = r * x0[i]
    up, down = x0.copy(), x0.copy()
    up[i] += h
    down[i] -= h
    fd = (
        exc.exceedance_probability_value(problem, reals, c, tau, up, mode="forward")
        - exc.exceedance_probability_value(problem, reals, c, tau, down, mode="forward")
    ) / (2 * h)
    e = mc["gradient"][i] * x0[i] / mc["probability"]
    print(f"dP/dU autodiff {mc['gradient'][i]:.8e} FD {fd:.8e}")
    assert mc["gradient"][i] == pytest.approx(fd, rel=tolerance(r, e), abs=0.0)


def test_bad_input_raises_before_compiling(problem, result, monkeypatch):
    def no_compile(*args, **kwargs):
        raise AssertionError("compiled despite bad input")

    for kernel in ("_jvp", "_vjp", "_response"):
        monkeypatch.setattr(sens, kernel, no_compile)
    with pytest.raises(ValueError, match="case"):
        SensitivityPoint(case="D")
    with pytest.raises(ValueError, match="speed"):
        SensitivityPoint(speed=-3.0)
    with pytest.raises(ValueError, match="mean_wind"):
        SensitivityPoint(mean_wind=0.0)
    with pytest.raises(ValueError, match="temperature"):
        SensitivityPoint(temperature=0.0)
    with pytest.raises(ValueError, match="applied cant"):
        sensitivity_problem(SensitivityPoint(cant_deficiency=-0.1), NAMES)  # 0.41 m > 0.2 m
    with pytest.raises(ValueError, match="wheel_load"):
        sensitivity_problem(POINT, ("wheel_load",))
    with pytest.raises(ValueError, match="repeated"):
        sensitivity_problem(POINT, ("speed", "speed"))
    with pytest.raises(ValueError, match="mode"):
        sensitivity_study(problem, mode="sideways")
    with pytest.raises(ValueError, match="relative step of speed"):
        sensitivity_study(problem, mode="forward", relative_steps={"speed": 0.5})
    with pytest.raises(ValueError, match="tau"):
        exc.exceedance_probability(problem, [problem.realisation], 0.5, 0.0)
    with pytest.raises(ValueError, match="relative step"):
        ladder.fd_ladder(problem, result, (1e-4, 0.5))
    with pytest.raises(ValueError, match="empty"):
        ladder.fd_ladder(problem, result, ())
    with pytest.raises(ValueError, match="wheel_load"):
        ladder.fd_ladder(problem, result, (1e-4,), names=("wheel_load",))
    from cwjax.cli._sensitivity import _ladder_steps

    with pytest.raises(ValueError, match="--fd-ladder step 0.5"):
        _ladder_steps("1e-4,0.5")
    with pytest.raises(ValueError, match="comma-separated"):
        _ladder_steps("1e-4;1e-5")
