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
    per_flight = 1 / rates[1]
    print(f"10^5 flights on 100 cores (one worker each, as measured here): about "
          f"{1e5 * per_flight / 100 / 60:.0f} min")


if __name__ == "__main__":
    main()
