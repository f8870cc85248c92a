"""The endurance system, systems/endurance.ssp: the hexacopter (mode 0, the
typhoon_h480 preset with its [endurance] motors, ESCs and drag torque), the
controller FMU holding a hover at 5 m, and the Battery FMU feeding the bus,
run by the four masters until past the cut-off. tests/motor_electrics.rs
and tests/battery_fmu.rs check the two models against their closed forms;
this is the coupled system, checked against the same formulas where the
coupling leaves them exact, and against each other."""

import contextlib
import io
import sys
import tomllib
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import closed_loop as cl  # noqa: E402
import endurance  # noqa: E402

SYSTEM = ROOT / "systems" / "endurance.ssp"
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
PRESET = tomllib.loads((ROOT / "airframes" / "typhoon_h480.toml").read_text())
AIRFRAME = PRESET["parameters"] | PRESET["endurance"]
CAPACITY = 5.4  # Ah, the Battery FMU's default pack
# The masters that apply every binding before the first step agree to
# round-off; fmpy sets every input to 0 before it (the bus voltage too, so
# its rotors get no voltage for the first 5 ms) and flies a little apart.
EXACT = ["libcosim", "ecos", "fmucontainer"]


@pytest.fixture(scope="module")
def weight():
    """The vehicle's weight (N), as the system binds it."""
    return cl.facts(SYSTEM)["weight"]


@pytest.fixture(scope="module")
def runs():
    """Every master's run of the system (the libraries log to stdout)."""
    out = {}
    for master in cl.MASTERS:
        with contextlib.redirect_stdout(io.StringIO()):
            out[master] = cl.run(master, SYSTEM)
    return out


def hover_speed():
    return np.sqrt(AIRFRAME["mass"] * AIRFRAME["g"] / (6 * AIRFRAME["C_T"]))


def test_the_system_couples_the_battery_to_the_bus():
    with zipfile.ZipFile(SYSTEM) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    components = {c.get("name") for c in root.iter(f"{SSD}Component")}
    assert components == {"plant", "controller", "battery"}
    wires = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in root.iter(f"{SSD}Connection")}
    assert ("battery", "voltage", "plant", "bus_voltage") in wires
    assert ("plant", "bus_current", "battery", "current") in wires


@pytest.mark.parametrize("master", cl.MASTERS)
def test_every_master_hovers_until_the_cut_off(runs, weight, master):
    """At 5 m within 1 mm from 20 s to the end, the cut-off within the
    run, every row finite."""
    r = runs[master]
    for key in ["z", "bus_current", "battery.voltage", "battery.state_of_charge", "thrust_available"]:
        assert np.all(np.isfinite(r[key])), key
    s = endurance.summary(r, CAPACITY, weight)
    assert s["altitude_error"] < 1e-3, s["altitude_error"]
    assert s["cut_off"] is not None and 600.0 < s["cut_off"] < r["time"][-1]


@pytest.mark.parametrize("master", cl.MASTERS)
def test_the_hover_current_is_the_motors_closed_form(runs, master):
    """In a steady hover each rotor turns at w_h = sqrt(m g / (6 C_T)) and
    draws I = C_tau w_h^2 K_v + I_0 at V = I R + w_h / K_v: the bus gives 6 V
    I / (eta_esc V_bus), V_bus the battery's voltage of the step before
    (Jacobi). What is left of the climb's settling (a vertical acceleration
    of under 1e-5 g from 30 s on) moves the thrust, and so the current, by
    less than 1e-4 of it."""
    r = runs[master]
    w = hover_speed()
    current = AIRFRAME["C_tau"] * w * w * AIRFRAME["motor_kv"] + AIRFRAME["motor_no_load_current"]
    voltage = current * AIRFRAME["motor_resistance"] + w / AIRFRAME["motor_kv"]
    t = r["time"]
    hover = np.nonzero((t >= 30.0) & (t <= 60.0))[0]
    bus = r["battery.voltage"][hover - 1]
    expected = 6 * voltage * current / (AIRFRAME["esc_efficiency"] * bus)
    assert np.max(np.abs(r["bus_current"][hover] / expected - 1)) < 1e-4


@pytest.mark.parametrize("master", cl.MASTERS)
def test_the_charge_drawn_is_the_integral_of_the_bus_current(runs, master):
    """The battery holds each step's current, the plant's bus current at the
    point before (Jacobi), and integrates it exactly: the state of charge
    falls by I h / (3600 Q) over every step, to round-off."""
    r = runs[master]
    h = r["time"][1] - r["time"][0]
    fall = -np.diff(r["battery.state_of_charge"])
    expected = r["bus_current"][:-1] * h / (3600 * CAPACITY)
    assert np.max(np.abs(fall - expected)) < 1e-14


@pytest.mark.parametrize("master", cl.MASTERS)
def test_the_thrust_margin_shrinks_as_the_voltage_falls(runs, weight, master):
    """At first the ESCs' 20 A limit sets the rotors' top speed,
    sqrt((I_max - I_0) / (K_v C_tau)): thrust over weight 3.39. Once the
    sagging bus reaches less, the margin falls with it: lower at the cut-off,
    lower still near empty; the hover holds throughout."""
    r = runs[master]
    a = AIRFRAME
    top = np.sqrt((a["esc_current_max"] - a["motor_no_load_current"]) / (a["motor_kv"] * a["C_tau"]))
    ceiling = 6 * a["C_T"] * top * top / (a["mass"] * a["g"])
    s = endurance.summary(r, CAPACITY, weight)
    assert abs(s["margin_start"] - ceiling) < 1e-9 * ceiling, (s["margin_start"], ceiling)
    assert s["margin_start"] > s["margin_at_cut_off"] > s["margin_end"] > 1.0
    margin = r["thrust_available"][r["time"] >= 30.0]
    assert np.all(np.diff(margin) <= 1e-9), "the margin never grows back in a hover"


def test_the_hover_ends_before_capacity_over_current(runs, weight):
    """The estimate capacity / hover current is longer than the hover: the
    cut-off comes with charge left (the voltage under load reaches 3.3 V a
    cell while the open-circuit voltage is higher), and the current rises as
    the voltage falls (the hover's power is constant). The two together give
    the hover's length: the charge drawn over the mean current."""
    s = endurance.summary(runs["libcosim"], CAPACITY, weight)
    assert s["cut_off"] < s["estimate"]
    assert s["state_of_charge_at_cut_off"] > 0.05
    assert s["current_at_cut_off"] > s["hover_current"]
    drawn = (1 - s["state_of_charge_at_cut_off"]) * CAPACITY * 3600
    assert abs(drawn / s["mean_current_to_cut_off"] - s["cut_off"]) < 0.01 * s["cut_off"]


def test_the_masters_agree(runs):
    """libcosim, ecos and fmucontainer fly the same flight to round-off.
    Their electrical records agree less closely, for two reasons. The outputs
    that follow an input at once (the battery's voltage follows its current,
    the plant's bus current follows the bus voltage) are read by ecos after
    a step's new inputs are set and by the others before. And the container
    initializes the plant with its own default bus voltage of 14.8 V rather
    than the pack's 16.4 V, which lies across the loop. So the charge and
    the energy drawn agree to 1e-6, and the cut-off within one step. fmpy's
    zeroed first step moves its cut-off by under a second."""
    reference = runs["libcosim"]
    h = reference["time"][1] - reference["time"][0]
    cut = endurance.cut_off_time(reference)
    for master in EXACT[1:]:
        r = runs[master]
        for key in ["z", "vz"]:
            scale = np.max(np.abs(reference[key]))
            assert np.max(np.abs(r[key] - reference[key])) < 1e-9 * scale, (master, key)
        for key in ["battery.state_of_charge", "battery.energy_used"]:
            scale = np.max(np.abs(reference[key]))
            assert np.max(np.abs(r[key] - reference[key])) < 1e-6 * scale, (master, key)
        assert abs(endurance.cut_off_time(r) - cut) <= h + 1e-9, master
    assert abs(endurance.cut_off_time(runs["fmpy"]) - cut) < 1.0
