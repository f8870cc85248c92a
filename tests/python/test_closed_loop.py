"""The coupled system: the hexacopter (mode 0), the controller FMU and the
wind FMU wired by systems/closed_loop.ssp, run by four masters; the system
file itself; the controller and wind FMUs on their own."""

import contextlib
import io
import sys
import tempfile
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import closed_loop as cl  # noqa: E402

SYSTEMS = ROOT / "systems"
FMUS = ROOT / "target" / "fmu"
TARGET = np.array([10.0, 5.0, 5.0])
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"


def distance(r):
    return np.sqrt(sum((r[n] - TARGET[i]) ** 2 for i, n in enumerate("xyz")))


@pytest.fixture(scope="module")
def runs():
    """Every master's run of systems/closed_loop.ssp (the libraries log to stdout)."""
    out = {}
    for master in cl.MASTERS:
        with contextlib.redirect_stdout(io.StringIO()):
            out[master] = cl.run(master, SYSTEMS / "closed_loop.ssp")
    return out


@pytest.fixture(scope="module")
def internal(fmu_path):
    return cl.internal_reference(fmu_path, 30.0, 1e-3)


@pytest.mark.parametrize("name", ["HexacopterController", "Wind", "HexacopterEstimator", "Battery"])
def test_the_other_fmus_validate(name):
    assert validate_fmu(str(FMUS / f"{name}.fmu")) == []


@pytest.mark.parametrize("system", ["closed_loop", "closed_loop_windy"])
def test_the_system_file_keeps_to_what_every_master_reads(system):
    with zipfile.ZipFile(SYSTEMS / f"{system}.ssp") as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
        names = set(z.namelist())
    assert root.get("version") == "1.0"
    systems = list(root.iter(f"{SSD}System"))
    assert len(systems) == 1, "one flat system"
    components = {c.get("name"): c for c in root.iter(f"{SSD}Component")}
    assert set(components) == {"plant", "controller", "wind"}
    assert not list(root.iter(f"{SSD}LinearTransformation")) and "LinearTransformation" not in ET.tostring(root).decode()
    set_names = set()
    for name, c in components.items():
        source = c.get("source")
        assert source.startswith("resources/") and source in names, source
        md = read_model_description(str(FMUS / source.split("/")[1]))
        causality = {v.name: v.causality for v in md.modelVariables}
        for connector in c.iter(f"{SSD}Connector"):
            assert connector.find(f"{SSC}Real") is not None, "typed connectors"
            assert causality[connector.get("name")] == connector.get("kind"), (name, connector.get("name"))
        sets = [e for e in c.iter() if e.tag.endswith("ParameterSet")]
        assert len(sets) == 1, "one inline parameter set in the component's own bindings"
        set_names.add(sets[0].get("name"))
        for p in sets[0].iter():
            if p.tag.endswith("}Parameter"):
                assert p.get("name") in causality, (name, p.get("name"))
    assert len(set_names) == 1, "one named parameter set"
    for connection in root.iter(f"{SSD}Connection"):
        assert connection.get("startElement") in components and connection.get("endElement") in components
    step = [e for e in root.iter() if e.tag.endswith("FixedStepAlgorithm")]
    assert len(step) == 1 and float(step[0].get("baseStepSize")) == 1e-3


@pytest.mark.parametrize("master", cl.MASTERS)
def test_every_master_flies_the_paper_task(runs, internal, master):
    """Wind off: within 0.02 m of (10, 5, 5) at 20 s (the paper's 4.2 band),
    and within 0.05 m of the plant's own mode-2 run all through the 30 s."""
    r = runs[master]
    assert len(r["time"]) == len(internal["time"]) == 30000
    np.testing.assert_allclose(r["time"], internal["time"], rtol=0, atol=1e-9)
    at20 = distance(r)[np.argmin(np.abs(r["time"] - 20.0))]
    apart = max(np.max(np.abs(r[n] - internal[n])) for n in "xyz")
    print(f"{master}: {at20:.5f} m from the set point at 20 s; at most {apart:.5f} m from the internal run "
          f"({r['seconds']:.2f} s of wall time)")
    assert at20 <= 0.02
    assert apart <= 0.05


def test_masters_of_the_same_algorithm_agree(runs):
    """All four step every FMU with the same fixed step and exchange values
    after each (Jacobi): their runs agree to 1e-9 m."""
    reference = runs["libcosim"]
    for master, r in runs.items():
        apart = max(np.max(np.abs(r[n] - reference[n])) for n in cl.RECORDED)
        print(f"{master} vs libcosim: {apart:.3e}")
        assert apart <= 1e-9, master


def slave(path, name):
    md = read_model_description(path)
    directory = tempfile.mkdtemp()
    extract(path, directory)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=directory, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName=name)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


def test_the_controller_fmu_is_the_plants_own_controller(fmu_path, internal):
    """Coupled Gauss-Seidel (the controller reads the state at t, the plant
    then steps with its commands), the two FMUs repeat the plant's internal
    mode-2 run: the same code, not a copy. A Jacobi master differs only by
    the one-step delay of the commands (the test above)."""
    plant, pv = slave(fmu_path, "plant")
    controller, cv = slave(str(FMUS / "HexacopterController.fmu"), "controller")
    for f in (plant, controller):
        f.instantiate()
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
    plant.setReal([pv["g"]], [9.98])
    controller.setReal([cv["g"], cv["x_ref"], cv["y_ref"], cv["z_ref"]], [9.98, 10.0, 5.0, 5.0])
    for f in (plant, controller):
        f.exitInitializationMode()
    commands = [f"motor_speed_cmd[{i}]" for i in range(1, 7)]
    rows = []
    for k in range(30000):
        t = k * 1e-3
        controller.setReal([cv[n] for n in cl.RECORDED], plant.getReal([pv[n] for n in cl.RECORDED]))
        controller.doStep(t, 1e-3)
        plant.setReal([pv[n] for n in commands], controller.getReal([cv[n] for n in commands]))
        plant.doStep(t, 1e-3)
        rows.append(plant.getReal([pv[n] for n in cl.RECORDED]))
    rows = np.array(rows)
    apart = max(np.max(np.abs(rows[:, i] - internal[n])) for i, n in enumerate(cl.RECORDED))
    print(f"Gauss-Seidel coupling vs internal mode 2: {apart:.2e}")
    assert apart <= 1e-12
    for f in (plant, controller):
        f.terminate()
        f.freeInstance()


def test_the_windy_system_is_flown_and_its_error_reported(tmp_path):
    """The Typhoon-like preset (drag on) in a 5 m/s wind with moderate
    turbulence: the position error from 20 s on, as RMS and maximum, and its
    plot. Turbulence keeps the vehicle moving: a bound, not a band."""
    with contextlib.redirect_stdout(io.StringIO()):
        r = cl.run("libcosim", SYSTEMS / "closed_loop_windy.ssp")
        cl.write_results(r, "libcosim", tmp_path, cl.facts(SYSTEMS / "closed_loop_windy.ssp"))
    late = r["time"] >= 20.0
    d = distance(r)[late]
    rms, worst = np.sqrt(np.mean(d ** 2)), d.max()
    print(f"windy: position error from 20 s: RMS {rms:.3f} m, max {worst:.3f} m")
    assert all(np.isfinite(r[n]).all() for n in cl.RECORDED)
    assert (tmp_path / "tracking_error.png").stat().st_size > 10_000
    assert rms < 1.0 and r["z"][late].min() > 3.0


# ---------------------------------------------------------------- the wind FMU on its own

def wind(parameters, stop=10.0, z=50.0, step=0.01):
    inputs = np.array([(0.0, 0.0, 0.0, z)], dtype=[("time", float), ("x", float), ("y", float), ("z", float)])
    return simulate_fmu(str(FMUS / "Wind.fmu"), stop_time=stop, output_interval=step, start_values=parameters,
                        input=inputs, output=["wind_x", "wind_y", "wind_z"])


def test_the_mean_wind_blows_from_its_direction():
    r = wind({"mean_wind_speed": 5.0, "mean_wind_direction": np.pi / 2}, stop=1.0)
    np.testing.assert_allclose(r["wind_x"], 0.0, atol=1e-12)
    np.testing.assert_allclose(r["wind_y"], -5.0, atol=1e-12)
    np.testing.assert_allclose(r["wind_z"], 0.0, atol=0)


def test_the_gust_is_one_minus_cosine():
    a, t0, d = 3.0, 2.0, 1.0
    r = wind({"gust_amplitude": a, "gust_start": t0, "gust_duration": d}, stop=4.0)
    expected = np.where((r["time"] >= t0) & (r["time"] <= t0 + d),
                        a / 2 * (1 - np.cos(2 * np.pi * (r["time"] - t0) / d)), 0.0)
    # From direction 0: it blows toward -x.
    np.testing.assert_allclose(r["wind_x"], -expected, atol=1e-12)
    assert abs(r["wind_x"].min() + a) < 1e-12


def test_the_turbulence_has_the_mil_spec_intensity_and_is_seeded():
    """W20 = 15.4 m/s (moderate) at 50 m: sigma_w = 1.54 m/s, sigma_u =
    sigma_w / (0.177 + 0.000823 h)^0.4 with h = 164 ft. Over 2000 s with
    time constants of L / V = 3-28 s (V = 5 m/s), ~100-600 independent
    values per component: the sample std within 25 %."""
    parameters = {"mean_wind_speed": 5.0, "turbulence_w20": 15.4, "seed": 3}
    r = wind(parameters, stop=2000.0, step=0.05)
    h = 50.0 / 0.3048
    sigma_w = 1.54
    sigma_u = sigma_w / (0.177 + 0.000823 * h) ** 0.4
    along = r["wind_x"] + 5.0  # from direction 0 the mean blows toward -x
    for name, values, sigma in [("u", along, sigma_u), ("v", r["wind_y"], sigma_u), ("w", r["wind_z"], sigma_w)]:
        std = values.std()
        print(f"turbulence {name}: std {std:.3f} m/s, MIL-F-8785C {sigma:.3f} m/s")
        assert abs(std / sigma - 1) < 0.25, name
    again = wind(parameters, stop=20.0, step=0.05)
    other = wind(parameters | {"seed": 4}, stop=20.0, step=0.05)
    np.testing.assert_array_equal(again["wind_z"], r["wind_z"][: len(again)])
    assert not np.array_equal(other["wind_z"], again["wind_z"])


def test_the_helper_fmus_offer_co_simulation_only():
    for name in ["HexacopterController", "Wind", "HexacopterEstimator", "Battery"]:
        md = read_model_description(str(FMUS / f"{name}.fmu"))
        assert md.coSimulation is not None and md.modelExchange is None
