//! One FMU instance: the model, the FMI state, the logger, and the checks the
//! standard asks for. Safe Rust: the C pointers were turned into slices and
//! strings by the version's `ffi` before anything here runs; the standard's
//! checks common to FMI 2.0 and 3.0 are here, once.

use super::call_history::CallHistory;
use super::logger::{Category, Logger};
use super::shared::SharedTable;
use super::states::{CallTable, Interface, State, Version};
use super::status::Status;
use crate::variables::{fmi2_value_reference, Access, BaseType, Causality, FmuModel, Variability, Variable};

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Error, Discard or Fatal.
    pub status: Status,
    /// Why, naming the variable or argument concerned.
    pub message: String,
}

/// Result of an instance method: the status of a successful call, or a failure.
pub type CallResult = Result<Status, Failure>;

/// A failure with status Error.
pub fn error(message: impl Into<String>) -> Failure {
    Failure {
        status: Status::Error,
        message: message.into(),
    }
}

/// Relative tolerance for comparing the importer's time with the instance's.
const TIME_TOLERANCE: f64 = 1e-9;

/// An FMU instance of model `M`.
pub struct Instance<M: FmuModel> {
    /// The model.
    pub model: M,
    /// The variable table, its lookup and the GUID, shared with the other
    /// instances of the model.
    pub(crate) table: SharedTable<M>,
    /// Current state of the standard's state machine.
    pub state: State,
    /// The interface kind.
    pub interface: Interface,
    /// The logger (whose callback says the FMI version the instance was
    /// created through).
    pub logger: Logger,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// A parameter changed since the model was last initialized.
    pub(crate) parameters_changed: bool,
    /// The earlier calls FMI 3.0's rule on fmi3SetTime looks back on.
    pub(crate) history: CallHistory,
}

impl<M: FmuModel> Instance<M> {
    /// A new instance in state Instantiated, of the version of its logger.
    pub fn new(interface: Interface, logger: Logger) -> Self {
        Self::with_table(interface, logger, SharedTable::acquire())
    }

    /// [`Self::new`] with the model's tables already acquired.
    pub(crate) fn with_table(interface: Interface, logger: Logger, table: SharedTable<M>) -> Self {
        Self {
            model: M::default(),
            table,
            state: State::Instantiated,
            interface,
            logger,
            start_time: 0.0,
            stop_time: None,
            parameters_changed: true,
            history: CallHistory::default(),
        }
    }

    /// The FMI version the instance was created through: its logger's.
    #[inline]
    pub fn version(&self) -> Version {
        self.logger.version()
    }

    /// Checks that `call` is legal in the current state.
    // Always inlined, so that each exported function tests its own call's
    // constant mask (the state check runs in every fmi2DoStep).
    #[inline(always)]
    pub fn check_state<C: CallTable>(&self, call: C) -> Result<(), Failure> {
        if let Some(interface) = call.interface().filter(|&i| i != self.interface) {
            return Err(error(format!("only for {interface:?} instances")));
        }
        if call.is_legal_in(self.state) {
            Ok(())
        } else {
            Err(error(format!(
                "not allowed in state {}",
                self.version().state_name(self.state)
            )))
        }
    }

    /// Logs a life-cycle message in logEvents.
    pub fn log_event<C: CallTable>(&self, call: C, message: &str) {
        self.logger.log_in(
            Category::Events,
            Status::OK,
            &format!("{}: {message}", call.name()),
        );
    }

    /// fmi2SetupExperiment; fmi3EnterInitializationMode's arguments.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> CallResult {
        let _ = tolerance; // fixed-step RK4: the tolerance does not apply
        if !start.is_finite() {
            return Err(error(format!("startTime = {start} is not finite")));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(error(format!("stopTime = {stop} is before startTime = {start}")));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        Ok(Status::OK)
    }

    /// fmi2EnterInitializationMode, fmi3EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.state = State::InitializationMode;
        self.parameters_changed = true;
        Ok(Status::OK)
    }

    /// fmi2ExitInitializationMode: builds the model from the parameters and
    /// reports invalid ones (error) and implausible ones (warning).
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        let notices = self.model.initialize(self.start_time).map_err(error)?;
        self.parameters_changed = false;
        self.state = match self.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        let call = self.version().function("ExitInitializationMode");
        for notice in &notices {
            let message = format!("{call}: {}", notice.message);
            if notice.warning {
                self.logger.log(Status::Warning, &message);
            } else {
                self.logger.log_in(Category::Events, Status::OK, &message);
            }
        }
        Ok(if notices.iter().any(|n| n.warning) {
            Status::Warning
        } else {
            Status::OK
        })
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.state = State::Terminated;
        Ok(Status::OK)
    }

    /// fmi2Reset: every variable back to its default, as after fmi2Instantiate.
    pub fn reset(&mut self) -> CallResult {
        self.model = M::default();
        self.state = State::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        self.parameters_changed = true;
        self.history = CallHistory::default();
        Ok(Status::OK)
    }

    /// The index into the table of the variable of type `base` that this
    /// version calls `vr` (FMI 3.0 numbers Int32 and Boolean variables in
    /// blocks of their own: `variables::value_reference`). FMI 2.0's model
    /// description leaves the independent variable implicit
    /// (`model_description::fmi2`), so its value reference is none there.
    #[inline]
    fn index(&self, base: BaseType, vr: u32) -> Option<usize> {
        let version = self.version();
        let vr = match version {
            Version::Fmi2 => vr,
            Version::Fmi3 => fmi2_value_reference(base, vr)?,
        };
        let index = self.table.lookup[base as usize]
            .get(vr as usize)
            .copied()
            .flatten()? as usize;
        (version == Version::Fmi3 || !self.table.variables[index].independent).then_some(index)
    }

    pub(crate) fn find(&self, base: BaseType, vr: u32) -> Result<&Variable<M>, Failure> {
        self.index(base, vr)
            .map(|i| &self.table.variables[i])
            .ok_or_else(|| {
                error(format!(
                    "unknown {} value reference {vr}",
                    self.version().type_name(base)
                ))
            })
    }

    /// Before reading values in initialization mode, rebuild the model so that
    /// outputs reflect parameters set since.
    /// In Model Exchange, the inputs set since act at once: the outputs they
    /// feed through to are read consistent with them ([`FmuModel::apply_inputs`]).
    fn refresh_for_read(&mut self) -> Result<(), Failure> {
        if self.state == State::InitializationMode && self.parameters_changed {
            self.model.initialize(self.start_time).map_err(error)?;
            self.parameters_changed = false;
        }
        if self.interface == Interface::ModelExchange
            && matches!(
                self.state,
                State::InitializationMode | State::EventMode | State::ContinuousTimeMode
            )
        {
            self.model.apply_inputs();
        }
        Ok(())
    }

    /// fmi2GetReal / fmi2GetInteger / fmi2GetBoolean, through `read` which
    /// picks the value of the right type out of a variable's accessor.
    pub fn get<T>(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        values: &mut [T],
        read: impl Fn(&Access<M>, &M) -> Option<T>,
    ) -> CallResult {
        self.refresh_for_read()?;
        for (vr, value) in vrs.iter().zip(values.iter_mut()) {
            let v = self.find(base, *vr)?;
            *value = read(&v.access, &self.model).expect("lookup is per base type");
        }
        Ok(Status::OK)
    }

    /// Whether `v` may be written in the current state (FMI 2.0 Table in 4.2.4
    /// and the notes on causality, variability and initial).
    fn check_writable(&self, v: &Variable<M>) -> Result<(), Failure> {
        let why = match (v.causality, self.state) {
            (Causality::Output, _) => Some("an output".to_string()),
            (Causality::Local, _) => Some("computed by the model".to_string()),
            (Causality::Input, _) => None,
            (Causality::Parameter, State::Instantiated | State::InitializationMode) => None,
            (Causality::Parameter, State::ContinuousTimeMode) => {
                Some("a parameter, which cannot change in state ContinuousTimeMode".to_string())
            }
            (Causality::Parameter, _) if v.variability == Variability::Tunable => None,
            (Causality::Parameter, state) => Some(format!(
                "a fixed parameter, which cannot change in state {}",
                self.version().state_name(state)
            )),
        };
        match why {
            None => Ok(()),
            Some(why) => Err(error(format!("cannot set {}: it is {why}", v.name))),
        }
    }

    /// fmi2SetReal / fmi2SetInteger / fmi2SetBoolean, with `convert` from the
    /// C value (fmi2Boolean is an int, fmi3Boolean a bool). Every value is checked
    /// (known reference, writable now, finite, within min/max) before any is
    /// stored, so a rejected call changes nothing.
    pub fn set<C: Copy, T: Copy + Into<f64> + std::fmt::Display>(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        values: &[C],
        convert: impl Fn(C) -> T,
        write: impl Fn(&Access<M>, &mut M, T),
    ) -> CallResult {
        for (vr, &raw) in vrs.iter().zip(values) {
            let value = convert(raw);
            let v = self.find(base, *vr)?;
            self.check_writable(v)?;
            let x: f64 = value.into();
            if !x.is_finite() {
                return Err(error(format!(
                    "cannot set {} to {value}: not a finite number",
                    v.name
                )));
            }
            if v.min.is_some_and(|min| x < min) || v.max.is_some_and(|max| x > max) {
                return Err(error(format!(
                    "cannot set {} to {value}: outside [{}, {}]",
                    v.name,
                    v.min.unwrap_or(f64::NEG_INFINITY),
                    v.max.unwrap_or(f64::INFINITY)
                )));
            }
        }
        for (vr, &raw) in vrs.iter().zip(values) {
            let value = convert(raw);
            let index = self.index(base, *vr).expect("checked above");
            let v = &self.table.variables[index];
            if v.causality == Causality::Parameter {
                self.parameters_changed = true;
            }
            // A value set without a derivative holds over the step.
            if let Some(set_slope) = v.set_slope {
                set_slope(&mut self.model, 0.0);
            }
            write(&v.access, &mut self.model, value);
        }
        Ok(Status::OK)
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, current: f64, h: f64) -> CallResult {
        let time = self.model.time();
        // Relative to the time only: a tolerance growing with h would let a
        // large step start anywhere.
        if !current.is_finite() || (current - time).abs() > TIME_TOLERANCE * time.abs().max(1.0) {
            return Err(error(format!(
                "currentCommunicationPoint = {current} does not match the FMU's time {time}"
            )));
        }
        // `h < INFINITY` is `is_finite` once h > 0, in one comparison rather
        // than the bit tests the pair compiled to, at every step.
        if !(h > 0.0 && h < f64::INFINITY) {
            return Err(error(format!(
                "communicationStepSize = {h} must be finite and > 0"
            )));
        }
        if let Some(stop) = self.stop_time {
            if current + h > stop + TIME_TOLERANCE * stop.abs().max(h).max(1.0) {
                return Err(error(format!(
                    "step to {} would pass stopTime = {stop}",
                    current + h
                )));
            }
        }
        self.model.step(current, h).map_err(|message| {
            self.state = State::Error;
            error(message)
        })?;
        Ok(Status::OK)
    }

    /// Time of the last completed step (s).
    pub fn time(&self) -> f64 {
        self.model.time()
    }
}
