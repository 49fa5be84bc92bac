"""psmodel.evaluate: the batch call's values against the single-point C call and the
CLI (bit for bit), per-row statuses, and the errors of a bad call."""

from __future__ import annotations

import ctypes
import io
import subprocess

import numpy as np
import pandas as pd
import pytest

import psmodel
from psmodel import _capi
from psmodel._arrays import KNOT_M_S, column

# Shared cases: A320 and B738 climb, cruise, descent, high and low; group "isa" has no
# temperature and latitude (ISA, constant g), group "met" has both in every row.
CASES = pd.DataFrame(
    {
        "aircraft": ["A320"] * 6 + ["B738"] * 6,
        "group": ["isa"] * 3 + ["met"] * 3 + ["isa"] * 3 + ["met"] * 3,
        "mass_kg": [
            65000,
            72000,
            58000,
            61000,
            70000,
            64000,
            70000,
            62000,
            55000,
            74000,
            60000,
            68000,
        ],
        "mach": [0.78, 0.74, 0.70, 0.45, 0.60, 0.78, 0.785, 0.62, 0.72, 0.79, 0.50, 0.76],
        "flight_level": [350, 330, 250, 100, 180, 390, 370, 150, 300, 410, 120, 340],
        "air_temperature_k": [np.nan] * 3
        + [280.0, 250.5, 205.0]
        + [np.nan] * 3
        + [270.0, 265.0, 222.0],
        "rate_of_climb_m_s": [0.0, 5.0, -8.0, 10.0, 12.5, 0.0, 0.0, -12.0, 2.0, 1.0, 9.0, -4.0],
        "tas_rate_m_s2": [0.0, 0.2, -0.1, 0.5, 0.0, 0.0, -0.05, 0.0, 0.3, 0.0, 0.4, -0.2],
        "latitude_deg": [np.nan] * 3 + [50.0, 10.0, 45.0] + [np.nan] * 3 + [60.0, -35.0, 0.0],
    }
)
_AIRCRAFT = {}


def handle(code):
    if code not in _AIRCRAFT:
        _AIRCRAFT[code] = psmodel.Aircraft(code)
    return _AIRCRAFT[code]


def c_point(
    code,
    mass_kg,
    mach,
    flight_level,
    air_temperature_k=np.nan,
    rate_of_climb_m_s=0.0,
    tas_rate_m_s2=0.0,
    latitude_deg=np.nan,
    options=None,
):
    """One point through psm_point_evaluate (the C single-point call): (status, result)."""
    state = _capi.lib.psm_flight_state_steady(mass_kg, mach, flight_level)
    if not np.isnan(air_temperature_k):
        state.temperature_kind = _capi.PSM_TEMPERATURE_KIND_STATIC_AIR_TEMPERATURE
        state.air_temperature_k = air_temperature_k
    state.rate_of_climb_m_s = rate_of_climb_m_s
    state.true_airspeed_rate_m_s2 = tas_rate_m_s2
    if not np.isnan(latitude_deg):
        state.has_latitude = 1
        state.latitude_deg = latitude_deg
    opts = options if options is not None else _capi.lib.psm_options_default()
    result = _capi.PsmPointResult()
    status = _capi.lib.psm_point_evaluate(
        handle(code)._handle, ctypes.byref(state), ctypes.byref(opts), ctypes.byref(result)
    )
    return status, result


def evaluate_group(cases, **kw):
    """psmodel.evaluate on cases of one aircraft and one group."""
    (code,), (group,) = cases.aircraft.unique(), cases.group.unique()
    extra = {}
    if group == "met":
        extra = {"air_temperature_k": cases.air_temperature_k, "latitude_deg": cases.latitude_deg}
    return psmodel.evaluate(
        code,
        cases.mass_kg,
        mach=cases.mach,
        flight_level=cases.flight_level,
        rate_of_climb_m_s=cases.rate_of_climb_m_s,
        tas_rate_m_s2=cases.tas_rate_m_s2,
        **extra,
        **kw,
    )


def bits(x):
    return np.asarray(x, dtype=np.float64).view(np.uint64)


def test_a320_cruise_is_physical():
    # The C example's envelope for this point (examples_c/point.c): 2.2-2.7 t/h, L/D 15-19.
    r = psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0, columns="all")
    assert r.status.tolist() == [0]
    assert 2200 < r.fuel_flow_kg_s[0] * 3600 < 2700
    assert 15 < r.lift_to_drag[0] < 19
    # Eq. (19), independently: mdot_f = F V / (eta_o LCV), to rounding.
    expected = r.thrust_n * r.true_airspeed_m_s / (r.overall_efficiency_in_service * 43.13e6)
    np.testing.assert_allclose(r.fuel_flow_kg_s, expected, rtol=1e-12)
    # Eq. (16): C_L = 2 m g / (gamma p M^2 S), level flight, g = 9.80665.
    s = psmodel.Aircraft("A320").info()["wing_area_m2"]
    cl = 2 * 65000 * 9.80665 / (1.4 * r.static_pressure_pa * 0.78**2 * s)
    np.testing.assert_allclose(r.lift_coefficient, cl, rtol=1e-12)


@pytest.mark.parametrize(
    "key", [("A320", "isa"), ("A320", "met"), ("B738", "isa"), ("B738", "met")]
)
def test_batch_equals_the_single_point_c_call_bit_for_bit(key):
    cases = CASES[(CASES.aircraft == key[0]) & (CASES.group == key[1])]
    r = evaluate_group(cases, columns="all", limits=True)
    assert list(r.index) == list(cases.index)  # a Series' index is kept
    for i, row in enumerate(cases.itertuples()):
        status, ref = c_point(
            row.aircraft,
            row.mass_kg,
            row.mach,
            row.flight_level,
            row.air_temperature_k,
            row.rate_of_climb_m_s,
            row.tas_rate_m_s2,
            row.latitude_deg,
        )
        assert status == 0 and r.status.iloc[i] == 0
        for name in psmodel.ALL_COLUMNS:
            mine, theirs = r[name].iloc[i], getattr(ref, name)
            if r[name].dtype.kind == "f":
                assert bits(mine) == bits(theirs), (name, i)
            else:
                assert mine == theirs, (name, i)


def test_batch_equals_the_cli_batch_bit_for_bit(cli, tmp_path):
    path = tmp_path / "in.csv"
    CASES.drop(columns="group").to_csv(path, index=False, na_rep="")
    out = subprocess.run(
        [str(cli), "batch", str(path)], capture_output=True, text=True, check=True
    ).stdout
    # Text to float as Python parses it: the CLI writes the shortest round-trip form.
    ref = pd.read_csv(io.StringIO(out), dtype=str, keep_default_na=False)
    assert (ref.status == "ok").all() and len(ref) == len(CASES)
    pairs = {
        "lift_coefficient": "lift_coefficient",
        "drag_coefficient": "drag_coefficient",
        "lift_to_drag": "lift_to_drag",
        "thrust_n": "thrust_n",
        "thrust_coefficient": "thrust_coefficient",
        "overall_efficiency_in_service": "overall_efficiency_in_service",
        "fuel_flow_kg_s": "fuel_flow_kg_s",
    }
    for _, cases in CASES.groupby(["aircraft", "group"]):
        r = evaluate_group(cases)
        expected = ref.loc[cases.index]
        for mine, theirs in pairs.items():
            assert (bits(r[mine]) == bits(expected[theirs].map(float))).all(), mine
        assert (
            (r.flight_idle == 1).to_numpy() == (expected.flight_idle == "true").to_numpy()
        ).all()


def test_a_bad_row_fails_alone_with_its_status():
    mach = np.array([0.78, np.nan, 0.78, 0.78, 1.5, 0.78])
    mass = np.array([65000, 65000, -1.0, 65000, 65000, 65000])
    climb = np.array([0.0, 0.0, 0.0, 150.0, 0.0, 0.0])  # 150 m/s at M0.78: > 30 deg
    r = psmodel.evaluate("A320", mass, mach=mach, flight_level=350.0, rate_of_climb_m_s=climb)
    out_of_range = psmodel.Status.OUT_OF_RANGE
    assert r.status.tolist() == [0, out_of_range, out_of_range, out_of_range, out_of_range, 0]
    bad = r.status != 0
    assert r.loc[bad, "fuel_flow_kg_s"].isna().all()
    assert (r.loc[bad, ["flight_idle", "model_flags"]] == 0).all().all()
    assert bits(r.fuel_flow_kg_s[0]) == bits(r.fuel_flow_kg_s[5])
    # The message names the first failed row, the field, the value and the range.
    assert "row 1" in r.attrs["first_error"] and "mach = NaN" in r.attrs["first_error"]
    good = psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0)
    assert bits(good.fuel_flow_kg_s[0]) == bits(r.fuel_flow_kg_s[0])
    assert good.attrs["first_error"] == ""


def test_float32_and_strided_inputs_give_the_float64_contiguous_values():
    rng = np.random.default_rng(1)
    mass = rng.uniform(55000, 75000, 64)
    mach = rng.uniform(0.6, 0.8, 64)
    fl = rng.uniform(250, 390, 64)
    ref = psmodel.evaluate("A320", mass, mach=mach, flight_level=fl, output="numpy")
    # float32 inputs are widened exactly: equal to float64 inputs holding the same values.
    m32, fl32 = mass.astype(np.float32), fl.astype(np.float32)
    r32 = psmodel.evaluate("A320", m32, mach=mach, flight_level=fl32, output="numpy")
    r64 = psmodel.evaluate(
        "A320",
        m32.astype(np.float64),
        mach=mach,
        flight_level=fl32.astype(np.float64),
        output="numpy",
    )
    assert (bits(r32["fuel_flow_kg_s"]) == bits(r64["fuel_flow_kg_s"])).all()
    # Strided views (every other element of a longer array, a column of a 2-D array).
    wide = np.repeat(mass, 2)
    table = np.ascontiguousarray(np.stack([mach, fl], axis=1))  # columns are strided
    assert not table[:, 0].flags.c_contiguous
    rs = psmodel.evaluate(
        "A320", wide[::2], mach=table[:, 0], flight_level=table[:, 1], output="numpy"
    )
    assert (bits(rs["fuel_flow_kg_s"]) == bits(ref["fuel_flow_kg_s"])).all()
    # Integer inputs.
    ri = psmodel.evaluate("A320", 65000, mach=0.78, flight_level=350)
    rf = psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0)
    assert bits(ri.fuel_flow_kg_s[0]) == bits(rf.fuel_flow_kg_s[0])


def test_float64_contiguous_inputs_are_not_copied():
    a = np.linspace(1.0, 2.0, 10)
    assert np.shares_memory(column(a, a.shape), a)
    assert column(a, a.shape).ctypes.data == a.ctypes.data
    assert not np.shares_memory(column(a.astype(np.float32), a.shape), a)
    s = pd.Series(a, copy=False)
    assert column(np.asarray(s), a.shape).ctypes.data == a.ctypes.data


def test_scalars_broadcast_and_numpy_output_keeps_the_shape():
    mach = np.array([0.70, 0.74, 0.78])
    fl = np.array([[300.0], [350.0]])  # (2, 1) x (3,) -> (2, 3)
    r = psmodel.evaluate("A320", 65000.0, mach=mach, flight_level=fl, output="numpy")
    assert r["fuel_flow_kg_s"].shape == (2, 3) and r["status"].shape == (2, 3)
    for i in range(2):
        for j in range(3):
            one = psmodel.evaluate("A320", 65000.0, mach=mach[j], flight_level=fl[i, 0])
            assert bits(one.fuel_flow_kg_s[0]) == bits(r["fuel_flow_kg_s"][i, j])
    with pytest.raises(ValueError, match="at most one dimension"):
        psmodel.evaluate("A320", 65000.0, mach=mach, flight_level=fl)
    empty = psmodel.evaluate("A320", np.empty(0), mach=0.78, flight_level=350.0)
    assert len(empty) == 0 and list(empty.columns)[-1] == "status"


def test_bad_calls_raise():
    with pytest.raises(ValueError, match="do not broadcast.*mass_kg \\(3,\\).*mach \\(2,\\)"):
        psmodel.evaluate("A320", np.ones(3), mach=np.ones(2), flight_level=350.0)
    with pytest.raises(TypeError, match="mach must hold real numbers.*<U4"):
        psmodel.evaluate("A320", 65000.0, mach=np.array(["0.78"]), flight_level=350.0)
    with pytest.raises(TypeError, match="bool"):
        psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=np.array([True]))
    with pytest.raises(TypeError, match="complex"):
        psmodel.evaluate("A320", 65000.0, mach=0.78 + 0j, flight_level=350.0)
    with pytest.raises(TypeError, match="object"):
        psmodel.evaluate("A320", [65000.0, None], mach=0.78, flight_level=350.0)
    with pytest.raises(ValueError, match="exactly one speed"):
        psmodel.evaluate("A320", 65000.0, flight_level=350.0)
    with pytest.raises(ValueError, match="exactly one speed"):
        psmodel.evaluate("A320", 65000.0, mach=0.78, true_airspeed_m_s=230.0, flight_level=350.0)
    with pytest.raises(ValueError, match="at most one of air_temperature_k"):
        psmodel.evaluate(
            "A320",
            65000.0,
            mach=0.78,
            flight_level=350.0,
            air_temperature_k=220.0,
            isa_deviation_k=5.0,
        )
    with pytest.raises(ValueError, match="unknown result column"):
        psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0, columns=["fuel"])
    with pytest.raises(TypeError, match="ICAO type code"):
        psmodel.evaluate(320, 65000.0, mach=0.78, flight_level=350.0)


def test_library_errors_carry_the_c_status_and_message():
    with pytest.raises(psmodel.UnknownAircraftError) as err:
        psmodel.evaluate("A32O", 65000.0, mach=0.78, flight_level=350.0)
    assert err.value.status == psmodel.Status.UNKNOWN_AIRCRAFT
    assert "A32O" in err.value.message and "A320" in err.value.message  # a suggestion
    assert isinstance(err.value, KeyError) and isinstance(err.value, psmodel.PsmError)
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.evaluate("A320", 65000.0, mach=0.78, flight_level=350.0, deterioration_factor=2.0)
    assert err.value.status == psmodel.Status.OUT_OF_RANGE
    assert "deterioration_factor" in err.value.message and "2" in err.value.message
    with pytest.raises(psmodel.PsmError) as err:
        psmodel.limits("A320", -5.0)
    assert err.value.status == psmodel.Status.OUT_OF_RANGE and "mass" in err.value.message


def test_model_options_are_those_of_the_c_call():
    options = _capi.lib.psm_options_default()
    options.deterioration_factor = 0.95
    options.lower_calorific_value_j_kg = 43.0e6
    options.flight_idle_floor = 0
    status, ref = c_point("A320", 60000.0, 0.70, 250.0, rate_of_climb_m_s=-10.0, options=options)
    assert status == 0
    r = psmodel.evaluate(
        "A320",
        60000.0,
        mach=0.70,
        flight_level=250.0,
        rate_of_climb_m_s=-10.0,
        deterioration_factor=0.95,
        lower_calorific_value_j_kg=43.0e6,
        flight_idle_floor=False,
    )
    assert bits(r.fuel_flow_kg_s[0]) == bits(ref.fuel_flow_kg_s)
    # 0.95 instead of 0.975 (Eq. 66) raises the fuel flow by 0.975/0.95 at the same eta map.
    d = psmodel.evaluate(
        "A320", 60000.0, mach=0.78, flight_level=350.0, deterioration_factor=0.95, columns="all"
    )
    n = psmodel.evaluate("A320", 60000.0, mach=0.78, flight_level=350.0, columns="all")
    np.testing.assert_allclose(d.fuel_flow_kg_s / n.fuel_flow_kg_s, 0.975 / 0.95, rtol=1e-3)


def test_airspeeds_in_knots_and_metres_per_second_agree():
    cas_kt = np.array([250.0, 280.0, 300.0])
    a = psmodel.evaluate(
        "A320", 65000.0, calibrated_airspeed_kt=cas_kt, flight_level=200.0, columns="all"
    )
    b = psmodel.evaluate(
        "A320",
        65000.0,
        calibrated_airspeed_m_s=cas_kt * (1852.0 / 3600.0),
        flight_level=200.0,
        columns="all",
    )
    assert (bits(a.fuel_flow_kg_s) == bits(b.fuel_flow_kg_s)).all()
    assert KNOT_M_S == 1852.0 / 3600.0
    # 250 kt CAS at FL100 is M0.4523 (examples_c/limits.c, Appendix B).
    c = psmodel.evaluate(
        "A320", 65000.0, calibrated_airspeed_kt=250.0, flight_level=100.0, columns=["mach"]
    )
    assert abs(c.mach[0] - 0.4523) < 5e-5
    t = psmodel.evaluate(
        "A320", 65000.0, true_airspeed_m_s=a.true_airspeed_m_s, flight_level=200.0, columns="all"
    )
    np.testing.assert_allclose(t.mach, a.mach, rtol=1e-13)


def test_limit_flags_and_the_envelope():
    # FL430 is above the A320's certified FL410 (Eq. 58): the cabin-pressure flag.
    r = psmodel.evaluate(
        "A320", 60000.0, mach=0.78, flight_level=np.array([350.0, 430.0]), limits=True
    )
    assert r.limit_flags[0] & psmodel.LimitFlag.CABIN_PRESSURE == 0
    assert r.limit_flags[1] & psmodel.LimitFlag.CABIN_PRESSURE
    env = psmodel.limits("A320", 65000.0)
    info = psmodel.Aircraft("A320").info()
    assert env["mach"] == info["m_do"] and env["cabin_pressure_flight_level"] == info["fl_mo"]
    assert env["design_optimum_mass_kg"] == pytest.approx(0.8 * info["mtom_kg"], rel=1e-12)
    # The aerodynamic ceiling lies above the service ceiling, both near FL400 at 65 t.
    assert 390 < env["service_ceiling_flight_level"] < env["aerodynamic_ceiling_flight_level"] < 420
    hot = psmodel.limits("A320", 65000.0, isa_deviation_k=20.0)
    assert hot["service_ceiling_flight_level"] < env["service_ceiling_flight_level"]


def test_flight_idle_is_eq_65():
    idle = psmodel.flight_idle_fuel_flow("A320", 0.0)
    assert idle == psmodel.Aircraft("A320").info()["flight_idle_fuel_flow_kg_s"]


def test_help_is_useful_alone():
    doc = psmodel.evaluate.__doc__
    for word in ("mass_kg", "flight_level", "mach", "status", "PsmError", "GIL", "copy"):
        assert word in doc
