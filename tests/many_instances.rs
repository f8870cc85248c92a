//! A thousand instances alive at once in one process, stepped in turn through
//! the exported `fmi2*` functions, each its own flight (control modes 0, 1 and
//! 2, its own set points and airframe mass): every instance's result is
//! bit-identical to the same flight flown by an instance alone, before or
//! after the others existed. They share the model's variable table and GUID
//! (`hexacopter::fmi2::shared`), and nothing else: no flight sees another's.

mod fmi_common;

use std::collections::HashMap;
use std::ffi::CString;
use std::ptr::null_mut;
use std::sync::OnceLock;

use fmi_common::{callbacks, Log};
use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::types::fmi2Status::*;
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, FmuModel};

/// Instances alive at once.
const INSTANCES: usize = 1000;
/// Communication step (s): one controller sample and one RK4 step.
const H: f64 = 1e-3;
/// Steps of each flight.
const STEPS: usize = 500;

/// The value reference of a variable, from a table built once.
fn vr(name: &str) -> fmi2ValueReference {
    static REFERENCES: OnceLock<HashMap<String, fmi2ValueReference>> = OnceLock::new();
    let references = REFERENCES.get_or_init(|| {
        Simulator::variables()
            .iter()
            .map(|v| (v.name.to_string(), v.value_reference))
            .collect()
    });
    *references
        .get(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// Flight `i`: its control mode, its mass and its inputs, all different
/// from its neighbours'.
struct Flight {
    mode: i32,
    mass: f64,
    inputs: Vec<(fmi2ValueReference, f64)>,
}

fn flight(i: usize) -> Flight {
    let offset = i as f64 * 1e-3;
    let (mode, inputs) = match i % 3 {
        0 => (
            0,
            (1..=6)
                .map(|k| (vr(&format!("motor_speed_cmd[{k}]")), 280.0 + offset + k as f64))
                .collect(),
        ),
        1 => (
            1,
            vec![
                (vr("z_ref"), 5.0 + offset),
                (vr("roll_ref"), 0.05),
                (vr("yaw_ref"), offset),
            ],
        ),
        _ => (
            2,
            vec![
                (vr("x_ref"), 3.0 + offset),
                (vr("y_ref"), -offset),
                (vr("z_ref"), 5.0),
            ],
        ),
    };
    Flight {
        mode,
        mass: 6.0 + 0.5 * offset,
        inputs,
    }
}

/// An instance and the log its logger writes to (dropped after the instance).
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
}

impl Fmu {
    /// Instantiated and initialized for `flight`, at z = 100 m.
    fn start(flight: &Flight) -> Self {
        let log = Box::new(Log::default());
        let functions = callbacks(&log);
        let guid = CString::new(guid::<Simulator>()).unwrap();
        // SAFETY: valid strings and callbacks; the FMU copies what it keeps,
        // and the Log outlives the instance (freed in `finish`). Every call on
        // `c` below is on this live instance, with arrays of the lengths given.
        unsafe {
            let c = fmi2Instantiate(
                c"many".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                c"".as_ptr(),
                &functions,
                FMI2_FALSE,
                FMI2_FALSE,
            );
            assert!(!c.is_null());
            assert_eq!(
                fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
            assert_eq!(fmi2SetInteger(c, &vr("control_mode"), 1, &flight.mode), fmi2OK);
            let parameters = [(vr("mass"), flight.mass), (vr("z0"), 100.0)];
            for (r, x) in parameters {
                assert_eq!(fmi2SetReal(c, &r, 1, &x), fmi2OK);
            }
            assert!(fmi2ExitInitializationMode(c) <= fmi2Warning, "{:?}", log.take());
            Self { c, log }
        }
    }

    /// Step `k` of `flight`; returns x, y, z, roll after it.
    fn step(&self, flight: &Flight, k: usize) -> [f64; 4] {
        let (refs, values): (Vec<_>, Vec<_>) = flight.inputs.iter().copied().unzip();
        let out = [vr("x"), vr("y"), vr("z"), vr("roll")];
        let mut y = [0.0; 4];
        // SAFETY: a live instance; each array holds the count passed.
        unsafe {
            assert_eq!(
                fmi2SetReal(self.c, refs.as_ptr(), refs.len(), values.as_ptr()),
                fmi2OK
            );
            assert_eq!(
                fmi2DoStep(self.c, k as f64 * H, H, FMI2_TRUE),
                fmi2OK,
                "{:?}",
                self.log.take()
            );
            assert_eq!(
                fmi2GetReal(self.c, out.as_ptr(), out.len(), y.as_mut_ptr()),
                fmi2OK
            );
        }
        y
    }

    /// The serialized FMU state (the whole model), then frees the instance.
    fn finish(self) -> Vec<u8> {
        let mut state: fmi2FMUstate = null_mut();
        let mut size = 0;
        // SAFETY: a live instance, freed once; valid out-pointers, a buffer
        // of `size` bytes; the snapshot is freed before the instance.
        unsafe {
            assert_eq!(fmi2GetFMUstate(self.c, &mut state), fmi2OK);
            assert_eq!(fmi2SerializedFMUstateSize(self.c, state, &mut size), fmi2OK);
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size),
                fmi2OK
            );
            assert_eq!(fmi2FreeFMUstate(self.c, &mut state), fmi2OK);
            fmi2FreeInstance(self.c);
            bytes
        }
    }
}

/// What a flight produced: its outputs after every step, and its final state.
#[derive(Debug, PartialEq)]
struct Record {
    outputs: Vec<u64>,
    state: Vec<u8>,
}

/// Flight `i` flown by an instance alone.
fn alone(i: usize) -> Record {
    let flight = flight(i);
    let fmu = Fmu::start(&flight);
    let outputs = (0..STEPS)
        .flat_map(|k| fmu.step(&flight, k).map(f64::to_bits))
        .collect();
    Record {
        outputs,
        state: fmu.finish(),
    }
}

#[test]
fn a_thousand_instances_stepped_in_turn_fly_as_if_alone() {
    // References before the crowd exists and after it is gone: instances
    // share nothing that a flight's results depend on, before or after.
    let probes = [0, 1, 2, INSTANCES / 2, INSTANCES - 1];
    let before: Vec<Record> = probes.iter().map(|&i| alone(i)).collect();

    let flights: Vec<Flight> = (0..INSTANCES).map(flight).collect();
    let fmus: Vec<Fmu> = flights.iter().map(Fmu::start).collect();
    let mut outputs: Vec<Vec<u64>> = (0..INSTANCES).map(|_| Vec::with_capacity(4 * STEPS)).collect();
    for k in 0..STEPS {
        for ((fmu, flight), out) in fmus.iter().zip(&flights).zip(&mut outputs) {
            out.extend(fmu.step(flight, k).map(f64::to_bits));
        }
    }
    let crowd: Vec<Record> = fmus
        .into_iter()
        .zip(outputs)
        .map(|(fmu, outputs)| Record {
            outputs,
            state: fmu.finish(),
        })
        .collect();

    for (&i, reference) in probes.iter().zip(&before) {
        assert!(
            crowd[i] == *reference,
            "instance {i} differs from its flight alone (before)"
        );
        assert!(
            alone(i) == *reference,
            "instance {i} alone after the crowd differs"
        );
    }
    for (i, record) in crowd.iter().enumerate() {
        assert!(record == &alone(i), "instance {i} differs from its flight alone");
    }
    // Independent flights, independent results: no two alike.
    for (i, pair) in crowd.windows(2).enumerate() {
        assert_ne!(
            pair[0].outputs,
            pair[1].outputs,
            "instances {i} and {} flew alike",
            i + 1
        );
    }
}
