"""The standard's state machine and argument checks through fmpy's low-level
FMU2Slave and ctypes: every illegal call returns fmi2Error, changes nothing,
the process survives, and the log names the function and the cause."""

import ctypes
import math

import pytest
from fmpy.fmi2 import FMU2Slave, fmi2Real, fmi2ValueReference

OK, WARNING, DISCARD, ERROR, FATAL = range(5)


def in_state(slave, state, vrs):
    """Brings a fresh slave into `state`."""
    if state == "Instantiated":
        return
    slave.fmu.setupExperiment(startTime=0.0, stopTime=10.0)
    slave.fmu.enterInitializationMode()
    if state == "InitializationMode":
        return
    slave.fmu.exitInitializationMode()
    if state == "StepComplete":
        return
    slave.fmu.doStep(0.0, 0.01)
    slave.fmu.terminate()
    assert state == "Terminated"


ILLEGAL = {
    "Instantiated": [("exitInitializationMode",), ("doStep", 0.0, 0.01), ("terminate",),
                     ("getReal", [3]), ("cancelStep",)],
    "InitializationMode": [("setupExperiment", None, 0.0), ("enterInitializationMode",),
                           ("doStep", 0.0, 0.01), ("terminate",), ("cancelStep",)],
    "StepComplete": [("setupExperiment", None, 0.0), ("enterInitializationMode",),
                     ("exitInitializationMode",), ("cancelStep",)],
    "Terminated": [("doStep", 0.01, 0.01), ("enterInitializationMode",), ("exitInitializationMode",),
                   ("terminate",), ("setReal", [100], [1.0]), ("setupExperiment", None, 0.0)],
}


@pytest.mark.parametrize("state,call", [(s, c) for s, calls in ILLEGAL.items() for c in calls],
                         ids=lambda x: x if isinstance(x, str) else x[0])
def test_illegal_call_is_refused(slave_factory, vrs, state, call):
    s = slave_factory()
    in_state(s, state, vrs)
    assert s.call(*call) == ERROR
    assert s.logged("fmi2" + call[0][0].upper() + call[0][1:], f"not allowed in state {state}"), s.messages
    assert s.formats == {b"%s"}


def test_instance_still_works_after_refused_calls(slave_factory, vrs):
    s = slave_factory()
    assert s.call("doStep", 0.0, 0.01) == ERROR
    in_state(s, "StepComplete", vrs)
    assert s.call("doStep", 0.0, 0.01) == OK
    assert s.fmu.getReal([vrs["z"]]) == [0.0]


def test_unknown_value_reference(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    assert s.call("getReal", [vrs["z"], 9999]) == ERROR
    assert s.logged("fmi2GetReal", "unknown Real value reference 9999")
    assert s.call("setInteger", [4242], [1]) == ERROR
    assert s.logged("fmi2SetInteger", "unknown Integer value reference 4242")
    assert s.call("getString", [0]) == ERROR
    assert s.logged("fmi2GetString", "unknown String value reference 0")


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_is_refused_and_not_stored(slave_factory, vrs, bad):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    cmd = [vrs[f"motor_speed_cmd[{i}]"] for i in (1, 2)]
    s.fmu.setReal(cmd, [100.0, 100.0])
    assert s.call("setReal", cmd, [200.0, bad]) == ERROR
    assert s.logged("fmi2SetReal", "motor_speed_cmd[2]", "not a finite number")
    # Neither value of the refused call was stored.
    assert s.fmu.getReal(cmd) == [100.0, 100.0]


def test_writing_an_output_is_refused(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    assert s.call("setReal", [vrs["z"]], [5.0]) == ERROR
    assert s.logged("fmi2SetReal", "cannot set z", "output")
    assert s.fmu.getReal([vrs["z"]]) == [0.0]


def test_fixed_parameter_after_initialization_is_refused(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    assert s.call("setReal", [vrs["mass"]], [7.0]) == ERROR
    assert s.logged("fmi2SetReal", "cannot set mass", "fixed parameter", "StepComplete")
    assert s.fmu.getReal([vrs["mass"]]) == [6.38]


def test_integer_outside_its_range_is_refused(slave_factory, vrs):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    assert s.call("setInteger", [vrs["control_mode"]], [7]) == ERROR
    assert s.logged("fmi2SetInteger", "control_mode", "outside")


def test_invalid_parameter_is_reported_at_initialization(slave_factory, vrs):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["mass"]], [-1.0])
    assert s.call("exitInitializationMode") == ERROR
    assert s.logged("fmi2ExitInitializationMode", "mass", "-1", "> 0")
    # Correcting it lets initialization finish; the paper's inertia is only a
    # note (logged at fmi2OK in logEvents), not a warning.
    s.fmu.setReal([vrs["mass"]], [6.38])
    assert s.call("exitInitializationMode") == OK
    assert s.call("doStep", 0.0, 0.01) == OK


def test_plausible_inertia_gives_no_warning(slave_factory, vrs):
    """Jzz = 0.2 <= Jxx + Jyy = 0.201428: a possible body, nothing to say."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["Jzz"]], [0.2])
    assert s.call("exitInitializationMode") == OK
    assert not s.messages


def test_the_papers_inertia_is_noted_and_simulated_as_given(slave_factory, vrs, starts):
    """The paper's Jzz = 0.29239 > Jxx + Jyy: initialization returns OK (a
    note in logEvents, not shown without debug logging) and goes on, and the
    body is simulated with the inertia as given: at rest in the air a yaw
    torque gives der(r) = torque_yaw / Jzz."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["z0"]], [10.0])
    assert s.call("exitInitializationMode") == OK
    assert not s.messages
    w = [300.0, 310.0] * 3  # motors 2, 4, 6 faster: a positive yaw torque (eq. 21)
    s.fmu.setReal([vrs[f"motor_speed_cmd[{i}]"] for i in range(1, 7)], w)
    assert s.call("doStep", 0.0, 1e-9) == OK
    torque, der_r = s.fmu.getReal([vrs["torque_yaw"], vrs["der(r)"]])
    assert torque > 0
    # p = q = 0 (the pattern has no roll or pitch torque), so no Euler or
    # gyroscopic term: exact up to round-off.
    assert der_r == pytest.approx(torque / starts["Jzz"], rel=1e-12)


def test_an_inertia_beyond_the_papers_is_a_warning(slave_factory, vrs):
    """Jzz = 0.4 = 1.99 (Jxx + Jyy), more impossible than the paper's 1.45:
    a warning, logged in logStatusWarning, and the run goes on."""
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["Jzz"]], [0.4])
    assert s.call("exitInitializationMode") == WARNING
    assert [(status, category) for status, category, _ in s.messages] == [(WARNING, "logStatusWarning")]
    assert s.logged("fmi2ExitInitializationMode", "Jzz = 0.4", "physically impossible")
    assert s.call("doStep", 0.0, 0.01) == OK


def test_do_step_arguments(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)  # stopTime 10
    assert s.call("doStep", 0.5, 0.01) == ERROR
    assert s.logged("fmi2DoStep", "currentCommunicationPoint = 0.5", "does not match")
    assert s.call("doStep", 0.0, 0.0) == ERROR
    assert s.call("doStep", 0.0, -1.0) == ERROR
    assert s.logged("fmi2DoStep", "communicationStepSize = -1")
    assert s.call("doStep", 0.0, 11.0) == ERROR
    assert s.logged("fmi2DoStep", "stopTime")
    assert s.call("doStep", 0.0, 10.0) == OK
    assert s.fmu.getRealStatus(2) == 10.0  # fmi2LastSuccessfulTime


def test_variable_step_sizes(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    t = 0.0
    for h in (0.001, 0.0137, 0.5, 1e-6, 0.25):
        assert s.call("doStep", t, h) == OK
        t += h
    assert s.fmu.getRealStatus(2) == pytest.approx(t, rel=1e-15)


def test_status_queries(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    s.fmu.doStep(0.0, 0.25)
    assert s.fmu.getRealStatus(2) == 0.25
    assert s.fmu.getBooleanStatus(3) == 0  # fmi2Terminated: never asks to stop
    assert s.call("getStatus", 0) == DISCARD  # no asynchronous steps
    assert s.call("getRealStatus", 0) == DISCARD


def test_reset_restores_defaults(slave_factory, vrs, starts):
    s = slave_factory()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.fmu.setReal([vrs["mass"], vrs["z0"], vrs["motor_speed_cmd[1]"]], [9.0, 3.0, 500.0])
    s.fmu.exitInitializationMode()
    s.fmu.doStep(0.0, 0.5)
    s.fmu.reset()
    in_state(s, "InitializationMode", vrs)
    got = s.fmu.getReal([vrs["mass"], vrs["z0"], vrs["motor_speed_cmd[1]"], vrs["z"]])
    assert got == [starts["mass"], starts["z0"], starts["motor_speed_cmd[1]"], 0.0]


def test_set_debug_logging(slave_factory):
    s = slave_factory()
    assert s.call("setDebugLogging", True, ["logEvents", "logStatusError"]) == OK
    assert s.call("setDebugLogging", True, ["logNonsense"]) == ERROR
    assert s.logged("fmi2SetDebugLogging", "unknown log category 'logNonsense'")


def test_switching_off_error_logging_silences_errors(slave_factory):
    s = slave_factory()
    s.fmu.setDebugLogging(False, ["logStatusError"])
    assert s.call("doStep", 0.0, 0.01) == ERROR
    assert not s.messages


def test_null_arrays_are_refused(slave_factory, vrs):
    s = slave_factory()
    in_state(s, "StepComplete", vrs)
    lib, c = s.fmu.dll, s.fmu.component
    values = (fmi2Real * 2)()
    refs = (fmi2ValueReference * 2)(vrs["x"], vrs["y"])
    assert lib.fmi2GetReal(c, None, ctypes.c_size_t(2), values) == ERROR
    assert s.logged("fmi2GetReal", "vr is NULL")
    assert lib.fmi2SetReal(c, refs, ctypes.c_size_t(2), None) == ERROR
    assert s.logged("fmi2SetReal", "value is NULL")
    assert lib.fmi2GetReal(c, None, ctypes.c_size_t(0), None) == OK
    assert lib.fmi2DoStep(None, fmi2Real(0.0), fmi2Real(0.01), 0) == ERROR
    assert lib.fmi2GetRealStatus(c, 2, None) == ERROR


def test_instantiate_checks_guid_and_type(model_description, unzipped):
    from conftest import Slave

    good = Slave(model_description, unzipped)
    lib = good.fmu.dll
    lib.fmi2Instantiate.restype = ctypes.c_void_p
    callbacks = ctypes.byref(good.callbacks)
    assert lib.fmi2Instantiate(b"a", 1, b"{wrong}", b"", callbacks, 0, 0) is None
    assert good.logged("fmi2Instantiate", "fmuGUID {wrong} does not match")
    guid = model_description.guid.encode()
    assert lib.fmi2Instantiate(b"b", 7, guid, b"", callbacks, 0, 0) is None
    assert good.logged("fmi2Instantiate", "fmuType = 7")
    assert lib.fmi2Instantiate(b"", 1, guid, b"", callbacks, 0, 0) is None
    assert good.logged("fmi2Instantiate", "instanceName")
    assert lib.fmi2Instantiate(b"c", 1, guid, b"", None, 0, 0) is None
    good.free()


def test_logging_on_reports_events(slave_factory, vrs):
    s = slave_factory(logging_on=True)
    in_state(s, "StepComplete", vrs)
    assert any(cat == "logEvents" for _, cat, _ in s.messages)
    quiet = slave_factory(logging_on=False)
    in_state(quiet, "StepComplete", vrs)
    assert not any(cat == "logEvents" for _, cat, _ in quiet.messages)


def test_two_instances_are_independent(slave_factory, vrs, starts):
    heavy, light = slave_factory(name="heavy"), slave_factory(name="light")
    for s, mass in ((heavy, 8.0), (light, 5.0)):
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.fmu.setReal([vrs["mass"]], [mass])
        s.fmu.exitInitializationMode()
        s.fmu.setReal([vrs[f"motor_speed_cmd[{i}]"] for i in range(1, 7)], [300.0] * 6)
    t = 0.0
    for _ in range(100):
        heavy.fmu.doStep(t, 0.01)
        light.fmu.doStep(t, 0.01)
        t += 0.01
    thrust = 6 * starts["C_T"] * 300.0**2
    for s, mass in ((heavy, 8.0), (light, 5.0)):
        a = thrust / mass - starts["g"]
        z = s.fmu.getReal([vrs["z"]])[0]
        expected = 0.5 * a * t**2 if a > 0 else 0.0
        assert z == pytest.approx(expected, rel=1e-9, abs=1e-12)


def attitude_flight(slave, vrs, kp_roll_change=None, steps=2000, h=0.001):
    """Mode 1 from hover at 5 m, roll set point 0.1 rad from t = 0, in steps of
    h = one control period, so that each step runs one controller sample at its
    start. `kp_roll_change` = (t, value): Kp_roll is set at that communication
    point. Returns every step's (roll, torque_roll_cmd) and the roll just before
    the change."""
    fmu = slave.fmu
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setInteger([vrs["control_mode"]], [1])
    fmu.setReal([vrs["z0"], vrs["z_ref"], vrs["roll_ref"]], [5.0, 5.0, 0.1])
    fmu.exitInitializationMode()
    rows, roll_at_change = [], None
    for k in range(steps):
        t = k * h
        if kp_roll_change is not None and k == round(kp_roll_change[0] / h):
            roll_at_change = fmu.getReal([vrs["roll"]])[0]
            assert slave.call("setReal", [vrs["Kp_roll"]], [kp_roll_change[1]]) == OK
        assert slave.call("doStep", t, h) == OK
        rows.append(tuple(fmu.getReal([vrs["roll"], vrs["torque_roll_cmd"]])))
    return rows, roll_at_change


def test_tunable_gain_changes_during_the_run(slave_factory, vrs, starts):
    """Kp_roll changed at 0.5 s (6 -> 4.5) changes the flight from that
    instant on and not before: up to 0.5 s both runs are bit-identical; the
    sample at 0.5 s asks for (4.5 - 6) e more roll torque, i.e. less, exactly
    (the state and the other terms are still identical, the integral does not
    jump; only the rounding of two products, ~1e-15 relative, remains); then
    the roll lags the unchanged run's."""
    t_change, kp_new = 0.5, 4.5
    k_change = round(t_change / 0.001)
    reference, _ = attitude_flight(slave_factory(name="unchanged"), vrs)
    changed_slave = slave_factory(name="changed")
    changed, roll_at_change = attitude_flight(changed_slave, vrs, (t_change, kp_new))
    assert changed_slave.fmu.getReal([vrs["Kp_roll"]]) == [kp_new]
    # Rows k < k_change end at or before 0.5 s: the change has not acted yet.
    assert changed[:k_change] == reference[:k_change]
    e = 0.1 - roll_at_change
    assert e > 0.01  # still rising toward the set point
    d_torque = changed[k_change][1] - reference[k_change][1]
    assert d_torque == pytest.approx((kp_new - starts["Kp_roll"]) * e, rel=1e-9)
    # Less torque toward the set point: the roll falls behind from then on.
    later = [a[0] - b[0] for a, b in zip(changed[k_change + 1:k_change + 500], reference[k_change + 1:k_change + 500])]
    assert all(d < 0 for d in later), later[:5]
    # An invalid value is refused and changes nothing.
    assert changed_slave.call("setReal", [vrs["Kp_roll"]], [-1.0]) == ERROR
    assert changed_slave.logged("fmi2SetReal", "Kp_roll", "outside")
    assert changed_slave.fmu.getReal([vrs["Kp_roll"]]) == [kp_new]
