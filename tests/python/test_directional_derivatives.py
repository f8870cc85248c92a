"""fmi2GetDirectionalDerivative: exact Jacobians, checked against central
finite differences through the FMU and against the known hover structure."""

import ctypes
import sys

import numpy as np
import pytest
from fmpy.fmi2 import FMU2Model

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from linearize import hover_linearization  # noqa: E402

MOTORS = range(1, 7)
STATES = ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "p", "q", "r"] + [f"motor_state[{i}]" for i in MOTORS]
DERIVATIVES = ["vx", "vy", "vz", "der(vx)", "der(vy)", "der(vz)", "der(q0)", "der(q1)", "der(q2)", "der(q3)",
               "der(p)", "der(q)", "der(r)"] + [f"der(motor_state[{i}])" for i in MOTORS]
NX = len(STATES)
INPUTS = ([f"motor_speed_cmd[{i}]" for i in MOTORS] + ["wind_x", "wind_y", "wind_z"]
          + [f"force_ext_{a}" for a in "xyz"] + [f"torque_ext_{a}" for a in "xyz"]
          + [f"rotor_health[{i}]" for i in MOTORS])
OUTPUTS = (["roll", "pitch", "yaw", "thrust", "torque_roll", "torque_pitch", "torque_yaw", "airspeed"]
           + [f"motor_speed[{i}]" for i in MOTORS])
# Every effect beyond the paper on, for the second configuration: motor lag,
# body and rotor drag (the inputs then bring wind, force, torque and health).
EXTRAS = {"motor_time_constant_up": 0.0125, "motor_time_constant_down": 0.025, "Cd_x": 0.3, "Cd_y": 0.4,
          "Cd_z": 0.6, "rotor_drag_coefficient": 8e-4}


@pytest.fixture(scope="module")
def hover(fmu_path):
    return hover_linearization(fmu_path)


def test_hover_structure(hover, starts):
    A, B, states, inputs = hover
    g = starts["g"]
    assert states == STATES
    i = {n: k for k, n in enumerate(STATES)}
    # A small pitch theta at level hover is dq2 = theta/2, so d(ax)/d(pitch) = g:
    assert 0.5 * A[i["vx"], i["q2"]] == pytest.approx(g, rel=1e-12)
    # and a small roll phi is dq1 = phi/2: d(ay)/d(roll) = -g.
    assert 0.5 * A[i["vy"], i["q1"]] == pytest.approx(-g, rel=1e-12)
    np.testing.assert_array_equal(A[:3, 3:6], np.eye(3))  # d(xi)/dt = v
    np.testing.assert_allclose(A[i["q1"]:i["q3"] + 1, i["p"]:i["r"] + 1], 0.5 * np.eye(3), rtol=1e-15)  # S(identity)
    assert np.all(A[:, :3] == 0)  # nothing depends on position
    w_h = np.sqrt(starts["mass"] * g / (6 * starts["C_T"]))
    np.testing.assert_allclose(B[i["vz"]], 2 * starts["C_T"] * w_h / starts["mass"], rtol=1e-12)
    # Roll torque per eq. (18): motors 1-3 negative, 4-6 positive, 2 and 5 twice as strong.
    roll = B[i["p"]] * starts["Jxx"] / (2 * w_h * starts["C_T"] * starts["arm_length"])
    np.testing.assert_allclose(roll, [-0.5, -1, -0.5, 0.5, 1, 0.5], atol=1e-12)
    # Without motor dynamics the rotor states are inert: zero rows and columns.
    assert np.all(A[13:] == 0) and np.all(A[:, 13:] == 0) and np.all(B[13:] == 0)


@pytest.fixture(params=["paper", "extras"])
def me_instance(request, model_description, unzipped, vrs):
    fmu = FMU2Model(guid=model_description.guid, unzipDirectory=unzipped,
                    modelIdentifier=model_description.modelExchange.modelIdentifier, instanceName="jacobian")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    parameters = {"z0": 50.0} | (EXTRAS if request.param == "extras" else {})
    fmu.setReal([vrs[n] for n in parameters], list(parameters.values()))
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    yield fmu
    fmu.terminate()
    fmu.freeInstance()


def random_point(rng):
    """States and inputs away from the non-smooth places: the rotor states at
    least 20 rad/s from their commands (where the lag switches its time
    constant), the air speed at least a few m/s."""
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w = rng.uniform(150, 400, 6)
    rotors = w + rng.choice([-1, 1], 6) * rng.uniform(20, 60, 6)
    x = np.concatenate([rng.uniform(-5, 5, 2), [50.0], rng.uniform(-3, 3, 3), q, rng.uniform(-3, 3, 3), rotors])
    u = np.concatenate([w, rng.uniform(4, 8, 3), rng.uniform(-20, 20, 3), rng.uniform(-1, 1, 3),
                        rng.uniform(0.3, 0.9, 6)])
    return x, u


@pytest.mark.parametrize("seed", range(5))
def test_agrees_with_central_differences(me_instance, vrs, seed):
    """Every column (19 states, 21 inputs) of the derivatives' and outputs'
    Jacobian, in the paper's model and with every extra on."""
    fmu = me_instance
    rng = np.random.default_rng(seed)
    x, u = random_point(rng)

    def f(x_, u_):
        fmu.setContinuousStates((ctypes.c_double * NX)(*x_), NX)
        fmu.setReal([vrs[n] for n in INPUTS], list(u_))
        dx = (ctypes.c_double * NX)()
        fmu.getDerivatives(dx, NX)
        return np.array(dx), np.array(fmu.getReal([vrs[n] for n in OUTPUTS]))

    def exact(known):
        f(x, u)
        unknowns = [vrs[n] for n in DERIVATIVES + OUTPUTS]
        column = np.array(fmu.getDirectionalDerivative(unknowns, [vrs[known]], [1.0]))
        return column[:NX], column[NX:]

    point = np.concatenate([x, u])
    for j, known in enumerate(STATES + INPUTS):
        h = 1e-6 * max(1.0, abs(point[j]))
        step = np.zeros(len(point))
        step[j] = h
        (fp, yp), (fm, ym) = f(x + step[:NX], u + step[NX:]), f(x - step[:NX], u - step[NX:])
        fd_f, fd_y = (fp - fm) / (2 * h), (yp - ym) / (2 * h)
        ex_f, ex_y = exact(known)
        # The paper's dynamics are quadratic in every variable, so central
        # differences have no truncation error there; drag (|v| v) adds one of
        # order h^2 times its third derivative, far below the rounding, which
        # leaves ~1e-10 of the column's scale.
        assert np.linalg.norm(ex_f - fd_f) <= 1e-6 * max(1.0, np.linalg.norm(ex_f)), known
        assert np.linalg.norm(ex_y - fd_y) <= 1e-6 * max(1.0, np.linalg.norm(ex_y)), known


def test_unknowns_and_knowns_are_checked(slave_factory, vrs, starts):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    assert s.call("getDirectionalDerivative", [vrs["der(vx)"]], [vrs["mass"]], [1.0]) == 3
    assert s.logged("fmi2GetDirectionalDerivative", "mass is not a continuous state or an input")
    assert s.call("getDirectionalDerivative", [vrs["x_error"]], [vrs["z"]], [1.0]) == 3
    assert s.logged("fmi2GetDirectionalDerivative", "no directional derivative of x_error")
    assert s.call("getDirectionalDerivative", [vrs["der(vz)"]], [vrs["z"]], [float("nan")]) == 3
    assert s.logged("fmi2GetDirectionalDerivative", "seed of z = NaN is not finite")
    # A legal call answers with the value: a state's tangent along its own seed is the seed,
    assert s.fmu.getDirectionalDerivative([vrs["z"]], [vrs["z"]], [2.0]) == [2.0]
    # and, once the rotors turn at w (level, at rest), d der(vz) / d w_1 = 2 C_T w / m (eq. 17, 24).
    s.fmu.setReal([vrs[f"motor_speed_cmd[{i}]"] for i in range(1, 7)], [300.0] * 6)
    s.fmu.doStep(0.0, 0.01)
    got = s.fmu.getDirectionalDerivative([vrs["der(vz)"]], [vrs["motor_speed_cmd[1]"]], [1.0])
    # Exact tangents: only the rounding of a few products and of cos(tilt) = 1.
    assert got == [pytest.approx(2 * starts["C_T"] * 300.0 / starts["mass"], rel=1e-12)]


@pytest.mark.parametrize("seed", range(3))
def test_outputs_declared_independent_of_an_input_do_not_move_with_it(me_instance, model_description, vrs, seed):
    """ModelStructure/Outputs names the inputs each output depends on: every
    other input must have an exactly zero directional derivative on it, in
    the paper's model and with every extra on (mode 0, where the rotor
    commands act at once)."""
    fmu = me_instance
    x, u = random_point(np.random.default_rng(100 + seed))
    fmu.setContinuousStates((ctypes.c_double * NX)(*x), NX)
    fmu.setReal([vrs[n] for n in INPUTS], list(u))
    dx = (ctypes.c_double * NX)()
    fmu.getDerivatives(dx, NX)
    declared = {o.variable.name: {d.name for d in o.dependencies} for o in model_description.outputs}
    assert all(declared[o] is not None for o in OUTPUTS)
    independent = 0
    for known in INPUTS:
        column = fmu.getDirectionalDerivative([vrs[o] for o in OUTPUTS], [vrs[known]], [1.0])
        for output, value in zip(OUTPUTS, column):
            if known not in declared[output]:
                assert value == 0.0, f"{output} declared independent of {known}, but d/d{known} = {value}"
                independent += 1
    # Most pairs are independent: the state outputs feed through nothing.
    assert independent > 0.7 * len(INPUTS) * len(OUTPUTS)
