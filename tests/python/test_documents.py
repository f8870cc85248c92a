"""The documents say what the built FMUs declare: for each of the five FMUs
(Hexacopter, HexacopterController, Wind, HexacopterEstimator, Battery), its
documentation/index.html and its page of docs/ (interface.md, controller.md,
wind.md, estimator.md, battery.md) show every capability
flag, every variable and every output dependency of the packaged
modelDescription.xml with the same values; the hexacopter's describe Model
Exchange; every link between the project's documents resolves; the README
stays a short front door that links every page of docs/; and the benchmark
page's summary has the rows `cargo xtask bench` prints. (That every example
of the documents runs as written: test_examples.py.)"""

import html.parser
import pathlib
import re
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
INTERFACE_MD = ROOT / "docs" / "interface.md"
INTERFACES = {"ModelExchange": 1, "CoSimulation": 2}  # element -> column of the capability tables
# Each FMU (its file in the directory of --fmu), its page of docs/, and the interfaces it offers.
FMUS = {
    "Hexacopter": (INTERFACE_MD, ["ModelExchange", "CoSimulation"]),
    "HexacopterController": (ROOT / "docs" / "controller.md", ["CoSimulation"]),
    "Wind": (ROOT / "docs" / "wind.md", ["CoSimulation"]),
    "HexacopterEstimator": (ROOT / "docs" / "estimator.md", ["CoSimulation"]),
    "Battery": (ROOT / "docs" / "battery.md", ["CoSimulation"]),
}


class Tables(html.parser.HTMLParser):
    """Cell texts of every <table id=...>, row by row, header rows left out."""

    def __init__(self, text):
        super().__init__()
        self.tables, self._table, self._row, self._cell = {}, None, None, None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self._table = self.tables.setdefault(dict(attrs).get("id"), [])
        elif tag == "tr" and self._table is not None:
            self._row = []
        elif tag == "td" and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag == "td" and self._cell is not None:
            self._row.append(self._cell)
            self._cell = None
        elif tag == "tr" and self._row:
            self._table.append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data


@pytest.fixture(scope="module")
def xml_root(unzipped):
    return ET.parse(f"{unzipped}/modelDescription.xml").getroot()


@pytest.fixture(scope="module")
def built(fmu_path):
    """Each FMU's modelDescription.xml root and documentation/index.html, by name."""
    out = {}
    for name in FMUS:
        path = pathlib.Path(fmu_path).parent / f"{name}.fmu"
        assert path.exists(), f"{path} missing: run `cargo xtask fmu`"
        with zipfile.ZipFile(path) as z:
            out[name] = (ET.fromstring(z.read("modelDescription.xml")), z.read("documentation/index.html").decode())
    return out


@pytest.fixture(scope="module")
def html_tables(unzipped):
    return Tables(pathlib.Path(unzipped, "documentation/index.html").read_text())


@pytest.fixture(scope="module")
def index_html(unzipped):
    return pathlib.Path(unzipped, "documentation/index.html").read_text()


def markdown_rows(text):
    """Cells of every Markdown table row of `text`, `code` marks removed."""
    rows = []
    for line in text.splitlines():
        if line.startswith("| ") and not line.startswith("| ---"):
            rows.append([c.strip().strip("`").replace("\\|", "|") for c in line.strip()[1:-1].split(" | ")])
    return rows


def generated_block(text, name):
    """The lines between the markers of the generated block `name`."""
    begin, end = f"<!-- BEGIN GENERATED {name} -->", f"<!-- END GENERATED {name} -->"
    assert begin in text and end in text, f"no generated block {name}"
    return text.split(begin, 1)[1].split(end, 1)[0]


def declared_flags(xml_root, interfaces=tuple(INTERFACES)):
    """The flags of each interface the FMU offers; the others must be absent."""
    for element, column in INTERFACES.items():
        node = xml_root.find(element)
        if element not in interfaces:
            assert node is None, f"{element} is not offered"
            continue
        assert node is not None, f"{element} is declared"
        flags = {k: v for k, v in node.attrib.items() if k != "modelIdentifier"}
        assert flags, element
        yield element, column, flags


def check_capability_rows(rows, xml_root, where, interfaces=tuple(INTERFACES)):
    by_flag = {row[0]: row for row in rows}
    for element, column, flags in declared_flags(xml_root, interfaces):
        for flag, value in flags.items():
            assert flag in by_flag, f"{where} does not show {element} {flag}"
            assert by_flag[flag][column] == value, f"{where}: {element} {flag}"
    # And nothing for an interface the FMU does not offer.
    for element, column in INTERFACES.items():
        if element not in interfaces:
            assert all(row[column] == "n/a" for row in rows), f"{where}: {element} is not offered"


def declared_dependencies(xml_root):
    """{output: (inputs, states)} from ModelStructure/Outputs, by name."""
    variables = xml_root.find("ModelVariables").findall("ScalarVariable")
    name = lambda index: variables[int(index) - 1].get("name")
    states = {name(v.find("Real").get("derivative")) for v in variables
              if v.find("Real") is not None and v.find("Real").get("derivative")}
    out = {}
    for u in xml_root.find("ModelStructure/Outputs").findall("Unknown"):
        assert u.get("dependencies") is not None, f"{name(u.get('index'))} declares its dependencies"
        known = {name(i) for i in u.get("dependencies").split()}
        out[name(u.get("index"))] = (known - states, known & states)
    return out, states


def check_dependency_rows(rows, xml_root, where):
    """Rows of (outputs, inputs, states) cells, each a list of names or
    "none" / "all N", against the model description."""
    declared, states = declared_dependencies(xml_root)
    shown = {}
    for outputs, inputs, on_states in rows:
        for output in outputs:
            assert output not in shown, f"{where} lists {output} twice"
            all_states = on_states == [f"all {len(states)}"]
            shown[output] = (set() if inputs == ["none"] else set(inputs),
                             states if all_states else set() if on_states == ["none"] else set(on_states))
    assert shown == declared, where


@pytest.mark.parametrize("fmu", FMUS)
def test_html_shows_every_capability_flag_with_its_value(built, fmu):
    xml, html_text = built[fmu]
    check_capability_rows(Tables(html_text).tables["capabilities"], xml, f"{fmu}.fmu documentation/index.html",
                          FMUS[fmu][1])


def test_html_describes_model_exchange(xml_root, html_tables, index_html):
    assert "<h2>Model Exchange</h2>" in index_html
    assert "<b>Co-Simulation</b>" in index_html and "<b>Model Exchange</b>" in index_html
    assert "no FMU state" not in index_html and "no directional derivatives" not in index_html
    variables = xml_root.find("ModelVariables").findall("ScalarVariable")
    derivatives = xml_root.find("ModelStructure/Derivatives").findall("Unknown")
    states = [variables[int(variables[int(u.get("index")) - 1].find("Real").get("derivative")) - 1].get("name")
              for u in derivatives]
    assert [row[1] for row in html_tables.tables["states"]] == states
    assert f"numberOfEventIndicators = {xml_root.get('numberOfEventIndicators')}" in index_html


@pytest.mark.parametrize("fmu", FMUS)
def test_docs_page_shows_every_capability_flag_with_its_value(built, fmu):
    page, interfaces = FMUS[fmu]
    rows = markdown_rows(generated_block(page.read_text(), "capabilities"))[1:]  # below the header
    check_capability_rows(rows, built[fmu][0], f"docs/{page.name}", interfaces)


@pytest.mark.parametrize("fmu", FMUS)
def test_docs_page_lists_every_variable_as_the_fmu_declares_it(built, fmu):
    """Name, causality, variability, type, value reference, unit, display unit,
    start and description, all as modelDescription.xml writes them."""
    page = FMUS[fmu][0]
    rows = {row[0]: row for row in markdown_rows(page.read_text()) if len(row) == 10}
    for v in built[fmu][0].find("ModelVariables").findall("ScalarVariable"):
        name = v.get("name")
        assert name in rows, f"docs/{page.name} does not list {name}"
        kind = v[0]
        expected = [name, v.get("causality", "local"), v.get("variability", "continuous"), kind.tag,
                    v.get("valueReference"), kind.get("unit", ""), kind.get("displayUnit", ""),
                    kind.get("start", "")]
        assert rows[name][:8] == expected, name
        assert rows[name][9] == v.get("description"), name


def markdown_names(cell):
    """The `code` names of a Markdown cell, or its text ("none", "all 19")."""
    return re.findall(r"`([^`]+)`", cell) or [cell.strip()]


@pytest.mark.parametrize("fmu", FMUS)
def test_docs_page_shows_the_output_dependencies(built, fmu):
    """The dependency table says, for every output, the inputs and states of
    its ModelStructure/Outputs entry; the hexacopter's state outputs feed
    through no input."""
    page = FMUS[fmu][0]
    lines = [line for line in generated_block(page.read_text(), "dependencies").splitlines()
             if line.startswith("| ") and not line.startswith("| ---")][1:]
    rows = [[markdown_names(c) for c in line.strip()[1:-1].split(" | ")] for line in lines]
    check_dependency_rows(rows, built[fmu][0], f"docs/{page.name}")
    declared, _ = declared_dependencies(built[fmu][0])
    if fmu == "Hexacopter":
        for state in ["x", "y", "z", "vx", "vy", "vz", "q0", "q1", "q2", "q3", "p", "q", "r"]:
            assert declared[state][0] == set(), f"{state} feeds through no input"
    elif fmu == "Battery":
        # The terminal voltage drops by current * series_resistance at once.
        feeding = {output: inputs for output, (inputs, _) in declared.items() if inputs}
        assert feeding == {"voltage": {"current"}}, f"{fmu}: only the voltage feeds through, from the current"
    else:
        assert all(inputs == set() for inputs, _ in declared.values()), f"{fmu}: no output feeds through"


@pytest.mark.parametrize("fmu", FMUS)
def test_html_shows_the_output_dependencies(built, fmu):
    rows = [[cell.split(", ") for cell in row] for row in Tables(built[fmu][1]).tables["dependencies"]]
    check_dependency_rows(rows, built[fmu][0], f"{fmu}.fmu documentation/index.html")


@pytest.mark.parametrize("fmu", ["HexacopterController", "Wind", "HexacopterEstimator", "Battery"])
def test_shared_variables_have_the_hexacopters_value_references(built, fmu):
    """The page's table of variables shared with the hexacopter lists every
    variable of the same name in both FMUs, with both value references."""
    by_name = lambda root: {v.get("name"): v for v in root.find("ModelVariables").findall("ScalarVariable")}
    here, plant = by_name(built[fmu][0]), by_name(built["Hexacopter"][0])
    page = FMUS[fmu][0]
    rows = markdown_rows(generated_block(page.read_text(), "shared"))[1:]
    assert [row[0] for row in rows] == [n for n in here if n in plant], f"docs/{page.name}"
    for name, kind, causality, vr, plant_causality, plant_vr in rows:
        assert (kind, causality, vr) == (here[name][0].tag, here[name].get("causality"),
                                         here[name].get("valueReference")), name
        assert (plant_causality, plant_vr) == (plant[name].get("causality", "local"),
                                               plant[name].get("valueReference")), name
        assert vr == plant_vr, f"{name}: the same value reference in both FMUs"


def github_anchor(heading):
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def anchors(path):
    return {github_anchor(line.lstrip("#")) for line in path.read_text().splitlines() if line.startswith("#")}


def project_files():
    listed = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard"], cwd=ROOT,
                            check=True, capture_output=True, text=True).stdout.split()
    return [ROOT / f for f in listed if (ROOT / f).is_file()]


def test_markdown_links_resolve():
    for doc in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        for target in re.findall(r"\]\(([^)\s]+)\)", doc.read_text()):
            if re.match(r"[a-z]+://", target):
                continue
            path, _, anchor = target.partition("#")
            file = (doc.parent / path).resolve() if path else doc
            assert file.is_file(), f"{doc.relative_to(ROOT)} links to missing {target}"
            if anchor:
                assert anchor in anchors(file), f"{doc.relative_to(ROOT)} links to missing {target}"


def test_every_docs_reference_names_a_file_of_the_project():
    """Source comments, scenarios and C tests point to docs/*.md by path;
    none points outside the repository."""
    outside = re.compile(r"\.\./shared/|/work/")
    for file in project_files():
        if file == pathlib.Path(__file__).resolve() or file.suffix in {".png", ".so", ".fmu"}:
            continue
        try:
            text = file.read_text()
        except UnicodeDecodeError:
            continue
        where = file.relative_to(ROOT)
        for name in re.findall(r"\bdocs/([\w.-]+\.md)", text):
            assert (ROOT / "docs" / name).is_file(), f"{where} points to docs/{name}, which does not exist"
        assert not outside.search(text), f"{where} points outside the repository: {outside.search(text)[0]}"


README = ROOT / "README.md"


def test_the_readme_is_a_front_door():
    """The README is read in five minutes: what it is, the platforms, the
    two commands, three examples, the capability table and the links; the
    measurements and details are pages of docs/, each linked from it."""
    text = README.read_text()
    assert len(text.splitlines()) <= 160, "the README is a front door: move details to docs/"
    for command in ("`cargo xtask simulate`", "`cargo xtask test`"):
        assert command in text, f"the README names the command {command}"
    headings = [line.lstrip("#").strip() for line in text.splitlines() if line.startswith("## ")]
    for heading in ("Platforms", "The two commands", "Capabilities", "Documentation"):
        assert heading in headings, heading
    for page in sorted((ROOT / "docs").glob("*.md")):
        assert f"](docs/{page.name})" in text, f"the README links to docs/{page.name}"
    assert len(re.findall(r"^```(?:python|sh)$", text, re.M)) == 3, "three examples"


def bench_summary_rows():
    """The names of the rows of `cargo xtask bench`'s summary table, as
    xtask/src/main.rs prints them: its `row(...)` calls, the harness's
    cases, and the extras-off cases again for the baseline library (which
    has no extras)."""
    source = (ROOT / "xtask" / "src" / "main.rs").read_text()
    body = source[source.index("fn bench("):]
    body = body[:body.index("\n}\n")]
    rows = re.findall(r'\brow\(\s*"([^"]+)"', body)
    cases = re.findall(r'\(\s*"(\w+)",\s*"([^"]+)",?\s*\)', source[source.index("const FMU_CASES"):])
    suffix = re.search(r'row\(&format!\("\{what\}([^"]*)"\)', body)
    assert rows and cases and suffix, "xtask/src/main.rs: the summary's rows are not where this test looks"
    return (rows + [label for _, label in cases]
            + [label + suffix.group(1) for case, label in cases if case.endswith("_off")])


def test_the_benchmark_summary_shows_the_rows_cargo_xtask_bench_prints():
    """docs/benchmarks.md's summary table has the rows of one run of
    `cargo xtask bench --baseline ...`, named as it names them, no other."""
    page = (ROOT / "docs" / "benchmarks.md").read_text()
    table = page[page.index("| what | time | ratio |"):].split("\n\n", 1)[0]
    shown = [row[0] for row in markdown_rows(table)[1:]]
    printed = [name.replace("`", "") for name in bench_summary_rows()]
    assert [name.replace("`", "") for name in shown] == printed
