"""Flights per second of a study on a local Dask cluster, in one run: the
scenario flights stepped through fmpy's methods (the reference loop) on one
worker, then straight through ctypes (the study's default loop) on 1 and on 2
workers; where a flight's time goes (inside the FMI calls, in the study's
Python, in Dask), the FMU's own share of a flight for each loop, and whether
the two loops wrote the same table.

    python benches/study_throughput.py target/fmu/Hexacopter.fmu [flights]
"""

import ctypes
import pathlib
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import study as st  # noqa: E402

STUDY = ROOT / "studies" / "rotor_loss_dispersion.toml"


def fmu_seconds_per_flight(fmu, study, flights):
    """The FMU's own work in each flight: the time of its fmi2DoStep of 10 ms
    and fmi2GetReal of the recorded outputs at every step (the FMU's work of
    a flight, nothing else), called straight through ctypes as the ctypes
    loop calls them, with the flight's events set at their steps (outside the
    timed loops), less the time of the same loop calling in their place a
    ctypes function that does nothing (fmi2GetTypesPlatform, which returns a
    constant, bound with the same argument types and given the same
    arguments; its result is compared as a status is). For each of the
    study's flights 0 to `flights` - 1, those the bench flies (a flight's own
    time depends on its draw): the lists of its own seconds and of the
    seconds of the loop with the empty function."""
    empty = {}
    own, calls = [], []
    for index in range(flights):
        slave, variables, events, _, _, _ = st.start_scenario(study, fmu, st.draw(study, index))
        steps, h = round(study.stop_time / study.step), study.step
        f = st.flight_arrays(slave, variables, steps, h)
        fs = f.functions
        if not empty:
            for name, real in (("do_step", fs.do_step), ("get", fs.get)):
                e = slave.dll["fmi2GetTypesPlatform"]
                e.argtypes, e.restype = real.argtypes, ctypes.c_int
                empty[name] = e
        c, step, refs, count, true = fs.component, f.step, f.refs, f.count, fs.true
        due = st.event_steps(events, steps, h)
        starts = [k for k, _ in due]
        # The empty function returns its string's address cut to an int: compared as a status is,
        # to a bound it never exceeds.
        loops = []
        for do_step, get_real, worst in ((fs.do_step, fs.get, 1), (empty["do_step"], empty["get"], 2 ** 31)):
            seconds = 0.0
            pending = list(due)
            for start, stop in zip([0, *starts], [*starts, steps]):
                while pending and pending[0][0] == start:
                    for name, value in pending.pop(0)[1].items():
                        if name != "time":
                            st._set(slave, variables, name, value)
                times, rows = f.times[start:stop], f.rows[start:stop]
                started = time.perf_counter()
                for t, row in zip(times, rows):
                    if do_step(c, t, step, true) > worst:
                        raise RuntimeError("fmi2DoStep failed")
                    if get_real(c, refs, count, row) > worst:
                        raise RuntimeError("fmi2GetReal failed")
                seconds += time.perf_counter() - started
            loops.append(seconds)
        own.append(loops[0] - loops[1])
        calls.append(loops[1])
    return own, calls


def measure(fmu, flights, loop, workers):
    """One study of `flights` flights on a new local cluster; its table and timing."""
    with tempfile.TemporaryDirectory() as out:
        table, t = st.run_study(STUDY, fmu, out=out, workers=workers, runs=flights, loop=loop)
    rate = t["flights"] / t["wall_seconds"]
    busy = t["wall_seconds"] * t["workers"]
    fmi, python = t["fmi_seconds"] / busy, (t["task_seconds"] - t["fmi_seconds"]) / busy
    print(f"{loop} loop, {workers} worker(s): {t['flights']} flights in {t['wall_seconds']:.1f} s = {rate:.2f} "
          f"flights/s; per flight {1e3 * busy / t['flights']:.1f} worker-ms: FMI calls {100 * fmi:.1f} %, "
          f"the study's Python {100 * python:.1f} %, Dask and idle {100 * (1 - fmi - python):.1f} %")
    return table, rate


def main():
    fmu = sys.argv[1]
    flights = int(sys.argv[2]) if len(sys.argv) > 2 else 80
    reference, fmpy_rate = measure(fmu, flights, "fmpy", 1)
    table, one = measure(fmu, flights, "ctypes", 1)
    _, two = measure(fmu, flights, "ctypes", 2)
    print(f"the two loops' tables are equal: {table.equals(reference)}")
    print(f"ctypes loop over fmpy loop, one worker: {one / fmpy_rate:.2f} (goal 2.5)")
    print(f"speed-up of 2 workers over 1, ctypes loop: {two / one:.2f} (goal 1.8)")
    study = st.load_study(STUDY)
    each, calls = fmu_seconds_per_flight(fmu, study, flights)
    own, steps = sum(each) / flights, round(study.stop_time / study.step)
    print(f"the FMU's own time per flight (its {steps} fmi2DoStep of 10 ms and fmi2GetReal straight through "
          f"ctypes): mean {1e3 * own:.1f} ms over the {flights} flights, from {1e3 * min(each):.1f} to "
          f"{1e3 * max(each):.1f} ms; the same loop calling an empty function: {1e3 * sum(calls) / flights:.1f} ms "
          f"({1e6 * sum(calls) / flights / (2 * steps):.2f} us a call)")
    for loop, rate in (("fmpy", fmpy_rate), ("ctypes", one)):
        print(f"the FMU's own share of a flight, {loop} loop: {own * 1e3:.1f} ms of {1e3 / rate:.1f} ms per flight "
              f"on one worker: {100 * own * rate:.0f} %" + (" (goal 75 %)" if loop == "ctypes" else ""))
    print(f"the most a loop could gain over the fmpy loop here, calling the FMU at no cost at all: "
          f"{1 / (own * fmpy_rate):.2f} (the fmpy loop's time per flight over the FMU's own)")
    print(f"10^5 flights on 100 cores (one worker each at the ctypes loop's rate here): about "
          f"{1e5 / one / 100 / 60:.1f} min")


if __name__ == "__main__":
    main()
