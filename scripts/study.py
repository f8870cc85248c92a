"""Monte Carlo studies of the hexacopter FMU on Dask (studies/*.toml): many
flights of one scenario, each with its own draw of parameters, wind and
events, in batches on a Dask cluster, into one Parquet table with plots.

    python scripts/study.py studies/rotor_loss_dispersion.toml --fmu target/fmu/Hexacopter.fmu
    python scripts/study.py STUDY --fmu FMU --scheduler tcp://HOST:8786   # an existing cluster
    python scripts/study.py STUDY --fmu FMU --runs 100                    # fewer flights

From Python: `from study import run_study; table = run_study("studies/x.toml", fmu)`.

- Reproducible: flight i draws its values from a generator seeded by (study
  seed, i), so the table is the same whatever the number of workers or the
  order in which they finish.
- Each task is a batch of flights; a worker unpacks and instantiates the FMU
  once and resets it (fmi2Reset) between flights.
- Nothing is lost: a batch whose worker dies is run again by Dask elsewhere
  (its result does not depend on where it runs); a flight that fails (an FMU
  error, a value out of range) is a row with status "failed" and the message;
  every finished batch is written at once to `parts/`, and a study started
  again skips the batches already written (`--fresh` starts over).
"""

import argparse
import ctypes
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time
import tomllib
from dataclasses import dataclass

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from scenario import airframe, load  # noqa: E402

RECORDED = ["x", "y", "z", "roll", "pitch", "yaw"]
METRICS = ["final_position_error", "max_error_after_event", "max_tilt", "settling_time", "min_altitude",
           "heading_drift", "crashed", "success"]


@dataclass
class Study:
    name: str
    title: str
    scenario: str
    airframe: str | None
    runs: int
    seed: int
    batch: int
    stop_time: float
    step: float
    samples: dict
    radius: float
    settle_radius: float


def load_study(path):
    data = tomllib.loads(pathlib.Path(path).read_text())
    metrics = data.get("metrics", {})
    return Study(name=data["name"], title=data["title"], scenario=data["scenario"], airframe=data.get("airframe"),
                 runs=int(data["runs"]), seed=int(data["seed"]), batch=int(data.get("batch", 20)),
                 stop_time=float(data["stop_time"]), step=float(data["communication_step"]),
                 samples=data["samples"], radius=float(metrics.get("radius", 1.0)),
                 settle_radius=float(metrics.get("settle_radius", 0.1)))


def draw(study, index):
    """The values of flight `index`: its own generator, seeded by (study seed, index)."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([study.seed, index])))
    values = {}
    for name in sorted(study.samples):
        s = study.samples[name]
        if s["distribution"] == "uniform":
            values[name] = float(rng.uniform(s["low"], s["high"]))
        elif s["distribution"] == "normal":
            values[name] = float(rng.normal(s["mean"], s["std"]))
        elif s["distribution"] == "choice":
            values[name] = s["values"][int(rng.integers(len(s["values"])))]
        else:
            raise ValueError(f"sample {name}: unknown distribution {s['distribution']!r}")
    return values


def flight_plan(study, values, nominal):
    """Start values and time-stamped input changes of one flight."""
    scenario = load(study.scenario, airframe=study.airframe)
    parameters = dict(scenario.parameters)
    kinds = {study.samples[n]["kind"]: n for n in study.samples}
    for name, s in study.samples.items():
        if s["kind"] == "scale":
            for p in s["parameters"]:
                parameters[p] = parameters.get(p, nominal[p]) * values[name]
        elif s["kind"] == "parameter":
            parameters[s["parameter"]] = values[name]
    events = [dict(row) for row in scenario.set_points]
    if "lost_rotor" in kinds or "loss_time" in kinds:
        events = [{k: v for k, v in row.items() if not k.startswith("rotor_health")} for row in events]
        rotor = int(values[kinds["lost_rotor"]]) if "lost_rotor" in kinds else 1
        at = float(values[kinds["loss_time"]]) if "loss_time" in kinds else 15.0
        events.append({"time": at, f"rotor_health[{rotor}]": 0.0})
    event_time = max((r["time"] for r in events if any(k.startswith("rotor_health") for k in r)), default=0.0)
    if "wind_speed" in kinds:
        speed = values[kinds["wind_speed"]]
        direction = values.get(kinds.get("wind_direction"), 0.0)
        events.append({"time": 0.0, "wind_x": -speed * math.cos(direction), "wind_y": -speed * math.sin(direction)})
    events.sort(key=lambda r: r["time"])
    return parameters, events, event_time


# ---------------------------------------------------------------- the worker side

_FMUS = {}  # per worker process: FMU path -> (slave, variables, nominal start values, its log)

# The FMU logs with the format "%s" and the message as its one variadic
# argument, which on x86-64 arrives as a sixth fixed pointer argument.
_LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                           ctypes.c_char_p)


def _slave(fmu_path):
    """This process's instance of the FMU: unpacked and instantiated once,
    its error messages kept for the rows of failed flights."""
    if fmu_path not in _FMUS:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
        md = read_model_description(fmu_path)
        directory = tempfile.mkdtemp(prefix="study-fmu-")
        extract(fmu_path, directory)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName=f"study-{os.getpid()}")
        log = []

        def logger(env, instance, status, category, fmt, text):
            if status >= 3:  # fmi2Error, fmi2Fatal
                log.append(text.decode(errors="replace"))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = ctypes.cast(_LOGGER(logger), fmi2CallbackLoggerTYPE)
        callbacks._keep = callbacks.logger  # the callback must outlive the instance
        slave.instantiate(callbacks=callbacks)
        variables = {v.name: v for v in md.modelVariables}
        nominal = {v.name: float(v.start) for v in md.modelVariables
                   if v.start is not None and v.type == "Real"}
        _FMUS[fmu_path] = (slave, variables, nominal, log, callbacks)
    return _FMUS[fmu_path][:4]


def _set(slave, variables, name, value):
    v = variables[name]
    if v.type == "Real":
        slave.setReal([v.valueReference], [float(value)])
    elif v.type == "Integer":
        slave.setInteger([v.valueReference], [int(value)])
    else:
        slave.setBoolean([v.valueReference], [bool(value)])


def metrics(study, t, r, event_time, target):
    """The metrics of one flight from its recorded outputs."""
    d = np.sqrt((r["x"] - target[0]) ** 2 + (r["y"] - target[1]) ** 2 + (r["z"] - target[2]) ** 2)
    after = t >= event_time
    tilt = np.degrees(np.arccos(np.clip(np.cos(r["roll"]) * np.cos(r["pitch"]), -1, 1)))
    airborne = t >= 5.0
    unsettled = np.nonzero(d > study.settle_radius)[0]
    settling = float(t[unsettled[-1]]) if len(unsettled) else 0.0
    if len(unsettled) and unsettled[-1] == len(t) - 1:
        settling = math.inf
    yaw = np.unwrap(r["yaw"][after])
    crashed = bool(not np.all(np.isfinite(d)) or np.min(r["z"][airborne]) < 0.05)
    out = {
        "final_position_error": float(d[-1]),
        "max_error_after_event": float(np.max(d[after])),
        "max_tilt": float(np.max(tilt)),
        "settling_time": settling,
        "min_altitude": float(np.min(r["z"][airborne])),
        "heading_drift": float(np.degrees(np.max(np.abs(yaw - yaw[0])))) if len(yaw) else 0.0,
        "crashed": crashed,
    }
    out["success"] = bool(not crashed and out["max_error_after_event"] <= study.radius)
    return out


def fly(study, fmu_path, index):
    """Flight `index`: its row (run, drawn values, metrics, status, message)
    and the seconds spent inside FMI calls."""
    values = draw(study, index)
    row = {"run": index, **values, **{m: math.nan for m in METRICS[:-2]}, "crashed": False, "success": False,
           "status": "ok", "message": ""}
    fmi_seconds = 0.0
    log = []
    try:
        slave, variables, nominal, log = _slave(fmu_path)
        log.clear()
        parameters, events, event_time = flight_plan(study, values, nominal)
        target = (10.0, 5.0, 5.0)
        for row_ in events:
            target = tuple(row_.get(k, target[i]) for i, k in enumerate(("x_ref", "y_ref", "z_ref")))
        clock = time.perf_counter()
        slave.reset()
        slave.setupExperiment(startTime=0.0, stopTime=study.stop_time)
        for name, value in parameters.items():
            _set(slave, variables, name, value)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        fmi_seconds += time.perf_counter() - clock
        steps = round(study.stop_time / study.step)
        refs = [variables[n].valueReference for n in RECORDED]
        out = np.empty((steps, len(RECORDED)))
        pending = list(events)
        for k in range(steps):
            t = k * study.step
            started = time.perf_counter()
            while pending and pending[0]["time"] <= t + 1e-9:
                for name, value in pending.pop(0).items():
                    if name != "time":
                        _set(slave, variables, name, value)
            slave.doStep(currentCommunicationPoint=t, communicationStepSize=study.step)
            out[k] = slave.getReal(refs)
            fmi_seconds += time.perf_counter() - started
        times = (np.arange(steps) + 1) * study.step
        row |= metrics(study, times, {n: out[:, i] for i, n in enumerate(RECORDED)}, event_time, target)
    except Exception as e:  # an FMU error or a value it refuses: a failed run, not a failed study
        row["status"] = "failed"
        row["message"] = "; ".join([*log, f"{type(e).__name__}: {e}"])
    return row, fmi_seconds


def run_batch(study_path, fmu_path, indices):
    """One task: flights `indices`; returns their rows and the batch's timing."""
    study = load_study(study_path)
    started = time.perf_counter()
    rows, fmi = [], 0.0
    for i in indices:
        row, seconds = fly(study, fmu_path, i)
        rows.append(row)
        fmi += seconds
    return rows, {"task_seconds": time.perf_counter() - started, "fmi_seconds": fmi, "flights": len(indices)}


# ---------------------------------------------------------------- the client side

def _write_part(rows, path):
    import pyarrow as pa
    import pyarrow.parquet as pq
    tmp = path.with_suffix(".tmp")
    pq.write_table(pa.Table.from_pylist(rows), tmp)
    os.replace(tmp, path)  # a part is there whole or not at all


def _progress(done, total, started, width=40):
    filled = int(width * done / max(total, 1))
    rate = done / max(time.perf_counter() - started, 1e-9)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} batches ({rate:.2f}/s)")
    sys.stderr.flush()


def run_study(study_path, fmu_path, out=None, scheduler=None, workers=None, runs=None, fresh=False,
              max_batches=None, processes=True, cluster=None):
    """Runs the study (on `cluster`, or a scheduler address, or a new
    LocalCluster of `workers` processes, one thread each) and returns the
    results table (pyarrow) and the timing of what was run now."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    from dask.distributed import Client, LocalCluster, as_completed

    study = load_study(study_path)
    n = runs or study.runs
    out = pathlib.Path(out or ROOT / "results" / "studies" / study.name)
    parts = out / "parts"
    if fresh and parts.exists():
        shutil.rmtree(parts)
    parts.mkdir(parents=True, exist_ok=True)
    batches = [list(range(s, min(s + study.batch, n))) for s in range(0, n, study.batch)]
    todo = [(k, b) for k, b in enumerate(batches) if not (parts / f"batch_{k:05d}.parquet").exists()]
    if max_batches is not None:
        todo = todo[:max_batches]
    own = None
    if cluster is None and scheduler is None:
        own = cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=processes)
    timing = {"task_seconds": 0.0, "fmi_seconds": 0.0, "flights": 0, "workers": 0}
    started = time.perf_counter()
    try:
        with Client(scheduler or cluster) as client:
            timing["workers"] = len(client.scheduler_info()["workers"])
            futures = {client.submit(run_batch, str(study_path), str(fmu_path), b, key=f"{study.name}-{k}-{n}"): k
                       for k, b in todo}
            done = len(batches) - len(todo)
            _progress(done, len(batches), started)
            for future in as_completed(futures):
                rows, t = future.result()
                _write_part(rows, parts / f"batch_{futures[future]:05d}.parquet")
                for key in ("task_seconds", "fmi_seconds", "flights"):
                    timing[key] += t[key]
                done += 1
                _progress(done, len(batches), started)
            sys.stderr.write("\n")
    finally:
        if own is not None:
            own.close()
    timing["wall_seconds"] = time.perf_counter() - started
    written = [parts / f"batch_{k:05d}.parquet" for k in range(len(batches))]
    if not all(p.exists() for p in written):
        return None, timing  # stopped early (max_batches): run again to finish
    table = pa.concat_tables([pq.read_table(p) for p in written], promote_options="default").sort_by("run")
    pq.write_table(table, out / "results.parquet")
    plot(table, study, out)
    return table, timing


def plot(table, study, out):
    """Histograms of the metrics, each metric against each drawn value, the success rate."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = np.array(table.column("status").to_pylist()) == "ok"
    shown = ["final_position_error", "max_error_after_event", "max_tilt", "heading_drift", "min_altitude"]
    fig, axes = plt.subplots(1, len(shown), figsize=(4 * len(shown), 3.5))
    for ax, m in zip(axes, shown):
        values = np.array(table.column(m).to_pylist(), dtype=float)[ok]
        ax.hist(values[np.isfinite(values)], bins=30)
        ax.set(title=m.replace("_", " "), ylabel="flights")
    fig.suptitle(f"{study.title}: {len(table)} flights")
    fig.tight_layout()
    fig.savefig(out / "histograms.png", dpi=100)
    plt.close(fig)
    drawn = sorted(study.samples)
    fig, axes = plt.subplots(len(shown), len(drawn), figsize=(3 * len(drawn), 2.6 * len(shown)), squeeze=False)
    success = np.array(table.column("success").to_pylist())
    for i, m in enumerate(shown):
        y = np.array(table.column(m).to_pylist(), dtype=float)
        for j, s in enumerate(drawn):
            x = np.array(table.column(s).to_pylist(), dtype=float)
            ax = axes[i][j]
            ax.scatter(x[success], y[success], s=4, c="tab:blue", label="held")
            ax.scatter(x[~success], y[~success], s=4, c="tab:red", label="lost")
            if i == len(shown) - 1:
                ax.set_xlabel(s.replace("_", " "))
            if j == 0:
                ax.set_ylabel(m.replace("_", " "))
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "metrics_vs_samples.png", dpi=90)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    rate = success.mean() if len(success) else 0.0
    ax.bar(["held (within %.1f m)" % study.radius, "lost or crashed", "failed runs"],
           [success.sum(), (~success & ok).sum(), (~ok).sum()], color=["tab:blue", "tab:red", "gray"])
    ax.set(title=f"{study.title}: success rate {100 * rate:.1f} %", ylabel="flights")
    fig.tight_layout()
    fig.savefig(out / "success_rate.png", dpi=100)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("study")
    parser.add_argument("--fmu", default=str(ROOT / "target/fmu/Hexacopter.fmu"))
    parser.add_argument("--out")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler, e.g. tcp://HOST:8786")
    parser.add_argument("--workers", type=int, help="workers of the local cluster (default: one per core)")
    parser.add_argument("--runs", type=int, help="flights (default: the study's)")
    parser.add_argument("--fresh", action="store_true", help="forget the batches written by an earlier run")
    args = parser.parse_args()
    table, timing = run_study(args.study, args.fmu, out=args.out, scheduler=args.scheduler, workers=args.workers,
                              runs=args.runs, fresh=args.fresh)
    success = np.array(table.column("success").to_pylist())
    failed = sum(s != "ok" for s in table.column("status").to_pylist())
    flights = timing["flights"]
    print(f"{len(table)} flights ({flights} run now on {timing['workers']} workers in {timing['wall_seconds']:.1f} s: "
          f"{flights / max(timing['wall_seconds'], 1e-9):.1f} flights/s); held within the radius: "
          f"{100 * success.mean():.1f} %; failed runs: {failed}")


if __name__ == "__main__":
    # Run as the module `study`, not `__main__`: Dask pickles `run_batch` by
    # its module's name, and workers can import `study` but not our `__main__`.
    import study as _study

    _study.main()
