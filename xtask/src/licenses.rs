//! The `documentation/licenses/` folder of every FMU archive: the project's
//! MIT license and the notices of everything its binaries statically link.
//!
//! A binary of an FMU is a Rust `cdylib`: it contains the code of every crate
//! it depends on and of the Rust standard library, whose licenses (MIT,
//! Apache-2.0, Zlib, ...) ask that their text and copyright notices go with
//! it. FMI 3.0 (section 2.5, "Directory Licenses") gives them this folder,
//! with `license.txt` as its entry point; the FMI 2.0 archives carry the same
//! folder.
//!
//! The list of crates is not kept by hand: it is read, for every platform the
//! archive carries a binary for, from `cargo metadata --filter-platform`
//! (cargo's own view of `Cargo.lock`), walked from the FMU's package through
//! its normal dependencies. Not walked: dev-dependencies and
//! build-dependencies (neither is linked into the library), and proc-macro
//! crates with what only they depend on (they run inside the compiler; none
//! of their code is in the binary; the notices name them as not linked).
//! Each crate's license texts are its own files (`LICENSE-MIT`, `COPYING`,
//! ...); a license of its SPDX expression that none of them holds is given by
//! its standard text from `xtask/licenses/`, and packaging fails if that has
//! none either. tests/python/test_licenses.py checks the list against `cargo
//! tree`.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::platforms::Platform;
use crate::root;

/// The folder of the licenses in an archive.
const FOLDER: &str = "documentation/licenses";

/// The project's license (the repository's `LICENSE`).
const PROJECT_LICENSE: &str = include_str!("../../LICENSE");

/// The standard texts of the licenses, by SPDX identifier, for a crate that
/// ships no text of one of its licenses (and for the standard library, whose
/// sources carry none): the SPDX texts, as the Rust toolchain ships them in
/// `share/doc/rust/licenses/`. The MIT text's copyright line is a template,
/// filled in with the crate's authors.
const STANDARD_TEXTS: [(&str, &str); 2] = [
    ("MIT", include_str!("../licenses/MIT.txt")),
    ("Apache-2.0", include_str!("../licenses/Apache-2.0.txt")),
];

/// The copyright line of the MIT template in [`STANDARD_TEXTS`].
const MIT_TEMPLATE_COPYRIGHT: &str = "Copyright (c) <year> <copyright holders>";

/// A phrase of the full text of each license that is likely to occur in a
/// crate's license files: a file holding it holds that license's text
/// (compared in lower case, with runs of white space as one space). A
/// license not in this table is taken to be in a file whose name carries its
/// identifier (`LICENSE-BSD-3-Clause`).
const PHRASES: [(&str, &str); 7] = [
    (
        "MIT",
        "permission is hereby granted, free of charge, to any person",
    ),
    (
        "Apache-2.0",
        "terms and conditions for use, reproduction, and distribution",
    ),
    ("Zlib", "altered source versions must be plainly marked as such"),
    (
        "Unlicense",
        "this is free and unencumbered software released into the public domain",
    ),
    ("Unicode-3.0", "unicode license v3"),
    ("BSL-1.0", "boost software license - version 1.0"),
    (
        "ISC",
        "permission to use, copy, modify, and/or distribute this software for any purpose",
    ),
];

/// The files of `documentation/licenses/` (path in the archive, bytes) of the
/// archive of `package` with binaries for `platforms`: `license.txt`, the
/// entry point, with the project's license, and `THIRD-PARTY-NOTICES.txt`.
/// The same bytes for the FMI 2.0 and the FMI 3.0 archive.
pub fn files(package: &str, platforms: &[&Platform]) -> Result<Vec<(String, Vec<u8>)>, String> {
    let mut linked = Linked::default();
    for platform in platforms {
        let graph = Graph::parse(&metadata(platform.triple)?)?;
        linked.add(&graph, package, platform.triple)?;
    }
    Ok(vec![
        (
            format!("{FOLDER}/license.txt"),
            entry_point(package, &linked).into_bytes(),
        ),
        (
            format!("{FOLDER}/THIRD-PARTY-NOTICES.txt"),
            notices(package, &linked, platforms)?.into_bytes(),
        ),
    ])
}

/// `cargo metadata` of the workspace, its dependency graph restricted to the
/// dependencies that apply to the platform `triple`.
fn metadata(triple: &str) -> Result<Value, String> {
    let mut command = crate::cargo();
    command
        .args(["metadata", "--format-version", "1", "--filter-platform", triple])
        .current_dir(root());
    let out = command.output().map_err(|e| format!("{command:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{command:?} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    serde_json::from_slice(&out.stdout).map_err(|e| format!("{command:?}: {e}"))
}

/// A package as the notices name it.
#[derive(Debug, Clone)]
struct Package {
    name: String,
    version: String,
    /// Its SPDX license expression.
    license: Option<String>,
    /// Its manifest's `license-file`, relative to its folder.
    license_file: Option<String>,
    authors: Vec<String>,
    repository: Option<String>,
    /// The folder of its sources (of its `Cargo.toml`).
    dir: PathBuf,
}

/// One platform's dependency graph: its packages, which are proc-macros or
/// the workspace's own, and the normal dependencies that cargo compiles.
#[derive(Debug, Default)]
struct Graph {
    packages: BTreeMap<String, Package>,
    proc_macros: BTreeSet<String>,
    workspace: BTreeSet<String>,
    /// From a package's id to the ids of its normal dependencies that its
    /// features enable.
    normal: BTreeMap<String, Vec<String>>,
}

fn str_of<'a>(value: &'a Value, key: &str) -> Option<&'a str> {
    value.get(key).and_then(Value::as_str)
}

fn array<'a>(value: &'a Value, key: &str) -> &'a [Value] {
    value
        .get(key)
        .and_then(Value::as_array)
        .map_or(&[], Vec::as_slice)
}

impl Graph {
    /// The graph of `cargo metadata`'s output.
    fn parse(metadata: &Value) -> Result<Graph, String> {
        let mut graph = Graph::default();
        let mut manifests = BTreeMap::new();
        for package in array(metadata, "packages") {
            let id = str_of(package, "id").ok_or("cargo metadata: a package without an id")?;
            let manifest = PathBuf::from(str_of(package, "manifest_path").unwrap_or_default());
            let is_proc_macro = array(package, "targets")
                .iter()
                .any(|t| array(t, "kind").iter().any(|k| k == "proc-macro"));
            if is_proc_macro {
                graph.proc_macros.insert(id.to_string());
            }
            graph.packages.insert(
                id.to_string(),
                Package {
                    name: str_of(package, "name").unwrap_or_default().to_string(),
                    version: str_of(package, "version").unwrap_or_default().to_string(),
                    license: str_of(package, "license").map(str::to_string),
                    license_file: str_of(package, "license_file").map(str::to_string),
                    authors: array(package, "authors")
                        .iter()
                        .filter_map(Value::as_str)
                        .map(str::to_string)
                        .collect(),
                    repository: str_of(package, "repository").map(str::to_string),
                    dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
                },
            );
            manifests.insert(id.to_string(), package);
        }
        for member in array(metadata, "workspace_members")
            .iter()
            .filter_map(Value::as_str)
        {
            graph.workspace.insert(member.to_string());
        }
        let nodes = metadata
            .get("resolve")
            .map(|r| array(r, "nodes"))
            .ok_or("cargo metadata: no resolve graph")?;
        for node in nodes {
            let id = str_of(node, "id").ok_or("cargo metadata: a node without an id")?;
            let manifest = manifests
                .get(id)
                .ok_or_else(|| format!("cargo metadata: no package {id}"))?;
            let features: Vec<&str> = array(node, "features").iter().filter_map(Value::as_str).collect();
            let mut deps = Vec::new();
            for dep in array(node, "deps") {
                let Some(dep_id) = str_of(dep, "pkg") else {
                    continue;
                };
                let dep_name = graph.packages.get(dep_id).map_or("", |p| p.name.as_str());
                if compiled_normal_dependency(manifest, &features, dep_name, dep) {
                    deps.push(dep_id.to_string());
                }
            }
            graph.normal.insert(id.to_string(), deps);
        }
        Ok(graph)
    }

    /// The id of the workspace package named `name`.
    fn workspace_package(&self, name: &str) -> Result<&str, String> {
        self.workspace
            .iter()
            .find(|id| self.packages[*id].name == name)
            .map(String::as_str)
            .ok_or_else(|| format!("cargo metadata: no workspace package {name}"))
    }

    /// Every package reached from `root` through normal dependencies, the
    /// root too; through proc-macros as well if `through_proc_macros`, else
    /// without them.
    fn reach(&self, root: &str, through_proc_macros: bool) -> BTreeSet<String> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![root.to_string()];
        while let Some(id) = stack.pop() {
            if (!through_proc_macros && self.proc_macros.contains(&id)) || !seen.insert(id.clone()) {
                continue;
            }
            stack.extend(self.normal.get(&id).into_iter().flatten().cloned());
        }
        seen
    }
}

/// Whether the edge `dep` of the resolve graph, from the package `manifest`
/// (its entry of `cargo metadata`'s packages) with the features `features`
/// enabled, to the package named `dep_name`, is a normal dependency that
/// cargo compiles. The resolve graph also holds the optional dependencies
/// that a feature names only weakly (`"std" = ["num-bigint?/std"]`, which
/// does not enable `num-bigint`): an optional dependency counts only if an
/// enabled feature enables it (`dep:name`, or `name/feature`; the implicit
/// feature of an optional dependency is `name = ["dep:name"]`).
fn compiled_normal_dependency(manifest: &Value, features: &[&str], dep_name: &str, dep: &Value) -> bool {
    let normal = array(dep, "dep_kinds")
        .iter()
        .any(|k| k.get("kind").is_some_and(Value::is_null));
    if !normal {
        return false;
    }
    // The declarations of this dependency (a renamed one is named in the
    // edge by its new name, `-` written `_`).
    let edge_name = str_of(dep, "name").unwrap_or_default();
    let declared: Vec<&Value> = array(manifest, "dependencies")
        .iter()
        .filter(|d| str_of(d, "name") == Some(dep_name) && d.get("kind").is_some_and(Value::is_null))
        .filter(|d| str_of(d, "rename").map_or(true, |r| r.replace('-', "_") == edge_name))
        .collect();
    if declared.is_empty()
        || declared
            .iter()
            .any(|d| d.get("optional") != Some(&Value::Bool(true)))
    {
        return true;
    }
    let table = manifest.get("features");
    declared.iter().any(|d| {
        let key = str_of(d, "rename").or(str_of(d, "name")).unwrap_or_default();
        features.iter().any(|feature| {
            table
                .map(|t| array(t, feature))
                .unwrap_or_default()
                .iter()
                .filter_map(Value::as_str)
                .any(|value| value == format!("dep:{key}") || value.starts_with(&format!("{key}/")))
        })
    })
}

/// What an FMU's binaries link, gathered over its platforms.
#[derive(Debug, Default)]
struct Linked {
    /// The third-party crates, by id, with the platforms that link each one.
    crates: BTreeMap<String, (Package, Vec<String>)>,
    /// The workspace's own crates (the project's license covers them).
    own: BTreeMap<String, Package>,
    /// The proc-macros and what only they use: compiled, not linked.
    compile_time: BTreeMap<String, Package>,
}

impl Linked {
    /// Adds what the binary of `package` for `triple` links, by `graph`.
    fn add(&mut self, graph: &Graph, package: &str, triple: &str) -> Result<(), String> {
        let root = graph.workspace_package(package)?;
        let linked = graph.reach(root, false);
        for id in &linked {
            let package = graph.packages[id].clone();
            if graph.workspace.contains(id) {
                self.own.insert(id.clone(), package);
            } else {
                let entry = self
                    .crates
                    .entry(id.clone())
                    .or_insert_with(|| (package, Vec::new()));
                entry.1.push(triple.to_string());
            }
        }
        for id in graph.reach(root, true).difference(&linked) {
            self.compile_time.insert(id.clone(), graph.packages[id].clone());
        }
        Ok(())
    }

    /// The third-party crates, sorted by name and version.
    fn sorted(&self) -> Vec<&(Package, Vec<String>)> {
        let mut crates: Vec<_> = self.crates.values().collect();
        crates.sort_by(|a, b| (&a.0.name, &a.0.version).cmp(&(&b.0.name, &b.0.version)));
        crates
    }
}

fn name_version(package: &Package) -> String {
    format!("{} {}", package.name, package.version)
}

/// `license.txt`: what the folder holds, and the project's license.
fn entry_point(package: &str, linked: &Linked) -> String {
    let mut own: Vec<String> = linked.own.values().map(name_version).collect();
    own.sort();
    format!(
        "Licenses of this FMU\n\
         ====================\n\
         \n\
         This FMU (its model description, its documentation and its binaries) is\n\
         the work of the hexacopter FMU developers, licensed under the MIT license\n\
         below. Its binaries are built from the Rust package `{package}` and the\n\
         project's crates it depends on:\n\
         \n  {}\n\
         \n\
         They also statically link the Rust standard library and third-party\n\
         crates, each under its own license: THIRD-PARTY-NOTICES.txt in this\n\
         folder names each one with the text of its license.\n\
         \n\
         {RULE}\n\
         \n\
         {PROJECT_LICENSE}",
        own.join("\n  ")
    )
}

/// `items`, comma-separated, in lines of at most 80 characters indented by two.
fn wrapped(items: Vec<String>) -> String {
    let mut lines = vec![String::from(" ")];
    for (i, item) in items.iter().enumerate() {
        let item = if i + 1 < items.len() {
            format!("{item},")
        } else {
            item.clone()
        };
        let line = lines.last_mut().expect("one line at least");
        if line.len() + 1 + item.len() > 80 && line.len() > 2 {
            lines.push(format!("  {item}"));
        } else {
            line.push(' ');
            line.push_str(&item);
        }
    }
    lines.join("\n")
}

/// The standard library's name in the notices.
const STD: &str = "Rust standard library";

/// A line between the parts of the files.
const RULE: &str = "================================================================================";

/// `THIRD-PARTY-NOTICES.txt`: the Rust standard library, then every linked
/// crate with its license's texts.
fn notices(package: &str, linked: &Linked, platforms: &[&Platform]) -> Result<String, String> {
    let all: Vec<String> = platforms.iter().map(|p| p.triple.to_string()).collect();
    let on = |triples: &[String]| {
        if *triples == all[..] {
            "every platform of this FMU".to_string()
        } else {
            triples.join(", ")
        }
    };
    let crates = linked.sorted();
    let mut out = format!(
        "Third-party notices\n\
         ===================\n\
         \n\
         The binaries of this FMU, built from the Rust package `{package}` (MIT:\n\
         license.txt), statically link the Rust standard library and the crates\n\
         below. Each is listed with its license (an SPDX expression), its authors\n\
         and the texts of its licenses: the crate's own license files, and the\n\
         standard text of a license it ships no file of.\n\
         \n\
         Platforms of this FMU's binaries:\n  {}\n\
         \n\
         Generated by `cargo xtask` from `cargo metadata --filter-platform` for each\n\
         platform: the normal dependencies of `{package}`, transitively. Not\n\
         linked, so not listed: dev- and build-dependencies, and the proc-macro\n\
         crates, which run inside the compiler, with the crates only they use:\n{}\n\
         \n\
         Contents:\n",
        all.join("\n  "),
        wrapped(linked.compile_time.values().map(name_version).collect()),
    );
    let width = crates
        .iter()
        .map(|(p, _)| name_version(p).len())
        .max()
        .unwrap_or(0)
        .max(STD.len());
    out.push_str(&format!("  {STD:<width$}  MIT OR Apache-2.0\n"));
    for (package, triples) in &crates {
        out.push_str(&format!(
            "  {:<width$}  {}{}\n",
            name_version(package),
            package.license.as_deref().unwrap_or("(see its license file)"),
            if *triples == all {
                String::new()
            } else {
                format!("  (only on {})", triples.join(", "))
            }
        ));
    }
    out.push_str(&section(&standard_library(), &on(&all))?);
    for (package, triples) in crates {
        out.push_str(&section(package, &on(triples))?);
    }
    Ok(out)
}

/// The Rust standard library as a package of the notices: its license and
/// authors, and its sources' folder if the toolchain has one (for license
/// files; the sources of rust-src and of Debian's rust-web-src ship none, so
/// that the standard texts are used).
fn standard_library() -> Package {
    let sysroot = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let sources = sysroot
        .map(|s| s.join("lib/rustlib/src/rust"))
        .into_iter()
        .chain([PathBuf::from("/usr/lib/rustlib/src/rust")])
        .find(|dir| dir.join("LICENSE-MIT").is_file() && dir.join("LICENSE-APACHE").is_file());
    Package {
        name: STD.into(),
        version: String::new(),
        license: Some("MIT OR Apache-2.0".into()),
        license_file: None,
        authors: vec!["The Rust Project Developers".into()],
        repository: Some("https://github.com/rust-lang/rust".into()),
        dir: sources.unwrap_or_default(),
    }
}

/// One package's part of the notices: its header and its license texts.
fn section(package: &Package, linked_on: &str) -> Result<String, String> {
    let title = name_version(package);
    let (files, standard) = texts(package)?;
    let mut out = format!("\n{RULE}\n{}\n{RULE}\n", title.trim_end());
    let mut field = |key: &str, value: &str| out.push_str(&format!("{key:<12}{value}\n"));
    field(
        "License:",
        package.license.as_deref().unwrap_or("(see its license file)"),
    );
    if !package.authors.is_empty() {
        field("Authors:", &package.authors.join(", "));
    }
    if let Some(repository) = &package.repository {
        field("Repository:", repository);
    }
    field("Linked on:", linked_on);
    let mut listed: Vec<String> = files
        .iter()
        .map(|(name, _)| format!("{name} (the crate's file)"))
        .collect();
    listed.extend(standard.iter().map(|(id, _)| format!("{id} (standard text)")));
    field("Texts:", &listed.join(", "));
    if files.is_empty() {
        out.push_str("\nIt ships no license file: the standard texts of its licenses follow.\n");
    }
    for (name, text) in &files {
        out.push_str(&format!("\n--- {name} ---\n\n{}\n", text.trim_end()));
    }
    for (id, text) in &standard {
        out.push_str(&format!(
            "\n--- {id}: the standard text (none of its license files holds it) ---\n\n{}\n",
            text.trim_end()
        ));
    }
    Ok(out)
}

/// A package's license files (name, text) and the standard texts (SPDX
/// identifier, text) added to them.
type Texts = (Vec<(String, String)>, Vec<(String, String)>);

/// The license texts of `package`: its license files, and the standard text
/// of each license of its expression that none of them holds. An error if a
/// license has neither: a notice without its license's text would not do
/// what the license asks.
fn texts(package: &Package) -> Result<Texts, String> {
    let files = license_files(package)?;
    let ids = spdx_ids(package.license.as_deref().unwrap_or_default());
    if ids.is_empty() && files.is_empty() {
        return Err(format!(
            "{}: no license in its manifest and no license file in {}",
            name_version(package),
            package.dir.display()
        ));
    }
    let mut standard = Vec::new();
    for id in ids {
        if files.iter().any(|(name, text)| holds(id, name, text)) {
            continue;
        }
        let Some((_, text)) = STANDARD_TEXTS.iter().find(|(known, _)| *known == id) else {
            return Err(format!(
                "{}: its license {id} is in none of its files ({}) and has no standard text in \
                 xtask/licenses/: add {id}.txt there",
                name_version(package),
                if files.is_empty() {
                    "it has none".to_string()
                } else {
                    files
                        .iter()
                        .map(|(n, _)| n.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            ));
        };
        let holders = if package.authors.is_empty() {
            format!("the {} developers", package.name)
        } else {
            package.authors.join(", ")
        };
        let text = text.replace(MIT_TEMPLATE_COPYRIGHT, &format!("Copyright (c) {holders}"));
        standard.push((id.to_string(), text));
    }
    Ok((files, standard))
}

/// The license files of a package, sorted by name: the files of its folder
/// named like one (LICENSE*, LICENCE*, COPYING*, COPYRIGHT*, UNLICENSE*,
/// NOTICE*: Apache-2.0 asks for a NOTICE file to be passed on too), and its
/// manifest's `license-file`.
fn license_files(package: &Package) -> Result<Vec<(String, String)>, String> {
    const PREFIXES: [&str; 6] = [
        "LICENSE",
        "LICENCE",
        "COPYING",
        "COPYRIGHT",
        "UNLICENSE",
        "NOTICE",
    ];
    let mut names = BTreeSet::new();
    if let Ok(entries) = std::fs::read_dir(&package.dir) {
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            let upper = name.to_uppercase();
            if entry.path().is_file() && PREFIXES.iter().any(|p| upper.starts_with(p)) {
                names.insert(name);
            }
        }
    }
    if let Some(file) = &package.license_file {
        names.insert(file.clone());
    }
    names
        .into_iter()
        .map(|name| {
            let path = package.dir.join(&name);
            let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            Ok((name, String::from_utf8_lossy(&bytes).replace("\r\n", "\n")))
        })
        .collect()
}

/// The license identifiers of an SPDX expression (`MIT OR Apache-2.0`, the
/// old `MIT/Apache-2.0`, `(MIT OR Apache-2.0) AND Unicode-3.0`), without the
/// exceptions of `WITH` (their text belongs to the license's) or `+`.
fn spdx_ids(expression: &str) -> Vec<&str> {
    let mut ids = Vec::new();
    let mut after_with = false;
    for token in expression.split(|c: char| c.is_whitespace() || "()/".contains(c)) {
        match token {
            "" | "OR" | "AND" => {}
            "WITH" => after_with = true,
            _ if after_with => after_with = false,
            id => {
                let id = id.trim_end_matches('+');
                if !ids.contains(&id) {
                    ids.push(id);
                }
            }
        }
    }
    ids
}

/// Whether the license file `name` holds the text of the license `id`.
fn holds(id: &str, name: &str, text: &str) -> bool {
    let normalize = |s: &str| s.split_whitespace().collect::<Vec<_>>().join(" ").to_lowercase();
    match PHRASES.iter().find(|(known, _)| *known == id) {
        Some((_, phrase)) => normalize(text).contains(phrase),
        None => name.to_lowercase().contains(&id.to_lowercase()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn spdx_expressions_give_their_license_identifiers() {
        assert_eq!(spdx_ids("MIT OR Apache-2.0"), ["MIT", "Apache-2.0"]);
        assert_eq!(spdx_ids("MIT/Apache-2.0"), ["MIT", "Apache-2.0"]);
        assert_eq!(
            spdx_ids("(MIT OR Apache-2.0) AND Unicode-3.0"),
            ["MIT", "Apache-2.0", "Unicode-3.0"]
        );
        assert_eq!(
            spdx_ids("Apache-2.0 WITH LLVM-exception OR MIT"),
            ["Apache-2.0", "MIT"]
        );
        assert_eq!(spdx_ids("GPL-2.0+"), ["GPL-2.0"]);
    }

    #[test]
    fn long_lists_wrap_at_80_columns() {
        let items: Vec<String> = (0..30).map(|i| format!("crate-{i} 1.0.{i}")).collect();
        let text = wrapped(items.clone());
        assert!(
            text.lines().all(|l| l.len() <= 80 && l.starts_with("  crate-")),
            "{text}"
        );
        assert_eq!(
            text.split_whitespace().collect::<Vec<_>>().join(" "),
            items.join(", ")
        );
    }

    #[test]
    fn the_standard_texts_are_the_licenses_they_name() {
        for (id, text) in STANDARD_TEXTS {
            assert!(holds(id, "", text), "{id}");
        }
        assert!(STANDARD_TEXTS[0].1.contains(MIT_TEMPLATE_COPYRIGHT));
    }

    /// A package of `cargo metadata`'s output.
    fn package(name: &str, kind: &str, dependencies: Value, features: Value) -> Value {
        json!({"id": name, "name": name, "version": "1.0.0", "license": "MIT",
               "manifest_path": format!("/nowhere/{name}/Cargo.toml"),
               "targets": [{"kind": [kind]}], "dependencies": dependencies, "features": features})
    }

    fn edge(name: &str, kind: Option<&str>) -> Value {
        json!({"name": name.replace('-', "_"), "pkg": name, "dep_kinds": [{"kind": kind, "target": null}]})
    }

    /// A graph of every kind of edge: `fmu` depends on `a`, on the proc-macro
    /// `derive` (which uses `syntax`), and for its tests on `dev`; `a` has
    /// the optional dependencies `weak`, named only weakly by its enabled
    /// feature `std`, and `strong`, enabled by it.
    fn graph() -> Graph {
        let normal = |name: &str| json!({"name": name, "kind": null, "optional": false, "rename": null});
        let optional = |name: &str| json!({"name": name, "kind": null, "optional": true, "rename": null});
        let metadata = json!({
            "packages": [
                package("fmu", "cdylib",
                        json!([normal("a"), normal("derive"), {"name": "dev", "kind": "dev"}]), json!({})),
                package("a", "lib", json!([optional("weak"), optional("strong")]),
                        json!({"std": ["weak?/std", "strong/std"], "weak": ["dep:weak"],
                               "strong": ["dep:strong"]})),
                package("weak", "lib", json!([]), json!({})),
                package("strong", "lib", json!([]), json!({})),
                package("derive", "proc-macro", json!([normal("syntax")]), json!({})),
                package("syntax", "lib", json!([]), json!({})),
                package("dev", "lib", json!([]), json!({})),
            ],
            "workspace_members": ["fmu"],
            "resolve": {"nodes": [
                {"id": "fmu", "features": [],
                 "deps": [edge("a", None), edge("derive", None), edge("dev", Some("dev"))]},
                {"id": "a", "features": ["std"], "deps": [edge("weak", None), edge("strong", None)]},
                {"id": "weak", "features": [], "deps": []},
                {"id": "strong", "features": [], "deps": []},
                {"id": "derive", "features": [], "deps": [edge("syntax", None)]},
                {"id": "syntax", "features": [], "deps": []},
                {"id": "dev", "features": [], "deps": []},
            ]},
        });
        Graph::parse(&metadata).unwrap()
    }

    #[test]
    fn only_normal_dependencies_that_features_enable_are_linked() {
        let mut linked = Linked::default();
        linked.add(&graph(), "fmu", "x86_64-unknown-linux-gnu").unwrap();
        let names = |m: Vec<&Package>| m.into_iter().map(|p| p.name.clone()).collect::<Vec<_>>();
        assert_eq!(
            names(linked.sorted().into_iter().map(|(p, _)| p).collect()),
            ["a", "strong"]
        );
        assert_eq!(
            names(linked.compile_time.values().collect()),
            ["derive", "syntax"]
        );
        assert_eq!(names(linked.own.values().collect()), ["fmu"]);
    }

    #[test]
    fn a_license_without_a_file_takes_its_standard_text_or_fails() {
        let dir = std::env::temp_dir().join(format!("xtask-licenses-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("LICENSE-ZLIB.md"),
            "This software is provided 'as-is' ... 2. Altered source versions must be plainly\n\
             marked as such, and must not be misrepresented as being the original software.",
        )
        .unwrap();
        let mut package = Package {
            name: "wide".into(),
            version: "1.0.0".into(),
            license: Some("Zlib OR Apache-2.0 OR MIT".into()),
            license_file: None,
            authors: vec!["Lokathor".into()],
            repository: None,
            dir: dir.clone(),
        };
        let (files, standard) = texts(&package).unwrap();
        assert_eq!(
            files.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
            ["LICENSE-ZLIB.md"]
        );
        assert_eq!(
            standard.iter().map(|(i, _)| i.as_str()).collect::<Vec<_>>(),
            ["Apache-2.0", "MIT"]
        );
        assert!(standard[1].1.contains("Copyright (c) Lokathor\n"));
        package.license = Some("Zlib OR GPL-3.0".into());
        let error = texts(&package).unwrap_err();
        assert!(
            error.contains("GPL-3.0") && error.contains("LICENSE-ZLIB.md"),
            "{error}"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// The workspace's own graph: what the hexacopter links on the host.
    #[test]
    fn the_hexacopter_links_its_runtime_crates_only() {
        let graph = Graph::parse(&metadata(crate::platforms::HOST.triple).unwrap()).unwrap();
        let mut linked = Linked::default();
        linked
            .add(&graph, "hexacopter", crate::platforms::HOST.triple)
            .unwrap();
        let names: BTreeSet<&str> = linked.crates.values().map(|(p, _)| p.name.as_str()).collect();
        for name in ["nalgebra", "num-dual", "serde", "postcard"] {
            assert!(names.contains(name), "{name} missing from {names:?}");
        }
        // A proc-macro, a weakly named optional dependency, a dev-dependency.
        for name in ["serde_derive", "num-bigint", "proptest"] {
            assert!(!names.contains(name), "{name} listed: {names:?}");
        }
        assert!(linked.own.values().any(|p| p.name == "hexacopter-core"));
    }
}
