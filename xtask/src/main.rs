//! Project automation, run as `cargo xtask <command>`:
//! - `fmu`: build the release library and package `target/fmu/Hexacopter.fmu`
//! - `simulate [scenario]`: build the FMU and run a paper scenario through fmpy
//! - `test`: every test (Rust, then the FMU through fmpy, libcosimpy and C)
//! - `bench`: the benchmarks and the C baseline

#![forbid(unsafe_code)]

mod documentation;
mod fmu;
mod header;
mod python;
mod system;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu::build().map(|path| println!("wrote {}", path.display())),
        Some("simulate") => simulate(&args[1..]),
        Some("test") => test(),
        Some("bench") => bench(),
        _ => Err("usage: cargo xtask fmu | simulate [scenario] [--airframe NAME] | test | bench".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// Runs a command in the workspace root; fails unless it succeeds.
pub fn run(command: &mut Command) -> Result<(), String> {
    let status = command
        .current_dir(root())
        .status()
        .map_err(|e| format!("{command:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{command:?} failed ({status})"))
    }
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// `simulate [scenario] [--airframe NAME]`: the scenario (default
/// section_4_2) through fmpy; further options go to scripts/simulate.py.
fn simulate(args: &[String]) -> Result<(), String> {
    let fmu = fmu::build()?;
    let python = python::venv()?;
    let (scenario, options) = match args.first() {
        Some(first) if !first.starts_with("--") => (first.as_str(), &args[1..]),
        _ => ("section_4_2", args),
    };
    run(Command::new(python)
        .arg("scripts/simulate.py")
        .arg(scenario)
        .args(options)
        .arg("--fmu")
        .arg(&fmu)
        .arg("--out")
        .arg(root().join("results")))
}

fn test() -> Result<(), String> {
    system::ensure(&[system::VALGRIND])?;
    run(cargo().args(["test", "--workspace"]))?;
    let fmu = fmu::build()?;
    let python = python::venv()?;
    run(Command::new(python)
        .args(["-m", "pytest", "tests/python", "-q", "-rs", "--fmu"])
        .arg(&fmu))
}

/// Criterion's physics step, then in the same run the plain C baseline of
/// the same step (`benches/c/rigid_body_rk4.c`), the C harness timing
/// fmi2DoStep through the library, and the wall time of the 50 s scenario in
/// fmpy: one run on one machine, so the figures can be read as ratios.
fn bench() -> Result<(), String> {
    run(cargo().args(["bench", "--bench", "physics_step"]))?;
    fmu::build()?;
    let official = python::fmi2_headers()?;
    run(Command::new("gcc").args([
        "-O2",
        "-o",
        "target/rigid_body_rk4",
        "benches/c/rigid_body_rk4.c",
        "-lm",
    ]))?;
    run(&mut Command::new("target/rigid_body_rk4"))?;
    run(Command::new("gcc")
        .args(["-O2", "-o", "target/fmu_step", "benches/c/fmu_step.c", "-ldl"])
        .arg(format!("-I{}", official.display())))?;
    run(Command::new("target/fmu_step")
        .arg("target/release/libhexacopter.so")
        .arg(hexacopter_core::variables::guid::<
            hexacopter_core::simulator::Simulator,
        >()))?;
    run(Command::new(python::venv()?).args(["benches/scenario_wall_time.py", "target/fmu/Hexacopter.fmu"]))
}
