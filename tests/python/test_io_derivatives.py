"""Co-Simulation input interpolation (fmi2SetRealInputDerivatives) and
output derivatives (fmi2GetRealOutputDerivatives)."""

import ctypes

import numpy as np
import pytest
from fmpy import simulate_fmu


def ramp(starts, t_end=3.0):
    """The six rotor speeds ramped from 0.95 to 1.10 x hover. fmpy 0.3.32
    sizes its input-derivative buffer for exactly nine continuous inputs
    (`derivatives=(value_type * 9)()` in simulation.Input), so three unused set
    points ride along at zero to make nine."""
    w_h = np.sqrt(starts["mass"] * starts["g"] / (6 * starts["C_T"]))
    names = [f"motor_speed_cmd[{i}]" for i in range(1, 7)] + ["roll_ref", "pitch_ref", "yaw_ref"]
    # The ramp starts off the communication grid: fmpy gives no slope at the
    # table's first point, so a ramp from t = 0 would be held over the first step.
    rows = [(0.0, *[0.95 * w_h] * 6, 0, 0, 0), (0.05, *[0.95 * w_h] * 6, 0, 0, 0),
            (t_end, *[1.10 * w_h] * 6, 0, 0, 0)]
    return np.array(rows, dtype=[("time", float)] + [(n, float) for n in names])


def test_ramped_input_is_closer_to_the_fine_reference(fmu_path, starts):
    inputs = ramp(starts)
    common = dict(stop_time=3.0, input=inputs, start_values={"z0": 10.0}, output=["z", "vz"])
    reference = simulate_fmu(fmu_path, output_interval=1e-4, **common)
    hold = simulate_fmu(fmu_path, output_interval=0.1, **common)
    ramped = simulate_fmu(fmu_path, output_interval=0.1, set_input_derivatives=True, **common)
    ref_z = np.interp(hold["time"], reference["time"], reference["z"])
    error_hold = np.max(np.abs(hold["z"] - ref_z))
    error_ramped = np.max(np.abs(ramped["z"] - ref_z))
    # Holding each 0.1 s step's start value lags the ramp by half a step; the
    # ramp is followed to the reference's own 1e-4 s hold error.
    assert error_ramped < error_hold / 50, (error_hold, error_ramped)


def test_output_derivatives(slave_factory, vrs):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["z0"]], [5.0])
    s.fmu.exitInitializationMode()
    s.fmu.setReal([vrs[f"motor_speed_cmd[{i}]"] for i in range(1, 7)], [300.0] * 6)
    s.fmu.doStep(0.0, 0.5)
    names = ["x", "y", "z", "vz", "q0", "p"]
    got = s.fmu.getRealOutputDerivatives([vrs[n] for n in names], [1] * len(names))
    expected = s.fmu.getReal([vrs[n] for n in ("vx", "vy", "vz", "der(vz)", "der(q0)", "der(p)")])
    assert list(got) == expected
    assert expected[2] == s.fmu.getReal([vrs["vz"]])[0] != 0.0
    assert s.call("getRealOutputDerivatives", [vrs["roll"]], [1]) == 3
    assert s.logged("fmi2GetRealOutputDerivatives", "derivative of roll is not known")
    assert s.call("getRealOutputDerivatives", [vrs["z"]], [2]) == 3
    assert s.logged("fmi2GetRealOutputDerivatives", "order 2")


def test_input_derivative_checks(slave_factory, vrs):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    assert s.call("setRealInputDerivatives", [vrs["z"]], [1], [1.0]) == 3
    assert s.logged("fmi2SetRealInputDerivatives", "z is not an input")
    assert s.call("setRealInputDerivatives", [vrs["motor_speed_cmd[1]"]], [2], [1.0]) == 3
    assert s.call("setRealInputDerivatives", [vrs["motor_speed_cmd[1]"]], [1], [float("nan")]) == 3
    assert s.logged("fmi2SetRealInputDerivatives", "not finite")
    assert s.call("setRealInputDerivatives", [vrs["motor_speed_cmd[1]"]], [1], [10.0]) == 0
