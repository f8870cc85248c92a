//! The GUID, derived from the variable table's content.

use super::{Access, FmuModel};

/// A 128-bit FNV-1a hash of everything in the table that defines the interface
/// (names, value references, types, causalities, variabilities, units, start
/// values), formatted as a UUID: it changes when the interface changes, and only then.
pub fn guid<M: FmuModel>() -> String {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;
    let defaults = M::default();
    let mut hash = OFFSET;
    let mut feed = |text: &str| {
        for byte in text.bytes().chain([0]) {
            hash ^= u128::from(byte);
            hash = hash.wrapping_mul(PRIME);
        }
    };
    for v in M::variables() {
        // Outputs' values are not part of the interface; start values are.
        let start = match v.access {
            _ if !v.is_settable() => String::new(),
            Access::Real { get, .. } => format!("{:e}", get(&defaults)),
            Access::Integer { get, .. } => get(&defaults).to_string(),
            Access::Boolean { get, .. } => get(&defaults).to_string(),
        };
        feed(&format!(
            "{}|{}|{:?}|{:?}|{:?}|{}|{:?}|{:?}|{:?}|{}",
            v.name,
            v.value_reference,
            v.base_type(),
            v.causality,
            v.variability,
            v.unit,
            v.display_unit,
            v.min,
            v.max,
            start
        ));
    }
    let h = format!("{hash:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}
