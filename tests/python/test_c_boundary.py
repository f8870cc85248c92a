"""The C side: the cbindgen headers against the official FMI 2.0 and 3.0
headers, and a C importer under valgrind."""

import os
import pathlib
import re
import shutil
import subprocess

import pytest

from conftest import OFFICIAL, ROOT, VALGRIND_MEMCHECK, assert_valgrind_clean, require

# Per version: the generated header (xtask/src/header.rs), and how many
# functions the official fmiXFunctionTypes.h declares (each one is exported).
HEADERS = {version: (ROOT / f"target/include/hexacopter_{version}.h", functions)
           for version, functions in (("fmi2", 44), ("fmi3", 75))}


def compile_with_official_headers(version, header_dir, tmp_path):
    source = tmp_path / "check.c"
    source.write_text(f'#include "{version}Functions.h"\n#include "hexacopter_{version}.h"\n'
                      "int main(void) { return 0; }\n")
    return subprocess.run([require("gcc"), "-std=c99", "-Wall", "-Werror", "-pedantic", "-fsyntax-only",
                           f"-I{OFFICIAL}", f"-I{header_dir}", str(source)], capture_output=True, text=True)


@pytest.mark.parametrize("version", HEADERS)
def test_header_matches_the_official_signatures(version, tmp_path):
    header, functions = HEADERS[version]
    text = header.read_text()
    # One declaration of each function the official header types, and nothing else.
    official = set(re.findall(rf"\b({version}\w+)TYPE\b", (OFFICIAL / f"{version}FunctionTypes.h").read_text()))
    declared = re.findall(rf"\b({version}\w+)\(", text)
    assert len(official) == functions
    assert sorted(declared) == sorted(official)
    result = compile_with_official_headers(version, header.parent, tmp_path)
    assert result.returncode == 0, result.stderr


@pytest.mark.parametrize("version, right, wrong", [
    ("fmi2", "fmi2Real communicationStepSize", "float communicationStepSize"),
    ("fmi3", "fmi3Float64 communicationStepSize", "float communicationStepSize"),
    # fmi3Boolean is a u8 on the Rust side and C's bool in the official
    # header: the header must keep the typedef's name, and would fail if it
    # spelled the Rust type (see xtask/src/header.rs).
    ("fmi3", "fmi3Boolean eventModeUsed", "uint8_t eventModeUsed"),
])
def test_header_check_catches_a_wrong_signature(version, right, wrong, tmp_path):
    """Negative control: the same check fails once one parameter type is wrong."""
    header, _ = HEADERS[version]
    broken = header.read_text().replace(right, wrong)
    assert broken != header.read_text()
    (tmp_path / header.name).write_text(broken)
    result = compile_with_official_headers(version, tmp_path, tmp_path)
    assert result.returncode != 0
    assert "conflicting types" in result.stderr


@pytest.fixture(scope="module")
def harness(tmp_path_factory):
    exe = tmp_path_factory.mktemp("c") / "harness"
    subprocess.run([require("gcc"), "-std=c99", "-O1", "-g", "-Wall", "-Werror", f"-I{OFFICIAL}",
                    str(ROOT / "tests/c/harness.c"), "-o", str(exe), "-ldl"], check=True)
    return exe


def test_c_importer_runs(harness, unzipped, model_description, starts):
    library = f"{unzipped}/binaries/linux64/Hexacopter.so"
    out = subprocess.run([str(harness), library, model_description.guid], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    a = 6 * starts["C_T"] * 300.0**2 / starts["mass"] - starts["g"]
    z = float(out.stdout.split("=")[1])
    assert z == pytest.approx(0.5 * a * 1.0**2, rel=1e-8)
    # With debug logging on, the note on the paper's inertia (logged at
    # fmi2OK, category logEvents) arrived through "%s" intact.
    assert "|0|logEvents] fmi2ExitInitializationMode: parameter Jzz" in out.stderr
    assert "%" not in out.stderr


def test_c_importer_is_clean_under_valgrind(harness, unzipped, model_description):
    """No memcheck error and every heap block freed at exit, "still reachable"
    included (see test_valgrind.py)."""
    library = f"{unzipped}/binaries/linux64/Hexacopter.so"
    out = subprocess.run([require("valgrind"), *VALGRIND_MEMCHECK, str(harness), library, model_description.guid,
                          "3"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr[-3000:]
    assert_valgrind_clean(out.stderr)


ARCHIVES = ["fmu/Hexacopter.fmu", "fmu/fmi3/Hexacopter.fmu"]  # the FMI 2.0 one and its FMI 3.0 twin


def test_archive_is_reproducible(fmu_path, tmp_path):
    """`cargo xtask fmu` run from nothing, in a fresh target directory
    (XTASK_FMU_TARGET_DIR, see xtask/src/fmu.rs), writes the same archives
    byte for byte as the build of the FMUs under test, FMI 2.0 and FMI 3.0:
    the compiled library as well as the zip around it (fixed timestamps and
    permissions). Where the FMUs under test are not target/fmu's (built from
    another tree), two builds from nothing are compared instead. A clean
    release build: about two minutes on a 2-core machine."""
    cargo = require(os.environ.get("CARGO", "cargo"))
    under_test_here = pathlib.Path(fmu_path).resolve() == (ROOT / "target/fmu/Hexacopter.fmu").resolve()
    builds = ("fresh",) if under_test_here else ("first", "second")
    archives = [[(ROOT / "target" / archive).read_bytes() for archive in ARCHIVES]] if under_test_here else []
    try:
        for name in builds:
            target = tmp_path / name
            result = subprocess.run([cargo, "xtask", "fmu"], cwd=ROOT, capture_output=True, text=True,
                                    env={**os.environ, "XTASK_FMU_TARGET_DIR": str(target)})
            assert result.returncode == 0, result.stderr[-3000:]
            # Really from nothing: this build compiled the library's dependencies too.
            assert "Compiling nalgebra" in result.stderr, result.stderr[-3000:]
            archives.append([(target / archive).read_bytes() for archive in ARCHIVES])
    finally:
        for name in builds:
            shutil.rmtree(tmp_path / name, ignore_errors=True)
    first, second = archives
    for archive, a, b in zip(ARCHIVES, first, second):
        assert a == b, f"two builds gave different {archive} (the first: " + \
            ("target/, the FMUs under test)" if under_test_here else "a build from nothing)")
