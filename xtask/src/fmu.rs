//! `cargo xtask fmu`: the release library packaged with its model description
//! and documentation as `target/fmu/Hexacopter.fmu`, byte-reproducible (two
//! builds from nothing give the same bytes; tests/python/test_c_boundary.py).

use std::io::Write;
use std::path::PathBuf;

use hexacopter_core::fmus::hexacopter::MODEL_IDENTIFIER;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::model_description_xml;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::{cargo, documentation, header, root, run};

/// Set to a directory, the library is built there (`--target-dir`) and the
/// FMU written to its `fmu/`, instead of `target/`: the reproducibility test
/// builds from nothing in fresh directories.
const TARGET_DIR_VARIABLE: &str = "XTASK_FMU_TARGET_DIR";

/// Builds the FMU and returns its path.
pub fn build() -> Result<PathBuf, String> {
    let mut build = cargo();
    build.args(["build", "--release", "--lib", "--package", "hexacopter"]);
    let target = match std::env::var_os(TARGET_DIR_VARIABLE) {
        Some(dir) => {
            build.arg("--target-dir").arg(root().join(&dir));
            root().join(dir)
        }
        None => root().join("target"),
    };
    run(&mut build)?;
    header::generate()?;
    let library = target.join("release/libhexacopter.so");
    let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let xml = model_description_xml::<Simulator>();
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    // Kept beside the archive for reading and for tests.
    std::fs::write(out_dir.join("modelDescription.xml"), &xml).map_err(|e| e.to_string())?;

    let html = documentation::index_html();
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), &binary),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    let path = out_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    // A fixed timestamp and fixed permissions make the archive a function of its contents.
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(path)
}
