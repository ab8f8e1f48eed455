"""File input and output: NetCDF datasets, CSV tables, atomic writes."""

from ._atomic import atomic_path as atomic_path
from ._atomic import write_text as write_text
from ._dataset import STUDY_LEVELS as STUDY_LEVELS
from ._dataset import check_dataset as check_dataset
from ._dataset import open_study as open_study
from ._dataset import write_netcdf as write_netcdf
from ._tables import write_csv as write_csv
