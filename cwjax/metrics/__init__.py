"""cwjax.metrics: derailment metrics (Y/Q, ΔQ/Q, sliding means, peaks, exceedance lengths).

See docs/metrics.md.
"""

from ._derailment import FLANGE_CLIMB_LIMIT as FLANGE_CLIMB_LIMIT
from ._derailment import UNLOADING_LIMIT as UNLOADING_LIMIT
from ._derailment import en14363_percentiles as en14363_percentiles
from ._derailment import exceedance_length as exceedance_length
from ._derailment import flange_climb_ratio as flange_climb_ratio
from ._derailment import peak as peak
from ._derailment import quantile as quantile
from ._derailment import sliding_mean as sliding_mean
from ._derailment import smooth_peak as smooth_peak
from ._derailment import unloading_ratio as unloading_ratio
from ._derailment import window_mean as window_mean
from ._run import RunMetrics as RunMetrics
from ._run import run_metrics as run_metrics
