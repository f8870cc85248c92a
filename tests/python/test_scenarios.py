"""The paper's two simulations (scenarios/*.toml) through fmpy, checked against
the acceptance criteria of the control issue, and the same runs through
libcosimpy."""

import math
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu

from conftest import ROOT
from cosim import simulate_cosim

sys.path.insert(0, str(ROOT / "scripts"))
from scenario import load  # noqa: E402

DEG = math.pi / 180
MOTORS = [f"motor_speed[{i}]" for i in range(1, 7)]
OUTPUTS = ["x", "y", "z", "roll", "pitch", "yaw", "vz", *MOTORS]


def run(fmu_path, scenario, **changes):
    args = scenario.fmpy_arguments()
    args["start_values"].update(changes.pop("start_values", {}))
    args.update(changes)
    return simulate_fmu(fmu_path, output=OUTPUTS, **args)


@pytest.fixture(scope="module")
def run_4_1(fmu_path):
    return run(fmu_path, load("section_4_1"))


@pytest.fixture(scope="module")
def run_4_2(fmu_path):
    return run(fmu_path, load("section_4_2"))


def window(r, t0, t1=math.inf):
    return (r["time"] >= t0 - 1e-9) & (r["time"] <= t1 + 1e-9)


def test_4_1_altitude(run_4_1):
    r = run_4_1
    assert np.max(np.abs(r["z"][window(r, 10)] - 8)) < 0.25
    assert np.max(np.abs(r["z"][window(r, 20)] - 8)) < 0.05


def test_4_1_attitude_steps(run_4_1):
    r = run_4_1
    assert np.max(np.abs(r["roll"][window(r, 18, 20)] + 10 * DEG)) < 0.5 * DEG
    assert np.max(np.abs(r["pitch"][window(r, 28, 30)] - 10 * DEG)) < 0.5 * DEG
    # Later steps disturb settled angles through the Euler coupling, by < 2 deg.
    assert np.max(np.abs(r["roll"][window(r, 20)] + 10 * DEG)) < 2 * DEG
    assert np.max(np.abs(r["pitch"][window(r, 30)] - 10 * DEG)) < 2 * DEG
    late = window(r, 45)
    for name, ref in (("roll", -10), ("pitch", 10), ("yaw", 45)):
        assert np.max(np.abs(r[name][late] - ref * DEG)) < 1 * DEG, name


@pytest.mark.parametrize("name,t0,t1,final", [("roll", 10, 20, -10), ("pitch", 20, 30, 10), ("yaw", 30, 50, 45)])
def test_4_1_overshoot_below_35_percent(run_4_1, name, t0, t1, final):
    r = run_4_1
    values = r[name][window(r, t0, t1)] / DEG
    overshoot = (values.min() - final) / final if final < 0 else (values.max() - final) / final
    assert overshoot < 0.35


@pytest.mark.parametrize("t,faster,slower", [(10, [1, 2, 3], [4, 5, 6]), (20, [3, 4], [1, 6]),
                                             (30, [2, 4, 6], [1, 3, 5])])
def test_4_1_motor_reactions(run_4_1, t, faster, slower):
    """The paper's observations of Figs. 7-9, just after each step (one
    communication step, 10 ms: the pitch pattern fades within ~30 ms since Jyy is small)."""
    r = run_4_1
    i = np.searchsorted(r["time"], t + 0.01 - 1e-9)
    w = [r[f"motor_speed[{m}]"][i] for m in range(1, 7)]
    assert min(w[m - 1] for m in faster) > max(w[m - 1] for m in slower), w


def test_4_2_reaches_the_set_point(run_4_2):
    r = run_4_2
    distance = np.sqrt((r["x"] - 10) ** 2 + (r["y"] - 5) ** 2 + (r["z"] - 5) ** 2)
    assert distance[np.searchsorted(r["time"], 10 - 1e-9)] < 0.25
    assert distance[np.searchsorted(r["time"], 20 - 1e-9)] < 0.02
    assert np.max(distance[window(r, 20)]) < 0.02


def test_4_2_respects_tilt_limit_and_ground(run_4_2, starts):
    r = run_4_2
    tilt = np.arccos(np.clip(np.cos(r["roll"]) * np.cos(r["pitch"]), -1, 1))
    # The set point is limited; the attitude loop may overshoot it slightly.
    assert np.max(tilt) <= starts["tilt_max"]
    assert np.min(r["z"]) >= 0.0


@pytest.mark.parametrize("name", ["section_4_1", "section_4_2"])
def test_libcosimpy_agrees_with_fmpy(fmu_path, model_description, name):
    s = load(name)
    reference = run(fmu_path, s, stop_time=min(s.stop_time, 30.0))
    cosim = simulate_cosim(fmu_path, model_description, s.parameters, OUTPUTS, min(s.stop_time, 30.0),
                           s.output_interval, set_points=s.set_point_steps())
    n = len(cosim["time"])
    for name in OUTPUTS:
        np.testing.assert_allclose(cosim[name], reference[name][1:n + 1], rtol=1e-9, atol=1e-9, err_msg=name)


@pytest.mark.parametrize("name", ["section_4_1", "section_4_2"])
def test_communication_step_independence(fmu_path, name):
    """The controller samples on its own clock: 1 ms, 10 ms and 100 ms
    communication steps give the same trajectory."""
    s = load(name)
    runs = {h: run(fmu_path, s, stop_time=12.0, output_interval=h) for h in (0.001, 0.01, 0.1)}
    coarse = runs[0.1]
    for h in (0.001, 0.01):
        fine = runs[h]
        every = round(0.1 / h)
        for out in OUTPUTS:
            np.testing.assert_allclose(fine[out][::every], coarse[out], rtol=0, atol=1e-12, err_msg=f"{out} h={h}")


def test_nan_set_point_is_refused(slave_factory, vrs):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setInteger([vrs["control_mode"]], [2])
    s.fmu.exitInitializationMode()
    assert s.call("setReal", [vrs["z_ref"]], [math.nan]) == 3
    assert s.logged("fmi2SetReal", "z_ref", "not a finite number")
    assert s.fmu.getReal([vrs["z_ref"]]) == [0.0]


def test_extreme_set_point_saturates_cleanly(fmu_path, starts):
    inputs = np.array([(0.0, 1e6, 1e6, 1e6)], dtype=[("time", float), ("x_ref", float), ("y_ref", float),
                                                     ("z_ref", float)])
    r = simulate_fmu(fmu_path, stop_time=20.0, output_interval=0.01, start_values={"control_mode": 2},
                     input=inputs, output=OUTPUTS + ["vx", "vy", "vz_cmd", "vx_cmd", "vy_cmd"])
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    for m in MOTORS:
        assert np.all((r[m] >= 0) & (r[m] <= starts["motor_speed_max"]))
    # The velocity set points are bounded exactly; the loops follow them with a
    # small overshoot.
    assert np.max(r["vz_cmd"]) <= starts["vz_max"]
    assert np.max(np.hypot(r["vx_cmd"], r["vy_cmd"])) <= starts["v_xy_max"] * (1 + 1e-12)
    assert np.max(r["vz"]) <= starts["vz_max"] * 1.05
    assert np.max(np.hypot(r["vx"], r["vy"])) <= starts["v_xy_max"] * 1.05
