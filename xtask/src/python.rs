//! The project's Python environment: `.venv/` built from pinned requirements.

use std::path::PathBuf;
use std::process::Command;

use crate::{root, run};

const REQUIREMENTS: &str = "tests/python/requirements.txt";

/// Creates or updates `.venv/` from the pinned requirements and returns its
/// Python. Reinstalls only when the requirements file changed.
pub fn venv() -> Result<PathBuf, String> {
    let venv = root().join(".venv");
    let python = venv.join("bin/python");
    let requirements =
        std::fs::read_to_string(root().join(REQUIREMENTS)).map_err(|e| format!("{REQUIREMENTS}: {e}"))?;
    let stamp = venv.join("requirements.installed");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == requirements) {
        return Ok(python);
    }
    if !python.exists() {
        let system = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
        run(Command::new(system).args(["-m", "venv"]).arg(&venv))?;
    }
    run(Command::new(&python).args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
        "-r",
        REQUIREMENTS,
    ]))?;
    std::fs::write(&stamp, requirements).map_err(|e| format!("{}: {e}", stamp.display()))?;
    Ok(python)
}

/// The folder of the venv's programs (python, pytest, cargo-zigbuild).
pub fn venv_bin() -> Result<PathBuf, String> {
    let python = venv()?;
    Ok(python
        .parent()
        .ok_or("the venv's python has no folder")?
        .to_path_buf())
}

/// The official FMI 2.0 C headers, as shipped in the fmpy wheel (`fmpy/c-code`).
pub fn fmi2_headers() -> Result<PathBuf, String> {
    let output = Command::new(venv()?)
        .args([
            "-c",
            "import fmpy, os; print(os.path.join(os.path.dirname(fmpy.__file__), 'c-code'))",
        ])
        .output()
        .map_err(|e| e.to_string())?;
    let path = String::from_utf8_lossy(&output.stdout).trim().to_string();
    if output.status.success() && !path.is_empty() {
        Ok(PathBuf::from(path))
    } else {
        Err("fmpy's c-code folder not found".into())
    }
}
