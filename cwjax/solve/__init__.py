"""cwjax.solve: `simulate` (diffrax wrapper), its configuration and result object."""

from ._config import SimulationConfig as SimulationConfig
from ._config import step_budget as step_budget
from ._simulate import SimulationError as SimulationError
from ._simulate import Trajectory as Trajectory
from ._simulate import failure_report as failure_report
from ._simulate import simulate as simulate
from ._simulate import strongly_typed as strongly_typed
