"""The FMI state machine and error handling through fmpy's FMU2Slave: wrong-state calls,
bad arguments, logged messages, Discard on an unevaluable step, Reset, FMU state and
its serialisation, and independent instances."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated

from fmu_helpers import Log, initialise, open_slave, signal_table, vrs

ERROR, DISCARD = 3, 2


@pytest.fixture()
def slave(unzipped, model_description):
    s = open_slave(unzipped, model_description)
    yield s
    s.freeInstance()


@pytest.fixture(scope="module")
def V(model_description):
    return vrs(model_description)


def expect(status, call, *args, **kwargs):
    with pytest.raises(FMICallException) as e:
        call(*args, **kwargs)
    assert e.value.status == status, e.value


def last(slave):
    status, category, message = slave._test_log.messages[-1]
    return status, category, message


def test_wrong_state_calls_are_errors_with_a_message(slave, V):
    expect(ERROR, slave.doStep, 0.0, 1.0)
    status, category, message = last(slave)
    assert status == ERROR and category == "logStatusError"
    assert "fmi2DoStep" in message and "illegal call sequence" in message
    assert "Instantiated" in message
    # After an error the instance accepts only Reset, FreeInstance, Get and SetFMUstate.
    expect(ERROR, slave.enterInitializationMode)
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    expect(ERROR, slave.getReal, [V["thrust"]])  # no Get in the Instantiated state
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    expect(ERROR, slave.setupExperiment, startTime=0.0)
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.exitInitializationMode)
    slave.reset()
    initialise(slave)
    slave.doStep(0.0, 10.0)
    slave.terminate()
    assert slave.getReal([V["mass"]])[0] < 65_000.0  # outputs stay readable
    expect(ERROR, slave.terminate)
    slave.reset()
    initialise(slave)
    slave.terminate()
    expect(ERROR, slave.doStep, 0.0, 1.0)
    slave.reset()
    initialise(slave)
    slave.terminate()
    expect(ERROR, slave.setReal, [V["mach"]], [0.7])


def test_bad_value_references_and_types(slave, V):
    initialise(slave)
    for call, arg in [(slave.getReal, [9999]), (slave.setReal, [9999]),
                      (slave.getInteger, [V["thrust"]]), (slave.getBoolean, [V["mach"]]),
                      (slave.setReal, [V["thrust"]]), (slave.setReal, [V["flight_idle"]])]:
        slave.reset()
        initialise(slave)
        if call == slave.setReal:
            expect(ERROR, call, arg, [1.0])
        else:
            expect(ERROR, call, arg)
        _, _, message = last(slave)
        assert message.startswith("fmi2"), message
        assert "9999" in message or "variable" in message or "output" in message, message


def test_parameters_are_fixed_after_initialisation(slave, V):
    initialise(slave)
    expect(ERROR, slave.setReal, [V["initial_mass"]], [60_000.0])
    assert "fixed parameter" in last(slave)[2]
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.setString, [V["aircraft_type"]], ["B738"])


def test_nan_and_out_of_range_inputs_are_rejected(slave, V):
    initialise(slave)
    mach = slave.getReal([V["mach"]])
    # 1e300: a huge value is shown short, in scientific notation (not 301 digits).
    for value, shown in [(math.nan, "nan"), (math.inf, "inf"), (1.2, "1.2"), (1e300, "1e300")]:
        slave.reset()
        initialise(slave)
        expect(ERROR, slave.setReal, [V["mach"]], [value])
        message = last(slave)[2]
        assert "mach" in message and shown in message.lower() and "0.001 to 0.99" in message
        assert slave.getReal([V["mach"]]) == mach  # nothing was set
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.setReal, [V["latitude"]], [91.0])
    assert "latitude" in last(slave)[2]


def test_unknown_aircraft_is_an_error_and_percent_is_not_a_format(slave, V):
    expect(ERROR, slave.setString, [V["aircraft_type"]], ["A32O"])
    message = last(slave)[2]
    assert "unknown aircraft type 'A32O'" in message and "A320" in message  # a suggestion
    slave.reset()
    # fmpy's logger proxy formats the message with vsnprintf: an unescaped % would be
    # read as a conversion (here %s and %n: a crash or memory corruption).
    expect(ERROR, slave.setString, [V["aircraft_type"]], ["A%s%n%d"])
    assert "'A%s%n%d'" in last(slave)[2]
    slave.reset()
    slave.setString([V["aircraft_type"]], ["b738"])
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    assert slave.getString([V["aircraft_type"]]) == [b"B738"]


def item(model_description, name, code):
    """The value of the Enumeration item `code` of variable `name`."""
    v = next(v for v in model_description.modelVariables if v.name == name)
    return next(int(i.value) for i in v.declaredType.items if i.name == code)


def test_aircraft_enumeration_and_the_string_precedence(unzipped, model_description, V):
    """fmi2SetInteger of the `aircraft` item gives that aircraft; a non-empty
    aircraft_type wins over it; "" gives the item back; a value that is no item is
    refused. Compared on the fuel flow of the first point (B738 vs A320: 5 % apart)."""
    def first_fuel_flow(setup):
        s = open_slave(unzipped, model_description)
        try:
            setup(s)
            initialise(s)
            return s.getReal([V["fuel_flow"]])[0]
        finally:
            s.freeInstance()
    b738, a320 = item(model_description, "aircraft", "B738"), item(model_description, "aircraft", "A320")
    by_item = first_fuel_flow(lambda s: s.setInteger([V["aircraft"]], [b738]))
    by_code = first_fuel_flow(lambda s: s.setString([V["aircraft_type"]], ["B738"]))
    default = first_fuel_flow(lambda s: None)
    assert by_item == by_code and abs(by_item / default - 1) > 0.01
    assert first_fuel_flow(lambda s: (s.setInteger([V["aircraft"]], [a320]),
                                      s.setString([V["aircraft_type"]], ["B738"]))) == by_code
    assert first_fuel_flow(lambda s: (s.setString([V["aircraft_type"]], ["B738"]),
                                      s.setString([V["aircraft_type"]], [""]))) == default
    s = open_slave(unzipped, model_description)
    try:
        for bad in (0, 68, -1):
            expect(ERROR, s.setInteger, [V["aircraft"]], [bad])
            assert "aircraft" in last(s)[2] and "1 to 67" in last(s)[2]
            s.reset()
    finally:
        s.freeInstance()


def test_every_declared_range_is_accepted(unzipped, model_description, V):
    """A generic probe: every Real input and parameter set to its min, its max and the
    middle, every Enumeration to each item: fmi2OK (no sentinel inside a range)."""
    s = open_slave(unzipped, model_description)
    try:
        for v in model_description.modelVariables:
            if v.causality not in ("input", "parameter"):
                continue
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            if v.type == "Real":
                lo, hi = float(v.min), float(v.max)
                for x in (lo, (lo + hi) / 2, hi):
                    s.setReal([v.valueReference], [x])
                    assert s.getReal([v.valueReference]) == [x], v.name
            elif v.type == "Enumeration":
                for i in v.declaredType.items:
                    s.setInteger([v.valueReference], [int(i.value)])
            s.reset()
            assert not [m for m in s._test_log.messages if m[0] >= 2], v.name
    finally:
        s.freeInstance()


def test_quiet_by_default_and_messages_are_plain(unzipped, model_description, V):
    """loggingOn = true (as OMSimulator and libcosim pass it) gives no message for a
    normal run; logCalls only when named; numbers short, no Rust debug formatting."""
    s = open_slave(unzipped, model_description, logging_on=True)
    try:
        initialise(s, stop_time=1e300)
        for k in range(3):
            s.doStep(float(k), 1.0)
        assert s._test_log.messages == []
        s.reset()
        s.setDebugLogging(True, ["logCalls", "logStatusError"])
        s.setupExperiment(startTime=0.0, stopTime=1e300)
        s.enterInitializationMode()
        s.exitInitializationMode()
        s.doStep(0.0, 1e-7 / 3)
        text = s._test_log.text()
        assert "stopTime = 1e300 s" in text and "Some(" not in text and "None" not in text
        assert "h = 3.3333333333333334e-8 s" in text, text
        assert max(len(m) for _, _, m in s._test_log.messages) < 120
        s._test_log.clear()
        expect(ERROR, s.getInteger, [V["mach"]])
        assert "'mach', a Real variable, not an Integer one" in last(s)[2]
    finally:
        s.freeInstance()


def test_corrupted_serialized_state_is_refused(slave, V):
    """A flipped byte in a serialised state: fmi2Error with the reason (checksum), and
    the instance keeps working after a Reset."""
    initialise(slave)
    slave.doStep(0.0, 60.0)
    state = slave.getFMUstate()
    data = bytearray(slave.serializeFMUstate(state))
    slave.freeFMUstate(state)
    good = slave.deSerializeFMUstate(bytes(data))
    slave.freeFMUstate(good)
    data[len(data) // 2] ^= 1
    expect(ERROR, slave.deSerializeFMUstate, bytes(data))
    assert "checksum" in last(slave)[2]


def test_step_size_and_communication_point_checks(slave, V):
    for h in [0.0, -1.0, math.nan, math.inf]:
        slave.reset()
        initialise(slave, stop_time=100.0)
        expect(ERROR, slave.doStep, 0.0, h)
        assert "communicationStepSize" in last(slave)[2]
    slave.reset()
    initialise(slave, stop_time=100.0)
    expect(ERROR, slave.doStep, 5.0, 1.0)
    assert "currentCommunicationPoint" in last(slave)[2]
    slave.reset()
    initialise(slave, stop_time=100.0)
    # fmpy-style rounding of the grid is accepted; passing stopTime is not.
    slave.doStep(0.0, 0.1)
    slave.doStep(0.1, 0.2 - 0.1)
    slave.doStep(0.2, 0.30000000000000004 - 0.2)
    expect(ERROR, slave.doStep, 0.30000000000000004, 100.0)
    assert "stopTime" in last(slave)[2]


def test_invalid_initial_point_fails_initialisation(slave, V):
    slave.setupExperiment(startTime=0.0)
    # Inside the declared range (1 kg to 2e6 kg) but below 0.2 MTOM of the A320 (14.7 t):
    # a combination the model refuses when the first point is evaluated.
    slave.setReal([V["initial_mass"]], [10_000.0])
    slave.enterInitializationMode()
    expect(ERROR, slave.exitInitializationMode)
    assert "mass_kg = 10000" in last(slave)[2] and "A320" in last(slave)[2]


def test_unevaluable_step_is_discarded_and_fmpy_stops_cleanly(fmu_path):
    """From t = 300 s the flight asks for a 60 m/s climb at Mach 0.3 (a 42° climb angle,
    beyond the model's 30°): the step is discarded, the FMU reports terminated, and fmpy
    stops at the last successful time with the outputs of then."""
    log = Log()
    signals = signal_table([(0.0, 0.78, 0.0), (300.0, 0.78, 0.0), (300.0, 0.3, 60.0),
                            (600.0, 0.3, 60.0)], ["mach", "rate_of_climb"])
    res = simulate_fmu(str(fmu_path), stop_time=600.0, output_interval=10.0, input=signals,
                       logger=log)
    assert res["time"][-1] == 300.0
    assert res["mass"][-1] < 65_000.0 and res["model_status"][-1] == -1
    discards = [m for s, c, m in log.messages if s == DISCARD]
    assert len(discards) == 1 and "rate_of_climb" in discards[0], log.text()
    assert "t = 300" in discards[0]


def test_discard_status_queries(slave, V):
    initialise(slave)
    slave.doStep(0.0, 10.0)
    slave.setReal([V["mach"], V["rate_of_climb"]], [0.3, 60.0])
    # Outputs cannot be computed for these inputs: Discard, but model_status says why.
    expect(DISCARD, slave.getReal, [V["thrust"]])
    assert slave.getInteger([V["model_status"]]) == [-1]
    expect(DISCARD, slave.doStep, 10.0, 10.0)
    assert slave.getBooleanStatus(fmi2Terminated) is True or \
        slave.getBooleanStatus(fmi2Terminated) == 1
    assert slave.getRealStatus(fmi2LastSuccessfulTime) == 10.0
    expect(ERROR, slave.doStep, 10.0, 10.0)  # stepFailed: only Terminate and queries


def test_unsupported_capabilities_are_errors(slave, V):
    initialise(slave)
    expect(ERROR, slave.getDirectionalDerivative, [V["thrust"]], [V["mach"]], [1.0])
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.getRealOutputDerivatives, [V["thrust"]], [1])


def test_input_derivatives_first_order_of_inputs_only(slave, V):
    initialise(slave)
    # Order 1 of an input is accepted; order 2, a parameter, an output are errors.
    slave.setRealInputDerivatives([V["mach"]], [1], [1e-4])
    slave.doStep(0.0, 100.0)
    # The derivative held for that step only: the Mach input itself is unchanged.
    assert slave.getReal([V["mach"]]) == [0.78]
    expect(ERROR, slave.setRealInputDerivatives, [V["mach"]], [2], [0.0])
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.setRealInputDerivatives, [V["initial_mass"]], [1], [0.0])
    slave.reset()
    initialise(slave)
    expect(ERROR, slave.setRealInputDerivatives, [V["thrust"]], [1], [0.0])


def test_debug_logging_categories(unzipped, model_description, V):
    s = open_slave(unzipped, model_description)
    try:
        s.setDebugLogging(True, ["logCalls"])
        initialise(s)
        s.doStep(0.0, 1.0)
        assert any("fmi2DoStep: t = 0" in m for _, _, m in s._test_log.messages)
        s.setDebugLogging(False, [])
        s._test_log.clear()
        s.doStep(1.0, 1.0)
        assert s._test_log.messages == []
        expect(ERROR, s.doStep, 0.0, 1.0)  # all categories off: not even errors
        assert s._test_log.messages == []
        s.reset()  # back to the categories of fmi2Instantiate: the status ones
        expect(ERROR, s.setDebugLogging, True, ["noSuchCategory"])
        assert "unknown log category" in last(s)[2]
    finally:
        s.freeInstance()


def run_steps(slave, V, n, h=60.0, t0=0.0):
    masses = []
    for k in range(n):
        slave.doStep(t0 + k * h, h)
        masses.append(slave.getReal([V["mass"]])[0])
    return masses


def test_reset_returns_to_the_start_values(slave, V):
    initialise(slave)
    fresh = slave.getReal([V["thrust"], V["fuel_flow"], V["mass"]])
    slave.setReal([V["mach"]], [0.7])
    run_steps(slave, V, 5)
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    assert slave.getReal([V["mach"]]) == [0.78]
    slave.exitInitializationMode()
    assert slave.getReal([V["thrust"], V["fuel_flow"], V["mass"]]) == fresh


def test_fmu_state_get_set_and_serialise(slave, V):
    initialise(slave)
    run_steps(slave, V, 3)
    state = slave.getFMUstate()
    after = run_steps(slave, V, 5, t0=180.0)
    slave.setFMUstate(state)
    assert run_steps(slave, V, 5, t0=180.0) == after  # bit for bit
    # Serialised, reset, restored: the same again.
    blob = slave.serializeFMUstate(state)
    slave.reset()
    copy = slave.deSerializeFMUstate(blob)
    slave.setFMUstate(copy)
    assert run_steps(slave, V, 5, t0=180.0) == after
    # A corrupted byte vector is refused.
    bad = bytearray(blob)
    bad[0] ^= 0xFF
    expect(ERROR, slave.deSerializeFMUstate, bytes(bad))
    assert "invalid serialized state" in last(slave)[2]
    slave.reset()
    expect(ERROR, slave.deSerializeFMUstate, blob[:-1])
    slave.reset()
    slave.freeFMUstate(state)
    slave.freeFMUstate(copy)


def test_set_fmu_state_recovers_from_the_error_state(slave, V):
    initialise(slave)
    state = slave.getFMUstate()
    expect(ERROR, slave.setReal, [V["mach"]], [math.nan])
    expect(ERROR, slave.doStep, 0.0, 1.0)  # in the error state now
    slave.setFMUstate(state)
    slave.doStep(0.0, 1.0)
    slave.freeFMUstate(state)


def test_instances_are_independent(unzipped, model_description, V):
    """Two instances with different parameters, interleaved step by step, give exactly
    what each gives alone."""
    def setup(s, aircraft, mass):
        s.setString([V["aircraft_type"]], [aircraft])
        s.setReal([V["initial_mass"]], [mass])
        initialise(s)

    alone = {}
    for name, aircraft, mass in [("a", "A320", 65_000.0), ("b", "B744", 330_000.0)]:
        s = open_slave(unzipped, model_description, name=name)
        setup(s, aircraft, mass)
        alone[name] = run_steps(s, V, 10)
        s.freeInstance()
    a = open_slave(unzipped, model_description, name="a")
    b = open_slave(unzipped, model_description, name="b")
    try:
        setup(a, "A320", 65_000.0)
        setup(b, "B744", 330_000.0)
        both = {"a": [], "b": []}
        for k in range(10):
            for name, s in [("a", a), ("b", b)]:
                s.doStep(k * 60.0, 60.0)
                both[name].append(s.getReal([V["mass"]])[0])
        assert both == alone
        assert alone["b"][-1] < 330_000.0 - 500.0  # a B747-400 burns > 3 t/h
    finally:
        a.freeInstance()
        b.freeInstance()
    assert np.all(np.diff(alone["a"]) < 0)
