//! The hexacopter FMU: the simulator (plant and internal controller) with its
//! variable table, capability flags and FMU-state checks.

mod table;

use crate::fmi::fmu_state::SerializableModel;
use crate::fmus::parameters::CONTROL_PERIOD_MIN;
use crate::fmus::{NO_EARLY_RETURN, NO_EARLY_RETURN_AFTER_UPDATE, NO_INTERMEDIATE_UPDATE};
use crate::simulator::Simulator;
use crate::variables::{
    flag, max_output_derivative_order, Capability, DefaultExperiment, FmuInfo, Interfaces,
};
use table::INTEGRATOR_STEP_MIN;

pub use table::{MODEL_IDENTIFIER, ROTOR_COMMANDS};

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

/// Every capability flag of `modelDescription.xml`, FMI 2.0 and FMI 3.0. The
/// `ModelExchange` and `CoSimulation` elements of both versions are built from
/// this list and the FMU's `documentation/index.html` and `docs/interface.md`
/// print it, so what the FMU declares and what its documents say are the same
/// facts. A meaning names the FMI 2.0 function where both versions have one.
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
    )
    .fmi2_only(),
    flag(
        "canGetAndSetFMUstate",
        Interfaces::Both,
        true,
        "fmi2GetFMUstate and fmi2SetFMUstate (fmi3GetFMUState, fmi3SetFMUState) save and restore the whole \
         instance; continuing from a restored state repeats the original run bit for bit.",
    ),
    flag(
        "canSerializeFMUstate",
        Interfaces::Both,
        true,
        "A saved state serializes to a self-checking byte string (format version, GUID, checksum) that \
         fmi2DeSerializeFMUstate (fmi3DeserializeFMUState) verifies before using it.",
    ),
    flag(
        "providesDirectionalDerivative",
        Interfaces::Both,
        true,
        "fmi2GetDirectionalDerivative (fmi3GetDirectionalDerivative) gives exact tangents (forward-mode dual numbers) of the state derivatives \
         and of the attitude, thrust, torque, rotor speed and airspeed outputs, seeded on the 19 states and the \
         21 inputs motor_speed_cmd, wind, force_ext, torque_ext and rotor_health.",
    ),
    flag(
        "completedIntegratorStepNotNeeded",
        Interfaces::ModelExchange,
        true,
        "fmi2CompletedIntegratorStep (fmi3CompletedIntegratorStep) does nothing and never requests an event; \
         the quaternion is renormalized at event iterations instead.",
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
         next communication step; the wind, external loads and rotor health hold their values. FMI 3.0 has \
         no input derivatives.",
    )
    .fmi2_only(),
    max_output_derivative_order(
        1,
        "fmi2GetRealOutputDerivatives (fmi3GetOutputDerivatives) gives the first time derivative of the outputs \
         that are continuous states (x ... r); higher orders are refused.",
    ),
    flag(
        "canRunAsynchronuously",
        Interfaces::CoSimulation,
        false,
        "fmi2DoStep computes the whole step before it returns.",
    )
    .fmi2_only(),
    flag(
        "providesAdjointDerivatives",
        Interfaces::Both,
        true,
        "fmi3GetAdjointDerivative gives the transposed products of the same exact derivatives, for the same \
         unknowns and knowns.",
    )
    .fmi3_only(),
    flag(
        "providesPerElementDependencies",
        Interfaces::Both,
        false,
        "Scalar variables only, no arrays: ModelStructure gives every dependency.",
    )
    .fmi3_only(),
    flag(
        "providesEvaluateDiscreteStates",
        Interfaces::Both,
        false,
        "The discrete states (the controller's and the sensors' samples) change only at events and inside \
         fmi3DoStep.",
    )
    .fmi3_only(),
    NO_INTERMEDIATE_UPDATE,
    NO_EARLY_RETURN,
    NO_EARLY_RETURN_AFTER_UPDATE,
    flag(
        "hasEventMode",
        Interfaces::CoSimulation,
        false,
        "Co-Simulation has no event mode: the controller's and the sensors' samples fall inside fmi3DoStep \
         on their own clocks, and no clocks are declared.",
    )
    .fmi3_only(),
];

impl SerializableModel for Simulator {
    fn check_restored(&self) -> Result<(), String> {
        let time = self.time();
        if !time.is_finite() {
            return Err(format!("time {time} is not finite"));
        }
        self.check_clocks(CONTROL_PERIOD_MIN)?;
        self.check_controller()?;
        // The rigid-body state is not checked: a state the FMU wrote must load
        // again, even one whose motion overflowed; the checksum guards the bytes.
        let plant = self.plant();
        plant
            .airframe()
            .validate()
            .map_err(|e| format!("the plant's airframe is invalid: {e}"))?;
        // Every step takes h / max_step sub-steps.
        let max_step = plant.max_step();
        if !(max_step.is_finite() && max_step >= INTEGRATOR_STEP_MIN) {
            return Err(format!(
                "the plant's integration step {max_step} is not finite and >= {INTEGRATOR_STEP_MIN:e}"
            ));
        }
        // The rotor states may be below 0 where a Model Exchange integrator
        // put them (fmi2SetContinuousStates takes any finite state): they
        // load again. The controller's commands never are.
        if let Some(w) = plant.rotor_speeds().iter().copied().find(|w| !w.is_finite()) {
            return Err(format!("rotor speed {w} is not finite"));
        }
        let bus = plant.surroundings().bus_voltage;
        if !(bus.is_finite() && bus >= 0.0) {
            return Err(format!("bus voltage {bus} V is not finite and >= 0"));
        }
        let limit = plant.airframe().motor_speed_max;
        if let Some(w) = plant
            .requested_rotor_speeds()
            .iter()
            .copied()
            .find(|w| !(*w >= 0.0 && *w <= limit))
        {
            return Err(format!(
                "requested rotor speed {w} is not in [0, motor_speed_max = {limit}]"
            ));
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
