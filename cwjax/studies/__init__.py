"""cwjax.studies: the paper's study end to end (docs/paper.md), sweep helpers, and the
studies beyond the paper (Monte Carlo risk: docs/risk.md; sensitivities: docs/sensitivity.md;
characteristic wind curves: docs/cwc.md)."""

from ..metrics import RISK_THRESHOLDS as RISK_THRESHOLDS
from ..metrics import RiskStatistics as RiskStatistics
from ..metrics import RunMetrics as RunMetrics
from ..metrics import clopper_pearson as clopper_pearson
from ..metrics import convergence_table as convergence_table
from ..metrics import risk_statistics as risk_statistics
from ..metrics import threshold_tag as threshold_tag
from ..parallel import WorkerError as WorkerError
from ..parallel import check_workers as check_workers
from ..parallel import default_workers as default_workers
from ..parallel import enable_compile_cache as enable_compile_cache
from ..parallel import seed_mesh as seed_mesh
from ..pipeline import CASE_DIRECTION as CASE_DIRECTION
from ..pipeline import SENSITIVITY_PARAMETERS as SENSITIVITY_PARAMETERS
from ..pipeline import PaperLayout as PaperLayout
from ..pipeline import Peaks as Peaks
from ..pipeline import RunTiming as RunTiming
from ..pipeline import Scenario as Scenario
from ..pipeline import SensitivityPoint as SensitivityPoint
from ..pipeline import SweepSettings as SweepSettings
from ..pipeline import cwc_runs as cwc_runs
from ..pipeline import derailment_metrics as derailment_metrics
from ..pipeline import kaimal_turbulence_intensity as kaimal_turbulence_intensity
from ..pipeline import paper_scenarios as paper_scenarios
from ..pipeline import risk_problem as risk_problem
from ..pipeline import run_one as run_one
from ..pipeline import run_timing as run_timing
from ..pipeline import scenario_loads as scenario_loads
from ..pipeline import scenario_track as scenario_track
from ..pipeline import settings_for as settings_for
from ..pipeline import study_field as study_field
from ..pipeline import sweep as sweep
from ..pipeline import wind_key as wind_key
from ..roots import illinois as illinois
from . import _cwc as _cwc  # noqa: E402
from . import _cwc_angles as _cwc_angles  # noqa: E402
from . import _monte_carlo as _mc  # noqa: E402
from . import _sensitivity as _sensitivity  # noqa: E402
from ._cwc import CWCSettings as CWCSettings
from ._cwc import characteristic_wind_curves as characteristic_wind_curves
from ._cwc import critical_wind as critical_wind
from ._cwc_angles import wind_angle_envelope as wind_angle_envelope
from ._exceedance import ExceedanceResult as ExceedanceResult
from ._exceedance import exceedance_probability as exceedance_probability
from ._fd_ladder import LADDER_COLUMNS as LADDER_COLUMNS
from ._fd_ladder import LADDER_STEPS as LADDER_STEPS
from ._fd_ladder import fd_ladder as fd_ladder
from ._monte_carlo import CPU_WIDTH as CPU_WIDTH
from ._monte_carlo import RiskResult as RiskResult
from ._monte_carlo import RiskSpec as RiskSpec
from ._monte_carlo import default_width as default_width
from ._monte_carlo import monte_carlo as monte_carlo
from ._monte_carlo import quick_risk_layout as quick_risk_layout
from ._monte_carlo import realisation_bytes as realisation_bytes
from ._monte_carlo import risk_layout as risk_layout
from ._monte_carlo import run_seeds as run_seeds
from ._monte_carlo import sharded_peaks as sharded_peaks
from ._paper import PaperOptions as PaperOptions
from ._paper import PaperResult as PaperResult
from ._paper import paper_options as paper_options
from ._paper import paper_study as paper_study
from ._paper import peak_gradients as peak_gradients
from ._paper import prepare_runs as prepare_runs
from ._sensitivity import SensitivityResult as SensitivityResult
from ._sensitivity import ranking as ranking
from ._sensitivity import sensitivity_problem as sensitivity_problem
from ._sensitivity import sensitivity_study as sensitivity_study

#: `cwjax risk`'s default mean winds [m/s] and realisations per wind.
RISK_DEFAULT_WINDS = _mc.DEFAULT_WINDS
RISK_DEFAULT_SAMPLES = _mc.DEFAULT_SAMPLES
#: One line of a mean wind's risk result (`risk_summary_line(result, U)`), as the CLI prints it.
risk_summary_line = _mc.summary_line
#: Columns of cwc.csv, cwc_details.csv and cwc_worst_angle.csv (`cwjax cwc`).
CWC_COLUMNS = _cwc.CSV_COLUMNS
#: the normalised wind `u₀/U₀` of a seed on a sensitivity problem's grid
sensitivity_realisation = _sensitivity.realisation
CWC_DETAIL_COLUMNS = _cwc.DETAIL_COLUMNS
CWC_ENVELOPE_COLUMNS = _cwc_angles.ENVELOPE_COLUMNS
