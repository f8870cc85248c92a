//! Project automation, run as `cargo xtask <command>`:
//! - `fmu`: build and package the five FMUs into `target/fmu/` (FMI 2.0)
//!   and `target/fmu/fmi3/` (FMI 3.0), and the coupled systems into `systems/`
//! - `dist`: the same FMUs with binaries for every platform (linux64, win64,
//!   aarch64 Linux, both macOS), the systems, the docs and SHA256SUMS in
//!   `target/dist/` (docs/platforms.md)
//! - `simulate [scenario] [--airframe NAME]`: a scenario through fmpy;
//!   `simulate closed_loop [--master NAME]`: the coupled system through a master
//! - `sweep studies/NAME.toml`: a Monte Carlo study on Dask, of a scenario or
//!   of a coupled system (docs/studies.md)
//! - `test`: every test (Rust and the API docs, then the FMUs through fmpy, libcosimpy, ecos,
//!   fmu-manipulation-toolbox, Dask, C and valgrind)
//! - `cross-test`: the core crate's unit tests built for win64 and aarch64
//!   Linux and run under Wine and QEMU (a part of `test`)
//! - `side-tests`: what `test` runs beside the Python tests: the API docs
//!   (`cargo doc`, private items too, warnings as errors), then `cross-test`
//! - `bench [--baseline LIB XML]`: the benchmarks and the C baseline

#![forbid(unsafe_code)]

mod cross_tests;
mod dist;
mod documentation;
mod fmu;
mod header;
mod licenses;
mod platforms;
mod python;
mod ssp;
mod system;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("fmu") => fmu::build_all().map(|paths| {
            for path in paths {
                println!("wrote {}", path.display());
            }
        }),
        Some("dist") => dist::dist().map(|_| ()),
        Some("simulate") => simulate(&args[1..]),
        Some("sweep") => sweep(&args[1..]),
        Some("test") => test(),
        Some("cross-test") => python::venv_bin().and_then(|bin| cross_tests::unit_tests(&bin)),
        Some("side-tests") => side_tests(),
        Some("bench") => bench(&args[1..]),
        _ => Err("usage: cargo xtask fmu | dist | simulate [scenario] [--airframe NAME] | simulate closed_loop [--master NAME] | sweep STUDY | test | cross-test | side-tests | bench [--baseline LIB XML]".to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root, found when the xtask runs (a checkout that was copied
/// or moved with its `target/` must not build into the original, which a
/// path compiled in would name): the parent of the xtask's manifest folder,
/// which `cargo run` (the `cargo xtask` alias) names in `CARGO_MANIFEST_DIR`,
/// or else the nearest folder above the current one that holds the workspace.
pub fn root() -> PathBuf {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR").map(PathBuf::from);
    let current = std::env::current_dir().unwrap_or_default();
    find_root(manifest_dir.as_deref(), &current)
        .expect("cargo xtask runs inside the workspace (no xtask/Cargo.toml above the current folder)")
}

/// The workspace of `manifest_dir` (the xtask's own folder) if it is one,
/// else the first of `current` and its ancestors with `xtask/Cargo.toml`
/// beside a `Cargo.toml`.
fn find_root(manifest_dir: Option<&Path>, current: &Path) -> Option<PathBuf> {
    let is_root = |dir: &Path| dir.join("Cargo.toml").is_file() && dir.join("xtask/Cargo.toml").is_file();
    manifest_dir
        .and_then(Path::parent)
        .filter(|dir| is_root(dir))
        .or_else(|| current.ancestors().find(|dir| is_root(dir)))
        .map(Path::to_path_buf)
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

/// Writes `path` through `write`, into a file beside it renamed into place
/// at the end: a reader in another process (a test, while a test's `cargo
/// xtask dist` packages the same archives again) sees the old file or the
/// new one, never part of one.
pub fn replace_file(
    path: &Path,
    write: impl FnOnce(std::fs::File) -> Result<(), String>,
) -> Result<(), String> {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let file = std::fs::File::create(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    write(file)?;
    std::fs::rename(&partial, path).map_err(|e| format!("{} -> {}: {e}", partial.display(), path.display()))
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
    // A coupled system of systems/ runs through a master, a scenario through fmpy.
    let system = root().join("systems").join(format!("{scenario}.ssp"));
    if system.exists() {
        system::ensure(&[system::LIBTBB])?;
        return run(Command::new(python)
            .arg("scripts/closed_loop.py")
            .arg("--ssp")
            .arg(&system)
            .args(options)
            .arg("--out")
            .arg(root().join("results")));
    }
    run(Command::new(python)
        .arg("scripts/simulate.py")
        .arg(scenario)
        .args(options)
        .arg("--fmu")
        .arg(&fmu)
        .arg("--out")
        .arg(root().join("results")))
}

/// `sweep studies/NAME.toml [--scheduler tcp://HOST:8786] [...]`: a Monte
/// Carlo study on Dask (scripts/study.py), on a local cluster unless a
/// scheduler is named. Building the FMUs also writes the systems of
/// `systems/`, which a system study flies (`--fmu` is then unused).
fn sweep(args: &[String]) -> Result<(), String> {
    let fmu = fmu::build()?;
    let python = python::venv()?;
    if args.is_empty() {
        return Err(
            "usage: cargo xtask sweep studies/NAME.toml [--scheduler tcp://HOST:8786] [--runs N]".into(),
        );
    }
    run(Command::new(python)
        .arg("scripts/study.py")
        .args(args)
        .arg("--fmu")
        .arg(&fmu))
}

/// Every test: the Rust tests, then every platform's build (`dist`), then the
/// Python tests of the host's FMUs and of the multi-platform archives, one
/// pytest process per core, while the core unit tests are built for win64
/// and aarch64 and run under Wine and QEMU beside them.
fn test() -> Result<(), String> {
    system::ensure(&[
        system::VALGRIND,
        system::LIBTBB,
        system::WINE,
        system::QEMU_AARCH64,
    ])?;
    run(cargo().args(["test", "--workspace"]))?;
    let fmu = fmu::build()?;
    let dist = dist::dist()?;
    let cross_log = root().join("target/side-tests.log");
    let log = std::fs::File::create(&cross_log).map_err(|e| format!("{}: {e}", cross_log.display()))?;
    let stderr = log.try_clone().map_err(|e| e.to_string())?;
    let executable = std::env::current_exe().map_err(|e| e.to_string())?;
    println!(
        "xtask: the API docs and the core unit tests for win64 and aarch64 run beside the Python tests, into {}",
        cross_log.display()
    );
    let mut cross = Command::new(executable)
        .arg("side-tests")
        .current_dir(root())
        .stdout(log)
        .stderr(stderr)
        .spawn()
        .map_err(|e| format!("cargo xtask cross-test: {e}"))?;
    let python = python::venv()?;
    let pytest = run(Command::new(python)
        // One process per core, each taking whole files (a module's
        // fixtures, such as the four masters' runs, are then built once).
        .args([
            "-m",
            "pytest",
            "tests/python",
            "-q",
            "-rs",
            "-n",
            "auto",
            "--dist",
            "loadfile",
            "--fmu",
        ])
        .arg(&fmu)
        .arg("--dist-dir")
        .arg(&dist));
    let cross_status = cross.wait().map_err(|e| e.to_string())?;
    let cross_output = std::fs::read_to_string(&cross_log).map_err(|e| e.to_string())?;
    println!("\n--- cargo xtask side-tests ({}) ---", cross_log.display());
    for line in cross_output
        .lines()
        .filter(|l| !l.trim_start().starts_with("Compiling"))
    {
        println!("{line}");
    }
    pytest?;
    if cross_status.success() {
        Ok(())
    } else {
        Err(format!(
            "cargo xtask side-tests failed ({cross_status}): see above"
        ))
    }
}

/// The tests `test` runs beside the Python tests, which leave the second core
/// mostly idle: the API documentation of every crate, private items too,
/// must build without a warning; then the cross unit tests.
fn side_tests() -> Result<(), String> {
    // In a target directory of its own, so that no cargo the Python tests
    // run waits for its lock.
    run(cargo()
        .args(["doc", "--workspace", "--no-deps", "--document-private-items"])
        .arg("--target-dir")
        .arg(root().join("target/side-tests"))
        .env("RUSTDOCFLAGS", "-D warnings"))?;
    println!("test: the API docs build without a warning");
    cross_tests::unit_tests(&python::venv_bin()?)
}

/// The fmi2DoStep cases of `benches/c/fmu_step.c`, with what they are.
const FMU_CASES: [(&str, &str); 4] = [
    ("mode0_off", "`fmi2DoStep` 1 ms, mode 0 (open loop), extras off"),
    (
        "mode2_off",
        "`fmi2DoStep` 1 ms, mode 2 (controller + physics), extras off",
    ),
    ("mode0_on", "`fmi2DoStep` 1 ms, mode 0, all extras on"),
    ("mode2_on", "`fmi2DoStep` 1 ms, mode 2, all extras on"),
];

/// Rounds of the C baseline and the fmi2DoStep harness in turn, and the
/// repetitions of each per round.
const ROUNDS: usize = 5;
const REPEATS_PER_ROUND: usize = 3;

/// Steps of 1 ms counted under callgrind per case.
const CALLGRIND_STEPS: u64 = 20_000;

/// `bench [--baseline <libhexacopter.so> <modelDescription.xml>]`: criterion's
/// physics step, then in the same run the plain C baseline of the same step
/// (`benches/c/rigid_body_rk4.c`), the C harness timing fmi2DoStep through
/// the library in its four cases (`benches/c/fmu_step.c`), the instructions
/// per step of those cases under callgrind, and the wall time of the 50 s
/// scenario in fmpy; then a summary with every time as a ratio to the C
/// baseline of this run. With `--baseline`, another build of the library
/// (an older commit, with its own model description) is timed and counted
/// under callgrind as well, in the extras-off cases, and compared
/// instruction for instruction.
fn bench(args: &[String]) -> Result<(), String> {
    let baseline = match args {
        [] => None,
        [flag, library, xml] if flag == "--baseline" => {
            let absolute = |path: &String| std::fs::canonicalize(path).map_err(|e| format!("{path}: {e}"));
            Some((absolute(library)?, absolute(xml)?))
        }
        _ => {
            return Err(
                "usage: cargo xtask bench [--baseline <libhexacopter.so> <modelDescription.xml>]".into(),
            )
        }
    };
    system::ensure(&[system::VALGRIND, system::LIBTBB])?;
    run(cargo().args(["bench", "--bench", "physics_step"]))?;
    let rust_ns = criterion_estimate_ns("rk4_step_1ms_hover")?;
    let rust_command_ns = criterion_estimate_ns("rotor_command_and_rk4_step_1ms_hover")?;
    let fmu = fmu::build()?;
    let xml = fmu.with_file_name("modelDescription.xml");
    let library = fmu
        .parent()
        .and_then(Path::parent)
        .ok_or("the FMU is not in <target>/fmu")?
        .join("release/libhexacopter.so");
    let official = python::fmi2_headers()?;
    run(Command::new("gcc").args([
        "-O2",
        "-o",
        "target/rigid_body_rk4",
        "benches/c/rigid_body_rk4.c",
        "-lm",
    ]))?;
    run(Command::new("gcc")
        .args(["-O2", "-o", "target/fmu_step", "benches/c/fmu_step.c", "-ldl"])
        .arg(format!("-I{}", official.display())))?;
    // The C baseline and the harness in turn, so that both see the machine's
    // load of the same minutes; medians over every repetition of every round.
    let mut c_runs = Vec::new();
    let mut fmu_runs = FMU_CASES.map(|_| Vec::new());
    // The baseline library has the extras-off cases only (the first two).
    let mut old_runs = [Vec::new(), Vec::new()];
    for round in 1..=ROUNDS {
        println!("round {round} of {ROUNDS}");
        let c_output =
            output(Command::new("target/rigid_body_rk4").args(["2000000", &REPEATS_PER_ROUND.to_string()]))?;
        c_runs.extend(repetitions(&c_output, "runs:")?);
        let fmu_output = output(
            Command::new("target/fmu_step")
                .arg(&library)
                .arg(&xml)
                .args(["--repeats", &REPEATS_PER_ROUND.to_string()]),
        )?;
        for ((case, _), runs) in FMU_CASES.iter().zip(&mut fmu_runs) {
            runs.extend(repetitions(&fmu_output, &format!("runs {case}:"))?);
        }
        if let Some((old_library, old_xml)) = &baseline {
            let mut command = Command::new("target/fmu_step");
            command.arg(old_library).arg(old_xml);
            for (case, _) in &FMU_CASES[..2] {
                command.args(["--case", case]);
            }
            let old_output = output(command.args(["--repeats", &REPEATS_PER_ROUND.to_string()]))?;
            for ((case, _), runs) in FMU_CASES.iter().zip(&mut old_runs) {
                runs.extend(repetitions(&old_output, &format!("runs {case}:"))?);
            }
        }
    }
    let c_ns = median(&mut c_runs);
    let fmu_ns = fmu_runs.map(|mut runs| median(&mut runs));
    let old_ns = old_runs.map(|mut runs| (!runs.is_empty()).then(|| median(&mut runs)));
    let instructions = FMU_CASES
        .iter()
        .map(|(case, _)| instructions_per_step(&library, &xml, case, "current"))
        .collect::<Result<Vec<_>, _>>()?;
    let old_instructions = match &baseline {
        Some((old_library, old_xml)) => FMU_CASES
            .iter()
            .filter(|(case, _)| case.ends_with("_off"))
            .map(|(case, _)| instructions_per_step(old_library, old_xml, case, "baseline"))
            .collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    run(Command::new(python::venv()?)
        .args(["benches/scenario_wall_time.py"])
        .arg(&fmu))?;

    println!(
        "\nSummary of this run: times as ratios to the C baseline measured in it (C programs: \
         medians of {} repetitions, {ROUNDS} rounds of the baseline and the harness in turn; \
         criterion: its slope estimate)\n",
        ROUNDS * REPEATS_PER_ROUND
    );
    println!("| what | time | ratio |\n|---|---|---|");
    let row = |what: &str, ns: f64| println!("| {what} | {ns:.1} ns | {:.2} |", ns / c_ns);
    row("C baseline, one RK4 step (`benches/c/rigid_body_rk4.c`)", c_ns);
    row("Rust physics, one RK4 step (criterion)", rust_ns);
    row(
        "Rust physics, rotor command + one RK4 step (criterion)",
        rust_command_ns,
    );
    for ((_, what), ns) in FMU_CASES.iter().zip(fmu_ns) {
        row(what, ns);
    }
    for ((_, what), ns) in FMU_CASES.iter().zip(old_ns) {
        if let Some(ns) = ns {
            row(&format!("{what}, baseline library"), ns);
        }
    }
    let [off0, off2, on0, on2] = fmu_ns;
    println!(
        "\nAll extras on cost {:.2} times the extras-off step in mode 0, {:.2} times in mode 2.",
        on0 / off0,
        on2 / off2
    );
    println!("\nInstructions per `fmi2DoStep` of 1 ms (callgrind, {CALLGRIND_STEPS} steps per case):\n");
    if old_instructions.is_empty() {
        println!("| case | instructions |\n|---|---|");
        for ((case, _), ir) in FMU_CASES.iter().zip(&instructions) {
            println!("| {case} | {ir:.0} |");
        }
    } else {
        println!("| case | this library | baseline library | ratio |\n|---|---|---|---|");
        for (((case, _), ir), old) in FMU_CASES.iter().zip(&instructions).zip(&old_instructions) {
            println!("| {case} | {ir:.0} | {old:.0} | {:.3} |", ir / old);
        }
        for ((case, _), ir) in FMU_CASES.iter().zip(&instructions).skip(old_instructions.len()) {
            println!("| {case} | {ir:.0} | (not in the baseline) | |");
        }
    }
    println!(
        "\ncallgrind profiles: target/callgrind/<library>.<case>.out (callgrind_annotate --inclusive=yes)"
    );
    Ok(())
}

/// Runs a command in the workspace root, echoes and returns its standard output.
fn output(command: &mut Command) -> Result<String, String> {
    let out = command
        .current_dir(root())
        .output()
        .map_err(|e| format!("{command:?}: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    print!("{text}");
    if out.status.success() {
        Ok(text)
    } else {
        Err(format!(
            "{command:?} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The numbers after `prefix` on the line of `text` that starts with it:
/// the ns per step of each repetition, as the C programs print them.
fn repetitions(text: &str, prefix: &str) -> Result<Vec<f64>, String> {
    let line = text
        .lines()
        .find_map(|line| line.strip_prefix(prefix))
        .ok_or_else(|| format!("no line \"{prefix} ...\" in: {text}"))?;
    line.split_whitespace()
        .map(|n| n.parse().map_err(|e| format!("{prefix} {n}: {e}")))
        .collect()
}

/// The median (the upper one of an even count).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Criterion's estimate (ns) of its last run of `name`, from its
/// estimates.json: the slope of the time against the iteration count (the
/// figure criterion prints; it leaves out the per-sample overhead that the
/// sample mean and median include), or the median where there is no slope.
fn criterion_estimate_ns(name: &str) -> Result<f64, String> {
    let path = root()
        .join("target/criterion")
        .join(name)
        .join("new/estimates.json");
    let json = std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let section = ["\"slope\":{", "\"median\":{"]
        .iter()
        .find_map(|key| json.find(key).map(|at| &json[at..]))
        .ok_or_else(|| format!("{}: neither slope nor median", path.display()))?;
    let key = "\"point_estimate\":";
    let value = &section[section.find(key).ok_or("no point_estimate in estimates.json")? + key.len()..];
    let end = value.find([',', '}']).unwrap_or(value.len());
    value[..end]
        .trim()
        .parse()
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Instructions per fmi2DoStep of `case` (those executed inside fmi2DoStep,
/// callgrind --toggle-collect, divided by the steps); the profile is kept in
/// `target/callgrind/<label>.<case>.out`.
fn instructions_per_step(library: &Path, xml: &Path, case: &str, label: &str) -> Result<f64, String> {
    let dir = root().join("target/callgrind");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let mut command = Command::new("valgrind");
    command
        .args(["--tool=callgrind", "--toggle-collect=fmi2DoStep"])
        .arg(format!(
            "--callgrind-out-file={}",
            dir.join(format!("{label}.{case}.out")).display()
        ))
        .arg("target/fmu_step")
        .arg(library)
        .arg(xml)
        .args([
            "--case",
            case,
            "--repeats",
            "1",
            "--steps",
            &CALLGRIND_STEPS.to_string(),
        ]);
    let out = command
        .current_dir(root())
        .output()
        .map_err(|e| format!("{command:?}: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(format!("{command:?} failed ({}): {stderr}", out.status));
    }
    let collected = stderr
        .lines()
        .find_map(|line| line.split_once("Collected :").map(|(_, n)| n.trim().to_string()))
        .ok_or_else(|| format!("callgrind reported no count: {stderr}"))?;
    let ir: f64 = collected
        .parse()
        .map_err(|e| format!("callgrind count {collected}: {e}"))?;
    let per_step = ir / CALLGRIND_STEPS as f64;
    println!("callgrind, {label} library, {case}: {per_step:.0} instructions per fmi2DoStep of 1 ms");
    Ok(per_step)
}

#[cfg(test)]
mod tests {
    use super::find_root;
    use std::path::Path;

    /// A fake workspace: `Cargo.toml` and `xtask/Cargo.toml` under a fresh folder.
    fn workspace(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("xtask-root-{name}-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("xtask/src")).unwrap();
        std::fs::write(dir.join("Cargo.toml"), "[workspace]\n").unwrap();
        std::fs::write(dir.join("xtask/Cargo.toml"), "[package]\n").unwrap();
        dir
    }

    #[test]
    fn the_root_is_the_checkout_cargo_runs_in_not_the_one_compiled_in() {
        let copy = workspace("copy");
        // The manifest folder cargo names at run time wins over anything else.
        assert_eq!(
            find_root(Some(&copy.join("xtask")), Path::new("/")),
            Some(copy.clone())
        );
        // Without it, the folders above the current one are searched.
        assert_eq!(find_root(None, &copy.join("xtask/src")), Some(copy.clone()));
        // A manifest folder that is no workspace's is not taken.
        assert_eq!(
            find_root(Some(Path::new("/nonexistent/xtask")), &copy),
            Some(copy.clone())
        );
        assert_eq!(find_root(None, Path::new("/")), None);
        std::fs::remove_dir_all(copy).unwrap();
    }
}
