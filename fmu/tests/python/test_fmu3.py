"""The FMI 3.0 Co-Simulation build (`build-fmu --fmi-version 3`): the same binary and
variable table behind the FMI 3.0 API. fmpy validates it and simulates it; every output
of a whole flight equals the FMI 2.0 build's to the last bit."""

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from test_fmu_simulation import FLIGHT, INITIAL_MASS, STEP, STOP


def test_fmpy_validates_the_fmi3_build(fmu3_path):
    assert validate_fmu(str(fmu3_path)) == []
    md = read_model_description(str(fmu3_path))
    assert md.fmiVersion == "3.0" and md.coSimulation is not None
    by_name = {v.name: v for v in md.modelVariables}
    assert by_name["time"].causality == "independent"
    assert by_name["aircraft"].type == "Enumeration"
    assert len(by_name["aircraft"].declaredType.items) == 67
    assert by_name["aircraft_type"].start == ""


def test_whole_flight_fmi3_equals_fmi2_bit_for_bit(fmu_path, fmu3_path):
    """The 660-step flight of test_fmu_simulation, with the aircraft Enumeration set
    (B738: an Int64 in FMI 3.0, an Integer in FMI 2.0): identical records."""
    md = read_model_description(str(fmu3_path))
    aircraft = next(v for v in md.modelVariables if v.name == "aircraft")
    b738 = next(int(i.value) for i in aircraft.declaredType.items if i.name == "B738")
    names = ["mass", "fuel_burned", "fuel_flow", "thrust", "overall_efficiency_in_service",
             "lift_to_drag", "true_airspeed", "envelope_status", "model_status", "flight_idle"]
    runs = [simulate_fmu(str(path), stop_time=STOP, output_interval=STEP, input=FLIGHT,
                         output=names,
                         start_values={"initial_mass": INITIAL_MASS, "aircraft": b738})
            for path in (fmu_path, fmu3_path)]
    assert len(runs[0]) == len(runs[1]) == int(STOP / STEP) + 1
    for name in ["time"] + names:
        np.testing.assert_array_equal(runs[1][name], runs[0][name], err_msg=name)
    assert 3000 < runs[1]["fuel_burned"][-1] < 8000


def test_fmi3_errors_name_fmi3_functions(fmu3_path, tmp_path):
    md = read_model_description(str(fmu3_path))
    V = {v.name: v.valueReference for v in md.modelVariables}
    messages = []

    def log(env, status, category, message):
        messages.append((status, message.decode()))

    unzipped = extract(str(fmu3_path), str(tmp_path))
    s = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
    s.instantiate(logMessage=log)
    try:
        s.enterInitializationMode(startTime=0.0)
        with pytest.raises(FMICallException):
            s.setFloat64([V["mach"]], [1.5])
        assert "fmi3SetFloat64: mach = 1.5 is invalid (allowed: 0.001 to 0.99)" in messages[-1][1]
        s.reset()
        with pytest.raises(FMICallException):
            s.setInt32([V["aircraft"]], [1])  # an Enumeration is an Int64 in FMI 3.0
        assert "fmi3SetInt64" in messages[-1][1]
        s.reset()
        s.setInt64([V["aircraft"]], [2])
        s.enterInitializationMode(startTime=0.0)
        assert s.getInt64([V["aircraft"]]) == [2]
        s.exitInitializationMode()
        s.doStep(0.0, 10.0)
        assert s.getFloat64([V["time"]]) == [10.0]
        burned = s.getFloat64([V["fuel_burned"]])[0]
        assert 0 < burned and abs(s.getFloat64([V["mass"]])[0] + burned - 65_000.0) < 1e-9
    finally:
        s.terminate()
        s.freeInstance()
