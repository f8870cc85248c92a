//! The battery FMU: the pack of [`crate::energy::battery`] (cells in series,
//! an open-circuit voltage table per cell, a series resistance, one RC pair)
//! as a Co-Simulation FMU of its own. Its input is the current drawn from it
//! (A, positive discharging: the plant's bus current), its outputs the
//! terminal voltage, the state of charge, the energy drawn and the cut-off
//! flag.
//!
//! A step holds the current the importer set over its length and integrates
//! the pack exactly for it ([`Battery::step`]), so any communication step
//! gives the same state at the same time, but for round-off. The terminal
//! voltage is `n E(s) - I R_0 - v` with the current input `I` of the
//! communication point: it feeds through from the input, as the series
//! resistance makes it.
//!
//! The cut-off flag latches: it turns 1 once the terminal voltage, at the
//! current of each step just made, has been below `cells * cutoff_voltage`
//! at the communication points of `cutoff_time` seconds in a row (at
//! initialization, at rest, at once), and stays 1, since the voltage
//! recovering once the load drops does not recharge the pack. The delay
//! keeps a short sag under a peak load (a spin-up) from counting as empty.
//! The model does not disconnect the load: it goes on delivering what is
//! drawn.

mod table;

use serde::{Deserialize, Serialize};

use crate::energy::{Battery, BatteryParams};
use crate::fmi::fmu_state::SerializableModel;
use crate::fmus;
use crate::variables::{
    flag, max_output_derivative_order, Capability, DefaultExperiment, FmuInfo, Interfaces,
};

pub use table::{MODEL_IDENTIFIER, OCV_TABLE};

/// What the battery FMU says of itself.
pub const INFO: FmuInfo = FmuInfo {
    model_name: "Battery",
    model_identifier: MODEL_IDENTIFIER,
    description: "A battery pack as a Thevenin equivalent circuit (cells in series, an open-circuit voltage \
                  table per cell, series resistance, one RC pair), integrated exactly over each step for the \
                  held current: current in, terminal voltage, state of charge, energy drawn and a cut-off flag \
                  out. Preset: the Yuneec Typhoon H 4S 5400 mAh LiPo",
    interfaces: Interfaces::CoSimulation,
    capabilities: CAPABILITIES,
    default_experiment: DefaultExperiment {
        start: 0.0,
        stop: 1200.0,
        step: 0.01,
    },
};

/// The battery FMU's capability flags, in FMI 2.0 and FMI 3.0.
pub const CAPABILITIES: &[Capability] = &[
    fmus::SHARED_LIBRARY_ONLY,
    fmus::MANY_INSTANCES,
    fmus::NO_MEMORY_CALLBACKS,
    flag(
        "canGetAndSetFMUstate",
        Interfaces::CoSimulation,
        true,
        "The whole instance (state of charge, RC voltage, energy drawn, cut-off flag) is saved and restored bit \
         for bit.",
    ),
    flag(
        "canSerializeFMUstate",
        Interfaces::CoSimulation,
        true,
        "A saved state serializes to the same self-checking byte format as the hexacopter's.",
    ),
    flag(
        "providesDirectionalDerivative",
        Interfaces::CoSimulation,
        false,
        "No directional derivatives.",
    ),
    flag(
        "canHandleVariableCommunicationStepSize",
        Interfaces::CoSimulation,
        true,
        "Any communication step: each step is integrated exactly for its held current.",
    ),
    flag(
        "canInterpolateInputs",
        Interfaces::CoSimulation,
        false,
        "The current is held over a step.",
    )
    .fmi2_only(),
    max_output_derivative_order(0, "No output derivatives."),
    fmus::SYNCHRONOUS_STEPS,
    flag(
        "providesAdjointDerivatives",
        Interfaces::CoSimulation,
        false,
        "No adjoint derivatives either.",
    )
    .fmi3_only(),
    fmus::SCALARS_ONLY,
    fmus::NO_INTERMEDIATE_UPDATE,
    fmus::NO_EARLY_RETURN,
    fmus::NO_EARLY_RETURN_AFTER_UPDATE,
    flag(
        "hasEventMode",
        Interfaces::CoSimulation,
        false,
        "No events: the cut-off flag changes only inside fmi3DoStep.",
    )
    .fmi3_only(),
    flag(
        "providesEvaluateDiscreteStates",
        Interfaces::CoSimulation,
        false,
        "The discrete state (the cut-off flag) changes only inside fmi3DoStep.",
    )
    .fmi3_only(),
];

/// The Yuneec Typhoon H's flight battery: a 4S LiPo of 5400 mAh, 14.8 V
/// nominal, 79.9 Wh (Yuneec's specification). Its cells are given the
/// open-circuit curve and resistances of the polymer Li-ion cell of Chen and
/// Rincon-Mora (IEEE Trans. Energy Conversion 21(2), 2006), with the
/// resistance of a healthy pack of this size:
///
/// - `E(s) = -1.031 e^(-35 s) + 3.685 + 0.2156 s - 0.1178 s^2 + 0.3201 s^3`
///   (V) at `s = 0, 0.1, ..., 1`, to 0.1 mV;
/// - a series resistance of 5 mOhm a cell (healthy LiPo cells of 5 Ah read
///   3 to 8 mOhm; Chen and Rincon-Mora's phone cell, scaled to 5.4 Ah,
///   would be 11.7, a worn pack's), 0.020 ohm for four in series;
/// - their short RC pair in proportion: `R_1 / R_0` = 0.04669 / 0.07446 and
///   the time constant `R_1 C_1` = 0.04669 x 703.6 = 32.8 s, so 0.0125 ohm
///   and 2628 F;
/// - a cut-off of 3.3 V per cell, full at the start.
pub const TYPHOON_H_4S: BatteryParams = BatteryParams {
    cells: 4,
    capacity: 5.4,
    open_circuit_voltage: [
        2.654, 3.6746, 3.7250, 3.7477, 3.7729, 3.8034, 3.8411, 3.8880, 3.9460, 4.0170, 4.1029,
    ],
    series_resistance: 0.020,
    rc_resistance: 0.0125,
    rc_capacitance: 2628.0,
    cutoff_voltage: 3.3,
    initial_state_of_charge: 1.0,
};

/// How long the voltage must stay below the cut-off by default (s):
/// ArduPilot's `BATT_LOW_TIMER`.
pub const DEFAULT_CUTOFF_TIME: f64 = 10.0;

/// One battery instance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BatteryPack {
    /// Parameters, as set; the pack takes them at initialization.
    pub params: BatteryParams,
    /// The current drawn (input; A, positive discharging).
    pub current: f64,
    /// How long the terminal voltage must stay below the cut-off before the
    /// pack counts as cut off (s): a load's short sag (a spin-up) is not
    /// the end of the pack, as ArduPilot's `BATT_LOW_TIMER` has it.
    pub cutoff_time: f64,
    battery: Battery,
    /// The first communication point of the run of them at which the
    /// terminal voltage has been below the cut-off (s); None while it is not.
    below_since: Option<f64>,
    cut_off: bool,
    time: f64,
}

impl Default for BatteryPack {
    fn default() -> Self {
        Self {
            params: TYPHOON_H_4S,
            current: 0.0,
            cutoff_time: DEFAULT_CUTOFF_TIME,
            battery: Battery::new(TYPHOON_H_4S),
            below_since: None,
            cut_off: false,
            time: 0.0,
        }
    }
}

impl BatteryPack {
    /// Starts the pack at `start` (s) from its parameters: at its initial
    /// state of charge, at rest. An error names the parameter.
    pub fn initialize(&mut self, start: f64) -> Result<(), String> {
        self.params.validate_naming_the_table(OCV_TABLE)?;
        if !(self.cutoff_time.is_finite() && self.cutoff_time >= 0.0) {
            return Err(format!(
                "parameter cutoff_time = {} s is not finite and >= 0",
                self.cutoff_time
            ));
        }
        self.battery = Battery::new(self.params);
        // At rest the terminal voltage is the open-circuit one: a pack
        // below the cut-off there is empty, with no sag to wait out.
        self.cut_off = self.battery.is_cut_off();
        self.below_since = None;
        self.time = start;
        Ok(())
    }

    /// Delivers the input current from `time` for `h` (s), held. A current
    /// that is not finite is refused, changing nothing.
    pub fn step(&mut self, time: f64, h: f64) -> Result<(), String> {
        self.battery
            .step(self.current, h)
            .map_err(|e| format!("input {e}"))?;
        let end = time + h;
        self.below_since = if self.battery.is_cut_off() {
            self.below_since.or(Some(end))
        } else {
            None
        };
        if let Some(since) = self.below_since {
            // Times summed from steps may fall short of the delay by round-off.
            self.cut_off |= end - since >= self.cutoff_time * (1.0 - 1e-12);
        }
        self.time = end;
        Ok(())
    }

    /// The time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The pack's state.
    pub fn battery(&self) -> &Battery {
        &self.battery
    }

    /// The terminal voltage at the current input (V): the open-circuit
    /// voltage less the series resistance's drop at that current and the RC
    /// pair's voltage.
    pub fn voltage(&self) -> f64 {
        let b = &self.battery;
        b.open_circuit_voltage() - self.current * b.params.series_resistance - b.rc_voltage
    }

    /// Whether the pack has been cut off (latched).
    pub fn is_cut_off(&self) -> bool {
        self.cut_off
    }
}

impl SerializableModel for BatteryPack {
    fn check_restored(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!("time {} is not finite", self.time));
        }
        self.params.validate_naming_the_table(OCV_TABLE)?;
        let b = &self.battery;
        b.params
            .validate_naming_the_table(OCV_TABLE)
            .map_err(|e| format!("the pack's {e}"))?;
        for (name, value) in [
            ("state_of_charge", b.state_of_charge),
            ("rc_voltage", b.rc_voltage),
            ("energy_used", b.energy_used),
            ("the last step's current", b.current),
            (
                "the time the voltage fell below the cut-off",
                self.below_since.unwrap_or(0.0),
            ),
            ("cutoff_time", self.cutoff_time),
        ] {
            if !value.is_finite() {
                return Err(format!("{name} = {value} is not finite"));
            }
        }
        Ok(())
    }
}
