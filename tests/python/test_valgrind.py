"""The C importers tests/c/every_function.c (FMI 2.0) and
tests/c/every_function3.c (FMI 3.0), each built against the official headers
of its version: they dlopen the FMU's binary, find every function of the
version (44, 75), run 10,000 instantiate / initialize / step / free cycles
and call every function at least once (FMU state, Co-Simulation, Model
Exchange, derivatives, refused functions, error paths), natively and under
valgrind's memcheck with leak checking. Both importers also run the
controller's and the wind's libraries, which offer Co-Simulation only: Model
Exchange and what such an FMU does not provide are expected to be refused.
Each importer loads its own version's archive: its binary and its GUID
(FMI 3.0: instantiation token)."""

import os
import pathlib
import re
import subprocess
import time

import pytest
from fmpy import extract, read_model_description

from conftest import OFFICIAL, ROOT, VALGRIND_MEMCHECK, assert_valgrind_clean, require

SOURCES = {"fmi2": ROOT / "tests/c/every_function.c", "fmi3": ROOT / "tests/c/every_function3.c"}
# How many functions each version's fmiXFunctionTypes.h declares.
FUNCTION_COUNTS = {"fmi2": 44, "fmi3": 75}
CYCLES = 10_000
# Steps per cycle: few, so that 10,000 cycles stay well inside the time budget
# under valgrind (about 2.8 ms a cycle there, 28 s in all; 0.07 ms natively;
# the FMI 3.0 importer on the hexacopter about 21 s, on the controller 11 s,
# on the wind 2 s; the FMI 2.0 importer on these two about as long as the
# FMI 3.0 one).
STEPS = 3

# The hexacopter's value references each C program uses, by name.
_COMMON_REFERENCES = {"z": 3, "vz": 6, "der(vz)": 42, "z0": 212, "mass": 200, "z_ref": 111, "control_mode": 0,
                      "ground_contact": 0, **{f"motor_speed_cmd[{i + 1}]": 100 + i for i in range(6)}}
C_REFERENCES = {
    "fmi2": _COMMON_REFERENCES,
    # FMI 3.0 numbers Int32 variables from 1000 and Boolean ones from 2000.
    "fmi3": {**_COMMON_REFERENCES, "control_mode": 1000, "ground_contact": 2000, "der(vx)": 40, "der(vy)": 41, "der(p)": 47, "der(motor_state[1])": 76,
             "motor_speed[1]": 17, "airspeed": 66, "vx": 4, "q1": 8, "p": 14, "motor_state[1]": 70,
             "wind_x": 112, "wind_y": 113, "force_ext_z": 117, "torque_ext_x": 118, "rotor_health[1]": 121,
             "motor_time_constant_up": 222, "motor_time_constant_down": 223, "Cd_x": 224, "Cd_y": 225,
             "Cd_z": 226, "rotor_drag_coefficient": 227},
}

# The FMUs with Co-Simulation only, for both importers: a Real (Float64)
# output it saves and restores, and a Real (Float64) input with the value it
# sets, looked up by name in each version's model description.
CS_ONLY = {"HexacopterController": ("motor_speed_cmd[1]", "z", -1.0), "Wind": ("wind_x", "z", 10.0),
           "HexacopterEstimator": ("x", "gps_x", 3.0), "Battery": ("voltage", "current", 10.0)}

# Each version's Linux binary folder in its archives.
PLATFORMS = {"fmi2": "linux64", "fmi3": "x86_64-linux"}
FMI_VERSIONS = {"fmi2": "2.0", "fmi3": "3.0"}
# The line each importer prints when a Co-Simulation-only FMU refused Model
# Exchange at instantiation, and the function its message must name.
ME_REFUSED = {"fmi2": ("fmi2Instantiate (fmi2ModelExchange) refused 0", "fmi2Instantiate"),
              "fmi3": ("fmi3InstantiateModelExchange refused 0", "fmi3InstantiateModelExchange")}

# (FMI version, FMU): what each test runs.
CASES = [(version, name) for name in ("Hexacopter", *CS_ONLY) for version in SOURCES]
CASE_IDS = [f"{version}-{name}" for version, name in CASES]


def importer_arguments(version, name, description):
    """The GUID (FMI 3.0: the instantiation token) an importer of `version`
    gives FMU `name`, and its arguments after the cycles and steps."""
    assert description.fmiVersion == FMI_VERSIONS[version], (version, name, description.fmiVersion)
    guid = description.guid if version == "fmi2" else description.instantiationToken
    if name not in CS_ONLY:
        return guid, []
    assert description.modelExchange is None, f"{name} is meant to be Co-Simulation only"
    vrs = {v.name: v.valueReference for v in description.modelVariables}
    output, input_, value = CS_ONLY[name]
    return guid, ["cs-only", str(vrs[output]), str(vrs[input_]), str(value)]


def functions_of(version):
    """The function names of the C program's X-macro list."""
    return re.findall(r"X\((\w+)\)", SOURCES[version].read_text())


@pytest.fixture(scope="module")
def program(tmp_path_factory):
    """The C importer of a version, compiled once."""
    built = {}

    def build(version):
        if version not in built:
            exe = tmp_path_factory.mktemp("c") / SOURCES[version].stem
            subprocess.run([require("gcc"), "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror", f"-I{OFFICIAL}",
                            str(SOURCES[version]), "-o", str(exe), "-ldl", "-lm"], check=True)
            built[version] = exe
        return built[version]

    return build


@pytest.fixture(scope="module")
def fmu_binary(fmu_path, unzipped, model_description, fmi3_dir, tmp_path_factory):
    """An FMU's library in the archive of a version, its GUID (FMI 3.0: the
    instantiation token) and the importer's arguments after the cycles and
    steps. FMI 2.0: the FMU under test and the archives `cargo xtask fmu`
    writes beside it; FMI 3.0: those in `fmi3/` beside it."""
    found = {}

    def get(version, name):
        if (version, name) not in found:
            if version == "fmi2" and name == "Hexacopter":
                directory, description = unzipped, model_description
            else:
                archive = (pathlib.Path(fmu_path).parent if version == "fmi2" else fmi3_dir) / f"{name}.fmu"
                assert archive.exists(), f"{archive} missing: run `cargo xtask fmu`"
                directory = tmp_path_factory.mktemp(f"{version}-{name}")
                extract(str(archive), str(directory))
                description = read_model_description(str(archive), validate=True)
            guid, extra = importer_arguments(version, name, description)
            library = f"{directory}/binaries/{PLATFORMS[version]}/{description.coSimulation.modelIdentifier}.so"
            assert os.path.exists(library), f"{library} missing from the {version} archive of {name}"
            found[version, name] = (library, guid, extra)
        return found[version, name]

    return get


@pytest.fixture(scope="module")
def native_runs(program, fmu_binary):
    """Each case run natively once, its output shared by the tests that read it."""
    runs = {}

    def run(version, name):
        if (version, name) not in runs:
            library, guid, extra = fmu_binary(version, name)
            runs[version, name] = subprocess.run(
                [str(program(version)), library, guid, str(CYCLES), str(STEPS), *extra],
                capture_output=True, text=True, timeout=120)
        return runs[version, name]

    return run


@pytest.mark.parametrize("version", SOURCES)
def test_the_c_program_uses_the_right_value_references(version, vrs, fmi3_path):
    references = C_REFERENCES[version]
    if version == "fmi3":
        vrs = {v.name: v.valueReference for v in read_model_description(fmi3_path).modelVariables}
    assert {name: vrs[name] for name in references} == references
    # Every numeric reference the C program declares is one of these.
    declared = re.findall(r"\bVR_\w+(?:\[\d\])? = \{?([\d, ]+)\}?", SOURCES[version].read_text())
    numbers = {int(n) for group in declared for n in group.replace(" ", "").split(",") if n}
    assert numbers <= set(references.values())


def check_every_function(version, name, out, cycles=CYCLES):
    """What an importer's run must show, on any platform: every function
    found and called with the status expected, every error message naming
    its function, the cycles done."""
    functions = functions_of(version)
    assert len(functions) == FUNCTION_COUNTS[version]
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    assert f"functions: {len(functions)}" in out.stdout
    assert f"cycles: {cycles} x {STEPS} steps" in out.stdout
    assert "failures: 0" in out.stdout and "fatal 0" in out.stdout
    called = {line.split()[0] for line in out.stdout.splitlines() if line.startswith(version)}
    # fmi2Instantiate and fmi2FreeInstance return no status; the cycles call
    # them. The FMI 3.0 importer reports every call, those included.
    uncounted = {"fmi2Instantiate", "fmi2FreeInstance"} if version == "fmi2" else set()
    assert set(f"{version}{function}" for function in functions) - called <= uncounted
    # Every error path logged a message naming its function.
    errors = [line for line in out.stderr.splitlines() if "|3|" in line]
    assert len(errors) >= 20
    assert all(re.match(rf"\[[^]]+\|3\|logStatusError\] {version}\w+: ", line) for line in errors), errors
    if version == "fmi3" and name == "Hexacopter":
        # The adjoint derivatives were the transposed directional ones, in both interfaces.
        for interface in ("Co-Simulation", "Model Exchange"):
            assert re.search(rf"derivatives \({interface}\): \d+ x \d+, \d+ nonzero, 0 mismatches", out.stdout)
    if name in CS_ONLY:
        refused, function = ME_REFUSED[version]
        assert refused in out.stdout
        assert f"] {function}: ModelExchange is not offered: this FMU offers Co-Simulation only" in out.stderr


@pytest.mark.parametrize("version, name", CASES, ids=CASE_IDS)
def test_every_function_natively(version, name, native_runs):
    check_every_function(version, name, native_runs(version, name))


def test_fmi3_messages_name_no_fmi2_function(native_runs):
    out = native_runs("fmi3", "Hexacopter")
    assert out.returncode == 0
    assert "fmi2" not in out.stderr, [line for line in out.stderr.splitlines() if "fmi2" in line]


@pytest.mark.parametrize("name", CS_ONLY)
def test_scheduled_execution_refusal_names_the_offered_interfaces(name, native_runs):
    out = native_runs("fmi3", name)
    assert out.returncode == 0
    [message] = [line for line in out.stderr.splitlines() if "] fmi3InstantiateScheduledExecution: " in line]
    assert "Model Exchange" not in message, message


@pytest.mark.parametrize("version, name", CASES, ids=CASE_IDS)
def test_every_function_under_valgrind(version, name, program, fmu_binary):
    """Zero memcheck errors and every heap block freed at exit: nothing
    definitely, indirectly or possibly lost, and nothing still reachable either
    (the README's claim). Checked with 10,000 cycles: nothing is left, not even
    by libc or the dynamic loader, so no suppression is needed."""
    valgrind = require("valgrind")
    library, guid, extra = fmu_binary(version, name)
    start = time.monotonic()
    out = subprocess.run([valgrind, *VALGRIND_MEMCHECK, str(program(version)), library, guid, str(CYCLES),
                          str(STEPS), *extra],
                         capture_output=True, text=True, timeout=600, env={**os.environ, "EVERY_FUNCTION_QUIET": "1"})
    elapsed = time.monotonic() - start
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-4000:]
    assert f"cycles: {CYCLES} x {STEPS} steps" in out.stdout
    assert "failures: 0" in out.stdout
    assert_valgrind_clean(out.stderr)
    print(f"valgrind ({version}, {name}): {CYCLES} cycles x {STEPS} steps and every function in {elapsed:.1f} s; "
          + out.stdout.splitlines()[-1])
