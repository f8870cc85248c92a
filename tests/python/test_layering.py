"""Every import points down (docs/architecture of the crates, as the Reference
FMUs lay out theirs): within each crate no two top-level modules import each
other, and the version-neutral FMI glue (core/src/fmi) names neither C layer
(core/src/fmi2, core/src/fmi3). Read from the sources: each file's `crate::x`
paths (and a top-level file's `super::x`), test-only code left out."""

import pathlib
import re

import pytest

from conftest import ROOT

CRATES = ["core/src", "modelDescription/src", "xtask/src"]


def production_text(path):
    """The file's text without its `#[cfg(test)] mod tests { ... }` (by
    convention the last item of a file); none of a test-only file."""
    if path.name.endswith("_tests.rs"):
        return ""
    return re.split(r"#\[cfg\(test\)\]\s*mod tests", path.read_text())[0]


def imports(src):
    """Top-level module -> the other top-level modules of its crate it names."""
    edges = {}
    for path in sorted(src.rglob("*.rs")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts[-1] == "mod":
            parts = parts[:-1]
        if parts in ([], ["lib"], ["main"]):
            continue
        top, text = parts[0], production_text(path)
        named = set(re.findall(r"crate::([a-z_0-9]+)", text))
        if len(parts) == 1:
            named |= set(re.findall(r"super::([a-z_0-9]+)", text))
        edges.setdefault(top, set()).update(named - {top})
    return edges


@pytest.mark.parametrize("crate", CRATES)
def test_no_two_modules_import_each_other(crate):
    edges = imports(ROOT / crate)
    both_ways = sorted({tuple(sorted((a, b))) for a, bs in edges.items() for b in bs if a in edges.get(b, ())})
    assert both_ways == [], f"{crate}: modules importing each other: {both_ways}"


def test_the_version_neutral_glue_names_neither_c_layer():
    for path in sorted((ROOT / "core/src/fmi").rglob("*.rs")):
        text = production_text(path)
        named = sorted(set(re.findall(r"crate::(fmi[23])\b", text)))
        assert named == [], f"{path.relative_to(ROOT)} imports {named}"


def test_the_check_sees_an_import_circle(tmp_path):
    """The reading above finds what it looks for."""
    (tmp_path / "a.rs").write_text("use crate::b::thing;\n")
    (tmp_path / "b").mkdir()
    (tmp_path / "b" / "mod.rs").write_text("mod inner;\n")
    (tmp_path / "b" / "inner.rs").write_text("fn f() { crate::a::g() }\n#[cfg(test)]\nmod tests { use crate::c; }\n")
    assert imports(tmp_path) == {"a": {"b"}, "b": {"a"}}
