"""The FMI 3.0 archives of `cargo xtask fmu` (target/fmu/fmi3/): fmpy validates
each, each declares what its FMI 2.0 twin declares (docs/interface.md, "FMI 2.0
and FMI 3.0"), holds the same library, and the FMI 3.0 system file holds them.

Then the FMI 3.0 runs, which need the library's fmi3 functions: the paper's
scenarios through FMI 3.0 Co-Simulation and Model Exchange, driven exactly as
the FMI 2.0 scenario tests drive the FMI 2.0 FMU (scenario_runs.py), equal to
the FMI 2.0 runs within 1e-12 (Co-Simulation) and within the Model Exchange
comparison's tolerance; and the FMI 3.0 closed loop in an FMI 3.0 fmucontainer,
as the FMI 2.0 one runs in an FMI 2.0 container."""

import contextlib
import io
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from conftest import LICENSE_FILES, ROOT
from scenario_runs import ME_COMPARED, ME_TOLERANCE, OUTPUTS, assert_within, at_cs_times, load, run, \
    run_model_exchange

sys.path.insert(0, str(ROOT / "scripts"))
import closed_loop as cl  # noqa: E402

SYSTEMS = ROOT / "systems"
NAMES = ["Hexacopter", "HexacopterController", "Wind", "HexacopterEstimator", "Battery"]
# The FMUs of systems/closed_loop.ssp and its FMI 3.0 twin.
SYSTEM_NAMES = ["Hexacopter", "HexacopterController", "Wind"]
SCENARIOS = ["section_4_1", "section_4_2"]
# FMI 3.0's value references are unique across types: Int32 and Boolean
# variables get 1000 and 2000 above their FMI 2.0 number; Float64 keep theirs.
FMI3_OFFSET = {"Real": 0, "Integer": 1000, "Boolean": 2000}
FMI3_TYPE = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
# The Co-Simulation results of the two versions: the same library, the same steps.
CS_TOLERANCE = 1e-12


@pytest.fixture(scope="module")
def twins(fmu_path, fmi3_dir):
    """{name: (FMI 2.0 archive, FMI 3.0 archive)} of the three FMUs."""
    out = {}
    for name in NAMES:
        fmi2, fmi3 = pathlib.Path(fmu_path).parent / f"{name}.fmu", fmi3_dir / f"{name}.fmu"
        assert fmi2.exists() and fmi3.exists(), f"{fmi2} or {fmi3} missing: run `cargo xtask fmu`"
        out[name] = (str(fmi2), str(fmi3))
    return out


def declared(v, from_fmi2=False):
    """A variable as fmpy reads it; one `from_fmi2` in FMI 3.0's terms."""
    vr, kind = v.valueReference, v.type
    if from_fmi2:
        vr, kind = vr + FMI3_OFFSET[kind], FMI3_TYPE[kind]
    derivative = v.derivative.name if v.derivative is not None else None
    return (v.name, vr, kind, v.causality, v.variability, v.initial, v.unit, v.displayUnit, v.min, v.max,
            v.start, v.description, derivative)


def unknowns(md):
    """ModelStructure by name: each list's unknowns with their dependencies."""
    named = lambda us: [(u.variable.name, None if u.dependencies is None else [d.name for d in u.dependencies],
                         u.dependenciesKind) for u in us]
    return {"outputs": named(md.outputs), "derivatives": named(md.derivatives),
            "initialUnknowns": named(md.initialUnknowns)}


@pytest.mark.parametrize("name", NAMES)
def test_fmpy_validates_the_fmi3_archive(twins, name):
    assert validate_fmu(twins[name][1]) == []


@pytest.mark.parametrize("name", NAMES)
def test_the_fmi3_archive_declares_what_its_fmi2_twin_declares(twins, name):
    """The same variables (names, value references as the offsets say, types,
    causalities, variabilities, units, ranges, start values, descriptions), the
    same model structure, the GUID as the instantiation token."""
    md2, md3 = (read_model_description(path, validate=True) for path in twins[name])
    assert (md2.fmiVersion, md3.fmiVersion) == ("2.0", "3.0")
    assert md3.instantiationToken == md2.guid
    # FMI 3.0 declares the independent variable, FMI 2.0 leaves it implicit
    # (modelDescription/src/fmi2.rs): the rest alike.
    independent = [v.name for v in md3.modelVariables if v.causality == "independent"]
    assert independent == ["time"]
    assert [v.name for v in md2.modelVariables if v.causality == "independent"] == []
    assert [declared(v) for v in md3.modelVariables if v.causality != "independent"] == \
        [declared(v, from_fmi2=True) for v in md2.modelVariables]
    assert unknowns(md3) == unknowns(md2)
    for attribute in ("modelName", "description", "author", "version", "license", "generationTool",
                      "variableNamingConvention"):
        assert getattr(md3, attribute) == getattr(md2, attribute), attribute
    experiment = lambda md: [getattr(md.defaultExperiment, a) for a in ("startTime", "stopTime", "tolerance",
                                                                         "stepSize")]
    assert experiment(md3) == experiment(md2)
    assert [(c.name, c.description) for c in md3.logCategories] == [(c.name, c.description)
                                                                      for c in md2.logCategories]
    units = lambda md: [(u.name, [(d.name, d.factor) for d in u.displayUnits]) for u in md.unitDefinitions]
    assert units(md3) == units(md2)
    # The event indicators by variable, where FMI 2.0 has only their number.
    indicators = [u.variable.name for u in md3.eventIndicators]
    assert len(indicators) == (md2.numberOfEventIndicators or 0)
    assert indicators == (["ground_event_indicator"] if name == "Hexacopter" else [])


def flags(path, element):
    """The attributes of the interface element `element` of an archive's XML, or None."""
    with zipfile.ZipFile(path) as z:
        node = ET.fromstring(z.read("modelDescription.xml")).find(element)
    return None if node is None else dict(node.attrib)


# FMI 2.0 flag -> FMI 3.0 flag of the same meaning ("not": the opposite value).
COUNTERPARTS = {
    "needsExecutionTool": "needsExecutionTool",
    "canBeInstantiatedOnlyOncePerProcess": "canBeInstantiatedOnlyOncePerProcess",
    "canGetAndSetFMUstate": "canGetAndSetFMUState",
    "canSerializeFMUstate": "canSerializeFMUState",
    "providesDirectionalDerivative": "providesDirectionalDerivatives",
    "completedIntegratorStepNotNeeded": "not needsCompletedIntegratorStep",
    "canHandleVariableCommunicationStepSize": "canHandleVariableCommunicationStepSize",
    "maxOutputDerivativeOrder": "maxOutputDerivativeOrder",
}
DROPPED = {"canNotUseMemoryManagementFunctions", "canInterpolateInputs", "canRunAsynchronuously"}


@pytest.mark.parametrize("name", NAMES)
def test_the_fmi3_flags_say_what_the_fmi2_flags_say(twins, name):
    """Each interface in both versions or in neither, the same model
    identifier, every FMI 2.0 flag's counterpart with the same meaning, and the
    FMI 3.0 flags the binary offers (docs/interface.md, Capabilities)."""
    fmi2, fmi3 = twins[name]
    for element in ("ModelExchange", "CoSimulation"):
        old, new = flags(fmi2, element), flags(fmi3, element)
        assert (old is None) == (new is None), element
        if old is None:
            continue
        assert new.pop("modelIdentifier") == old.pop("modelIdentifier") == name
        for flag, value in old.items():
            if flag in DROPPED:
                continue
            counterpart = COUNTERPARTS[flag]
            if counterpart.startswith("not "):
                counterpart, value = counterpart[4:], {"true": "false", "false": "true"}[value]
            assert new[counterpart] == value, f"{element} {flag} -> {counterpart}"
        adjoint = new["providesDirectionalDerivatives"]  # the same exact derivatives, transposed
        assert new["providesAdjointDerivatives"] == adjoint
    cs = flags(fmi3, "CoSimulation")
    for flag in ("hasEventMode", "providesIntermediateUpdate", "mightReturnEarlyFromDoStep",
                 "canReturnEarlyAfterIntermediateUpdate"):
        assert cs[flag] == "false", flag
    if name == "Hexacopter":
        assert flags(fmi3, "ModelExchange")["needsCompletedIntegratorStep"] == "false"
        assert (cs["canHandleVariableCommunicationStepSize"], cs["maxOutputDerivativeOrder"]) == ("true", "1")
    else:
        assert flags(fmi3, "ModelExchange") is None, "Co-Simulation only"


@pytest.mark.parametrize("name", NAMES)
def test_the_fmi3_archive_holds_the_fmi2_library(twins, name):
    """FMI 3.0's platform tuple for the binaries' folder; the library and the
    documentation are the FMI 2.0 archive's, byte for byte."""
    fmi2, fmi3 = (zipfile.ZipFile(path) for path in twins[name])
    library = f"binaries/x86_64-linux/{name}.so"
    assert set(fmi3.namelist()) == {"modelDescription.xml", library, "documentation/index.html", *LICENSE_FILES}
    assert fmi3.read(library) == fmi2.read(f"binaries/linux64/{name}.so")
    html = fmi3.read("documentation/index.html")
    assert html == fmi2.read("documentation/index.html")
    assert b"<h3>FMI 3.0</h3>" in html and b"fmi3/" + name.encode() + b".fmu" in html


@pytest.mark.parametrize("name", NAMES)
def test_the_documents_show_every_fmi3_flag_with_its_value(twins, name):
    """The FMI 3.0 capability tables of documentation/index.html and of the
    FMU's page of docs/, checked as test_documents.py checks the FMI 2.0 ones."""
    from test_documents import FMUS, Tables, check_capability_rows, generated_block, markdown_rows
    with zipfile.ZipFile(twins[name][1]) as z:
        xml, html = ET.fromstring(z.read("modelDescription.xml")), z.read("documentation/index.html").decode()
    page, interfaces = FMUS[name]
    check_capability_rows(Tables(html).tables["capabilities-fmi3"], xml, f"fmi3/{name}.fmu documentation/index.html",
                          interfaces)
    rows = markdown_rows(generated_block(page.read_text(), "capabilities-fmi3"))[1:]  # below the header
    check_capability_rows(rows, xml, f"docs/{page.name}", interfaces)


def test_the_fmi3_system_is_the_fmi2_system_with_the_fmi3_archives(fmi3_dir):
    """systems/closed_loop_fmi3.ssp: the calm closed loop, its resources the FMI 3.0 archives."""
    with zipfile.ZipFile(SYSTEMS / "closed_loop_fmi3.ssp") as new, zipfile.ZipFile(SYSTEMS / "closed_loop.ssp") as old:
        assert new.namelist() == old.namelist()
        for name in SYSTEM_NAMES:
            assert new.read(f"resources/{name}.fmu") == (fmi3_dir / f"{name}.fmu").read_bytes(), name
        ssd = lambda z: z.read("SystemStructure.ssd").decode().replace("closed_loop_fmi3", "closed_loop")
        assert ssd(new).replace(", as FMI 3.0 FMUs", "") == ssd(old)


def test_fmucontainer_builds_an_fmi3_container_of_the_fmi3_system(tmp_path):
    """The command line (`fmucontainer -fmi 3`): an FMI 3.0 container of the
    three FMI 3.0 FMUs, which fmpy validates. (The start values of the system's
    parameter bindings need the library API: see the run below.)"""
    ssp = tmp_path / "closed_loop_fmi3.ssp"
    ssp.write_bytes((SYSTEMS / "closed_loop_fmi3.ssp").read_bytes())
    result = subprocess.run([sys.executable, "-m", "fmu_manipulation_toolbox.cli.fmucontainer", "-container",
                             f"{ssp.name}:{cl.read_system(ssp)[2]}", "-fmi", "3", "-fmu-directory", str(tmp_path)],
                            cwd=tmp_path, capture_output=True, text=True)
    container = tmp_path / "closed_loop_fmi3.fmu"
    assert result.returncode == 0 and container.exists(), result.stdout[-3000:] + result.stderr[-3000:]
    assert validate_fmu(str(container)) == []
    with zipfile.ZipFile(container) as z:
        assert ET.fromstring(z.read("modelDescription.xml")).get("fmiVersion") == "3.0"
        embedded = {n.split("/")[-1] for n in z.namelist() if "/binaries/x86_64-linux/" in n}
    assert embedded == {f"{name}.so" for name in SYSTEM_NAMES}


# ---------------------------------------------------------------- runs: need the library's fmi3 functions

@pytest.mark.parametrize("name", SCENARIOS)
def test_fmi3_co_simulation_equals_fmi2(fmu_path, fmi3_path, name):
    s = load(name)
    fmi2, fmi3 = run(fmu_path, s), run(fmi3_path, s)
    np.testing.assert_array_equal(fmi3["time"], fmi2["time"])
    for k in OUTPUTS:
        np.testing.assert_allclose(fmi3[k], fmi2[k], rtol=CS_TOLERANCE, atol=CS_TOLERANCE, err_msg=k)


@pytest.mark.parametrize("name", SCENARIOS)
def test_fmi3_model_exchange_agrees_with_co_simulation(fmu_path, fmi3_path, name):
    """FMI 3.0's Model Exchange integrated by CVode at the settings FMI 2.0's
    is (test_model_exchange.py), against the FMI 2.0 Co-Simulation run, at
    its output times, within the same tolerance: so both versions' Model
    Exchange agree with one reference, without a second, costly CVode run of
    FMI 2.0 here."""
    s = load(name)
    grid = run(fmu_path, s)
    fmi3 = at_cs_times(run_model_exchange(fmi3_path, s), grid)
    assert_within(fmi3, grid, ME_COMPARED, ME_TOLERANCE)


def test_fmi3_container_runs_the_closed_loop_as_the_fmi2_container(fmi3_dir):
    """fmucontainer (fmu-manipulation-toolbox, FMI 3.0 interface) of the FMI 3.0
    system, run by fmpy, against the FMI 2.0 container of the FMI 2.0 system:
    the same fixed-step Jacobi algorithm, so within the bound the masters of
    that algorithm agree to (test_closed_loop.py)."""
    with contextlib.redirect_stdout(io.StringIO()):
        fmi2 = cl.run("fmucontainer", SYSTEMS / "closed_loop.ssp")
        fmi3 = cl.run("fmucontainer", SYSTEMS / "closed_loop_fmi3.ssp", fmi_version=3)
    assert len(fmi3["time"]) == len(fmi2["time"]) == 30000
    np.testing.assert_allclose(fmi3["time"], fmi2["time"], rtol=0, atol=1e-9)
    apart = max(np.max(np.abs(fmi3[n] - fmi2[n])) for n in cl.RECORDED)
    print(f"FMI 3.0 container vs FMI 2.0 container: {apart:.3e}")
    assert apart <= 1e-9
