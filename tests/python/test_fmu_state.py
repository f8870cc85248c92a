"""FMU state through fmpy (canGetAndSetFMUstate, canSerializeFMUstate): a
restored state repeats the continuation bit for bit in every control mode, a
serialized state continues identically in a fresh instance, the byte format is
the documented one, and every misuse is fmi2Error with a message naming the
function and the cause."""

import ctypes
import math
import struct
import sys

import pytest
from fmpy.fmi2 import fmi2FMUstate

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from scenario import load  # noqa: E402

H = 0.01  # communication step (s)
STEPS_5S = 500
HEADER = 24  # magic, version, payload length, GUID length
MAGIC = b"HEXAFMU\0"


def fnv1a64(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


def reseal(blob):
    """The blob with its checksum recomputed, as after a deliberate edit."""
    body = bytes(blob[:-8])
    return body + struct.pack("<Q", fnv1a64(body))


class Flight:
    """Parameters and inputs as a function of time."""

    def __init__(self, name, parameters, signal, save_at=5.0):
        self.name, self.parameters, self.signal, self.save_at = name, parameters, signal, save_at

    def __repr__(self):
        return f"{self.name}@{self.save_at}"


def hover_speed(starts):
    return math.sqrt(starts["mass"] * starts["g"] / (6 * starts["C_T"]))


def motor_flight(name, speeds):
    return lambda starts: Flight(name, {}, lambda t: {f"motor_speed_cmd[{i + 1}]": w
                                                      for i, w in enumerate(speeds(hover_speed(starts), t))})


def scenario_flight(name, save_at):
    def make(starts):
        s = load(name)
        steps = s.set_point_steps()

        def signal(t):
            return {n: [v for (ti, v) in points if ti <= t + 1e-9][-1] for n, points in steps.items()}

        return Flight(name, dict(s.parameters), signal, save_at)
    return make


FLIGHTS = {
    "mode0-constant": motor_flight("mode0-constant", lambda w, t: [1.02 * w] * 6),
    "mode0-varying": motor_flight("mode0-varying",
                                  lambda w, t: [w * (1.01 + 0.01 * math.sin(3 * t + i)) for i in range(6)]),
    "section_4_1": scenario_flight("section_4_1", 5.0),
    # Saved before the roll step at 10 s, so the step falls in the repeated part.
    "section_4_1-step": scenario_flight("section_4_1", 9.0),
    "section_4_2": scenario_flight("section_4_2", 5.0),
}


@pytest.fixture(scope="module")
def types(model_description):
    return {v.name: v.type for v in model_description.modelVariables}


@pytest.fixture(scope="module")
def outputs(model_description):
    refs = [v.valueReference for v in model_description.modelVariables
            if v.causality == "output" and v.type == "Real"]
    assert len(refs) > 30
    return refs


class Runner:
    def __init__(self, slave, flight, vrs, types, outputs):
        self.slave, self.flight, self.vrs, self.types, self.outputs = slave, flight, vrs, types, outputs

    def start(self):
        fmu = self.slave.fmu
        fmu.setupExperiment(startTime=0.0, stopTime=60.0)
        fmu.enterInitializationMode()
        for name, value in self.flight.parameters.items():
            if self.types[name] == "Integer":
                fmu.setInteger([self.vrs[name]], [int(value)])
            else:
                fmu.setReal([self.vrs[name]], [float(value)])
        fmu.exitInitializationMode()
        return 0.0

    def run(self, t, n):
        """n steps from t: the new time and every Real output after each step."""
        fmu, rows = self.slave.fmu, []
        for _ in range(n):
            inputs = self.flight.signal(t)
            fmu.setReal([self.vrs[k] for k in inputs], list(inputs.values()))
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            t += H
            rows.append(fmu.getReal(self.outputs))
        return t, rows

    def serialized(self):
        fmu = self.slave.fmu
        state = fmu.getFMUstate()
        blob = fmu.serializeFMUstate(state)
        fmu.freeFMUstate(state)
        return blob


@pytest.fixture
def runner(slave_factory, vrs, types, outputs, starts):
    def make(flight_name, name="instance"):
        return Runner(slave_factory(name=name), FLIGHTS[flight_name](starts), vrs, types, outputs)
    return make


@pytest.mark.parametrize("flight", FLIGHTS)
def test_restore_repeats_the_continuation_bit_for_bit(runner, flight):
    r = runner(flight)
    t = r.start()
    t_save, _ = r.run(t, round(r.flight.save_at / H))
    state = r.slave.fmu.getFMUstate()
    t_a, a = r.run(t_save, STEPS_5S)
    end_a = r.serialized()
    r.slave.fmu.setFMUstate(state)
    t_b, b = r.run(t_save, STEPS_5S)
    assert t_a == t_b
    assert a == b, "the restored run differs"
    assert r.serialized() == end_a, "the whole state (controller memory, clocks) differs"
    assert a[0] != a[-1], "the vehicle should move"
    r.slave.fmu.freeFMUstate(state)
    assert [m for m in r.slave.messages if m[0] > 1] == []


@pytest.mark.parametrize("flight", ["mode0-varying", "section_4_1", "section_4_2"])
def test_a_fresh_instance_continues_a_deserialized_state_identically(runner, flight):
    original = runner(flight, name="original")
    t_save, _ = original.run(original.start(), STEPS_5S)
    blob = original.serialized()
    _, expected = original.run(t_save, STEPS_5S)

    fresh = runner(flight, name="fresh")  # instantiated only: no setup, no initialization
    state = fresh.slave.fmu.deSerializeFMUstate(blob)
    fresh.slave.fmu.setFMUstate(state)
    fresh.slave.fmu.freeFMUstate(state)
    _, got = fresh.run(t_save, STEPS_5S)
    assert got == expected
    assert fresh.serialized() == original.serialized()


def test_the_byte_format_is_the_documented_one(runner, model_description):
    r = runner("section_4_2")
    r.run(r.start(), 100)
    blob = r.serialized()
    magic, version, payload, guid_len = struct.unpack_from("<8sIQI", blob)
    assert (magic, version) == (MAGIC, 5)
    assert guid_len == len(model_description.guid)
    assert blob[HEADER:HEADER + guid_len].decode() == model_description.guid
    assert len(blob) == HEADER + guid_len + payload + 8
    assert struct.unpack("<Q", blob[-8:])[0] == fnv1a64(blob[:-8])
    print(f"serialized FMU state: {len(blob)} bytes")


def test_get_reuses_the_given_memory_and_free_accepts_null(slave_factory):
    s = slave_factory()
    fmu = s.fmu
    state = fmu.getFMUstate()  # legal already in Instantiated
    first = state.value
    s.start()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.5)
    assert fmu.fmi2GetFMUstate(fmu.component, ctypes.byref(state)) == 0
    assert state.value == first
    again = fmu.deSerializeFMUstate(fmu.serializeFMUstate(state), state)
    assert again.value == first
    fmu.freeFMUstate(state)
    assert state.value is None
    null = fmi2FMUstate()
    fmu.freeFMUstate(null)
    assert null.value is None
    assert [m for m in s.messages if m[0] > 1] == []


def test_the_fmi_state_comes_back_too(slave_factory, vrs):
    """Saved in StepComplete, restored after fmi2Terminate and in another
    instance: stepping is legal again, and the stop time still holds."""
    s = slave_factory()
    s.start(stop_time=2.0)
    s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
    state = s.fmu.getFMUstate()
    s.fmu.terminate()
    assert s.call("doStep", 1.0, 0.5) == 3
    s.fmu.setFMUstate(state)
    s.fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=0.5)
    other = slave_factory(name="other")
    other.fmu.setFMUstate(state)
    assert other.call("doStep", 1.0, 1.5) == 3
    assert other.logged("fmi2DoStep", "stopTime = 2")
    other.fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=1.0)
    s.fmu.freeFMUstate(state)


def deserialize_status(s, blob):
    s.messages.clear()
    state = fmi2FMUstate()
    buffer = ctypes.create_string_buffer(bytes(blob), size=len(blob))
    status = s.call("fmi2DeSerializeFMUstate", s.fmu.component, buffer, len(blob), ctypes.byref(state))
    assert state.value is None
    return status


def test_bad_bytes_are_errors_that_name_the_cause(slave_factory, model_description):
    s = slave_factory()
    s.start()
    s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.1)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    guid_len = len(model_description.guid)
    other_guid = bytearray(blob)
    other_guid[HEADER:HEADER + guid_len] = b"{00000000-1111-2222-3333-444444444444}"
    version = bytearray(blob)
    version[8:12] = struct.pack("<I", 7)
    corrupted = bytearray(blob)
    corrupted[len(blob) // 2] ^= 0x01
    cases = [
        (b"GIF89a, not an FMU state", "magic"),
        (b"", "truncated"),
        (blob[:HEADER - 1], "truncated"),
        (blob[:-1], "truncated"),
        (blob + b"\0", "1 extra"),
        (bytes(corrupted), "checksum mismatch"),
        (reseal(version), "format version 7"),
        (reseal(other_guid), "saved by an FMU with GUID {00000000-1111-2222-3333-444444444444}"),
    ]
    for bad, cause in cases:
        assert deserialize_status(s, bad) == 3, cause
        assert s.logged("fmi2DeSerializeFMUstate: ", cause), (cause, s.messages)
    # Every truncation and many single-byte corruptions, all refused with a message.
    for n in range(0, len(blob), 5):
        assert deserialize_status(s, blob[:n]) == 3
        assert len(s.messages) == 1 and s.messages[0][2].startswith("fmi2DeSerializeFMUstate: ")
    for i in range(0, len(blob), 3):
        bad = bytearray(blob)
        bad[i] ^= 0xFF
        assert deserialize_status(s, bad) == 3
        assert len(s.messages) == 1
    # The instance is unharmed, and the good bytes still load.
    s.fmu.doStep(currentCommunicationPoint=0.1, communicationStepSize=0.1)
    s.fmu.setFMUstate(s.fmu.deSerializeFMUstate(blob, state))
    s.fmu.freeFMUstate(state)


def test_null_arguments_are_errors_that_name_the_function(slave_factory):
    s = slave_factory()
    s.start()
    c = s.fmu.component
    state = s.fmu.getFMUstate()
    size = ctypes.c_size_t()
    small = ctypes.create_string_buffer(16)
    cases = [
        ("fmi2GetFMUstate", (c, None), "FMUstate is NULL"),
        ("fmi2SetFMUstate", (c, None), "FMUstate is NULL"),
        ("fmi2FreeFMUstate", (c, None), "FMUstate is NULL"),
        ("fmi2SerializedFMUstateSize", (c, None, ctypes.byref(size)), "FMUstate is NULL"),
        ("fmi2SerializedFMUstateSize", (c, state, None), "size is NULL"),
        ("fmi2SerializeFMUstate", (c, state, None, 100), "serializedState is NULL"),
        ("fmi2SerializeFMUstate", (c, state, small, 16), "smaller than the"),
        ("fmi2DeSerializeFMUstate", (c, None, 10, ctypes.byref(fmi2FMUstate())), "serializedState is NULL"),
        ("fmi2DeSerializeFMUstate", (c, small, 16, None), "FMUstate is NULL"),
    ]
    for function, args, cause in cases:
        s.messages.clear()
        assert s.call(function, *args) == 3, function
        assert s.logged(f"{function}: ", cause), (function, s.messages)
    s.fmu.freeFMUstate(state)
