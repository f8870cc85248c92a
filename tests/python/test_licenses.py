"""The licenses every FMU archive carries in documentation/licenses/ (FMI 3.0
section 2.5, "Directory Licenses"; the same folder in the FMI 2.0 archives):
license.txt, the entry point, with the project's MIT license, and
THIRD-PARTY-NOTICES.txt with a notice, holding the license's text, of every
crate the archive's binaries link and of the Rust standard library.

The expected crates do not come from the xtask's code (which walks `cargo
metadata`'s resolve graph) but from `cargo tree`, for each platform the
archive has a binary for: its normal dependencies (`-e normal`; no dev- or
build-dependencies), without proc-macros and what only they use
(`no-proc-macro`: they run inside the compiler and are not linked, and the
notices leave them out), without the workspace's own crates (the project's
license covers them)."""

import functools
import pathlib
import re
import subprocess
import zipfile

import pytest

from conftest import ROOT

NAMES = ["Hexacopter", "HexacopterController", "Wind", "HexacopterEstimator", "Battery"]
# Each FMU's cargo package.
PACKAGES = {"Hexacopter": "hexacopter", "HexacopterController": "hexacopter-controller-fmu", "Wind": "wind-fmu",
            "HexacopterEstimator": "hexacopter-estimator-fmu", "Battery": "battery-fmu"}
# The Rust target of each binaries folder, FMI 2.0's names and FMI 3.0's platform tuples.
TRIPLES = {
    "linux64": "x86_64-unknown-linux-gnu", "x86_64-linux": "x86_64-unknown-linux-gnu",
    "win64": "x86_64-pc-windows-gnu", "x86_64-windows": "x86_64-pc-windows-gnu",
    "aarch64-linux": "aarch64-unknown-linux-gnu",
    "darwin64": "x86_64-apple-darwin", "x86_64-darwin": "x86_64-apple-darwin",
    "aarch64-darwin": "aarch64-apple-darwin",
}
FOLDER = "documentation/licenses"
STD = "Rust standard library"
EVERY = "every platform of this FMU"
# A phrase of each license's full text, found in no mere mention of its name.
PHRASES = {
    "MIT": "permission is hereby granted, free of charge, to any person",
    "Apache-2.0": "terms and conditions for use, reproduction, and distribution",
    "Zlib": "altered source versions must be plainly marked as such",
    "Unlicense": "this is free and unencumbered software released into the public domain",
    "Unicode-3.0": "unicode license v3",
}
RULE = "=" * 80
ARCHIVES = [(where, version, name) for where in ("fmu", "dist") for version in ("fmi2", "fmi3") for name in NAMES]


def normalized(text):
    return " ".join(text.split()).lower()


@functools.cache
def cargo_tree(package, triple):
    """{(name, version): license} of the third-party crates `package` links on `triple`, by `cargo tree`."""
    lines = subprocess.run(
        ["cargo", "tree", "-e", "normal,no-proc-macro", "--prefix", "none", "-p", package, "--target", triple,
         "--format", "{p}\t{l}"], cwd=ROOT, check=True, capture_output=True, text=True).stdout.splitlines()
    crates = {}
    for line in lines:
        spec, _, license = line.removesuffix(" (*)").partition("\t")
        name, version, *source = spec.split(" ")
        if source and source[0].startswith("(/"):
            continue  # a crate of the workspace
        crates[(name, version.removeprefix("v"))] = license.removesuffix(" (*)")
    return crates


@pytest.fixture(scope="session")
def folders(fmu_path, fmi3_dir, request):
    """The folders of the archives: {("fmu" | "dist", "fmi2" | "fmi3"): folder}."""
    dist = pathlib.Path(request.config.getoption("--dist-dir"))
    return {("fmu", "fmi2"): pathlib.Path(fmu_path).parent, ("fmu", "fmi3"): fmi3_dir,
            ("dist", "fmi2"): dist, ("dist", "fmi3"): dist / "fmi3"}


def read(folders, where, version, name):
    """The triples of the archive's binaries and its licenses folder's files {name: text}."""
    path = folders[(where, version)] / f"{name}.fmu"
    assert path.exists(), f"{path} missing: run `cargo xtask {where}`"
    with zipfile.ZipFile(path) as z:
        triples = sorted({TRIPLES[n.split("/")[1]] for n in z.namelist() if n.startswith("binaries/")})
        files = {n.removeprefix(FOLDER + "/"): z.read(n).decode() for n in z.namelist() if n.startswith(FOLDER + "/")}
    return triples, files


def sections(notices):
    """{title: text} of the notices' parts, each between a title's two rules."""
    parts = re.split(rf"^{RULE}\n(.+)\n{RULE}\n", notices, flags=re.M)
    return dict(zip(parts[1::2], parts[2::2]))


def field(section, key):
    match = re.search(rf"^{key}:\s+(.*)$", section, flags=re.M)
    assert match, f"no {key}: line"
    return match.group(1)


@pytest.mark.parametrize("where, version, name", ARCHIVES, ids=["-".join(a) for a in ARCHIVES])
def test_the_archive_carries_the_project_license_and_a_notice_of_every_linked_crate(folders, where, version, name):
    triples, files = read(folders, where, version, name)
    assert triples, "no binaries"
    # The entry point FMI 3.0 names, and the notices; nothing else.
    assert set(files) == {"license.txt", "THIRD-PARTY-NOTICES.txt"}
    project = (ROOT / "LICENSE").read_text()
    assert "MIT License" in project and "Copyright (c) 2026 The hexacopter FMU developers" in project
    assert project in files["license.txt"] and "THIRD-PARTY-NOTICES.txt" in files["license.txt"]

    notices = files["THIRD-PARTY-NOTICES.txt"]
    listed = re.search(r"Platforms of this FMU's binaries:\n((?:  .*\n)+)", notices).group(1).split()
    assert sorted(listed) == triples
    expected = {}  # (name, version): (license, triples)
    for triple in triples:
        for crate, license in cargo_tree(PACKAGES[name], triple).items():
            expected.setdefault(crate, (license, []))[1].append(triple)
    parts = sections(notices)
    assert set(parts) == {f"{n} {v}" for n, v in expected} | {STD}, "the notices list other crates than cargo tree"
    assert {"nalgebra", "num-dual", "serde", "postcard"} & {n for n, _ in expected}, "cargo tree lists no crate"
    for (crate, crate_version), (license, on) in expected.items():
        part = parts[f"{crate} {crate_version}"]
        assert field(part, "License") == license, crate
        linked_on = field(part, "Linked on")
        assert (triples if linked_on == EVERY else sorted(linked_on.split(", "))) == sorted(on), crate
    assert field(parts[STD], "License") == "MIT OR Apache-2.0" and field(parts[STD], "Linked on") == EVERY
    # Every part holds the text of each license of its expression, not just its name.
    for title, part in parts.items():
        ids = set(re.split(r"[\s()/]+|\bOR\b|\bAND\b", field(part, "License"))) - {""}
        assert ids <= set(PHRASES), f"{title}: {ids - set(PHRASES)}: add a phrase of its text to PHRASES"
        text = normalized(part)
        for license_id in ids:
            assert PHRASES[license_id] in text, f"{title}: no text of {license_id}"


@pytest.mark.parametrize("where", ["fmu", "dist"])
@pytest.mark.parametrize("name", NAMES)
def test_the_fmi2_and_fmi3_archives_carry_the_same_licenses(folders, where, name):
    assert read(folders, where, "fmi2", name) == read(folders, where, "fmi3", name)


def test_proc_macros_are_named_as_not_linked(folders):
    """serde_derive, a proc-macro of the hexacopter's dependencies, is not
    linked: no notice, but named in the header as left out."""
    _, files = read(folders, "fmu", "fmi2", "Hexacopter")
    notices = files["THIRD-PARTY-NOTICES.txt"]
    header = notices.split(RULE)[0]
    assert re.search(r"\bserde_derive \d", header) and not any(t.startswith("serde_derive ") for t in sections(notices))
