//! A panic inside a call never crosses the C boundary: it becomes fmi2Fatal,
//! is logged, and leaves the instance in state Fatal.

use std::ffi::{c_char, c_void, CStr};

use crate::fmi::guard::guard;
use crate::fmi::instance::Instance;
use crate::fmi::logger::Logger;
use crate::fmi::states::{Interface, State};
use crate::fmi::status::Status;
use crate::fmi2::states::Call;
use crate::fmi2::types::fmi2Status::{self, fmi2Fatal};
use crate::fmi2::types::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2String};
use crate::variables::{FmuModel, Variable};

/// A model whose every step panics.
#[derive(Debug, Clone, Default)]
struct Panicking;

impl FmuModel for Panicking {
    const INFO: crate::variables::FmuInfo = crate::fmus::hexacopter::INFO;

    fn variables() -> Vec<Variable<Self>> {
        Vec::new()
    }
    fn initialize(&mut self, _: f64) -> Result<Vec<crate::variables::Notice>, String> {
        Ok(Vec::new())
    }
    fn step(&mut self, _: f64, _: f64) -> Result<(), String> {
        panic!("deliberate test panic")
    }
    fn time(&self) -> f64 {
        0.0
    }
    const STATE_COUNT: usize = 0;
    const EVENT_INDICATOR_COUNT: usize = 0;
    const LINEARIZED_INPUT_COUNT: usize = 0;
    const LINEARIZED_OUTPUT_COUNT: usize = 0;
    fn set_time(&mut self, _: f64) {}
    fn continuous_states(&self, _: &mut [f64]) {}
    fn set_continuous_states(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
    fn derivatives(&mut self, _: &mut [f64]) {}
    fn nominals(&self, _: &mut [f64]) {}
    fn event_indicators(&mut self, _: &mut [f64]) {}
    fn directional_derivative(&mut self, _: &[f64], _: &[f64], _: &mut [f64], _: &mut [f64]) {}
    fn event_update(&mut self) -> (bool, Option<f64>) {
        (false, None)
    }
}

/// The logger with its one variadic argument read as a sixth fixed one: the
/// FMU always passes "%s" and one string, which the x86-64 SysV convention
/// passes exactly like a fixed pointer argument.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _: fmi2String,
    status: fmi2Status,
    _: fmi2String,
    format: *const c_char,
    message: *const c_char,
) {
    let log = &mut *(env as *mut Vec<(fmi2Status, String)>);
    assert_eq!(CStr::from_ptr(format).to_str(), Ok("%s"));
    log.push((status, CStr::from_ptr(message).to_string_lossy().into_owned()));
}

#[test]
fn a_panic_becomes_fatal_and_is_logged() {
    let mut log: Vec<(fmi2Status, String)> = Vec::new();
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        *const c_char,
        *const c_char,
    );
    type Variadic =
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    // SAFETY: see `record`; only the representation of the pointer changes.
    let callback: fmi2CallbackLogger =
        Some(unsafe { std::mem::transmute::<Fixed, Variadic>(record as Fixed) });
    let logger = Logger::new(callback, &mut log as *mut _ as *mut c_void, "panics", false);
    let mut instance = Instance::<Panicking>::new(Interface::CoSimulation, logger);
    instance.state = State::StepComplete;
    let c = &mut instance as *mut Instance<Panicking> as *mut c_void;

    // SAFETY: `c` points to `instance`, alive for the whole test, used by this thread only.
    let status = std::panic::catch_unwind(|| unsafe {
        guard::<Panicking, Call>(c, Call::DoStep, |inst| inst.do_step(0.0, 0.1))
    });
    assert_eq!(status.ok(), Some(Status::Fatal), "the panic must not escape");
    assert_eq!(instance.state, State::Fatal);
    assert_eq!(log.len(), 1);
    assert_eq!(log[0].0, fmi2Fatal);
    assert!(
        log[0]
            .1
            .starts_with("fmi2DoStep: internal error (panic: deliberate test panic)"),
        "{}",
        log[0].1
    );
    // Nothing but freeing is allowed afterwards.
    assert_eq!(
        // SAFETY: as above.
        unsafe { guard::<Panicking, Call>(c, Call::DoStep, |inst| inst.do_step(0.0, 0.1)) },
        Status::Error
    );
}
