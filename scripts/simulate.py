"""Runs one of the paper's scenarios through fmpy and writes the results as CSV
and the paper's figures as PNG.

    python scripts/simulate.py section_4_2 --fmu target/fmu/Hexacopter.fmu --out results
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
from scenario import load  # noqa: E402

RPM = 30 / np.pi
DEG = 180 / np.pi
MOTORS = [f"motor_speed[{i}]" for i in range(1, 7)]


def run(fmu, scenario):
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"] + scenario.inputs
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


def plot_motors(r, path, title, window=None):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    mask = slice(None) if window is None else (r["time"] >= window[0]) & (r["time"] <= window[1])
    for i, name in enumerate(MOTORS, 1):
        ax.plot(r["time"][mask], r[name][mask] * RPM, label=f"motor {i}")
    ax.set(title=title, xlabel="time (s)", ylabel="rotor speed (rpm)")
    ax.legend(ncol=3)
    ax.grid(True)
    save(fig, path)


def plot_tracking(r, path, title, signals):
    """signals: [(output, reference, scale, label, unit)]"""
    fig, axes = plt.subplots(len(signals), 1, figsize=(9, 2.4 * len(signals)), sharex=True)
    for ax, (out, ref, scale, label, unit) in zip(np.atleast_1d(axes), signals):
        ax.plot(r["time"], r[out] * scale, label=label)
        if ref:
            ax.plot(r["time"], r[ref] * scale, "--", label=f"{label} reference")
        ax.set(ylabel=f"{label} ({unit})")
        ax.legend(loc="lower right")
        ax.grid(True)
    np.atleast_1d(axes)[0].set_title(title)
    np.atleast_1d(axes)[-1].set_xlabel("time (s)")
    save(fig, path)


def plot_trajectory(r, path, title, target):
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(r["x"], r["y"], r["z"], label="trajectory")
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


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("scenario", help="section_4_1, section_4_2, or a path to a scenario .toml")
    parser.add_argument("--fmu", required=True)
    parser.add_argument("--out", default="results")
    parser.add_argument("--airframe", help="an airframe preset of airframes/ (paper, typhoon_h480) or a .toml path")
    args = parser.parse_args()
    scenario = load(args.scenario, airframe=args.airframe)
    out = pathlib.Path(args.out) / (scenario.name + (f"_{pathlib.Path(args.airframe).stem}" if args.airframe else ""))
    out.mkdir(parents=True, exist_ok=True)
    result, seconds = run(args.fmu, scenario)
    write_csv(result, out / "trajectory.csv")
    if "roll_ref" in result.dtype.names and "x_ref" not in result.dtype.names:
        figures_4_1(result, out)
    if "x_ref" in result.dtype.names:
        figures_4_2(result, out)
    print(f"{scenario.title}: simulated {scenario.stop_time} s in {seconds:.2f} s; wrote {out}/")
    print(", ".join(sorted(p.name for p in out.iterdir())))


if __name__ == "__main__":
    main()
