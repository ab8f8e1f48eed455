"""`cwjax track` at small size: files written, numbers in them, bad input → exit code 2."""

import csv

import numpy as np

from cwjax.cli import main


def test_track_cli_writes_plot_and_table(tmp_path, capsys):
    out = tmp_path / "o"
    rc = main(
        [
            "track",
            "--case",
            "B",
            "--length-m",
            "700",
            "--spacing-m",
            "0.5",
            "--twist-ratio",
            "91",
            "--irregularities",
            "fra6",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    png, table = out / "track_B.png", out / "track_B.csv"
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"
    with table.open() as fh:
        rows = list(csv.DictReader(fh))
    s = np.array([float(r["distance_m"]) for r in rows])
    kappa = np.array([float(r["curvature_1_per_m"]) for r in rows])
    cant = np.array([float(r["cant_m"]) for r in rows])
    assert s[0] == 0.0 and s[-1] == 700.0 and len(s) == 1401
    # case B runs on a right-hand curve in the paper study: curvature and cant negative
    assert kappa.max() == 0.0 and abs(kappa.min() + 1.0 / 500.0) < 1e-15
    # case B: applied cant = 1.5·(70 mph)²/(g·500) − 0.150 m
    v = 70 * 0.44704
    assert abs(cant.min() + (1.5 * v * v / (9.80665 * 500.0) - 0.150)) < 1e-12
    assert "wrote" in capsys.readouterr().out


def test_track_cli_bad_input(tmp_path, capsys):
    rc = main(["track", "--irregularities", "fra9", "--out", str(tmp_path)])
    assert rc == 2
    assert "fra9" in capsys.readouterr().err
    rc = main(["track", "--spacing-m", "-1", "--out", str(tmp_path)])
    assert rc == 2
