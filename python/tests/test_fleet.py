"""psmodel.fleet: many flights in one call (psm_fleet_run), equal to `psmodel fleet` and
to psmodel.flight flight by flight; on the interleaved sample (tests/data/fleet_sample.csv,
four aircraft) and on the real OpenSky records of tests/data/adsb."""

from __future__ import annotations

import subprocess

import numpy as np
import pandas as pd
import pytest

import psmodel


@pytest.fixture(scope="module")
def sample(repo) -> pd.DataFrame:
    return pd.read_csv(repo / "tests" / "data" / "fleet_sample.csv", dtype={"icao24": str})


def test_types_emissions_and_the_same_flight_as_psmodel_flight(sample):
    f = psmodel.fleet(sample, initial_mass_fraction=0.8, threads=1)
    assert list(f["icao24"]) == ["3c6444", "4ca7b3", "39856a", "400a1f"]
    assert list(f["status"]) == ["computed", "computed", "not_modelled", "unknown_type"]
    assert list(f["aircraft"]) == ["A320", "A20N", "", ""]
    assert list(f["type_resolution"]) == ["modelled", "synonym", "not_modelled", "unknown_type"]
    assert list(f["points"]) == [223] * 4
    computed = f[f["status"] == "computed"]
    # Emissions are fuel x the default indices, to the bit.
    assert (computed["co2_kg"] == 3.16 * computed["trip_fuel_kg"]).all()
    assert (computed["h2o_kg"] == 1.23 * computed["trip_fuel_kg"]).all()
    assert f.loc[2:, "trip_fuel_kg"].isna().all()
    assert "turboprop" in f.loc[2, "reason"]
    # The A320 alone through psmodel.flight at the same mass: the same trip fuel.
    rows = sample[sample["icao24"] == "3c6444"]
    mass = 0.8 * psmodel.Aircraft("A320").info()["mtom_kg"]
    _, summary = psmodel.flight(rows, "A320", mass)
    assert f.loc[0, "initial_mass_kg"] == mass
    assert f.loc[0, "trip_fuel_kg"] == summary["trip_fuel_kg"]
    assert f.loc[0, "points_computed"] == summary["points_computed"]


def test_any_thread_count_gives_the_same_frame(sample):
    one = psmodel.fleet(sample, threads=1)
    two = psmodel.fleet(sample, threads=2)
    pd.testing.assert_frame_equal(one, two)
    assert (one.loc[:1, "mass_source"] == "estimate").all()
    assert (
        (one.loc[:1, "initial_mass_kg"] > 55_000) & (one.loc[:1, "initial_mass_kg"] < 70_000)
    ).all()


def test_the_same_flights_as_the_cli(sample, cli, repo, tmp_path):
    out = tmp_path / "flights.csv"
    subprocess.run(
        [str(cli), "fleet", str(repo / "tests" / "data" / "fleet_sample.csv"), "-o", str(out)],
        check=True,
        capture_output=True,
    )
    expected = pd.read_csv(out, dtype={"icao24": str}, keep_default_na=False)
    got = psmodel.fleet(sample)
    assert list(got["status"]) == list(expected["status"])
    for column in ("trip_fuel_kg", "initial_mass_kg", "co2_kg"):
        want = pd.to_numeric(expected[column], errors="coerce").to_numpy()
        np.testing.assert_array_equal(got[column].to_numpy(), want)


def test_real_interleaved_records_split_at_their_ground_stops(repo):
    df = pd.read_csv(
        repo / "tests" / "data" / "adsb" / "paris_interleaved.csv.gz",
        dtype={"icao24": str, "callsign": str},
    )
    df = df.rename(
        columns={
            "altitude": "pressure_altitude_ft",
            "groundspeed": "groundspeed_kt",
            "track": "track_deg",
            "vertical_rate": "vertical_rate_ft_min",
        }
    )
    by_callsign = psmodel.fleet(df, initial_mass_fraction=0.8)
    assert len(by_callsign) == 6 and by_callsign["points"].sum() == 7040
    assert set(by_callsign.loc[by_callsign["icao24"] == "39cea8", "status"]) == {"unknown_type"}
    by_aircraft = psmodel.fleet(df, flight_id="icao24", initial_mass_fraction=0.8)
    ezy = by_aircraft[by_aircraft["icao24"] == "4400ec"]
    # One aircraft's record: its arrival, the turnaround, its departure: two flights.
    assert list(ezy["flight"]) == [1, 2]
    assert list(ezy["start_reason"]) == ["record_start", "ground_stop"]
    assert ezy["points"].sum() == 2502
    assert (ezy["trip_fuel_kg"] > 100).all()


def test_bad_arguments_are_named(sample):
    with pytest.raises(ValueError, match="flight_id: no column 'nope'"):
        psmodel.fleet(sample, flight_id="nope")
    with pytest.raises(ValueError, match="not both"):
        psmodel.fleet(sample, initial_mass_fraction=0.8, mass_column="x")
    with pytest.raises(psmodel.PsmError, match="options.load_factor = 2"):
        psmodel.fleet(sample, load_factor=2.0)
    with pytest.raises(psmodel.PsmError, match="initial_mass_fraction"):
        psmodel.fleet(sample, initial_mass_fraction=7.0)
