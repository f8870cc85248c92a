"""Runs a scenario through fmpy and writes the results as CSV, PNG plots and
an animated GIF of the flight.

    python scripts/simulate.py section_4_2 --fmu target/fmu/Hexacopter.fmu --out results

The plots follow what the scenario contains. The paper's two scenarios (set
points of section 4.1 or 4.2 and nothing else driven) get the paper's
figures. Every scenario gets position.png (x, y, z against their set points),
attitude.png (roll, pitch, yaw), motor_speeds.png and trajectory_3d.png
unless a paper figure already shows the same, and rotor_health.png when a
rotor_health input is driven; a change of a rotor's health is marked on the
plots against time. flight.gif (scripts/animate.py) shows the flight with the
vehicle's attitude, and flight_still.png one of its frames.
"""

import argparse
import pathlib
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import animate  # noqa: E402
from scenario import load  # noqa: E402

RPM = 30 / np.pi
DEG = 180 / np.pi
MOTORS = [f"motor_speed[{i}]" for i in range(1, 7)]
HEALTH = [f"rotor_health[{i}]" for i in range(1, 7)]
# The inputs each of the paper's scenarios drives, with its control mode.
PAPER = {"4_1": (1, {"roll_ref", "pitch_ref", "yaw_ref", "z_ref"}), "4_2": (2, {"x_ref", "y_ref", "z_ref", "yaw_ref"})}


def run(fmu, scenario):
    """The simulation result: every output, every input the scenario drives
    and the six rotor healths (driven or not), at every output interval."""
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"] + scenario.inputs
    outputs += [h for h in HEALTH if h not in outputs]
    started = time.perf_counter()
    result = simulate_fmu(fmu, output=outputs, **scenario.fmpy_arguments(fmu))
    return result, time.perf_counter() - started


def write_csv(result, path):
    names = result.dtype.names
    np.savetxt(path, np.column_stack([result[n] for n in names]), delimiter=",", header=",".join(names),
               comments="", fmt="%.10g")


def save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def health_events(r):
    """[(time, rotor, health)]: each change of a rotor's health in the result.
    fmpy records a row after the step that ends at its time, with the inputs
    that step was taken with: a value first seen at row k acts from the row
    before on."""
    events = []
    for i, name in enumerate(HEALTH, 1):
        if name in r.dtype.names:
            changes = np.flatnonzero(np.diff(r[name]) != 0) + 1
            events += [(float(r["time"][k - 1]), i, float(r[name][k])) for k in changes]
    return sorted(events)


def event_label(rotor, health):
    return f"rotor {rotor} lost" if health <= 0 else f"rotor {rotor} health {health:g}"


def mark_events(ax, events, window=None):
    """A dotted vertical line at each health change (in `window`, if given),
    labelled for the legend."""
    for t, rotor, health in events:
        if window is None or window[0] <= t <= window[1]:
            ax.axvline(t, color="k", ls=":", lw=1.2, label=f"{event_label(rotor, health)} ({t:g} s)")


def plot_motors(r, path, title, window=None, events=()):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    mask = slice(None) if window is None else (r["time"] >= window[0]) & (r["time"] <= window[1])
    lost = {rotor: t for t, rotor, health in events if health <= 0}
    for i, name in enumerate(MOTORS, 1):
        label = f"motor {i}" + (f" (propeller lost at {lost[i]:g} s)" if i in lost else "")
        style = dict(ls="--", lw=2.0, zorder=3) if i in lost else {}
        ax.plot(r["time"][mask], r[name][mask] * RPM, label=label, **style)
    mark_events(ax, events, window)
    ax.set(title=title, xlabel="time (s)", ylabel="rotor speed (rpm)")
    ax.legend(ncol=3)
    ax.grid(True)
    save(fig, path)


def plot_tracking(r, path, title, signals, events=(), legend="lower right"):
    """signals: [(output, reference, scale, label, unit)]"""
    fig, axes = plt.subplots(len(signals), 1, figsize=(9, 2.4 * len(signals)), sharex=True)
    for ax, (out, ref, scale, label, unit) in zip(np.atleast_1d(axes), signals):
        ax.plot(r["time"], r[out] * scale, label=label)
        if ref and ref in r.dtype.names:
            ax.plot(r["time"], r[ref] * scale, "--", label=f"{label} set point")
        mark_events(ax, events)
        ax.set(ylabel=f"{label} ({unit})")
        ax.legend(loc=legend, fontsize=8)
        ax.grid(True)
    np.atleast_1d(axes)[0].set_title(title)
    np.atleast_1d(axes)[-1].set_xlabel("time (s)")
    save(fig, path)


def plot_trajectory(r, path, title, target):
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(r["x"], r["y"], r["z"], label="trajectory")
    if target is not None:
        ax.scatter(*target, color="red", label="set point")
    ax.scatter(r["x"][0], r["y"][0], r["z"][0], color="black", label="start")
    ax.set(title=title, xlabel="x (m)", ylabel="y (m)", zlabel="z (m)")
    ax.legend()
    save(fig, path)


def plot_error(r, path, title):
    fig, ax = plt.subplots(figsize=(9, 4))
    for axis in "xyz":
        ax.plot(r["time"], r[f"{axis}_ref"] - r[axis], label=f"e_{axis} = {axis}_ref - {axis}")
    distance = np.sqrt(sum((r[f"{a}_ref"] - r[a]) ** 2 for a in "xyz"))
    ax.plot(r["time"], distance, "k", label="distance to set point")
    ax.set(title=title, xlabel="time (s)", ylabel="tracking error (m)")
    ax.legend()
    ax.grid(True)
    save(fig, path)


def plot_health(r, path, title, events):
    """The six rotor healths, one strip each."""
    fig, axes = plt.subplots(6, 1, figsize=(9, 6.5), sharex=True, sharey=True)
    for i, (ax, name) in enumerate(zip(axes, HEALTH), 1):
        ax.plot(r["time"], r[name], drawstyle="steps-post", color=f"C{i - 1}")
        for t, rotor, health in events:
            if rotor == i:
                ax.axvline(t, color="k", ls=":", lw=1.2)
                ax.annotate(f" {event_label(rotor, health)} at {t:g} s", (t, 0.5), fontsize=8, va="center")
        ax.set_ylim(-0.1, 1.1)
        ax.set_yticks([0, 1])
        ax.set_ylabel(f"rotor {i}", rotation=0, ha="right", va="center")
        ax.grid(True)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time (s)")
    save(fig, path)


def paper_scenario(scenario):
    """"4_1" or "4_2" when the scenario is set up as one of the paper's: its
    control mode, driving that section's set points and nothing else."""
    driven = set(scenario.inputs)
    for section, (mode, inputs) in PAPER.items():
        if scenario.parameters.get("control_mode") == mode and driven <= inputs:
            return section
    return None


def general_figures(r, out, title, skip, events, health_driven):
    """The plots of any scenario, but those in `skip` (a paper figure shows
    them already); rotor_health.png whenever a rotor's health is driven
    (`health_driven`) or is not 1 somewhere."""
    marked = f"{title}\n(dotted: {', '.join(event_label(i, h) + f' at {t:g} s' for t, i, h in events)})" \
        if events else title
    if "position" not in skip:
        plot_tracking(r, out / "position.png", f"Position: {marked}", [
            (a, f"{a}_ref", 1, a, "m") for a in "xyz"], events, legend="best")
    if "attitude" not in skip:
        plot_tracking(r, out / "attitude.png", f"Attitude: {marked}", [
            (a, f"{a}_ref", DEG, a, "deg") for a in ("roll", "pitch", "yaw")], events, legend="best")
    if "motor_speeds" not in skip:
        plot_motors(r, out / "motor_speeds.png", f"Motor speeds: {marked}", events=events)
    if "trajectory_3d" not in skip:
        target = tuple(r[f"{a}_ref"][-1] for a in "xyz") if all(f"{a}_ref" in r.dtype.names for a in "xyz") else None
        plot_trajectory(r, out / "trajectory_3d.png", f"Path: {title}", target)
    if health_driven or any(h in r.dtype.names and (r[h] != 1).any() for h in HEALTH):
        plot_health(r, out / "rotor_health.png", f"Rotor health: {title}", events)


def figures_4_1(r, out):
    plot_tracking(r, out / "fig05_altitude_attitude.png", "Fig. 5: altitude and attitude control", [
        ("z", "z_ref", 1, "z", "m"), ("roll", "roll_ref", DEG, "roll", "deg"),
        ("pitch", "pitch_ref", DEG, "pitch", "deg"), ("yaw", "yaw_ref", DEG, "yaw", "deg")])
    plot_motors(r, out / "fig06_motor_speeds.png", "Fig. 6: speed of motors")
    plot_motors(r, out / "fig07_motors_roll_step.png", "Fig. 7: motors when the roll set point steps (10 s)", (9.5, 12))
    plot_motors(r, out / "fig08_motors_pitch_step.png", "Fig. 8: motors when the pitch set point steps (20 s)",
                (19.5, 22))
    plot_motors(r, out / "fig09_motors_yaw_step.png", "Fig. 9: motors when the yaw set point steps (30 s)", (29.5, 32))


def figures_4_2(r, out):
    target = (r["x_ref"][-1], r["y_ref"][-1], r["z_ref"][-1])
    plot_trajectory(r, out / "fig11_trajectory_3d.png", "Fig. 11: tracking of the reference point", target)
    plot_tracking(r, out / "fig11_position.png", "Fig. 11: position against set point", [
        ("x", "x_ref", 1, "x", "m"), ("y", "y_ref", 1, "y", "m"), ("z", "z_ref", 1, "z", "m"),
        ("roll", None, DEG, "roll", "deg"), ("pitch", None, DEG, "pitch", "deg")])
    plot_error(r, out / "fig12_tracking_error.png", "Fig. 12: tracking error")
    plot_motors(r, out / "fig13_motor_speeds.png", "Fig. 13: speed of motors during trajectory tracking")
    plot_motors(r, out / "fig14_motors_zoom.png", "Fig. 14: motors during the first seconds of tracking", (0, 3))


def arm_length(fmu, scenario):
    """The airframe's arm length: the scenario's (or its preset's), else the FMU's default."""
    if "arm_length" in scenario.parameters:
        return float(scenario.parameters["arm_length"])
    return next(float(v.start) for v in read_model_description(fmu).modelVariables if v.name == "arm_length")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("scenario", help="section_4_1, section_4_2, rotor_loss, or a path to a scenario .toml")
    parser.add_argument("--fmu", required=True)
    parser.add_argument("--out", default="results")
    parser.add_argument("--airframe", help="an airframe preset of airframes/ (paper, typhoon_h480) or a .toml path")
    parser.add_argument("--max-frames", type=int, default=300, help="frames of flight.gif at most (default 300)")
    args = parser.parse_args()
    scenario = load(args.scenario, airframe=args.airframe)
    preset = pathlib.Path(args.airframe).stem if args.airframe else None
    out = pathlib.Path(args.out) / (scenario.name + (f"_{preset}" if preset else ""))
    out.mkdir(parents=True, exist_ok=True)
    result, seconds = run(args.fmu, scenario)
    write_csv(result, out / "trajectory.csv")
    title = scenario.title + (f" [{preset}]" if preset else "")
    section = paper_scenario(scenario)
    if section == "4_1":
        figures_4_1(result, out)
    if section == "4_2":
        figures_4_2(result, out)
    covered = {"4_1": {"attitude", "motor_speeds"}, "4_2": {"position", "motor_speeds", "trajectory_3d"}}
    general_figures(result, out, title, covered.get(section, set()), health_events(result),
                    any(name in HEALTH for name in scenario.inputs))
    print(f"{title}: simulated {scenario.stop_time} s in {seconds:.2f} s; wrote {out}/")

    # The animation reads the CSV only, as it would any other trajectory.csv.
    started = time.perf_counter()
    columns = animate.read_trajectory(out / "trajectory.csv")
    arm = arm_length(args.fmu, scenario)
    frames, speed, scale = animate.animate(columns, out / "flight.gif", arm, title=title, max_frames=args.max_frames)
    gif_seconds = time.perf_counter() - started
    at = animate.default_still_time(columns)
    animate.still(columns, out / "flight_still.png", at, arm, scale, title=title)
    size = (out / "flight.gif").stat().st_size / 1e6
    print(f"flight.gif: {frames} frames (played x{speed:.2g}, airframe drawn x{scale:g}), {size:.2f} MB "
          f"in {gif_seconds:.1f} s; flight_still.png at t = {at:g} s")
    print(", ".join(sorted(p.name for p in out.iterdir())))


if __name__ == "__main__":
    main()
