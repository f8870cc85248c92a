//! The hot path allocates nothing: fmi2DoStep (and fmi2SetReal/fmi2GetReal of
//! a few variables around it, as a master calls them) in every control mode,
//! counted by a global allocator that wraps the system's.

use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::c_char;
use std::sync::atomic::{AtomicUsize, Ordering};

use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::types::fmi2Status::{self, fmi2OK};
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::guid;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Only the test's own thread is counted: the test harness's threads
    /// (output capture, slow-test reports) allocate too.
    static COUNTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

fn count() {
    if COUNTED.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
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
            let before = ALLOCATIONS.load(Ordering::Relaxed);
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
            let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
            fmi2FreeInstance(c);
            assert!(read.iter().all(|v| v.is_finite()));
            assert_eq!(
                allocations, 0,
                "control_mode {mode}: {allocations} allocations in 2000 steps"
            );
        }
    }
}
