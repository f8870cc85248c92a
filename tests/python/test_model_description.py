"""The FMU passes fmpy's validation, and its model description is the
interface of docs/interface.md, consistent with the binary."""

import pathlib
import re
import subprocess
import sys
import zipfile

import pytest
from fmpy.validation import validate_fmu

from conftest import LICENSE_FILES, OFFICIAL, require

# The contract of docs/interface.md: name -> (causality, unit, display unit).
CONTRACT = {
    **{f"motor_speed_cmd[{i}]": ("input", "rad/s", "rpm") for i in range(1, 7)},
    **{n: ("output", "m", None) for n in ("x", "y", "z")},
    **{n: ("output", "m/s", None) for n in ("vx", "vy", "vz")},
    **{n: ("output", "1", None) for n in ("q0", "q1", "q2", "q3")},
    **{n: ("output", "rad", "deg") for n in ("roll", "pitch", "yaw")},
    **{n: ("output", "rad/s", "deg/s") for n in ("p", "q", "r")},
    **{f"motor_speed[{i}]": ("output", "rad/s", "rpm") for i in range(1, 7)},
    "thrust": ("output", "N", None),
    **{n: ("output", "N.m", None) for n in ("torque_roll", "torque_pitch", "torque_yaw")},
    "mass": ("parameter", "kg", None),
    "g": ("parameter", "m/s2", None),
    "arm_length": ("parameter", "m", None),
    **{n: ("parameter", "kg.m2", None) for n in ("Jxx", "Jyy", "Jzz", "J_r")},
    **{n: ("parameter", "m", None) for n in ("x0", "y0", "z0")},
    **{n: ("parameter", "rad", "deg") for n in ("roll0", "pitch0", "yaw0")},
}

FMI_FUNCTIONS = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative SetRealInputDerivatives
GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus
GetStringStatus EnterEventMode NewDiscreteStates EnterContinuousTimeMode CompletedIntegratorStep SetTime
SetContinuousStates GetDerivatives GetEventIndicators GetContinuousStates GetNominalsOfContinuousStates""".split()


def test_fmpy_validation_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_interface_contract(model_description):
    variables = {v.name: v for v in model_description.modelVariables}
    for name, (causality, unit, display_unit) in CONTRACT.items():
        v = variables[name]
        assert v.causality == causality, name
        assert v.unit == unit, name
        assert v.displayUnit == display_unit, name
        assert v.description, name
    assert variables["control_mode"].type == "Integer"
    assert model_description.variableNamingConvention == "structured"


def test_every_real_has_a_defined_unit(model_description):
    units = {u.name: {d.name for d in u.displayUnits} for u in model_description.unitDefinitions}
    for v in model_description.modelVariables:
        if v.type == "Real":
            assert v.unit in units, v.name
            assert v.displayUnit is None or v.displayUnit in units[v.unit], v.name


def test_value_references_unique_per_type(model_description):
    seen = set()
    for v in model_description.modelVariables:
        key = (v.type, v.valueReference)
        assert key not in seen, v.name
        seen.add(key)


def test_structure_lists_exactly_the_outputs(model_description):
    outputs = [v for v in model_description.modelVariables if v.causality == "output"]
    assert [u.variable for u in model_description.outputs] == outputs
    derivatives = [v for v in model_description.modelVariables if v.derivative is not None]
    # The states are calculated too (the rotor states are locals, not outputs).
    states = [d.derivative for d in derivatives]
    initial = [v for v in model_description.modelVariables if v in outputs or v in derivatives or v in states]
    assert [u.variable for u in model_description.initialUnknowns] == initial
    assert [u.variable for u in model_description.derivatives] == derivatives


def test_start_values_are_the_binarys_defaults(slave_factory, model_description):
    """The XML's start values come from the same table the binary reads."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    for v in model_description.modelVariables:
        if v.start is None:
            continue
        if v.type == "Real":
            assert s.fmu.getReal([v.valueReference])[0] == float(v.start), v.name
        elif v.type == "Integer":
            assert s.fmu.getInteger([v.valueReference])[0] == int(v.start), v.name
        elif v.type == "Boolean":
            assert bool(s.fmu.getBoolean([v.valueReference])[0]) == (v.start in (True, "true")), v.name


def test_exports_exactly_the_fmi_functions(unzipped):
    library = f"{unzipped}/binaries/linux64/Hexacopter.so"
    symbols = subprocess.run([require("nm", "binutils"), "-D", "--defined-only", library], check=True,
                             capture_output=True, text=True).stdout
    exported = {line.split()[-1] for line in symbols.splitlines() if re.search(r" [TD] ", line)}
    # One binary for both versions: FMI 2.0's functions and every function FMI 3.0's header types.
    fmi3 = set(re.findall(r"\b(fmi3\w+)TYPE\b", (OFFICIAL / "fmi3FunctionTypes.h").read_text()))
    assert len(fmi3) == 75
    assert exported == {"fmi2" + f for f in FMI_FUNCTIONS} | fmi3


def test_archive_layout(fmu_path):
    names = set(zipfile.ZipFile(fmu_path).namelist())
    assert names == {"modelDescription.xml", "binaries/linux64/Hexacopter.so", "documentation/index.html",
                     *LICENSE_FILES}
    html = zipfile.ZipFile(fmu_path).read("documentation/index.html").decode()
    for word in ("motor_speed_cmd[1]", "rad/s", "Frames", "(19)"):
        assert word in html


def test_the_state_outputs_have_no_direct_feedthrough(model_description):
    """A master may close a loop from the vehicle's state outputs to its
    inputs without an algebraic loop: they depend on states only."""
    inputs = {v.name for v in model_description.modelVariables if v.causality == "input"}
    states = {d.variable.derivative.name for d in model_description.derivatives}
    for o in model_description.outputs:
        assert o.dependencies is not None, o.variable.name
        names = {d.name for d in o.dependencies}
        assert states <= names, o.variable.name
        if o.variable.name in {"x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "roll", "pitch", "yaw",
                               "p", "q", "r", "accel_x", "accel_z", "gyro_y"}:
            assert not names & inputs, (o.variable.name, names & inputs)
    feedthrough = {o.variable.name: {d.name for d in o.dependencies} & inputs for o in model_description.outputs}
    assert feedthrough["airspeed"] == {"wind_x", "wind_y", "wind_z"}
    assert feedthrough["motor_speed[3]"] == {"motor_speed_cmd[3]"}
    assert feedthrough["x_error"] == {"x_ref"}


LIBCOSIM_LOAD = """
import sys
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimSlave import CosimLocalSlave
log_output_level(CosimLogLevel.TRACE)
execution = CosimExecution.from_step_size(step_size=10_000_000)
assert execution.add_local_slave(local_slave=CosimLocalSlave(fmu_path=sys.argv[1], instance_name="fmu")) == 0
"""


@pytest.mark.parametrize("name", ["Hexacopter", "HexacopterController", "Wind", "HexacopterEstimator", "Battery"])
def test_libcosim_loads_the_fmu_without_an_error_or_warning(fmu_path, name):
    """libcosim parses the model description with the FMI Library, which logs
    at error level, whatever the log level, an FMI 2.0 independent variable
    declared without start ("Start attribute is required ..."; FMI 2.0 forbids
    it one): FMI 2.0 leaves `time` implicit (modelDescription/src/fmi2.rs).
    Loaded at trace level, no line is a warning or an error."""
    fmu = pathlib.Path(fmu_path).with_name(f"{name}.fmu")
    out = subprocess.run([sys.executable, "-c", LIBCOSIM_LOAD, str(fmu)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    log = (out.stdout + out.stderr).splitlines()
    assert any("[FMI Library: FMI2XML]" in line for line in log), "the FMI Library parsed nothing?"
    bad = [line for line in log if "[warning]" in line or "[error]" in line]
    assert not bad, "\n".join(bad)
