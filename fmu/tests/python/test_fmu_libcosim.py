"""The FMU in libcosim (DNV's co-simulation library, `libcosimpy` from PyPI), next to
fmpy: a whole flight (climb, cruise, descent, level) of 10-s steps with the aircraft and
mass as initial values, inputs set by an override manipulator before each step and
outputs read by a last-value observer, equal to the same run through fmpy's FMU2Slave
to the last bit.

libcosimpy 0.0.6 drops Enumeration variables from its model description (the 33
variables become 31; `integer_initial_value` on `aircraft` fails with "Variable with
value reference 31 and type integer not found"), so libcosim users choose the aircraft
with the `aircraft_type` String; the fmpy run uses the Enumeration, which also shows the
two paths give the same aircraft. A test below fails when libcosim starts passing
Enumerations, so that this can then be tested through libcosim too."""

import pytest

from fmu_helpers import initialise, open_slave, vrs

libcosim = pytest.importorskip("libcosimpy.CosimExecution")
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

STEP_S = 10.0
N_STEPS = 660  # 6600 s
INPUTS = ["mach", "flight_level", "rate_of_climb", "true_airspeed_rate", "isa_deviation",
          "latitude"]
OUTPUTS = ["mass", "fuel_burned", "fuel_flow", "thrust", "overall_efficiency_in_service",
           "lift_to_drag", "true_airspeed", "static_air_temperature"]


def inputs_at(t):
    """Climb FL50 → FL330 in 20 min, cruise to 80 min, descend to FL50 in 12 min, level."""
    climb = 280 * 30.48 / 1200
    if t < 1200:
        return [0.40 + 0.36 * t / 1200, 50 + 280 * t / 1200, climb, 0.07, 5.0, 52.0]
    if t < 4800:
        return [0.76, 330.0, 0.0, 0.0, 5.0 + 3.0 * (t - 1200) / 3600, 50.0]
    if t < 5520:
        s = (t - 4800) / 720
        return [0.76 - 0.36 * s, 330 - 280 * s, -280 * 30.48 / 720, -0.1, 8.0, 44.0]
    return [0.40, 50.0, 0.0, 0.0, 5.0, 42.0]


def aircraft_item(md, code):
    v = next(v for v in md.modelVariables if v.name == "aircraft")
    return next(int(i.value) for i in v.declaredType.items if i.name == code)


def run_fmpy(unzipped, md, item, mass):
    V = vrs(md)
    s = open_slave(unzipped, md)
    rows = []
    try:
        s.setInteger([V["aircraft"]], [item])
        s.setReal([V["initial_mass"]], [mass])
        initialise(s)
        for k in range(N_STEPS):
            t = k * STEP_S
            s.setReal([V[n] for n in INPUTS], inputs_at(t))
            s.doStep(t, STEP_S)
            rows.append(s.getReal([V[n] for n in OUTPUTS]))
    finally:
        s.terminate()
        s.freeInstance()
    return rows


def new_execution(fmu_path):
    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_step_size(step_size=int(STEP_S * 1e9))
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name="ps"))
    return execution, index


def run_libcosim(fmu_path, md, code, mass):
    V = vrs(md)
    execution, index = new_execution(fmu_path)
    assert execution.string_initial_value(index, V["aircraft_type"], code)
    assert execution.real_initial_value(index, V["initial_mass"], mass)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    manipulator = CosimManipulator.create_override()
    execution.add_manipulator(manipulator)
    rows = []
    for k in range(N_STEPS):
        manipulator.slave_real_values(index, [V[n] for n in INPUTS], inputs_at(k * STEP_S))
        assert execution.step()
        rows.append(observer.last_real_values(index, [V[n] for n in OUTPUTS]))
    execution.stop()
    return rows


def test_whole_flight_in_libcosim_equals_fmpy_bit_for_bit(fmu_path, unzipped, model_description):
    mass = 70_000.0
    cosim = run_libcosim(fmu_path, model_description, "B738", mass)
    direct = run_fmpy(unzipped, model_description, aircraft_item(model_description, "B738"),
                      mass)
    assert len(cosim) == len(direct) == N_STEPS
    for k, (a, b) in enumerate(zip(cosim, direct)):
        assert list(a) == list(b), (k, a, b)
    # A real flight was integrated: 1 h 50 min of a 70-t B738 at ~2.5 t/h in cruise and
    # more in the climb: 4–6 t.
    burned = direct[-1][OUTPUTS.index("fuel_burned")]
    assert 4000 < burned < 6000, burned
    # The aircraft reached the FMU: the A320 burns a different amount.
    a320 = run_libcosim(fmu_path, model_description, "A320", mass)
    assert abs(a320[-1][1] / burned - 1) > 0.01


def test_libcosim_does_not_pass_enumerations_yet(fmu_path, model_description):
    """Documents the tool's limitation (fmu/README.md): when this fails, libcosim has
    learnt Enumerations; then set `aircraft` through it in the test above."""
    V = vrs(model_description)
    execution, index = new_execution(fmu_path)
    names = {v.name.decode() for v in execution.slave_variables(index)}
    assert "aircraft_type" in names and "initial_mass" in names
    assert "aircraft" not in names and "temperature_input" not in names
    assert not execution.integer_initial_value(index, V["aircraft"], 1)
