"""Every error path not already covered by test_state_machine.py,
test_io_derivatives.py, test_model_exchange.py and test_fmu_state.py: the call
returns fmi2Error (or fmi2Discard where the standard allows it), changes
nothing, and the logged message names the function and the cause.

All calls go through ctypes on a CDLL handle of our own with every argtypes
declared (an int-converted pointer passed without argtypes is truncated to 32
bits), for Co-Simulation and Model Exchange instances alike.

The last tests pin down problems that tests/fmi_fuzz.rs found and that were
fixed (see its KNOWN list)."""

import ctypes
import math
import struct
import sys
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p

import pytest
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2EventInfo

from conftest import LOGGER_WITH_ONE_VARARG

OK, WARNING, DISCARD, ERROR, FATAL = range(5)
ME, CS = 0, 1
NX, NZ = 19, 1

P = c_void_p
VRS, INTS, REALS = POINTER(c_uint), POINTER(c_int), POINTER(c_double)
SIGNATURES = {
    "fmi2Instantiate": ([c_char_p, c_int, c_char_p, c_char_p, P, c_int, c_int], c_void_p),
    "fmi2FreeInstance": ([P], None),
    "fmi2SetDebugLogging": ([P, c_int, c_size_t, POINTER(c_char_p)], c_int),
    "fmi2SetupExperiment": ([P, c_int, c_double, c_double, c_int, c_double], c_int),
    "fmi2EnterInitializationMode": ([P], c_int),
    "fmi2ExitInitializationMode": ([P], c_int),
    "fmi2Terminate": ([P], c_int),
    "fmi2Reset": ([P], c_int),
    "fmi2GetReal": ([P, VRS, c_size_t, REALS], c_int),
    "fmi2GetInteger": ([P, VRS, c_size_t, INTS], c_int),
    "fmi2GetBoolean": ([P, VRS, c_size_t, INTS], c_int),
    "fmi2GetString": ([P, VRS, c_size_t, POINTER(c_char_p)], c_int),
    "fmi2SetReal": ([P, VRS, c_size_t, REALS], c_int),
    "fmi2SetInteger": ([P, VRS, c_size_t, INTS], c_int),
    "fmi2SetBoolean": ([P, VRS, c_size_t, INTS], c_int),
    "fmi2SetString": ([P, VRS, c_size_t, POINTER(c_char_p)], c_int),
    "fmi2GetFMUstate": ([P, POINTER(c_void_p)], c_int),
    "fmi2SetFMUstate": ([P, c_void_p], c_int),
    "fmi2FreeFMUstate": ([P, POINTER(c_void_p)], c_int),
    "fmi2SerializedFMUstateSize": ([P, c_void_p, POINTER(c_size_t)], c_int),
    "fmi2SerializeFMUstate": ([P, c_void_p, c_char_p, c_size_t], c_int),
    "fmi2DeSerializeFMUstate": ([P, c_char_p, c_size_t, POINTER(c_void_p)], c_int),
    "fmi2GetDirectionalDerivative": ([P, VRS, c_size_t, VRS, c_size_t, REALS, REALS], c_int),
    "fmi2EnterEventMode": ([P], c_int),
    "fmi2NewDiscreteStates": ([P, POINTER(fmi2EventInfo)], c_int),
    "fmi2EnterContinuousTimeMode": ([P], c_int),
    "fmi2CompletedIntegratorStep": ([P, c_int, INTS, INTS], c_int),
    "fmi2SetTime": ([P, c_double], c_int),
    "fmi2SetContinuousStates": ([P, REALS, c_size_t], c_int),
    "fmi2GetDerivatives": ([P, REALS, c_size_t], c_int),
    "fmi2GetEventIndicators": ([P, REALS, c_size_t], c_int),
    "fmi2GetContinuousStates": ([P, REALS, c_size_t], c_int),
    "fmi2GetNominalsOfContinuousStates": ([P, REALS, c_size_t], c_int),
    "fmi2SetRealInputDerivatives": ([P, VRS, c_size_t, INTS, REALS], c_int),
    "fmi2GetRealOutputDerivatives": ([P, VRS, c_size_t, INTS, REALS], c_int),
    "fmi2DoStep": ([P, c_double, c_double, c_int], c_int),
    "fmi2CancelStep": ([P], c_int),
    "fmi2GetStatus": ([P, c_int, INTS], c_int),
    "fmi2GetRealStatus": ([P, c_int, REALS], c_int),
    "fmi2GetIntegerStatus": ([P, c_int, INTS], c_int),
    "fmi2GetBooleanStatus": ([P, c_int, INTS], c_int),
    "fmi2GetStringStatus": ([P, c_int, POINTER(c_char_p)], c_int),
}

# Arguments that are valid in type (and mostly in value) for each function,
# for calls that must be refused before their arguments matter.
BENIGN = {
    "fmi2DoStep": lambda: (0.0, 0.01, 1),
    "fmi2CancelStep": lambda: (),
    "fmi2GetStatus": lambda: (0, byref(c_int())),
    "fmi2GetRealStatus": lambda: (2, byref(c_double())),
    "fmi2GetIntegerStatus": lambda: (0, byref(c_int())),
    "fmi2GetBooleanStatus": lambda: (3, byref(c_int())),
    "fmi2GetStringStatus": lambda: (1, byref(c_char_p())),
    "fmi2SetRealInputDerivatives": lambda: (None, 0, None, None),
    "fmi2GetRealOutputDerivatives": lambda: (None, 0, None, None),
    "fmi2EnterEventMode": lambda: (),
    "fmi2NewDiscreteStates": lambda: (byref(fmi2EventInfo()),),
    "fmi2EnterContinuousTimeMode": lambda: (),
    "fmi2CompletedIntegratorStep": lambda: (1, byref(c_int()), byref(c_int())),
    "fmi2SetTime": lambda: (0.0,),
    "fmi2SetContinuousStates": lambda: ((c_double * NX)(), NX),
    "fmi2GetDerivatives": lambda: ((c_double * NX)(), NX),
    "fmi2GetEventIndicators": lambda: ((c_double * NZ)(), NZ),
    "fmi2GetContinuousStates": lambda: ((c_double * NX)(), NX),
    "fmi2GetNominalsOfContinuousStates": lambda: ((c_double * NX)(), NX),
}
CS_ONLY = ["fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
           "fmi2GetBooleanStatus", "fmi2GetStringStatus", "fmi2SetRealInputDerivatives",
           "fmi2GetRealOutputDerivatives"]
ME_ONLY = ["fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
           "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetDerivatives",
           "fmi2GetEventIndicators", "fmi2GetContinuousStates", "fmi2GetNominalsOfContinuousStates"]


@pytest.fixture(scope="module")
def lib(unzipped):
    handle = ctypes.CDLL(f"{unzipped}/binaries/linux64/Hexacopter.so")
    for name, (argtypes, restype) in SIGNATURES.items():
        function = getattr(handle, name)
        function.argtypes, function.restype = argtypes, restype
    return handle


def vrs_array(refs):
    return (c_uint * len(refs))(*refs)


def reals(values):
    return (c_double * len(values))(*values)


class Raw:
    """An instance made through our own handle, with a recording logger."""

    def __init__(self, lib, guid, kind, name="raw", logging_on=0):
        self.lib, self.messages = lib, []

        def logger(env, instance, status, category, fmt, text):
            self.messages.append((status, category.decode(), text.decode()))

        self._logger = LOGGER_WITH_ONE_VARARG(logger)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = ctypes.cast(self._logger, fmi2CallbackLoggerTYPE)
        self.c = lib.fmi2Instantiate(name.encode(), kind, guid.encode(), b"", ctypes.addressof(self.callbacks),
                                     0, logging_on)
        assert self.c

    def __call__(self, function, *args):
        """The status of `function(c, *args)`; the log is cleared first."""
        self.messages.clear()
        return getattr(self.lib, function)(self.c, *args)

    def logged(self, *words, status=ERROR):
        return any(s == status and all(w in text for w in words) for s, _, text in self.messages)

    def only_message(self):
        assert len(self.messages) == 1, self.messages
        return self.messages[0][2]

    def initialize(self, stop=10.0, ints=None, values=None, vrs=None):
        assert self("fmi2SetupExperiment", 0, 0.0, 0.0, 1, stop) == OK
        assert self("fmi2EnterInitializationMode") == OK
        for name, value in (ints or {}).items():
            assert self("fmi2SetInteger", vrs_array([vrs[name]]), 1, (c_int * 1)(value)) == OK
        for name, value in (values or {}).items():
            assert self("fmi2SetReal", vrs_array([vrs[name]]), 1, reals([value])) == OK
        assert self("fmi2ExitInitializationMode") in (OK, WARNING)

    def states(self):
        x = (c_double * NX)()
        assert self("fmi2GetContinuousStates", x, NX) == OK
        return list(x)

    def free(self):
        if self.c:
            self.lib.fmi2FreeInstance(self.c)
            self.c = None


@pytest.fixture
def make(lib, model_description):
    made = []

    def factory(kind=CS, **kwargs):
        instance = Raw(lib, model_description.guid, kind, **kwargs)
        made.append(instance)
        return instance

    yield factory
    for instance in made:
        instance.free()


@pytest.fixture
def me(make, vrs):
    """A Model Exchange instance in Event Mode."""
    m = make(ME, name="me")
    m.initialize(vrs=vrs)
    return m


@pytest.fixture
def ct(me):
    """A Model Exchange instance in Continuous-Time Mode."""
    assert me("fmi2EnterContinuousTimeMode") == OK
    return me


@pytest.fixture
def cs(make, vrs):
    """A Co-Simulation instance in StepComplete."""
    s = make(CS, name="cs")
    s.initialize(vrs=vrs)
    return s


# ---------------------------------------------------------------- Model Exchange arguments

@pytest.mark.parametrize("function,n,length", [
    ("fmi2GetDerivatives", 18, "nx = 18, but the model has 19"),
    ("fmi2GetDerivatives", 20, "nx = 20, but the model has 19"),
    ("fmi2GetContinuousStates", 1, "nx = 1, but the model has 19"),
    ("fmi2GetNominalsOfContinuousStates", 38, "nx = 38, but the model has 19"),
    ("fmi2SetContinuousStates", 18, "nx = 18, but the model has 19"),
    ("fmi2GetEventIndicators", 2, "ni = 2, but the model has 1"),
])
def test_wrong_number_of_states_or_indicators(ct, function, n, length):
    before = ct.states()
    buffer = (c_double * n)(*([0.5] * n))
    assert ct(function, buffer, n) == ERROR
    assert ct.only_message() == f"{function}: {length}"
    assert ct.states() == before


@pytest.mark.parametrize("function", ["fmi2GetDerivatives", "fmi2GetContinuousStates",
                                      "fmi2GetNominalsOfContinuousStates", "fmi2SetContinuousStates",
                                      "fmi2GetEventIndicators"])
def test_zero_length_is_a_wrong_length(ct, function):
    assert ct(function, None, 0) == ERROR
    assert ct.logged(f"{function}: n", "= 0, but the model has")


@pytest.mark.parametrize("function,argument,n", [
    ("fmi2GetDerivatives", "derivatives", NX),
    ("fmi2GetContinuousStates", "x", NX),
    ("fmi2SetContinuousStates", "x", NX),
    ("fmi2GetNominalsOfContinuousStates", "x_nominal", NX),
    ("fmi2GetEventIndicators", "eventIndicators", NZ),
])
def test_null_state_arrays(ct, function, argument, n):
    assert ct(function, None, n) == ERROR
    assert ct.only_message() == f"{function}: {argument} is NULL but its length is {n}"


def test_null_event_info(me):
    assert me("fmi2NewDiscreteStates", None) == ERROR
    assert me.only_message() == "fmi2NewDiscreteStates: eventInfo is NULL"
    # Still in Event Mode and usable.
    assert me("fmi2NewDiscreteStates", byref(fmi2EventInfo())) == OK


@pytest.mark.parametrize("which", ["enterEventMode", "terminateSimulation"])
def test_null_completed_integrator_step_outputs(ct, which):
    flag = c_int(7)
    args = (None, byref(flag)) if which == "enterEventMode" else (byref(flag), None)
    assert ct("fmi2CompletedIntegratorStep", 1, *args) == ERROR
    assert ct.only_message() == f"fmi2CompletedIntegratorStep: {which} is NULL"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_set_time_not_finite(ct, bad):
    assert ct("fmi2SetTime", bad) == ERROR
    assert ct.logged("fmi2SetTime: time = ", "is not finite")
    assert ct("fmi2SetTime", 0.001) == OK


@pytest.mark.parametrize("index,bad", [(0, math.nan), (3, math.inf), (12, -math.inf)])
def test_set_continuous_states_not_finite_stores_nothing(ct, index, bad):
    before = ct.states()
    x = [v + 0.25 for v in before]
    x[index] = bad
    assert ct("fmi2SetContinuousStates", reals(x), NX) == ERROR
    assert ct.logged(f"fmi2SetContinuousStates: state {index} = ", "is not finite")
    assert ct.states() == before


@pytest.mark.parametrize("function,state,setup", [
    ("fmi2NewDiscreteStates", "ContinuousTimeMode", "ct"),
    ("fmi2EnterContinuousTimeMode", "ContinuousTimeMode", "ct"),
    ("fmi2SetContinuousStates", "EventMode", "me"),
    ("fmi2CompletedIntegratorStep", "EventMode", "me"),
    ("fmi2EnterEventMode", "Instantiated", "fresh"),
    ("fmi2GetDerivatives", "Instantiated", "fresh"),
    ("fmi2SetTime", "InitializationMode", "init"),
    ("fmi2NewDiscreteStates", "Terminated", "terminated"),
    ("fmi2SetTime", "Terminated", "terminated"),
])
def test_model_exchange_call_in_the_wrong_state(make, vrs, function, state, setup):
    m = make(ME, name="me")
    if setup == "init":
        assert m("fmi2EnterInitializationMode") == OK
    elif setup != "fresh":
        m.initialize(vrs=vrs)
        if setup == "ct":
            assert m("fmi2EnterContinuousTimeMode") == OK
        if setup == "terminated":
            assert m("fmi2Terminate") == OK
    assert m(function, *BENIGN[function]()) == ERROR
    assert m.only_message() == f"{function}: not allowed in state {state}"


@pytest.mark.parametrize("function", CS_ONLY)
def test_co_simulation_calls_on_a_model_exchange_instance(me, function):
    assert me(function, *BENIGN[function]()) == ERROR
    assert me.only_message() == f"{function}: only for CoSimulation instances"


@pytest.mark.parametrize("function", ME_ONLY)
def test_model_exchange_calls_on_a_co_simulation_instance(cs, function):
    assert cs(function, *BENIGN[function]()) == ERROR
    assert cs.only_message() == f"{function}: only for ModelExchange instances"


# ---------------------------------------------------------------- common functions

@pytest.mark.parametrize("logging_on", [0, 1])
def test_the_papers_inertia_is_a_note_not_a_warning(make, logging_on):
    """The default airframe (the paper's, Jzz = 1.45 (Jxx + Jyy)) initializes
    with fmi2OK; the note about it is a debug message of logEvents."""
    s = make(logging_on=logging_on)
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2ExitInitializationMode") == OK
    notes = [(st, cat) for st, cat, text in s.messages if "Jzz" in text]
    assert notes == ([(OK, "logEvents")] if logging_on else [])
    assert not any(st > OK for st, _, _ in s.messages)


@pytest.mark.parametrize("jzz, expected", [(0.2, None), (0.29239, None), (0.30, WARNING), (0.4, WARNING)])
def test_only_an_inertia_beyond_the_papers_is_a_warning(make, vrs, jzz, expected):
    """Jxx + Jyy = 0.201428: Jzz = 0.2 is a real body, 0.29239 the
    paper's own (1.4516 times the sum), 0.30 and 0.4 beyond it."""
    s = make(logging_on=1)
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2SetReal", vrs_array([vrs["Jzz"]]), 1, reals([jzz])) == OK
    status = s("fmi2ExitInitializationMode")
    if expected is None:
        assert status == OK
        assert not any(st > OK for st, _, _ in s.messages)
    else:
        assert status == WARNING
        assert s.logged("fmi2ExitInitializationMode", "Jzz", "physically impossible", status=WARNING)


def test_set_debug_logging_null_category(make, vrs):
    s = make()
    names = (c_char_p * 2)(b"logStatusWarning", None)
    assert s("fmi2SetDebugLogging", 0, 2, names) == ERROR
    assert s.only_message() == "fmi2SetDebugLogging: category name is NULL"
    # Nothing was switched: warnings are still logged (an inertia more
    # impossible than the paper's is one).
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2SetReal", vrs_array([vrs["Jzz"]]), 1, reals([0.4])) == OK
    assert s("fmi2ExitInitializationMode") == WARNING
    assert s.logged("fmi2ExitInitializationMode", "Jzz", status=WARNING)


def test_set_debug_logging_null_array_and_bad_text(make):
    s = make()
    assert s("fmi2SetDebugLogging", 1, 2, None) == ERROR
    assert s.only_message() == "fmi2SetDebugLogging: categories is NULL but its length is 2"
    assert s("fmi2SetDebugLogging", 1, 1, (c_char_p * 1)(b"log\xffAll")) == ERROR
    assert s.only_message() == "fmi2SetDebugLogging: category name is not valid UTF-8"
    assert s("fmi2SetDebugLogging", 1, 0, None) == OK


@pytest.mark.parametrize("start,stop_defined,stop,cause", [
    (math.nan, 0, 0.0, "startTime = NaN is not finite"),
    (math.inf, 0, 0.0, "startTime = inf is not finite"),
    (2.0, 1, 1.0, "stopTime = 1 is before startTime = 2"),
    (0.0, 1, math.nan, "stopTime = NaN is before startTime = 0"),
])
def test_setup_experiment_arguments(make, start, stop_defined, stop, cause):
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, start, stop_defined, stop) == ERROR
    assert s.only_message() == f"fmi2SetupExperiment: {cause}"
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK  # still Instantiated


def test_unknown_boolean_and_string_references(cs):
    flags = (c_int * 1)()
    assert cs("fmi2GetBoolean", vrs_array([7]), 1, flags) == ERROR
    assert cs.only_message() == "fmi2GetBoolean: unknown Boolean value reference 7"
    assert cs("fmi2SetBoolean", vrs_array([9]), 1, (c_int * 1)(1)) == ERROR
    assert cs.only_message() == "fmi2SetBoolean: unknown Boolean value reference 9"
    assert cs("fmi2SetString", vrs_array([3]), 1, (c_char_p * 1)(b"text")) == ERROR
    assert cs.only_message() == "fmi2SetString: unknown String value reference 3"


@pytest.mark.parametrize("function", ["fmi2GetString", "fmi2SetString"])
def test_null_string_arrays(cs, function):
    assert cs(function, None, 1, (c_char_p * 1)()) == ERROR
    assert cs.only_message() == f"{function}: vr is NULL but its length is 1"
    assert cs(function, vrs_array([0]), 1, None) == ERROR
    assert cs.only_message() == f"{function}: value is NULL but its length is 1"


def test_writing_a_state_derivative_is_refused(make, vrs):
    s = make()
    assert s("fmi2SetReal", vrs_array([vrs["der(vz)"]]), 1, reals([1.0])) == ERROR
    assert s.only_message() == "fmi2SetReal: cannot set der(vz): it is computed by the model"


def test_real_outside_its_range(make, vrs):
    s = make()
    refs = vrs_array([vrs["integrator_max_step"], vrs["control_period"]])
    assert s("fmi2SetReal", refs, 2, reals([1e-3, 0.0])) == ERROR
    assert s.logged("fmi2SetReal: cannot set control_period to 0: outside [", "1]")
    # Nothing stored, not even the valid first value.
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    got = reals([0.0, 0.0])
    assert s("fmi2GetReal", refs, 2, got) == OK
    assert list(got) == [1e-3, 1e-3]  # the defaults


def test_reading_in_initialization_mode_reports_an_invalid_parameter(make, vrs):
    s = make()
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2SetReal", vrs_array([vrs["mass"]]), 1, reals([-1.0])) == OK
    z = reals([0.0])
    assert s("fmi2GetReal", vrs_array([vrs["z"]]), 1, z) == ERROR
    assert s.only_message() == "fmi2GetReal: parameter mass = -1 must be > 0"
    assert s("fmi2SetReal", vrs_array([vrs["mass"]]), 1, reals([6.38])) == OK
    assert s("fmi2GetReal", vrs_array([vrs["z"]]), 1, z) == OK


@pytest.mark.parametrize("function,ctype", [("fmi2GetStatus", c_int), ("fmi2GetRealStatus", c_double),
                                            ("fmi2GetIntegerStatus", c_int), ("fmi2GetBooleanStatus", c_int),
                                            ("fmi2GetStringStatus", c_char_p)])
def test_status_queries_with_null_value(cs, function, ctype):
    assert cs(function, 2, None) == ERROR
    assert cs.only_message() == f"{function}: value is NULL"


@pytest.mark.parametrize("function,kind,ctype,what", [
    ("fmi2GetStatus", 0, c_int, "fmi2Status"),
    ("fmi2GetRealStatus", 0, c_double, "Real"),
    ("fmi2GetIntegerStatus", 2, c_int, "Integer"),
    ("fmi2GetBooleanStatus", 0, c_int, "Boolean"),
    ("fmi2GetStringStatus", 1, c_char_p, "String"),
])
def test_status_kinds_not_provided_are_discard(cs, function, kind, ctype, what):
    assert cs(function, kind, byref(ctype())) == DISCARD
    assert cs.messages == [(DISCARD, "logStatusDiscard",
                            f"{function}: status kind {kind} has no {what} value here (steps are never asynchronous)")]


def test_input_and_output_derivative_arguments(cs, vrs):
    cmd = vrs_array([vrs["motor_speed_cmd[1]"]])
    one = (c_int * 1)(1)
    assert cs("fmi2SetRealInputDerivatives", cmd, 1, None, reals([1.0])) == ERROR
    assert cs.only_message() == "fmi2SetRealInputDerivatives: order is NULL but its length is 1"
    assert cs("fmi2SetRealInputDerivatives", vrs_array([9999]), 1, one, reals([1.0])) == ERROR
    assert cs.only_message() == "fmi2SetRealInputDerivatives: unknown Real value reference 9999"
    assert cs("fmi2GetRealOutputDerivatives", vrs_array([vrs["z"]]), 1, one, None) == ERROR
    assert cs.only_message() == "fmi2GetRealOutputDerivatives: value is NULL but its length is 1"
    assert cs("fmi2GetRealOutputDerivatives", vrs_array([9999]), 1, one, reals([0.0])) == ERROR
    assert cs.only_message() == "fmi2GetRealOutputDerivatives: unknown Real value reference 9999"


def test_directional_derivative_arguments(cs, vrs):
    unknown, known = vrs_array([vrs["der(vz)"]]), vrs_array([vrs["vz"]])
    out = reals([0.0])
    assert cs("fmi2GetDirectionalDerivative", None, 1, known, 1, reals([1.0]), out) == ERROR
    assert cs.only_message() == "fmi2GetDirectionalDerivative: vUnknown_ref is NULL but its length is 1"
    assert cs("fmi2GetDirectionalDerivative", unknown, 1, vrs_array([9999]), 1, reals([1.0]), out) == ERROR
    assert cs.only_message() == "fmi2GetDirectionalDerivative: unknown Real value reference 9999"


def test_instantiate_with_null_guid_or_bad_name(lib, model_description):
    log = []
    handler = LOGGER_WITH_ONE_VARARG(lambda env, inst, status, cat, fmt, text: log.append((status, text.decode())))
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = ctypes.cast(handler, fmi2CallbackLoggerTYPE)
    address = ctypes.addressof(callbacks)
    assert lib.fmi2Instantiate(b"a", CS, None, b"", address, 0, 0) is None
    assert log == [(ERROR, "fmi2Instantiate: fmuGUID is NULL")]
    log.clear()
    assert lib.fmi2Instantiate(b"\xff\xfe", CS, model_description.guid.encode(), b"", address, 0, 0) is None
    assert log == [(ERROR, "fmi2Instantiate: instanceName is NULL, empty or white space only")]


def test_a_failed_step_leaves_the_instance_in_error(make, vrs):
    """A ramp that overflows makes the step fail: fmi2Error, state Error, in
    which only the debugging calls, fmi2SetFMUstate, fmi2Reset and
    fmi2FreeInstance are left."""
    s = make()
    s.initialize(vrs=vrs)
    cmd = vrs_array([vrs["motor_speed_cmd[1]"]])
    state = c_void_p()
    assert s("fmi2GetFMUstate", byref(state)) == OK
    assert s("fmi2SetReal", cmd, 1, reals([sys.float_info.max])) == OK
    assert s("fmi2SetRealInputDerivatives", cmd, 1, (c_int * 1)(1), reals([1e308])) == OK
    assert s("fmi2DoStep", 0.0, 0.01, 1) == ERROR
    assert s.only_message() == "fmi2DoStep: rotor speed of motor 1 = inf is not finite"
    assert s("fmi2DoStep", 0.0, 0.01, 1) == ERROR
    assert s.only_message() == "fmi2DoStep: not allowed in state Error"
    assert s("fmi2SetReal", cmd, 1, reals([0.0])) == ERROR
    assert s.only_message() == "fmi2SetReal: not allowed in state Error"
    assert s("fmi2Terminate") == ERROR
    assert s.only_message() == "fmi2Terminate: not allowed in state Error"
    assert s("fmi2GetReal", vrs_array([vrs["z"]]), 1, reals([0.0])) == OK  # for debugging
    assert s("fmi2SetFMUstate", state) == OK  # back to StepComplete
    assert s("fmi2DoStep", 0.0, 0.01, 1) == OK
    assert s("fmi2FreeFMUstate", byref(state)) == OK


# ---------------------------------------------------------------- FMU state

def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def reseal(blob):
    body = bytes(blob[:-8])
    return body + struct.pack("<Q", fnv1a64(body))


def serialized(instance):
    state = c_void_p()
    assert instance("fmi2GetFMUstate", byref(state)) == OK
    size = c_size_t()
    assert instance("fmi2SerializedFMUstateSize", state, byref(size)) == OK
    buffer = ctypes.create_string_buffer(size.value)
    assert instance("fmi2SerializeFMUstate", state, buffer, size.value) == OK
    assert instance("fmi2FreeFMUstate", byref(state)) == OK
    return buffer.raw


def deserialize(instance, blob):
    state = c_void_p()
    status = instance("fmi2DeSerializeFMUstate", blob, len(blob), byref(state))
    if status == OK:
        assert instance("fmi2FreeFMUstate", byref(state)) == OK
    else:
        assert state.value is None
    return status


def test_a_model_exchange_state_does_not_go_into_a_co_simulation_instance(me, cs):
    state = c_void_p()
    assert me("fmi2GetFMUstate", byref(state)) == OK
    assert cs("fmi2SetFMUstate", state) == ERROR
    assert cs.only_message() == ("fmi2SetFMUstate: the FMU state was saved by a ModelExchange instance, "
                                 "this one is CoSimulation")
    assert me("fmi2FreeFMUstate", byref(state)) == OK


def test_corrupted_headers_and_payloads(cs, model_description):
    blob = serialized(cs)
    guid_len = len(model_description.guid)
    payload_start = 24 + guid_len
    huge_guid = bytearray(blob)
    huge_guid[20:24] = struct.pack("<I", 5000)
    huge_payload = bytearray(blob)
    huge_payload[12:20] = struct.pack("<Q", 2**64 - 1)
    payload_len = len(blob) - payload_start - 8
    # The payload cut short (and the header and checksum made to agree).
    short = bytearray(blob[:-8 - 5])
    short[12:20] = struct.pack("<Q", payload_len - 5)
    short += b"\0" * 8
    # The first number of the snapshot (an airframe parameter) made NaN.
    nan = bytearray(blob)
    nan[payload_start:payload_start + 8] = struct.pack("<d", math.nan)
    # One byte more in the payload than the snapshot needs.
    longer = bytearray(blob[:-8])
    longer[12:20] = struct.pack("<Q", payload_len + 1)
    longer += b"\0" + b"\0" * 8
    cases = [
        (huge_guid, "corrupted header: GUID length 5000 exceeds 1024 bytes"),
        (huge_payload, "corrupted header: payload length 18446744073709551615 is impossible"),
        (reseal(short), "the payload does not decode"),
        (reseal(nan), "invalid FMU state: "),
        (reseal(longer), "the payload has 1 bytes left over after decoding"),
    ]
    for bad, cause in cases:
        assert deserialize(cs, bytes(bad)) == ERROR, cause
        assert cs.only_message().startswith("fmi2DeSerializeFMUstate: "), cs.messages
        assert cause in cs.only_message(), (cause, cs.messages)
    assert deserialize(cs, blob) == OK


# ---------------------------------------------------------------- known problems (tests/fmi_fuzz.rs KNOWN)

def test_nominals_in_instantiated(make):
    m = make(ME)
    assert m("fmi2GetNominalsOfContinuousStates", (c_double * NX)(), NX) == OK


def test_instantiate_messages_name_fmi2instantiate(make):
    s = make(logging_on=1)
    assert s.messages and all(text.startswith("fmi2Instantiate: ") for _, _, text in s.messages), s.messages


def test_a_zero_quaternion_is_refused_and_states_still_deserialize(ct):
    assert ct("fmi2SetContinuousStates", reals([0.0] * NX), NX) == ERROR
    assert ct.logged("fmi2SetContinuousStates", "zero norm")
    assert ct("fmi2EnterEventMode") == OK
    assert ct("fmi2NewDiscreteStates", byref(fmi2EventInfo())) == OK
    assert not any(math.isnan(x) for x in ct.states())
    assert deserialize(ct, serialized(ct)) == OK


def test_a_wrong_communication_point_is_refused_whatever_the_step(make, vrs):
    s = make()
    s.initialize(values={"integrator_max_step": 0.1}, vrs=vrs, stop=1e4)
    assert s("fmi2DoStep", 1.5e-6, 2000.0, 1) == ERROR  # the FMU's time is 0


def test_overflowing_parameters_are_refused_not_hung(make, vrs):
    """H6: arm_length * C_T overflowing used to send the allocation's SVD into
    an endless loop."""
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    huge = 1.7976931348623157e308
    assert s("fmi2SetReal", vrs_array([vrs["arm_length"], vrs["C_T"]]), 2, reals([huge, huge])) == OK
    assert s("fmi2ExitInitializationMode") == ERROR
    assert s.logged("fmi2ExitInitializationMode", "arm_length", "exceeds")


@pytest.mark.parametrize("h", [1e308, 1e6])
def test_a_step_too_long_to_compute_is_refused(make, vrs, h):
    """H1: a huge but valid step used to run for ever."""
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2ExitInitializationMode") == OK
    assert s("fmi2DoStep", 0.0, h, 1) == ERROR
    assert s.logged("fmi2DoStep", "internal steps", "shorter communication steps")


def test_stop_time_check_survives_overflow(make):
    """H5: the tolerance of the stop-time check used to overflow to inf."""
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, 1e308, 1, 1e308) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2ExitInitializationMode") == OK
    assert s("fmi2DoStep", 1e308, 1e308, 1) == ERROR
    assert s.logged("fmi2DoStep", "stopTime")


def test_a_jump_over_many_samples_runs_one(make, vrs):
    """H2: an event iteration after a jump far ahead used to run every missed sample."""
    m = make(ME, name="jump")
    m.initialize(ints={"control_mode": 2}, vrs=vrs)
    assert m("fmi2NewDiscreteStates", byref(fmi2EventInfo())) == OK
    assert m("fmi2EnterContinuousTimeMode") == OK
    assert m("fmi2SetTime", 1e7) == OK
    assert m("fmi2EnterEventMode") == OK
    info = fmi2EventInfo()
    assert m("fmi2NewDiscreteStates", byref(info)) == OK
    assert info.nextEventTimeDefined and 1e7 < info.nextEventTime <= 1e7 + 2e-3


# ---------------------------------------------------------------- the vehicle's inputs and parameters

@pytest.mark.parametrize("name,value,why", [
    ("rotor_health[1]", 1.5, "outside [0, 1]"),
    ("rotor_health[6]", -0.1, "outside [0, 1]"),
    ("wind_x", math.nan, "not a finite number"),
    ("wind_z", math.inf, "not a finite number"),
    ("force_ext_z", -math.inf, "not a finite number"),
    ("torque_ext_y", math.nan, "not a finite number"),
])
def test_bad_vehicle_inputs_are_refused_and_not_stored(cs, vrs, name, value, why):
    before = (c_double * 1)()
    assert cs("fmi2GetReal", vrs_array([vrs[name]]), 1, before) == OK
    assert cs("fmi2SetReal", vrs_array([vrs[name]]), 1, reals([value])) == ERROR
    assert cs.only_message().startswith(f"fmi2SetReal: cannot set {name} to "), cs.messages
    assert why in cs.only_message()
    after = (c_double * 1)()
    assert cs("fmi2GetReal", vrs_array([vrs[name]]), 1, after) == OK
    assert after[0] == before[0]


@pytest.mark.parametrize("name", ["motor_time_constant_up", "motor_time_constant_down", "Cd_x", "Cd_z",
                                  "rotor_drag_coefficient", "imu_period", "gyro_noise_density",
                                  "accel_bias_random_walk", "motor_speed0"])
def test_negative_vehicle_parameters_are_refused(make, vrs, name):
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    assert s("fmi2SetReal", vrs_array([vrs[name]]), 1, reals([-0.01])) == ERROR
    assert s.only_message().startswith(f"fmi2SetReal: cannot set {name} to -0.01: outside [0, "), s.messages
    assert s("fmi2ExitInitializationMode") == OK


@pytest.mark.parametrize("values,words", [
    ({"motor_time_constant_up": 0.02}, ["motor_time_constant_down = 0", "both be 0", "both > 0"]),
    ({"motor_time_constant_down": 0.02}, ["motor_time_constant_up = 0", "both be 0"]),
    ({"motor_time_constant_up": 2e-4, "motor_time_constant_down": 0.02},
     ["motor_time_constant_up = 0.0002", "shorter than integrator_max_step"]),
])
def test_inconsistent_motor_lag_is_refused_at_initialization(make, vrs, values, words):
    s = make()
    assert s("fmi2SetupExperiment", 0, 0.0, 0.0, 0, 0.0) == OK
    assert s("fmi2EnterInitializationMode") == OK
    for name, value in values.items():
        assert s("fmi2SetReal", vrs_array([vrs[name]]), 1, reals([value])) == OK
    assert s("fmi2ExitInitializationMode") == ERROR
    assert s.logged("fmi2ExitInitializationMode", *words), s.messages
