"""Flights per second of a study on 1 and on 2 workers of a local Dask
cluster, and where a flight's time goes: inside the FMI calls (the FMU and
ctypes), in fmpy and the study's Python loop, in Dask.

    python benches/study_throughput.py target/fmu/Hexacopter.fmu [flights]
"""

import pathlib
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import study as st  # noqa: E402


def fmu_seconds_per_flight(fmu, study):
    """The FMU's own time in one flight: its 10 ms steps called straight
    through ctypes, less the cost of a ctypes call that does nothing."""
    import ctypes
    import time
    slave, variables, nominal, _ = st._slave(fmu)
    parameters, events, _ = st.flight_plan(study, st.draw(study, 0), nominal)
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    for name, value in parameters.items():
        st._set(slave, variables, name, value)
    for row in events[:1]:
        for name, value in row.items():
            if name != "time":
                st._set(slave, variables, name, value)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    steps = round(study.stop_time / study.step)
    step, c = ctypes.c_double(study.step), slave.component
    started = time.perf_counter()
    for k in range(steps):
        slave.fmi2DoStep(c, ctypes.c_double(k * study.step), step, 1)
    stepping = time.perf_counter() - started
    started = time.perf_counter()
    for _ in range(steps):
        slave.fmi2GetTypesPlatform()
    nothing = time.perf_counter() - started
    return stepping - nothing


def main():
    fmu = sys.argv[1]
    flights = int(sys.argv[2]) if len(sys.argv) > 2 else 80
    path = ROOT / "studies" / "rotor_loss_dispersion.toml"
    rates = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as out:
            _, t = st.run_study(path, fmu, out=out, workers=workers, runs=flights)
        rates[workers] = t["flights"] / t["wall_seconds"]
        busy = t["wall_seconds"] * t["workers"]
        fmi, python = t["fmi_seconds"] / busy, (t["task_seconds"] - t["fmi_seconds"]) / busy
        print(f"{workers} worker(s): {t['flights']} flights in {t['wall_seconds']:.1f} s = {rates[workers]:.2f} "
              f"flights/s; per flight {busy / t['flights']:.3f} worker-s: FMI calls {100 * fmi:.1f} %, "
              f"fmpy and the study's loop {100 * python:.1f} %, Dask and idle {100 * (1 - fmi - python):.1f} %")
    print(f"speed-up of 2 workers over 1: {rates[2] / rates[1]:.2f}")
    own = fmu_seconds_per_flight(fmu, st.load_study(path))
    print(f"the FMU's own time per flight (4500 steps of 10 ms, straight through ctypes): {own * 1e3:.1f} ms "
          f"of {1e3 / rates[1]:.1f} ms per flight on one worker: {100 * own * rates[1]:.0f} %; the rest is fmpy, "
          f"ctypes and the study's loop, and Dask's share above")
    per_flight = 1 / rates[1]
    print(f"10^5 flights on 100 cores (one worker each, as measured here): about "
          f"{1e5 * per_flight / 100 / 60:.0f} min")


if __name__ == "__main__":
    main()
