"""Wall time of the paper's section 4.1 scenario (50 s) through fmpy, split
into the time spent inside the FMU's functions and fmpy's own.

    .venv/bin/python benches/scenario_wall_time.py target/fmu/Hexacopter.fmu
"""

import pathlib
import shutil
import sys
import tempfile
import time

from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "scripts"))
from scenario import load  # noqa: E402


def main(fmu_path, name="section_4_1", repeats=5):
    md = read_model_description(fmu_path)
    directory = tempfile.mkdtemp()
    extract(fmu_path, directory)
    scenario = load(name)
    best = None
    for _ in range(repeats):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.coSimulation.modelIdentifier)
        inside = [0.0, 0]

        def timed(function):
            def call(*args):
                started = time.perf_counter()
                try:
                    return function(*args)
                finally:
                    inside[0] += time.perf_counter() - started
                    inside[1] += 1
            return call

        # Every FMI function fmpy calls goes through these attributes.
        for attribute in [a for a in dir(fmu) if a.startswith("fmi2")]:
            setattr(fmu, attribute, timed(getattr(fmu, attribute)))
        started = time.perf_counter()
        fmu.instantiate()
        simulate_fmu(fmu_path, fmu_instance=fmu, output=["x", "y", "z", "roll", "pitch", "yaw"],
                     **scenario.fmpy_arguments())
        total = time.perf_counter() - started
        fmu.freeInstance()
        if best is None or total < best[0]:
            best = (total, inside[0], inside[1])
    shutil.rmtree(directory, ignore_errors=True)
    total, fmu_time, calls = best
    print(f"{scenario.title}, {scenario.stop_time:g} s simulated, best of {repeats}: {total * 1e3:.1f} ms wall, "
          f"{fmu_time * 1e3:.1f} ms ({100 * fmu_time / total:.0f} %) inside {calls} FMI calls "
          f"(ctypes included), {(total - fmu_time) * 1e3:.1f} ms in fmpy")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "target/fmu/Hexacopter.fmu")
