"""The coupled system (systems/closed_loop.ssp: the hexacopter in mode 0, the
controller FMU and the wind FMU; systems/closed_loop_sensors.ssp adds the
estimator FMU, on whose estimate the controller flies) run by four
independent masters, with the same results table for each:

    python scripts/closed_loop.py --master fmpy --ssp systems/closed_loop.ssp --out results

Masters and their quirks (each handled here, so that the one system file
serves all four):
- fmpy (`fmpy.ssp.simulate_ssp`): sets every declared input to 0.0 before the
  first step and ignores the SSD's parameter bindings, so the bindings are
  passed as its `parameter_set` (names prefixed with the component); it labels
  each row with the time at the start of the step whose results it holds.
- libcosim (libcosimpy `CosimExecution.from_ssp_file`): applies the parameter
  set bound in each component (one at system level is ignored), takes the step
  size as an argument (ns), refuses connections to the system boundary.
- ecos (ecospy `EcosSimulation`): applies a named parameter set at `init`;
  needs Debian's libtbb12.
- fmucontainer (fmu-manipulation-toolbox): builds one container FMU from the
  SSP for fmpy's `simulate_fmu`; its SSP reader ignores the parameter
  bindings, so they are given to the container as start values; its embedded
  FMUs are named after their files. An FMI 3.0 system
  (systems/closed_loop_fmi3.ssp) gets an FMI 3.0 container (`fmi_version=3`,
  the CLI's `-fmi 3`).
All four step every FMU with the same fixed step and exchange values between
steps (Jacobi): the controller's command reaches the plant one step after the
state it was computed from.
"""

import argparse
import pathlib
import sys
import tempfile
import time
import zipfile
import xml.etree.ElementTree as ET
from types import SimpleNamespace

import numpy as np

SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
MASTERS = ["fmpy", "libcosim", "ecos", "fmucontainer"]
RECORDED = ["x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw", "p", "q", "r"]


# What a system with a battery records besides the state: the plant's
# electrics and the battery's outputs, and which of them are connected
# (`bus_current` to the battery, `voltage` to the plant's bus).
ELECTRICS = ["bus_current", "electrical_power", "motor_voltage_limited", "thrust_available"]
BATTERY = ["voltage", "state_of_charge", "energy_used", "open_circuit_voltage", "cut_off"]
CONNECTED = {("plant", "bus_current"), ("battery", "voltage")}


def recorded(components):
    """(component, variable, key) of what a run records: the plant's state,
    where the system has an estimator its estimate as `estimate.<name>`, and
    where it has a battery the electrics as `<name>` and the battery's
    outputs as `battery.<name>`."""
    pairs = [("plant", n, n) for n in RECORDED]
    if "estimator" in components:
        pairs += [("estimator", n, f"estimate.{n}") for n in RECORDED]
    if "battery" in components:
        pairs += [("plant", n, n) for n in ELECTRICS]
        pairs += [("battery", n, f"battery.{n}") for n in BATTERY]
    return pairs


def unconnected_energy(components):
    """The recorded electrics and battery outputs that no connection reads:
    a container FMU exposes them as outputs of its own."""
    return [(c, n, key) for c, n, key in recorded(components)
            if c in ("plant", "battery") and n in ELECTRICS + BATTERY and (c, n) not in CONNECTED]


def read_system(ssp):
    """Components of the SSD: {name: (source, {parameter: value})}, the
    parameter set's name, and the fixed step of the OSP annotation."""
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    components, set_name = {}, None
    for c in root.iter(f"{SSD}Component"):
        values = {}
        for ps in c.iter(f"{SSV}ParameterSet"):
            set_name = ps.get("name")
            for p in ps.iter(f"{SSV}Parameter"):
                typed = next(iter(p))
                kind = typed.tag.split("}")[1]
                raw = typed.get("value")
                values[p.get("name")] = {"Real": float, "Integer": int, "Boolean": lambda b: b == "true"}[kind](raw)
        components[c.get("name")] = (c.get("source"), values)
    step = next(float(a.get("baseStepSize")) for a in root.iter()
                if a.tag.endswith("FixedStepAlgorithm"))
    stop = float(root.find(f"{SSD}DefaultExperiment").get("stopTime"))
    return components, set_name, step, stop


def run_fmpy(ssp, components, set_name, step, stop):
    from fmpy.ssp.simulation import simulate_ssp
    parameters = [SimpleNamespace(name=f"{c}.{n}", value=v) for c, (_, vs) in components.items()
                  for n, v in vs.items()]
    r = simulate_ssp(str(ssp), stop_time=stop, step_size=step,
                     parameter_set=SimpleNamespace(parameters=parameters))
    # Row k holds the values after the step that starts at its time label.
    return {"time": r["time"] + step, **{key: r[f"{c}.{n}"] for c, n, key in recorded(components)}}


def run_libcosim(ssp, components, set_name, step, stop):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    log_output_level(CosimLogLevel.ERROR)
    directory = tempfile.mkdtemp(prefix="closed-loop-")
    zipfile.ZipFile(ssp).extractall(directory)
    execution = CosimExecution.from_ssp_file(directory, step_size=round(step * 1e9))
    index = {i.name.decode(): i.index for i in execution.slave_infos()}
    pairs = recorded(components)
    slaves = sorted({c for c, _, _ in pairs})
    refs = {}
    for c in slaves:
        variables = {v.name.decode(): v.reference for v in execution.slave_variables(index[c])}
        refs[c] = [variables[n] for s, n, _ in pairs if s == c]
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    steps = round(stop / step)
    rows = {c: np.empty((steps, len(refs[c]))) for c in slaves}
    for k in range(steps):
        assert execution.step(1)
        for c in slaves:
            rows[c][k] = observer.last_real_values(index[c], refs[c])
    columns = {}
    for c in slaves:
        for i, (_, _, key) in enumerate(p for p in pairs if p[0] == c):
            columns[key] = rows[c][:, i]
    return {"time": (np.arange(steps) + 1) * step, **columns}


def run_ecos(ssp, components, set_name, step, stop):
    from ecospy import EcosSimulation
    steps = round(stop / step)
    pairs = recorded(components)
    rows = np.empty((steps, len(pairs)))
    with EcosSimulation(ssp_path=str(ssp), step_size=step) as sim:
        sim.init(parameter_set=set_name)
        for k in range(steps):
            sim.step(1)
            rows[k] = [sim.get_real(f"{c}::{n}") for c, n, _ in pairs]
    return {"time": (np.arange(steps) + 1) * step, **{key: rows[:, i] for i, (_, _, key) in enumerate(pairs)}}


def build_container(ssp, components, step, directory, fmi_version=2):
    """The container FMU of the system, with the parameter bindings as start
    values; `fmi_version` is that of the container's interface (fmucontainer's
    `-fmi`), 3 for a system of FMI 3.0 FMUs."""
    from fmu_manipulation_toolbox.assembly import Assembly
    directory = pathlib.Path(directory)
    local = directory / pathlib.Path(ssp).name
    local.write_bytes(pathlib.Path(ssp).read_bytes())
    assembly = Assembly(local.name, fmu_directory=directory, default_step_size=step)
    embedded = {pathlib.Path(n).name: n for n in assembly.root.fmu_names_list}
    for source, values in components.values():
        fmu = embedded[pathlib.Path(source).name]
        for name, value in values.items():
            assembly.root.add_start_value(fmu, name, str(int(value) if isinstance(value, bool) else value))
    if "estimator" in components:
        # Connected ports are read as `<fmu>.<port>`; the plant's true state,
        # unconnected beside the estimate, is exposed as container outputs.
        plant = embedded[pathlib.Path(components["plant"][0]).name]
        for name in RECORDED[3:]:
            assembly.root.add_output(plant, name, f"true_{name}")
    for c, name, _ in unconnected_energy(components):
        assembly.root.add_output(embedded[pathlib.Path(components[c][0]).name], name, f"{c}_{name}")
    assembly.make_fmu(fmi_version=fmi_version)
    return directory / local.with_suffix(".fmu").name


def run_fmucontainer(ssp, components, set_name, step, stop, fmi_version=2):
    from fmpy import simulate_fmu
    directory = tempfile.mkdtemp(prefix="closed-loop-container-")
    container = build_container(ssp, components, step, directory, fmi_version)
    prefix = {c: pathlib.Path(source).stem.lower() for c, (source, _) in components.items()}
    names = {key: f"{prefix[c]}.{n}" for c, n, key in recorded(components)}
    if "estimator" in components:
        names |= {n: f"true_{n}" for n in RECORDED[3:]}
    names |= {key: f"{c}_{n}" for c, n, key in unconnected_energy(components)}
    r = simulate_fmu(str(container), stop_time=stop, step_size=step, output_interval=step,
                     output=list(names.values()))
    # The first row is the initial state; drop it, as the other masters record after each step.
    return {"time": r["time"][1:], **{key: r[name][1:] for key, name in names.items()}}


def bound(ssp, components, component, name):
    """The value of `name` in `component`: its binding in the SSD, else the
    start value in its FMU's model description."""
    source, values = components[component]
    if name in values:
        return values[name]
    from fmpy import read_model_description
    with tempfile.TemporaryDirectory() as directory:
        zipfile.ZipFile(ssp).extract(source, directory)
        md = read_model_description(str(pathlib.Path(directory) / source))
    return float(next(v.start for v in md.modelVariables if v.name == name))


def facts(ssp):
    """What a system's runs are measured against: the controller's set point
    (m), the plant's weight (N) and, with a battery, its capacity (Ah)."""
    components, _, _, _ = read_system(ssp)
    out = {"set_point": tuple(bound(ssp, components, "controller", n) for n in ("x_ref", "y_ref", "z_ref")),
           "weight": bound(ssp, components, "plant", "mass") * bound(ssp, components, "plant", "g")}
    if "battery" in components:
        out["capacity"] = bound(ssp, components, "battery", "capacity")
    return out


def run(master, ssp, **options):
    """The master's run of the system: arrays of the plant's state after each
    step. `options` go to the master (fmucontainer: `fmi_version`)."""
    components, set_name, step, stop = read_system(ssp)
    started = time.perf_counter()
    result = globals()[f"run_{master}"](ssp, components, set_name, step, stop, **options)
    result["seconds"] = time.perf_counter() - started
    return result


def internal_reference(fmu, stop, step):
    """The same task flown by the plant's own controller (mode 2), at the same step."""
    sys.path.insert(0, str(pathlib.Path(__file__).parent))
    from fmpy import simulate_fmu
    from scenario import load
    s = load("section_4_2")
    args = s.fmpy_arguments(fmu) | {"stop_time": stop, "output_interval": step}
    r = simulate_fmu(fmu, output=RECORDED, **args)
    return {"time": r["time"][1:], **{n: r[n][1:] for n in RECORDED}}


def write_results(result, master, out, system):
    """The table and plots of a run; `system` the system's `facts`."""
    sys.path.insert(0, str(pathlib.Path(__file__).parent))
    import matplotlib
    matplotlib.use("Agg")
    from simulate import plot_error, plot_tracking, plot_trajectory, DEG
    out.mkdir(parents=True, exist_ok=True)
    n = len(result["time"])
    target = system["set_point"]
    table = {"time": result["time"], **{k: result[k] for k in RECORDED},
             "x_ref": np.full(n, target[0]), "y_ref": np.full(n, target[1]), "z_ref": np.full(n, target[2])}
    names = list(table)
    np.savetxt(out / "trajectory.csv", np.column_stack([table[k] for k in names]), delimiter=",",
               header=",".join(names), comments="", fmt="%.12g")
    r = np.rec.fromarrays([table[k] for k in names], names=names)
    plot_trajectory(r, out / "trajectory_3d.png", f"Closed loop through {master}", target)
    plot_tracking(r, out / "position.png", f"Closed loop through {master}: position", [
        ("x", "x_ref", 1, "x", "m"), ("y", "y_ref", 1, "y", "m"), ("z", "z_ref", 1, "z", "m"),
        ("roll", None, DEG, "roll", "deg"), ("pitch", None, DEG, "pitch", "deg")])
    plot_error(r, out / "tracking_error.png", f"Closed loop through {master}: tracking error")
    if "estimate.x" in result:
        plot_estimate(result, out / "estimate.png", f"Closed loop on estimates through {master}")
    if "battery.voltage" in result:
        import endurance
        endurance.plot(result, out / "energy.png", f"Hover until the cut-off through {master}", system["weight"])


def estimation_error(result):
    """Position (m), velocity (m/s) and attitude (rad, the Euler angles'
    differences, yaw wrapped) errors, true minus estimated, per row."""
    def block(names, wrap=False):
        d = np.column_stack([result[n] - result[f"estimate.{n}"] for n in names])
        if wrap:
            d = (d + np.pi) % (2 * np.pi) - np.pi
        return np.linalg.norm(d, axis=1)
    return block(["x", "y", "z"]), block(["vx", "vy", "vz"]), block(["roll", "pitch", "yaw"], wrap=True)


def plot_estimate(result, path, title):
    """The estimate against the truth: x, y, z and roll, pitch, yaw, with the
    error norms below."""
    import matplotlib.pyplot as plt
    t = result["time"]
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for n in ["x", "y", "z"]:
        axes[0].plot(t, result[n], label=f"{n} true")
        axes[0].plot(t, result[f"estimate.{n}"], "--", label=f"{n} estimated")
    axes[0].set_ylabel("position (m)")
    axes[0].legend(ncol=3, fontsize=8)
    for n in ["roll", "pitch", "yaw"]:
        axes[1].plot(t, np.degrees(result[n]), label=f"{n} true")
        axes[1].plot(t, np.degrees(result[f"estimate.{n}"]), "--", label=f"{n} estimated")
    axes[1].set_ylabel("attitude (deg)")
    axes[1].legend(ncol=3, fontsize=8)
    position, velocity, attitude = estimation_error(result)
    axes[2].plot(t, position, label="position error (m)")
    axes[2].plot(t, velocity, label="velocity error (m/s)")
    axes[2].plot(t, np.degrees(attitude), label="attitude error (deg)")
    axes[2].set_ylabel("estimation error")
    axes[2].set_xlabel("time (s)")
    axes[2].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--master", choices=MASTERS, default="libcosim")
    parser.add_argument("--ssp", default="systems/closed_loop.ssp")
    parser.add_argument("--out", default="results")
    args = parser.parse_args()
    result = run(args.master, args.ssp)
    out = pathlib.Path(args.out) / f"{pathlib.Path(args.ssp).stem}_{args.master}"
    system = facts(args.ssp)
    write_results(result, args.master, out, system)
    i = np.argmin(np.abs(result["time"] - 20.0))
    d = np.sqrt(sum((result[n][i] - x) ** 2 for n, x in zip("xyz", system["set_point"])))
    print(f"{args.ssp} through {args.master}: {result['time'][-1]:.3f} s simulated in {result['seconds']:.2f} s; "
          f"{d:.4f} m from the set point at 20 s; wrote {out}/")
    if "estimate.x" in result:
        late = result["time"] >= 5.0
        rms = [np.sqrt(np.mean(e[late] ** 2)) for e in estimation_error(result)]
        print(f"estimation error RMS from 5 s: position {rms[0]:.3f} m, velocity {rms[1]:.3f} m/s, "
              f"attitude {np.degrees(rms[2]):.2f} deg")
    if "battery.voltage" in result:
        import endurance
        print("\n".join(endurance.report(endurance.summary(result, system["capacity"], system["weight"]))))


if __name__ == "__main__":
    main()
