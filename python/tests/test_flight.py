"""psmodel.flight on the sample A320 flight equals `psmodel flight` (bit for bit), and
bad input is reported the same way."""

from __future__ import annotations

import gzip
import json
import subprocess

import numpy as np
import pandas as pd
import pytest
from conftest import REPO, SAMPLE_FLIGHT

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
    "overall_efficiency_in_service",
    "fuel_flow_kg_s",
    "mass_kg",
    "fuel_burned_kg",
)
ADSB = REPO / "tests" / "data" / "adsb" / "ezy_orly_turnaround.csv.gz"
# How the CLI's status text names what was wrong with a refused value (after the
# `field=value`), and the PsmBadDataContext each stands for.
CONTEXT_WORDS = (
    ("(allowed ", ("allowed", "range")),
    ("(repeats the previous point)", ("repeated",)),
    ("(previous point at ", ("before_previous",)),
    ("(next point at ", ("after_next",)),
    ("(local fit ", ("spike",)),
    ("(flight level ", ("burst",)),
)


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


def assert_statuses_equal(ref: pd.DataFrame, points: pd.DataFrame) -> None:
    """Every row's status columns say what the CLI's `status` text says: the kind, the
    LTO mode, the ground reason, the bad-data reason with its refused value and what
    it was compared with, the model flags and the interval bits; and the flight."""
    assert (points.flight.to_numpy() == ref.flight.astype(int).to_numpy()).all()
    flag_names = [(f, f.name.lower()) for f in psmodel.ModelFlag]
    for i, (text, row) in enumerate(zip(ref.status, points.itertuples(index=False))):
        first, *words = text.split("|")
        assert row.point_status == first, (i, text)
        mine = {name for f, name in flag_names if row.model_flags & f}
        for name in ("after_gap", "spike_unchecked", "long_interval", "mass_floor", "new_flight"):
            if getattr(row, name):
                mine.add(name)
        if first == "lto":
            mine.add(row.lto_mode)
        else:
            assert row.lto_mode == "", (i, text)
        if row.ground_reason:
            mine.add(row.ground_reason)
        if first == "bridged":
            reason, _, detail = words.pop(0).partition(":")
            assert row.bad_data == reason, (i, text)
            field, _, rest = detail.partition("=")
            value, _, context = rest.partition(" ")
            assert field and context, (i, text)
            if value == "missing":
                assert np.isnan(row.bad_data_value), (i, text)
            else:  # the CLI prints six significant digits
                assert row.bad_data_value == pytest.approx(float(value), rel=1e-5, abs=1e-9)
            kinds = [k for word, k in CONTEXT_WORDS if context.startswith(word)]
            assert len(kinds) == 1 and row.bad_data_context in kinds[0], (i, text)
        else:
            assert row.bad_data == "" and row.bad_data_context == "", (i, text)
            assert np.isnan(row.bad_data_value), (i, text)
        assert mine == set(words), (i, text)


def test_statuses_equal_the_cli(cli_run, py_run):
    ref, _ = cli_run
    points, _ = py_run
    assert_statuses_equal(ref, points)
    counts = points.point_status.value_counts()
    assert counts["bridged"] == 3 and counts["lto"] == 21 and counts["ground"] == 681
    # The take-off roll is Section 8's take-off mode (the LTO rows without --lto).
    assert set(points.lto_mode[points.point_status == "lto"]) == {"take_off"}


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
        "long_intervals",
        "points_at_mass_floor",
        "longest_interval_s",
        "cruise_mean_overall_efficiency_in_service",
        "cruise_mean_lift_to_drag",
        "cruise_mean_fuel_flow_kg_s",
        "lto_added_fuel_kg",
        "lto_added_time_s",
    ):
        assert summary[key] == ref[key], key
    for phase, values in ref["phases"].items():
        assert summary["phases"][phase] == values, phase
    assert {k: v for k, v in summary["bridged_by_reason"].items() if v} == ref["bridged_by_reason"]
    assert {k: v for k, v in summary["ground_by_reason"].items() if v} == ref["ground_by_reason"]
    assert summary["warnings"] == ref["warnings"]
    assert_flights_equal(ref["flights"], summary["flights"])
    # The mass balance: the phase fuels add up to the trip fuel, initial minus final.
    total = sum(p["fuel_kg"] for p in summary["phases"].values())
    assert total == pytest.approx(summary["trip_fuel_kg"], rel=1e-12)
    assert summary["trip_fuel_kg"] == summary["initial_mass_kg"] - summary["final_mass_kg"]


def assert_flights_equal(ref: list, mine: list) -> None:
    """The per-flight summaries equal the CLI's JSON `flights[]`, key by key."""
    assert len(mine) == len(ref) >= 1
    for expected, got in zip(ref, mine):
        for key, value in expected.items():
            if key == "phases":
                for phase, totals in value.items():
                    assert got["phases"][phase] == totals, (expected["flight"], phase)
                present = {p for p, t in got["phases"].items() if t["points"] or t["time_s"]}
                assert present <= set(value), present
            else:
                assert got[key] == value, (expected["flight"], key)


def run_cli(cli, record, tmp_path, *args):
    subprocess.run(
        [
            str(cli),
            "flight",
            str(record),
            *args,
            "-o",
            str(tmp_path / "points.csv"),
            "--summary-json",
            str(tmp_path / "summary.json"),
        ],
        check=True,
        capture_output=True,
    )
    points = pd.read_csv(tmp_path / "points.csv", dtype=str, keep_default_na=False)
    # A record with its own `mach` column has the model's second (`mach.1`).
    if "mach.1" in points.columns:
        points = points.rename(columns={"mach": "mach_input", "mach.1": "mach"})
    return points, json.loads((tmp_path / "summary.json").read_text())


def test_a_real_adsb_turnaround_equals_the_cli(cli, tmp_path):
    # An OpenSky record as traffic exports it (ISO times, ft, kt, ft/min, the onground
    # flag): two flights around a ground stop at Orly, with surface rows and garbage.
    plain = tmp_path / "record.csv"
    plain.write_bytes(gzip.decompress(ADSB.read_bytes()))
    mass = 0.8 * psmodel.Aircraft("A320").info()["mtom_kg"]
    ref, ref_summary = run_cli(
        cli, plain, tmp_path, "--aircraft", "A320", "--initial-mass-kg", repr(mass)
    )
    points, summary = psmodel.flight(pd.read_csv(ADSB), "A320", mass)
    assert len(points) == len(ref) > 2000
    # The CLI's model columns follow the record's own (its track, vertical_rate, ...).
    for name in ("fuel_flow_kg_s", "mass_kg", "fuel_burned_kg", "thrust_n", "true_airspeed_m_s"):
        expected = ref[name].map(lambda s: float(s) if s else np.nan)
        assert (bits(points[name]) == bits(expected)).all(), name
    assert (points.phase.astype(str).to_numpy() == ref.phase.to_numpy()).all()
    assert_statuses_equal(ref, points)
    # What this record exercises: two flights, the flag and the surface rows.
    assert summary["flights"][1]["start_reason"] == "ground_stop"
    assert points.new_flight.sum() == 1 and points.flight.max() == 2
    assert summary["ground_by_reason"]["on_ground_flag"] > 100
    for key, value in ref_summary.items():
        if key in ("flights", "phases", "bridged_by_reason", "ground_by_reason", "aircraft"):
            continue
        assert summary[key] == value or (value is None and np.isnan(summary[key])), key
    assert {k: v for k, v in summary["bridged_by_reason"].items() if v} == ref_summary[
        "bridged_by_reason"
    ]
    assert {k: v for k, v in summary["ground_by_reason"].items() if v} == ref_summary[
        "ground_by_reason"
    ]
    assert_flights_equal(ref_summary["flights"], summary["flights"])
    # Each flight's phases add up to its trip fuel, initial minus final mass.
    for f in summary["flights"]:
        total = sum(p["fuel_kg"] for p in f["phases"].values())
        assert total == pytest.approx(f["trip_fuel_kg"], rel=1e-12)
        assert f["trip_fuel_kg"] == f["initial_mass_kg"] - f["final_mass_kg"]


def test_lto_modes_long_intervals_and_the_mass_floor_equal_the_cli(cli, tmp_path):
    # The sample with --lto (take-off, climb-out and approach rows), a 400-s hole in
    # the cruise (a long interval) and a start at 0.31 MTOM, so that the mass reaches
    # the floor of 0.3 MTOM; the wind given as east/north components.
    df = pd.read_csv(SAMPLE_FLIGHT).drop(index=range(3000, 3400))
    theta = np.radians(df.pop("wind_direction_deg"))
    speed = df.pop("wind_speed_m_s")
    df["wind_u_m_s"] = -speed * np.sin(theta)
    df["wind_v_m_s"] = -speed * np.cos(theta)
    record = tmp_path / "record.csv"
    df.to_csv(record, index=False, float_format="%.17g")
    mass = 0.31 * psmodel.Aircraft("A320").info()["mtom_kg"]
    ref, ref_summary = run_cli(
        cli, record, tmp_path, "--aircraft", "A320", "--initial-mass-kg", repr(mass), "--lto"
    )
    points, summary = psmodel.flight(pd.read_csv(record), "A320", mass, lto=True)
    for name in NUMBERS:
        expected = ref[name].map(lambda s: float(s) if s else np.nan)
        assert (bits(points[name]) == bits(expected)).all(), name
    assert_statuses_equal(ref, points)
    assert set(points.lto_mode.astype(str)) == {"", "take_off", "climb_out", "approach"}
    assert points.long_interval.sum() == summary["long_intervals"] == ref_summary["long_intervals"]
    assert summary["long_intervals"] >= 1
    floor = summary["points_at_mass_floor"]
    assert points.mass_floor.sum() == floor == ref_summary["points_at_mass_floor"] > 0
    # Held at the floor: 0.3 MTOM, never below.
    floor_kg = 0.3 * psmodel.Aircraft("A320").info()["mtom_kg"]
    assert points.mass_kg.min() == pytest.approx(floor_kg, rel=1e-12)
    # The tail wind is used (speed/direction and components give the same to rounding).
    hole = pd.read_csv(SAMPLE_FLIGHT).drop(index=range(3000, 3400))
    polar, _ = psmodel.flight(hole, "A320", mass, lto=True)
    np.testing.assert_allclose(points.tailwind_m_s, polar.tailwind_m_s, atol=1e-9)
    assert np.nanmax(np.abs(polar.tailwind_m_s)) > 5.0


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
    with pytest.raises(ValueError, match="wind_u_m_s and wind_v_m_s"):
        psmodel.flight(df.assign(wind_u_m_s=1.0), "A320", 69000.0)
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.flight(df, "A320", 1000.0)
    assert err.value.status == psmodel.Status.OUT_OF_RANGE
    assert "initial_mass_kg" in err.value.message
    with pytest.raises(TypeError, match="DataFrame"):
        psmodel.flight(df.to_numpy(), "A320", 69000.0)


def test_text_columns_of_any_string_dtype_read_as_the_cli_reads_them(py_run):
    """Numbers held as text (object, or pandas' string dtype, the default for text in
    pandas 3) give the same bits as float columns; an unreadable cell is that row's bad
    data, not an error for the call; a column of another non-numeric dtype is refused
    for the call, naming the column."""
    df = pd.read_csv(SAMPLE_FLIGHT)
    expected, _ = py_run
    for dtype in (object, pd.StringDtype(), "str"):
        text = df.assign(pressure_altitude_ft=df.pressure_altitude_ft.map(repr).astype(dtype))
        points, _ = psmodel.flight(text, aircraft="A320", initial_mass_kg=69000.0)
        assert (bits(points.fuel_flow_kg_s) == bits(expected.fuel_flow_kg_s)).all(), dtype
    text = df.assign(pressure_altitude_ft=df.pressure_altitude_ft.map(repr).astype("str"))
    text.loc[3000, "pressure_altitude_ft"] = "n/a"
    points, _ = psmodel.flight(text, aircraft="A320", initial_mass_kg=69000.0)
    assert points.point_status[3000] == "bridged"
    assert points.bad_data[3000] == "invalid_altitude"
    assert np.isfinite(points.fuel_flow_kg_s[2990])
    with pytest.raises(TypeError, match="pressure_altitude_ft"):
        psmodel.flight(df.assign(pressure_altitude_ft=True), "A320", 69000.0)


def test_a_record_with_more_flights_than_first_room_is_run_again_for_all():
    # Four 5-minute cruise pieces two days apart (an interval no flight has): four
    # flights in 124 rows, more than the room first given (1 + rows // 512), so the
    # call is repeated with room for all; each flight starts at the initial mass.
    piece = np.arange(31) * 10.0
    times = np.concatenate([piece + k * 2 * 86400.0 for k in range(4)])
    df = pd.DataFrame({"time_s": times, "flight_level": 350.0, "mach": 0.78})
    points, summary = psmodel.flight(df, "A320", 65000.0)
    flights = summary["flights"]
    assert [f["flight"] for f in flights] == [1, 2, 3, 4]
    assert [f["start_reason"] for f in flights] == ["record_start"] + ["long_interval"] * 3
    assert (points.flight.to_numpy() == np.repeat([1, 2, 3, 4], 31)).all()
    assert all(f["initial_mass_kg"] == 65000.0 for f in flights)
    # Identical pieces burn the same fuel: 300 s at an A320's cruise fuel flow.
    fuel = [f["trip_fuel_kg"] for f in flights]
    assert fuel == pytest.approx([fuel[0]] * 4, rel=1e-9)
    flow = points.fuel_flow_kg_s[points.flight == 1].mean()
    assert fuel[0] == pytest.approx(300.0 * flow, rel=0.02)
    assert summary["trip_fuel_kg"] == pytest.approx(sum(fuel), rel=1e-12)
