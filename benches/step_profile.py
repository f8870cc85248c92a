"""Where a 1 ms `fmi2DoStep` goes, part by part, in instructions under
callgrind: for one library, or for a baseline build and this one side by
side. Each part is the inclusive count of one function of the library
(callgrind's --toggle-collect), so the library must keep its symbols: build
it with `CARGO_PROFILE_RELEASE_STRIP=none cargo build --release -p
hexacopter --target-dir target/prof` (the shipped one is stripped).

    python benches/step_profile.py LIB XML [BASELINE_LIB BASELINE_XML]

Runs `target/fmu_step` (built by `cargo xtask bench`) for 20000 steps per
part: mode 0 and mode 2 with the extras off, then both with every extra on.
"""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
STEPS = 20000
CASES = ("mode0_off", "mode2_off")
EXTRAS_CASES = ("mode0_on", "mode2_on")

# (part, the function whose inclusive count it is); None: the whole step.
FUNCTIONS = [
    ("total", "fmi2DoStep"),
    ("physics sub-step (RK4 of the 13 states, ground test)", "*Hexacopter::advance*"),
    ("controller sample", "*Simulator::sample*"),
    ("sample: Euler angles of the quaternion", "*EulerAngles*from_quaternion*"),
    ("sample: the cascade (PIDs, trigonometry, allocation)", "*CascadedPid::update*"),
    ("sample: the nine PIDs", "*Pid::update_error*"),
    ("sample: allocation", "*ControlAllocator::allocate*"),
    ("sample: the plant's held loads of the new command", "*Hexacopter::update_held_loads*"),
]


def count(library, xml, case, function):
    """Instructions per step inside `function` (callgrind, inclusive)."""
    run = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--toggle-collect={function}", "--callgrind-out-file=/dev/null",
         str(ROOT / "target" / "fmu_step"), library, xml, "--case", case, "--repeats", "1",
         "--steps", str(STEPS)],
        capture_output=True, text=True, check=True)
    collected = re.search(r"Collected : (\d+)", run.stderr)
    return int(collected.group(1)) / STEPS


# With every extra on: the physics' parts (its four evaluations of the
# vehicle's loads and derivative) and the IMU's samples.
EXTRAS_FUNCTIONS = [
    ("total", "fmi2DoStep"),
    ("physics sub-step (RK4 of the 19 states, ground test)", "*Hexacopter::advance*"),
    ("physics: the vehicle's loads (rotors, lag, drag and H-forces, external loads)", "*Vehicle::loads*"),
    ("IMU samples (their share of a step: one in four)", "*take_sample*"),
    ("IMU: the Gaussian noise", "*GaussianNoise::normal_pair*"),
    ("controller sample", "*Simulator::sample*"),
]


def extras_profile(library, xml):
    """{case: {part: instructions per step}} with every extra on."""
    return {case: {part: count(library, xml, case, function) for part, function in EXTRAS_FUNCTIONS}
            for case in EXTRAS_CASES}


def profile(library, xml):
    """{case: {part: instructions per step}}, with the derived parts."""
    out = {}
    for case in CASES:
        parts = {part: count(library, xml, case, function) for part, function in FUNCTIONS}
        cascade = parts["sample: the cascade (PIDs, trigonometry, allocation)"]
        parts["sample: the rest of the cascade (trigonometry, altitude, thrust, Euler rates, limits)"] = (
            cascade - parts["sample: the nine PIDs"] - parts["sample: allocation"])
        parts["sample: measurement (with the sines from the quaternion), set points, output"] = (
            parts["controller sample"] - cascade - parts["sample: Euler angles of the quaternion"]
            - parts["sample: the plant's held loads of the new command"])
        parts["FMI layer and simulator (checks, clocks, inputs; the held loads in mode 0)"] = (
            parts["total"] - parts["physics sub-step (RK4 of the 13 states, ground test)"]
            - parts["controller sample"])
        out[case] = parts
    return out


ORDER = [
    "FMI layer and simulator (checks, clocks, inputs; the held loads in mode 0)",
    "physics sub-step (RK4 of the 13 states, ground test)",
    "controller sample",
    "sample: Euler angles of the quaternion",
    "sample: the nine PIDs",
    "sample: allocation",
    "sample: the rest of the cascade (trigonometry, altitude, thrust, Euler rates, limits)",
    "sample: the plant's held loads of the new command",
    "sample: measurement (with the sines from the quaternion), set points, output",
    "total",
]


def main():
    args = sys.argv[1:]
    if len(args) not in (2, 4):
        sys.exit(__doc__)
    now = profile(*args[:2])
    before = profile(*args[2:]) if len(args) == 4 else None
    if before is None:
        print("| part | mode 0 | mode 2 |\n|---|---|---|")
        for part in ORDER:
            print(f"| {part} | {now['mode0_off'][part]:.0f} | {now['mode2_off'][part]:.0f} |")
    else:
        print_comparison(before, now)
    extras = extras_profile(*args[:2])
    extras_before = extras_profile(*args[2:]) if len(args) == 4 else None
    print("\nEvery extra on:\n")
    if extras_before is None:
        print("| part | mode 0 | mode 2 |\n|---|---|---|")
    else:
        print("| part | mode 0 before | mode 0 now | mode 2 before | mode 2 now |\n|---|---|---|---|---|")
    for part, _ in EXTRAS_FUNCTIONS[1:] + EXTRAS_FUNCTIONS[:1]:
        runs = [extras] if extras_before is None else [extras_before, extras]
        cells = [f"{p[case][part]:.0f}" for case in EXTRAS_CASES for p in runs]
        print(f"| {part} | " + " | ".join(cells) + " |")


def print_comparison(before, now):
    """The parts of both libraries side by side."""
    print("| part | mode 0 before | mode 0 now | mode 2 before | mode 2 now |\n|---|---|---|---|---|")
    for part in ORDER:
        cells = [f"{p[case][part]:.0f}" for case in CASES for p in (before, now)]
        if part.startswith("controller") or part.startswith("sample"):
            cells[0] = cells[1] = ""
        print(f"| {part} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
