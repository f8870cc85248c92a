"""Open-loop flight (control_mode 0) through fmpy.simulate_fmu and libcosimpy,
checked against closed-form solutions."""

import numpy as np
import pytest
from fmpy import simulate_fmu

from cosim import simulate_cosim


def hover_speed(starts):
    return np.sqrt(starts["mass"] * starts["g"] / (6 * starts["C_T"]))


def rotor_inputs(speed):
    return {f"motor_speed_cmd[{i}]": speed for i in range(1, 7)}


def test_hover_holds_position(fmu_path, starts):
    start = {**rotor_inputs(hover_speed(starts)), "z0": 10.0, "x0": 1.0, "y0": -2.0}
    r = simulate_fmu(fmu_path, stop_time=10.0, output_interval=0.01, start_values=start,
                     output=["x", "y", "z", "p", "q", "r"])
    # Exact hover: only round-off (1e-16 relative per step) moves the vehicle.
    assert np.max(np.abs(r["z"] - 10.0)) < 1e-6
    assert np.max(np.abs(r["x"] - 1.0)) < 1e-6
    assert np.max(np.abs(r["y"] + 2.0)) < 1e-6
    assert np.max(np.abs([r["p"], r["q"], r["r"]])) < 1e-12


def climb_case(starts):
    speed = 1.05 * hover_speed(starts)
    thrust = 6 * starts["C_T"] * speed**2
    acceleration = thrust / starts["mass"] - starts["g"]
    return rotor_inputs(speed), thrust, acceleration


def test_constant_speed_climb_is_a_parabola(fmu_path, starts):
    """From rest on the ground, a constant thrust above the weight lifts off at
    once; RK4 integrates the quadratic z(t) exactly, up to round-off."""
    inputs, thrust, acceleration = climb_case(starts)
    r = simulate_fmu(fmu_path, stop_time=5.0, output_interval=0.01, start_values=inputs,
                     output=["z", "vz", "thrust"])
    t = r["time"][1:]
    assert np.allclose(r["thrust"][1:], thrust, rtol=1e-12)
    np.testing.assert_allclose(r["z"][1:], 0.5 * acceleration * t**2, rtol=1e-9)
    np.testing.assert_allclose(r["vz"][1:], acceleration * t, rtol=1e-9)


@pytest.mark.parametrize("step", [0.01, 0.05])
def test_libcosimpy_agrees_with_fmpy(fmu_path, model_description, starts, step):
    inputs, _, _ = climb_case(starts)
    outputs = ["x", "y", "z", "vz", "q0", "roll", "motor_speed[1]"]
    reference = simulate_fmu(fmu_path, stop_time=3.0, output_interval=step, start_values=inputs,
                             output=outputs)
    cosim = simulate_cosim(fmu_path, model_description, inputs, outputs, stop_time=3.0, step_size=step)
    n = len(cosim["time"])
    np.testing.assert_allclose(cosim["time"], reference["time"][1:n + 1], atol=1e-12)
    for name in outputs:
        np.testing.assert_allclose(cosim[name], reference[name][1:n + 1], rtol=1e-9, atol=1e-12, err_msg=name)
