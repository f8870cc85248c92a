//! `cargo xtask dist`: every FMU, FMI 2.0 and 3.0, with binaries for every
//! platform of [`PLATFORMS`], in one folder with the systems, the docs and a
//! `SHA256SUMS`:
//!
//! ```text
//! target/dist/
//!   Hexacopter.fmu  HexacopterController.fmu  Wind.fmu
//!   HexacopterEstimator.fmu  Battery.fmu                   FMI 2.0
//!   fmi3/Hexacopter.fmu  ...                               FMI 3.0
//!   systems/closed_loop.ssp  ...                           the systems, of these FMUs
//!   README.md  docs/
//!   SHA256SUMS                                             of every file above
//! ```
//!
//! The same layout as `target/fmu/`, so that every test of the FMUs runs on
//! these archives too. Each platform is built by the route its toolchain
//! allows ([`platforms::route`]); the output says which ran.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::platforms::{self, Linker, Platform, Route, HOST, PLATFORMS};
use crate::{python, root, run, system};

/// Set to a directory, the archives go there instead of `target/dist`.
const DIST_DIR_VARIABLE: &str = "XTASK_DIST_DIR";

/// Where the cross builds of each route go (the two compilers' artifacts
/// must not share a target directory).
pub fn build_dir(route: Route) -> PathBuf {
    root().join("target/cross").join(match route {
        Route::Installed => "installed",
        Route::BuildStd => "build-std",
    })
}

/// The tools every foreign platform needs, by the route it takes.
pub fn ensure_tools(platforms: &[(&Platform, Route)]) -> Result<(), String> {
    let mut tools = Vec::new();
    for (platform, route) in platforms {
        if *route == Route::BuildStd {
            tools.extend(platforms::BUILD_STD_TOOLS);
        }
        tools.extend(platform.linker_tools.iter().copied());
    }
    system::ensure(&tools)
}

/// Builds every platform's libraries, packages them, and returns the folder.
pub fn dist() -> Result<PathBuf, String> {
    let out_dir = match std::env::var_os(DIST_DIR_VARIABLE) {
        Some(dir) => root().join(dir),
        None => root().join("target/dist"),
    };
    // The host's build first: it also writes the C headers and the docs'
    // tables, and its libraries are the host's binaries of the archives.
    crate::fmu::build_all()?;
    let venv_bin = python::venv_bin()?;
    let routes: Vec<(&Platform, Route)> = PLATFORMS
        .iter()
        .filter(|p| p.triple != HOST.triple)
        .map(|p| (p, platforms::route(p)))
        .collect();
    ensure_tools(&routes)?;
    for (route, group) in platforms::groups(&routes) {
        for platform in &group {
            println!(
                "dist: {} ({}, {}): {}",
                platform.triple,
                platform.fmi2_folder,
                platform.fmi3_folder,
                route.describe()
            );
            if platform.linker == Linker::Zig {
                println!("dist: {} links with zig through cargo-zigbuild", platform.triple);
            }
        }
        let packages: Vec<&str> = crate::fmu::CRATES.iter().map(|fmu| fmu.package).collect();
        run(&mut platforms::build_command(
            &group,
            route,
            &packages,
            &build_dir(route),
            &venv_bin,
        ))?;
    }
    if out_dir.exists() {
        std::fs::remove_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    }
    let all: Vec<&Platform> = PLATFORMS.iter().collect();
    let library = |platform: &Platform, lib_name: &str| {
        if platform.triple == HOST.triple {
            let path = crate::fmu::release_dir().join(platform.library_file(lib_name));
            return std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()));
        }
        let route = routes
            .iter()
            .find(|(p, _)| p.triple == platform.triple)
            .map(|(_, r)| *r)
            .expect("every platform has a route");
        let path = build_dir(route)
            .join(platform.triple)
            .join("release")
            .join(platform.library_file(lib_name));
        std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
    };
    let mut files = crate::fmu::package_all(&out_dir, &all, &library)?;
    files.extend(crate::ssp::generate(
        &out_dir,
        &crate::fmu::fmi3_dir(&out_dir),
        &out_dir.join("systems"),
    )?);
    files.push(copy(&root().join("README.md"), &out_dir.join("README.md"))?);
    files.extend(copy_tree(&root().join("docs"), &out_dir.join("docs"))?);
    files.push(out_dir.join("modelDescription.xml"));
    files.sort();
    let sums = checksums(&out_dir, &files)?;
    std::fs::write(out_dir.join("SHA256SUMS"), sums).map_err(|e| e.to_string())?;
    for file in &files {
        let size = std::fs::metadata(file).map_err(|e| e.to_string())?.len();
        if file.extension().is_some_and(|e| e == "fmu") {
            println!("dist: {} ({:.1} MB)", relative(&out_dir, file), size as f64 / 1e6);
        }
    }
    println!(
        "dist: wrote {} with SHA256SUMS of {} files",
        out_dir.display(),
        files.len()
    );
    Ok(out_dir)
}

/// `<sha256>  <path>` lines, as `sha256sum -c` reads them, paths relative to `dir`.
fn checksums(dir: &Path, files: &[PathBuf]) -> Result<String, String> {
    let mut sums = String::new();
    for file in files {
        let bytes = std::fs::read(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let digest = Sha256::digest(&bytes);
        let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
        sums.push_str(&format!("{hex}  {}\n", relative(dir, file)));
    }
    Ok(sums)
}

fn relative(dir: &Path, file: &Path) -> String {
    file.strip_prefix(dir).unwrap_or(file).display().to_string()
}

fn copy(from: &Path, to: &Path) -> Result<PathBuf, String> {
    if let Some(dir) = to.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::copy(from, to).map_err(|e| format!("{} -> {}: {e}", from.display(), to.display()))?;
    Ok(to.to_path_buf())
}

/// Copies every file under `from` to the same place under `to`.
fn copy_tree(from: &Path, to: &Path) -> Result<Vec<PathBuf>, String> {
    let mut copied = Vec::new();
    let entries = std::fs::read_dir(from).map_err(|e| format!("{}: {e}", from.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| e.to_string())?.path();
        let target = to.join(path.file_name().expect("a directory entry has a name"));
        if path.is_dir() {
            copied.extend(copy_tree(&path, &target)?);
        } else {
            copied.push(copy(&path, &target)?);
        }
    }
    Ok(copied)
}
