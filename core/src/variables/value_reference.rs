//! The value references of FMI 3.0. FMI 2.0 keeps them unique per base type
//! (`fmi2GetInteger` and `fmi2GetReal` may both take 1), FMI 3.0 across all types
//! (its `ModelStructure` names variables by value reference alone). The tables
//! keep their FMI 2.0 numbers; FMI 3.0 takes them as they are for Float64, and
//! moves Int32 and Boolean variables to blocks of their own, so that no FMI 2.0
//! number changes and none collides in FMI 3.0.

use super::{BaseType, Variable};

/// Size of each type's block of FMI 3.0 value references: a table's FMI 2.0
/// value references are below it (tests/variable_table.rs checks every table).
pub const FMI3_BLOCK: u32 = 1000;

impl BaseType {
    /// Where this type's FMI 3.0 value references start: Float64 at 0 (its FMI
    /// 2.0 numbers unchanged), Int32 at 1000, Boolean at 2000.
    pub const fn fmi3_offset(self) -> u32 {
        match self {
            Self::Real => 0,
            Self::Integer => FMI3_BLOCK,
            Self::Boolean => 2 * FMI3_BLOCK,
        }
    }
}

impl<M> Variable<M> {
    /// The variable's value reference in FMI 3.0: its FMI 2.0 one plus its type's offset.
    pub fn fmi3_value_reference(&self) -> u32 {
        self.base_type().fmi3_offset() + self.value_reference
    }
}

/// The FMI 2.0 value reference (the table's) of the variable of type `base` that
/// FMI 3.0 calls `fmi3`, or None if no variable of that type can have it: what the
/// FMI 3.0 boundary looks variables up by (`fmi3GetInt32` of 1000 is the table's
/// Integer 0).
pub fn fmi2_value_reference(base: BaseType, fmi3: u32) -> Option<u32> {
    fmi3.checked_sub(base.fmi3_offset()).filter(|vr| *vr < FMI3_BLOCK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi3_references_map_back_to_the_table_per_type() {
        assert_eq!(fmi2_value_reference(BaseType::Real, 7), Some(7));
        assert_eq!(fmi2_value_reference(BaseType::Integer, 1000), Some(0));
        assert_eq!(fmi2_value_reference(BaseType::Integer, 7), None);
        assert_eq!(fmi2_value_reference(BaseType::Boolean, 2001), Some(1));
        assert_eq!(fmi2_value_reference(BaseType::Boolean, 1001), None);
        assert_eq!(fmi2_value_reference(BaseType::Boolean, 3000), None);
        // A Float64 reference in another type's block names no Float64.
        assert_eq!(fmi2_value_reference(BaseType::Real, 1000), None);
    }
}
