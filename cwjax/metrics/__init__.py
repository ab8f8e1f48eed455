"""cwjax.metrics: derailment metrics (Y/Q, ΔQ/Q, sliding means, peaks, exceedance lengths)
and the reductions of many runs' peaks (exceedance probabilities with Clopper–Pearson
intervals, the convergence ladder).

See docs/metrics.md.
"""

from ._derailment import FLANGE_CLIMB_LIMIT as FLANGE_CLIMB_LIMIT
from ._derailment import UNLOADING_LIMIT as UNLOADING_LIMIT
from ._derailment import UNLOADING_TOLERANCE as UNLOADING_TOLERANCE
from ._derailment import en14363_percentiles as en14363_percentiles
from ._derailment import exceedance_length as exceedance_length
from ._derailment import flange_climb_ratio as flange_climb_ratio
from ._derailment import peak as peak
from ._derailment import quantile as quantile
from ._derailment import sliding_mean as sliding_mean
from ._derailment import smooth_peak as smooth_peak
from ._derailment import unloading_ratio as unloading_ratio
from ._derailment import window_mean as window_mean
from ._exceedance_statistics import RISK_THRESHOLDS as RISK_THRESHOLDS
from ._exceedance_statistics import RiskStatistics as RiskStatistics
from ._exceedance_statistics import check_exceedance_options as check_exceedance_options
from ._exceedance_statistics import clopper_pearson as clopper_pearson
from ._exceedance_statistics import convergence_ladder as convergence_ladder
from ._exceedance_statistics import convergence_table as convergence_table
from ._exceedance_statistics import risk_statistics as risk_statistics
from ._exceedance_statistics import (
    smooth_exceedance_probability as smooth_exceedance_probability,
)
from ._exceedance_statistics import threshold_tag as threshold_tag
from ._run import WINDWARD_WHEELS as WINDWARD_WHEELS
from ._run import RunMetrics as RunMetrics
from ._run import run_metrics as run_metrics
from ._run import running_gear_unloading as running_gear_unloading
