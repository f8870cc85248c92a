"""The multi-platform archives of `cargo xtask dist` (docs/platforms.md).

Every archive carries a binary for each platform; fmpy validates each; the
folder's SHA256SUMS holds; a second `dist` gives the same bytes. The foreign
binaries are run, not only linked: the C importers and the paper's flights
under Wine (win64) and QEMU (aarch64 Linux), each flight compared with the
linux64 binary's bit for bit. The macOS binaries, which nothing here can
load, are checked as files: Mach-O type and architecture, exports, install
name, the libraries they load, the minimum macOS, the ad-hoc signature."""

import hashlib
import os
import pathlib
import re
import subprocess
import zipfile

import fmpy
import pytest
from fmpy import extract, read_model_description
from fmpy.validation import validate_fmu

from conftest import ROOT, require
import macho
from platforms import BUILT_ONLY, RUNNERS, C, copy_binary, flight_plan, read_flight, scenario_plan
from test_valgrind import CASE_IDS, CASES, SOURCES, STEPS, check_every_function, importer_arguments

NAMES = ["Hexacopter", "HexacopterController", "Wind", "HexacopterEstimator", "Battery"]
# Each FMU's library crate (Cargo.toml's [lib] name).
LIB_NAMES = {"Hexacopter": "hexacopter", "HexacopterController": "HexacopterController", "Wind": "Wind",
             "HexacopterEstimator": "HexacopterEstimator", "Battery": "Battery"}
ARCHIVES = [(version, name) for version in ("fmi2", "fmi3") for name in NAMES]
ARCHIVE_IDS = [f"{version}-{name}" for version, name in ARCHIVES]
EXTENSIONS = {"linux64": "so", "win64": "dll", "aarch64-linux": "so", "darwin64": "dylib", "aarch64-darwin": "dylib"}
FMI3_FOLDERS = {"linux64": "x86_64-linux", "win64": "x86_64-windows", "aarch64-linux": "aarch64-linux",
                "darwin64": "x86_64-darwin", "aarch64-darwin": "aarch64-darwin"}
FOREIGN = [r for r in RUNNERS if r.how != "native"]

# What Windows itself provides, and so what the DLLs may import: no MinGW
# runtime (libgcc_s_seh-1.dll, libwinpthread-1.dll) that a user would lack.
WINDOWS_SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll", "advapi32.dll",
                       "bcryptprimitives.dll", "api-ms-win-core-synch-l1-2-0.dll"}
# What zig's linker and compiler runtime export from every macOS library, beside its own functions.
MACOS_RUNTIME_SYMBOLS = {"__dso_handle", "_mh_dylib_header", "__isPlatformVersionAtLeast", "__isOSVersionAtLeast"}
# What every Linux system with glibc provides (the linux64 binaries need the same).
LINUX_SYSTEM_LIBRARIES = {"libc.so.6", "libm.so.6", "libgcc_s.so.1", "ld-linux-aarch64.so.1"}


def pytest_generate_tests(metafunc):
    if "foreign" in metafunc.fixturenames:
        metafunc.parametrize("foreign", FOREIGN, ids=[r.fmi2 for r in FOREIGN])


@pytest.fixture(scope="session")
def dist(request):
    path = pathlib.Path(request.config.getoption("--dist-dir"))
    assert (path / "SHA256SUMS").exists(), f"{path} has no SHA256SUMS: run `cargo xtask dist`"
    return path


def archive(dist, version, name):
    return dist / (f"{name}.fmu" if version == "fmi2" else f"fmi3/{name}.fmu")


@pytest.fixture(scope="session")
def wine_prefix(tmp_path_factory):
    """One Wine prefix for every run under Wine (making one takes seconds)."""
    return tmp_path_factory.mktemp("wine-prefix")


@pytest.fixture(scope="session")
def unpacked(dist, tmp_path_factory):
    """Each archive unpacked once: (version, name) -> folder."""
    folders = {}

    def get(version, name):
        if (version, name) not in folders:
            folders[version, name] = tmp_path_factory.mktemp(f"{version}-{name}")
            extract(str(archive(dist, version, name)), str(folders[version, name]))
        return folders[version, name]

    return get


def binary(unpacked, platform, name, version="fmi2"):
    folder = platform if version == "fmi2" else FMI3_FOLDERS[platform]
    return unpacked(version, name) / "binaries" / folder / f"{name}.{EXTENSIONS[platform]}"


@pytest.mark.parametrize("version, name", ARCHIVES, ids=ARCHIVE_IDS)
def test_every_archive_carries_every_platform(dist, version, name):
    with zipfile.ZipFile(archive(dist, version, name)) as zf:
        binaries = {n for n in zf.namelist() if n.startswith("binaries/")}
    folders = EXTENSIONS if version == "fmi2" else {FMI3_FOLDERS[p]: e for p, e in EXTENSIONS.items()}
    assert binaries == {f"binaries/{folder}/{name}.{extension}" for folder, extension in folders.items()}


@pytest.mark.parametrize("version, name", ARCHIVES, ids=ARCHIVE_IDS)
def test_fmpy_validates_every_archive(dist, version, name):
    path = str(archive(dist, version, name))
    assert validate_fmu(path) == []
    assert {"linux64", "win64", "darwin64"} <= set(fmpy.supported_platforms(path))


def test_checksums_cover_every_file(dist):
    listed = {}
    for line in (dist / "SHA256SUMS").read_text().splitlines():
        digest, path = line.split("  ", 1)
        listed[path] = digest
    files = {p.relative_to(dist).as_posix() for p in dist.rglob("*") if p.is_file()} - {"SHA256SUMS"}
    assert set(listed) == files
    for path, digest in listed.items():
        assert hashlib.sha256((dist / path).read_bytes()).hexdigest() == digest, path
    # The systems carry these very archives.
    with zipfile.ZipFile(dist / "systems/closed_loop.ssp") as zf:
        assert zf.read("resources/Hexacopter.fmu") == (dist / "Hexacopter.fmu").read_bytes()


def test_dist_gives_the_same_bytes_again(tmp_path):
    """Packaging is a function of the built libraries: two more `cargo xtask
    dist` runs (their builds are up to date) write the same files byte for
    byte. That the host library itself builds reproducibly from nothing is
    test_c_boundary.py's test_archive_is_reproducible."""
    sums = []
    for run in ("first", "second"):
        folder = tmp_path / run
        subprocess.run(["cargo", "xtask", "dist"], cwd=ROOT, check=True, capture_output=True,
                       env={**os.environ, "XTASK_DIST_DIR": str(folder)})
        sums.append((folder / "SHA256SUMS").read_text())
    assert sums[0] == sums[1] and sums[0].count("\n") > 20


def fmi_symbols(path, nm=("nm", "binutils")):
    """The functions a Linux library exports (its dynamic symbol table)."""
    out = subprocess.run([require(*nm), "-D", "--defined-only", str(path)], capture_output=True,
                         text=True, check=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.split()[1] == "T"}


@pytest.mark.parametrize("name", NAMES)
def test_the_fmi_functions_are_all_that_each_binary_exports(unpacked, name):
    expected = fmi_symbols(binary(unpacked, "linux64", name))
    assert len(expected) == 119 and all(re.fullmatch(r"fmi[23]\w+", s) for s in expected)
    # win64: the DLL's export table.
    table = subprocess.run([require("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64"), "-p",
                            str(binary(unpacked, "win64", name))], capture_output=True, text=True, check=True).stdout
    exports = table[table.index("[Ordinal/Name Pointer] Table"):]
    assert set(re.findall(r"\]\s+(fmi\w+)", exports)) == expected
    assert len(re.findall(r"^\s+\[\s*\d+\]", exports, re.M)) == len(expected)
    # aarch64 Linux: its dynamic symbols.
    assert fmi_symbols(binary(unpacked, "aarch64-linux", name),
                       ("aarch64-linux-gnu-nm", "binutils-aarch64-linux-gnu")) == expected
    for platform in BUILT_ONLY:
        exported = macho.parse(binary(unpacked, platform, name).read_bytes()).exported
        assert expected <= exported and exported - expected <= MACOS_RUNTIME_SYMBOLS, exported - expected


@pytest.mark.parametrize("name", NAMES)
def test_the_dlls_import_only_windows_system_dlls(unpacked, name):
    table = subprocess.run([require("x86_64-w64-mingw32-objdump", "binutils-mingw-w64-x86-64"), "-p",
                            str(binary(unpacked, "win64", name))], capture_output=True, text=True, check=True).stdout
    imported = {dll.lower() for dll in re.findall(r"DLL Name: (\S+)", table)}
    assert imported and imported <= WINDOWS_SYSTEM_DLLS, imported - WINDOWS_SYSTEM_DLLS


@pytest.mark.parametrize("name", NAMES)
def test_the_aarch64_libraries_need_only_the_c_library(unpacked, name):
    dynamic = subprocess.run([require("aarch64-linux-gnu-readelf", "binutils-aarch64-linux-gnu"), "-h", "-d",
                              str(binary(unpacked, "aarch64-linux", name))], capture_output=True, text=True,
                             check=True).stdout
    assert "AArch64" in dynamic and "DYN (Shared object file)" in dynamic
    needed = set(re.findall(r"\(NEEDED\)\s+Shared library: \[(\S+)\]", dynamic))
    assert needed and needed <= LINUX_SYSTEM_LIBRARIES, needed


@pytest.mark.parametrize("platform, architecture", [("darwin64", "x86_64"), ("aarch64-darwin", "arm64")])
@pytest.mark.parametrize("name", NAMES)
def test_the_macos_binaries_as_files(unpacked, platform, architecture, name):
    """Built, not run (nothing here loads a Mach-O): what can be read of them."""
    for version in ("fmi2", "fmi3"):
        data = binary(unpacked, platform, name, version).read_bytes()
        dylib = macho.parse(data)
        assert (dylib.architecture, dylib.filetype) == (architecture, macho.MH_DYLIB)
        # rustc's name for the library it built (an importer opens it by path).
        assert dylib.install_name == f"@rpath/lib{LIB_NAMES[name]}.dylib"
        assert dylib.dylibs == ["/usr/lib/libSystem.B.dylib"]
        assert dylib.minimum_macos == "11.0"
        # arm64 macOS loads no unsigned code: the linker's ad-hoc signature
        # must cover the file as shipped (stripping after signing breaks it).
        # x86-64 macOS loads unsigned libraries, and zig signs only arm64 ones.
        if architecture == "arm64":
            assert macho.signature_problems(data, dylib) == []
        else:
            assert dylib.signature is None


# ---------------------------------------------------------------- flights

def run_flight(runner, directory, library, guid, plan, names, wine_prefix):
    exe = directory / f"flight-{runner.fmi2}.exe"
    if not exe.exists():
        runner.compile(C / "flight.c", exe)
        runner.prepare(directory)
    plan_file = directory / "plan.txt"
    plan_file.write_text(plan)
    out = subprocess.run(runner.command(exe, library, guid, plan_file), capture_output=True, text=True,
                         cwd=directory, env=runner.environment(wine_prefix), timeout=600)
    assert out.returncode == 0, out.stderr[-3000:]
    return read_flight(out.stdout, names)


# The hexacopter's flights: the paper's two scenarios, and the rotor-loss
# scenario with every effect beyond the paper on (motor lag, drag in a wind,
# an IMU with noise), which reach the most elementary functions.
EXTRAS = {"motor_time_constant_up": 0.0125, "motor_time_constant_down": 0.025, "Cd_x": 0.05, "Cd_y": 0.05,
          "Cd_z": 0.1, "rotor_drag_coefficient": 8.06428e-5, "wind_x": 3.0, "wind_y": -2.0, "imu_period": 0.004,
          "accel_noise_density": 4e-3, "gyro_noise_density": 3.394e-4, "accel_bias_random_walk": 6e-3,
          "gyro_bias_random_walk": 3.8785e-5, "seed": 7}
FLIGHTS = {"section_4_1": {}, "section_4_2": {}, "rotor_loss_with_extras": EXTRAS}


@pytest.fixture(scope="session")
def native_flights(unpacked, tmp_path_factory, wine_prefix):
    """Each flight of the linux64 binary, the reference of the others."""
    flights = {}

    def get(key, plan, names, name="Hexacopter"):
        if key not in flights:
            directory = tmp_path_factory.mktemp("native")
            description = read_model_description(str(unpacked("fmi2", name)))
            flights[key] = run_flight(RUNNERS[0], directory, binary(unpacked, "linux64", name), description.guid,
                                      plan, names, wine_prefix)
        return flights[key]

    return get


def plan_of(flight, description):
    scenario = "rotor_loss" if flight == "rotor_loss_with_extras" else flight
    return scenario_plan(scenario, description, FLIGHTS[flight])


@pytest.mark.parametrize("flight", FLIGHTS)
def test_the_flights_are_bit_identical_on_every_platform(foreign, flight, unpacked, native_flights, tmp_path,
                                                         wine_prefix):
    """Every output at every communication point, bit for bit: the
    elementary functions are the same code on every platform
    (core/src/math.rs), so nothing else differs."""
    description = read_model_description(str(unpacked("fmi2", "Hexacopter")))
    plan, names = plan_of(flight, description)
    reference = native_flights(flight, plan, names)
    library = copy_binary(unpacked("fmi2", "Hexacopter"), foreign.fmi2, "Hexacopter", tmp_path)
    other = run_flight(foreign, tmp_path, library, description.guid, plan, names, wine_prefix)
    assert len(other["time"]) == len(reference["time"]) > 1000
    differing = {n: max(abs(a - b) for a, b in zip(reference[n], other[n])) for n in names
                 if other[n] != reference[n]}
    assert differing == {}, f"{foreign.how}: outputs that differ, with the largest difference: {differing}"


def test_the_native_flight_is_the_fmpy_flight(unpacked, native_flights, fmu_path):
    """The C flight is the product's flight: fmpy's run of section 4.2 with
    the FMU of `cargo xtask fmu` gives the same positions, bit for bit. Yaw
    agrees to 1e-15 rad, not to the bit (measured: 1.1e-17 rad): fmpy sets
    every input again before every step, the C flight only when it changes."""
    from scenario_runs import load
    description = read_model_description(str(unpacked("fmi2", "Hexacopter")))
    plan, names = plan_of("section_4_2", description)
    reference = native_flights("section_4_2", plan, names)
    scenario = load("section_4_2")
    result = fmpy.simulate_fmu(fmu_path, **scenario.fmpy_arguments(fmu_path), output=["x", "y", "z", "yaw"])
    for name in ("x", "y", "z"):
        assert list(result[name]) == reference[name], name
    assert max(abs(a - b) for a, b in zip(result["yaw"], reference["yaw"], strict=True)) < 1e-15


def test_the_wind_is_bit_identical_on_every_platform(foreign, unpacked, native_flights, tmp_path, wine_prefix):
    """Dryden turbulence (exp, powf, expm1 and the noise's log and sincos)."""
    description = read_model_description(str(unpacked("fmi2", "Wind")))
    parameters = {"mean_wind_speed": 5.0, "mean_wind_direction": 2.0, "turbulence_w20": 15.4, "seed": 7}
    plan, names = flight_plan(description, parameters, {"z": [(0.0, 5.0)], "x": [(0.0, 1.0)]}, 30.0, 0.01)
    reference = native_flights("wind", plan, names, name="Wind")
    library = copy_binary(unpacked("fmi2", "Wind"), foreign.fmi2, "Wind", tmp_path)
    other = run_flight(foreign, tmp_path, library, description.guid, plan, names, wine_prefix)
    assert max(abs(v) for v in reference["wind_x"]) > 1.0  # it is turbulent
    assert other == reference


# ---------------------------------------------------------------- C importers

# Cycles of the importers on a foreign platform: fewer than natively (10,000),
# since every call under QEMU is emulated; every function is still called.
FOREIGN_CYCLES = 1000


@pytest.mark.parametrize("version, name", CASES, ids=CASE_IDS)
def test_every_function_on_each_platform(foreign, version, name, unpacked, tmp_path, wine_prefix):
    """The FMI 2.0 and 3.0 C importers of test_valgrind.py, compiled for the
    platform, on that platform's binary of each archive."""
    directory = unpacked(version, name)
    description = read_model_description(str(directory))
    guid, extra = importer_arguments(version, name, description)
    library = copy_binary(directory, foreign.fmi2 if version == "fmi2" else foreign.fmi3, name, tmp_path)
    exe = foreign.compile(SOURCES[version], tmp_path / f"{SOURCES[version].stem}.exe")
    foreign.prepare(tmp_path)
    out = subprocess.run(foreign.command(exe, library, guid, FOREIGN_CYCLES, STEPS, *extra), capture_output=True,
                         text=True, cwd=tmp_path, env=foreign.environment(wine_prefix), timeout=900)
    check_every_function(version, name, out, cycles=FOREIGN_CYCLES)
