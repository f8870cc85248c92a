//! System tools the tests need beyond the Rust toolchain and Python, from the
//! machine's Debian packages: found, or installed with apt-get where this
//! process may (root), or else a clear error that names the package.

use std::process::Command;

use crate::run;

/// A program or shared library the tests need and the Debian package that provides it.
pub struct Tool {
    /// The program, as looked up on PATH, or the library's soname.
    pub program: &'static str,
    /// Whether `program` is a shared library (looked up with ldconfig).
    pub library: bool,
    /// The Debian package to install when it is missing.
    pub package: &'static str,
}

/// valgrind: the C boundary's memory and leak checks (tests/python/test_valgrind.py).
pub const VALGRIND: Tool = Tool {
    program: "valgrind",
    library: false,
    package: "valgrind",
};

/// Intel's TBB, which ecospy's libecos needs (the ecos master of the coupled system).
pub const LIBTBB: Tool = Tool {
    program: "libtbb.so.12",
    library: true,
    package: "libtbb12",
};

fn present(tool: &Tool) -> bool {
    let check = if tool.library {
        format!("ldconfig -p | grep -q '{}'", tool.program)
    } else {
        format!("command -v {}", tool.program)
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
            missing.iter().map(|t| t.program).collect::<Vec<_>>().join(", "),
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
            t.program, t.package
        )),
        None => Ok(()),
    }
}
