"""matplotlib figures, built as stand-alone `Figure` objects (no pyplot backend is
selected, so they work headless and display inline in Jupyter)."""

from ._common import save_figure as save_figure
from ._common import subplots as subplots
from ._cwc import cwc_figure as cwc_figure
from ._paper import plot_ratio_histories as plot_ratio_histories
from ._paper import plot_side_force as plot_side_force
from ._paper import plot_sudden as plot_sudden
from ._risk import plot_convergence as plot_convergence
from ._risk import plot_fragility as plot_fragility
from ._risk import plot_histograms as plot_histograms
from ._sensitivity import plot_tornado as plot_tornado
from ._track import plot_track as plot_track
