//! The hexacopter FMU: the simulator (plant and internal controller) with its
//! variable table, capability flags and FMU-state checks.

mod table;

use crate::fmi2::fmu_state::SerializableModel;
use crate::simulator::Simulator;
use crate::variables::{flag, Capability, DefaultExperiment, FmuInfo, Interfaces};
use model_description as md;

pub use table::MODEL_IDENTIFIER;

/// What the hexacopter FMU says of itself.
pub const INFO: FmuInfo = FmuInfo {
    model_name: "Hexacopter",
    model_identifier: MODEL_IDENTIFIER,
    description: "Hexacopter flight dynamics after Le & Nam (2015): quaternion Newton-Euler rigid body, \
                  six rotors (thrust C_T w^2, drag torque C_tau w^2, gyroscopic effect), RK4",
    interfaces: Interfaces::Both,
    capabilities: CAPABILITIES,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 30.0,
        step: 0.01,
    },
};

/// Every capability flag of `modelDescription.xml`. The `ModelExchange` and
/// `CoSimulation` elements are built from this list and the FMU's
/// `documentation/index.html` and `docs/interface.md` print it, so what the
/// FMU declares and what its documents say are the same facts.
pub const CAPABILITIES: &[Capability] = &[
    flag(
        "needsExecutionTool",
        Interfaces::Both,
        false,
        "The shared library is the whole FMU: no tool or licence server has to run beside it.",
    ),
    flag(
        "canBeInstantiatedOnlyOncePerProcess",
        Interfaces::Both,
        false,
        "Instances share no global state: any number can run in one process, also in parallel threads.",
    ),
    flag(
        "canNotUseMemoryManagementFunctions",
        Interfaces::Both,
        true,
        "The FMU allocates its own memory; the importer's allocateMemory and freeMemory callbacks are never called.",
    ),
    flag(
        "canGetAndSetFMUstate",
        Interfaces::Both,
        true,
        "fmi2GetFMUstate and fmi2SetFMUstate save and restore the whole instance; continuing from a restored \
         state repeats the original run bit for bit.",
    ),
    flag(
        "canSerializeFMUstate",
        Interfaces::Both,
        true,
        "A saved state serializes to a self-checking byte string (format version, GUID, checksum) that \
         fmi2DeSerializeFMUstate verifies before using it.",
    ),
    flag(
        "providesDirectionalDerivative",
        Interfaces::Both,
        true,
        "fmi2GetDirectionalDerivative gives exact tangents (forward-mode dual numbers) of the state derivatives \
         and of the attitude, thrust, torque, rotor speed and airspeed outputs, seeded on the 19 states and the \
         21 inputs motor_speed_cmd, wind, force_ext, torque_ext and rotor_health.",
    ),
    flag(
        "completedIntegratorStepNotNeeded",
        Interfaces::ModelExchange,
        true,
        "fmi2CompletedIntegratorStep does nothing and never requests an event; the quaternion is renormalized \
         at event iterations instead.",
    ),
    flag(
        "canHandleVariableCommunicationStepSize",
        Interfaces::CoSimulation,
        true,
        "Any communication step, changing from step to step: each is split into RK4 sub-steps of at most \
         integrator_max_step and ends exactly on its end time.",
    ),
    flag(
        "canInterpolateInputs",
        Interfaces::CoSimulation,
        true,
        "fmi2SetRealInputDerivatives makes motor_speed_cmd and the set-point inputs ramp linearly over the \
         next communication step; the wind, external loads and rotor health hold their values.",
    ),
    Capability {
        flag: "maxOutputDerivativeOrder",
        interfaces: Interfaces::CoSimulation,
        value: md::FlagValue::Count(1),
        meaning: "fmi2GetRealOutputDerivatives gives the first time derivative of the outputs that are continuous \
                  states (x ... r); higher orders are refused.",
    },
    flag(
        "canRunAsynchronuously",
        Interfaces::CoSimulation,
        false,
        "fmi2DoStep computes the whole step before it returns.",
    ),
];

impl SerializableModel for Simulator {
    fn check_restored(&self) -> Result<(), String> {
        let time = self.time();
        if !time.is_finite() {
            return Err(format!("time {time} is not finite"));
        }
        // The rigid-body state is not checked: a state the FMU wrote must load
        // again, even one whose motion overflowed; the checksum guards the bytes.
        let plant = self.plant();
        plant
            .airframe()
            .validate()
            .map_err(|e| format!("the plant's airframe is invalid: {e}"))?;
        let max_step = plant.max_step();
        if !(max_step.is_finite() && max_step > 0.0) {
            return Err(format!("the plant's integration step {max_step} is not positive"));
        }
        // The rotor states may be below 0 where a Model Exchange integrator
        // put them (fmi2SetContinuousStates takes any finite state): they
        // load again. The controller's commands never are.
        if let Some(w) = plant.rotor_speeds().iter().copied().find(|w| !w.is_finite()) {
            return Err(format!("rotor speed {w} is not finite"));
        }
        if let Some(w) = self
            .control()
            .rotor_speeds
            .iter()
            .copied()
            .find(|w| !(w.is_finite() && *w >= 0.0))
        {
            return Err(format!("rotor speed command {w} is not finite and >= 0"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{model_description, Interfaces};
    use model_description as md;

    /// A flag listed twice for one element would be set twice, the second
    /// value silently winning over the first.
    #[test]
    fn each_flag_is_listed_once_per_element() {
        for (element, applies) in [
            (
                "ModelExchange",
                Interfaces::model_exchange as fn(Interfaces) -> bool,
            ),
            ("CoSimulation", Interfaces::co_simulation),
        ] {
            let mut names: Vec<_> = CAPABILITIES
                .iter()
                .filter(|c| applies(c.interfaces))
                .map(|c| c.flag)
                .collect();
            let count = names.len();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), count, "a {element} flag is listed twice");
        }
    }

    #[test]
    fn the_elements_declare_exactly_the_listed_flags() {
        let sorted = |mut flags: Vec<(&'static str, md::FlagValue)>| {
            flags.sort_by_key(|(name, _)| *name);
            flags
        };
        let listed = |applies: fn(Interfaces) -> bool| {
            sorted(
                CAPABILITIES
                    .iter()
                    .filter(|c| applies(c.interfaces))
                    .map(|c| (c.flag, c.value))
                    .collect(),
            )
        };
        let md = model_description::<Simulator>();
        let me = md.model_exchange.expect("Model Exchange is offered");
        let cs = md.co_simulation.expect("Co-Simulation is offered");
        assert_eq!(sorted(me.flags()), listed(Interfaces::model_exchange));
        assert_eq!(sorted(cs.flags()), listed(Interfaces::co_simulation));
        // Every flag FMI 2.0 defines is declared explicitly, none left to the schema's default.
        assert_eq!(me.flags().len(), md::ModelExchange::flag_names().len());
        assert_eq!(cs.flags().len(), md::CoSimulation::flag_names().len());
    }
}
