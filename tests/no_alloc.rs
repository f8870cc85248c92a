//! The hot path allocates nothing: fmi2DoStep and fmi3DoStep (and the
//! Set/Get of a few variables around them, as a master calls them) in every
//! control mode, counted by a global allocator that wraps the system's.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::c_char;

use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::types::fmi2Status::{self, fmi2OK};
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::guid;

struct Counting;

thread_local! {
    /// Only a test's own thread is counted, each on its own: the test
    /// harness's threads (output capture, slow-test reports) and the other
    /// tests, which run in parallel, allocate too.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    if COUNTED.try_with(|c| c.get()).unwrap_or(false) {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
    }
}

/// This thread's allocations so far.
fn allocations() -> usize {
    ALLOCATIONS.with(|n| n.get())
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        count();
        System.realloc(ptr, layout, size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

unsafe extern "C" fn quiet(
    _: fmi2ComponentEnvironment,
    _: fmi2String,
    _: fmi2Status,
    _: fmi2String,
    _: fmi2String,
) {
}

#[test]
fn do_step_does_not_allocate() {
    COUNTED.with(|c| c.set(true));
    type Fixed =
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
    type Variadic =
        unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    // SAFETY: a callback that reads only its fixed arguments may stand in for
    // the variadic logger type (x86-64 SysV passes them identically).
    let logger: fmi2CallbackLogger = Some(unsafe { std::mem::transmute::<Fixed, Variadic>(quiet as Fixed) });
    let callbacks = fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let guid = std::ffi::CString::new(guid::<Simulator>()).unwrap();
    for mode in [0, 1, 2] {
        // SAFETY: valid arguments as the standard describes them.
        unsafe {
            let c = fmi2Instantiate(
                c"hot".as_ptr() as *const c_char,
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            assert!(!c.is_null());
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
            let (mode_vr, z0_vr) = (0u32, 212u32);
            assert_eq!(fmi2SetInteger(c, &mode_vr, 1, &mode), fmi2OK);
            assert_eq!(fmi2SetReal(c, &z0_vr, 1, &5.0), fmi2OK);
            assert!(fmi2ExitInitializationMode(c) <= fmi2Status::fmi2Warning);
            let inputs = [100u32, 101, 102, 103, 104, 105, 109, 110, 111];
            let values = [290.0, 280.0, 290.0, 280.0, 290.0, 280.0, 10.0, 5.0, 5.0];
            let outputs = [1u32, 2, 3, 11, 12, 13, 17];
            let mut read = [0.0; 7];
            let mut t = 0.0;
            // One step first: lazily built state (if any) is not the hot path.
            assert_eq!(fmi2DoStep(c, t, 1e-3, 1), fmi2OK);
            t += 1e-3;
            let before = allocations();
            for _ in 0..2000 {
                assert_eq!(
                    fmi2SetReal(c, inputs.as_ptr(), inputs.len(), values.as_ptr()),
                    fmi2OK
                );
                assert_eq!(fmi2DoStep(c, t, 1e-3, 1), fmi2OK);
                assert_eq!(
                    fmi2GetReal(c, outputs.as_ptr(), outputs.len(), read.as_mut_ptr()),
                    fmi2OK
                );
                t += 1e-3;
            }
            let allocations = allocations() - before;
            fmi2FreeInstance(c);
            assert!(read.iter().all(|v| v.is_finite()));
            assert_eq!(
                allocations, 0,
                "control_mode {mode}: {allocations} allocations in 2000 steps"
            );
        }
    }
}

#[test]
fn fmi3_do_step_does_not_allocate() {
    use hexacopter::fmi3::ffi::*;
    use hexacopter::fmi3::types::{fmi3Status, FMI3_FALSE};
    COUNTED.with(|c| c.set(true));
    let token = std::ffi::CString::new(guid::<Simulator>()).unwrap();
    for mode in [0, 1, 2] {
        // SAFETY: valid arguments as the standard describes them (no logger).
        unsafe {
            let c = fmi3InstantiateCoSimulation(
                c"hot3".as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                FMI3_FALSE,
                std::ptr::null(),
                0,
                std::ptr::null_mut(),
                None,
                None,
            );
            assert!(!c.is_null());
            // FMI 3.0 numbers Int32 variables from 1000: control_mode is 1000.
            let (mode_vr, z0_vr) = (1000u32, 212u32);
            assert_eq!(fmi3SetInt32(c, &mode_vr, 1, &mode, 1), fmi3Status::OK);
            assert_eq!(fmi3SetFloat64(c, &z0_vr, 1, &5.0, 1), fmi3Status::OK);
            assert_eq!(
                fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                fmi3Status::OK
            );
            assert!(fmi3ExitInitializationMode(c) <= fmi3Status::Warning);
            let inputs = [100u32, 101, 102, 103, 104, 105, 109, 110, 111];
            let values = [290.0, 280.0, 290.0, 280.0, 290.0, 280.0, 10.0, 5.0, 5.0];
            let outputs = [1u32, 2, 3, 11, 12, 13, 17];
            let mut read = [0.0; 7];
            let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, 0.0);
            let mut t = 0.0;
            let mut step =
                |t: f64| fmi3DoStep(c, t, 1e-3, 1, &mut event, &mut terminate, &mut early, &mut last);
            assert_eq!(step(t), fmi3Status::OK);
            t += 1e-3;
            let before = allocations();
            for _ in 0..2000 {
                assert_eq!(
                    fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), values.as_ptr(), values.len()),
                    fmi3Status::OK
                );
                assert_eq!(step(t), fmi3Status::OK);
                assert_eq!(
                    fmi3GetFloat64(c, outputs.as_ptr(), outputs.len(), read.as_mut_ptr(), read.len()),
                    fmi3Status::OK
                );
                t += 1e-3;
            }
            let allocations = allocations() - before;
            fmi3FreeInstance(c);
            assert!(read.iter().all(|v| v.is_finite()));
            assert_eq!(
                allocations, 0,
                "control_mode {mode}: {allocations} allocations in 2000 FMI 3.0 steps"
            );
        }
    }
}

/// The estimator's step, with every sensor sampled at every step (each
/// sample fused), allocates nothing either: the filter's matrices live on
/// the stack.
#[test]
fn the_estimator_step_does_not_allocate() {
    use hexacopter::fmus::estimator::Estimator;
    let mut e = Estimator::default();
    e.initialize(0.0).unwrap();
    e.inputs.accel = [0.0, 0.0, 9.81];
    e.inputs.mag = [2e-5, 0.0, -4e-5];
    let mut t = 0.0;
    e.step(t, 4e-3).unwrap();
    t += 4e-3;
    assert!(e.started());
    COUNTED.with(|c| c.set(true));
    let before = allocations();
    for k in 0..2000 {
        let i = &mut e.inputs;
        (i.gps_sample_time, i.baro_sample_time, i.mag_sample_time) = (t, t, t);
        i.gps_position = [0.0, 0.0, 1e-3 * f64::from(k)];
        e.step(t, 4e-3).unwrap();
        t += 4e-3;
    }
    let allocations = allocations() - before;
    COUNTED.with(|c| c.set(false));
    assert!(e.estimate().position.iter().all(|x| x.is_finite()));
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in 2000 estimator steps"
    );
}
