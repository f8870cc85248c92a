"""Battery.fmu through fmpy, FMI 2.0 and 3.0 (docs/battery.md): a held
current discharges the preset pack as the closed form says, the voltage
sags by I R0 at once and by the RC pair's step response after, and the
cut-off latches; bad values are refused by the importer's calls."""

import json
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT

FMUS = ROOT / "target" / "fmu"
ARCHIVES = {"fmi2": FMUS / "Battery.fmu", "fmi3": FMUS / "fmi3" / "Battery.fmu"}
CAPACITY, CELLS, R0, R1, C1 = 5.4, 4, 0.020, 0.0125, 2628.0
TABLE = [2.654, 3.6746, 3.7250, 3.7477, 3.7729, 3.8034, 3.8411, 3.8880, 3.9460, 4.0170, 4.1029]


def cell_voltage(s):
    return float(np.interp(s, np.linspace(0.0, 1.0, 11), TABLE))


@pytest.mark.parametrize("version", ARCHIVES)
def test_the_archive_validates_and_offers_co_simulation_only(version):
    path = str(ARCHIVES[version])
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert md.coSimulation is not None and md.modelExchange is None
    assert md.coSimulation.modelIdentifier == "Battery"
    outputs = {v.name: v for v in md.modelVariables if v.causality == "output"}
    assert set(outputs) == {"voltage", "state_of_charge", "energy_used", "open_circuit_voltage", "rc_voltage",
                            "cut_off"}
    dependencies = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    assert dependencies["voltage"] == ["current"]
    assert all(dependencies[name] == [] for name in outputs if name != "voltage")


@pytest.mark.parametrize("version", ARCHIVES)
def test_ten_amperes_for_100_s_against_the_closed_form(version):
    result = simulate_fmu(str(ARCHIVES[version]), stop_time=100.0, step_size=0.01, output_interval=1.0,
                          start_values={"current": 10.0},
                          output=["voltage", "state_of_charge", "energy_used", "rc_voltage", "cut_off"])
    t = result["time"]
    s = 1.0 - 10.0 * t / (3600.0 * CAPACITY)
    assert np.max(np.abs(result["state_of_charge"] - s)) < 1e-12
    assert abs(result["state_of_charge"][-1] - (1.0 - 10.0 * 100.0 / (3600.0 * 5.4))) < 1e-12
    rc = 10.0 * R1 * (1.0 - np.exp(-t / (R1 * C1)))
    assert np.max(np.abs(result["rc_voltage"] - rc)) < 1e-12
    terminal = np.array([CELLS * cell_voltage(x) for x in s]) - 10.0 * R0 - rc
    assert np.max(np.abs(result["voltage"] - terminal)) < 1e-11
    print(f"{version}: state of charge {result['state_of_charge'][-1]:.6f}, voltage {result['voltage'][-1]:.4f} V, "
          f"energy {result['energy_used'][-1] / 3600:.4f} Wh after 100 s")
    # The energy: between the voltage's least and largest times I t.
    energy = result["energy_used"][-1]
    assert 10.0 * 100.0 * result["voltage"][-1] < energy < 10.0 * 100.0 * result["voltage"][0]
    assert np.all(result["cut_off"] == 0.0)


def test_the_cut_off_latches_10_s_after_the_voltage_falls_below_it_at_10_a():
    result = simulate_fmu(str(ARCHIVES["fmi2"]), stop_time=1900.0, step_size=0.1, output_interval=0.1,
                          start_values={"current": 10.0}, output=["cut_off", "voltage"])
    first = int(np.argmax(result["cut_off"] == 1.0))
    assert result["cut_off"][first] == 1.0 and np.all(result["cut_off"][first:] == 1.0)
    below = int(np.argmax(result["voltage"] < CELLS * 3.3))
    # tests/battery_fmu.rs solves the closed form: below 3.3 V per cell at
    # 1805.48 s, and the flag rises cutoff_time = 10 s later.
    assert abs(result["time"][below] - 1805.5) < 0.2, result["time"][below]
    assert abs(result["time"][first] - result["time"][below] - 10.0) < 0.1 + 1e-9


@pytest.mark.parametrize("version", ARCHIVES)
@pytest.mark.parametrize("name, value, why", [
    ("capacity", 0.0, "capacity = 0 Ah is not finite and > 0"),
    ("open_circuit_voltage_cell[3]", 3.6, "open_circuit_voltage_cell[3] = 3.6 V is not above"),
])
def test_bad_parameters_are_refused_naming_them(version, name, value, why):
    # In a process of its own: a simulate_fmu that raises leaves fmpy's
    # logger callback behind, and an FMU instantiated after it in the same
    # process crashed (fmucontainer's, in test_closed_loop_sensors.py, run
    # after this file by the same pytest worker).
    script = f"""
import json
from fmpy import simulate_fmu
messages = []
def logger(*args):
    # FMI 2.0's logger has five arguments, FMI 3.0's four: the message last.
    messages.append(args[-1].decode() if isinstance(args[-1], bytes) else str(args[-1]))
try:
    simulate_fmu({str(ARCHIVES[version])!r}, stop_time=1.0, start_values={{{name!r}: {value!r}}}, debug_logging=True,
                 logger=logger)
    raised = False
except Exception:
    raised = True
print(json.dumps([raised, messages]))
"""
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True)
    raised, messages = json.loads(run.stdout.strip().splitlines()[-1])
    assert raised
    assert any(why in m for m in messages), messages
