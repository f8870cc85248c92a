"""Monte Carlo studies of the hexacopter FMU on Dask (studies/*.toml): many
flights of one scenario, or of one coupled system (an SSP: the plant, the
controller FMU and the wind FMU), each with its own draw of parameters, wind
and events, in batches on a Dask cluster, into one Parquet table with plots.

    python scripts/study.py studies/rotor_loss_dispersion.toml --fmu target/fmu/Hexacopter.fmu
    python scripts/study.py studies/closed_loop_dispersion.toml       # a system study (--fmu unused)
    python scripts/study.py STUDY --fmu FMU --scheduler tcp://HOST:8786   # an existing cluster
    python scripts/study.py STUDY --fmu FMU --runs 100                    # fewer flights

From Python: `from study import run_study; table, timing = run_study("studies/x.toml", fmu)`.
Every key of a study file, the metrics and the results: docs/studies.md.

- A study flies either `scenario = NAME` (scenarios/NAME.toml, the one FMU
  of --fmu) or `system = NAME` (systems/NAME.ssp, or the path of an .ssp,
  built by `cargo xtask fmu`; its FMUs are those inside it). In a system
  study the drawn parameters are named with their component, as
  "plant.mass" or "controller.Kp_roll"; the SSD's parameter bindings are
  applied first, then the drawn values; wind_speed and wind_direction set
  the mean wind of the component that has `mean_wind_speed`; a lost rotor
  drops `rotor_health[i]` of every component that has it (the plant's
  physics and the controller's allocation, a perfect fault detection as in
  a scenario). The FMUs step in a fixed-step Jacobi loop over the SSD's
  connections, as the masters of scripts/closed_loop.py do (the same
  results as their fmpy and libcosim runs, to the last bit), at the SSD's
  step unless the study gives one.
- Reproducible: flight i draws its values from a generator seeded by (study
  seed, i), so the table is the same whatever the number of workers or the
  order in which they finish.
- Each task is a batch of flights; a worker unpacks and instantiates each
  FMU once and resets it (fmi2Reset) between flights.
- A scenario flight steps straight through ctypes (fmi2DoStep, then
  fmi2GetReal of the recorded outputs into that step's row of a
  preallocated array); `--loop fmpy` steps through fmpy's FMU2Slave methods
  instead, the reference, which gives the same table bit for bit, slower.
- Nothing is lost: a batch whose worker dies is run again by Dask elsewhere
  (its result does not depend on where it runs); a flight that fails (an FMU
  error, a value out of range) is a row with status "failed" and the message;
  every finished batch is written at once to `parts/`, and a study started
  again skips the batches already written with their runs (`--fresh` starts
  over).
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
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(pathlib.Path(__file__).parent))
from closed_loop import SSD, read_system  # noqa: E402
from scenario import airframe, load  # noqa: E402

RECORDED = ["x", "y", "z", "roll", "pitch", "yaw"]
METRICS = ["final_position_error", "max_error_after_event", "max_tilt", "settling_time", "min_altitude",
           "heading_drift", "error_counted_from", "max_counted_error", "crashed", "success"]
# A system with a battery also records the plant's electrics and the
# battery's state, for the energy metrics (scripts/endurance.py).
ENERGY_RECORDED = {"plant": ["bus_current", "thrust_available"], "battery": ["cut_off", "state_of_charge"]}
ENERGY_METRICS = ["endurance", "hover_current", "state_of_charge_at_cut_off", "margin_at_cut_off"]


@dataclass
class Study:
    name: str
    title: str
    scenario: str | None  # the scenario flown, or None for a system study
    airframe: str | None
    runs: int
    seed: int
    batch: int
    stop_time: float
    step: float
    samples: dict
    radius: float
    settle_radius: float
    system: str | None = None  # the path of the SSP flown, or None for a scenario study
    # From when the position error counts for `success`: "arrival", "event", a time (s), or None for the
    # default, "event" in a flight with an event and "arrival" in one without.
    error_from: str | float | None = None
    # The scenario as read (scenario.load), once per Study: once per batch on a worker (`run_batch` reads the study).
    loaded: object = field(default=None, repr=False, compare=False)


KINDS = {"scale", "offset", "parameter", "wind_speed", "wind_direction", "lost_rotor", "loss_time", "outage_time",
         "outage_duration"}
DISTRIBUTIONS = {"uniform": ("low", "high"), "normal": ("mean", "std"), "choice": ("values",),
                 "integer": ("low", "high")}


def system_path(name_or_path):
    """systems/NAME.ssp for a bare name, else the path given."""
    path = pathlib.Path(name_or_path)
    return (path if path.suffix else ROOT / "systems" / f"{name_or_path}.ssp").resolve()


def check_samples(path, samples):
    """Every sample has a known kind and distribution with its keys, so that
    a mistyped study fails at once rather than in every flight."""
    for name, s in samples.items():
        if s.get("kind") not in KINDS:
            raise ValueError(f"{path}: sample {name}: kind {s.get('kind')!r} is not one of {', '.join(sorted(KINDS))}")
        keys = DISTRIBUTIONS.get(s.get("distribution"))
        if keys is None:
            raise ValueError(f"{path}: sample {name}: unknown distribution {s.get('distribution')!r}")
        needed = [*keys, *{"scale": ["parameters"], "offset": ["parameters"],
                           "parameter": ["parameter"]}.get(s["kind"], [])]
        missing = [k for k in needed if k not in s]
        if missing:
            raise ValueError(f"{path}: sample {name}: missing {', '.join(missing)}")


METRIC_KEYS = {"radius", "settle_radius", "error_from"}
ERROR_FROM = ("arrival", "event")


def check_metrics(path, metrics, stop_time):
    """The [metrics] table's keys and values, so that a mistyped one fails at
    once rather than silently counting the error from elsewhere; returns
    `error_from` as a string, a float or None (the default)."""
    unknown = sorted(set(metrics) - METRIC_KEYS)
    if unknown:
        raise ValueError(f"{path}: [metrics]: unknown key {', '.join(map(repr, unknown))}; "
                         f"the keys are {', '.join(sorted(METRIC_KEYS))}")
    for key in ("radius", "settle_radius"):
        value = metrics.get(key, 1.0)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.0 < value < math.inf:
            raise ValueError(f"{path}: [metrics] {key} = {value!r}: give a distance in m, > 0")
    error_from = metrics.get("error_from")
    if error_from is None or error_from in ERROR_FROM:
        return error_from
    # bool is an int to Python, but `error_from = true` is no time.
    if not isinstance(error_from, bool) and isinstance(error_from, (int, float)) and 0.0 <= error_from < stop_time:
        return float(error_from)
    raise ValueError(f"{path}: [metrics] error_from = {error_from!r}: give \"arrival\" (from the first time within "
                     f"`radius` of the set point), \"event\" (from the rotor loss; the whole flight without one) or "
                     f"a time in s, at least 0 and before stop_time ({stop_time:g} s)")


def load_study(path):
    data = tomllib.loads(pathlib.Path(path).read_text())
    metrics = data.get("metrics", {})
    if ("scenario" in data) == ("system" in data):
        raise ValueError(f"{path}: give either `scenario` or `system`")
    system, stop_time, step = None, data.get("stop_time"), data.get("communication_step")
    if "system" in data:
        if "airframe" in data:
            raise ValueError(f"{path}: `airframe` is for scenario studies; a system's airframe is in its SSD")
        system = system_path(data["system"])
        if not system.is_file():
            raise FileNotFoundError(f"{path}: {system} missing: run `cargo xtask fmu`")
        _, _, ssd_step, ssd_stop = read_system(system)  # the system's own step and stop time by default
        stop_time, step = data.get("stop_time", ssd_stop), data.get("communication_step", ssd_step)
    elif stop_time is None or step is None:
        raise ValueError(f"{path}: a scenario study gives `stop_time` and `communication_step`")
    samples = data.get("samples", {})
    check_samples(path, samples)
    error_from = check_metrics(path, metrics, float(stop_time))
    return Study(name=data["name"], title=data["title"], scenario=data.get("scenario"), airframe=data.get("airframe"),
                 runs=int(data["runs"]), seed=int(data["seed"]), batch=int(data.get("batch", 20)),
                 stop_time=float(stop_time), step=float(step),
                 samples=samples, radius=float(metrics.get("radius", 1.0)),
                 settle_radius=float(metrics.get("settle_radius", 0.1)), system=str(system) if system else None,
                 error_from=error_from)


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
        elif s["distribution"] == "integer":  # low..high, both included
            values[name] = int(rng.integers(s["low"], s["high"] + 1))
        else:
            raise ValueError(f"sample {name}: unknown distribution {s['distribution']!r}")
    return values


def flight_plan(study, values, nominal):
    """Start values, time-stamped input changes and the event time (that of
    the last rotor-health change, None without one) of one flight."""
    if study.loaded is None:
        study.loaded = load(study.scenario, airframe=study.airframe)
    scenario = study.loaded
    parameters = dict(scenario.parameters)
    kinds = {study.samples[n]["kind"]: n for n in study.samples}
    if "outage_time" in kinds or "outage_duration" in kinds:
        # The plant's own controller flies on the true state: an outage would change nothing.
        raise ValueError("a GPS outage needs a system study with the estimator (closed_loop_sensors)")
    for name, s in study.samples.items():
        if s["kind"] == "scale":
            for p in s["parameters"]:
                parameters[p] = parameters.get(p, nominal[p]) * values[name]
        elif s["kind"] == "offset":
            for p in s["parameters"]:
                parameters[p] = parameters.get(p, nominal[p]) + values[name]
        elif s["kind"] == "parameter":
            parameters[s["parameter"]] = values[name]
    events = [dict(row) for row in scenario.set_points]
    if "lost_rotor" in kinds or "loss_time" in kinds:
        events = [{k: v for k, v in row.items() if not k.startswith("rotor_health")} for row in events]
        rotor = int(values[kinds["lost_rotor"]]) if "lost_rotor" in kinds else 1
        at = float(values[kinds["loss_time"]]) if "loss_time" in kinds else 15.0
        events.append({"time": at, f"rotor_health[{rotor}]": 0.0})
    event_time = max((r["time"] for r in events if any(k.startswith("rotor_health") for k in r)), default=None)
    if "wind_speed" in kinds:
        speed = values[kinds["wind_speed"]]
        direction = values.get(kinds.get("wind_direction"), 0.0)
        events.append({"time": 0.0, "wind_x": -speed * math.cos(direction), "wind_y": -speed * math.sin(direction)})
    events.sort(key=lambda r: r["time"])
    return parameters, events, event_time


# ---------------------------------------------------------------- the worker side

_FMUS = {}  # per worker process: (FMU path, instance) -> (slave, variables, nominal start values, its log)

# The FMU logs with the format "%s" and the message as its one variadic
# argument, which on x86-64 arrives as a sixth fixed pointer argument.
_LOGGER = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p,
                           ctypes.c_char_p)


def _slave(fmu_path, component=None):
    """This process's instance of the FMU (one per `component` name, for the
    components of a system): unpacked and instantiated once, its error
    messages kept for the rows of failed flights."""
    key = (fmu_path, component)
    if key not in _FMUS:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
        md = read_model_description(fmu_path)
        directory = tempfile.mkdtemp(prefix="study-fmu-")
        extract(fmu_path, directory)
        slave = FMU2Slave(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.coSimulation.modelIdentifier,
                          instanceName=f"study-{os.getpid()}" if component is None else f"{component}-{os.getpid()}")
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
        _FMUS[key] = (slave, variables, nominal, log, callbacks)
    return _FMUS[key][:4]


@dataclass
class Functions:
    """The FMI functions of the stepping loops of one instance, bound once
    straight to its library (not through fmpy's methods) with their argtypes
    and restype: each returns its status, which the caller checks. The array
    arguments are void pointers, so fmi2GetReal can write into a row of a
    numpy array by its address; `component` and `true` are ready ctypes
    values."""
    do_step: object  # fmi2DoStep(c, t, h, noSetFMUStatePriorToCurrentPoint)
    get: object  # fmi2GetReal(c, vr, nvr, value)
    set: object  # fmi2SetReal(c, vr, nvr, value)
    component: ctypes.c_void_p
    true: ctypes.c_int


_FUNCTIONS = {}  # per worker process: id(instance) -> Functions (the instances live as long as the process)


def _functions(slave):
    """The `Functions` of an fmpy FMU2Slave, bound on first use."""
    if id(slave) not in _FUNCTIONS:
        def bind(name, *argtypes):
            f = slave.dll[name]  # a function object of its own: fmpy's keeps its argtypes
            f.argtypes, f.restype = list(argtypes), ctypes.c_int
            return f

        c, vr, real = ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p
        _FUNCTIONS[id(slave)] = Functions(
            do_step=bind("fmi2DoStep", c, ctypes.c_double, ctypes.c_double, ctypes.c_int),
            get=bind("fmi2GetReal", c, vr, ctypes.c_size_t, real),
            set=bind("fmi2SetReal", c, vr, ctypes.c_size_t, real),
            component=ctypes.c_void_p(slave.component), true=ctypes.c_int(1))
    return _FUNCTIONS[id(slave)]


def _failed(function, status):
    """The exception fmpy raises for a status worse than fmi2Warning, with its message."""
    from fmpy.fmi1 import FMICallException
    return FMICallException(function=function, status=status)


def _set(slave, variables, name, value):
    v = variables[name]
    if v.type == "Real":
        slave.setReal([v.valueReference], [float(value)])
    elif v.type == "Integer":
        slave.setInteger([v.valueReference], [int(value)])
    else:
        slave.setBoolean([v.valueReference], [bool(value)])


def error_counted_from(study, t, d, event_time):
    """The time from which the position error counts for `success` (s):
    the study's `error_from`, by default the event in a flight that has one
    (what a rotor-loss study asks: is the position held after the loss?) and
    the first arrival within `radius` in a flight without (what an approach
    asks: does it get there and stay?); inf for a flight that never arrives."""
    mode = study.error_from if study.error_from is not None else ("arrival" if event_time is None else "event")
    if mode == "event":
        return float(event_time or 0.0)
    if mode == "arrival":
        arrived = np.nonzero(d <= study.radius)[0]
        return float(t[arrived[0]]) if len(arrived) else math.inf
    return mode


def metrics(study, t, r, event_time, target):
    """The metrics of one flight from its recorded outputs; `event_time` is
    None in a flight without an event."""
    d = np.sqrt((r["x"] - target[0]) ** 2 + (r["y"] - target[1]) ** 2 + (r["z"] - target[2]) ** 2)
    counted_from = error_counted_from(study, t, d, event_time)
    counted = t >= counted_from
    after = t >= (event_time or 0.0)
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
        "error_counted_from": counted_from,
        # A flight that never arrives has no counted error within any radius.
        "max_counted_error": float(np.max(d[counted])) if counted.any() else math.inf,
        "crashed": crashed,
    }
    out["success"] = bool(not crashed and out["max_counted_error"] <= study.radius)
    return out


def _row(index, values, energy=False):
    """The row of a flight before it flies: failed unless it finishes."""
    return {"run": index, **values, **{m: math.nan for m in METRICS[:-2]}, "crashed": False, "success": False,
            **{m: math.nan for m in (ENERGY_METRICS if energy else [])}, "status": "ok", "message": ""}


def has_battery(study):
    """Whether the study's system has a battery, whose energy metrics its rows carry."""
    return study.system is not None and "battery" in _system(study.system).components


def fly(study, fmu_path, index, loop="ctypes"):
    """Flight `index` of a scenario or a system: its row (run, drawn values,
    metrics, status, message) and the seconds spent inside FMI calls; `loop`
    as in `simulate_scenario` (a system flight always goes through ctypes)."""
    values = draw(study, index)
    energy = has_battery(study)
    row = _row(index, values, energy)
    seconds = 0.0
    try:
        if study.system is None:
            times, out, event_time, target, seconds = simulate_scenario(study, fmu_path, values, loop)
        else:
            times, out, event_time, target, seconds = simulate_system(study, values)
        row |= metrics(study, times, {n: out[:, i] for i, n in enumerate(RECORDED)}, event_time, target)
        if energy:
            row |= energy_metrics(study, values, times, out)
    except Exception as e:  # an FMU error or a value it refuses: a failed run, not a failed study
        row["status"] = "failed"
        row["message"] = "; ".join([*_logged(study, fmu_path), f"{type(e).__name__}: {e}"])
    return row, seconds


def energy_metrics(study, values, times, out):
    """The energy metrics of a flight of a system with a battery, from the
    columns `simulate_system` records after the plant's `RECORDED` ones."""
    import endurance
    system = _system(study.system)
    names = [f"{c}.{n}" for c, ns in ENERGY_RECORDED.items() for n in ns]
    r = {n: out[:, len(RECORDED) + i] for i, n in enumerate(names)}
    plant = system_plan(study, values, system)[0]["plant"]
    nominal = system.components["plant"].nominal
    weight = plant.get("mass", nominal["mass"]) * plant.get("g", nominal["g"])
    return endurance.flight_metrics(times, r["battery.cut_off"], r["battery.state_of_charge"],
                                    r["plant.bus_current"], r["plant.thrust_available"], weight)


def _logged(study, fmu_path):
    """The error messages the flight's FMUs logged, each with its component in a system."""
    if study.system is None:
        return list(_FMUS[(fmu_path, None)][3]) if (fmu_path, None) in _FMUS else []
    system = _SYSTEMS.get(study.system)
    return [f"{c}: {m}" for c, u in (system.components.items() if system else []) for m in u.log]


LOOPS = ("ctypes", "fmpy")  # how a scenario flight steps: the first is the default


def simulate_scenario(study, fmu_path, values, loop="ctypes"):
    """One flight of the scenario with the drawn `values`: the times, the
    `RECORDED` outputs after each step (one row a step), the event time (None
    without an event), the set point and the seconds spent in FMI calls.
    `loop` says how it steps: "ctypes" (the default) calls fmi2DoStep and
    fmi2GetReal straight through ctypes, each step's outputs read into their
    row of a preallocated array; "fmpy" through fmpy's FMU2Slave methods, the
    reference, whose times and outputs the first gives bit for bit."""
    if loop not in LOOPS:
        raise ValueError(f"loop {loop!r}: give one of {', '.join(map(repr, LOOPS))}")
    slave, variables, events, event_time, target, clock = start_scenario(study, fmu_path, values)
    steps = round(study.stop_time / study.step)
    if loop == "ctypes":
        out = _steps_ctypes(slave, variables, events, steps, study.step)
        fmi_seconds = time.perf_counter() - clock
    else:
        fmi_seconds = time.perf_counter() - clock
        out, seconds = _steps_fmpy(slave, variables, events, steps, study.step)
        fmi_seconds += seconds
    return (np.arange(steps) + 1) * study.step, out, event_time, target, fmi_seconds


def start_scenario(study, fmu_path, values):
    """A scenario flight up to its first step, on this process's instance:
    the plan of the drawn `values`, then the instance reset, set up from 0 to
    `stop_time`, given its start values and initialized. Returns the instance,
    its variables, the events (rows of input changes), the event time, the
    set point and the perf_counter time at which the FMI calls began."""
    slave, variables, nominal, log = _slave(fmu_path)
    log.clear()
    parameters, events, event_time = flight_plan(study, values, nominal)
    target = (10.0, 5.0, 5.0)
    for row in events:
        target = tuple(row.get(k, target[i]) for i, k in enumerate(("x_ref", "y_ref", "z_ref")))
    clock = time.perf_counter()
    slave.reset()
    slave.setupExperiment(startTime=0.0, stopTime=study.stop_time)
    for name, value in parameters.items():
        _set(slave, variables, name, value)
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    return slave, variables, events, event_time, target, clock


def _steps_fmpy(slave, variables, events, steps, h):
    """The steps of a scenario flight through fmpy's FMU2Slave methods: at
    each step from t = k h, the events due at t are set, the FMU steps, the
    `RECORDED` outputs are read; the outputs and the seconds in those calls."""
    refs = [variables[n].valueReference for n in RECORDED]
    out = np.empty((steps, len(RECORDED)))
    pending = list(events)
    seconds = 0.0
    for k in range(steps):
        t = k * h
        started = time.perf_counter()
        while pending and pending[0]["time"] <= t + 1e-9:
            for name, value in pending.pop(0).items():
                if name != "time":
                    _set(slave, variables, name, value)
        slave.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        out[k] = slave.getReal(refs)
        seconds += time.perf_counter() - started
    return out, seconds


def event_steps(events, steps, h):
    """The events of a flight as (k, row): each row set at the start of step
    k, the first from t = k h with row time <= t + 1e-9 (the test of the fmpy
    loop), in their order; rows due after the last step are never set."""
    due, k = [], 0
    for row in events:
        # Start a step or more before the row's time, then test each step as the fmpy loop does.
        k = max(k, math.floor((row["time"] - 1e-9) / h) - 1)
        while k < steps and not row["time"] <= k * h + 1e-9:
            k += 1
        if k >= steps:
            break
        due.append((k, row))
    return due


class _Flight:
    """The preallocated side of a scenario flight straight through ctypes,
    per instance and flight length (steps, h): the recorded outputs' value
    references, the output array (one row a step), the address of each of its
    rows and each step's communication point as ctypes values, so that a step
    converts nothing."""

    def __init__(self, slave, variables, steps, h):
        self.functions = _functions(slave)
        self.refs = (ctypes.c_uint * len(RECORDED))(*[variables[n].valueReference for n in RECORDED])
        self.count = ctypes.c_size_t(len(RECORDED))
        self.out = np.empty((steps, len(RECORDED)))
        base, row = self.out.ctypes.data, self.out.strides[0]
        self.rows = [ctypes.c_void_p(base + k * row) for k in range(steps)]
        self.times = [ctypes.c_double(k * h) for k in range(steps)]
        self.step = ctypes.c_double(h)


_FLIGHTS = {}  # per worker process: (id(instance), steps, h) -> _Flight


def flight_arrays(slave, variables, steps, h):
    """The `_Flight` of this instance and flight length, made on first use."""
    key = (id(slave), steps, h)
    if key not in _FLIGHTS:
        _FLIGHTS[key] = _Flight(slave, variables, steps, h)
    return _FLIGHTS[key]


def _steps_ctypes(slave, variables, events, steps, h):
    """The steps of a scenario flight straight through ctypes: between the
    steps at which events are due (`event_steps`, set through fmpy as in the
    fmpy loop), fmi2DoStep from t = k h and fmi2GetReal of the `RECORDED`
    outputs into row k of the preallocated array; a status worse than
    fmi2Warning raises fmpy's exception, with fmpy's message. Returns a copy
    of the array (the next flight on the instance reuses it)."""
    f = flight_arrays(slave, variables, steps, h)
    do_step, get_real = f.functions.do_step, f.functions.get
    c, step, refs, count, true = f.functions.component, f.step, f.refs, f.count, f.functions.true
    due = event_steps(events, steps, h)
    starts = [k for k, _ in due]
    for start, stop in zip([0, *starts], [*starts, steps]):
        while due and due[0][0] == start:
            for name, value in due.pop(0)[1].items():
                if name != "time":
                    _set(slave, variables, name, value)
        for t, row in zip(f.times[start:stop], f.rows[start:stop]):
            if (status := do_step(c, t, step, true)) > 1:
                raise _failed("fmi2DoStep", status)
            if (status := get_real(c, refs, count, row)) > 1:
                raise _failed("fmi2GetReal", status)
    return f.out.copy()


# ---------------------------------------------------------------- system flights

@dataclass
class Component:
    """One component of a system on this worker: its name, FMU instance,
    variables, start values, log, the SSD's parameter bindings, and the FMI
    functions of the stepping loop, called straight through ctypes."""
    name: str
    slave: object
    variables: dict
    nominal: dict
    log: list
    bindings: dict

    def __post_init__(self):
        functions = _functions(self.slave)
        self.get, self.set, self.do_step = functions.get, functions.set, functions.do_step


@dataclass
class Link:
    """The connections from one component to another, as ctypes arrays: one
    fmi2GetReal of `outputs` into `buffer`, one fmi2SetReal of `buffer` into
    `inputs`."""
    source: Component
    outputs: object
    destination: Component
    inputs: object
    buffer: object


@dataclass
class System:
    components: dict  # name -> Component, in the SSD's order
    links: list  # of Link, one per ordered pair of connected components


_SYSTEMS = {}  # per worker process: SSP path -> System


def read_connections(ssp):
    """The SSD's connections as (start element, start connector, end element, end connector)."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    return [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
            for c in root.iter(f"{SSD}Connection")]


def _system(ssp):
    """This process's instances of the system's FMUs: unpacked from the SSP
    and instantiated once, one per component, with the connections grouped
    by pair of components."""
    if ssp not in _SYSTEMS:
        components, _, _, _ = read_system(ssp)
        directory = tempfile.mkdtemp(prefix="study-ssp-")
        with zipfile.ZipFile(ssp) as z:
            z.extractall(directory)
        units = {name: Component(name, *_slave(os.path.join(directory, source), name), bindings)
                 for name, (source, bindings) in components.items()}
        if "plant" not in units:
            raise ValueError(f"{ssp}: a system study records the component `plant`, which this system lacks")
        pairs = {}
        for start, output, end, input_ in read_connections(ssp):
            for c, n in ((start, output), (end, input_)):
                if units[c].variables[n].type != "Real":
                    raise ValueError(f"{ssp}: connection of {c}.{n}: only Real connections are supported")
            pairs.setdefault((start, end), []).append((units[start].variables[output].valueReference,
                                                       units[end].variables[input_].valueReference))
        links = []
        for (start, end), refs in pairs.items():
            vr = ctypes.c_uint * len(refs)
            links.append(Link(units[start], vr(*[a for a, _ in refs]), units[end], vr(*[b for _, b in refs]),
                              (ctypes.c_double * len(refs))()))
        _SYSTEMS[ssp] = System(units, links)
    return _SYSTEMS[ssp]


def _variable(system, name):
    """(component, variable) of "component.variable"."""
    component, dot, variable = name.partition(".")
    if not dot or component not in system.components:
        raise ValueError(f"{name!r}: a system study names its variables COMPONENT.VARIABLE, the component one of "
                         f"{', '.join(system.components)}")
    if variable not in system.components[component].variables:
        raise ValueError(f"{name!r}: {component} has no variable {variable!r}")
    return component, variable


def _having(system, variable):
    """The components that have `variable`."""
    return [c for c, u in system.components.items() if variable in u.variables]


def system_plan(study, values, system):
    """Start values of each component (the SSD's bindings, then the drawn
    values), time-stamped input changes as (time, component, variable,
    value), the event time (a rotor loss's or a GPS outage's start, the
    earlier; None without either) and the position set point of the
    controller."""
    parameters = {c: dict(u.bindings) for c, u in system.components.items()}
    kinds = {study.samples[n]["kind"]: n for n in study.samples}
    for name, s in study.samples.items():
        if s["kind"] in ("scale", "offset"):
            for p in s["parameters"]:
                c, v = _variable(system, p)
                held = parameters[c].get(v, system.components[c].nominal[v])
                parameters[c][v] = held * values[name] if s["kind"] == "scale" else held + values[name]
        elif s["kind"] == "parameter":
            c, v = _variable(system, s["parameter"])
            parameters[c][v] = values[name]
    for kind, variable in (("wind_speed", "mean_wind_speed"), ("wind_direction", "mean_wind_direction")):
        if kind in kinds:
            if not _having(system, variable):
                raise ValueError(f"sample {kinds[kind]}: no component of the system has {variable}")
            for c in _having(system, variable):
                parameters[c][variable] = values[kinds[kind]]
    events, event_time = [], None
    if "lost_rotor" in kinds or "loss_time" in kinds:
        rotor = int(values[kinds["lost_rotor"]]) if "lost_rotor" in kinds else 1
        event_time = float(values[kinds["loss_time"]]) if "loss_time" in kinds else 15.0
        health = f"rotor_health[{rotor}]"
        events = [(event_time, c, health, 0.0) for c in _having(system, health)]
    if "outage_time" in kinds or "outage_duration" in kinds:
        # The plant's GPS loses its fix for a while (its outputs hold); the event is the loss.
        start = float(values[kinds["outage_time"]]) if "outage_time" in kinds else 15.0
        duration = float(values[kinds["outage_duration"]]) if "outage_duration" in kinds else 10.0
        if "gps_available" not in system.components["plant"].variables:
            raise ValueError("an outage sample: the system's plant has no gps_available")
        events += [(start, "plant", "gps_available", 0.0), (start + duration, "plant", "gps_available", 1.0)]
        event_time = start if event_time is None else min(event_time, start)
    # The set point the controller holds: that of the one component besides the plant with position set points.
    controller = next((c for c in _having(system, "x_ref") if c != "plant"), "plant")
    u = system.components[controller]
    target = tuple(float(parameters[controller].get(n, u.nominal.get(n, 0.0))) for n in ("x_ref", "y_ref", "z_ref"))
    return parameters, events, event_time, target


def _check(status, what):
    if status > 1:  # worse than fmi2Warning
        raise RuntimeError(f"{what} returned status {status}")


def _exchange(links):
    """Every connection's output to its input: all outputs read first, then
    all inputs set, so that no value read depends on one set in the same
    exchange."""
    for k in links:
        _check(k.source.get(k.source.slave.component, k.outputs, len(k.outputs), k.buffer),
               f"{k.source.name}: fmi2GetReal")
    for k in links:
        _check(k.destination.set(k.destination.slave.component, k.inputs, len(k.inputs), k.buffer),
               f"{k.destination.name}: fmi2SetReal")


def simulate_system(study, values, recorded=RECORDED):
    """One flight of the system with the drawn `values`: the times, the
    plant's `recorded` outputs after each step (one row a step), the event
    time, the set point and the seconds of the flight's FMI calls (here the
    whole loop: its calls go straight through ctypes). The FMUs are reset,
    set up with their start values and initialized together, exchanging the
    connected values (as many rounds as components, as libcosim does); then
    every step, all step from the same communication point and exchange
    their outputs after it (Jacobi): what the controller computes from the
    state at t reaches the plant at t + step."""
    system = _system(study.system)
    units = list(system.components.values())
    for u in units:
        u.log.clear()
    parameters, events, event_time, target = system_plan(study, values, system)
    clock = time.perf_counter()
    for name, u in system.components.items():
        u.slave.reset()
        u.slave.setupExperiment(startTime=0.0, stopTime=study.stop_time)
        for variable, value in parameters[name].items():
            _set(u.slave, u.variables, variable, value)
    for u in units:
        u.slave.enterInitializationMode()
    for _ in units:
        _exchange(system.links)
    for u in units:
        u.slave.exitInitializationMode()
    plant = system.components["plant"]
    # (component, its value references, their buffer) of what each step records.
    reads = [(plant, recorded)]
    if "battery" in system.components:
        reads[0] = (plant, [*recorded, *ENERGY_RECORDED["plant"]])
        reads.append((system.components["battery"], ENERGY_RECORDED["battery"]))
    reads = [(u, (ctypes.c_uint * len(names))(*[u.variables[n].valueReference for n in names]),
              (ctypes.c_double * len(names))()) for u, names in reads]
    view = np.frombuffer(reads[0][2]) if len(reads) == 1 else None
    steps, h = round(study.stop_time / study.step), study.step
    out = np.empty((steps, sum(len(refs) for _, refs, _ in reads)))
    pending = sorted(events, key=lambda e: e[0])
    stepping = [(u.do_step, u.slave.component, u.name) for u in units]
    for k in range(steps):
        t = k * h
        while pending and pending[0][0] <= t + 1e-9:
            _, c, variable, value = pending.pop(0)
            _set(system.components[c].slave, system.components[c].variables, variable, value)
        for do_step, component, name in stepping:
            _check(do_step(component, t, h, 1), f"{name}: fmi2DoStep at t = {t:g} s")
        _exchange(system.links)
        for u, refs, buffer in reads:
            _check(u.get(u.slave.component, refs, len(refs), buffer), f"{u.name}: fmi2GetReal")
        out[k] = view if view is not None else np.concatenate([np.frombuffer(b) for _, _, b in reads])
    return (np.arange(steps) + 1) * h, out, event_time, target, time.perf_counter() - clock


def run_batch(study_path, fmu_path, indices, loop="ctypes"):
    """One task: flights `indices`; returns their rows and the batch's timing."""
    study = load_study(study_path)
    started = time.perf_counter()
    rows, fmi = [], 0.0
    for i in indices:
        row, seconds = fly(study, fmu_path, i, loop)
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


def _written(path, runs):
    """Whether the part `path` holds exactly the flights `runs`: a study of
    fewer runs, or of other batches, leaves parts that hold others."""
    import pyarrow.parquet as pq
    return path.exists() and pq.read_table(path, columns=["run"]).column("run").to_pylist() == runs


def _progress(done, total, started, width=40):
    filled = int(width * done / max(total, 1))
    rate = done / max(time.perf_counter() - started, 1e-9)
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} batches ({rate:.2f}/s)")
    sys.stderr.flush()


def run_study(study_path, fmu_path, out=None, scheduler=None, workers=None, runs=None, fresh=False,
              max_batches=None, processes=True, cluster=None, loop="ctypes"):
    """Runs the study (on `cluster`, or a scheduler address, or a new
    LocalCluster of `workers` processes, one thread each) and returns the
    results table (pyarrow) and the timing of what was run now. `loop` is how
    a scenario flight steps (`simulate_scenario`): "ctypes", or "fmpy", the
    reference, which gives the same table."""
    import pyarrow as pa
    import pyarrow.parquet as pq
    from dask.distributed import Client, LocalCluster, as_completed

    if loop not in LOOPS:
        raise ValueError(f"loop {loop!r}: give one of {', '.join(map(repr, LOOPS))}")
    study = load_study(study_path)
    n = runs or study.runs
    out = pathlib.Path(out or ROOT / "results" / "studies" / study.name)
    parts = out / "parts"
    if fresh and parts.exists():
        shutil.rmtree(parts)
    parts.mkdir(parents=True, exist_ok=True)
    batches = [list(range(s, min(s + study.batch, n))) for s in range(0, n, study.batch)]
    todo = [(k, b) for k, b in enumerate(batches) if not _written(parts / f"batch_{k:05d}.parquet", b)]
    if max_batches is not None:
        todo = todo[:max_batches]
    own = None
    if cluster is None and scheduler is None:
        # The dashboard on a free port: a second study (or test) beside this
        # one would otherwise find 8787 taken and warn.
        own = cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1, processes=processes,
                                     dashboard_address=":0")
    timing = {"task_seconds": 0.0, "fmi_seconds": 0.0, "flights": 0, "workers": 0}
    started = time.perf_counter()
    try:
        with Client(scheduler or cluster) as client:
            timing["workers"] = len(client.scheduler_info()["workers"])
            futures = {client.submit(run_batch, str(study_path), str(fmu_path), b, loop,
                                     key=f"{study.name}-{k}-{n}-{loop}"): k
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
    if not all(_written(p, b) for p, b in zip(written, batches)):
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
    if "endurance" in table.column_names:
        plot_energy(table, study, out)
    fig, ax = plt.subplots(figsize=(6, 4))
    rate = success.mean() if len(success) else 0.0
    ax.bar(["held (within %.1f m)" % study.radius, "lost or crashed", "failed runs"],
           [success.sum(), (~success & ok).sum(), (~ok).sum()], color=["tab:blue", "tab:red", "gray"])
    ax.set(title=f"{study.title}: success rate {100 * rate:.1f} %", ylabel="flights")
    fig.tight_layout()
    fig.savefig(out / "success_rate.png", dpi=100)
    plt.close(fig)


def plot_energy(table, study, out):
    """A study with a battery: the endurance, with the estimate capacity /
    hover current beside it, the hover current and the thrust margin at the
    cut-off against each drawn value (`endurance.png`)."""
    import matplotlib.pyplot as plt
    from endurance import SECONDS_PER_HOUR
    capacity = float(_system(study.system).components["battery"].nominal["capacity"])
    ok = np.array(table.column("status").to_pylist()) == "ok"
    column = {n: np.array(table.column(n).to_pylist(), dtype=float)[ok]
              for n in ["endurance", "hover_current", "margin_at_cut_off", *study.samples]}
    drawn = sorted(study.samples)
    fig, axes = plt.subplots(3, len(drawn), figsize=(6 * len(drawn), 9), squeeze=False, sharex="col")
    for j, name in enumerate(drawn):
        x = column[name]
        order = np.argsort(x)
        axes[0][j].plot(x[order], column["endurance"][order] / 60, "o-", ms=3, label="hover until the cut-off")
        estimate = capacity / column["hover_current"] * SECONDS_PER_HOUR / 60
        axes[0][j].plot(x[order], estimate[order], "--", label="capacity / hover current")
        axes[0][j].set_ylabel("endurance (min)")
        axes[0][j].legend(fontsize=8)
        axes[1][j].plot(x[order], column["hover_current"][order], "o-", ms=3)
        axes[1][j].set_ylabel("hover current (A)")
        axes[2][j].plot(x[order], column["margin_at_cut_off"][order], "o-", ms=3)
        axes[2][j].set_ylabel("thrust / weight at the cut-off")
        axes[2][j].set_xlabel(name.replace("_", " "))
        for ax in axes[:, j]:
            ax.grid(True, alpha=0.3)
    fig.suptitle(f"{study.title}: {int(ok.sum())} flights")
    fig.tight_layout()
    fig.savefig(out / "endurance.png", dpi=100)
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
    parser.add_argument("--loop", choices=LOOPS, default=LOOPS[0],
                        help="how a scenario flight steps: straight through ctypes (the default) or through fmpy's "
                             "methods (the reference; the same table, slower)")
    args = parser.parse_args()
    table, timing = run_study(args.study, args.fmu, out=args.out, scheduler=args.scheduler, workers=args.workers,
                              runs=args.runs, fresh=args.fresh, loop=args.loop)
    success = np.array(table.column("success").to_pylist())
    failed = sum(s != "ok" for s in table.column("status").to_pylist())
    flights, workers = timing["flights"], timing["workers"]
    print(f"{len(table)} flights ({flights} run now on {workers} worker{'' if workers == 1 else 's'} in "
          f"{timing['wall_seconds']:.1f} s: "
          f"{flights / max(timing['wall_seconds'], 1e-9):.1f} flights/s); held within the radius: "
          f"{100 * success.mean():.1f} %; failed runs: {failed}")


if __name__ == "__main__":
    # Run as the module `study`, not `__main__`: Dask pickles `run_batch` by
    # its module's name, and workers can import `study` but not our `__main__`.
    import study as _study

    _study.main()
