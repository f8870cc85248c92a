//! The units the variables use, with their SI base-unit exponents and display units.

/// A unit: its name, its exponents of (kg, m, s, A, K, mol, cd, rad), and
/// display units as (name, factor) with display value = factor * value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in the variables' `unit` attribute.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad; None for a unit whose
    /// exponents are not integers (the noise densities, per sqrt(Hz)), which
    /// FMI's BaseUnit cannot express, and for one that is a multiple of its
    /// SI unit (Ah, 3600 A s), whose factor this table does not carry.
    pub base: Option<[i32; 8]>,
    /// Display units: (name, factor).
    pub display: &'static [(&'static str, f64)],
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const RPM_PER_RAD_S: f64 = 30.0 / std::f64::consts::PI;
/// (rad/s)^2 per rpm^2: a coefficient per (rad/s)^2 times this is per rpm^2.
const RAD_S_SQ_PER_RPM_SQ: f64 = 1.0 / (RPM_PER_RAD_S * RPM_PER_RAD_S);

/// Every unit used by the variable table.
pub const UNITS: &[UnitDef] = &[
    UnitDef {
        name: "1",
        base: Some([0; 8]),
        display: &[],
    },
    UnitDef {
        name: "s",
        base: Some([0, 0, 1, 0, 0, 0, 0, 0]),
        display: &[("ms", 1e3)],
    },
    UnitDef {
        name: "m",
        base: Some([0, 1, 0, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "m/s",
        base: Some([0, 1, -1, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "m/s2",
        base: Some([0, 1, -2, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "kg",
        base: Some([1, 0, 0, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "kg.m2",
        base: Some([1, 2, 0, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "N",
        base: Some([1, 1, -2, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "N.m",
        base: Some([1, 2, -2, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "rad",
        base: Some([0, 0, 0, 0, 0, 0, 0, 1]),
        display: &[("deg", DEG_PER_RAD)],
    },
    UnitDef {
        name: "rad/s",
        base: Some([0, 0, -1, 0, 0, 0, 0, 1]),
        display: &[("rpm", RPM_PER_RAD_S), ("deg/s", DEG_PER_RAD)],
    },
    UnitDef {
        name: "N.s2/rad2",
        base: Some([1, 1, 0, 0, 0, 0, 0, -2]),
        display: &[("N/rpm2", RAD_S_SQ_PER_RPM_SQ)],
    },
    UnitDef {
        name: "N.m.s2/rad2",
        base: Some([1, 2, 0, 0, 0, 0, 0, -2]),
        display: &[("N.m/rpm2", RAD_S_SQ_PER_RPM_SQ)],
    },
    UnitDef {
        name: "1/s",
        base: Some([0, 0, -1, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "rad/s2",
        base: Some([0, 0, -2, 0, 0, 0, 0, 1]),
        display: &[("deg/s2", DEG_PER_RAD)],
    },
    UnitDef {
        name: "1/s2",
        base: Some([0, 0, -2, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "N.m/rad",
        base: Some([1, 2, -2, 0, 0, 0, 0, -1]),
        display: &[],
    },
    UnitDef {
        name: "N.m/(rad.s)",
        base: Some([1, 2, -3, 0, 0, 0, 0, -1]),
        display: &[],
    },
    UnitDef {
        name: "N.m.s/rad",
        base: Some([1, 2, -1, 0, 0, 0, 0, -1]),
        display: &[],
    },
    UnitDef {
        name: "rad/m",
        base: Some([0, -1, 0, 0, 0, 0, 0, 1]),
        display: &[],
    },
    UnitDef {
        name: "rad.s/m",
        base: Some([0, -1, 1, 0, 0, 0, 0, 1]),
        display: &[],
    },
    UnitDef {
        name: "rad.s2/m",
        base: Some([0, -1, 2, 0, 0, 0, 0, 1]),
        display: &[],
    },
    UnitDef {
        name: "N.s2/m2",
        base: Some([1, -1, 0, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "kg/rad",
        base: Some([1, 0, 0, 0, 0, 0, 0, -1]),
        display: &[],
    },
    UnitDef {
        name: "m/(s2.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "m/(s3.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "rad/(s.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "rad/(s2.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "m/(s.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "Pa",
        base: Some([1, -1, -2, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "Pa/(s.Hz0.5)",
        base: None,
        display: &[],
    },
    UnitDef {
        name: "T",
        base: Some([1, 0, -2, -1, 0, 0, 0, 0]),
        display: &[("uT", 1e6)],
    },
    UnitDef {
        name: "A",
        base: Some([0, 0, 0, 1, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "V",
        base: Some([1, 2, -3, -1, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "W",
        base: Some([1, 2, -3, 0, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "Ohm",
        base: Some([1, 2, -3, -2, 0, 0, 0, 0]),
        display: &[("mOhm", 1e3)],
    },
    UnitDef {
        name: "rad/(s.V)",
        base: Some([-1, -2, 2, 1, 0, 0, 0, 1]),
        display: &[("rpm/V", RPM_PER_RAD_S)],
    },
    UnitDef {
        name: "F",
        base: Some([-1, -2, 4, 2, 0, 0, 0, 0]),
        display: &[],
    },
    UnitDef {
        name: "J",
        base: Some([1, 2, -2, 0, 0, 0, 0, 0]),
        display: &[("Wh", 1.0 / 3600.0)],
    },
    UnitDef {
        name: "Ah",
        base: None,
        display: &[],
    },
];
