"""xarray Datasets and NetCDF output.

Every variable carries `units` and `long_name`; inputs (seed, parameters, versions) go in
`attrs`. Files are written atomically (`cwjax.io.atomic_path`).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from .._version import __version__
from ._atomic import atomic_path


def _clean_attr(value):
    """NetCDF attributes must be str, numbers or 1-D numeric arrays."""
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    arr = np.asarray(value)
    if arr.dtype.kind in "biuf" and arr.ndim <= 1:
        return arr
    return str(value)


def check_dataset(ds: xr.Dataset) -> None:
    """Raise `ValueError` if a data variable lacks `units` or `long_name`."""
    missing = [
        name
        for name, var in ds.data_vars.items()
        if "units" not in var.attrs or "long_name" not in var.attrs
    ]
    if missing:
        raise ValueError(f"dataset variables without units/long_name attrs: {missing}")


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write `ds` to NetCDF-4 (h5netcdf engine) atomically, adding the cwjax version."""
    check_dataset(ds)
    ds = ds.copy()
    ds.attrs = {k: _clean_attr(v) for k, v in ds.attrs.items()}
    ds.attrs.setdefault("cwjax_version", __version__)
    for var in list(ds.variables.values()):
        var.attrs = {k: _clean_attr(v) for k, v in var.attrs.items()}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    return Path(path)


#: Run descriptions of a paper-study dataset that `open_study` makes selectable by label.
STUDY_LEVELS = ("scenario", "paper_case", "mean_wind", "twist", "seed")


def open_study(path: str | os.PathLike) -> xr.Dataset:
    """Open a study's NetCDF (e.g. `paper.nc`) with its runs selectable by description.

    The file stores one `case` dimension (run index) with the run descriptions as
    coordinates along it; a NetCDF file cannot store an index over them. Here they become
    a multi-index of `case` (`STUDY_LEVELS` present in the file), the run index is kept as
    the coordinate `run`, so `ds.sel(mean_wind=22)`, `ds.sel(paper_case="A", twist="1:126")`
    work. Loaded into memory (the file is closed on return). A file without these
    coordinates is returned as it is.
    """
    with xr.open_dataset(path, engine="h5netcdf") as raw:
        ds = raw.load()
    levels = [c for c in STUDY_LEVELS if c in ds.coords and ds[c].dims == ("case",)]
    if "case" not in ds.dims or not levels:
        return ds
    ds = ds.assign_coords(run=("case", ds["case"].values, ds["case"].attrs))
    return ds.drop_vars("case").set_index(case=levels)
