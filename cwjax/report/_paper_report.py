"""`report.md` of the paper study: Tables 2/3/4 analogues and the §5 findings checked.

Layout of the tables follows the paper (rows: mean wind; columns: case × twist). A peak of
ΔQ/Q that reaches 1 is written like the paper, "1 (2.0 m)", with the distance of full
unloading. With several seeds every cell is the mean over seeds ± one standard deviation
(the CSV keeps every seed). Each qualitative finding of docs/method.md §5 is checked with a
stated, mechanical rule (`yes`/`no`, or `n/a` when the run matrix lacks the runs) and the
numbers behind it; the rules are written next to each result.
"""

from __future__ import annotations

import dataclasses

import jax
import numpy as np

from ..metrics import FLANGE_CLIMB_LIMIT, UNLOADING_LIMIT
from ..studies import PaperResult

__all__ = ["report_markdown", "findings", "seed_result"]

#: `RunMetrics` fields of the peak ratios the findings compare
_DQ, _YQ = "peak_unloading_ratio", "peak_flange_climb_ratio"

#: wheel labels in the order of the 8 wheels (ws1 L, ws1 R, …, ws4 R)
WHEEL_LABELS = tuple(f"ws{w}{side}" for w in range(1, 5) for side in ("L", "R"))


def failures_text(result: PaperResult) -> str:
    if not result.failures:
        return "no failed runs"
    return "\n".join(
        f"run {f['run']} ({f['label']}): reached {f['distance_reached']:.1f} m, {f['reason']}"
        for f in result.failures
    )


def _select(result: PaperResult, **match):
    idx = [
        i
        for i, s in enumerate(result.scenarios)
        if all(getattr(s, k) == v for k, v in match.items())
    ]
    return np.asarray(idx, int)


def _values(result, name, **match):
    idx = _select(result, **match)
    return np.asarray(getattr(result.metrics, name), float)[idx] if idx.size else np.array([])


def _mean(result, name, **match) -> float:
    v = _values(result, name, **match)
    return float(np.mean(v)) if v.size else float("nan")


def _cell(result, **match) -> str:
    dq = _values(result, _DQ, **match)
    if dq.size == 0:
        return "–"
    if np.any(np.isnan(dq)):
        return "failed"
    full = _values(result, "full_unloading_length", **match)
    txt = f"{np.mean(dq):.3f}" if np.mean(dq) < 1.0 else "1"
    if dq.size > 1:
        txt += f" ± {np.std(dq):.3f}"
    if np.max(full) > 0:
        txt += f" ({np.mean(full):.1f} m)"
    return txt


def _yq_cell(result, **match) -> str:
    v = _values(result, _YQ, **match)
    if v.size == 0:
        return "–"
    if np.any(np.isnan(v)):
        return "failed"
    return f"{np.mean(v):.3f}" + (f" ± {np.std(v):.3f}" if v.size > 1 else "")


def _table(result, cell, title) -> list[str]:
    opt = result.options
    cols = [(c, n) for c in opt.cases for n in opt.twists]
    head = "| U [m/s] | " + " | ".join(f"{c} 1:{n:.0f}" for c, n in cols) + " |"
    lines = [title, "", head, "|" + "---|" * (len(cols) + 1)]
    for u in opt.winds:
        cells = [
            cell(result, scenario="constant", case=c, mean_wind=u, twist_ratio=n) for c, n in cols
        ]
        lines.append(f"| {u:g} | " + " | ".join(cells) + " |")
    return lines + [""]


def _sudden_rows(result):
    opt = result.options
    rows = []
    for u in opt.sudden_winds:
        base = dict(case=opt.sudden_case, mean_wind=u, twist_ratio=opt.sudden_twist)
        const = _mean(result, _DQ, scenario="constant", **base)
        plus = _mean(result, _DQ, scenario="sudden", twist_sign=1, **base)
        minus = _mean(result, _DQ, scenario="sudden", twist_sign=-1, **base)
        sign = 1 if not plus < minus else -1
        worse = max(plus, minus) if not (np.isnan(plus) or np.isnan(minus)) else float("nan")
        full_c = _mean(result, "full_unloading_length", scenario="constant", **base)
        full_s = _mean(result, "full_unloading_length", scenario="sudden", twist_sign=sign, **base)
        rows.append(
            dict(
                u=u,
                const=const,
                plus=plus,
                minus=minus,
                worse=worse,
                sign=sign,
                full_c=full_c,
                full_s=full_s,
                yq_c=_mean(result, _YQ, scenario="constant", **base),
                yq_s=_mean(result, _YQ, scenario="sudden", twist_sign=sign, **base),
            )
        )
    return rows


def _sudden_table(result) -> list[str]:
    opt = result.options
    rows = _sudden_rows(result)
    if not rows:
        return []
    lines = [
        f"### Table 4 analogue: sudden vs constant cross wind (case {opt.sudden_case}, "
        f"1:{opt.sudden_twist:.0f})",
        "",
        "Constant: the +1:N twist of the constant-wind run (same turbulence realisation). "
        "Sudden: the twist met by the leading wheelset as the car leaves the shelter, both "
        "signs; the worse one is compared.",
        "",
        "| U [m/s] | ΔQ/Q constant | ΔQ/Q sudden +twist | ΔQ/Q sudden −twist | worse sudden "
        "| change | full unloading const / sudden [m] | Y/Q const / sudden |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        change = (r["worse"] / r["const"] - 1.0) * 100.0 if r["const"] > 0 else float("nan")
        lines.append(
            f"| {r['u']:g} | {r['const']:.3f} | {r['plus']:.3f} | {r['minus']:.3f} | "
            f"{r['worse']:.3f} ({'+' if r['sign'] > 0 else '−'}) | {change:+.1f} % | "
            f"{r['full_c']:.1f} / {r['full_s']:.1f} | {r['yq_c']:.3f} / {r['yq_s']:.3f} |"
        )
    return lines + [""]


def _quiet_level(result, i):
    """Median and standard deviation of the worst-wheel ΔQ/Q between the end of the wind
    onset (+30 m) and 30 m before the first twist (body-centre distance)."""
    lay = result.options.layout
    d = result.distance
    lo, hi = lay.onset + lay.onset_length + 30.0, lay.twist_positive_at - 30.0
    sel = (d >= lo) & (d <= hi)
    if not np.any(sel):
        return float("nan"), float("nan")
    worst = np.nanmax(np.asarray(result.metrics.unloading[i])[sel], axis=-1)
    return float(np.median(worst)), float(np.std(worst))


def seed_result(result: PaperResult, seed: int) -> PaperResult:
    """The runs of one `seed` of a multi-seed `result` (the same `PaperResult` fields,
    `options.seeds = (seed,)`, failures renumbered)."""
    idx = np.asarray([i for i, s in enumerate(result.scenarios) if s.seed == seed], int)
    if idx.size == 0:
        raise ValueError(f"seed = {seed}; allowed: one of {result.options.seeds}")
    where = {int(i): k for k, i in enumerate(idx)}
    return dataclasses.replace(
        result,
        options=dataclasses.replace(result.options, seeds=(int(seed),)),
        scenarios=[result.scenarios[i] for i in idx],
        metrics=jax.tree.map(lambda a: np.asarray(a)[idx], result.metrics),
        side_force=np.asarray(result.side_force)[idx],
        roll_moment=np.asarray(result.roll_moment)[idx],
        failures=[dict(f, run=where[f["run"]]) for f in result.failures if f["run"] in where],
        gradients=None if result.gradients is None else np.asarray(result.gradients)[idx],
    )


def findings(result: PaperResult) -> list[dict]:
    """The §5 findings, each `{"finding", "rule", "verdict" (yes/no/n/a), "numbers",
    "seeds_agree"}`: the verdict is taken on the seed means; with several seeds
    `seeds_agree` is `"k/n"`, the number of seeds whose own verdict is the same (`""` with
    one seed)."""
    out = _findings(result)
    seeds = result.options.seeds
    if len(seeds) < 2:
        return [dict(f, seeds_agree="") for f in out]
    per_seed = [_findings(seed_result(result, s)) for s in seeds]
    for k, f in enumerate(out):
        same = sum(p[k]["verdict"] == f["verdict"] for p in per_seed)
        f["seeds_agree"] = f"{same}/{len(seeds)}"
    return out


def _findings(result: PaperResult) -> list[dict]:
    opt = result.options
    out = []

    def add(finding, rule, ok, numbers):
        verdict = "n/a" if ok is None else ("yes" if ok else "no")
        out.append({"finding": finding, "rule": rule, "verdict": verdict, "numbers": numbers})

    const = dict(scenario="constant")
    pairs = [(c, n) for c in opt.cases for n in opt.twists]
    winds = list(opt.winds)
    # 1. more wind, more risk
    if len(winds) > 1:
        inc, tot, txt = 0, 0, []
        for c, n in pairs:
            v = [_mean(result, _DQ, case=c, twist_ratio=n, mean_wind=u, **const) for u in winds]
            tot += len(v) - 1
            inc += sum(b >= a - 1e-9 for a, b in zip(v[:-1], v[1:], strict=True))
            txt.append(f"{c} 1:{n:.0f}: " + " → ".join(f"{x:.3f}" for x in v))
        add(
            "Higher mean wind raises the risk (peak ΔQ/Q)",
            "peak ΔQ/Q non-decreasing with U in every case and twist",
            inc == tot,
            f"{inc}/{tot} steps non-decreasing; " + "; ".join(txt),
        )
    else:
        add("Higher mean wind raises the risk (peak ΔQ/Q)", "needs ≥ 2 winds", None, "")
    # 2. ΔQ/Q reacts far more to wind than Y/Q
    if len(winds) > 1:
        ddq = [
            _mean(result, _DQ, case=c, twist_ratio=n, mean_wind=winds[-1], **const)
            - _mean(result, _DQ, case=c, twist_ratio=n, mean_wind=winds[0], **const)
            for c, n in pairs
        ]
        dyq = [
            _mean(result, _YQ, case=c, twist_ratio=n, mean_wind=winds[-1], **const)
            - _mean(result, _YQ, case=c, twist_ratio=n, mean_wind=winds[0], **const)
            for c, n in pairs
        ]
        add(
            "ΔQ/Q reacts far more to wind than Y/Q",
            f"mean rise of peak ΔQ/Q from U={winds[0]:g} to {winds[-1]:g} m/s ≥ 2× that of Y/Q",
            np.mean(ddq) >= 2.0 * abs(np.mean(dyq)),
            f"mean rise ΔQ/Q {np.mean(ddq):+.3f}, Y/Q {np.mean(dyq):+.3f}",
        )
    # 3. roll-over governs
    dq = np.asarray(result.metrics.peak_unloading_ratio, float)
    yq = np.asarray(result.metrics.peak_flange_climb_ratio, float)
    good = ~np.isnan(dq)
    util = dq[good] / UNLOADING_LIMIT >= yq[good] / FLANGE_CLIMB_LIMIT
    share = np.mean(util) if good.any() else float("nan")
    add(
        "Roll-over (ΔQ/Q) is the governing mechanism",
        "peak ΔQ/Q / 1.0 ≥ peak Y/Q / 1.2 (limit utilisation) in every run",
        share == 1.0,
        f"{share * 100:.0f} % of runs",
    )
    # 4. deficiency much worse than excess
    defi = [c for c in opt.cases if result.scenarios[_select(result, case=c)[0]].deficiency > 0]
    exc = [c for c in opt.cases if c not in defi]
    if defi and exc:
        cmp, txt = [], []
        for u in winds:
            for n in opt.twists:
                d = max(
                    _mean(result, _DQ, case=c, twist_ratio=n, mean_wind=u, **const) for c in defi
                )
                e = max(
                    _mean(result, _DQ, case=c, twist_ratio=n, mean_wind=u, **const) for c in exc
                )
                cmp.append(d > e)
                txt.append(f"U={u:g} 1:{n:.0f}: {d:.3f} vs {e:.3f}")
        add(
            "Cant deficiency is much worse than cant excess",
            f"worst peak ΔQ/Q of deficiency cases ({', '.join(defi)}) > excess ({', '.join(exc)}) "
            "at every U and twist",
            all(cmp),
            "; ".join(txt),
        )
    else:
        add("Cant deficiency is much worse than cant excess", "needs both conditions", None, "")
    # 5. 1:91 worse than 1:126
    if len(opt.twists) > 1:
        lo_n, hi_n = max(opt.twists), min(opt.twists)
        cmp, txt = [], []
        for c in opt.cases:
            for u in winds:
                a = _mean(result, _DQ, case=c, twist_ratio=lo_n, mean_wind=u, **const)
                b = _mean(result, _DQ, case=c, twist_ratio=hi_n, mean_wind=u, **const)
                ya = _mean(result, _YQ, case=c, twist_ratio=lo_n, mean_wind=u, **const)
                yb = _mean(result, _YQ, case=c, twist_ratio=hi_n, mean_wind=u, **const)
                cmp.append(b >= a - 1e-9 and yb >= ya - 1e-9)
                txt.append(f"{c} U={u:g}: ΔQ/Q {a:.3f}→{b:.3f}, Y/Q {ya:.3f}→{yb:.3f}")
        add(
            f"1:{hi_n:.0f} twist gives higher ratios than 1:{lo_n:.0f}",
            "peak ΔQ/Q and peak Y/Q not lower at the steeper twist, every case and U",
            all(cmp),
            f"{sum(cmp)}/{len(cmp)}; " + "; ".join(txt),
        )
    else:
        add("1:91 twist gives higher ratios than 1:126", "needs both twists", None, "")
    # 6. twist transients over a wind-set level
    lv = []
    for c in opt.cases:
        for u in winds:
            i = _select(result, case=c, twist_ratio=opt.twists[0], mean_wind=u, **const)
            if i.size:  # the seed means, as every other finding (one run per seed)
                levels = np.array([_quiet_level(result, j) for j in i], float)
                med, sd = (float(x) for x in np.mean(levels, axis=0))
                lv.append((c, u, med, sd, float(np.mean(result.metrics.peak_unloading_ratio[i]))))
    rises = all(b[2] >= a[2] - 1e-9 for a, b in zip(lv[:-1], lv[1:], strict=True) if a[0] == b[0])
    above = all(p > m for _, _, m, _, p in lv)
    add(
        "Twists give short transients; elsewhere the ratios settle to a level set by the wind",
        "worst-wheel ΔQ/Q level (median between the onset and the first twist) rises with U "
        "in every case, and the twist peaks exceed it",
        bool(lv) and rises and above,
        "; ".join(
            f"{c} U={u:g}: level {m:.3f} (turbulent sd {s:.3f}), peak {p:.3f}"
            for c, u, m, s, p in lv
        ),
    )
    # 7. Y/Q far below 1.2
    ymax = float(np.nanmax(yq)) if good.any() else float("nan")
    add(
        "Y/Q stays far below the 1.2 limit",
        "max peak Y/Q over all runs < 0.6 (half the limit)",
        ymax < 0.6,
        f"max peak Y/Q {ymax:.3f}",
    )
    # 8. Y/Q falls with speed while ΔQ/Q rises (same radius: A at 100 mph vs C at 40 mph)
    same_r = [c for c in opt.cases if c in ("A", "C")]
    if len(same_r) == 2:
        cmp, txt = [], []
        for u in winds:
            for n in opt.twists:
                ya = _mean(result, _YQ, case="A", twist_ratio=n, mean_wind=u, **const)
                yc = _mean(result, _YQ, case="C", twist_ratio=n, mean_wind=u, **const)
                da = _mean(result, _DQ, case="A", twist_ratio=n, mean_wind=u, **const)
                dc = _mean(result, _DQ, case="C", twist_ratio=n, mean_wind=u, **const)
                cmp.append(ya < yc and da > dc)
                txt.append(
                    f"U={u:g} 1:{n:.0f}: Y/Q C {yc:.3f} → A {ya:.3f}, ΔQ/Q C {dc:.3f} → A {da:.3f}"
                )
        add(
            "Y/Q falls with speed while ΔQ/Q rises",
            "R = 1000 m, 40 mph (C) → 100 mph (A): Y/Q lower and ΔQ/Q higher, every U and twist "
            "(speed and cant condition change together, as in the paper)",
            all(cmp),
            f"{sum(cmp)}/{len(cmp)}; " + "; ".join(txt),
        )
    else:
        add("Y/Q falls with speed while ΔQ/Q rises", "needs cases A and C", None, "")
    # 9. sudden wind worse than constant
    rows = [r for r in _sudden_rows(result) if r["u"] > 0]
    if rows:
        higher = all(r["worse"] > r["const"] for r in rows)
        longer = all(r["full_s"] >= r["full_c"] for r in rows)
        add(
            "A sudden wind raises ΔQ/Q more than a constant one (paper: ≈ 17 % at 15 m/s) and "
            "lengthens full unloading",
            "worse-sign sudden peak ΔQ/Q > constant at every U > 0, and full-unloading length "
            "not shorter",
            higher and longer,
            "; ".join(
                f"U={r['u']:g}: {r['const']:.3f} → {r['worse']:.3f} "
                f"({(r['worse'] / r['const'] - 1) * 100:+.1f} %), full unloading "
                f"{r['full_c']:.1f} → {r['full_s']:.1f} m"
                for r in rows
            ),
        )
    else:
        add("A sudden wind raises ΔQ/Q more than a constant one", "needs sudden runs", None, "")
    return out


def _peaks_table(result) -> list[str]:
    m = result.metrics
    lines = [
        "### Every run: peaks, wheels and locations",
        "",
        "Locations are wheel track positions [m]; wheels `wsNL/R` = wheelset N (1 leading), "
        "left/right.",
        "",
        "| run | peak ΔQ/Q | wheel | at [m] | ΔQ/Q ≥ 1 over [m] | peak Y/Q | wheel | at [m] | "
        "steps |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, s in enumerate(result.scenarios):
        if not bool(m.ok[i]):
            lines.append(f"| {s.label} | failed at {float(m.distance_reached[i]):.1f} m |||||||")
            continue
        lines.append(
            f"| {s.label} | {float(m.peak_unloading_ratio[i]):.3f} | "
            f"{WHEEL_LABELS[int(m.peak_unloading_wheel[i])]} | {float(m.peak_unloading_at[i]):.1f} "
            f"| {float(m.full_unloading_length[i]):.1f} | "
            f"{float(m.peak_flange_climb_ratio[i]):.3f} | "
            f"{WHEEL_LABELS[int(m.peak_flange_climb_wheel[i])]} | "
            f"{float(m.peak_flange_climb_at[i]):.1f} | {int(m.num_steps[i])} |"
        )
    return lines + [""]


def _gradient_table(result: PaperResult) -> list[str]:
    """Per-run autodiff gradients of the peak ΔQ/Q (only when the study computed them)."""
    if result.gradients is None:
        return []
    lines = [
        "### Sensitivities of the peak ΔQ/Q (reverse-mode autodiff through the whole run)",
        "",
        "d/dU: per m/s of mean wind (not defined at U = 0, where the turbulence vanishes); "
        "d/ds: per unit twist slope s = ±1/N (a change of 1:126 → 1:91 is Δs ≈ 0.0031).",
        "",
        "| run | peak ΔQ/Q | d/dU [1/(m/s)] | d/ds [-] |",
        "|---|---|---|---|",
    ]
    m = result.metrics
    for i, s in enumerate(result.scenarios):
        g = result.gradients[i]
        lines.append(
            f"| {s.label} | {float(m.peak_unloading_ratio[i]):.3f} | {g[0]:.4g} | {g[1]:.4g} |"
        )
    return lines + [""]


_QUICK_NOTE = (
    "**Quick run**: a fast look, not the paper study's numbers — fewer runs on a shorter "
    "track (the full layout's transition, wind onset ramp and twist shape, shorter tangent "
    "and curve). "
)


def report_markdown(result: PaperResult, layout_text: str, figures=()) -> str:
    """The whole `report.md` as a string."""
    opt = result.options
    t = result.timings
    lines = [
        "# cwjax paper study: cross-wind derailment risk (Baker, Bouferrouk, Perez & Iwnicki)"
        + (" — QUICK RUN" if opt.quick else ""),
        "",
        f"{_QUICK_NOTE if opt.quick else ''}"
        f"{len(result.scenarios)} runs, seeds {', '.join(str(s) for s in opt.seeds)}; "
        f"total {t.get('total', float('nan')):.1f} s (fields {t['fields']:.1f} s, loads "
        f"{t['loads']:.1f} s, solves "
        + ", ".join(f"{b['runs']} {b['kind']} runs {b['s']:.1f} s" for b in t["batches"])
        + ").",
        "",
        f"Layout: {layout_text}.",
        "",
        f"Vehicle: {result.vehicle} (docs/vehicle.md). Track under the vehicle: "
        f"{result.track_model}. Integrator: {opt.solver_text} (docs/performance.md §9).",
        "",
        "Derailment quantities: ΔQ/Q = (Q0 − Q)/Q0 and Y/Q of all 8 wheels after a 2 m moving "
        "average in distance (exact: from the running integrals of Q and Y/Q integrated with "
        "the vehicle state); full unloading = longest distance with ΔQ/Q ≥ 1. Limits: ΔQ/Q = 1 "
        "(roll-over starts), Y/Q = 1.2 (GM/RT2141).",
        "",
        f"Failures: {failures_text(result)}.",
        "",
    ]
    lines += _table(result, _cell, "### Table 2 analogue: peak ΔQ/Q, constant cross wind")
    lines += _table(result, _yq_cell, "### Table 3 analogue: peak Y/Q, constant cross wind")
    lines += _sudden_table(result)
    lines += _gradient_table(result)
    lines += ["## Findings of the paper (docs/method.md §5) checked", ""]
    many = len(opt.seeds) > 1
    if many:
        lines += [
            f"Verdicts on the means over the {len(opt.seeds)} seeds; *seeds agreeing*: how many "
            "seeds give the same verdict on their own.",
            "",
            "| finding | rule | holds? | seeds agreeing | numbers |",
            "|---|---|---|---|---|",
        ]
    else:
        lines += [
            "Verdicts from one turbulence record per cell: several margins are of the order of "
            "the record-to-record scatter (docs/risk.md); `cwjax paper --samples 5` takes them "
            "on the means over 5 records and counts the seeds that agree.",
            "",
            "| finding | rule | holds? | numbers |",
            "|---|---|---|---|",
        ]
    for f in findings(result):
        agree = f" {f['seeds_agree']} |" if many else ""
        lines.append(
            f"| {f['finding']} | {f['rule']} | **{f['verdict']}** |{agree} {f['numbers']} |"
        )
    lines.append("")
    lines += _peaks_table(result)
    if figures:
        lines += ["## Figures", ""] + [f"![{p}]({p})" for p in figures] + [""]
    return "\n".join(lines)
