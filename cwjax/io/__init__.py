"""File input and output: NetCDF datasets, CSV tables, TurbSim `.bts` full fields, atomic
writes."""

from ._atomic import atomic_path as atomic_path
from ._atomic import write_text as write_text
from ._bts import bts_quantisation as bts_quantisation
from ._bts import read_bts as read_bts
from ._bts import write_bts as write_bts
from ._dataset import STUDY_LEVELS as STUDY_LEVELS
from ._dataset import check_dataset as check_dataset
from ._dataset import open_study as open_study
from ._dataset import write_netcdf as write_netcdf
from ._tables import write_csv as write_csv
