//! Capability lists: each FMU's flags, with what each means for it, declared once
//! for both FMI versions. A flag both versions have is named as FMI 2.0 names it;
//! its FMI 3.0 name and value follow from the standard's renamings
//! ([`md::fmi3_counterpart`]). The model descriptions and the documents are built
//! from [`declared`], so what an FMU declares and what its documents say are the
//! same facts in either version.

use model_description as md;
use model_description::FmiVersion;

/// The FMI interfaces a capability flag is declared for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interfaces {
    /// Both the `ModelExchange` and the `CoSimulation` element.
    Both,
    /// The `ModelExchange` element only.
    ModelExchange,
    /// The `CoSimulation` element only.
    CoSimulation,
}

impl Interfaces {
    /// Whether the flag belongs to the `ModelExchange` element.
    pub fn model_exchange(self) -> bool {
        matches!(self, Self::Both | Self::ModelExchange)
    }

    /// Whether the flag belongs to the `CoSimulation` element.
    pub fn co_simulation(self) -> bool {
        matches!(self, Self::Both | Self::CoSimulation)
    }
}

/// The FMI versions a capability flag is declared in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Versions {
    /// Both: named as in FMI 2.0, it must have an FMI 3.0 counterpart.
    Both,
    /// FMI 2.0 only: a flag FMI 3.0 dropped.
    Fmi2,
    /// FMI 3.0 only: named as in FMI 3.0.
    Fmi3,
}

/// One capability flag of the model description and what it means for this FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Capability {
    /// The attribute name, as FMI 2.0 spells it (as FMI 3.0 does for an FMI 3.0 only flag).
    pub flag: &'static str,
    /// The elements that declare it.
    pub interfaces: Interfaces,
    /// The declared value (in FMI 2.0's sense for a flag of both versions).
    pub value: md::FlagValue,
    /// What the value means for a user of this FMU, in one sentence.
    pub meaning: &'static str,
    /// The versions that declare it.
    pub versions: Versions,
}

/// A Boolean capability flag of both versions.
pub const fn flag(
    flag: &'static str,
    interfaces: Interfaces,
    value: bool,
    meaning: &'static str,
) -> Capability {
    Capability {
        flag,
        interfaces,
        value: md::FlagValue::Bool(value),
        meaning,
        versions: Versions::Both,
    }
}

/// `maxOutputDerivativeOrder`, of both versions' `CoSimulation`.
pub const fn max_output_derivative_order(order: u32, meaning: &'static str) -> Capability {
    Capability {
        flag: "maxOutputDerivativeOrder",
        interfaces: Interfaces::CoSimulation,
        value: md::FlagValue::Count(order),
        meaning,
        versions: Versions::Both,
    }
}

impl Capability {
    /// The same flag, declared in FMI 2.0 only.
    pub const fn fmi2_only(self) -> Self {
        Self {
            versions: Versions::Fmi2,
            ..self
        }
    }

    /// The same flag, declared in FMI 3.0 only (and named as FMI 3.0 names it).
    pub const fn fmi3_only(self) -> Self {
        Self {
            versions: Versions::Fmi3,
            ..self
        }
    }

    /// The flag as `version` declares it, or None if that version does not.
    ///
    /// # Panics
    /// If a flag of both versions has no FMI 3.0 counterpart: the list must say
    /// it is FMI 2.0 only.
    pub fn in_version(&self, version: FmiVersion) -> Option<Declared> {
        let declared = |name, value| Declared {
            name,
            interfaces: self.interfaces,
            value,
            meaning: self.meaning,
        };
        match (self.versions, version) {
            (Versions::Both | Versions::Fmi2, FmiVersion::V2_0) | (Versions::Fmi3, FmiVersion::V3_0) => {
                Some(declared(self.flag, self.value))
            }
            (Versions::Both, FmiVersion::V3_0) => {
                let counterpart = md::fmi3_counterpart(self.flag).unwrap_or_else(|| {
                    panic!("{} has no FMI 3.0 counterpart: declare it fmi2_only()", self.flag)
                });
                Some(declared(counterpart.name(), counterpart.value(self.value)))
            }
            (Versions::Fmi2, FmiVersion::V3_0) | (Versions::Fmi3, FmiVersion::V2_0) => None,
        }
    }
}

/// A capability flag as one version declares it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Declared {
    /// The attribute name in that version.
    pub name: &'static str,
    /// The elements that declare it.
    pub interfaces: Interfaces,
    /// The attribute's value in that version.
    pub value: md::FlagValue,
    /// What it means for a user of this FMU.
    pub meaning: &'static str,
}

/// The flags of `capabilities` that `version` declares, in list order.
pub fn declared(capabilities: &[Capability], version: FmiVersion) -> Vec<Declared> {
    capabilities
        .iter()
        .filter_map(|c| c.in_version(version))
        .collect()
}
