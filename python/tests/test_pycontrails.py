"""psmodel.pycontrails.PSFlight against pycontrails' own PSFlight on the same Flight.

Agreement is checked within the documented differences (python/README.md): on a clean
synthetic flight, where smoothing and cleaning change nothing in steady segments, the
remaining cruise difference is the mass-loss term of Eq. (13), which pycontrails omits:
its thrust exceeds psmodel's by V * mdot_f. On the real 1-Hz sample record, pycontrails'
forward differences of a 25-ft-quantised altitude make its climb rates noisy; psmodel
smooths and cleans, and the drop-in gives exactly psmodel.flight's numbers.
"""

from __future__ import annotations

import os
import warnings

import numpy as np
import pandas as pd
import pytest
from conftest import SAMPLE_FLIGHT

import psmodel

if os.environ.get("PSMODEL_TEST_ALL"):
    import pycontrails  # noqa: F401  (CI: a missing extra is a failure, not a skip)
else:
    pytest.importorskip("pycontrails")

from pycontrails import Fleet, Flight  # noqa: E402
from pycontrails.models.ps_model import PSFlight as PycontrailsPSFlight  # noqa: E402

from psmodel.pycontrails import PSFlight, PSModelFlight  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore::UserWarning", "ignore::RuntimeWarning")


def synthetic_flight(dt_s: float = 10.0) -> tuple:
    """Climb FL50-350 at 2000 ft/min, 1 h cruise at M0.78, descent at 1500 ft/min; ISA."""
    t = np.arange(0.0, 5700.0 + dt_s, dt_s)
    fl = np.interp(t, [0, 900, 4500, 5700], [50, 350, 350, 50])
    mach = np.interp(t, [0, 900, 4500, 5700], [0.45, 0.78, 0.78, 0.45])
    air = psmodel.evaluate(
        "A320",
        65000.0,
        mach=mach,
        flight_level=fl,
        columns=["air_temperature_k", "true_airspeed_m_s"],
    )
    data = pd.DataFrame(
        {
            "longitude": np.linspace(8.0, 20.0, len(t)),
            "latitude": np.full(len(t), 50.0),
            "altitude_ft": fl * 100.0,
            "time": pd.Timestamp("2024-05-14T06:00:00") + pd.to_timedelta(t, unit="s"),
            "air_temperature": air.air_temperature_k.to_numpy(),
            "true_airspeed": air.true_airspeed_m_s.to_numpy(),
        }
    )
    return data, t


@pytest.fixture(scope="module")
def clean_pair():
    data, t = synthetic_flight()
    fl = Flight(data, attrs={"aircraft_type": "A320", "takeoff_mass": 68000.0})
    return PycontrailsPSFlight().eval(fl.copy()), PSFlight().eval(fl.copy()), t


def test_the_drop_in_is_one_line_and_adds_psflights_fields(clean_pair):
    theirs, mine, _ = clean_pair
    assert PSFlight is PSModelFlight
    for field in ("fuel_flow", "thrust", "engine_efficiency", "aircraft_mass", "fuel_burn", "rocd"):
        assert field in mine and len(mine[field]) == len(theirs[field])
    for attr in ("total_fuel_burn", "n_engine", "wingspan", "max_mach", "max_altitude"):
        assert attr in mine.attrs
    assert mine.attrs["n_engine"] == theirs.attrs["n_engine"] == 2
    assert mine.attrs["total_fuel_burn"] == pytest.approx(np.nansum(mine["fuel_burn"]), rel=1e-12)


def test_cruise_differs_by_the_mass_loss_term_of_eq_13(clean_pair):
    theirs, mine, t = clean_pair
    cruise = (t > 960) & (t < 4440)  # steady: a smoothing window away from the corners
    f_mine, f_theirs = mine["thrust"][cruise], theirs["thrust"][cruise]
    v_mdot = mine["true_airspeed"][cruise] * mine["fuel_flow"][cruise]
    # Eq. (13): F = m g / (L/D) - V mdot_f; pycontrails has F = m g / (L/D) (~0.4 % more).
    assert np.all(np.abs((f_theirs - f_mine) - v_mdot) < 1e-3 * f_mine)
    assert np.all(np.abs(mine["fuel_flow"][cruise] / theirs["fuel_flow"][cruise] - 1) < 0.01)
    # Efficiency: pycontrails' eta/(1 + 0.025) is psmodel's eta * 1/1.025 at ~the same C_T.
    ratio = mine["engine_efficiency"][cruise] / theirs["engine_efficiency"][cruise]
    assert np.all(np.abs(ratio - 1) < 2e-3)
    assert np.all(
        np.abs(mine["aircraft_mass"][cruise] / theirs["aircraft_mass"][cruise] - 1) < 1e-3
    )


def test_whole_clean_flight_agrees_within_two_percent(clean_pair):
    theirs, mine, t = clean_pair
    # Climb and descent medians within 1 %; near the corners psmodel's 30-s window
    # spreads the change of climb rate, so single points differ more.
    for lo, hi in ((60, 840), (4560, 5640)):
        seg = (t > lo) & (t < hi)
        assert abs(np.median(mine["fuel_flow"][seg] / theirs["fuel_flow"][seg]) - 1) < 0.01
    total = mine.attrs["total_fuel_burn"] / theirs.attrs["total_fuel_burn"]
    assert abs(total - 1) < 0.02


def test_takeoff_mass_is_estimated_as_pycontrails_does():
    data, _ = synthetic_flight()
    theirs = PycontrailsPSFlight().eval(Flight(data, attrs={"aircraft_type": "A320"}))
    mine = PSFlight().eval(Flight(data, attrs={"aircraft_type": "A320"}))
    # Same payload and reserve rules, psmodel's fuel burn: within 1 % of pycontrails'.
    assert mine["aircraft_mass"][0] == pytest.approx(theirs["aircraft_mass"][0], rel=0.01)
    assert mine.attrs["payload"] == theirs.attrs["payload"]


def test_the_sample_record_equals_psmodel_flight():
    df = pd.read_csv(SAMPLE_FLIGHT)
    points, summary = psmodel.flight(df, "A320", 69000.0)
    time = pd.to_datetime(df.timestamp, utc=True).dt.tz_localize(None)
    data = pd.DataFrame(
        {
            "longitude": df.longitude_deg,
            "latitude": df.latitude_deg,
            "altitude_ft": df.pressure_altitude_ft,
            "time": time,
            "air_temperature": df.air_temperature_k,
            "true_airspeed": points.true_airspeed_m_s.to_numpy(),
        }
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fl = Flight(data, attrs={"aircraft_type": "A320", "takeoff_mass": 69000.0})
        mine = PSFlight(
            lower_calorific_value_j_kg=43.13e6,
            engine_deterioration_factor=0.025,
        ).eval(fl.copy())
        theirs = PycontrailsPSFlight().eval(fl.copy())
    # The drop-in is psmodel.flight on (time, FL, TAS, T) with pycontrails' deterioration.
    ref, ref_summary = psmodel.flight(
        pd.DataFrame(
            {
                "time_s": data.time.astype("datetime64[ns]").astype("int64") * 1e-9,
                "flight_level": df.pressure_altitude_ft / 100.0,
                "true_airspeed_m_s": data.true_airspeed,
                "air_temperature_k": df.air_temperature_k,
            }
        ),
        "A320",
        69000.0,
        deterioration_factor=1 / 1.025,
    )
    np.testing.assert_array_equal(mine["fuel_flow"], ref.fuel_flow_kg_s.to_numpy())
    np.testing.assert_array_equal(mine["aircraft_mass"], ref.mass_kg.to_numpy())
    assert mine.attrs["total_fuel_burn"] == ref_summary["trip_fuel_kg"]
    # pycontrails on the raw record burns more (noisy 1-s climb rates through the
    # convex engine map; the duplicate time and the spike evaluated, not bridged). The
    # size of the difference is documented in python/README.md; here only its sign and
    # that both are in the A320's range for a 1.9-h flight.
    assert 3500 < mine.attrs["total_fuel_burn"] < theirs.attrs["total_fuel_burn"] < 6000


def test_a_fleet_is_evaluated_flight_by_flight():
    data, _ = synthetic_flight()
    flights = [
        Flight(data, attrs={"aircraft_type": code, "takeoff_mass": mass, "flight_id": code})
        for code, mass in (("A320", 68000.0), ("B738", 70000.0))
    ]
    mine = PSFlight().eval(Fleet.from_seq(flights)).dataframe.groupby("flight_id").fuel_flow.mean()
    theirs = (
        PycontrailsPSFlight()
        .eval(Fleet.from_seq(flights))
        .dataframe.groupby("flight_id")
        .fuel_flow.mean()
    )
    assert list(mine.index) == ["A320", "B738"]
    np.testing.assert_allclose(mine, theirs, rtol=0.02)
