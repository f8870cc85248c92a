//! The units the variables use, with their SI base-unit exponents and display units.

/// A unit: its name, its exponents of (kg, m, s, A, K, mol, cd, rad), and
/// display units as (name, factor) with display value = factor * value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    /// Unit name as used in the variables' `unit` attribute.
    pub name: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub base: [i32; 8],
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
        base: [0; 8],
        display: &[],
    },
    UnitDef {
        name: "s",
        base: [0, 0, 1, 0, 0, 0, 0, 0],
        display: &[("ms", 1e3)],
    },
    UnitDef {
        name: "m",
        base: [0, 1, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "m/s",
        base: [0, 1, -1, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "m/s2",
        base: [0, 1, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "kg",
        base: [1, 0, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "kg.m2",
        base: [1, 2, 0, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "N",
        base: [1, 1, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "N.m",
        base: [1, 2, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "rad",
        base: [0, 0, 0, 0, 0, 0, 0, 1],
        display: &[("deg", DEG_PER_RAD)],
    },
    UnitDef {
        name: "rad/s",
        base: [0, 0, -1, 0, 0, 0, 0, 1],
        display: &[("rpm", RPM_PER_RAD_S), ("deg/s", DEG_PER_RAD)],
    },
    UnitDef {
        name: "N.s2/rad2",
        base: [1, 1, 0, 0, 0, 0, 0, -2],
        display: &[("N/rpm2", RAD_S_SQ_PER_RPM_SQ)],
    },
    UnitDef {
        name: "N.m.s2/rad2",
        base: [1, 2, 0, 0, 0, 0, 0, -2],
        display: &[("N.m/rpm2", RAD_S_SQ_PER_RPM_SQ)],
    },
    UnitDef {
        name: "1/s",
        base: [0, 0, -1, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "rad/s2",
        base: [0, 0, -2, 0, 0, 0, 0, 1],
        display: &[("deg/s2", DEG_PER_RAD)],
    },
    UnitDef {
        name: "1/s2",
        base: [0, 0, -2, 0, 0, 0, 0, 0],
        display: &[],
    },
    UnitDef {
        name: "N.m/rad",
        base: [1, 2, -2, 0, 0, 0, 0, -1],
        display: &[],
    },
    UnitDef {
        name: "N.m/(rad.s)",
        base: [1, 2, -3, 0, 0, 0, 0, -1],
        display: &[],
    },
    UnitDef {
        name: "N.m.s/rad",
        base: [1, 2, -1, 0, 0, 0, 0, -1],
        display: &[],
    },
    UnitDef {
        name: "rad.s/m",
        base: [0, -1, 1, 0, 0, 0, 0, 1],
        display: &[],
    },
    UnitDef {
        name: "rad.s2/m",
        base: [0, -1, 2, 0, 0, 0, 0, 1],
        display: &[],
    },
];
