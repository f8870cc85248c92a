//! The GUID, derived from the variable table's content.

use std::fmt::{self, Write};

use super::{Access, FmuModel, Variable};

/// A 128-bit FNV-1a hash of everything in the table that defines the interface
/// (names, value references, types, causalities, variabilities, units, start
/// values), formatted as a UUID: it changes when the interface changes, and only
/// then. FMI 2.0's `guid` and FMI 3.0's `instantiationToken` are this one string.
pub fn guid<M: FmuModel>() -> String {
    guid_of(&M::variables())
}

/// [`guid`] of the table `variables` of model `M`, already built (an FMU
/// instance's). Hashes as it formats, without a string per variable.
pub fn guid_of<M: FmuModel>(variables: &[Variable<M>]) -> String {
    let defaults = M::default();
    let mut hash = Fnv1a128::new();
    for v in variables {
        // Writing to the hash cannot fail.
        let _ = write!(
            hash,
            "{}|{}|{:?}|{:?}{}|{:?}|{}|{:?}|{:?}|{:?}|",
            v.name,
            v.value_reference,
            v.base_type(),
            v.causality,
            // The independent variable is a local to the boundary, not in the
            // table's causalities; FMI 2.0 leaves it implicit.
            if v.independent {
                " independent, implicit in FMI 2.0"
            } else {
                ""
            },
            v.variability,
            v.unit,
            v.display_unit,
            v.min,
            v.max,
        );
        // Outputs' values are not part of the interface; start values are.
        let _ = match v.access {
            _ if !v.is_settable() => Ok(()),
            Access::Real { get, .. } => write!(hash, "{:e}", get(&defaults)),
            Access::Integer { get, .. } => write!(hash, "{}", get(&defaults)),
            Access::Boolean { get, .. } => write!(hash, "{}", get(&defaults)),
        };
        // Each variable's text ends with a zero byte.
        hash.feed(0);
    }
    let h = format!("{:032x}", hash.0);
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

/// The 128-bit FNV-1a hash of the bytes written to it.
struct Fnv1a128(u128);

impl Fnv1a128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013b;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn feed(&mut self, byte: u8) {
        self.0 ^= u128::from(byte);
        self.0 = self.0.wrapping_mul(Self::PRIME);
    }
}

impl fmt::Write for Fnv1a128 {
    fn write_str(&mut self, text: &str) -> fmt::Result {
        text.bytes().for_each(|byte| self.feed(byte));
        Ok(())
    }
}
