"""Running the FMUs' foreign binaries here: the platforms of `cargo xtask
dist`'s archives, how each one's programs are compiled and run on this
machine (natively, under Wine, under QEMU, or not at all), and the flight
plan that tests/c/flight.c flies on each.

The platform folders and file names come from the archives themselves
(`binaries/<platform>/<modelIdentifier>.<extension>`); what this module adds
is how to run them."""

import os
import pathlib
import shutil
import subprocess
from dataclasses import dataclass

from conftest import OFFICIAL, ROOT, require
from scenario_runs import load

C = ROOT / "tests/c"
WINE = "/usr/lib/wine/wine64"


@dataclass(frozen=True)
class Runner:
    """How a platform's programs are built and run on this x86-64 Linux machine."""
    fmi2: str          # the FMI 2.0 binaries folder
    fmi3: str          # the FMI 3.0 platform tuple
    compiler: str      # its C compiler (a cross compiler for the foreign ones)
    how: str           # "native", "Wine" or "QEMU"

    def compile(self, source, exe, extra=()):
        """Builds a C importer for this platform against the official headers."""
        flags = ["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", f"-I{OFFICIAL}", *extra]
        if self.how == "Wine":
            # dlopen over LoadLibrary; static, so that no MinGW runtime DLL is needed.
            flags = [f"-I{C / 'windows'}", *flags]
            libraries = ["-static", "-lpthread", "-lm"]
        else:
            libraries = ["-ldl", "-lm"]
        subprocess.run([require(self.compiler, PACKAGES[self.compiler]), *flags, str(source), "-o", str(exe),
                        *libraries], check=True)
        return exe

    def command(self, exe, *args):
        """The command line that runs a program built by `compile`."""
        if self.how == "Wine":
            return [require(WINE, "wine64"), str(exe), *map(str, args)]
        if self.how == "QEMU":
            return [require("qemu-aarch64", "qemu-user"), "-L", "/usr/aarch64-linux-gnu", str(exe), *map(str, args)]
        return [str(exe), *map(str, args)]

    def environment(self, prefix):
        """The environment of a run: Wine's own prefix under `prefix`, quiet."""
        if self.how == "Wine":
            return {**os.environ, "WINEPREFIX": str(prefix), "WINEDEBUG": "-all"}
        return dict(os.environ)

    def prepare(self, directory):
        """Puts what this platform's programs need beside them: under Wine
        8.0, the test-only stand-in for bcryptprimitives.dll."""
        if self.how == "Wine":
            stand_in = pathlib.Path(directory) / "bcryptprimitives.dll"
            if not stand_in.exists():
                subprocess.run([require(self.compiler, PACKAGES[self.compiler]), "-shared", "-O2",
                                str(C / "windows/bcryptprimitives.c"), "-o", str(stand_in)], check=True)


PACKAGES = {"gcc": "gcc", "x86_64-w64-mingw32-gcc": "gcc-mingw-w64-x86-64",
            "aarch64-linux-gnu-gcc": "gcc-aarch64-linux-gnu libc6-dev-arm64-cross"}

# The platforms whose binaries run here, the host first.
RUNNERS = [
    Runner("linux64", "x86_64-linux", "gcc", "native"),
    Runner("win64", "x86_64-windows", "x86_64-w64-mingw32-gcc", "Wine"),
    Runner("aarch64-linux", "aarch64-linux", "aarch64-linux-gnu-gcc", "QEMU"),
]
# Built, and checked without running them: nothing here loads a Mach-O.
BUILT_ONLY = {"darwin64": "x86_64-darwin", "aarch64-darwin": "aarch64-darwin"}


def flight_plan(model_description, parameters, signals, stop_time, h):
    """The plan file of tests/c/flight.c and the names of the outputs it
    records (every Real output): `parameters` ({name: value}, Real or
    Integer) set before initialization, `signals` ({input: [(t, value), ...]})
    each value set before the step that starts at its time."""
    variables = {v.name: v for v in model_description.modelVariables}
    lines = []
    for name, value in parameters.items():
        kind = "integer" if variables[name].type == "Integer" else "real"
        lines.append(f"{kind} {variables[name].valueReference} {float(value)!r}")
    outputs = [v for v in model_description.modelVariables if v.causality == "output" and v.type == "Real"]
    lines += [f"output {v.valueReference}" for v in outputs]
    lines.append(f"step {h!r} {round(stop_time / h)}")
    for name, signal in signals.items():
        for time, value in signal:
            lines.append(f"at {round(time / h)} {variables[name].valueReference} {value!r}")
    return "\n".join(lines) + "\n", [v.name for v in outputs]


def scenario_plan(name, model_description, extra_parameters=None):
    """The plan of a scenario of scenarios/, with further parameters."""
    scenario = load(name)
    parameters = {**scenario.parameters, **(extra_parameters or {})}
    return flight_plan(model_description, parameters, scenario.set_point_steps(), scenario.stop_time,
                       scenario.output_interval)


def read_flight(stdout, names):
    """The flight's rows as {output name: [values]} plus "time"."""
    columns = {name: [] for name in ["time", *names]}
    for line in stdout.splitlines():
        for name, word in zip(columns, line.split(), strict=True):
            columns[name].append(float.fromhex(word))
    return columns


def copy_binary(archive_dir, folder, identifier, destination):
    """The binary of `identifier` in an unpacked archive's `binaries/<folder>/`, copied to `destination`."""
    [binary] = (pathlib.Path(archive_dir) / "binaries" / folder).glob(f"{identifier}.*")
    target = pathlib.Path(destination) / binary.name
    shutil.copyfile(binary, target)
    return target
