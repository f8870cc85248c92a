//! `cargo xtask fmu`: each FMU's release library packaged with its model
//! description and documentation twice, as FMI 2.0 in
//! `target/fmu/<modelIdentifier>.fmu` and as FMI 3.0 in
//! `target/fmu/fmi3/<modelIdentifier>.fmu`: the same library and documentation,
//! each version's model description of the same table. Byte-reproducible (two
//! builds from nothing give the same bytes; tests/python/test_c_boundary.py).

use std::io::Write;
use std::path::{Path, PathBuf};

use hexacopter_core::fmus::battery::BatteryPack;
use hexacopter_core::fmus::controller::Controller;
use hexacopter_core::fmus::estimator::Estimator;
use hexacopter_core::fmus::wind::WindField;
use hexacopter_core::simulator::Simulator;
use hexacopter_core::variables::{model_description_xml, model_description_xml_fmi3, FmuModel};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

use crate::platforms::{Platform, HOST};
use crate::{cargo, documentation, header, licenses, root, run};

/// Set to a directory, the library is built there (`--target-dir`) and the
/// FMU written to its `fmu/`, instead of `target/`: the reproducibility test
/// builds from nothing in fresh directories.
const TARGET_DIR_VARIABLE: &str = "XTASK_FMU_TARGET_DIR";

/// One FMU's cdylib crate.
pub struct FmuCrate {
    /// Its cargo package.
    pub package: &'static str,
    /// Its library's crate name (the file is `lib<name>.so`, `<name>.dll`, ...).
    pub lib_name: &'static str,
}

/// The FMU crates, built together: the hexacopter, the controller, the
/// wind, the estimator, the battery.
pub const CRATES: [FmuCrate; 5] = [
    FmuCrate {
        package: "hexacopter",
        lib_name: "hexacopter",
    },
    FmuCrate {
        package: "hexacopter-controller-fmu",
        lib_name: "HexacopterController",
    },
    FmuCrate {
        package: "wind-fmu",
        lib_name: "Wind",
    },
    FmuCrate {
        package: "hexacopter-estimator-fmu",
        lib_name: "HexacopterEstimator",
    },
    FmuCrate {
        package: "battery-fmu",
        lib_name: "Battery",
    },
];

/// Builds the five FMUs into `target/fmu/` and returns the hexacopter's path.
pub fn build() -> Result<PathBuf, String> {
    build_all().map(|paths| paths[0].clone())
}

/// Builds every FMU of the workspace for this machine: `Hexacopter.fmu`,
/// `HexacopterController.fmu`, `Wind.fmu`, `HexacopterEstimator.fmu`, `Battery.fmu` in that order, as
/// FMI 2.0, then the same as FMI 3.0.
pub fn build_all() -> Result<Vec<PathBuf>, String> {
    let mut build = cargo();
    build.args(["build", "--release", "--lib"]);
    for fmu in &CRATES {
        build.args(["--package", fmu.package]);
    }
    let target = target_dir();
    if std::env::var_os(TARGET_DIR_VARIABLE).is_some() {
        build.arg("--target-dir").arg(&target);
    }
    run(&mut build)?;
    header::generate()?;
    let out_dir = target.join("fmu");
    let release = release_dir();
    let paths = package_all(&out_dir, &[HOST], &|platform, lib_name| {
        let path = release.join(platform.library_file(lib_name));
        std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
    })?;
    for path in crate::ssp::generate(&out_dir, &fmi3_dir(&out_dir), &root().join("systems"))? {
        println!("wrote {}", path.display());
    }
    Ok(paths)
}

/// The target directory of the host's build: `target/`, or
/// `XTASK_FMU_TARGET_DIR`'s.
fn target_dir() -> PathBuf {
    match std::env::var_os(TARGET_DIR_VARIABLE) {
        Some(dir) => root().join(dir),
        None => root().join("target"),
    }
}

/// Where the host's release libraries are, stripped (the release profile's
/// `strip`), as `cargo xtask dist` ships them.
pub fn release_dir() -> PathBuf {
    target_dir().join("release")
}

/// The directory of the FMI 3.0 archives, inside the FMI 2.0 ones' `fmu_dir`.
pub fn fmi3_dir(fmu_dir: &Path) -> PathBuf {
    fmu_dir.join("fmi3")
}

/// A platform's build of a library: its bytes, given the platform and the
/// library's crate name.
pub type Library<'a> = dyn Fn(&Platform, &str) -> Result<Vec<u8>, String> + 'a;

/// Writes the five FMUs into `out_dir` (FMI 2.0) and its `fmi3/` (FMI 3.0),
/// each with a binary for every platform of `platforms`, and the hexacopter's
/// model description beside them; returns the archives' paths, the FMI 2.0
/// ones first, the hexacopter's first of each.
pub fn package_all(
    out_dir: &Path,
    platforms: &[&Platform],
    library: &Library,
) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(out_dir).map_err(|e| e.to_string())?;
    // The hexacopter's model description is also kept beside the archives,
    // for reading and for tests.
    let xml = model_description_xml::<Simulator>();
    crate::replace_file(&out_dir.join("modelDescription.xml"), |mut f| {
        f.write_all(xml.as_bytes()).map_err(|e| e.to_string())
    })?;
    let fmus = [
        package::<Simulator>(
            out_dir,
            &CRATES[0],
            &documentation::index_html(),
            platforms,
            library,
        )?,
        package::<Controller>(
            out_dir,
            &CRATES[1],
            &documentation::controller_html(),
            platforms,
            library,
        )?,
        package::<WindField>(
            out_dir,
            &CRATES[2],
            &documentation::wind_html(),
            platforms,
            library,
        )?,
        package::<Estimator>(
            out_dir,
            &CRATES[3],
            &documentation::estimator_html(),
            platforms,
            library,
        )?,
        package::<BatteryPack>(
            out_dir,
            &CRATES[4],
            &documentation::battery_html(),
            platforms,
            library,
        )?,
    ];
    let (fmi2, fmi3): (Vec<_>, Vec<_>) = fmus.into_iter().unzip();
    Ok(fmi2.into_iter().chain(fmi3).collect())
}

/// Writes the FMI 2.0 and the FMI 3.0 archive of model `M`, whose library is
/// `fmu`'s, `<out_dir>/<modelIdentifier>.fmu` and
/// `<out_dir>/fmi3/<modelIdentifier>.fmu`, and returns their paths.
fn package<M: FmuModel>(
    out_dir: &Path,
    fmu: &FmuCrate,
    html: &str,
    platforms: &[&Platform],
    library: &Library,
) -> Result<(PathBuf, PathBuf), String> {
    let identifier = M::INFO.model_identifier;
    let binaries = platforms
        .iter()
        .map(|platform| Ok((*platform, library(platform, fmu.lib_name)?)))
        .collect::<Result<Vec<_>, String>>()?;
    let licenses = licenses::files(fmu.package, platforms)?;
    let fmi2 = out_dir.join(format!("{identifier}.fmu"));
    let fmi3 = fmi3_dir(out_dir).join(format!("{identifier}.fmu"));
    // The binaries' folders are each version's platform names: FMI 2.0's
    // `linux64`, FMI 3.0's platform tuple `x86_64-linux`, and so on.
    let named = |folder: fn(&Platform) -> &'static str| -> Vec<(String, &[u8])> {
        binaries
            .iter()
            .map(|(p, bytes)| {
                (
                    format!("binaries/{}/{identifier}.{}", folder(p), p.extension),
                    bytes.as_slice(),
                )
            })
            .collect()
    };
    write_archive(
        &fmi2,
        &model_description_xml::<M>(),
        &named(|p| p.fmi2_folder),
        html,
        &licenses,
    )?;
    write_archive(
        &fmi3,
        &model_description_xml_fmi3::<M>(),
        &named(|p| p.fmi3_folder),
        html,
        &licenses,
    )?;
    Ok((fmi2, fmi3))
}

/// Writes one archive: the model description, the binaries (path in the
/// archive, bytes), the documentation, the licenses (path, bytes).
fn write_archive(
    path: &Path,
    xml: &str,
    binaries: &[(String, &[u8])],
    html: &str,
    licenses: &[(String, Vec<u8>)],
) -> Result<(), String> {
    let mut entries: Vec<(String, &[u8])> = vec![("modelDescription.xml".into(), xml.as_bytes())];
    entries.extend(binaries.iter().cloned());
    entries.push(("documentation/index.html".into(), html.as_bytes()));
    entries.extend(
        licenses
            .iter()
            .map(|(name, bytes)| (name.clone(), bytes.as_slice())),
    );
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    crate::replace_file(path, |file| {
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
    })
}
