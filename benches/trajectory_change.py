"""How far the paper's scenarios move between two builds of the FMU: every
output of every scenario in Co-Simulation (FMI 2.0 and 3.0) and Model
Exchange, the largest difference at any output point, per group of outputs
(positions in m, angles in rad, rotor speeds in rad/s).

    python benches/trajectory_change.py OLD/Hexacopter.fmu NEW/Hexacopter.fmu

Issue 18's bound: 1e-9 in Co-Simulation, 1e-6 in Model Exchange (positions
and angles).
"""

import contextlib
import io
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import scenario_runs as sr  # noqa: E402

GROUPS = {"position (m)": ["x", "y", "z"], "angle (rad)": ["roll", "pitch", "yaw"],
          "rotor speed (rad/s)": sr.MOTORS}


def quietly(run, *args):
    """`run(*args)` without fmpy's line for each input the scenario leaves unset."""
    with contextlib.redirect_stdout(io.StringIO()):
        return run(*args)


def largest(a, b, names):
    return max(float(np.max(np.abs(a[n] - b[n]))) for n in names)


def main():
    old, new = sys.argv[1], sys.argv[2]
    print("| scenario | interface | " + " | ".join(GROUPS) + " |")
    print("|---|---|" + "---|" * len(GROUPS))
    for name in ("section_4_1", "section_4_2", "rotor_loss"):
        scenario = sr.load(name)
        a, b = quietly(sr.run, old, scenario), quietly(sr.run, new, scenario)
        assert np.array_equal(a["time"], b["time"])
        cells = [f"{largest(a, b, names):.1e}" for names in GROUPS.values()]
        print(f"| {name} | Co-Simulation | " + " | ".join(cells) + " |")
        a, b = quietly(sr.run_model_exchange, old, scenario), quietly(sr.run_model_exchange, new, scenario)
        n = min(len(a["time"]), len(b["time"]))
        assert np.array_equal(a["time"][:n], b["time"][:n]), "Model Exchange event times differ"
        a, b = ({k: r[k][:n] for k in sr.ME_COMPARED} for r in (a, b))
        cells = [f"{largest(a, b, names):.1e}" if set(names) <= set(sr.ME_COMPARED) else "" for names in GROUPS.values()]
        print(f"| {name} | Model Exchange | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
