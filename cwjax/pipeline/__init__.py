"""cwjax.pipeline: one run as data and pure steps — `RunSpec` (static), `RunParams` (array
leaves), `run(spec, params)` → `RunMetrics`; every study is "which leaves vary and how the
results are reduced" (docs/architecture.md). The studies' study-independent building blocks
live here too: the paper's scenarios and their winds/loads (`Scenario`, `study_field`, …),
the compiled per-run unit of the sweeps (`run_one`, `sweep`), one turbulent realisation of
the risk study as a function of its key (`RiskProblem`, `realisation_peaks`, …), the CWC's
runs on the pipeline (`CWCRuns`: one `RunSpec` per wind model; `criterion`: `jax.jvp` of
`run` along the mean wind) and settings, and the sensitivity study's `SensitivityPoint`."""

from ..solve import step_budget as step_budget
from . import _sensitivity_point as _sp
from ._cwc_runs import CWC_WIND_MODELS as CWC_WIND_MODELS
from ._cwc_runs import CWCRuns as CWCRuns
from ._cwc_runs import at_wind as at_wind
from ._cwc_runs import criterion as criterion
from ._cwc_runs import cwc_loads as cwc_loads
from ._cwc_runs import cwc_loads_jvp as cwc_loads_jvp
from ._cwc_runs import cwc_runs as cwc_runs
from ._cwc_runs import output_distance as output_distance
from ._cwc_runs import peak_yaw as peak_yaw
from ._cwc_runs import quasi_static_peak as quasi_static_peak
from ._cwc_runs import turbulence_key as turbulence_key
from ._cwc_settings import CWCSettings as CWCSettings
from ._cwc_settings import kaimal_turbulence_intensity as kaimal_turbulence_intensity
from ._gust import GUSTS as GUSTS
from ._gust import GustOn as GustOn
from ._gust import GustShape as GustShape
from ._gust import gust_wind as gust_wind
from ._layout import CASE_DIRECTION as CASE_DIRECTION
from ._layout import PaperLayout as PaperLayout
from ._layout import shelter_end as shelter_end
from ._layout import twist_places as twist_places
from ._layout import wind_key as wind_key
from ._params import RunParams as RunParams
from ._params import key_leaf as key_leaf
from ._realisations import PEAK_FIELDS as PEAK_FIELDS
from ._realisations import Peaks as Peaks
from ._realisations import RiskProblem as RiskProblem
from ._realisations import batch_peaks as batch_peaks
from ._realisations import keys_for as keys_for
from ._realisations import realisation_field as realisation_field
from ._realisations import realisation_loads as realisation_loads
from ._realisations import realisation_params as realisation_params
from ._realisations import realisation_peaks as realisation_peaks
from ._realisations import risk_problem as risk_problem
from ._run import check_run as check_run
from ._run import run as run
from ._run import run_on_loads as run_on_loads
from ._run import solve_run as solve_run
from ._scenarios import Scenario as Scenario
from ._scenarios import paper_scenarios as paper_scenarios
from ._scenarios import scenario_track as scenario_track
from ._scenarios import stack as stack
from ._sensitivity_point import SensitivityPoint as SensitivityPoint
from ._spec import SCENARIOS as SCENARIOS
from ._spec import WINDS as WINDS
from ._spec import RunSpec as RunSpec
from ._spec import RunTiming as RunTiming
from ._steps import aero_loads as aero_loads
from ._steps import exposed_wind as exposed_wind
from ._steps import layout_track as layout_track
from ._steps import run_track as run_track
from ._steps import seen_wind as seen_wind
from ._steps import wind_factors as wind_factors
from ._steps import wind_field as wind_field
from ._sweep import SweepSettings as SweepSettings
from ._sweep import derailment_metrics as derailment_metrics
from ._sweep import run_one as run_one
from ._sweep import settings_for as settings_for
from ._sweep import sweep as sweep
from ._track_layout import TrackLayout as TrackLayout
from ._winds import STUDY_SOLVERS as STUDY_SOLVERS
from ._winds import check_study_solver as check_study_solver
from ._winds import loads_at_distance as loads_at_distance
from ._winds import run_timing as run_timing
from ._winds import scenario_loads as scenario_loads
from ._winds import scenario_params as scenario_params
from ._winds import scenario_spec as scenario_spec
from ._winds import scenario_wind as scenario_wind
from ._winds import study_field as study_field

#: The sensitivity study's parameters (name → description), its default set, the leaves of
#: each name and the accessor of a leaf path (`cwjax.pipeline._sensitivity_point`).
SENSITIVITY_PARAMETERS = _sp.PARAMETERS
SENSITIVITY_DEFAULT_PARAMETERS = _sp.DEFAULT_PARAMETERS
SENSITIVITY_LEAVES = _sp.LEAVES
sensitivity_leaf = _sp.leaf
