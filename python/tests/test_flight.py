"""psmodel.flight on the sample A320 flight equals `psmodel flight` (bit for bit), and
bad input is reported the same way."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pandas as pd
import pytest
from conftest import SAMPLE_FLIGHT

import psmodel

# The model's numeric output columns of `psmodel flight -o` and of psmodel.flight.
NUMBERS = (
    "mach",
    "true_airspeed_m_s",
    "rate_of_climb_m_s",
    "lift_coefficient",
    "drag_coefficient",
    "lift_to_drag",
    "thrust_n",
    "overall_efficiency",
    "fuel_flow_kg_s",
    "mass_kg",
    "fuel_burned_kg",
)
LTO_MODES = {"take_off", "climb_out", "approach"}


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


@pytest.fixture(scope="module")
def cli_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run(
        [
            str(cli),
            "flight",
            str(SAMPLE_FLIGHT),
            "--aircraft",
            "A320",
            "--initial-mass-kg",
            "69000",
            "-o",
            str(out / "points.csv"),
            "--summary-json",
            str(out / "summary.json"),
        ],
        check=True,
        capture_output=True,
    )
    # As text: the CLI writes the shortest round-trip form, which float() reads exactly.
    points = pd.read_csv(out / "points.csv", dtype=str, keep_default_na=False)
    # The sample has its own `mach` column, so the model's is the second (`mach.1`).
    points = points.rename(columns={"mach": "mach_input", "mach.1": "mach"})
    return points, json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def py_run():
    return psmodel.flight(pd.read_csv(SAMPLE_FLIGHT), aircraft="A320", initial_mass_kg=69000.0)


def test_points_equal_the_cli_bit_for_bit(cli_run, py_run):
    ref, _ = cli_run
    points, _ = py_run
    assert len(points) == len(ref) == 6661
    for name in NUMBERS:
        expected = ref[name].map(lambda s: float(s) if s else np.nan)
        assert (bits(points[name]) == bits(expected)).all(), name
    assert (points.phase.astype(str).to_numpy() == ref.phase.to_numpy()).all()
    limits = points.limit_flags.map(
        lambda f: "|".join(x.name.lower() for x in psmodel.LimitFlag if f & x)
    )
    assert (limits.to_numpy() == ref.limits.to_numpy()).all()


def test_statuses_equal_the_cli(cli_run, py_run):
    ref, _ = cli_run
    points, _ = py_run
    for i, text in enumerate(ref.status):
        words = text.split("|")
        first = words[0]
        expected = set(words[1:])
        if first == "lto":
            expected -= LTO_MODES  # the C output has no LTO-mode column (the phase says it)
        if first == "bridged":
            reason = words[1].split(":")[0]
            assert points.bad_data.iloc[i] == reason
            expected = set()
        row = points.iloc[i]
        mine = {f.name.lower() for f in psmodel.ModelFlag if row.model_flags & f}
        if row.after_gap:
            mine.add("after_gap")
        if row.spike_unchecked:
            mine.add("spike_unchecked")
        assert row.point_status == first, (i, text)
        if first != "bridged":
            assert mine == expected, (i, text)
    counts = points.point_status.value_counts()
    assert counts["bridged"] == 3 and counts["lto"] == 21 and counts["ground"] == 681


def test_summary_equals_the_cli(cli_run, py_run):
    _, ref = cli_run
    _, summary = py_run
    for key in (
        "initial_mass_kg",
        "final_mass_kg",
        "trip_fuel_kg",
        "duration_s",
        "points",
        "points_bridged",
        "points_filtered",
        "points_computed",
        "points_lto",
        "points_ground",
        "points_outside_envelope",
        "points_spike_unchecked",
        "longest_interval_s",
        "cruise_mean_overall_efficiency",
        "cruise_mean_lift_to_drag",
        "cruise_mean_fuel_flow_kg_s",
        "lto_added_fuel_kg",
        "lto_added_time_s",
    ):
        assert summary[key] == ref[key], key
    for phase, values in ref["phases"].items():
        assert summary["phases"][phase] == values, phase
    assert {k: v for k, v in summary["bridged_by_reason"].items() if v} == ref["bridged_by_reason"]
    assert summary["warnings"] == ref["warnings"]
    # The mass balance: the phase fuels add up to the trip fuel, initial minus final.
    total = sum(p["fuel_kg"] for p in summary["phases"].values())
    assert total == pytest.approx(summary["trip_fuel_kg"], rel=1e-12)
    assert summary["trip_fuel_kg"] == summary["initial_mass_kg"] - summary["final_mass_kg"]


def test_the_options_reach_the_c_call(cli, tmp_path):
    df = pd.read_csv(SAMPLE_FLIGHT)
    points, summary = psmodel.flight(
        df, "A320", 69000.0, lto=True, smoothing_window_s=10.0, deterioration_factor=0.95
    )
    subprocess.run(
        [
            str(cli),
            "flight",
            str(SAMPLE_FLIGHT),
            "--aircraft",
            "A320",
            "--initial-mass-kg",
            "69000",
            "--lto",
            "--smoothing-s",
            "10",
            "--deterioration-factor",
            "0.95",
            "--summary-json",
            str(tmp_path / "s.json"),
        ],
        check=True,
        capture_output=True,
    )
    ref = json.loads((tmp_path / "s.json").read_text())
    assert summary["trip_fuel_kg"] == ref["trip_fuel_kg"]
    assert summary["points_lto"] == ref["points_lto"] > 21


def test_column_variants_and_bad_rows():
    df = pd.read_csv(SAMPLE_FLIGHT)
    base, _ = psmodel.flight(df, "A320", 69000.0)
    # datetime64 timestamps and feet, as a traffic/OpenSky frame has them.
    dt = df.assign(timestamp=pd.to_datetime(df.timestamp, utc=True))
    points, _ = psmodel.flight(dt, "A320", 69000.0)
    assert (bits(points.mass_kg) == bits(base.mass_kg)).all()
    t = pd.to_datetime(df.timestamp, utc=True)
    # Unix seconds as text in the timestamp column, as the CLI reads them.
    unix = df.assign(
        timestamp=((t - pd.Timestamp(0, tz="UTC")) // pd.Timedelta(1, "s")).astype(str)
    )
    points, _ = psmodel.flight(unix, "A320", 69000.0)
    assert (bits(points.mass_kg) == bits(base.mass_kg)).all()
    # time_s and flight_level give the same flight.
    alt = df.assign(
        time_s=(t - t.iloc[0]).dt.total_seconds(), flight_level=df.pressure_altitude_ft / 100.0
    )
    alt = alt.drop(columns=["timestamp", "pressure_altitude_ft"])
    points, summary = psmodel.flight(alt, "A320", 69000.0)
    np.testing.assert_allclose(points.fuel_flow_kg_s, base.fuel_flow_kg_s, rtol=1e-9)
    # A NaN altitude in one row is bridged and reported, the flight goes on.
    bad = alt.copy()
    bad.loc[3000, "flight_level"] = np.nan
    points, summary = psmodel.flight(bad, "A320", 69000.0)
    assert points.point_status[3000] == "bridged" and points.bad_data[3000] == "invalid_altitude"
    assert summary["bridged_by_reason"]["invalid_altitude"] == 1
    # The index of the input is kept.
    sub = df.iloc[100:2000]
    points, _ = psmodel.flight(sub, "A320", 69000.0)
    assert (points.index == sub.index).all()


def test_bad_flights_raise():
    df = pd.read_csv(SAMPLE_FLIGHT)
    with pytest.raises(ValueError, match="no speed column"):
        psmodel.flight(
            df.drop(columns=["mach", "calibrated_airspeed_kt", "groundspeed_kt"]), "A320", 69000.0
        )
    with pytest.raises(ValueError, match="no altitude column"):
        psmodel.flight(df.drop(columns=["pressure_altitude_ft"]), "A320", 69000.0)
    with pytest.raises(ValueError, match="wind_speed_m_s and wind_direction_deg"):
        psmodel.flight(df.drop(columns=["wind_direction_deg"]), "A320", 69000.0)
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.flight(df, "A320", 1000.0)
    assert err.value.status == psmodel.Status.OUT_OF_RANGE
    assert "initial_mass_kg" in err.value.message
    with pytest.raises(TypeError, match="DataFrame"):
        psmodel.flight(df.to_numpy(), "A320", 69000.0)
