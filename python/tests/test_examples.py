"""The examples run headless and print the numbers psmodel gives directly."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

import pandas as pd
import pytest
from conftest import SAMPLE_FLIGHT

import psmodel

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def needs(*modules):
    for m in modules:
        if os.environ.get("PSMODEL_TEST_ALL"):
            __import__(m)
        else:
            pytest.importorskip(m)


def run(script, *args, cwd):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run(
        [sys.executable, str(EXAMPLES / script), *args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout


def test_traffic_example_plots_the_sample(tmp_path):
    needs("matplotlib")
    out = run("traffic_fuel_flow.py", "-o", "ff.png", cwd=tmp_path)
    png = (tmp_path / "ff.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    # Ground speed + wind through Eq. (14) instead of the recorded Mach: the trip fuel
    # is within 1 % of the Mach-based run of the same record.
    _, ref = psmodel.flight(pd.read_csv(SAMPLE_FLIGHT), "A320", 69000.0)
    trip = float(out.split("trip fuel ")[1].split(" kg")[0])
    assert trip == pytest.approx(ref["trip_fuel_kg"], rel=0.01)


def test_dask_example_over_partitioned_parquet(tmp_path):
    needs("dask", "pyarrow")
    out = run(
        "dask_parquet.py",
        "--points-per-type",
        "20000",
        "--dir",
        str(tmp_path / "points.parquet"),
        cwd=tmp_path,
    )
    assert "8 partitions, 80000 points" in out
    parts = sorted(p.name for p in (tmp_path / "points.parquet").iterdir() if p.is_dir())
    assert parts == ["aircraft=A320", "aircraft=A333", "aircraft=B738", "aircraft=B77W"]
    lines = {line.split()[0]: line.split() for line in out.splitlines()[3:]}
    for code in ("A320", "A333", "B738", "B77W"):
        points, fuel, failed, lift_to_drag = lines[code][1:]
        assert int(points) == 20000 and int(failed) == 0
        assert 14 < float(lift_to_drag) < 23  # cruise L/D of these types
