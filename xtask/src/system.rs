//! System tools the tests need beyond the Rust toolchain and Python, from the
//! machine's Debian packages: found, or installed with apt-get where this
//! process may (root), or else a clear error that names the package.

use std::process::Command;

use crate::run;

/// What kind of thing a [`Tool`] is, and so how it is looked for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A command, on PATH or by its absolute path.
    Program,
    /// A shared library, by its soname (looked up with ldconfig).
    Library,
    /// A file a package installs, by its absolute path.
    File,
}

/// A program, shared library or file the tests need and the Debian package
/// that provides it.
#[derive(Debug, Clone, Copy)]
pub struct Tool {
    /// The program, the library's soname or the file's path.
    pub name: &'static str,
    /// How it is looked for.
    pub kind: Kind,
    /// The Debian package to install when it is missing.
    pub package: &'static str,
}

impl Tool {
    /// A command of a package.
    pub const fn program(name: &'static str, package: &'static str) -> Tool {
        Tool {
            name,
            kind: Kind::Program,
            package,
        }
    }

    /// A file of a package.
    pub const fn file(name: &'static str, package: &'static str) -> Tool {
        Tool {
            name,
            kind: Kind::File,
            package,
        }
    }
}

/// valgrind: the C boundary's memory and leak checks (tests/python/test_valgrind.py).
pub const VALGRIND: Tool = Tool::program("valgrind", "valgrind");

/// Intel's TBB, which ecospy's libecos needs (the ecos master of the coupled system).
pub const LIBTBB: Tool = Tool {
    name: "libtbb.so.12",
    kind: Kind::Library,
    package: "libtbb12",
};

/// Wine, which runs the win64 binaries' tests (tests/python/test_platforms.py).
pub const WINE: Tool = Tool::program("/usr/lib/wine/wine64", "wine64");

/// QEMU's user-mode emulator, which runs the aarch64 Linux binaries' tests.
pub const QEMU_AARCH64: Tool = Tool::program("qemu-aarch64", "qemu-user");

fn present(tool: &Tool) -> bool {
    let check = match tool.kind {
        Kind::Program => format!("command -v {}", tool.name),
        Kind::Library => format!("ldconfig -p | grep -q '{}'", tool.name),
        Kind::File => format!("test -e {}", tool.name),
    };
    Command::new("sh")
        .args(["-c", &check])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn on_path(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

/// Makes sure every tool is on PATH, installing the missing ones' packages
/// with apt-get when running as root.
pub fn ensure(tools: &[Tool]) -> Result<(), String> {
    let missing: Vec<&Tool> = tools.iter().filter(|t| !present(t)).collect();
    if missing.is_empty() {
        return Ok(());
    }
    let packages: Vec<&str> = missing.iter().map(|t| t.package).collect();
    if !(is_root() && on_path("apt-get")) {
        return Err(format!(
            "the tests need {}; install with: sudo apt-get install {}",
            missing.iter().map(|t| t.name).collect::<Vec<_>>().join(", "),
            packages.join(" ")
        ));
    }
    eprintln!("xtask: installing {} with apt-get", packages.join(" "));
    run(Command::new("apt-get").args(["-qq", "update"]))?;
    run(Command::new("apt-get")
        .args(["-qq", "install", "-y", "--no-install-recommends"])
        .args(&packages)
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    match missing.iter().find(|t| !present(t)) {
        Some(t) => Err(format!(
            "{} is still missing after installing {}",
            t.name, t.package
        )),
        None => Ok(()),
    }
}
