"""`cwjax wind` writes a NetCDF with units and a PNG."""

import numpy as np
import pytest
import xarray as xr

from cwjax.cli import main


def test_cli_writes_netcdf_and_png(tmp_path):
    rc = main(
        [
            "wind",
            "--out",
            str(tmp_path),
            "--points",
            "4",
            "--duration-s",
            "30",
            "--seeds",
            "3",
            "4",
            "--mean-wind-m-s",
            "15",
        ]
    )
    assert rc == 0
    png = tmp_path / "wind_field.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with xr.open_dataset(tmp_path / "wind_field.nc", engine="h5netcdf") as ds:
        assert ds["u"].shape == (2, 4, 601)
        assert ds["u"].attrs["units"] == "m/s" and ds["time"].attrs["units"] == "s"
        assert all("long_name" in v.attrs for v in ds.data_vars.values())
        assert list(ds["seed"].values) == [3, 4]
        assert float(ds.attrs["mean_speed_m_s"]) == 15.0
        np.testing.assert_allclose(ds["position"].values, [0, 20, 40, 60])
        # two seeds differ; the mean sits near U (σ_u ≈ 1.8 m/s)
        assert not np.allclose(ds["u"].values[0], ds["u"].values[1])
        assert float(ds["u"].mean()) == pytest.approx(15.0, abs=2.0)


def test_cli_bad_input_is_a_clear_error(tmp_path, capsys):
    rc = main(["wind", "--out", str(tmp_path), "--dt-s", "0.1", "--points", "2"])
    assert rc == 2
    assert "--dt-s = 0.1 s is too coarse" in capsys.readouterr().err
    assert not (tmp_path / "wind_field.nc").exists()
