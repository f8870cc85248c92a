"""The documents say what the built FMU declares: documentation/index.html and
docs/interface.md show every capability flag and every variable of the
packaged modelDescription.xml with the same values, both describe Model
Exchange, and every link between the project's documents resolves."""

import html.parser
import pathlib
import re
import subprocess
import xml.etree.ElementTree as ET

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
INTERFACE_MD = ROOT / "docs" / "interface.md"
INTERFACES = {"ModelExchange": 1, "CoSimulation": 2}  # element -> column of the capability tables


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


def declared_flags(xml_root):
    for element, column in INTERFACES.items():
        node = xml_root.find(element)
        assert node is not None, f"{element} is declared"
        flags = {k: v for k, v in node.attrib.items() if k != "modelIdentifier"}
        assert flags, element
        yield element, column, flags


def check_capability_rows(rows, xml_root, where):
    by_flag = {row[0]: row for row in rows}
    for element, column, flags in declared_flags(xml_root):
        for flag, value in flags.items():
            assert flag in by_flag, f"{where} does not show {element} {flag}"
            assert by_flag[flag][column] == value, f"{where}: {element} {flag}"


def test_html_shows_every_capability_flag_with_its_value(xml_root, html_tables):
    check_capability_rows(html_tables.tables["capabilities"], xml_root, "documentation/index.html")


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


def test_interface_md_shows_every_capability_flag_with_its_value(xml_root):
    rows = [row for row in markdown_rows(INTERFACE_MD.read_text()) if len(row) == 4]
    check_capability_rows(rows, xml_root, "docs/interface.md")


def test_interface_md_lists_every_variable_as_the_fmu_declares_it(xml_root):
    """Name, causality, variability, type, value reference, unit, display unit,
    start and description, all as modelDescription.xml writes them."""
    rows = {row[0]: row for row in markdown_rows(INTERFACE_MD.read_text()) if len(row) == 10}
    for v in xml_root.find("ModelVariables").findall("ScalarVariable"):
        name = v.get("name")
        assert name in rows, f"docs/interface.md does not list {name}"
        kind = v[0]
        expected = [name, v.get("causality", "local"), v.get("variability", "continuous"), kind.tag,
                    v.get("valueReference"), kind.get("unit", ""), kind.get("displayUnit", ""),
                    kind.get("start", "")]
        assert rows[name][:8] == expected, name
        assert rows[name][9] == v.get("description"), name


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
