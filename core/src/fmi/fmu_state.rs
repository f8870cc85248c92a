//! FMU state (FMI 2.0 section 2.1.8, `canGetAndSetFMUstate` and
//! `canSerializeFMUstate`): a snapshot of everything in an instance that
//! changes during a run, and its self-checking byte format.
//!
//! A snapshot holds the whole model `M` (for the hexacopter: parameters,
//! inputs, plant, controller memory, last control output, sample clock, time)
//! and the instance's FMI-level state (state-machine state, start and stop
//! time, the parameters-changed flag). Not the logger or the variable table,
//! which belong to the instance and never change. A snapshot taken from one
//! instance may be set into another instance of the same FMU.
//!
//! # Byte format, version 5
//!
//! Version 5 (the motors' electrics: their parameters, the bus voltage and
//! the rotor requests before the bus limits them) replaced version 4 (the
//! controller's tilt-compensation floor, taken once per change of its
//! limits), which replaced version 3 (the GPS, barometer and
//! magnetometer; FMI 3.0's record of earlier calls, [`CallHistory`]), which
//! replaced version 2 (the vehicle's rotor states, surroundings, IMU and sample
//! clocks), which replaced version 1; it decodes none of their payloads, so an
//! older state is refused with its version named.
//!
//! | offset | bytes | content |
//! |---|---|---|
//! | 0 | 8 | magic `b"HEXAFMU\0"` |
//! | 8 | 4 | format version, u32 little-endian (5) |
//! | 12 | 8 | payload length P, u64 little-endian |
//! | 20 | 4 | GUID length G, u32 little-endian |
//! | 24 | G | the GUID of the FMU that saved it, UTF-8 |
//! | 24 + G | P | payload: the snapshot in postcard's serde encoding |
//! | 24 + G + P | 8 | 64-bit FNV-1a of every byte before it, u64 little-endian |
//!
//! Reading checks, in this order, the magic, the version, the lengths, the
//! checksum, the GUID, the payload's decoding (all of it, nothing left over)
//! and finally the decoded values; each failure is an error naming its cause.
//! The values checked include everything a later call loops over or divides
//! by (the sample clocks, the integration step), so that bytes crafted to
//! pass the checksum cannot make a step run for ever; a clock left behind the
//! time is caught up by the next step (`SampleClock::skip_missed`).

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::call_history::CallHistory;
use super::instance::{error, CallResult, Failure, Instance};
use super::states::{Interface, State};
use super::status::Status;
use crate::variables::{Access, FmuModel};

/// First bytes of every serialized FMU state.
pub const MAGIC: [u8; 8] = *b"HEXAFMU\0";
/// Version of the byte format written, and the only one read.
pub const FORMAT_VERSION: u32 = 5;
/// Bytes before the GUID: magic, version, payload length, GUID length.
pub const HEADER_LEN: usize = 24;
/// Bytes of the trailing checksum.
pub const CHECKSUM_LEN: usize = 8;
/// Longest GUID accepted when reading (a GUID is 38 bytes; this only bounds
/// what a corrupted length field can make the reader consider).
const MAX_GUID_LEN: usize = 1024;

/// A model whose whole state can be written as bytes and read back.
pub trait SerializableModel: FmuModel + Serialize + DeserializeOwned {
    /// Checks a model just decoded from bytes for values no run can produce
    /// (beyond what the instance checks through the variable table); an error
    /// names the offending value.
    fn check_restored(&self) -> Result<(), String>;
}

/// Everything of an [`Instance`] that changes during a run: what
/// fmi2GetFMUstate saves and fmi2SetFMUstate restores.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FmuState<M> {
    model: M,
    state: State,
    interface: Interface,
    start_time: f64,
    stop_time: Option<f64>,
    parameters_changed: bool,
    history: CallHistory,
}

impl<M> FmuState<M> {
    /// The saved model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The saved state-machine state.
    pub fn state(&self) -> State {
        self.state
    }

    /// The interface kind of the instance it was saved from.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// Checks the FMI-level values of a decoded snapshot.
    fn check(&self) -> Result<(), String> {
        let cs_only = self.state == State::StepComplete;
        let me_only = matches!(self.state, State::EventMode | State::ContinuousTimeMode);
        // Steps never end in Discard and are never asynchronous, so no
        // instance is ever saved in StepFailed or StepCanceled.
        let never = matches!(self.state, State::Fatal | State::StepFailed | State::StepCanceled);
        if never
            || (cs_only && self.interface != Interface::CoSimulation)
            || (me_only && self.interface != Interface::ModelExchange)
        {
            return Err(format!(
                "state {} is not one a {:?} instance can be saved in",
                self.state.name(),
                self.interface
            ));
        }
        if !self.start_time.is_finite() {
            return Err(format!("start time {} is not finite", self.start_time));
        }
        if let Some(stop) = self.stop_time {
            if stop.is_nan() || stop < self.start_time {
                return Err(format!(
                    "stop time {stop} is before start time {}",
                    self.start_time
                ));
            }
        }
        self.history.check()
    }
}

/// 64-bit FNV-1a.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    hash
}

/// `N` bytes of `bytes` at `offset`; the caller has checked the length.
fn array<const N: usize>(bytes: &[u8], offset: usize) -> [u8; N] {
    bytes[offset..offset + N].try_into().expect("length checked")
}

impl<M: SerializableModel> Instance<M> {
    /// GetFMUState into new memory.
    pub fn get_fmu_state(&self) -> Box<FmuState<M>> {
        Box::new(self.snapshot())
    }

    /// GetFMUState into the memory of an earlier snapshot, overwritten in place.
    pub fn get_fmu_state_into(&self, target: &mut FmuState<M>) {
        *target = self.snapshot();
    }

    fn snapshot(&self) -> FmuState<M> {
        // Listing every field, with no `..`, makes a field added to Instance a
        // compile error here until it is either saved or marked as not state.
        let Instance {
            model,
            table: _,
            state,
            interface,
            logger: _,
            start_time,
            stop_time,
            parameters_changed,
            history,
        } = self;
        FmuState {
            model: model.clone(),
            state: *state,
            interface: *interface,
            start_time: *start_time,
            stop_time: *stop_time,
            parameters_changed: *parameters_changed,
            history: *history,
        }
    }

    /// SetFMUState: the instance becomes exactly what it was when `saved`
    /// was taken (by this instance or another of the same FMU and interface kind).
    pub fn set_fmu_state(&mut self, saved: &FmuState<M>) -> CallResult {
        let FmuState {
            model,
            state,
            interface,
            start_time,
            stop_time,
            parameters_changed,
            history,
        } = saved;
        if *interface != self.interface {
            return Err(error(format!(
                "the FMU state was saved by a {interface:?} instance, this one is {:?}",
                self.interface
            )));
        }
        self.model.clone_from(model);
        self.state = *state;
        self.start_time = *start_time;
        self.stop_time = *stop_time;
        self.parameters_changed = *parameters_changed;
        self.history = *history;
        Ok(Status::OK)
    }

    /// FreeFMUState: releases a snapshot.
    pub fn free_fmu_state(&self, saved: Box<FmuState<M>>) -> CallResult {
        drop(saved);
        Ok(Status::OK)
    }

    fn encode(&self, saved: &FmuState<M>) -> Result<Vec<u8>, Failure> {
        let payload =
            postcard::to_stdvec(saved).map_err(|e| error(format!("cannot encode the FMU state: {e}")))?;
        let guid = &self.table.guid;
        let guid_len = u32::try_from(guid.len()).expect("a GUID is short");
        let mut bytes = Vec::with_capacity(HEADER_LEN + guid.len() + payload.len() + CHECKSUM_LEN);
        bytes.extend_from_slice(&MAGIC);
        bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&guid_len.to_le_bytes());
        bytes.extend_from_slice(guid.as_bytes());
        bytes.extend_from_slice(&payload);
        let checksum = fnv1a64(&bytes);
        bytes.extend_from_slice(&checksum.to_le_bytes());
        Ok(bytes)
    }

    /// fmi2SerializedFMUstateSize: the exact number of bytes
    /// [`Self::serialize_fmu_state`] writes for `saved`.
    pub fn serialized_fmu_state_size(&self, saved: &FmuState<M>) -> Result<usize, Failure> {
        Ok(self.encode(saved)?.len())
    }

    /// SerializeFMUState: writes `saved` to the start of `bytes`, which
    /// must hold at least [`Self::serialized_fmu_state_size`] bytes.
    pub fn serialize_fmu_state(&self, saved: &FmuState<M>, bytes: &mut [u8]) -> CallResult {
        let encoded = self.encode(saved)?;
        let Some(target) = bytes.get_mut(..encoded.len()) else {
            return Err(error(format!(
                "size = {} is smaller than the {} bytes of the serialized FMU state (see {})",
                bytes.len(),
                encoded.len(),
                self.version().function("SerializedFMUStateSize")
            )));
        };
        target.copy_from_slice(&encoded);
        Ok(Status::OK)
    }

    /// fmi2DeSerializeFMUstate: reads a snapshot written by
    /// [`Self::serialize_fmu_state`] of an FMU with the same GUID, checking
    /// everything (see the module documentation); `bytes` must be exactly the
    /// serialized state.
    pub fn deserialize_fmu_state(&self, bytes: &[u8]) -> Result<Box<FmuState<M>>, Failure> {
        let n = bytes.len();
        if bytes[..n.min(MAGIC.len())] != MAGIC[..n.min(MAGIC.len())] {
            return Err(error(
                "not a serialized FMU state of this FMU: the bytes do not start with the magic \"HEXAFMU\"",
            ));
        }
        if n < HEADER_LEN {
            return Err(error(format!(
                "truncated: {n} bytes, fewer than the {HEADER_LEN}-byte header"
            )));
        }
        let version = u32::from_le_bytes(array(bytes, 8));
        if version != FORMAT_VERSION {
            return Err(error(format!(
                "format version {version} is not supported (this FMU reads version {FORMAT_VERSION})"
            )));
        }
        let payload_len = u64::from_le_bytes(array(bytes, 12));
        let guid_len = u32::from_le_bytes(array(bytes, 20)) as usize;
        if guid_len > MAX_GUID_LEN {
            return Err(error(format!(
                "corrupted header: GUID length {guid_len} exceeds {MAX_GUID_LEN} bytes"
            )));
        }
        let total = usize::try_from(payload_len)
            .ok()
            .and_then(|p| p.checked_add(HEADER_LEN + guid_len + CHECKSUM_LEN))
            .ok_or_else(|| {
                error(format!(
                    "corrupted header: payload length {payload_len} is impossible"
                ))
            })?;
        if n < total {
            return Err(error(format!(
                "truncated: {n} bytes, but the header announces {total}"
            )));
        }
        if n > total {
            return Err(error(format!(
                "size = {n}, but the serialized FMU state is {total} bytes ({} extra)",
                n - total
            )));
        }
        let body_len = total - CHECKSUM_LEN;
        let stored = u64::from_le_bytes(array(bytes, body_len));
        let computed = fnv1a64(&bytes[..body_len]);
        if stored != computed {
            return Err(error(format!(
                "checksum mismatch (stored {stored:016x}, computed {computed:016x}): the bytes are corrupted"
            )));
        }
        let expected = &self.table.guid;
        let given = &bytes[HEADER_LEN..HEADER_LEN + guid_len];
        if given != expected.as_bytes() {
            return Err(error(format!(
                "the FMU state was saved by an FMU with GUID {}, this one is {expected}",
                String::from_utf8_lossy(given)
            )));
        }
        let payload = &bytes[HEADER_LEN + guid_len..body_len];
        let (saved, rest): (FmuState<M>, _) = postcard::take_from_bytes(payload)
            .map_err(|e| error(format!("the payload does not decode: {e}")))?;
        if !rest.is_empty() {
            return Err(error(format!(
                "the payload has {} bytes left over after decoding",
                rest.len()
            )));
        }
        self.check_restored(&saved)
            .map_err(|why| error(format!("invalid FMU state: {why}")))?;
        Ok(Box::new(saved))
    }

    /// The checks of a decoded snapshot: FMI-level values, every parameter and
    /// input finite and within its min/max (what fmi2Set* guarantees), then
    /// the model's own.
    fn check_restored(&self, saved: &FmuState<M>) -> Result<(), String> {
        saved.check()?;
        for v in self.table.variables.iter().filter(|v| v.is_settable()) {
            let x = match v.access {
                Access::Real { get, .. } => get(&saved.model),
                Access::Integer { get, .. } => f64::from(get(&saved.model)),
                Access::Boolean { .. } => continue,
            };
            if !x.is_finite() || v.min.is_some_and(|min| x < min) || v.max.is_some_and(|max| x > max) {
                return Err(format!("{} = {x} is not a value it can take", v.name));
            }
        }
        saved.model.check_restored()
    }
}
