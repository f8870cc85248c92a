//! Eight instances stepped in eight threads through the exported `fmi2*`
//! functions (control modes 0, 1 and 2, different parameters and inputs) give
//! bit-identical results to the same eight runs done one after another: every
//! Real variable after every step (compared as f64 bits), the final
//! serialized FMU state, and what each instance logged.
//!
//! Two threaded variants: instances created, flown and freed inside their
//! threads, started together behind a barrier; and instances created on the
//! main thread, flown in lockstep by eight threads (a barrier every few
//! steps), then freed on the main thread.

mod fmi_common;

use std::ffi::CString;
use std::ptr::null_mut;
use std::sync::Barrier;

use fmi_common::{callbacks, Log};
use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::types::fmi2Status::*;
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, Access, FmuModel};

/// Communication step (s).
const H: f64 = 0.01;
/// Steps per flight: 10 s.
const STEPS: usize = 1000;
/// Steps between the lockstep barriers of the second variant.
const LOCKSTEP: usize = 25;

fn vr(name: &str) -> fmi2ValueReference {
    Simulator::variables()
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// Every Real variable of FMI 2.0 (outputs, state derivatives, inputs,
/// parameters; not `time`, which FMI 2.0 leaves implicit).
fn real_vrs() -> Vec<fmi2ValueReference> {
    Simulator::variables()
        .iter()
        .filter(|v| matches!(v.access, Access::Real { .. }) && !v.independent)
        .map(|v| v.value_reference)
        .collect()
}

/// One flight: control mode, parameters, and inputs as a function of time.
#[derive(Clone, Copy)]
struct Flight {
    mode: i32,
    parameters: &'static [(&'static str, f64)],
    inputs: fn(f64) -> Vec<(&'static str, f64)>,
}

const HOVER: f64 = 278.0; // about the hover speed of the default airframe (rad/s)

fn motors(speeds: [f64; 6]) -> Vec<(&'static str, f64)> {
    const NAMES: [&str; 6] = [
        "motor_speed_cmd[1]",
        "motor_speed_cmd[2]",
        "motor_speed_cmd[3]",
        "motor_speed_cmd[4]",
        "motor_speed_cmd[5]",
        "motor_speed_cmd[6]",
    ];
    NAMES.into_iter().zip(speeds).collect()
}

const FLIGHTS: [Flight; 8] = [
    Flight {
        mode: 0,
        parameters: &[],
        inputs: |_| motors([1.05 * HOVER; 6]),
    },
    Flight {
        mode: 1,
        parameters: &[],
        inputs: |t| {
            let roll = if t >= 1.0 { 0.1 } else { 0.0 };
            vec![
                ("z_ref", 3.0),
                ("roll_ref", roll),
                ("pitch_ref", 0.0),
                ("yaw_ref", 0.0),
            ]
        },
    },
    Flight {
        mode: 2,
        parameters: &[],
        inputs: |_| vec![("x_ref", 3.0), ("y_ref", 2.0), ("z_ref", 4.0), ("yaw_ref", 0.0)],
    },
    Flight {
        mode: 0,
        parameters: &[("mass", 5.5), ("z0", 2.0)],
        inputs: |t| {
            motors(std::array::from_fn(|i| {
                HOVER * (1.0 + 0.05 * (3.0 * t + i as f64).sin())
            }))
        },
    },
    Flight {
        mode: 1,
        parameters: &[("Kp_z", 2.0), ("mass", 7.0)],
        inputs: |t| {
            let yaw = if t >= 0.5 { 0.5 } else { 0.0 };
            vec![("z_ref", 2.0), ("yaw_ref", yaw)]
        },
    },
    Flight {
        mode: 2,
        parameters: &[("mass", 6.0), ("control_period", 2e-3)],
        inputs: |_| vec![("x_ref", -2.0), ("y_ref", 1.0), ("z_ref", 2.0)],
    },
    Flight {
        mode: 1,
        parameters: &[("integrator_max_step", 5e-4), ("z0", 1.0), ("g", 9.98)],
        inputs: |t| vec![("z_ref", 1.0 + 0.3 * t), ("pitch_ref", 0.05)],
    },
    Flight {
        mode: 2,
        parameters: &[("tilt_max", 0.2), ("Kp_x", 0.8)],
        inputs: |t| vec![("x_ref", 5.0), ("y_ref", 0.5 * t), ("z_ref", 5.0)],
    },
];

/// What a flight produced.
#[derive(Debug, PartialEq, Eq)]
struct Record {
    /// Every Real variable after every step, as bits.
    values: Vec<u64>,
    /// The serialized FMU state at the end.
    state: Vec<u8>,
    /// What the instance logged: (status, instance name, message).
    log: Vec<(i32, String, String)>,
}

/// An instance and the log its logger writes to.
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    name: String,
}

// SAFETY: an FMU instance has no thread affinity
// (canBeInstantiatedOnlyOncePerProcess="false", no global state); each Fmu
// is used by one thread at a time, and its Log (a RefCell) only from the
// thread that is calling into the instance.
unsafe impl Send for Fmu {}

impl Fmu {
    fn new(index: usize) -> Self {
        let log = Box::new(Log::default());
        let functions = callbacks(&log);
        let name = format!("thread{index}");
        let c_name = CString::new(name.clone()).unwrap();
        let guid = CString::new(guid::<Simulator>()).unwrap();
        // SAFETY: valid strings and callbacks; the FMU copies what it keeps,
        // and the Log outlives the instance (freed in `free`).
        let c = unsafe {
            fmi2Instantiate(
                c_name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                c"".as_ptr(),
                &functions,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null());
        Self { c, log, name }
    }

    fn set_reals(&self, pairs: &[(&str, f64)]) {
        let refs: Vec<_> = pairs.iter().map(|(n, _)| vr(n)).collect();
        let values: Vec<_> = pairs.iter().map(|(_, x)| *x).collect();
        // SAFETY: both arrays hold `refs.len()` elements.
        let status = unsafe { fmi2SetReal(self.c, refs.as_ptr(), refs.len(), values.as_ptr()) };
        assert_eq!(status, fmi2OK, "{:?}", self.log.take());
    }

    fn start(&self, flight: &Flight) {
        // SAFETY (every call on `self.c` below): a live instance owned by this thread.
        assert_eq!(
            unsafe { fmi2SetupExperiment(self.c, FMI2_FALSE, 0.0, 0.0, FMI2_TRUE, 20.0) },
            fmi2OK
        );
        assert_eq!(unsafe { fmi2EnterInitializationMode(self.c) }, fmi2OK);
        // SAFETY: one reference, one value.
        let status = unsafe { fmi2SetInteger(self.c, &vr("control_mode"), 1, &flight.mode) };
        assert_eq!(status, fmi2OK);
        self.set_reals(flight.parameters);
        // The paper's inertia (Izz > Ixx + Iyy) makes this a warning.
        assert!(
            unsafe { fmi2ExitInitializationMode(self.c) } <= fmi2Warning,
            "{:?}",
            self.log.take()
        );
    }

    /// Steps `from..to` of the flight, appending every Real after each step.
    fn fly(&self, flight: &Flight, refs: &[fmi2ValueReference], from: usize, to: usize, out: &mut Vec<u64>) {
        let mut values = vec![0.0; refs.len()];
        for k in from..to {
            let t = k as f64 * H;
            self.set_reals(&(flight.inputs)(t));
            assert_eq!(
                // SAFETY: a live instance owned by this thread.
                unsafe { fmi2DoStep(self.c, t, H, FMI2_TRUE) },
                fmi2OK,
                "{:?}",
                self.log.take()
            );
            // SAFETY: both arrays hold `refs.len()` elements.
            let status = unsafe { fmi2GetReal(self.c, refs.as_ptr(), refs.len(), values.as_mut_ptr()) };
            assert_eq!(status, fmi2OK);
            out.extend(values.iter().map(|x| x.to_bits()));
        }
    }

    fn serialized_state(&self) -> Vec<u8> {
        let mut state: fmi2FMUstate = null_mut();
        let mut size = 0;
        // SAFETY: valid out-pointers; the buffer holds `size` bytes; the
        // state is freed once.
        unsafe {
            assert_eq!(fmi2GetFMUstate(self.c, &mut state), fmi2OK);
            assert_eq!(fmi2SerializedFMUstateSize(self.c, state, &mut size), fmi2OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size),
                fmi2OK
            );
            assert_eq!(fmi2FreeFMUstate(self.c, &mut state), fmi2OK);
            bytes
        }
    }

    /// Frees the instance and returns the record.
    fn finish(self, values: Vec<u64>) -> Record {
        let state = self.serialized_state();
        // SAFETY: a live instance, freed once; the Log is dropped after.
        assert_eq!(unsafe { fmi2Terminate(self.c) }, fmi2OK);
        unsafe { fmi2FreeInstance(self.c) };
        let log = self
            .log
            .take()
            .into_iter()
            .map(|m| {
                assert_eq!(
                    m.instance, self.name,
                    "a message reached another instance's logger"
                );
                (m.status, m.instance, m.text)
            })
            .collect();
        Record { values, state, log }
    }
}

/// A whole flight on the current thread.
fn run(index: usize, refs: &[fmi2ValueReference]) -> Record {
    let flight = &FLIGHTS[index];
    let fmu = Fmu::new(index);
    fmu.start(flight);
    let mut values = Vec::with_capacity(STEPS * refs.len());
    fmu.fly(flight, refs, 0, STEPS, &mut values);
    fmu.finish(values)
}

fn check_against(sequential: &[Record], threaded: &[Record], variant: &str) {
    for (k, (a, b)) in sequential.iter().zip(threaded).enumerate() {
        assert_eq!(a.values.len(), b.values.len());
        if let Some(at) = a.values.iter().zip(&b.values).position(|(x, y)| x != y) {
            panic!(
                "{variant}: flight {k} differs at value {at} (step {}): {:e} vs {:e}",
                at / real_vrs().len(),
                f64::from_bits(a.values[at]),
                f64::from_bits(b.values[at])
            );
        }
        assert!(
            a.state == b.state,
            "{variant}: flight {k}: the final FMU states differ"
        );
        assert_eq!(a.log, b.log, "{variant}: flight {k}: the logs differ");
    }
}

#[test]
fn eight_threads_are_bit_identical_to_one_after_another() {
    let refs = real_vrs();
    assert!(refs.len() > 100);
    let sequential: Vec<Record> = (0..FLIGHTS.len()).map(|k| run(k, &refs)).collect();

    // The flights are really different, and the vehicles move.
    let z = refs.iter().position(|&r| r == vr("z")).unwrap();
    for (k, a) in sequential.iter().enumerate() {
        let z_end = f64::from_bits(a.values[(STEPS - 1) * refs.len() + z]);
        let z_start = f64::from_bits(a.values[z]);
        assert!(z_end != z_start, "flight {k} did not move: z = {z_end}");
        for b in &sequential[k + 1..] {
            assert!(a.values != b.values);
        }
    }

    // Variant 1: each thread creates, flies and frees its own instance.
    let barrier = Barrier::new(FLIGHTS.len());
    let threaded: Vec<Record> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..FLIGHTS.len())
            .map(|k| {
                let (refs, barrier) = (&refs, &barrier);
                s.spawn(move || {
                    barrier.wait();
                    run(k, refs)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    check_against(&sequential, &threaded, "threads");

    // Variant 2: created on this thread, flown in lockstep by eight threads,
    // freed on this thread.
    let fmus: Vec<Fmu> = (0..FLIGHTS.len()).map(Fmu::new).collect();
    let barrier = Barrier::new(FLIGHTS.len());
    let flown: Vec<(Fmu, Vec<u64>)> = std::thread::scope(|s| {
        let handles: Vec<_> = fmus
            .into_iter()
            .enumerate()
            .map(|(k, fmu)| {
                let (refs, barrier) = (&refs, &barrier);
                s.spawn(move || {
                    let flight = &FLIGHTS[k];
                    fmu.start(flight);
                    let mut values = Vec::with_capacity(STEPS * refs.len());
                    for from in (0..STEPS).step_by(LOCKSTEP) {
                        barrier.wait();
                        fmu.fly(flight, refs, from, (from + LOCKSTEP).min(STEPS), &mut values);
                    }
                    (fmu, values)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let lockstep: Vec<Record> = flown
        .into_iter()
        .map(|(fmu, values)| fmu.finish(values))
        .collect();
    check_against(&sequential, &lockstep, "lockstep");
    println!(
        "threads: {} flights x {STEPS} steps x {} Real variables, bit-identical in both threaded variants",
        FLIGHTS.len(),
        refs.len()
    );
}
