"""The sensor system, systems/closed_loop_sensors.ssp: the hexacopter (mode
0, the typhoon_h480 preset with every sensor on), the estimator FMU fusing
its sensors, the controller FMU flying on the estimate, and a calm wind, run
by the four masters. tests/estimator.rs measures the filter itself in Rust;
this is the same system as FMUs in the masters."""

import contextlib
import io
import sys
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
import closed_loop as cl  # noqa: E402

SYSTEM = ROOT / "systems" / "closed_loop_sensors.ssp"
TARGET = np.array([10.0, 5.0, 5.0])
SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


@pytest.fixture(scope="module")
def runs():
    """Every master's run of the system (the libraries log to stdout)."""
    out = {}
    for master in cl.MASTERS:
        with contextlib.redirect_stdout(io.StringIO()):
            out[master] = cl.run(master, SYSTEM)
    return out


def test_the_estimator_fmu_validates():
    assert validate_fmu(str(ROOT / "target" / "fmu" / "HexacopterEstimator.fmu")) == []


def test_the_system_wires_the_sensors_through_the_estimator():
    with zipfile.ZipFile(SYSTEM) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    components = {c.get("name") for c in root.iter(f"{SSD}Component")}
    assert components == {"plant", "estimator", "controller", "wind"}
    wires = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in root.iter(f"{SSD}Connection")}
    for name in cl.RECORDED:
        assert ("estimator", name, "controller", name) in wires
        assert ("plant", name, "controller", name) not in wires
    for name in ["accel_x", "gyro_z", "gps_x", "gps_sample_time", "baro_altitude", "mag_z"]:
        assert ("plant", name, "estimator", name) in wires


@pytest.mark.parametrize("master", cl.MASTERS)
def test_every_master_flies_on_the_estimate(runs, master):
    """Within 0.5 m of (10, 5, 5) from 20 s on, the estimate within the
    GPS's noise of the truth (the preset's 0.2 m horizontal, 0.5 m
    vertical), every row finite."""
    r = runs[master]
    assert len(r["time"]) == 30000
    assert all(np.isfinite(r[k]).all() for k in r if k != "seconds")
    late = r["time"] >= 20.0
    d = np.sqrt(sum((r[n] - TARGET[i]) ** 2 for i, n in enumerate("xyz")))
    position, velocity, attitude = (e[r["time"] >= 5.0] for e in cl.estimation_error(r))
    rms = [np.sqrt(np.mean(e ** 2)) for e in (position, velocity, attitude)]
    print(f"{master}: from 20 s within {d[late].max():.3f} m of the set point; estimation error RMS from 5 s: "
          f"position {rms[0]:.3f} m, velocity {rms[1]:.3f} m/s, attitude {np.degrees(rms[2]):.2f} deg "
          f"({r['seconds']:.1f} s of wall time)")
    assert d[late].max() < 0.5
    assert rms[0] < 0.2 and rms[1] < 0.1 and np.degrees(rms[2]) < 2.0


def test_masters_of_the_same_algorithm_agree(runs):
    """The same Jacobi exchange at the same step, the same seeded noise: the
    runs agree to 1e-9, estimate and truth. Not fmpy's: it sets every input
    to 0 before the first step, so the estimator reads no gravity at 0 s and
    starts one IMU period later, on other samples (its flight is checked
    above like the others)."""
    reference = runs["libcosim"]
    for master in ["ecos", "fmucontainer"]:
        r = runs[master]
        apart = max(np.max(np.abs(r[k] - reference[k])) for k in reference if k != "seconds")
        print(f"{master} vs libcosim: {apart:.3e}")
        assert apart <= 1e-9, master
    fmpy = runs["fmpy"]
    assert not np.array_equal(fmpy["estimate.x"][:4], reference["estimate.x"][:4]), "fmpy starts later"


def test_the_estimate_is_plotted(runs, tmp_path):
    cl.write_results(runs["libcosim"], "libcosim", tmp_path, cl.facts(SYSTEM))
    assert (tmp_path / "estimate.png").stat().st_size > 20_000
