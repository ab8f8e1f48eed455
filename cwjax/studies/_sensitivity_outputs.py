"""Tables of a sensitivity study (`cwjax.studies._sensitivity`): the ranking of the
parameters by |elasticity| and the rows of `sensitivity.csv`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SENSITIVITY_COLUMNS", "DIFFERENTIATED", "ranking", "sensitivity_rows"]

#: Differentiated outputs: name → row of `SensitivityResult.gradient` (and `elasticity`).
DIFFERENTIATED = {"unloading": 0, "flange_climb": 1}

#: Columns of `sensitivity.csv` (issue 7 §2; fixed).
SENSITIVITY_COLUMNS = (
    "parameter",
    "unit",
    "value",
    "gradient",
    "finite_difference",
    "relative_error",
    "elasticity",
)


def ranking(elasticity) -> list[int]:
    """Indices by decreasing |elasticity| (ties keep the input order)."""
    e = np.abs(np.asarray(elasticity, dtype=float))
    return [int(i) for i in np.argsort(-e, kind="stable")]


def sensitivity_rows(result, output: str = "unloading") -> list[dict]:
    """CSV rows (`SENSITIVITY_COLUMNS`) of `result` (a `SensitivityResult` of
    `cwjax.studies._sensitivity`) for `output` `"unloading"` or `"flange_climb"`,
    ranked by decreasing |elasticity|; numbers as `repr(float)` (full precision)."""
    if output not in DIFFERENTIATED:
        raise ValueError(f"output = {output!r}; allowed: {', '.join(DIFFERENTIATED)}")
    j = DIFFERENTIATED[output]
    rows = []
    for i in ranking(result.elasticity[j]):
        rows.append(
            {
                "parameter": result.names[i],
                "unit": result.units[i],
                "value": repr(float(result.values[i])),
                "gradient": repr(float(result.gradient[j, i])),
                "finite_difference": repr(float(result.finite_difference[j, i])),
                "relative_error": repr(float(result.relative_error[j, i])),
                "elasticity": repr(float(result.elasticity[j, i])),
            }
        )
    return rows
