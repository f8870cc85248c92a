"""Importer overhead: the wall time of the paper's scenarios through fmpy,
split into the time spent in the FMI calls (the FMU's functions, with
ctypes and fmpy's thin method around each) and fmpy's own, for

- section 4.1 (50 s) in Co-Simulation: as `cargo xtask bench` reports it
  (6 outputs every 10 ms), then recording every output (fmpy's default),
  one output, and with 100 ms communication steps (the controller keeps its
  own 1 ms clock, so the flight is the same);
- section 4.2 (30 s) in Model Exchange (CVode), where every controller
  sample is a time event handled in fmpy's Python loop: control_period 1 ms
  (the default) and 10 ms, outputs recorded at every event (fmpy's default)
  or only every 10 ms, and one output.

    .venv/bin/python benches/scenario_wall_time.py target/fmu/Hexacopter.fmu [--repeats 3] [--stop-time S]

Each case is flown --repeats times plainly, for its wall time, and as many
times with every FMI function wrapped in a timer, for the time inside them
(Model Exchange makes about 95 FMI calls per controller sample, and the
wrappers' own cost would otherwise count as fmpy's); the best of each.
--stop-time shortens every flight (a quick check that the script runs).
"""

import argparse
import contextlib
import io
import pathlib
import shutil
import sys
import tempfile
import time

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model, FMU2Slave

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))
from scenario import load  # noqa: E402

SIX = ["x", "y", "z", "roll", "pitch", "yaw"]

# (what, scenario, interface, simulate_fmu arguments, start values) of each case.
CASES = [
    ("section 4.1, CS, 6 outputs every 10 ms (as `cargo xtask bench`)", "section_4_1", "CoSimulation",
     {"output": SIX}, {}),
    ("section 4.1, CS, every output (fmpy's default)", "section_4_1", "CoSimulation", {"output": None}, {}),
    ("section 4.1, CS, one output (z)", "section_4_1", "CoSimulation", {"output": ["z"]}, {}),
    ("section 4.1, CS, 6 outputs, 100 ms communication steps", "section_4_1", "CoSimulation",
     {"output": SIX, "output_interval": 0.1}, {}),
    ("section 4.2, ME, control_period 1 ms, 6 outputs at every event (fmpy's default)", "section_4_2",
     "ModelExchange", {"output": SIX}, {}),
    ("section 4.2, ME, control_period 10 ms, 6 outputs at every event", "section_4_2", "ModelExchange",
     {"output": SIX}, {"control_period": 0.01}),
    ("section 4.2, ME, control_period 1 ms, 6 outputs every 10 ms only (record_events=False)", "section_4_2",
     "ModelExchange", {"output": SIX, "record_events": False}, {}),
    ("section 4.2, ME, control_period 1 ms, one output (z) every 10 ms only", "section_4_2", "ModelExchange",
     {"output": ["z"], "record_events": False}, {}),
]


def run(fmu_path, md, directory, interface, arguments, timing):
    """One flight through simulate_fmu, with `timing` on an instance whose
    every FMI function is timed: (wall s, s inside FMI calls, the calls of
    each function, result)."""
    kind, description = (FMU2Slave, md.coSimulation) if interface == "CoSimulation" else (FMU2Model, md.modelExchange)
    fmu = kind(guid=md.guid, unzipDirectory=directory, modelIdentifier=description.modelIdentifier)
    inside, calls = [0.0], {}

    def timed(name, function):
        def call(*args):
            started = time.perf_counter()
            try:
                return function(*args)
            finally:
                inside[0] += time.perf_counter() - started
                calls[name] = calls.get(name, 0) + 1
        return call

    if timing:  # every FMI function fmpy calls goes through these attributes
        for attribute in [a for a in dir(fmu) if a.startswith("fmi2")]:
            setattr(fmu, attribute, timed(attribute, getattr(fmu, attribute)))
    started = time.perf_counter()
    fmu.instantiate()
    # fmpy prints a warning for each input the scenario leaves alone, once per run: not in the table.
    with contextlib.redirect_stdout(io.StringIO()):
        result = simulate_fmu(fmu_path, fmu_instance=fmu, model_description=md, **arguments)
    total = time.perf_counter() - started
    fmu.freeInstance()
    return total, inside[0], calls, result


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", nargs="?", default="target/fmu/Hexacopter.fmu")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each case, plain and timed; the best is kept")
    parser.add_argument("--stop-time", type=float, help="fly every case only this long (s)")
    args = parser.parse_args()
    md = read_model_description(args.fmu)
    directory = tempfile.mkdtemp()
    extract(args.fmu, directory)
    print("| run | simulated | wall | in FMI calls (ctypes and fmpy's method around each included) | fmpy | FMI calls "
          "| rows recorded |")
    print("|---|---|---|---|---|---|---|")
    by_function = {}
    try:
        for what, name, interface, options, starts in CASES:
            scenario = load(name)
            arguments = scenario.fmpy_arguments() | {"fmi_type": interface} | options
            arguments["start_values"] = arguments["start_values"] | starts
            if args.stop_time is not None:
                arguments["stop_time"] = min(args.stop_time, scenario.stop_time)
            flown = [run(args.fmu, md, directory, interface, arguments, timing) for timing in (False, True)
                     for _ in range(args.repeats)]
            total, _, _, result = min(flown[:args.repeats], key=lambda r: r[0])
            _, fmu_time, calls, _ = min(flown[args.repeats:], key=lambda r: r[1])
            print(f"| {what} | {arguments['stop_time']:g} s | {total * 1e3:.1f} ms | {fmu_time * 1e3:.1f} ms "
                  f"({100 * fmu_time / total:.0f} %) | {(total - fmu_time) * 1e3:.1f} ms | {sum(calls.values())} | "
                  f"{len(result)} |")
            if interface == "ModelExchange" and not by_function:
                by_function = {f: n / (arguments["stop_time"] / 1e-3) for f, n in calls.items()}
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    print(f"\nbest of {args.repeats} runs each, plain for the wall time and timed for the FMI calls; fmpy's share "
          "is the wall time less the FMI calls")
    print("\nFMI calls per 1 ms controller sample in the first Model Exchange case: " + ", ".join(
        f"{f} {n:.1f}" for f, n in sorted(by_function.items(), key=lambda item: -item[1]) if n >= 0.05))


if __name__ == "__main__":
    main()
