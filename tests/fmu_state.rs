//! FMU state (canGetAndSetFMUstate, canSerializeFMUstate): a restored state
//! continues bit for bit, in the same or a fresh instance, and no byte string
//! makes fmi2DeSerializeFMUstate do anything but accept a valid state or fail
//! with fmi2Error and a message naming the cause.
//!
//! The trajectories and the fuzzing go through the generic `Instance` (safe
//! Rust); the pointer handling and the logged messages through the exported
//! functions, with a logger that reads the FMU's `"%s"` argument as a sixth
//! fixed parameter (ABI-compatible on x86-64 SysV for pointer arguments).

use std::cell::RefCell;
use std::ffi::{c_void, CStr, CString};
use std::ptr::null_mut;

use hexacopter::control::{ControlMode, Setpoints};
use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::fmu_state::{fnv1a64, FORMAT_VERSION, HEADER_LEN, MAGIC};
use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::logger::Logger;
use hexacopter::fmi2::states::{Interface, State};
use hexacopter::fmi2::status::Status;
use hexacopter::fmi2::types::fmi2Status::{self, *};
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, Access, Causality, FmuModel};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

type Inst = Instance<Simulator>;

/// Communication step (s) of the trajectory tests.
const H: f64 = 0.01;
/// Steps in 5 s.
const FIVE_SECONDS: usize = 500;

// ---------------------------------------------------------------- through Instance

fn instance(interface: Interface) -> Inst {
    Instance::new(interface, Logger::new(None, null_mut(), "test", false))
}

/// One of the flights: parameters and inputs as a function of time.
#[derive(Clone, Copy, Debug)]
enum Flight {
    /// Mode 0, the same speeds throughout (2 % above hover).
    ConstantSpeeds,
    /// Mode 0, six different speeds changing at every step.
    VaryingSpeeds,
    /// Mode 1, attitude and altitude steps (like paper section 4.1).
    Attitude,
    /// Mode 2, a position set point (like paper section 4.2).
    Position,
}

impl Flight {
    fn inputs(self, t: f64, inputs: &mut Setpoints) {
        let hover = hexacopter::model::Airframe::default().hover_speed();
        match self {
            Flight::ConstantSpeeds => inputs.motor_speeds = [1.02 * hover; 6],
            Flight::VaryingSpeeds => {
                inputs.motor_speeds =
                    std::array::from_fn(|i| hover * (1.01 + 0.01 * (3.0 * t + i as f64).sin()))
            }
            Flight::Attitude => {
                inputs.z = 8.0;
                inputs.roll = if t >= 6.0 { -0.17 } else { 0.0 };
                inputs.pitch = if t >= 7.0 { 0.17 } else { 0.0 };
                inputs.yaw = if t >= 8.0 { 0.5 } else { 0.0 };
            }
            Flight::Position => {
                (inputs.x, inputs.y, inputs.z) = (10.0, 5.0, 5.0);
                inputs.yaw = if t >= 7.0 { 0.3 } else { 0.0 };
            }
        }
    }

    fn mode(self) -> ControlMode {
        match self {
            Flight::ConstantSpeeds | Flight::VaryingSpeeds => ControlMode::MotorSpeeds,
            Flight::Attitude => ControlMode::Attitude,
            Flight::Position => ControlMode::Position,
        }
    }

    /// An instance initialized for this flight at t = 0, with a stop time.
    fn start(self) -> Inst {
        let mut inst = instance(Interface::CoSimulation);
        inst.setup_experiment(None, 0.0, Some(20.0)).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.model.params.control_mode = self.mode();
        inst.exit_initialization_mode().unwrap();
        inst
    }
}

/// Every Real output after each of `n` steps, as bits.
fn fly(inst: &mut Inst, flight: Flight, n: usize) -> Vec<Vec<u64>> {
    let outputs: Vec<_> = Simulator::variables()
        .into_iter()
        .filter(|v| v.causality == Causality::Output)
        .filter_map(|v| match v.access {
            Access::Real { get, .. } => Some(get),
            _ => None,
        })
        .collect();
    assert!(outputs.len() > 30);
    (0..n)
        .map(|_| {
            let t = inst.time();
            flight.inputs(t, &mut inst.model.inputs);
            inst.do_step(t, H).unwrap();
            outputs.iter().map(|get| get(&inst.model).to_bits()).collect()
        })
        .collect()
}

fn serialize(inst: &Inst) -> Vec<u8> {
    let saved = inst.get_fmu_state();
    let mut bytes = vec![0; inst.serialized_fmu_state_size(&saved).unwrap()];
    inst.serialize_fmu_state(&saved, &mut bytes).unwrap();
    bytes
}

const FLIGHTS: [Flight; 4] = [
    Flight::ConstantSpeeds,
    Flight::VaryingSpeeds,
    Flight::Attitude,
    Flight::Position,
];

#[test]
fn restoring_repeats_the_continuation_bit_for_bit_in_every_mode() {
    for flight in FLIGHTS {
        let mut inst = flight.start();
        fly(&mut inst, flight, FIVE_SECONDS);
        let saved = inst.get_fmu_state();
        let a = fly(&mut inst, flight, FIVE_SECONDS);
        let end_a = serialize(&inst);
        inst.set_fmu_state(&saved).unwrap();
        assert_eq!(inst.time(), saved.model().time(), "{flight:?}");
        let b = fly(&mut inst, flight, FIVE_SECONDS);
        assert!(a == b, "{flight:?}: the restored run differs");
        // Not only the outputs: the whole state (controller memory, clocks) is identical.
        assert!(end_a == serialize(&inst), "{flight:?}: final states differ");
        assert_ne!(a.first(), a.last(), "{flight:?}: the vehicle should move");
    }
}

#[test]
fn a_fresh_instance_continues_a_deserialized_state_identically() {
    for flight in FLIGHTS {
        let mut original = flight.start();
        fly(&mut original, flight, FIVE_SECONDS);
        let bytes = serialize(&original);
        let expected = fly(&mut original, flight, FIVE_SECONDS);

        let mut fresh = instance(Interface::CoSimulation);
        let state = fresh.deserialize_fmu_state(&bytes).unwrap();
        fresh.set_fmu_state(&state).unwrap();
        assert_eq!(fresh.state, State::StepComplete);
        assert!(fly(&mut fresh, flight, FIVE_SECONDS) == expected, "{flight:?}");
        assert!(serialize(&fresh) == serialize(&original), "{flight:?}");
    }
}

#[test]
fn the_fmi_level_state_is_restored() {
    // Saved before initialization: restoring brings back Instantiated, so the
    // life cycle starts over; the stop time comes along.
    let mut inst = instance(Interface::CoSimulation);
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    let before = inst.get_fmu_state();
    assert_eq!(before.state(), State::Instantiated);
    inst.enter_initialization_mode().unwrap();
    inst.model.params.control_mode = ControlMode::Position;
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.5).unwrap();
    let stepping = inst.get_fmu_state();
    inst.terminate().unwrap();
    assert_eq!(inst.state, State::Terminated);

    inst.set_fmu_state(&stepping).unwrap();
    assert_eq!(inst.state, State::StepComplete);
    assert_eq!(inst.time(), 0.5);
    let past_stop = inst.do_step(0.5, 0.6).unwrap_err();
    assert!(
        past_stop.message.contains("stopTime = 1"),
        "{}",
        past_stop.message
    );
    inst.do_step(0.5, 0.5).unwrap();

    inst.set_fmu_state(&before).unwrap();
    assert_eq!(inst.state, State::Instantiated);
    assert_eq!(inst.model.params.control_mode, ControlMode::MotorSpeeds);
    assert_eq!(inst.time(), 0.0);

    // Into a fresh instance that never saw SetupExperiment: the stop time holds there too.
    let mut fresh = instance(Interface::CoSimulation);
    let bytes = serialize(&{
        let mut i = instance(Interface::CoSimulation);
        i.set_fmu_state(&stepping).unwrap();
        i
    });
    fresh
        .set_fmu_state(&fresh.deserialize_fmu_state(&bytes).unwrap())
        .unwrap();
    assert!(fresh.do_step(0.5, 0.6).is_err());
}

/// Model Exchange: the importer owns time and the continuous states; a
/// snapshot taken mid-integration brings back both, and the mode.
#[test]
fn model_exchange_states_are_saved_too() {
    const N: usize = <Simulator as FmuModel>::STATE_COUNT;
    let mut inst = instance(Interface::ModelExchange);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.model.params.control_mode = ControlMode::Attitude;
    inst.exit_initialization_mode().unwrap();
    assert_eq!(inst.state, State::EventMode);
    inst.enter_continuous_time_mode().unwrap();
    // Explicit Euler, as a simple importer would integrate.
    let euler = |inst: &mut Inst, steps: usize| -> Vec<u64> {
        let (mut x, mut dx) = ([0.0; N], [0.0; N]);
        let mut trace = Vec::new();
        for _ in 0..steps {
            let t = inst.model.time();
            inst.model.inputs.z = 2.0;
            inst.get_continuous_states(&mut x).unwrap();
            inst.get_derivatives(&mut dx).unwrap();
            for (x, dx) in x.iter_mut().zip(dx) {
                *x += 1e-3 * dx;
            }
            inst.set_time(t + 1e-3).unwrap();
            inst.set_continuous_states(&x).unwrap();
            trace.extend(x.iter().map(|v| v.to_bits()));
        }
        trace
    };
    euler(&mut inst, 200);
    let saved = inst.get_fmu_state();
    let bytes = serialize(&inst);
    let a = euler(&mut inst, 200);
    inst.enter_event_mode().unwrap();
    inst.set_fmu_state(&saved).unwrap();
    assert_eq!(inst.state, State::ContinuousTimeMode);
    assert!(euler(&mut inst, 200) == a);

    let mut fresh = instance(Interface::ModelExchange);
    fresh
        .set_fmu_state(&fresh.deserialize_fmu_state(&bytes).unwrap())
        .unwrap();
    assert!(euler(&mut fresh, 200) == a);
    // A Model Exchange state does not fit a Co-Simulation instance.
    let mut cs = instance(Interface::CoSimulation);
    let refused = cs.set_fmu_state(&saved).unwrap_err();
    assert!(refused.message.contains("ModelExchange"), "{}", refused.message);
}

#[test]
fn reusing_snapshot_memory_overwrites_it() {
    let flight = Flight::Position;
    let mut inst = flight.start();
    let mut saved = inst.get_fmu_state();
    fly(&mut inst, flight, 100);
    let address = &*saved as *const _;
    inst.get_fmu_state_into(&mut saved);
    assert_eq!(address, &*saved as *const _);
    assert_eq!(saved.model().time().to_bits(), inst.time().to_bits());
    assert!(saved.model().time() > 0.99);
}

#[test]
fn a_state_of_another_interface_kind_is_refused() {
    let cs = Flight::ConstantSpeeds.start();
    let me = instance(Interface::ModelExchange);
    let bytes = serialize(&cs);
    // The bytes are fine for any instance of this FMU; setting checks the kind.
    let state = me.deserialize_fmu_state(&bytes).unwrap();
    let mut me = me;
    let refused = me.set_fmu_state(&state).unwrap_err();
    assert_eq!(refused.status, Status::Error);
    assert!(refused.message.contains("CoSimulation"), "{}", refused.message);
    assert_eq!(me.state, State::Instantiated);
}

#[test]
fn the_size_is_exact_and_round_trips_are_byte_identical() {
    let flight = Flight::Attitude;
    let mut inst = flight.start();
    fly(&mut inst, flight, 300);
    let bytes = serialize(&inst);
    let guid = guid::<Simulator>();
    assert_eq!(&bytes[..8], &MAGIC);
    assert_eq!(
        u32::from_le_bytes(bytes[8..12].try_into().unwrap()),
        FORMAT_VERSION
    );
    let payload = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), HEADER_LEN + guid.len() + payload + 8);
    assert_eq!(&bytes[HEADER_LEN..HEADER_LEN + guid.len()], guid.as_bytes());
    println!("serialized FMU state: {} bytes (payload {payload})", bytes.len());

    let state = inst.deserialize_fmu_state(&bytes).unwrap();
    let mut again = vec![0; bytes.len()];
    inst.serialize_fmu_state(&state, &mut again).unwrap();
    assert!(again == bytes);

    let saved = inst.get_fmu_state();
    let mut short = vec![0; bytes.len() - 1];
    let e = inst.serialize_fmu_state(&saved, &mut short).unwrap_err();
    assert!(e.message.contains("smaller"), "{}", e.message);
    let mut long = vec![0xAA; bytes.len() + 10];
    inst.serialize_fmu_state(&saved, &mut long).unwrap();
    assert!(long[..bytes.len()] == bytes[..] && long[bytes.len()..].iter().all(|&b| b == 0xAA));
}

/// A valid blob of a state with moving controller memory.
fn valid_blob() -> Vec<u8> {
    let flight = Flight::Position;
    let mut inst = flight.start();
    fly(&mut inst, flight, 200);
    serialize(&inst)
}

/// Rewrites the checksum of a blob after an edit, as a deliberate forger would.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let checksum = fnv1a64(&bytes[..n]);
    bytes[n..].copy_from_slice(&checksum.to_le_bytes());
}

/// Runs `f` on its own thread and fails the test if it has not returned
/// after `seconds`: a hang detector for calls that must return, with a
/// limit far above their time (not a speed test).
fn returns_within<T: Send + 'static>(seconds: u64, what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (done, result) = std::sync::mpsc::channel();
    std::thread::spawn(move || done.send(f()));
    match result.recv_timeout(std::time::Duration::from_secs(seconds)) {
        Ok(value) => value,
        Err(std::sync::mpsc::RecvTimeoutError::Timeout) => panic!("{what} did not return within {seconds} s"),
        Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => panic!("{what} panicked (above)"),
    }
}

/// The fuzzer's former KNOWN H4: a Co-Simulation state in mode 2 at 0.123 s
/// (the controller's clock at sample 123) with every copy of its time's bytes
/// set to 1e9 s and the checksum recomputed. It loads (its clocks are finite,
/// with a period above 0), and the next fmi2DoStep(1e9, 1e-3) returns after
/// one controller sample at the latest instant rather than serving the 10^12
/// it skipped (hours); the steps after it follow the clock as usual.
#[test]
fn a_crafted_state_far_ahead_of_its_clocks_does_not_hang_the_next_step() {
    let flight = Flight::Position;
    let mut inst = instance(Interface::CoSimulation);
    inst.enter_initialization_mode().unwrap();
    inst.model.params.control_mode = flight.mode();
    inst.exit_initialization_mode().unwrap();
    for _ in 0..123 {
        let t = inst.time();
        flight.inputs(t, &mut inst.model.inputs);
        inst.do_step(t, 1e-3).unwrap();
    }
    let time = inst.time();
    let mut bytes = serialize(&inst);
    let at = HEADER_LEN + guid::<Simulator>().len();
    let (old, new) = (time.to_le_bytes(), 1e9f64.to_le_bytes());
    let mut copies = 0;
    for i in at..bytes.len() - 8 - 8 {
        if bytes[i..i + 8] == old {
            bytes[i..i + 8].copy_from_slice(&new);
            copies += 1;
        }
    }
    assert!(copies >= 1, "the time {time} is not in the payload");
    reseal(&mut bytes);
    // On a thread of its own, as an instance holds the logger's raw pointer.
    let times = returns_within(120, "fmi2DoStep from the crafted state", move || {
        let mut forged = instance(Interface::CoSimulation);
        let state = forged.deserialize_fmu_state(&bytes).expect("finite clocks load");
        forged.set_fmu_state(&state).unwrap();
        let loaded = forged.time();
        forged
            .do_step(1e9, 1e-3)
            .expect("the step from the crafted state succeeds");
        let first = forged.time();
        // Then the clock ticks as in any run.
        for _ in 0..10 {
            let t = forged.time();
            forged.do_step(t, 1e-3).unwrap();
        }
        (loaded, first, forged.time())
    });
    assert_eq!(times.0, 1e9);
    assert_eq!(times.1, 1e9 + 1e-3);
    assert!((times.2 - (1e9 + 11e-3)).abs() < 1e-6, "{times:?}");
}

/// A state whose controller clock starts at -inf (it would never advance:
/// every step an endless loop) or ticks with a period of 0 or below the
/// shortest control_period is refused when it is read, naming the clock.
#[test]
fn a_crafted_state_with_a_broken_clock_is_refused() {
    let flight = Flight::Position;
    let mut inst = flight.start();
    let period = inst.model.params.control_period;
    // A clock that starts at 2.5 s, which no other value of the payload is.
    inst.setup_experiment(None, 2.5, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let blob = serialize(&inst);
    let at = HEADER_LEN + guid::<Simulator>().len();
    // SampleClock { start, period, next }: the start's bytes, then the period's.
    let pattern = [2.5f64.to_le_bytes(), period.to_le_bytes()].concat();
    let clock = (at..blob.len() - 16)
        .find(|&i| blob[i..i + 16] == pattern[..])
        .expect("the controller clock is in the payload");
    for (offset, value, why) in [
        (
            0,
            f64::NEG_INFINITY,
            "the controller clock's start -inf is not finite",
        ),
        (
            8,
            0.0,
            "the controller clock's period 0 is not finite and >= 1e-5",
        ),
        (
            8,
            -period,
            "the controller clock's period -0.001 is not finite and >= 1e-5",
        ),
        // Above 0, but 10^6 samples in every millisecond.
        (
            8,
            1e-9,
            "the controller clock's period 0.000000001 is not finite and >= 1e-5",
        ),
    ] {
        let mut bytes = blob.clone();
        bytes[clock + offset..clock + offset + 8].copy_from_slice(&value.to_le_bytes());
        reseal(&mut bytes);
        let message = deserialize_error(&bytes);
        assert!(message.contains(why), "{message}");
    }
}

/// A state whose controller's tilt-compensation floor (derived from its
/// limits, kept so that no sample takes a cosine) is not the cosine of its
/// limit is refused when it is read.
#[test]
fn a_crafted_state_with_a_tilt_floor_not_its_limits_is_refused() {
    let mut inst = Flight::Position.start();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let blob = serialize(&inst);
    // cos(60 deg) = 0.5 up to the last bits of whichever cosine took it.
    let at = HEADER_LEN + guid::<Simulator>().len();
    let near_half: Vec<usize> = (at..blob.len() - 16)
        .filter(|&i| {
            let v = f64::from_le_bytes(blob[i..i + 8].try_into().unwrap());
            v != 0.5 && (v - 0.5).abs() < 1e-15
        })
        .collect();
    // Other values of the payload are as near 0.5: exactly one of them is the floor.
    let why = "the controller's tilt-compensation floor 0.25 is not cos(tilt_compensation_max)";
    let refused = near_half
        .iter()
        .filter(|&&i| {
            let mut bytes = blob.clone();
            bytes[i..i + 8].copy_from_slice(&0.25f64.to_le_bytes());
            reseal(&mut bytes);
            let inst = instance(Interface::CoSimulation);
            matches!(inst.deserialize_fmu_state(&bytes), Err(e) if e.message.contains(why))
        })
        .count();
    assert_eq!(refused, 1, "candidates {near_half:?}");
}

fn deserialize_error(bytes: &[u8]) -> String {
    let inst = instance(Interface::CoSimulation);
    match inst.deserialize_fmu_state(bytes) {
        Ok(_) => panic!("accepted {} bytes", bytes.len()),
        Err(e) => {
            assert_eq!(e.status, Status::Error);
            assert!(!e.message.is_empty());
            e.message
        }
    }
}

#[test]
fn every_defect_is_named() {
    let blob = valid_blob();
    let guid_len = guid::<Simulator>().len();

    assert!(deserialize_error(b"PK\x03\x04 a zip file, not a state").contains("magic"));
    assert!(deserialize_error(&[]).contains("truncated"));
    assert!(deserialize_error(&blob[..10]).contains("truncated"));
    assert!(deserialize_error(&blob[..blob.len() - 1]).contains("truncated"));

    // Versions 1 (before the vehicle's rotor states, surroundings and IMU),
    // 2 (before FMI 3.0's record of earlier calls), 3 (before the
    // controller's tilt-compensation floor), 4 (before the motors'
    // electrics) and a version from the future are all refused by number.
    for other in [1u32, 2, 3, 4, 6] {
        let mut version = blob.clone();
        version[8..12].copy_from_slice(&other.to_le_bytes());
        reseal(&mut version);
        let message = deserialize_error(&version);
        assert!(message.contains(&format!("format version {other}")), "{message}");
    }

    let mut other = blob.clone();
    other[HEADER_LEN..HEADER_LEN + guid_len].copy_from_slice(b"{00000000-0000-0000-0000-000000000000}");
    reseal(&mut other);
    let message = deserialize_error(&other);
    assert!(
        message.contains("saved by an FMU with GUID {00000000-0000-0000-0000-000000000000}"),
        "{message}"
    );

    let mut flipped = blob.clone();
    flipped[blob.len() / 2] ^= 0x10;
    let message = deserialize_error(&flipped);
    assert!(message.contains("checksum mismatch"), "{message}");

    let mut longer = blob.clone();
    longer.push(0);
    assert!(deserialize_error(&longer).contains("1 extra"));

    let mut huge = blob.clone();
    huge[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
    assert!(deserialize_error(&huge).contains("payload length"));

    let mut guid_length = blob.clone();
    guid_length[20..24].copy_from_slice(&u32::MAX.to_le_bytes());
    assert!(deserialize_error(&guid_length).contains("GUID length"));

    // Sealed but inconsistent payloads: a payload cut short, one with a byte
    // too many, a state-machine value out of range, a non-finite quaternion.
    let payload_at = HEADER_LEN + guid_len;
    let payload_len = blob.len() - payload_at - 8;
    let with_payload = |payload: &[u8]| {
        let mut b = blob[..payload_at].to_vec();
        b[12..20].copy_from_slice(&(payload.len() as u64).to_le_bytes());
        b.extend_from_slice(payload);
        b.extend_from_slice(&[0; 8]);
        reseal(&mut b);
        b
    };
    let payload = &blob[payload_at..payload_at + payload_len];
    let message = deserialize_error(&with_payload(&payload[..payload_len - 3]));
    assert!(message.contains("does not decode"), "{message}");
    let message = deserialize_error(&with_payload(&[payload, &[7]].concat()));
    assert!(message.contains("left over"), "{message}");
    // The FMU state's fields after the model: state, interface, start, stop,
    // flag, and the record of earlier calls (last event, two integrator
    // steps).
    let history = 8 + 16;
    let tail = 1 + 1 + 8 + 9 + 1 + history;
    let mut bad_state = payload.to_vec();
    bad_state[payload_len - tail] = 42;
    let message = deserialize_error(&with_payload(&bad_state));
    assert!(message.contains("does not decode"), "{message}");
    let mut fatal = payload.to_vec();
    fatal[payload_len - tail] = State::Fatal as u8;
    let message = deserialize_error(&with_payload(&fatal));
    assert!(message.contains("invalid FMU state: state Fatal"), "{message}");
    let mut nan_time = payload.to_vec();
    nan_time[payload_len - tail + 2..payload_len - tail + 10].copy_from_slice(&f64::NAN.to_le_bytes());
    let message = deserialize_error(&with_payload(&nan_time));
    assert!(message.contains("start time NaN"), "{message}");
    let mut nan_event = payload.to_vec();
    nan_event[payload_len - history..payload_len - history + 8].copy_from_slice(&f64::NAN.to_le_bytes());
    let message = deserialize_error(&with_payload(&nan_event));
    assert!(
        message.contains("the time NaN of an earlier call is not a time"),
        "{message}"
    );
}

#[test]
fn every_truncation_and_single_byte_corruption_is_an_error() {
    let blob = valid_blob();
    let mut cases = 0;
    for n in 0..blob.len() {
        deserialize_error(&blob[..n]);
        cases += 1;
    }
    for i in 0..blob.len() {
        for mask in [0x01, 0x80, 0xFF, 0x5A] {
            let mut b = blob.clone();
            b[i] ^= mask;
            deserialize_error(&b);
            cases += 1;
        }
    }
    println!(
        "{cases} truncated or corrupted blobs of {} bytes refused",
        blob.len()
    );
}

fn valid_blob_cached() -> &'static [u8] {
    static BLOB: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    BLOB.get_or_init(valid_blob)
}

proptest! {
    // Fixed seed, no regression file, as in the physics property tests.
    #![proptest_config(ProptestConfig {
        cases: 4000,
        rng_seed: RngSeed::Fixed(0x5eed_f00d),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Arbitrary bytes, with and without the magic in front.
    #[test]
    fn random_bytes_are_refused(bytes in prop::collection::vec(any::<u8>(), 0..4096), magic in any::<bool>()) {
        let bytes = if magic { [&MAGIC[..], &bytes].concat() } else { bytes };
        deserialize_error(&bytes);
    }

    /// A valid header and checksum around random payload bytes: decoding
    /// and validation alone must refuse it.
    #[test]
    fn sealed_random_payloads_are_refused(payload in prop::collection::vec(any::<u8>(), 0..3000)) {
        let blob = valid_blob_cached();
        let at = HEADER_LEN + guid::<Simulator>().len();
        let mut b = blob[..at].to_vec();
        b[12..20].copy_from_slice(&(payload.len() as u64).to_le_bytes());
        b.extend_from_slice(&payload);
        b.extend_from_slice(&[0; 8]);
        reseal(&mut b);
        deserialize_error(&b);
    }

    /// A valid blob with a few bytes changed and the checksum recomputed: it
    /// may decode to a valid state, but never panics, and an accepted state
    /// passes the checks again when re-serialized.
    #[test]
    fn sealed_corruptions_never_panic(edits in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..4)) {
        let mut b = valid_blob_cached().to_vec();
        let at = HEADER_LEN + guid::<Simulator>().len();
        let payload_len = b.len() - at - 8;
        for (index, value) in edits {
            b[at + index.index(payload_len)] = value;
        }
        reseal(&mut b);
        let inst = instance(Interface::CoSimulation);
        if let Ok(state) = inst.deserialize_fmu_state(&b) {
            let mut again = vec![0; inst.serialized_fmu_state_size(&state).unwrap()];
            inst.serialize_fmu_state(&state, &mut again).unwrap();
            prop_assert!(inst.deserialize_fmu_state(&again).is_ok());
        }
    }
}

// ---------------------------------------------------------------- through the exported functions

type Log = RefCell<Vec<(fmi2Status, String)>>;

/// The logger with the variadic argument read as a sixth fixed one.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    message: fmi2String,
) {
    assert_eq!(CStr::from_ptr(format).to_bytes(), b"%s");
    let log = &*(env as *const Log);
    let text = CStr::from_ptr(message).to_string_lossy().into_owned();
    log.borrow_mut().push((status, text));
}

type Fixed = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    fmi2String,
);
type Variadic =
    unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// An instance made by fmi2Instantiate, freed on drop.
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
}

impl Fmu {
    fn new() -> Self {
        let log = Box::new(Log::default());
        // SAFETY: on x86-64 SysV a "%s" variadic pointer arrives where a
        // sixth fixed pointer parameter is read.
        let logger = unsafe { std::mem::transmute::<Fixed, Variadic>(record) };
        let functions = fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        };
        let guid = CString::new(guid::<Simulator>()).unwrap();
        // SAFETY: valid strings and callbacks; the FMU copies what it keeps.
        let c = unsafe {
            fmi2Instantiate(
                c"fmu_state".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                c"".as_ptr(),
                &functions,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        assert!(!c.is_null());
        Self { c, log }
    }

    /// Initialized in mode 2 and flown for `seconds` with a position set point.
    fn flying(seconds: f64) -> Self {
        let fmu = Self::new();
        let vr = |name: &str| {
            Simulator::variables()
                .iter()
                .find(|v| v.name == name)
                .unwrap()
                .value_reference
        };
        unsafe {
            assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(fmu.c), fmi2OK);
            assert_eq!(fmi2SetInteger(fmu.c, &vr("control_mode"), 1, &2), fmi2OK);
            // A warning: the paper's inertia has Izz > Ixx + Iyy.
            assert!(fmi2ExitInitializationMode(fmu.c) <= fmi2Warning);
            let refs = [vr("x_ref"), vr("y_ref"), vr("z_ref")];
            assert_eq!(
                fmi2SetReal(fmu.c, refs.as_ptr(), 3, [10.0, 5.0, 5.0].as_ptr()),
                fmi2OK
            );
            assert_eq!(fmi2DoStep(fmu.c, 0.0, seconds, FMI2_TRUE), fmi2OK);
        }
        fmu.clear_log();
        fmu
    }

    fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut state) }, fmi2OK);
        assert!(!state.is_null());
        state
    }

    fn free_state(&self, mut state: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut state) }, fmi2OK);
        assert!(state.is_null());
    }

    fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(self.c, state, &mut size) },
            fmi2OK
        );
        let mut bytes = vec![0u8; size];
        let status =
            unsafe { fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size) };
        assert_eq!(status, fmi2OK);
        bytes
    }

    fn deserialize(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state) }
    }

    fn z(&self) -> f64 {
        let vr = Simulator::variables()
            .iter()
            .find(|v| v.name == "z")
            .unwrap()
            .value_reference;
        let mut z = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(self.c, &vr, 1, &mut z) }, fmi2OK);
        z
    }

    /// Asserts that the last call logged one error naming `function` and `cause`.
    fn assert_logged(&self, function: &str, cause: &str) {
        let log = self.log.borrow();
        let (status, text) = log.last().expect("a message");
        assert_eq!(*status, fmi2Error, "{text}");
        assert!(text.starts_with(&format!("{function}: ")), "{text}");
        assert!(text.contains(cause), "{text} lacks {cause}");
    }

    fn clear_log(&self) {
        self.log.borrow_mut().clear();
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

#[test]
fn get_reuses_the_memory_it_is_given_and_free_writes_null() {
    let fmu = Fmu::flying(1.0);
    let mut state = fmu.get_state();
    let first = state;
    unsafe {
        assert_eq!(fmi2DoStep(fmu.c, 1.0, 1.0, FMI2_TRUE), fmi2OK);
        assert_eq!(fmi2GetFMUstate(fmu.c, &mut state), fmi2OK);
    }
    assert_eq!(state, first, "the same pointer comes back");
    let z_at_2 = fmu.z();
    unsafe {
        assert_eq!(fmi2DoStep(fmu.c, 2.0, 1.0, FMI2_TRUE), fmi2OK);
        assert_eq!(fmi2SetFMUstate(fmu.c, state), fmi2OK);
    }
    assert_eq!(
        fmu.z().to_bits(),
        z_at_2.to_bits(),
        "the overwritten snapshot is the 2 s one"
    );

    // Deserializing into existing memory reuses it too.
    let bytes = fmu.serialize(state);
    assert_eq!(fmu.deserialize(&bytes, &mut state), fmi2OK);
    assert_eq!(state, first);

    fmu.free_state(state);
    let mut none: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut none) }, fmi2OK);
    assert!(none.is_null());
    assert!(fmu.log.borrow().is_empty(), "{:?}", fmu.log.borrow());
}

#[test]
fn a_state_moves_between_instances_in_memory_and_as_bytes() {
    let a = Fmu::flying(2.0);
    let b = Fmu::new();
    let c = Fmu::new();
    let state = a.get_state();
    let bytes = a.serialize(state);
    let mut copy: fmi2FMUstate = null_mut();
    assert_eq!(c.deserialize(&bytes, &mut copy), fmi2OK);
    assert!(!copy.is_null());
    unsafe {
        assert_eq!(fmi2SetFMUstate(b.c, state), fmi2OK, "{:?}", b.log.borrow());
        assert_eq!(fmi2SetFMUstate(c.c, copy), fmi2OK, "{:?}", c.log.borrow());
        for fmu in [&a, &b, &c] {
            assert_eq!(fmi2DoStep(fmu.c, 2.0, 3.0, FMI2_TRUE), fmi2OK);
        }
    }
    assert!(a.z() > 1.0);
    assert_eq!(a.z().to_bits(), b.z().to_bits());
    assert_eq!(a.z().to_bits(), c.z().to_bits());
    // A snapshot is freed by any instance of the FMU.
    b.free_state(state);
    a.free_state(copy);
}

#[test]
fn every_error_path_logs_the_function_and_the_cause() {
    let fmu = Fmu::flying(0.5);
    let state = fmu.get_state();
    let bytes = fmu.serialize(state);
    unsafe {
        let cases: [(&str, &str, &dyn Fn() -> fmi2Status); 9] = [
            ("fmi2GetFMUstate", "FMUstate is NULL", &|| {
                fmi2GetFMUstate(fmu.c, null_mut())
            }),
            ("fmi2SetFMUstate", "FMUstate is NULL", &|| {
                fmi2SetFMUstate(fmu.c, null_mut())
            }),
            ("fmi2FreeFMUstate", "FMUstate is NULL", &|| {
                fmi2FreeFMUstate(fmu.c, null_mut())
            }),
            ("fmi2SerializedFMUstateSize", "FMUstate is NULL", &|| {
                let mut size = 0;
                fmi2SerializedFMUstateSize(fmu.c, null_mut(), &mut size)
            }),
            ("fmi2SerializedFMUstateSize", "size is NULL", &|| {
                fmi2SerializedFMUstateSize(fmu.c, state, null_mut())
            }),
            ("fmi2SerializeFMUstate", "FMUstate is NULL", &|| {
                fmi2SerializeFMUstate(fmu.c, null_mut(), [0 as fmi2Byte; 8].as_mut_ptr(), 8)
            }),
            ("fmi2SerializeFMUstate", "smaller than the", &|| {
                let mut small = vec![0 as fmi2Byte; bytes.len() - 1];
                fmi2SerializeFMUstate(fmu.c, state, small.as_mut_ptr(), small.len())
            }),
            ("fmi2DeSerializeFMUstate", "serializedState is NULL", &|| {
                let mut out: fmi2FMUstate = null_mut();
                let status = fmi2DeSerializeFMUstate(fmu.c, std::ptr::null(), 10, &mut out);
                assert!(out.is_null());
                status
            }),
            ("fmi2DeSerializeFMUstate", "FMUstate is NULL", &|| {
                fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), null_mut())
            }),
        ];
        for (function, cause, call) in cases {
            fmu.clear_log();
            assert_eq!(call(), fmi2Error, "{function}: {cause}");
            fmu.assert_logged(function, cause);
        }
    }

    let mut other = bytes.clone();
    let guid_len = guid::<Simulator>().len();
    other[HEADER_LEN..HEADER_LEN + guid_len].copy_from_slice(b"{12345678-0000-0000-0000-000000000000}");
    reseal(&mut other);
    let mut version = bytes.clone();
    version[8] = 9;
    reseal(&mut version);
    let mut flipped = bytes.clone();
    flipped[100] ^= 1;
    let defects: [(&[u8], &str); 6] = [
        (b"not an FMU state at all", "magic"),
        (&bytes[..bytes.len() - 8], "truncated"),
        (&flipped, "checksum mismatch"),
        (&version, "format version 9"),
        (&other, "saved by an FMU with GUID {12345678-"),
        (&[], "truncated: 0 bytes"),
    ];
    for (blob, cause) in defects {
        fmu.clear_log();
        let mut kept = state;
        assert_eq!(fmu.deserialize(blob, &mut kept), fmi2Error, "{cause}");
        assert_eq!(kept, state, "a failed deserialization leaves the pointer alone");
        fmu.assert_logged("fmi2DeSerializeFMUstate", cause);
    }
    // The instance is still usable after all that.
    // SAFETY: `fmu.c` is the live instance of this test.
    assert_eq!(unsafe { fmi2DoStep(fmu.c, 0.5, 0.5, FMI2_TRUE) }, fmi2OK);
    fmu.free_state(state);
}

#[test]
fn corrupted_blobs_through_the_exported_function_fail_cleanly() {
    let fmu = Fmu::flying(1.0);
    let state = fmu.get_state();
    let blob = fmu.serialize(state);
    fmu.free_state(state);
    let mut cases = 0;
    let mut check = |bytes: &[u8]| {
        fmu.clear_log();
        let mut out: fmi2FMUstate = null_mut();
        assert_eq!(fmu.deserialize(bytes, &mut out), fmi2Error);
        assert!(out.is_null());
        let log = fmu.log.borrow();
        assert_eq!(log.len(), 1);
        assert!(log[0].1.starts_with("fmi2DeSerializeFMUstate: "), "{}", log[0].1);
        cases += 1;
    };
    for n in (0..blob.len()).step_by(7) {
        check(&blob[..n]);
    }
    for i in (0..blob.len()).step_by(3) {
        let mut b = blob.clone();
        b[i] = b[i].wrapping_add(1);
        check(&b);
    }
    let mut lcg = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..500 {
        let len = (lcg >> 40) as usize % 4000;
        let random: Vec<u8> = (0..len)
            .map(|_| {
                lcg = lcg
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (lcg >> 56) as u8
            })
            .collect();
        check(&random);
    }
    println!("{cases} bad blobs refused through fmi2DeSerializeFMUstate");
}
