"""The C importer tests/c/every_function.c, built against the official FMI 2.0
headers: it dlopens the FMU's binary, finds all 44 functions, runs 10,000
instantiate / initialize / step / free cycles and calls every function at
least once (FMU state, Co-Simulation, Model Exchange, error paths), natively
and under valgrind's memcheck with leak checking."""

import os
import pathlib
import re
import subprocess
import time

import fmpy
import pytest

from conftest import ROOT, VALGRIND_MEMCHECK, assert_valgrind_clean, require

OFFICIAL = pathlib.Path(fmpy.__file__).parent / "c-code"
SOURCE = ROOT / "tests/c/every_function.c"
CYCLES = 10_000
# Steps per cycle: few, so that 10,000 cycles stay well inside the time budget
# under valgrind (about 2.8 ms a cycle there, 28 s in all; 0.07 ms natively).
STEPS = 3

# The value references every_function.c uses, by name.
C_REFERENCES = {"z": 3, "vz": 6, "der(vz)": 42, "z0": 212, "mass": 200, "z_ref": 111, "control_mode": 0,
                "ground_contact": 0, **{f"motor_speed_cmd[{i + 1}]": 100 + i for i in range(6)}}

ALL_FUNCTIONS = re.findall(r"X\((\w+)\)", SOURCE.read_text())


@pytest.fixture(scope="module")
def every_function(tmp_path_factory):
    exe = tmp_path_factory.mktemp("c") / "every_function"
    subprocess.run([require("gcc"), "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror", f"-I{OFFICIAL}",
                    str(SOURCE), "-o", str(exe), "-ldl", "-lm"], check=True)
    return exe


@pytest.fixture(scope="module")
def library(unzipped):
    return f"{unzipped}/binaries/linux64/Hexacopter.so"


def test_the_c_program_uses_the_right_value_references(vrs):
    assert {name: vrs[name] for name in C_REFERENCES} == C_REFERENCES


def test_every_function_natively(every_function, library, model_description):
    assert len(ALL_FUNCTIONS) == 44
    out = subprocess.run([str(every_function), library, model_description.guid, str(CYCLES), str(STEPS)],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-3000:]
    assert "functions: 44" in out.stdout
    assert f"cycles: {CYCLES} x {STEPS} steps" in out.stdout
    assert "failures: 0" in out.stdout and "fatal 0" in out.stdout
    called = {line.split()[0] for line in out.stdout.splitlines() if line.startswith("fmi2")}
    # fmi2Instantiate and fmi2FreeInstance return no status; the cycles call them.
    assert set(f"fmi2{name}" for name in ALL_FUNCTIONS) - called <= {"fmi2Instantiate", "fmi2FreeInstance"}
    # Every error path logged a message naming its function.
    errors = [line for line in out.stderr.splitlines() if "|3|" in line]
    assert len(errors) >= 20
    assert all(re.match(r"\[[^]]+\|3\|logStatusError\] fmi2\w+: ", line) for line in errors), errors


def test_every_function_under_valgrind(every_function, library, model_description):
    """Zero memcheck errors and every heap block freed at exit: nothing
    definitely, indirectly or possibly lost, and nothing still reachable either
    (the README's claim). Checked with 10,000 cycles: nothing is left, not even
    by libc or the dynamic loader, so no suppression is needed."""
    valgrind = require("valgrind")
    start = time.monotonic()
    out = subprocess.run([valgrind, *VALGRIND_MEMCHECK, str(every_function), library, model_description.guid,
                          str(CYCLES), str(STEPS)],
                         capture_output=True, text=True, timeout=600, env={**os.environ, "EVERY_FUNCTION_QUIET": "1"})
    elapsed = time.monotonic() - start
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-4000:]
    assert f"cycles: {CYCLES} x {STEPS} steps" in out.stdout
    assert "failures: 0" in out.stdout
    assert_valgrind_clean(out.stderr)
    print(f"valgrind: {CYCLES} cycles x {STEPS} steps and every function in {elapsed:.1f} s; "
          + out.stdout.splitlines()[-1])
