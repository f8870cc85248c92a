"""Model Exchange in the same binary: the paper's scenarios integrated by
fmpy's CVode agree with Co-Simulation; the controller's samples are time
events and the ground contact is a state event."""

import ctypes

import numpy as np
import pytest
from fmpy import simulate_fmu

from scenario_runs import ME_COMPARED, ME_TOLERANCE, assert_within, at_cs_times, load, run_model_exchange


@pytest.mark.parametrize("name", ["section_4_1", "section_4_2"])
def test_scenario_agrees_with_co_simulation(fmu_path, name):
    """Within ME_TOLERANCE (1e-4 m and 1e-4 rad) over the whole run, CVode at
    1e-12 (see scenario_runs.py)."""
    s = load(name)
    cs = simulate_fmu(fmu_path, output=ME_COMPARED, **s.fmpy_arguments())
    me = at_cs_times(run_model_exchange(fmu_path, s), cs)
    assert_within(me, cs, ME_COMPARED, ME_TOLERANCE)


def test_open_loop_climb_and_landing(fmu_path, starts):
    """Mode 0 in ME: climb at constant thrust, then the rotors stop and the
    vehicle falls; touchdown is a state event at z = 0 that leaves it at rest."""
    w_h = np.sqrt(starts["mass"] * starts["g"] / (6 * starts["C_T"]))
    names = [f"motor_speed_cmd[{i}]" for i in range(1, 7)]
    rows = [(0.0, *[1.1 * w_h] * 6), (2.0, *[1.1 * w_h] * 6), (2.0, *[0.0] * 6), (6.0, *[0.0] * 6)]
    inputs = np.array(rows, dtype=[("time", float)] + [(n, float) for n in names])
    r = simulate_fmu(fmu_path, fmi_type="ModelExchange", stop_time=6.0, output_interval=0.01, input=inputs,
                     relative_tolerance=1e-10, output=["z", "vz"])
    a = 6 * starts["C_T"] * (1.1 * w_h) ** 2 / starts["mass"] - starts["g"]
    i2 = np.searchsorted(r["time"], 2.0)
    assert r["z"][i2] == pytest.approx(0.5 * a * 4.0, rel=1e-7)
    z2, v2 = 0.5 * a * 4.0, 2 * a
    t_land = 2.0 + (v2 + np.sqrt(v2**2 + 2 * starts["g"] * z2)) / starts["g"]
    assert t_land < 6.0
    after = r["time"] > t_land + 0.01
    assert np.all(r["z"][after] == 0.0) and np.all(r["vz"][after] == 0.0)
    assert np.min(r["z"]) > -1e-6


def test_validation_with_both_interfaces(model_description):
    assert model_description.modelExchange is not None and model_description.coSimulation is not None
    assert model_description.modelExchange.modelIdentifier == model_description.coSimulation.modelIdentifier
    states = [d.variable.derivative.name for d in model_description.derivatives]
    assert states == ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "p", "q", "r"] + [
        f"motor_state[{i}]" for i in range(1, 7)]
    assert model_description.numberOfEventIndicators == 1


def test_me_only_calls_are_refused_on_a_co_simulation_instance(slave_factory):
    s = slave_factory()
    lib = s.fmu.dll
    lib.fmi2EnterEventMode.argtypes = [ctypes.c_void_p]
    assert lib.fmi2EnterEventMode(s.fmu.component) == 3
    assert s.logged("fmi2EnterEventMode", "only for ModelExchange")
