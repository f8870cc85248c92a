//! What the FMI 2.0 and FMI 3.0 rendering tests share: variable builders and FMPy's
//! validation of a rendered `modelDescription.xml` (the XSD of the file's version via
//! lxml plus FMPy's own model checks).
//!
//! Each test binary uses only part of this module.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;

use model_description::*;

pub fn real(unit: &str) -> RealVariable {
    RealVariable {
        unit: Some(unit.into()),
        ..Default::default()
    }
}

pub fn parameter(name: &str, vr: u32, kind: impl Into<VariableType>) -> ScalarVariable {
    ScalarVariable::new(name, vr, kind)
        .with_causality(Causality::Parameter)
        .with_variability(Variability::Fixed)
        .with_initial(Initial::Exact)
}

/// A continuous input in [0, 1], start 0.25.
pub fn throttle(vr: u32) -> ScalarVariable {
    let kind = RealVariable {
        min: Some(0.0),
        max: Some(1.0),
        start: Some(0.25),
        ..real("1")
    };
    ScalarVariable::new("throttle", vr, kind)
        .with_causality(Causality::Input)
        .with_variability(Variability::Continuous)
}

/// A continuous output in m.
pub fn altitude(vr: u32) -> ScalarVariable {
    ScalarVariable::new("altitude", vr, real("m"))
        .with_causality(Causality::Output)
        .with_variability(Variability::Continuous)
        .with_initial(Initial::Calculated)
}

/// A calculated parameter in rad/s, shown in rpm.
pub fn omega_max(vr: u32) -> ScalarVariable {
    let kind = RealVariable {
        display_unit: Some("rpm".into()),
        ..real("rad/s")
    };
    ScalarVariable::new("omega_max", vr, kind)
        .with_causality(Causality::CalculatedParameter)
        .with_variability(Variability::Fixed)
        .with_initial(Initial::Calculated)
}

/// Position of `needle` in `xml`, panicking with a readable message if absent.
pub fn find(xml: &str, needle: &str) -> usize {
    xml.find(needle)
        .unwrap_or_else(|| panic!("{needle:?} not found in\n{xml}"))
}

/// Validates the file and prints what FMPy read: each variable as FMPy sees it
/// (`variable`: name, value reference, type, causality, variability, unit, start as
/// written), the floating-point start values (`start`) and the unknowns.
const VALIDATE_PY: &str = r#"
import sys
from fmpy.model_description import read_model_description
md = read_model_description(sys.argv[1], validate=True,
                            validate_variable_names=True, validate_model_structure=True)
for v in md.modelVariables:
    print('variable', v.name, v.valueReference, v.type, v.causality, v.variability, v.unit, v.start)
    if v.type in ('Real', 'Float64') and v.start is not None:
        print('start', v.name, repr(float(v.start)))
for name, unknowns in [('output', md.outputs), ('initial', md.initialUnknowns), ('derivative', md.derivatives),
                       ('event', md.eventIndicators)]:
    for u in unknowns:
        deps = None if u.dependencies is None else ' '.join(d.name for d in u.dependencies)
        print(name, u.variable.name, repr(deps))
"#;

/// Writes `xml` as `<tmp>/<name>/modelDescription.xml` and runs FMPy's full
/// validation on it; `None` (with a note) if the venv is missing.
pub fn run_fmpy(name: &str, xml: &str) -> Option<(bool, String)> {
    let python = Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python");
    if !python.exists() {
        println!("note: {} not found, skipping FMPy validation", python.display());
        return None;
    }
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("modelDescription.xml");
    std::fs::write(&path, xml).unwrap();

    let output = Command::new(&python)
        .arg("-c")
        .arg(VALIDATE_PY)
        .arg(&path)
        .output()
        .unwrap();
    let report = format!(
        "{}:\n{}{}",
        path.display(),
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    Some((output.status.success(), report))
}

/// Like [`run_fmpy`], but fails the test if FMPy rejects the description; returns
/// FMPy's report, one item per line.
pub fn validate_with_fmpy(name: &str, xml: &str) -> Option<String> {
    let (ok, report) = run_fmpy(name, xml)?;
    assert!(ok, "FMPy rejected {report}");
    Some(report)
}

/// The lines of `report` that start with `kind` and a space, without it.
pub fn lines<'a>(report: &'a str, kind: &str) -> Vec<&'a str> {
    let prefix = format!("{kind} ");
    report.lines().filter_map(|l| l.strip_prefix(&prefix)).collect()
}

/// Guards against a validation that always passes: `md` rendered by `render` with a
/// `generationDateAndTime` that is no `xs:dateTime` must fail FMPy's schema check.
pub fn assert_fmpy_rejects_a_bad_date(
    name: &str,
    md: FmiModelDescription,
    render: fn(&FmiModelDescription) -> Result<String, Error>,
) {
    let md = FmiModelDescription {
        generation_date_and_time: Some("yesterday".into()),
        ..md
    };
    let Some((ok, report)) = run_fmpy(name, &render(&md).unwrap()) else {
        return;
    };
    assert!(!ok && report.contains("generationDateAndTime"), "{report}");
}
