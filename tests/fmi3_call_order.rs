//! FMI 3.0's rules on the order of calls, as the standard states them, at the
//! exported functions: fmi3SetTime only in Continuous-Time Mode and never
//! back before startTime, the last fmi3EnterEventMode or the second last
//! fmi3CompletedIntegratorStep (3.2.1); the state counts in Instantiated and
//! Event Mode (2.3); the clock
//! functions in the states where some clock may be asked (2.2.9, 2.3). Each
//! refusal is fmi3Error with a message naming the function and the reason,
//! after which the instance is Terminated (2.3); a restored FMU state brings
//! back the calls it was saved after. And the one leniency an importer needs:
//! a Get after a Set in Step Mode.

mod fmi3_common;

use std::ffi::CString;
use std::ptr::null;

use fmi3_common::{log_message, Log3};
use hexacopter::fmi3::ffi::*;
use hexacopter::fmi3::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, FmuModel};

const OK: fmi3Status = fmi3Status::OK;
const ERROR: fmi3Status = fmi3Status::Error;

/// An instance with its log; freed when dropped.
struct Fmu {
    instance: fmi3Instance,
    log: Box<Log3>,
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { fmi3FreeInstance(self.instance) };
    }
}

impl Fmu {
    /// An instance of `interface`, initialized from time 0 (hovering in
    /// the air: no ground contact), in Event Mode (Model Exchange) or Step
    /// Mode (Co-Simulation).
    fn initialized(model_exchange: bool) -> Self {
        let fmu = Self::instantiated(model_exchange);
        // SAFETY: a live instance; the arrays hold the counts given.
        unsafe {
            assert_eq!(fmi3EnterInitializationMode(fmu.instance, 0, 0.0, 0.0, 0, 0.0), OK);
            let (z0, contact) = (vr("z0"), vr("ground_contact"));
            assert_eq!(fmi3SetFloat64(fmu.instance, &z0, 1, &10.0, 1), OK);
            assert_eq!(fmi3SetBoolean(fmu.instance, &contact, 1, &0, 1), OK);
            assert_eq!(fmi3ExitInitializationMode(fmu.instance), OK);
        }
        fmu
    }

    fn instantiated(model_exchange: bool) -> Self {
        let log = Box::<Log3>::default();
        let name = CString::new("call_order").unwrap();
        let token = CString::new(guid::<Simulator>()).unwrap();
        // SAFETY: valid strings; the log outlives the instance (dropped after it).
        let instance = unsafe {
            if model_exchange {
                fmi3InstantiateModelExchange(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    0,
                    1,
                    log.environment(),
                    log_message(),
                )
            } else {
                fmi3InstantiateCoSimulation(
                    name.as_ptr(),
                    token.as_ptr(),
                    null(),
                    0,
                    1,
                    0,
                    0,
                    null(),
                    0,
                    log.environment(),
                    log_message(),
                    None,
                )
            }
        };
        assert!(!instance.is_null());
        Self { instance, log }
    }

    /// Model Exchange from Event Mode into Continuous-Time Mode.
    fn continuous(&self) {
        let mut flags = [0u8; 4];
        let mut next = 0.0;
        // SAFETY: a live instance; every pointer is to a local.
        unsafe {
            assert_eq!(
                fmi3UpdateDiscreteStates(
                    self.instance,
                    &mut flags[0],
                    &mut flags[1],
                    &mut flags[2],
                    &mut flags[3],
                    &mut flags[0],
                    &mut next
                ),
                OK
            );
            assert_eq!(fmi3EnterContinuousTimeMode(self.instance), OK);
        }
    }

    fn set_time(&self, time: f64) -> fmi3Status {
        // SAFETY: a live instance.
        unsafe { fmi3SetTime(self.instance, time) }
    }

    fn completed_step(&self) {
        let (mut event, mut terminate) = (0u8, 0u8);
        // SAFETY: a live instance; the pointers are to locals.
        let status = unsafe { fmi3CompletedIntegratorStep(self.instance, 1, &mut event, &mut terminate) };
        assert_eq!(status, OK);
    }

    fn get(&self, name: &str) -> (fmi3Status, f64) {
        let (vr, mut value) = (vr(name), f64::NAN);
        // SAFETY: a live instance; one value reference, one value.
        let status = unsafe { fmi3GetFloat64(self.instance, &vr, 1, &mut value, 1) };
        (status, value)
    }

    fn set(&self, name: &str, value: f64) -> fmi3Status {
        let vr = vr(name);
        // SAFETY: a live instance; one value reference, one value.
        unsafe { fmi3SetFloat64(self.instance, &vr, 1, &value, 1) }
    }

    /// The last error logged; asserts that there is one.
    fn error(&self) -> String {
        let messages = self.log.take();
        let last = messages
            .iter()
            .rev()
            .find(|m| m.status == ERROR)
            .unwrap_or_else(|| panic!("no error logged: {messages:?}"));
        last.text.clone()
    }

    /// Refused calls leave the instance Terminated: only fmi3Reset,
    /// fmi3SetFMUState and the like remain (fmi3Terminate is refused there).
    fn assert_terminated(&self) {
        // SAFETY: a live instance.
        assert_eq!(unsafe { fmi3Terminate(self.instance) }, ERROR);
        assert!(self.error().contains("not allowed in state Terminated"));
    }
}

/// The FMI 3.0 value reference of a variable by name.
fn vr(name: &str) -> fmi3ValueReference {
    Simulator::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .fmi3_value_reference()
}

#[test]
fn set_time_is_refused_in_event_mode() {
    let fmu = Fmu::initialized(true);
    assert_eq!(fmu.set_time(0.0), ERROR);
    assert_eq!(fmu.error(), "fmi3SetTime: not allowed in state EventMode");
    fmu.assert_terminated();
}

#[test]
fn set_time_goes_back_within_the_last_integrator_step_and_no_further() {
    let fmu = Fmu::initialized(true);
    fmu.continuous();
    for t in [0.1, 0.2] {
        assert_eq!(fmu.set_time(t), OK);
        fmu.completed_step();
    }
    // Back to an output point inside the last step, and to its start.
    assert_eq!(fmu.set_time(0.15), OK);
    assert_eq!(fmu.set_time(0.1), OK);
    assert_eq!(fmu.set_time(0.0999), ERROR);
    let why = fmu.error();
    assert!(
        why.starts_with(
            "fmi3SetTime: time = 0.0999 is before the second last fmi3CompletedIntegratorStep (at 0.1)"
        ),
        "{why}"
    );
    fmu.assert_terminated();
}

#[test]
fn set_time_never_goes_back_before_the_last_event_or_the_start() {
    let fmu = Fmu::initialized(true);
    fmu.continuous();
    assert_eq!(fmu.set_time(-1e-6), ERROR);
    assert!(fmu.error().contains("is before startTime (at 0)"));

    let fmu = Fmu::initialized(true);
    fmu.continuous();
    assert_eq!(fmu.set_time(0.3), OK);
    // SAFETY: a live instance.
    assert_eq!(unsafe { fmi3EnterEventMode(fmu.instance) }, OK);
    fmu.continuous();
    assert_eq!(fmu.set_time(0.3), OK);
    assert_eq!(fmu.set_time(0.29), ERROR);
    assert!(fmu
        .error()
        .contains("is before the last fmi3EnterEventMode (at 0.3)"));
}

#[test]
fn a_restored_fmu_state_brings_back_how_far_time_may_go_back() {
    let fmu = Fmu::initialized(true);
    fmu.continuous();
    for t in [0.1, 0.2] {
        assert_eq!(fmu.set_time(t), OK);
        fmu.completed_step();
    }
    let mut saved: fmi3FMUState = std::ptr::null_mut();
    // SAFETY: a live instance; the state is freed below.
    unsafe {
        assert_eq!(fmi3GetFMUState(fmu.instance, &mut saved), OK);
        assert_eq!(fmi3Reset(fmu.instance), OK);
    }
    let other = Fmu::initialized(true);
    other.continuous();
    // SAFETY: a live instance and a state of this FMU's Model Exchange.
    unsafe { assert_eq!(fmi3SetFMUState(other.instance, saved), OK) };
    assert_eq!(other.set_time(0.1), OK);
    assert_eq!(other.set_time(0.05), ERROR);
    assert!(other
        .error()
        .contains("second last fmi3CompletedIntegratorStep (at 0.1)"));
    // SAFETY: the state made above, freed once.
    unsafe { assert_eq!(fmi3FreeFMUState(fmu.instance, &mut saved), OK) };
}

/// The one leniency: 4.2.1 allows no fmi3Get{VariableType} after an
/// fmi3Set{VariableType} in Step Mode before the next fmi3DoStep, but
/// fmu-manipulation-toolbox 2.0's FMI 3.0 container reads its embedded FMUs'
/// outputs right after setting their inputs, before the first step
/// (tests/python/test_fmi3.py runs it): the values are returned as they are.
#[test]
fn get_after_set_in_step_mode_returns_the_values_as_they_are() {
    let fmu = Fmu::initialized(false);
    assert_eq!(fmu.set("motor_speed_cmd[1]", 400.0), OK);
    assert_eq!(fmu.get("motor_speed_cmd[1]"), (OK, 400.0));
    assert_eq!(fmu.get("z"), (OK, 10.0));
}

#[test]
fn the_state_counts_answer_in_instantiated_and_event_mode_only() {
    let count = |fmu: &Fmu| {
        let (mut nx, mut nz) = (0usize, 0usize);
        // SAFETY: a live instance; the pointers are to locals.
        unsafe {
            (
                fmi3GetNumberOfContinuousStates(fmu.instance, &mut nx),
                fmi3GetNumberOfEventIndicators(fmu.instance, &mut nz),
                nx,
            )
        }
    };
    let fmu = Fmu::instantiated(true);
    assert_eq!(count(&fmu), (OK, OK, 19));
    let fmu = Fmu::initialized(true);
    assert_eq!(count(&fmu), (OK, OK, 19));
    fmu.continuous();
    let mut nx = 0;
    // SAFETY: a live instance; the pointer is to a local.
    assert_eq!(
        unsafe { fmi3GetNumberOfContinuousStates(fmu.instance, &mut nx) },
        ERROR
    );
    assert_eq!(
        fmu.error(),
        "fmi3GetNumberOfContinuousStates: not allowed in state ContinuousTimeMode"
    );
}

#[test]
fn the_clock_functions_run_where_a_clock_could_be_asked() {
    let get_clock = |fmu: &Fmu| {
        // SAFETY: a live instance; no value references.
        unsafe { fmi3GetClock(fmu.instance, null(), 0, std::ptr::null_mut()) }
    };
    let get_shift = |fmu: &Fmu| {
        // SAFETY: a live instance; no value references.
        unsafe { fmi3GetShiftDecimal(fmu.instance, null(), 0, std::ptr::null_mut()) }
    };
    let fmu = Fmu::instantiated(true);
    assert_eq!(get_clock(&fmu), ERROR);
    assert_eq!(fmu.error(), "fmi3GetClock: not allowed in state Instantiated");
    let fmu = Fmu::initialized(true);
    assert_eq!(get_clock(&fmu), OK);
    assert_eq!(get_shift(&fmu), ERROR);
    assert_eq!(fmu.error(), "fmi3GetShiftDecimal: not allowed in state EventMode");
    // With a value reference, every call is refused: no clocks.
    let fmu = Fmu::initialized(true);
    let vr = 1;
    let mut value: fmi3Clock = 0;
    // SAFETY: a live instance; one value reference, one value.
    assert_eq!(unsafe { fmi3GetClock(fmu.instance, &vr, 1, &mut value) }, ERROR);
    assert!(fmu.error().contains("Clock"));
}
