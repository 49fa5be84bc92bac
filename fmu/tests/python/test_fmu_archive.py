"""The FMU archive and its modelDescription.xml: validators, layout, and agreement
between the XML and what the binary serves."""

import ctypes
import math
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmu_helpers import Log, open_slave, vrs

REPO = Path(__file__).resolve().parents[3]

# The 34 functions of FMI 2.0 Co-Simulation (common + CS API), from the standard.
FMI2_CS_FUNCTIONS = """
fmi2GetTypesPlatform fmi2GetVersion fmi2SetDebugLogging fmi2Instantiate fmi2FreeInstance
fmi2SetupExperiment fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate
fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean fmi2GetString fmi2SetReal
fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate fmi2SetFMUstate
fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate fmi2DeSerializeFMUstate
fmi2GetDirectionalDerivative fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
fmi2GetBooleanStatus fmi2GetStringStatus
""".split()


def test_fmpy_validation_reports_no_problem(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_fmutool_check_reports_no_error(fmu_path):
    fmutool = Path(sys.executable).parent / "fmutool"
    run = subprocess.run([str(fmutool), "-input", str(fmu_path), "-check"],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert run.returncode == 0, run.stdout
    assert "No semantic error" in run.stdout, run.stdout
    assert "ERROR" not in run.stdout, run.stdout


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        infos = {i.filename: i for i in z.infolist()}
        files = {n for n in infos if not n.endswith("/")}
        assert files == {"modelDescription.xml", "binaries/linux64/PollSchumann.so",
                         "documentation/index.html"}
        for name, info in infos.items():
            assert "\\" not in name and not name.startswith(("/", "."))
            assert info.compress_type in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED)
            assert info.extract_version <= 20
            assert info.flag_bits & 0x1 == 0  # not encrypted
        assert z.testzip() is None
        html = z.read("documentation/index.html").decode()
        xml = z.read("modelDescription.xml").decode()
    assert xml.startswith('<?xml version="1.0" encoding="UTF-8"?>')
    assert "doi:10.1017/aer.2024.141" in html


def test_documentation_lists_every_variable(fmu_path, model_description):
    with zipfile.ZipFile(fmu_path) as z:
        html = z.read("documentation/index.html").decode()
    for v in model_description.modelVariables:
        assert f"<code>{v.name}</code>" in html, v.name
    assert model_description.guid in html


def test_interface_names_are_the_documented_ones(model_description):
    by_name = {v.name: v for v in model_description.modelVariables}
    parameters = {"aircraft", "aircraft_type", "temperature_input", "initial_mass",
                  "deterioration_factor", "flight_idle_floor", "constant_gravity"}
    inputs = {"mach", "flight_level", "isa_deviation", "air_temperature", "rate_of_climb",
              "true_airspeed_rate", "tailwind", "latitude"}
    outputs = {"thrust", "overall_efficiency_in_service", "fuel_flow", "mass", "fuel_burned",
               "lift_to_drag", "lift_coefficient", "drag_coefficient", "thrust_coefficient",
               "true_airspeed", "flight_idle", "envelope_status", "model_status"}
    for names, causality in [(parameters, "parameter"), (inputs, "input"), (outputs, "output")]:
        for n in names:
            assert by_name[n].causality == causality, n
    assert by_name["aircraft_type"].type == "String"
    assert by_name["aircraft_type"].start == ""
    assert by_name["aircraft"].type == "Enumeration"
    assert by_name["temperature_input"].type == "Enumeration"
    assert by_name["flight_idle"].type == "Boolean"
    assert by_name["envelope_status"].type == "Integer"
    assert by_name["model_status"].type == "Integer"
    units = {"thrust": "N", "fuel_flow": "kg/s", "mass": "kg", "initial_mass": "kg",
             "rate_of_climb": "m/s", "true_airspeed_rate": "m/s2", "tailwind": "m/s",
             "latitude": "deg", "isa_deviation": "K", "air_temperature": "K",
             "true_airspeed": "m/s", "fuel_burned": "kg"}
    for n, u in units.items():
        assert by_name[n].unit == u, n
    cs = model_description.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canInterpolateInputs and not cs.providesDirectionalDerivative
    assert model_description.modelExchange is None


def test_aircraft_enumeration_is_the_database(model_description):
    """One item per row of data/aircraft.csv (the source of truth), in its order, values
    1, 2, …; the start is the A320; every declared range holds its start value."""
    rows = [line.split(",")[0] for line in
            (REPO / "data" / "aircraft.csv").read_text().splitlines()
            if line.strip() and not line.startswith("#")][1:]
    by_name = {v.name: v for v in model_description.modelVariables}
    aircraft = by_name["aircraft"]
    items = aircraft.declaredType.items
    assert [i.name for i in items] == rows and len(rows) == 67
    assert [int(i.value) for i in items] == list(range(1, 68))
    assert all(i.description.startswith(i.name) for i in items)
    assert int(aircraft.start) == rows.index("A320") + 1
    temperature = by_name["temperature_input"].declaredType.items
    assert [(i.name, int(i.value)) for i in temperature] == [("isa_deviation", 1),
                                                              ("air_temperature", 2)]
    for v in model_description.modelVariables:
        if v.type == "Real" and v.start is not None and v.min is not None:
            assert float(v.min) <= float(v.start) <= float(v.max), v.name


def test_model_structure_dependencies(model_description):
    """mass and fuel_burned are integrated, so no input feeds them through (empty
    dependencies among the Outputs); at the start time mass = initial_mass (kind
    constant) and fuel_burned = 0; every other output depends on all knowns."""
    def deps(unknowns):
        return {u.variable.name: (None if u.dependencies is None
                                  else [v.name for v in u.dependencies], u.dependenciesKind)
                for u in unknowns}
    out = deps(model_description.outputs)
    init = deps(model_description.initialUnknowns)
    assert out.pop("mass") == ([], []) and out.pop("fuel_burned") == ([], [])
    assert init.pop("mass") == (["initial_mass"], ["constant"])
    assert init.pop("fuel_burned") == ([], [])
    assert "thrust" in out and all(d == (None, None) for d in out.values())
    assert all(d == (None, None) for d in init.values())


def test_binary_exports_all_34_functions(unzipped):
    lib = ctypes.CDLL(str(unzipped / "binaries" / "linux64" / "PollSchumann.so"))
    missing = [f for f in FMI2_CS_FUNCTIONS if not hasattr(lib, f)]
    assert missing == []
    assert len(FMI2_CS_FUNCTIONS) == 34
    lib.fmi2GetVersion.restype = ctypes.c_char_p
    lib.fmi2GetTypesPlatform.restype = ctypes.c_char_p
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"


def test_binary_exports_nothing_else(unzipped):
    """Only the FMI functions are visible (the core has no C API since the workspace
    split): the 34 of FMI 2.0 CS, and the fmi3* functions of the FMI 3.0 build, which
    the same binary carries (every function of FMI 3.0, as fmpy binds them all)."""
    import shutil
    nm = shutil.which("nm")
    if nm is None:
        pytest.skip("nm (binutils) not found")
    out = subprocess.run([nm, "-D", "--defined-only",
                          str(unzipped / "binaries" / "linux64" / "PollSchumann.so")],
                         check=True, stdout=subprocess.PIPE, text=True).stdout
    exported = sorted(line.split()[-1] for line in out.splitlines() if line.strip())
    assert [f for f in exported if f.startswith("fmi2")] == sorted(FMI2_CS_FUNCTIONS)
    others = [f for f in exported if not f.startswith("fmi2")]
    assert others and all(f.startswith("fmi3") for f in others), others
    assert {"fmi3InstantiateCoSimulation", "fmi3DoStep", "fmi3GetFloat64",
            "fmi3SetInt64", "fmi3DeserializeFMUState"} <= set(others)


def test_binary_serves_the_start_values_of_the_xml(unzipped, model_description):
    """Every variable of modelDescription.xml is served by the binary under its value
    reference and type, with the XML's start value (the one table behind both)."""
    md = model_description
    slave = open_slave(unzipped, md)
    try:
        slave.setupExperiment(startTime=0.0)
        slave.enterInitializationMode()
        for v in md.modelVariables:
            get = {"Real": slave.getReal, "Integer": slave.getInteger,
                   "Enumeration": slave.getInteger, "Boolean": slave.getBoolean,
                   "String": slave.getString}[v.type]
            (value,) = get([v.valueReference])
            if v.start is None:
                assert v.causality == "output", v.name
                if v.type == "Real":
                    assert math.isfinite(value), v.name
                continue
            if v.type == "Real":
                assert value == float(v.start), v.name
            elif v.type == "Boolean":
                assert value == (v.start in ("true", True, "1")), v.name
            elif v.type == "String":
                assert value.decode() == v.start, v.name
            elif v.type == "Enumeration":
                assert value == int(v.start), v.name
        # Before initialisation ends the mass output is the initial mass.
        by = vrs(md)
        assert slave.getReal([by["mass"]]) == [float(
            next(v.start for v in md.modelVariables if v.name == "initial_mass"))]
        # The next value reference after the table's last one is unknown to the binary.
        beyond = max(v.valueReference for v in md.modelVariables) + 1
        with pytest.raises(FMICallException):
            slave.getReal([beyond])
        assert "unknown value reference" in slave._test_log.text()
    finally:
        slave.freeInstance()


def test_wrong_guid_is_refused_with_a_message(unzipped, model_description):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        open_slave(unzipped, model_description, log=log,
                   guid="{00000000-0000-0000-0000-000000000000}")
    assert "GUID" in log.text()
    assert log.messages[0][0] == 3  # fmi2Error
