"""Whole flights simulated with fmpy.simulate_fmu, compared with the library's own mass
integration (fmu-reference: psmodel::integration::integrate_mass driven directly), mass
conservation, and the effect of every parameter."""

import math
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from fmu_helpers import input_values, run_reference, signal_table

SIGNALS = ["mach", "flight_level", "rate_of_climb", "true_airspeed_rate", "isa_deviation",
           "tailwind", "latitude"]

# A 110-minute flight: climb FL50 → FL330 in 20 min, cruise 60 min, descent to FL50 in
# 12 min (2 300 ft/min), 18 min level at FL50. Rates of climb are the flight-level
# changes over the segments (100 ft = 30.48 m), the true-airspeed rates roughly the
# speed changes. Repeated times are steps of the rates (fmpy: events).
CLIMB_ROC = 280 * 30.48 / 1200
DESCENT_ROC = -280 * 30.48 / 720
FLIGHT = signal_table([
    (0.0, 0.40, 50.0, CLIMB_ROC, 0.07, 5.0, 0.0, 52.0),
    (1200.0, 0.76, 330.0, CLIMB_ROC, 0.07, 5.0, 10.0, 50.0),
    (1200.0, 0.76, 330.0, 0.0, 0.0, 5.0, 10.0, 50.0),
    (4800.0, 0.76, 330.0, 0.0, 0.0, 8.0, 25.0, 44.0),
    (4800.0, 0.76, 330.0, DESCENT_ROC, -0.1, 8.0, 25.0, 44.0),
    (5520.0, 0.40, 50.0, DESCENT_ROC, -0.1, 5.0, 15.0, 42.0),
    (5520.0, 0.40, 50.0, 0.0, 0.0, 5.0, 15.0, 42.0),
    (6600.0, 0.40, 50.0, 0.0, 0.0, 5.0, 12.0, 42.0),
], SIGNALS)
STOP = 6600.0
STEP = 10.0
INITIAL_MASS = 70_000.0

OUTPUTS = ["mass", "fuel_burned", "fuel_flow", "thrust", "overall_efficiency_in_service",
           "lift_to_drag", "lift_coefficient", "drag_coefficient", "thrust_coefficient",
           "true_airspeed", "static_air_temperature", "flight_idle", "model_status",
           "envelope_status"]


@pytest.fixture(scope="module")
def flight(fmu_path):
    return simulate_fmu(str(fmu_path), stop_time=STOP, output_interval=STEP, input=FLIGHT,
                        start_values={"initial_mass": INITIAL_MASS})


def reference_spec(times, mode="hold", max_substep=60.0, **params):
    spec = {"aircraft_type": "A320", "initial_mass": INITIAL_MASS, "mode": mode,
            "max_substep": max_substep, "times": times,
            "inputs": input_values(FLIGHT, times)}
    spec.update(params)
    return spec


def test_whole_flight_equals_the_library_integration(flight, reference_exe):
    """Same inputs (fmpy's own interpolation at each communication point, held over the
    step), same RK4 sub-steps: the FMU must reproduce psmodel's integrate_mass to
    rounding. The only freedom is the order of the fuel-burned summation."""
    times = flight["time"]
    assert np.allclose(times, np.arange(0.0, STOP + STEP / 2, STEP), rtol=0, atol=1e-9)
    ref = run_reference(reference_exe, reference_spec(times))
    for name in OUTPUTS:
        got = flight[name].astype(float)
        if name in ("flight_idle", "model_status", "envelope_status"):
            np.testing.assert_array_equal(got, ref[name], err_msg=name)
        else:
            np.testing.assert_allclose(got, ref[name], rtol=1e-12, atol=1e-9, err_msg=name)
    # The flight exercises both branches: no idle in climb, cruise and the final level
    # segment, flight idle in the 12 m/s descent (with the one-row lag, rows 481–552
    # hold the descent's inputs).
    idle = flight["flight_idle"]
    assert not idle[: int(4800 / STEP) + 1].any()
    assert idle[int(4800 / STEP) + 1: int(5520 / STEP) + 1].all()
    assert not idle[int(5520 / STEP) + 1:].any()
    burned = flight["fuel_burned"][-1]
    # ~110 min of an A320 with a 20-min climb: 3.5–5 t of fuel.
    assert 3500.0 < burned < 5000.0, burned


def test_whole_flight_integration_is_converged(flight, reference_exe):
    """RK4 with one 10 s sub-step per communication step against 0.5 s sub-steps: the
    mass agrees to 1 g over the flight (RK4's error is O(h^4); the fuel flow varies on a
    time scale of minutes, except at the input steps, which the grid resolves)."""
    fine = run_reference(reference_exe, reference_spec(flight["time"], max_substep=0.5))
    assert np.max(np.abs(flight["mass"] - fine["mass"])) < 1e-3


def test_whole_flight_against_a_trajectory_computation(flight, reference_exe):
    """The same flight computed as a trajectory (inputs linear over each interval, outputs
    at each point with that point's inputs) differs only by the co-simulation lag: the
    FMU's row k+1 shows the inputs of row k."""
    times = flight["time"]
    traj = run_reference(reference_exe, reference_spec(times, mode="linear"))
    # Input-only outputs: FMU row k+1 is exactly the trajectory's row k.
    for name in ("true_airspeed", "static_air_temperature"):
        np.testing.assert_allclose(flight[name][1:], traj[name][:-1], rtol=1e-13, err_msg=name)
    # Fuel: holding inputs over 10 s steps (left Riemann sum of a fuel flow that changes by
    # < 1 kg/s per segment) against linear inputs: a few kg out of ~4 t.
    diff = abs(flight["fuel_burned"][-1] - traj["fuel_burned"][-1])
    assert diff < 10.0, diff
    assert diff / traj["fuel_burned"][-1] < 2e-3


# A flight in the ISA stratosphere (T constant above FL 361), so that at constant Mach
# the true airspeed is constant and `psmodel flight`'s smoothed dV/dt is zero, as the
# FMU's true_airspeed_rate input: climb FL362 → FL390 in 5 min, then 25 min of cruise,
# latitude 50° → 45°.
CLI_ROC = 28 * 30.48 / 300
CLI_FLIGHT = signal_table([
    (0.0, 0.78, 362.0, CLI_ROC, 50.0),
    (300.0, 0.78, 390.0, CLI_ROC, 50.0 - 5.0 * 300.0 / 1800.0),
    (300.0, 0.78, 390.0, 0.0, 50.0 - 5.0 * 300.0 / 1800.0),
    (1800.0, 0.78, 390.0, 0.0, 45.0),
], ["mach", "flight_level", "rate_of_climb", "latitude"])


def test_whole_flight_against_psmodel_flight(fmu_path, psmodel_exe, reference_exe, tmp_path):
    """The CLI's trajectory computation (issue 3: `psmodel flight`, inputs linear between
    rows, RK4) on the same 10 s record. It equals the reference's trajectory mode to
    rounding; the FMU differs from it only by holding the inputs over each step."""
    import csv
    import subprocess
    mass0 = 64_000.0
    fmu = simulate_fmu(str(fmu_path), stop_time=1800.0, output_interval=10.0,
                       input=CLI_FLIGHT, start_values={"initial_mass": mass0})
    times = fmu["time"]
    u = input_values(CLI_FLIGHT, times)
    record = tmp_path / "flight.csv"
    with open(record, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "flight_level", "mach", "rate_of_climb_m_s", "isa_deviation_k",
                    "latitude_deg"])
        for k, t in enumerate(times):
            w.writerow([repr(float(x)) for x in (t, u["flight_level"][k], u["mach"][k],
                                                 u["rate_of_climb"][k], 0.0,
                                                 u["latitude"][k])])
    out = tmp_path / "out.csv"
    subprocess.run([str(psmodel_exe), "flight", str(record), "--aircraft", "A320",
                    "--initial-mass-kg", repr(mass0), "-o", str(out)],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    # Output columns follow the input columns; take the last occurrence of each name.
    col = {name: i for i, name in enumerate(header)}
    assert len(rows) == len(times)
    assert all(r[col["status"]] == "ok" for r in rows)
    cli = {k: np.array([float(r[col[k]]) for r in rows])
           for k in ("mass_kg", "fuel_burned_kg", "fuel_flow_kg_s", "true_airspeed_m_s",
                     "thrust_n")}
    # The CLI's integration is the reference's trajectory mode (same integrate_mass).
    traj = run_reference(reference_exe, {"initial_mass": mass0, "mode": "linear",
                                         "times": times, "inputs": u})
    np.testing.assert_allclose(cli["mass_kg"], traj["mass"], rtol=1e-12)
    np.testing.assert_allclose(cli["fuel_flow_kg_s"], traj["fuel_flow"], rtol=1e-9)
    # FMU against the CLI: the lag (FMU row k+1 has the inputs of CLI row k) and the
    # held inputs (a few kg over ~1.2 t with the 5-min climb's 2.8 m/s held per 10 s).
    np.testing.assert_allclose(fmu["true_airspeed"][1:], cli["true_airspeed_m_s"][:-1],
                               rtol=1e-12)
    np.testing.assert_allclose(fmu["fuel_flow"][1:], cli["fuel_flow_kg_s"][:-1], rtol=5e-4)
    burned_fmu, burned_cli = fmu["fuel_burned"][-1], cli["fuel_burned_kg"][-1]
    assert 1000.0 < burned_cli < 1400.0
    assert abs(burned_fmu - burned_cli) / burned_cli < 2e-3, (burned_fmu, burned_cli)


def test_mass_conservation(fmu_path):
    """Constant cruise inputs for 2 h: mass + fuel burned = initial mass, and the fuel
    burned is the time integral of the fuel-flow output."""
    res = simulate_fmu(str(fmu_path), stop_time=7200.0, output_interval=60.0,
                       start_values={"initial_mass": 68_000.0, "mach": 0.78,
                                     "flight_level": 350.0})
    assert np.max(np.abs(res["mass"] + res["fuel_burned"] - 68_000.0)) < 1e-8
    assert np.all(np.diff(res["mass"]) < 0)
    integral = np.trapezoid(res["fuel_flow"], res["time"])
    # The fuel flow falls nearly linearly with the mass: the trapezoid rule's error
    # (h^2/12 · ∫ṁ'') is below 1e-6 of the total.
    assert abs(integral / res["fuel_burned"][-1] - 1.0) < 1e-6
    # A320 cruise, FL350, M0.78, 68 t: 0.62-0.75 kg/s → 4.5-5.4 t in 2 h.
    assert 4400.0 < res["fuel_burned"][-1] < 5400.0


def test_one_long_step_equals_many_short_ones(fmu_path):
    """canHandleVariableCommunicationStepSize: one 2-hour step (120 RK4 sub-steps of
    60 s) gives the same final mass as 720 steps of 10 s, and even 2 sub-steps of 1 h
    (max_substep = 3600 s) are within 10 g."""
    start = {"initial_mass": 68_000.0}
    short = simulate_fmu(str(fmu_path), stop_time=7200.0, output_interval=10.0,
                         start_values=start)
    one = simulate_fmu(str(fmu_path), stop_time=7200.0, output_interval=7200.0,
                       start_values=start)
    coarse = simulate_fmu(str(fmu_path), stop_time=7200.0, output_interval=7200.0,
                          start_values={**start, "max_substep": 3600.0})
    assert len(one) == 2
    assert abs(one["mass"][-1] - short["mass"][-1]) < 1e-6
    assert abs(coarse["mass"][-1] - short["mass"][-1]) < 1e-2


def first_point(fmu_path, **start_values):
    res = simulate_fmu(str(fmu_path), stop_time=1.0, output_interval=1.0,
                       start_values=start_values)
    return res[0]


def test_parameters_take_effect(fmu_path, reference_exe):
    base = first_point(fmu_path)
    # aircraft_type: the B738 point equals the library's B738 point.
    b738 = first_point(fmu_path, aircraft_type="B738")
    ref = run_reference(reference_exe, {"aircraft_type": "B738", "times": [0.0],
                                        "initial_mass": 65_000.0})
    assert b738["fuel_flow"] == pytest.approx(ref["fuel_flow"][0], rel=1e-12)
    assert abs(b738["fuel_flow"] / base["fuel_flow"] - 1) > 0.01
    # aircraft (the Enumeration) as a simulate_fmu start value: the same B738.
    codes = [line.split(",")[0] for line in
             (Path(__file__).resolve().parents[3] / "data" / "aircraft.csv").read_text()
             .splitlines() if line.strip() and not line.startswith("#")][1:]
    by_item = first_point(fmu_path, aircraft=codes.index("B738") + 1)
    assert by_item["fuel_flow"] == b738["fuel_flow"]
    # initial_mass: heavier needs more lift, more thrust, more fuel.
    heavy = first_point(fmu_path, initial_mass=75_000.0)
    assert heavy["mass"] == 75_000.0
    assert heavy["lift_coefficient"] / base["lift_coefficient"] == pytest.approx(75 / 65, rel=1e-12)
    assert heavy["fuel_flow"] > base["fuel_flow"] * 1.05
    # deterioration_factor: fuel flow ∝ 1/factor (to the ~0.4 % mass-loss term's share of
    # the change: 0.004 × 2.6 % ≈ 1e-4).
    new_engines = first_point(fmu_path, deterioration_factor=1.0)
    assert base["fuel_flow"] / new_engines["fuel_flow"] == pytest.approx(1 / 0.975, rel=3e-4)
    # lower_calorific_value: fuel flow ∝ 1/LCV (same tolerance argument).
    lcv = first_point(fmu_path, lower_calorific_value=42.0e6)
    assert lcv["fuel_flow"] / base["fuel_flow"] == pytest.approx(43.13 / 42.0, rel=3e-4)
    # flight_idle_floor: a slow descent (M0.3, FL140, 6.5 m/s) needs a little positive
    # thrust, whose Eq. (19) fuel flow is below flight idle: raised to idle with the floor
    # only.
    slow = {"mach": 0.3, "flight_level": 140.0, "rate_of_climb": -6.5}
    floor_on = first_point(fmu_path, **slow)
    floor_off = first_point(fmu_path, flight_idle_floor=False, **slow)
    assert floor_on["flight_idle"] and not floor_off["flight_idle"]
    assert floor_off["thrust"] > 0 and floor_on["thrust"] > 0
    assert floor_off["fuel_flow"] < floor_on["fuel_flow"]
    # Eq. (65) for the A320 (0.22 kg/s sea-level static idle) at FL140.
    assert floor_on["fuel_flow"] == pytest.approx(0.22 * (1 - 0.178 * 1.4 + 0.0085 * 1.4**2),
                                                  rel=1e-12)
    # constant_gravity: the latitude matters only when it is false.
    equator = first_point(fmu_path, latitude=0.0)
    pole = first_point(fmu_path, latitude=90.0)
    assert pole["lift_coefficient"] / equator["lift_coefficient"] == pytest.approx(1.0053, abs=5e-4)
    c_eq = first_point(fmu_path, latitude=0.0, constant_gravity=True)
    c_pole = first_point(fmu_path, latitude=90.0, constant_gravity=True)
    assert c_eq["lift_coefficient"] == c_pole["lift_coefficient"]
    # relaxed_limits: a heavy, high point violates the manoeuvre and service-ceiling
    # limits only without the 20 % relaxation.
    high = {"initial_mass": 77_000.0, "flight_level": 400.0, "mach": 0.78}
    strict = first_point(fmu_path, **high)
    relaxed = first_point(fmu_path, relaxed_limits=True, **high)
    assert strict["envelope_status"] != 0
    assert relaxed["envelope_status"] != strict["envelope_status"]
    assert relaxed["envelope_status"] & ~strict["envelope_status"] == 0


def test_temperature_input_chooses_the_temperature(fmu_path):
    isa_fl350 = 288.15 - 0.0065 * 350 * 30.48  # troposphere: FL350 = 10 668 m < 11 km
    dev = first_point(fmu_path, isa_deviation=10.0, air_temperature=230.0)
    assert dev["static_air_temperature"] == pytest.approx(isa_fl350 + 10.0, abs=1e-9)
    both = first_point(fmu_path, isa_deviation=10.0, air_temperature=230.0,
                       temperature_input=2)
    assert both["static_air_temperature"] == 230.0
    # Same Mach, warmer air: faster, so more fuel per second (same C_L).
    assert both["true_airspeed"] / dev["true_airspeed"] == pytest.approx(
        math.sqrt(230.0 / (isa_fl350 + 10.0)), rel=1e-12)
    assert both["lift_coefficient"] == pytest.approx(dev["lift_coefficient"], rel=1e-12)


def forward_slope_signals(times, columns):
    """A signal table for fmpy.simulate_fmu(set_input_derivatives=True) whose inputs are
    linear between the rows and whose derivative at each communication point is the
    slope of the interval *ahead*. fmpy at a table time t_k hands over the slope of
    [t_(k-1), t_k] (Input.interpolate takes the left interval), except after an event
    (a repeated time), where it takes the next one, and at the first table time, where
    it gives 0. So every row is doubled and a row 10 s before the start is added."""
    names = list(columns)
    rows = [(times[0] - 10.0, *(columns[n][0] for n in names))]
    for k, t in enumerate(times):
        row = (t, *(columns[n][k] for n in names))
        rows += [row, row]
    return signal_table(rows, names)


def test_whole_flight_with_input_derivatives_equals_psmodel_flight(fmu_path, psmodel_exe,
                                                                   tmp_path):
    """The whole flight of FLIGHT (climb with acceleration, cruise, flight-idle descent,
    level segment) as a 10-s record through `psmodel flight` (issue 3: states linear
    between rows, RK4 with integrate_mass) and through the FMU with the same rows as
    inputs and their slopes as input derivatives: then each fmi2DoStep integrates over
    exactly the CLI's interval with the same linear states, and row k of both is the
    point of row k (no lag). The FMU is given the CLI's own derived dV/dt: with
    --smoothing-s 0 the CLI takes it as the nearest-neighbour secant of its true
    airspeed column, recomputed here by the same formula; the rate of climb is a record
    column, so used as given. Tail wind is 0 (the CLI takes wind as vectors)."""
    import csv
    import subprocess
    times = np.arange(0.0, STOP + STEP / 2, STEP)
    u = input_values(FLIGHT, times)
    record = tmp_path / "flight.csv"
    with open(record, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "flight_level", "mach", "rate_of_climb_m_s", "isa_deviation_k",
                    "latitude_deg"])
        for k, t in enumerate(times):
            w.writerow([repr(float(x)) for x in (t, u["flight_level"][k], u["mach"][k],
                                                 u["rate_of_climb"][k], u["isa_deviation"][k],
                                                 u["latitude"][k])])
    out = tmp_path / "out.csv"
    subprocess.run([str(psmodel_exe), "flight", str(record), "--aircraft", "A320",
                    "--initial-mass-kg", repr(INITIAL_MASS), "--smoothing-s", "0",
                    "-o", str(out)], check=True, stdout=subprocess.DEVNULL)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    col = {name: i for i, name in enumerate(header)}  # last occurrence: the outputs
    assert len(rows) == len(times)
    # Every point computed (model flags may follow). A regular 10-s record has no gap
    # (`after_gap` needs an interval longer than the 0-s window, than 3 typical intervals
    # and than 1 s) and every row is spike-tested (the spike window is ±4.5 intervals).
    statuses = [r[col["status"]].split("|") for r in rows]
    assert all(s[0] == "ok" for s in statuses)
    assert not any("after_gap" in s or "spike_unchecked" in s for s in statuses)
    cli = {k: np.array([float(r[col[k]]) for r in rows])
           for k in ("mass_kg", "fuel_burned_kg", "fuel_flow_kg_s", "true_airspeed_m_s",
                     "thrust_n", "lift_coefficient", "drag_coefficient", "lift_to_drag",
                     "overall_efficiency_in_service", "rate_of_climb_m_s", "mach")}
    np.testing.assert_array_equal(cli["rate_of_climb_m_s"], u["rate_of_climb"])
    # The CLI's dV/dt (process.rs `secant`): central, one-sided at the ends.
    v = cli["true_airspeed_m_s"]
    dv = np.empty_like(v)
    dv[1:-1] = (v[2:] - v[:-2]) / (times[2:] - times[:-2])
    dv[0] = (v[1] - v[0]) / (times[1] - times[0])
    dv[-1] = (v[-1] - v[-2]) / (times[-1] - times[-2])
    columns = {"mach": u["mach"], "flight_level": u["flight_level"],
               "rate_of_climb": u["rate_of_climb"], "true_airspeed_rate": dv,
               "isa_deviation": u["isa_deviation"], "latitude": u["latitude"],
               # fmpy 0.3.32 keeps the derivatives in a buffer of 9 (Input.__init__):
               # with set_input_derivatives it needs exactly 9 Real inputs, so all are
               # given (air_temperature is not used: temperature_input = isa_deviation).
               "air_temperature": np.full_like(times, 288.15),
               "tailwind": np.zeros_like(times),
               "tailwind_rate": np.zeros_like(times)}
    fmu = simulate_fmu(str(fmu_path), stop_time=STOP, output_interval=STEP,
                       input=forward_slope_signals(times, columns),
                       set_input_derivatives=True,
                       start_values={"initial_mass": INITIAL_MASS})
    np.testing.assert_allclose(fmu["time"], times, rtol=0, atol=1e-9)
    # Same states (the CLI's Mach goes through TAS and back: 1 ulp), same RK4 steps: the
    # integrated mass agrees to rounding (measured: fuel burned identical, point outputs
    # within 6e-16); 1e-12 leaves room for a different summation order.
    np.testing.assert_allclose(fmu["mass"], cli["mass_kg"], rtol=1e-13)
    np.testing.assert_allclose(fmu["fuel_burned"], cli["fuel_burned_kg"], rtol=1e-12,
                               atol=1e-9)
    for f_name, c_name in (("fuel_flow", "fuel_flow_kg_s"), ("thrust", "thrust_n"),
                           ("true_airspeed", "true_airspeed_m_s"),
                           ("lift_coefficient", "lift_coefficient"),
                           ("drag_coefficient", "drag_coefficient"),
                           ("lift_to_drag", "lift_to_drag"),
                           ("overall_efficiency_in_service", "overall_efficiency_in_service")):
        np.testing.assert_allclose(fmu[f_name], cli[c_name], rtol=1e-12, err_msg=f_name)
    # The flight is the whole FLIGHT: flight idle in the descent, ~4 t burned.
    assert fmu["flight_idle"][int(4900 / STEP)] and not fmu["flight_idle"][int(4700 / STEP)]
    assert 3500.0 < cli["fuel_burned_kg"][-1] < 5000.0


def test_epoch_start_time(fmu_path):
    """startTime = 1.7e9 s (a Unix time, as masters replaying records use): fmpy's grid
    start + n·h is accepted within the FMU's few-ulp tolerance, and the fuel burned over
    10 min equals that of a run from 0 (the model does not depend on absolute time; the
    steps differ from 10 s by rounding of 1.7e9 + n·10, ~1e-7 s, hence 1e-8)."""
    start = {"initial_mass": 68_000.0}
    epoch = simulate_fmu(str(fmu_path), start_time=1.7e9, stop_time=1.7e9 + 600.0,
                         output_interval=10.0, start_values=start)
    zero = simulate_fmu(str(fmu_path), stop_time=600.0, output_interval=10.0,
                        start_values=start)
    assert len(epoch) == len(zero) == 61
    assert epoch["time"][-1] == 1.7e9 + 600.0
    assert epoch["fuel_burned"][-1] == pytest.approx(zero["fuel_burned"][-1], rel=1e-8)
