"""Shared fixtures: the built FMU, its model description, and a low-level
FMU2Slave wrapper that records what the FMU logs."""

import ctypes
import pathlib

import fmpy
import shutil
import tempfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The official FMI C headers, shipped with fmpy.
OFFICIAL = pathlib.Path(fmpy.__file__).parent / "c-code"
SCENARIOS = ROOT / "scenarios"
# What every archive carries in documentation/licenses/ (tests/python/test_licenses.py).
LICENSE_FILES = ["documentation/licenses/license.txt", "documentation/licenses/THIRD-PARTY-NOTICES.txt"]

# Leak check of the C importers: every kind of leak counts as an error, "still
# reachable" included, so a clean run means that every heap block was freed.
VALGRIND_MEMCHECK = ["--leak-check=full", "--show-leak-kinds=all", "--errors-for-leak-kinds=all",
                     "--error-exitcode=1"]


def require(tool, package=None):
    """The path of a command-line tool a test needs. A missing tool fails the
    test with a message saying what to install; it never skips it, so that a
    run without the tool cannot pass."""
    path = shutil.which(tool)
    if path is None:
        pytest.fail(f"`{tool}` is not installed, and this test needs it: install it (Debian/Ubuntu: "
                    f"apt-get install {package or tool}) and run the tests again", pytrace=False)
    return path


def assert_valgrind_clean(stderr):
    """Memcheck's summary of a run under VALGRIND_MEMCHECK: no error, no block
    left allocated at exit, of any kind."""
    report = stderr[-4000:]
    assert "ERROR SUMMARY: 0 errors" in stderr, report
    assert "in use at exit: 0 bytes in 0 blocks" in stderr, report
    assert "All heap blocks were freed -- no leaks are possible" in stderr, report


def pytest_addoption(parser):
    parser.addoption("--fmu", default=str(ROOT / "target/fmu/Hexacopter.fmu"), help="path of the FMU under test")
    parser.addoption("--dist-dir", default=str(ROOT / "target/dist"),
                     help="the folder of `cargo xtask dist`: the multi-platform archives (test_platforms.py)")


@pytest.fixture(scope="session")
def fmu_path(request):
    path = pathlib.Path(request.config.getoption("--fmu"))
    assert path.exists(), f"{path} missing: run `cargo xtask fmu`"
    return str(path)


@pytest.fixture(scope="session")
def fmi3_dir(fmu_path):
    """Where `cargo xtask fmu` writes the FMI 3.0 archives: `fmi3/` beside the FMU under test."""
    return pathlib.Path(fmu_path).parent / "fmi3"


@pytest.fixture(scope="session")
def fmi3_path(fmu_path, fmi3_dir):
    """The FMI 3.0 twin of the FMU under test."""
    path = fmi3_dir / pathlib.Path(fmu_path).name
    assert path.exists(), f"{path} missing: run `cargo xtask fmu`"
    return str(path)


@pytest.fixture(scope="session")
def unzipped(fmu_path):
    directory = tempfile.mkdtemp(prefix="hexacopter-fmu-")
    extract(fmu_path, directory)
    yield directory
    shutil.rmtree(directory, ignore_errors=True)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path, validate=True)


@pytest.fixture(scope="session")
def vrs(model_description):
    return {v.name: v.valueReference for v in model_description.modelVariables}


@pytest.fixture(scope="session")
def starts(model_description):
    return {v.name: float(v.start) if v.type == "Real" else v.start
            for v in model_description.modelVariables if v.start is not None}


LOGGER_WITH_ONE_VARARG = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int,
                                          ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p)


class Slave:
    """An FMU2Slave whose logger messages are kept in `messages` as
    (status, category, text); `call` returns the fmi2Status of any call
    instead of raising."""

    def __init__(self, model_description, unzipped, name="instance", logging_on=False):
        self.messages = []

        def logger(env, instance, status, category, fmt, text):
            # The FMU's format is always "%s" with the message as the single
            # variadic argument; on x86-64 a variadic pointer arrives like a
            # sixth fixed one, so it can be read here.
            self.formats.add(fmt)
            self.messages.append((status, category.decode(), text.decode()))

        self.formats = set()
        self._logger = LOGGER_WITH_ONE_VARARG(logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = ctypes.cast(self._logger, fmi2CallbackLoggerTYPE)
        self.fmu = FMU2Slave(guid=model_description.guid, unzipDirectory=unzipped,
                             modelIdentifier=model_description.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=logging_on)

    def call(self, function, *args):
        try:
            result = getattr(self.fmu, function)(*args)
            return 0 if result is None or not isinstance(result, int) else result
        except FMICallException as e:
            return e.status

    def start(self, start_values=None, vrs=None, stop_time=None):
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        for name, value in (start_values or {}).items():
            self.fmu.setReal([vrs[name]], [value])
        self.fmu.exitInitializationMode()

    def logged(self, *words):
        """True if one message contains every word."""
        return any(all(w in text for w in words) for _, _, text in self.messages)

    def free(self):
        self.fmu.freeInstance()


@pytest.fixture
def slave_factory(model_description, unzipped):
    created = []

    def make(**kwargs):
        slave = Slave(model_description, unzipped, **kwargs)
        created.append(slave)
        return slave

    yield make
    for slave in created:
        try:
            slave.free()
        except Exception:
            pass
