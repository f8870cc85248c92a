//! The platforms the FMUs carry binaries for, and how each one's libraries
//! are built from this machine.
//!
//! Two routes build a foreign target:
//! - **installed**: the toolchain has the target's standard library (`rustup
//!   target add <triple>` on a machine with internet): plain `cargo build
//!   --target <triple>`.
//! - **build-std**: it has not (no prebuilt standard library can be fetched
//!   here): Debian's `rustc-web` and `cargo-web` (`/usr/bin/rustc`,
//!   `/usr/bin/cargo`) build the standard library from Debian's `rust-web-src`
//!   with `-Zbuild-std` (allowed on a stable compiler by `RUSTC_BOOTSTRAP=1`).
//!
//! Either way a C toolchain links: MinGW-w64 for Windows, GCC's aarch64 cross
//! compiler for aarch64 Linux, and zig (PyPI's `ziglang`, driven by
//! `cargo-zigbuild`) for macOS, whose system stubs zig ships.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::system::Tool;

/// How a platform's binaries are checked by the tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Checked {
    /// Run on this machine's own processor.
    Natively,
    /// Run under Wine.
    UnderWine,
    /// Run under QEMU's user-mode emulation.
    UnderQemu,
    /// Built, and inspected without running: nothing here loads it.
    BuiltOnly,
}

/// How a platform's libraries are linked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Linker {
    /// The toolchain's default for the host.
    Host,
    /// A GCC cross compiler, by its command name.
    Gcc(&'static str),
    /// zig, through cargo-zigbuild.
    Zig,
}

/// One platform of the archives.
pub struct Platform {
    /// The Rust target triple.
    pub triple: &'static str,
    /// The folder under `binaries/` in an FMI 2.0 archive. FMI 2.0 names
    /// `win64`, `linux64` and `darwin64` (x86-64); since 2.0.4 it says to use
    /// FMI 3.0's platform tuples for every other platform.
    pub fmi2_folder: &'static str,
    /// The folder under `binaries/` in an FMI 3.0 archive: its platform tuple.
    pub fmi3_folder: &'static str,
    /// The shared library's file-name prefix and extension.
    pub prefix: &'static str,
    /// See `prefix`.
    pub extension: &'static str,
    /// How it is linked.
    pub linker: Linker,
    /// The Debian packages its linker needs (zig comes from PyPI).
    pub linker_tools: &'static [Tool],
    /// How the tests check it.
    pub checked: Checked,
}

/// The oldest macOS the macOS binaries run on: 11 (Big Sur, the first with
/// Apple silicon) for both architectures, so that one statement holds for both.
pub const MACOS_MINIMUM: &str = "11.0";

/// Every platform, the host first.
pub const PLATFORMS: [Platform; 5] = [
    Platform {
        triple: "x86_64-unknown-linux-gnu",
        fmi2_folder: "linux64",
        fmi3_folder: "x86_64-linux",
        prefix: "lib",
        extension: "so",
        linker: Linker::Host,
        linker_tools: &[],
        checked: Checked::Natively,
    },
    Platform {
        triple: "x86_64-pc-windows-gnu",
        fmi2_folder: "win64",
        fmi3_folder: "x86_64-windows",
        prefix: "",
        extension: "dll",
        linker: Linker::Gcc("x86_64-w64-mingw32-gcc"),
        linker_tools: &[Tool::program("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64")],
        checked: Checked::UnderWine,
    },
    Platform {
        triple: "aarch64-unknown-linux-gnu",
        fmi2_folder: "aarch64-linux",
        fmi3_folder: "aarch64-linux",
        prefix: "lib",
        extension: "so",
        linker: Linker::Gcc("aarch64-linux-gnu-gcc"),
        linker_tools: &[
            Tool::program("aarch64-linux-gnu-gcc", "gcc-aarch64-linux-gnu"),
            Tool::file("/usr/aarch64-linux-gnu/lib/libc.so.6", "libc6-dev-arm64-cross"),
        ],
        checked: Checked::UnderQemu,
    },
    Platform {
        triple: "x86_64-apple-darwin",
        fmi2_folder: "darwin64",
        fmi3_folder: "x86_64-darwin",
        prefix: "lib",
        extension: "dylib",
        linker: Linker::Zig,
        linker_tools: &[],
        checked: Checked::BuiltOnly,
    },
    Platform {
        triple: "aarch64-apple-darwin",
        fmi2_folder: "aarch64-darwin",
        fmi3_folder: "aarch64-darwin",
        prefix: "lib",
        extension: "dylib",
        linker: Linker::Zig,
        linker_tools: &[],
        checked: Checked::BuiltOnly,
    },
];

/// The host platform (the library `cargo xtask fmu` builds).
pub const HOST: &Platform = &PLATFORMS[0];

/// How a target's standard library is had.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Route {
    /// The toolchain has it installed.
    Installed,
    /// Built from source with Debian's compiler.
    BuildStd,
}

impl Route {
    /// What the route is, for the xtask's output.
    pub fn describe(self) -> &'static str {
        match self {
            Route::Installed => "the toolchain's installed standard library (plain `cargo build --target`)",
            Route::BuildStd => {
                "the standard library built from source by Debian's rustc-web (-Zbuild-std, RUSTC_BOOTSTRAP=1)"
            }
        }
    }
}

/// Debian's compiler and its cargo, beside any rustup toolchain.
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";

/// The Debian packages of the build-std route.
pub const BUILD_STD_TOOLS: [Tool; 3] = [
    Tool::program(DEBIAN_RUSTC, "rustc-web"),
    Tool::program(DEBIAN_CARGO, "cargo-web"),
    Tool::file("/usr/lib/rustlib/src/rust/library/std/Cargo.toml", "rust-web-src"),
];

/// The route that builds `platform` with the toolchain `cargo` runs: the
/// installed standard library where its sysroot has one for the target.
pub fn route(platform: &Platform) -> Route {
    let libdir = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(["--print", "target-libdir", "--target", platform.triple])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    let has_std = libdir
        .and_then(|dir| std::fs::read_dir(dir).ok())
        .is_some_and(|entries| {
            entries
                .flatten()
                .any(|e| e.file_name().to_string_lossy().starts_with("libstd-"))
        });
    if has_std {
        Route::Installed
    } else {
        Route::BuildStd
    }
}

/// A cargo command (`build`, `test`) for `platforms` by `route`, into
/// `target_dir` (one per route: the two compilers must not share one), with
/// each platform's linker; `venv_bin` holds cargo-zigbuild and zig. The
/// platforms of one command share a route and a kind of linker
/// ([`groups`]): one cargo builds them side by side, so that one target's
/// single-threaded steps (a crate of one codegen unit, fat LTO) overlap the
/// other's.
pub fn cargo_command(
    platforms: &[&Platform],
    route: Route,
    subcommand: &str,
    target_dir: &Path,
    venv_bin: &Path,
) -> Command {
    let zig = platforms.iter().any(|p| p.linker == Linker::Zig);
    let mut command = match route {
        Route::Installed => crate::cargo(),
        Route::BuildStd => {
            let mut c = Command::new(DEBIAN_CARGO);
            c.env("RUSTC", DEBIAN_RUSTC).env("RUSTC_BOOTSTRAP", "1");
            c
        }
    };
    if zig {
        // cargo-zigbuild runs the cargo it is given and links with the zig of
        // `python -m ziglang` (both in the project's .venv).
        let cargo = command.get_program().to_owned();
        let envs: Vec<_> = command
            .get_envs()
            .filter_map(|(k, v)| Some((k.to_owned(), v?.to_owned())))
            .collect();
        command = Command::new(venv_bin.join("cargo-zigbuild"));
        command.envs(envs).env("CARGO", cargo);
        let path = std::env::var_os("PATH").unwrap_or_default();
        let mut paths = vec![venv_bin.to_path_buf()];
        paths.extend(objcopy_dir());
        paths.extend(std::env::split_paths(&path));
        command
            .env("PATH", std::env::join_paths(paths).expect("PATH entries"))
            .env("MACOSX_DEPLOYMENT_TARGET", MACOS_MINIMUM);
        command.arg(if subcommand == "build" {
            "zigbuild"
        } else {
            subcommand
        });
    } else {
        command.arg(subcommand);
    }
    for platform in platforms {
        command.args(["--target", platform.triple]);
        if let Linker::Gcc(gcc) = platform.linker {
            command.env(platform.cargo_variable("LINKER"), gcc);
        }
    }
    command.arg("--target-dir").arg(target_dir);
    if route == Route::BuildStd {
        command.arg("-Zbuild-std=std,panic_unwind");
    }
    command
}

/// The folder of the machine toolchain's `rust-objcopy`, if it has one.
/// rustc strips a Mach-O library with `rust-objcopy` (LLVM's objcopy, which
/// also redoes the arm64 libraries' ad-hoc code signature), looked for in its
/// own sysroot and then on PATH; Debian's rustc-web ships none, rustup's
/// toolchain does.
fn objcopy_dir() -> Option<PathBuf> {
    let output = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .filter(|o| o.status.success())?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&output.stdout).trim());
    let dir = sysroot.join("lib/rustlib").join(HOST.triple).join("bin");
    dir.join("rust-objcopy").is_file().then_some(dir)
}

/// The platforms in groups that one cargo command builds together: the same
/// route and the same kind of linker (cargo-zigbuild drives a whole command).
pub fn groups<'a>(routes: &[(&'a Platform, Route)]) -> Vec<(Route, Vec<&'a Platform>)> {
    let mut groups: Vec<(Route, Vec<&Platform>)> = Vec::new();
    for &(platform, route) in routes {
        let zig = platform.linker == Linker::Zig;
        match groups
            .iter_mut()
            .find(|(r, members)| *r == route && (members[0].linker == Linker::Zig) == zig)
        {
            Some((_, members)) => members.push(platform),
            None => groups.push((route, vec![platform])),
        }
    }
    groups
}

/// The release build of the libraries of `packages` for `platforms` (one of
/// [`groups`]), stripped: the exported FMI functions stay (they are dynamic
/// symbols), the local symbol tables go. Where zig links (macOS), rustc does
/// two things that Apple's linker would: zig ignores the exported-symbols
/// list rustc gives a macOS linker, so every Rust symbol would be exported
/// (2,117 of the hexacopter's, measured) unless rustc hides them
/// (`-Zdefault-visibility=hidden`: the library then exports the 119 FMI
/// functions and the few symbols of zig's linker and compiler runtime);
/// and the install name would be the path of the build, unless rustc gives
/// `@rpath/lib<name>.dylib` (`-Zosx-rpath-install-name`). Both are unstable
/// options, allowed by `RUSTC_BOOTSTRAP=1`.
pub fn build_command(
    platforms: &[&Platform],
    route: Route,
    packages: &[&str],
    target_dir: &Path,
    venv_bin: &Path,
) -> Command {
    let mut command = cargo_command(platforms, route, "build", target_dir, venv_bin);
    command
        .args(["--release", "--lib"])
        .env("CARGO_PROFILE_RELEASE_STRIP", "symbols");
    for package in packages {
        command.args(["--package", package]);
    }
    for platform in platforms.iter().filter(|p| p.linker == Linker::Zig) {
        command.env("RUSTC_BOOTSTRAP", "1").env(
            platform.cargo_variable("RUSTFLAGS"),
            "-Zdefault-visibility=hidden -Zosx-rpath-install-name",
        );
    }
    command
}

impl Platform {
    /// Cargo's environment variable `CARGO_TARGET_<TRIPLE>_<key>` of this target.
    pub fn cargo_variable(&self, key: &str) -> String {
        format!(
            "CARGO_TARGET_{}_{key}",
            self.triple.to_uppercase().replace('-', "_")
        )
    }

    /// The file name of a library whose crate is `lib_name`, as cargo writes it.
    pub fn library_file(&self, lib_name: &str) -> String {
        format!("{}{lib_name}.{}", self.prefix, self.extension)
    }
}
