//! The core crate's unit tests on the foreign platforms whose binaries run
//! here: built for the target as `cargo xtask dist` builds its libraries, and
//! run by cargo under Wine (win64) or QEMU (aarch64 Linux) as the target's
//! runner.

use std::path::Path;
use std::process::Command;

use crate::platforms::{self, Checked, Platform};
use crate::{dist, root, run, system};

/// The Wine prefix of the tests, inside the target directory.
const WINE_PREFIX: &str = "target/wine-prefix";

/// Runs `cargo test -p hexacopter-core --lib` for every platform the tests
/// run under Wine or QEMU.
pub fn unit_tests(venv_bin: &Path) -> Result<(), String> {
    for platform in platforms::PLATFORMS.iter() {
        let runner: Vec<String> = match platform.checked {
            Checked::UnderWine => vec![system::WINE.name.into()],
            Checked::UnderQemu => vec![
                system::QEMU_AARCH64.name.into(),
                "-L".into(),
                "/usr/aarch64-linux-gnu".into(),
            ],
            Checked::Natively | Checked::BuiltOnly => continue,
        };
        let route = platforms::route(platform);
        dist::ensure_tools(&[(platform, route)])?;
        system::ensure(&[if platform.checked == Checked::UnderWine {
            system::WINE
        } else {
            system::QEMU_AARCH64
        }])?;
        // Its own target directory: the tests run while `cargo xtask dist`
        // may use the release builds' one (the Python tests call it).
        let route_dir = dist::build_dir(route);
        let target_dir = root()
            .join("target/cross-tests")
            .join(route_dir.file_name().expect("a route's folder has a name"));
        let mut command = platforms::cargo_command(&[platform], route, "test", &target_dir, venv_bin);
        command
            .args(["--package", "hexacopter-core", "--lib"])
            // Unoptimized and without debug information: building the
            // standard library and every dependency so takes a fraction of
            // the time, and the unit tests need no speed.
            .args([
                "--config",
                "profile.dev.opt-level=0",
                "--config",
                "profile.dev.debug=0",
                "--config",
                "profile.dev.package.\"*\".opt-level=0",
            ])
            .env(platform.cargo_variable("RUNNER"), runner.join(" "));
        if platform.checked == Checked::UnderWine {
            wine_stand_in(platform, &target_dir)?;
            command
                .env("WINEPREFIX", root().join(WINE_PREFIX))
                .env("WINEDEBUG", "-all");
        }
        println!(
            "test: the core unit tests for {} under {}, built with {}",
            platform.triple,
            runner[0],
            route.describe()
        );
        run(&mut command)?;
    }
    Ok(())
}

/// Wine 8.0 has no bcryptprimitives.dll, whose ProcessPrng Rust's standard
/// library imports on Windows 10 and later: the test-only stand-in of
/// tests/c/windows/bcryptprimitives.c is put beside the test executables
/// (the Windows loader looks there first). The shipped DLLs never see it.
fn wine_stand_in(platform: &Platform, target_dir: &Path) -> Result<(), String> {
    let deps = target_dir.join(platform.triple).join("debug/deps");
    std::fs::create_dir_all(&deps).map_err(|e| format!("{}: {e}", deps.display()))?;
    let platforms::Linker::Gcc(gcc) = platform.linker else {
        return Err(format!("{}: no C compiler for the stand-in", platform.triple));
    };
    run(Command::new(gcc)
        .args(["-shared", "-O2", "tests/c/windows/bcryptprimitives.c", "-o"])
        .arg(deps.join("bcryptprimitives.dll")))
}
