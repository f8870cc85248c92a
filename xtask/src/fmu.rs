//! `cargo xtask fmu`: each FMU's release library packaged with its model
//! description and documentation twice, as FMI 2.0 in
//! `target/fmu/<modelIdentifier>.fmu` and as FMI 3.0 in
//! `target/fmu/fmi3/<modelIdentifier>.fmu`: the same library and documentation,
//! each version's model description of the same table. Byte-reproducible (two
//! builds from nothing give the same bytes; tests/python/test_c_boundary.py).

use std::io::Write;
use std::path::{Path, PathBuf};

use hexacopter_core::fmus::controller::Controller;
use hexacopter_core::fmus::wind::WindField;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::{model_description_xml, model_description_xml_fmi3, FmuModel};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::{cargo, documentation, header, root, run};

/// Set to a directory, the library is built there (`--target-dir`) and the
/// FMU written to its `fmu/`, instead of `target/`: the reproducibility test
/// builds from nothing in fresh directories.
const TARGET_DIR_VARIABLE: &str = "XTASK_FMU_TARGET_DIR";

/// Builds the three FMUs into `target/fmu/` and returns the hexacopter's path.
pub fn build() -> Result<PathBuf, String> {
    build_all().map(|paths| paths[0].clone())
}

/// Builds every FMU of the workspace: `Hexacopter.fmu`,
/// `HexacopterController.fmu`, `Wind.fmu` in that order, as FMI 2.0, then the
/// same as FMI 3.0.
pub fn build_all() -> Result<Vec<PathBuf>, String> {
    let mut build = cargo();
    build.args(["build", "--release", "--lib"]);
    for package in ["hexacopter", "hexacopter-controller-fmu", "wind-fmu"] {
        build.args(["--package", package]);
    }
    let target = match std::env::var_os(TARGET_DIR_VARIABLE) {
        Some(dir) => {
            build.arg("--target-dir").arg(root().join(&dir));
            root().join(dir)
        }
        None => root().join("target"),
    };
    run(&mut build)?;
    header::generate()?;
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    // The hexacopter's model description is also kept beside the archives,
    // for reading and for tests.
    let xml = model_description_xml::<Simulator>();
    std::fs::write(out_dir.join("modelDescription.xml"), &xml).map_err(|e| e.to_string())?;
    let fmus = [
        package::<Simulator>(&target, "libhexacopter.so", &documentation::index_html())?,
        package::<Controller>(
            &target,
            "libHexacopterController.so",
            &documentation::controller_html(),
        )?,
        package::<WindField>(&target, "libWind.so", &documentation::wind_html())?,
    ];
    for path in crate::ssp::generate(&out_dir)? {
        println!("wrote {}", path.display());
    }
    // The FMI 2.0 archives first: `build` returns the hexacopter's.
    let (fmi2, fmi3): (Vec<_>, Vec<_>) = fmus.into_iter().unzip();
    Ok(fmi2.into_iter().chain(fmi3).collect())
}

/// The directory of the FMI 3.0 archives, inside the FMI 2.0 ones' `fmu_dir`.
pub fn fmi3_dir(fmu_dir: &Path) -> PathBuf {
    fmu_dir.join("fmi3")
}

/// Writes the FMI 2.0 and the FMI 3.0 archive of model `M` from its built
/// library, `target/fmu/<modelIdentifier>.fmu` and
/// `target/fmu/fmi3/<modelIdentifier>.fmu`, and returns their paths.
fn package<M: FmuModel>(target: &Path, library: &str, html: &str) -> Result<(PathBuf, PathBuf), String> {
    let identifier = M::INFO.model_identifier;
    let library = target.join("release").join(library);
    let binary = std::fs::read(&library).map_err(|e| format!("{}: {e}", library.display()))?;
    let fmu_dir = target.join("fmu");
    let fmi2 = fmu_dir.join(format!("{identifier}.fmu"));
    let fmi3 = fmi3_dir(&fmu_dir).join(format!("{identifier}.fmu"));
    // The binaries' folder is each version's platform name: FMI 2.0's
    // `linux64`, FMI 3.0's platform tuple `x86_64-linux`.
    write_archive(
        &fmi2,
        &model_description_xml::<M>(),
        "linux64",
        identifier,
        &binary,
        html,
    )?;
    write_archive(
        &fmi3,
        &model_description_xml_fmi3::<M>(),
        "x86_64-linux",
        identifier,
        &binary,
        html,
    )?;
    Ok((fmi2, fmi3))
}

/// Writes one archive: the model description, the library as
/// `binaries/<platform>/<identifier>.so`, the documentation.
fn write_archive(
    path: &Path,
    xml: &str,
    platform: &str,
    identifier: &str,
    binary: &[u8],
    html: &str,
) -> Result<(), String> {
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{platform}/{identifier}.so"), binary),
        ("documentation/index.html".into(), html.as_bytes()),
    ];
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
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
    Ok(())
}
