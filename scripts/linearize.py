"""Extracts the hover linearization dx/dt = A x + B u of the hexacopter FMU
through fmpy and fmi2GetDirectionalDerivative (exact, no finite differences).

    .venv/bin/python scripts/linearize.py target/fmu/Hexacopter.fmu

x: the 19 states (x, y, z, vx, vy, vz, q0..q3, p, q, r, motor_state[1..6]); u: the six rotor
speed commands (rad/s). The FMU is a Model Exchange instance in control_mode 0,
hovering at z = 10 m with every rotor at sqrt(m g / (6 C_T)).
"""

import argparse
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model


def hover_linearization(fmu_path):
    """Returns (A, B, state_names, input_names) at hover."""
    md = read_model_description(fmu_path)
    variables = {v.name: v for v in md.modelVariables}
    starts = {n: float(v.start) for n, v in variables.items() if v.start is not None and v.type == "Real"}
    states = [d.variable.derivative.name for d in md.derivatives]
    derivatives = [d.variable.name for d in md.derivatives]
    inputs = [f"motor_speed_cmd[{i}]" for i in range(1, 7)]
    hover = np.sqrt(starts["mass"] * starts["g"] / (6 * starts["C_T"]))
    directory = tempfile.mkdtemp()
    try:
        extract(fmu_path, directory)
        fmu = FMU2Model(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.modelExchange.modelIdentifier,
                        instanceName="linearize")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal([variables["z0"].valueReference], [10.0])
        fmu.setReal([variables[n].valueReference for n in inputs], [hover] * 6)
        fmu.exitInitializationMode()
        fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
        vr = lambda names: [variables[n].valueReference for n in names]  # noqa: E731
        unknowns = vr(derivatives)

        def column(known):
            return np.array(fmu.getDirectionalDerivative(unknowns, vr([known]), [1.0]))

        A = np.column_stack([column(s) for s in states])
        B = np.column_stack([column(u) for u in inputs])
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    return A, B, states, inputs


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("fmu", nargs="?", default="target/fmu/Hexacopter.fmu",
                        help="the FMI 2.0 hexacopter FMU (default: target/fmu/Hexacopter.fmu)")
    args = parser.parse_args()
    A, B, states, inputs = hover_linearization(args.fmu)
    np.set_printoptions(precision=4, suppress=True, linewidth=160)
    print("states:", ", ".join(states))
    print("A =\n", A)
    print("inputs:", ", ".join(inputs))
    print("B =\n", B)


if __name__ == "__main__":
    main()
