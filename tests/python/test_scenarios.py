"""The paper's two simulations (scenarios/*.toml) through fmpy, checked against
the acceptance criteria of the control issue and against the paper's design of
each attitude loop (design.py), and the same runs through libcosimpy."""

import math

import numpy as np
import pytest
from fmpy import simulate_fmu

from cosim import simulate_cosim
from design import ANGLE_ROUND_OFF, AXES, check_against_design
from scenario_runs import MOTORS, OUTPUTS, load, run

DEG = math.pi / 180
WRENCH = [x for name in ("thrust", "torque_roll", "torque_pitch", "torque_yaw") for x in (name, f"{name}_cmd")]
# What design.py needs, at every controller sample.
FINE = ["roll", "pitch", "yaw", "p", "q", "r", *MOTORS, *[f"{a}_cmd" for a in AXES],
        *[f"torque_{a}" for a in AXES], *[f"torque_{a}_cmd" for a in AXES]]


@pytest.fixture(scope="module")
def run_4_1(fmu_path):
    return run(fmu_path, load("section_4_1"))


@pytest.fixture(scope="module")
def run_4_2(fmu_path):
    return run(fmu_path, load("section_4_2"))


class Fine:
    """A scenario flown with the communication step equal to the control
    period, so that every controller sample is an output row."""

    def __init__(self, fmu_path, name, starts):
        s = load(name)
        self.parameters = {**starts, **s.parameters}
        self.dt = self.parameters["control_period"]
        self.result = simulate_fmu(fmu_path, output=FINE, **{**s.fmpy_arguments(), "output_interval": self.dt})
        self.checked = {}

    def against_design(self, axis):
        """(times, design, bound) of `axis`, asserting the body follows its design."""
        if axis not in self.checked:
            self.checked[axis] = check_against_design(axis, self.result, self.parameters, self.dt)
        return self.checked[axis]


@pytest.fixture(scope="module")
def fine_4_1(fmu_path, starts):
    return Fine(fmu_path, "section_4_1", starts)


@pytest.fixture(scope="module")
def fine_4_2(fmu_path, starts):
    return Fine(fmu_path, "section_4_2", starts)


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
    # How far later steps disturb settled angles through the couplings is
    # bounded at every sample by test_4_1_each_angle_follows_its_design.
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


@pytest.mark.parametrize("axis", AXES)
def test_4_1_each_angle_follows_its_design(fine_4_1, axis):
    """At every controller sample, within the coupling bound of the paper's
    design of its loop (design.py): overshoot, settling and the disturbance by
    the other steps included."""
    times, design, bound = fine_4_1.against_design(axis)
    assert np.max(bound) < 0.5 * DEG  # the couplings stay small beside the 10-45 deg steps


@pytest.mark.parametrize("axis,t_step", [("roll", 10.0), ("pitch", 20.0), ("yaw", 30.0)])
def test_4_1_each_angle_stays_at_zero_before_its_step(fine_4_1, axis, t_step):
    """Until its own step an angle's set point is 0 and so is its design: the
    body moves it only through the couplings. Before the first step (10 s)
    nothing couples (equal rotor speeds, no body rate): 0 up to round-off.
    Then the roll step moves pitch and yaw only through the rotors'
    gyroscopic and Euler torques (~1e-11 rad), and the pitch step, taken at
    -10 deg roll, turns the yaw through the kinematics (~0.1 deg)."""
    times, design, bound = fine_4_1.against_design(axis)
    angle = fine_4_1.result[axis][1:-1]
    first = times < 10.0 - 1e-9
    assert np.max(np.abs(angle[first])) <= ANGLE_ROUND_OFF
    before = times < t_step - 1e-9
    assert np.all(design[before] == 0.0)
    assert np.max(np.abs(angle[before])) <= np.max(bound[before]) + ANGLE_ROUND_OFF


def test_4_2_yaw_stays_at_zero(fine_4_2):
    """Yaw's set point is 0 throughout, and so is its design: the heading moves
    only by what the roll and pitch manoeuvres couple into it."""
    times, design, bound = fine_4_2.against_design("yaw")
    assert np.all(design == 0.0)
    assert np.max(np.abs(fine_4_2.result["yaw"][1:-1])) <= np.max(bound) + ANGLE_ROUND_OFF


def test_4_2_overshoot(run_4_2):
    """x and y fly past the set point by no more than the 2 cm the scenario
    allows at its end (so no swing back from beyond the final tolerance; the
    outer loop's Kd is there for it); z by less than 35 % of its 5 m step, the
    criterion of every step (the paper's z PID has a zero at -Ki/Kp)."""
    r = run_4_2
    assert np.max(r["x"]) - 10 <= 0.02
    assert np.max(r["y"]) - 5 <= 0.02
    assert np.max(r["z"]) - 5 < 0.35 * 5


def test_4_2_respects_tilt_limit_and_ground(run_4_2, starts):
    r = run_4_2
    tilt = np.arccos(np.clip(np.cos(r["roll"]) * np.cos(r["pitch"]), -1, 1))
    # The set point is limited; the attitude loop may overshoot it slightly.
    assert np.max(tilt) <= starts["tilt_max"]
    # It lifts off in the first step and never comes back down (the ground
    # would hold z at 0 exactly, so z >= 0 alone could not fail).
    assert np.all(r["z"][1:] > 0.0)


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
                     input=inputs, output=OUTPUTS + ["vx", "vy", "vz_cmd", "vx_cmd", "vy_cmd", *WRENCH])
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    # The saturation happens in the velocity and acceleration loops, so the
    # rotors never reach their own limits: the thrust stays below
    # m (g + az_max) / cos(tilt_max) ~ 100 N, far from T_max = 6 C_T w_max^2
    # ~ 160 N, and the rotors deliver the asked wrench, to the allocation's
    # round-off (~1e-13). (A check of [0, w_max] alone could not fail: the
    # speeds are clamped to it by construction.)
    speeds = np.stack([r[m][1:] for m in MOTORS])
    assert np.min(speeds) > 0 and np.max(speeds) < starts["motor_speed_max"]
    for name in WRENCH[::2]:
        assert np.max(np.abs(r[name][1:] - r[f"{name}_cmd"][1:])) < 1e-9, name
    # The velocity set points are bounded exactly; the loops follow them with a
    # small overshoot.
    assert np.max(r["vz_cmd"]) <= starts["vz_max"]
    assert np.max(np.hypot(r["vx_cmd"], r["vy_cmd"])) <= starts["v_xy_max"] * (1 + 1e-12)
    assert np.max(r["vz"]) <= starts["vz_max"] * 1.05
    assert np.max(np.hypot(r["vx"], r["vy"])) <= starts["v_xy_max"] * 1.05
