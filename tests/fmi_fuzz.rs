//! A seeded fuzz driver for the FMI 2.0 C boundary, in process (cargo-fuzz
//! needs nightly; this runs on stable as an integration test).
//!
//! It drives up to four instances (Co-Simulation and Model Exchange) through
//! random sequences of all 44 exported `fmi2*` functions, with random
//! arguments: valid and invalid value references, NaN, +-inf, 1e308,
//! denormals, negative and zero values, NULL pointers, array lengths 0, small
//! and `usize::MAX` (huge lengths only with NULL arrays: a huge length with a
//! short real buffer would be the caller's UB), right, slightly and far wrong
//! communication points, step sizes up to f64::MAX, time jumps over many
//! controller samples, quaternions around zero norm, airframe parameters
//! around the 1e50 limit, FMU states that only the FMU itself made, and random
//! or mutated bytes for `fmi2DeSerializeFMUstate`.
//!
//! A reference model of the FMI 2.0 state machine, written here from the
//! standard's tables (FMI 2.0.x sections 3.2.3 and 4.2.4, independent of
//! `src/fmi2/states.rs`) and from the limits the README documents, predicts
//! every return status:
//! - a call that is illegal in the current state returns fmi2Error and changes nothing;
//! - a legal call with valid arguments returns fmi2OK (or the documented
//!   fmi2Warning / fmi2Discard), and moves the state as the standard says;
//! - a legal call with an invalid argument returns fmi2Error and, as the FMU
//!   documents, leaves the instance in its state and usable;
//! - the documented refusals return fmi2Error with a message that gives the
//!   reason: a step of more than 1e8 RK4 sub-steps plus controller samples
//!   ("use shorter communication steps") or one where control_period is
//!   below the time's resolution, both moving the instance to state Error; a
//!   communication point off by more than 1e-9 |t| whatever the step size; a
//!   step past stopTime, also where |stopTime| + h overflows; an airframe
//!   parameter above 1e50 at initialization; a zero quaternion in
//!   fmi2SetContinuousStates; a tunable parameter in Continuous-Time Mode;
//! - after a jump over missed controller samples, fmi2NewDiscreteStates runs
//!   one sample, at the latest instant: the next event is at most one period ahead;
//! - nothing ever returns fmi2Fatal (that is a caught panic: a bug).
//!
//! After every call it also checks what the logger received (every fmi2Error
//! logs a message starting with the function's name, unless logStatusError is
//! switched off; format always "%s"; the instance name and category right;
//! also the logEvents line of fmi2Instantiate), that the FMU's own state and
//! time agree with the model, that values set are read back bit for bit, that
//! a restored FMU state is bit for bit the saved one, and that anything
//! SerializeFMUstate wrote deserializes again. Where the FMU deviates from the
//! standard or has a known bug, `KNOWN` says so, and the run avoids or
//! accepts exactly that case (and counts it).
//!
//! Steps that the FMU would carry out are kept at most 2e4 sub-steps and
//! samples (`COST_CAP`: cost control, a call stays in the milliseconds);
//! steps beyond the 1e8 limit, which the FMU refuses without doing the work,
//! are generated often.
//!
//! Every run asserts its coverage: every function was called, every one that
//! can succeed returned fmi2OK, and every path of `PATHS` (the refusals above)
//! was reached. Then a second, short run from the same seed must repeat the
//! first `REPRO_CALLS` calls and statuses exactly (an FNV-1a digest of the
//! calls, pointers left out, and of the statuses; printed).
//!
//! Environment: `FMI_FUZZ_CALLS` (make exactly this many calls: with the seed,
//! a reproducible sequence, whatever the machine's speed; CI sets both),
//! `FMI_FUZZ_SEED` (default from the clock; printed), `FMI_FUZZ_SECONDS`
//! (without `FMI_FUZZ_CALLS`: run this long, default 60, but at least
//! `MIN_CALLS` calls), `FMI_FUZZ_STRICT=1` (check the standard in every case
//! listed in `KNOWN`, which then fails or hangs the run; or a list of ids,
//! e.g. `FMI_FUZZ_STRICT=B3,H4`), `FMI_FUZZ_WATCHDOG` (seconds one call may
//! take, default 30), `FMI_FUZZ_TAIL` (calls printed on failure, default 60).
//!
//! Run: `cargo test --test fmi_fuzz -- --nocapture`.

mod fmi_common;
#[path = "fmi3_common/fuzz.rs"]
mod fuzz;

use std::collections::{BTreeMap, VecDeque};
use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use fmi_common::{callbacks, Log, Msg};
use fuzz::*;
use hexacopter::fmi2::ffi::*;
use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi2::types::fmi2Status::{self, *};
use hexacopter::fmi2::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, Causality};

// ---------------------------------------------------------------- knobs

/// Instances alive at once.
const MAX_INSTANCES: usize = 4;
/// FMU states and serialized byte strings kept at once.
const MAX_SAVED: usize = 6;
/// Calls per episode: then everything is freed and the run starts afresh.
const EPISODE: u64 = 4000;
/// Tail of the call sequence printed on failure (`FMI_FUZZ_TAIL` overrides).
const TAIL: usize = 60;
/// A time-bounded run goes on past its deadline until it has made this many
/// calls, so that its coverage assertions can hold on a slow machine.
const MIN_CALLS: u64 = 1_000_000;
/// Calls of the second, short run that checks that a seed repeats its sequence.
const REPRO_CALLS: u64 = 30_000;

/// Known problems. In the default mode the generator avoids the inputs that
/// trigger them (B4, H4), or the model accepts the FMU's behaviour (D1, D3,
/// B3, B5), and counts each case; `FMI_FUZZ_STRICT=1` checks the standard instead
/// (and fails, or hangs until the watchdog aborts).
const KNOWN: &[(&str, &str)] = &[
    (
        "D1",
        "fmi2SetTime in Event Mode is only for pure discrete-time FMUs (FMI 2.0.x table, note 8); the FMU accepts it",
    ),
    (
        "D3",
        "fmi2SetInteger/SetBoolean/SetString are not allowed in Continuous-Time Mode; the FMU accepts them (nvr = 0)",
    ),
    (
        "B3",
        "Model Exchange, control_mode 1 or 2 (or a sensor period > 0), where a sample period is below the resolution of the time (e.g. \
         startTime 1e15, control_period 1e-3): fmi2NewDiscreteStates returns nextEventTime equal to (or before) \
         the current time, at every event iteration, each running a controller sample; Co-Simulation refuses \
         the same step ('control_period below the resolution of the time')",
    ),
    (
        "B4",
        "Model Exchange, control_mode 1 or 2 (or a sensor period > 0), after fmi2SetTime to a time 2^64 or more sample periods after \
         startTime (e.g. 2e16 with control_period 1e-3): fmi2NewDiscreteStates returns fmi2OK with nextEventTime \
         = startTime + (2^64 - 1) control_period, before the time; the next fmi2NewDiscreteStates overflows the \
         sample index (u64::MAX + 1): a panic, fmi2Fatal, in a build with overflow checks (the dev profile), a \
         wrap to sample 0 without them",
    ),
    (
        "B5",
        "fmi2DoStep: the stopTime tolerance, 1e-9 * max(|stopTime|, communicationStepSize, 1), added to stopTime \
         overflows to inf where stopTime is within 1e-9 of f64::MAX (e.g. stopTime = currentCommunicationPoint \
         = f64::MAX, step 1e308): a step past stopTime is not refused as such; the work limit refuses it \
         instead ('use shorter communication steps') and the instance goes to state Error, where a step past \
         stopTime leaves it in StepComplete",
    ),
    (
        "H4",
        "Model Exchange, an FMU state from crafted (re-checksummed) bytes: its clocks are checked when it \
         loads (finite, periods within their parameters' ranges) and a Co-Simulation step from it skips \
         the samples its clock missed, but its sample index at its time is not known here and may be 2^64 \
         or more (KNOWN B4's saturation, e.g. a time of 1.8e308): fmi2NewDiscreteStates may then return a \
         nextEventTime before the time",
    ),
];

// ---------------------------------------------------------------- the reference model

#[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord)]
enum Kind {
    Me,
    Cs,
}

/// The states an instance of this FMU can reach (no asynchronous steps, no
/// fmi2Discard from fmi2DoStep, so no StepInProgress/StepFailed/StepCanceled).
#[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord)]
enum St {
    Instantiated,
    Init,
    Event,
    Continuous,
    StepComplete,
    Terminated,
    Error,
}

impl St {
    /// The name the FMU uses for it (`State::name`).
    fn fmu_name(self) -> &'static str {
        match self {
            St::Instantiated => "Instantiated",
            St::Init => "InitializationMode",
            St::Event => "EventMode",
            St::Continuous => "ContinuousTimeMode",
            St::StepComplete => "StepComplete",
            St::Terminated => "Terminated",
            St::Error => "Error",
        }
    }
}

/// Declares the 44 functions once: the enum `F` and the list `ALL`.
macro_rules! functions {
    ($($f:ident),* $(,)?) => {
        /// The 44 functions.
        #[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord)]
        enum F {
            $($f),*
        }

        const ALL: [F; 44] = [$(F::$f),*];
    };
}

functions!(
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    Instantiate,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
);

use F::*;

impl F {
    fn name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// How often the generator picks it among the legal calls.
    fn weight(self) -> u32 {
        match self {
            DoStep => 40,
            SetReal | GetReal => 20,
            // SetInteger sets control_mode: often enough for the controlled paths.
            SetTime | SetContinuousStates | GetDerivatives | NewDiscreteStates | SetInteger => 10,
            EnterEventMode | EnterContinuousTimeMode | EnterInitializationMode | ExitInitializationMode => 8,
            SetupExperiment => 6,
            FreeInstance => 1,
            Reset | Terminate => 2,
            _ => 4,
        }
    }
}

/// FMI 2.0.x, tables in sections 3.2.3 (Model Exchange) and 4.2.4
/// (Co-Simulation): is `f` allowed in state `st` of an instance of `kind`?
/// States this FMU never reaches are left out; functions of the other
/// interface kind are never allowed.
fn standard_allows(f: F, kind: Kind, st: St) -> bool {
    use St::*;
    let cs = kind == Kind::Cs;
    match f {
        GetTypesPlatform | GetVersion | Instantiate => true,
        // Every state but StepInProgress and Fatal.
        SetDebugLogging
        | FreeInstance
        | Reset
        | GetFMUstate
        | SetFMUstate
        | FreeFMUstate
        | SerializedFMUstateSize
        | SerializeFMUstate
        | DeSerializeFMUstate => true,
        SetupExperiment | EnterInitializationMode => st == Instantiated,
        ExitInitializationMode => st == Init,
        Terminate if cs => st == StepComplete,
        Terminate => matches!(st, Event | Continuous),
        GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
            matches!(st, Init | StepComplete | Event | Continuous | Terminated | Error)
        }
        SetReal => matches!(st, Instantiated | Init | StepComplete | Event | Continuous),
        SetInteger | SetBoolean | SetString => matches!(st, Instantiated | Init | StepComplete | Event),
        // Model Exchange only.
        _ if cs && f < SetRealInputDerivatives && f > GetDirectionalDerivative => false,
        EnterEventMode => matches!(st, Event | Continuous),
        NewDiscreteStates | EnterContinuousTimeMode => st == Event,
        CompletedIntegratorStep | SetContinuousStates => st == Continuous,
        // In Event Mode only for a pure discrete-time FMU (note 8): not this one.
        SetTime => st == Continuous,
        GetDerivatives | GetEventIndicators | GetContinuousStates => {
            matches!(st, Init | Event | Continuous | Terminated | Error)
        }
        GetNominalsOfContinuousStates => {
            matches!(st, Instantiated | Init | Event | Continuous | Terminated | Error)
        }
        // Co-Simulation only.
        _ if !cs => false,
        SetRealInputDerivatives => matches!(st, Instantiated | Init | StepComplete),
        GetRealOutputDerivatives => matches!(st, StepComplete | Terminated | Error),
        DoStep => st == StepComplete,
        CancelStep => false, // StepInProgress only: steps are never asynchronous
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            matches!(st, StepComplete | Terminated)
        }
    }
}

/// Where the FMU documents or shows a different choice (KNOWN D1, D3).
fn deviation(f: F, kind: Kind, st: St) -> Option<&'static str> {
    match (f, kind, st) {
        (SetTime, Kind::Me, St::Event) => Some("D1"),
        (SetInteger | SetBoolean | SetString, Kind::Me, St::Continuous) => Some("D3"),
        _ => None,
    }
}

/// What the model knows of one instance; what fmi2GetFMUstate saves.
#[derive(Clone, Debug)]
struct Snap {
    kind: Kind,
    st: St,
    /// The FMU's time (s), meaningful after initialization.
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// Current value of every variable (table order); None: not known.
    values: Option<Vec<f64>>,
    /// A parameter may differ from its default (initialization may fail).
    dirty: bool,
    /// An input derivative may be non-zero (a step may fail on it).
    slopes: bool,
    init: Option<InitInfo>,
    /// Model Exchange: time up to which controller samples have run (s).
    clock: f64,
    /// Model Exchange: the continuous states last set, if unchanged since.
    x: Option<[f64; NX]>,
    /// Restored from crafted bytes: clocks and values unknown (steps from it
    /// are checked to return; its event iteration is KNOWN H4).
    crafted: bool,
}

impl Snap {
    fn fresh(kind: Kind, table: &Table) -> Self {
        Self {
            kind,
            st: St::Instantiated,
            time: 0.0,
            start: 0.0,
            stop: None,
            values: Some(table.vars.iter().map(|v| v.default).collect()),
            dirty: false,
            slopes: false,
            init: None,
            clock: 0.0,
            x: None,
            crafted: false,
        }
    }

    fn info(&self) -> InitInfo {
        self.init.unwrap_or(InitInfo::WORST)
    }
}

/// Log categories, as the FMU names them; index into `Inst::logging`.
const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

fn category_of(status: c_int) -> usize {
    match status {
        1 => 1,
        2 => 2,
        3 => 3,
        4 => 4,
        _ => 0,
    }
}

struct Inst {
    id: u32,
    c: fmi2Component,
    name: String,
    log: Box<Log>,
    m: Snap,
    /// Which categories reach the logger (README: problems unless switched
    /// off; logEvents and logAll follow loggingOn).
    logging: [bool; 6],
}

impl Inst {
    fn logs(&self, status: c_int) -> bool {
        self.logging[category_of(status)] || self.logging[5]
    }
}

/// A saved FMU state and what the model knows of it.
struct Saved {
    ptr: fmi2FMUstate,
    /// None: from crafted bytes, unknown.
    snap: Option<Snap>,
    /// Its serialization, if known.
    blob: Option<Vec<u8>>,
}

/// Bytes that fmi2SerializeFMUstate wrote.
struct Blob {
    bytes: Vec<u8>,
    snap: Snap,
}

// ---------------------------------------------------------------- the driver

/// How a call is expected to end.
struct Expect {
    allowed: Vec<fmi2Status>,
    why: String,
    /// On fmi2Error, with logStatusError on: some message of status fmi2Error
    /// contains every one of these (the reason the model predicts).
    says: Vec<String>,
}

impl Expect {
    fn only(status: fmi2Status, why: impl Into<String>) -> Self {
        Self {
            allowed: vec![status],
            why: why.into(),
            says: vec![],
        }
    }
    fn any(allowed: &[fmi2Status], why: impl Into<String>) -> Self {
        Self {
            allowed: allowed.to_vec(),
            why: why.into(),
            says: vec![],
        }
    }
    fn error(why: impl Into<String>) -> Self {
        Self::only(fmi2Error, why)
    }
    /// fmi2Error, with a message that contains each of `says`.
    fn refusal(why: impl Into<String>, says: &[&str]) -> Self {
        Self {
            says: says.iter().map(|s| s.to_string()).collect(),
            ..Self::error(why)
        }
    }
    fn ok() -> Self {
        Self::only(fmi2OK, "legal call, valid arguments")
    }
}

/// Value-reference arguments of a Get/Set-like call.
struct VrArgs {
    vrs: Vec<u32>,
    n: usize,
    vr_null: bool,
    values_null: bool,
    /// Every reference is one of the base type.
    refs_valid: bool,
}

impl VrArgs {
    fn nulls_ok(&self) -> bool {
        self.n == 0 || (!self.vr_null && !self.values_null)
    }
    fn vr_ptr(&self) -> *const fmi2ValueReference {
        if self.vr_null {
            null()
        } else {
            self.vrs.as_ptr()
        }
    }
}

struct Fuzz {
    rng: Rng,
    seed: u64,
    /// `FMI_FUZZ_STRICT`: "1" (every KNOWN case) or a list of ids ("H4,B5").
    strict: String,
    table: Table,
    guid: CString,
    insts: Vec<Inst>,
    next_id: u32,
    saved: Vec<Saved>,
    blobs: Vec<Blob>,
    calls: u64,
    probes: u64,
    stats: BTreeMap<F, [u64; 5]>,
    visits: BTreeMap<(Kind, St), u64>,
    known: BTreeMap<&'static str, u64>,
    /// How often each refusal path (and other rare path) was reached.
    reached: BTreeMap<&'static str, u64>,
    /// FNV-1a of every call made and every status returned (pointers left out).
    digest: u64,
    watch: Arc<Watch>,
    /// Description of the call under way.
    current: String,
}

fn status_name(s: fmi2Status) -> &'static str {
    match s {
        fmi2OK => "OK",
        fmi2Warning => "Warning",
        fmi2Discard => "Discard",
        fmi2Error => "Error",
        fmi2Fatal => "Fatal",
        fmi2Pending => "Pending",
    }
}

fn bool_ok(b: fmi2Boolean) -> bool {
    b == FMI2_TRUE || b == FMI2_FALSE
}

impl Fuzz {
    fn new(seed: u64, strict: String, watch: Arc<Watch>) -> Self {
        Self {
            rng: Rng(seed),
            seed,
            strict,
            table: Table::new(),
            guid: CString::new(guid::<Simulator>()).unwrap(),
            insts: vec![],
            next_id: 0,
            saved: vec![],
            blobs: vec![],
            calls: 0,
            probes: 0,
            stats: BTreeMap::new(),
            visits: BTreeMap::new(),
            known: BTreeMap::new(),
            reached: BTreeMap::new(),
            digest: 0xcbf2_9ce4_8422_2325,
            watch,
            current: String::new(),
        }
    }

    // ------------------------------------------------------------ bookkeeping

    fn begin(&mut self, description: String) {
        self.calls += 1;
        self.digest = digest_text(self.digest, &description);
        self.current = format!("#{} {description}", self.calls);
        let mut tail = self.watch.tail.lock().unwrap();
        if tail.len() >= self.watch.tail_len {
            tail.pop_front();
        }
        tail.push_back(self.current.clone());
        drop(tail);
        self.watch.calls.store(self.calls, Ordering::Relaxed);
        let now = self.watch.epoch.elapsed().as_millis() as u64;
        self.watch.started_ms.store(now.max(1), Ordering::Relaxed);
    }

    fn end(&mut self) {
        self.watch.started_ms.store(0, Ordering::Relaxed);
    }

    fn fail(&self, what: &str) -> ! {
        panic!(
            "\nfmi_fuzz FAILED: {what}\n  at call {}\n  seed {} (reproduce: FMI_FUZZ_SEED={} FMI_FUZZ_CALLS={}{} \
             cargo test --test fmi_fuzz -- --nocapture)\n  last calls:\n{}",
            self.current,
            self.seed,
            self.seed,
            self.calls,
            strict_env(&self.strict),
            self.watch.tail_text()
        )
    }

    /// Whether the known case `id` is checked against the standard (not avoided).
    fn strict(&self, id: &str) -> bool {
        self.strict == "1" || self.strict.split(',').any(|s| s.trim() == id)
    }

    fn known(&mut self, id: &'static str) {
        *self.known.entry(id).or_default() += 1;
    }

    /// Counts a path the run must reach (asserted at the end).
    fn reach(&mut self, path: &'static str) {
        debug_assert!(PATHS.contains(&path), "{path} is not in PATHS");
        *self.reached.entry(path).or_default() += 1;
    }

    /// Counts a returned status (index 0..=4: OK .. Fatal) of `f`, into the digest too.
    fn tally(&mut self, f: F, k: usize) {
        self.stats.entry(f).or_default()[k] += 1;
        self.digest = fnv1a64_from(self.digest, &[f as u8, k as u8]);
    }

    /// The state-machine verdict for `f` on instance `i`: None if legal, else
    /// the expectation of an illegal call.
    fn gate(&mut self, f: F, i: usize) -> Option<Expect> {
        let (kind, st) = (self.insts[i].m.kind, self.insts[i].m.st);
        let mut legal = standard_allows(f, kind, st);
        if let Some(id) = deviation(f, kind, st) {
            self.known(id);
            if !self.strict(id) {
                legal = !legal;
            }
        }
        (!legal).then(|| Expect::error(format!("{} is not allowed in {st:?} ({kind:?})", f.name())))
    }

    /// Checks a returned status and what was logged, for a call on instance `i`.
    fn check(&mut self, f: F, i: Option<usize>, status: fmi2Status, expect: &Expect) -> Vec<Msg> {
        self.end();
        self.tally(f, (status as usize).min(4));
        let messages = i.map(|i| self.insts[i].log.take()).unwrap_or_default();
        if status == fmi2Fatal {
            self.fail(&format!(
                "{} returned fmi2Fatal (a panic was caught); logged: {messages:?}",
                f.name()
            ));
        }
        if !expect.allowed.contains(&status) {
            let allowed: Vec<_> = expect.allowed.iter().map(|&s| status_name(s)).collect();
            self.fail(&format!(
                "{} returned {} but the model expects {allowed:?} ({}); logged: {messages:?}",
                f.name(),
                status_name(status),
                expect.why
            ));
        }
        if let Some(i) = i {
            self.check_log(f, i, status, &messages);
            let says = &expect.says;
            if status == fmi2Error && !says.is_empty() && self.insts[i].logs(3) {
                let said = messages
                    .iter()
                    .any(|m| m.status == 3 && says.iter().all(|s| m.text.contains(s.as_str())));
                if !said {
                    self.fail(&format!(
                        "{} returned fmi2Error ({}) without a message saying {says:?}; logged: {messages:?}",
                        f.name(),
                        expect.why
                    ));
                }
            }
        }
        messages
    }

    fn check_log(&mut self, f: F, i: usize, status: fmi2Status, messages: &[Msg]) {
        let prefix = format!("{}: ", f.name());
        let inst = &self.insts[i];
        let status = status as c_int;
        for m in messages {
            let problem = if m.format != "%s" {
                Some("the format is not \"%s\"")
            } else if m.instance != inst.name {
                Some("the instance name is not the instance's")
            } else if m.category != CATEGORIES[category_of(m.status)] {
                Some("the category does not match the status")
            } else if !inst.logs(m.status) {
                Some("its category is switched off")
            } else if m.status > status {
                Some("its status is worse than the call's")
            } else if !m.text.starts_with(&prefix) {
                Some("it does not start with the function's name")
            } else {
                None
            };
            if let Some(problem) = problem {
                self.fail(&format!("{} logged {m:?}: {problem}", f.name()));
            }
        }
        if (1..=3).contains(&status) {
            let logged = messages.iter().any(|m| m.status == status);
            if inst.logs(status) && !logged {
                self.fail(&format!(
                    "{} returned status {status} without logging a message of that status (logged: {messages:?})",
                    f.name()
                ));
            }
        }
    }

    /// The FMU's own state and time, read through the component pointer
    /// (the instance behind it is `Instance<Simulator>`, see `src/fmi2/ffi.rs`).
    fn actual(&self, i: usize) -> (&'static str, f64) {
        // SAFETY: `c` is live (not freed) and no call into it is under way;
        // the read is shared and ends before the next call.
        let instance = unsafe { &*(self.insts[i].c as *const Instance<Simulator>) };
        (instance.state.name(), instance.time())
    }

    /// After every call on a live instance: the FMU's state (and time, where
    /// the model knows it) agrees with the model.
    fn agree(&mut self, f: F, i: usize) {
        let (state, time) = self.actual(i);
        let m = &self.insts[i].m;
        if state != m.st.fmu_name() {
            self.fail(&format!(
                "after {}: the FMU is in state {state}, the model says {:?}",
                f.name(),
                m.st
            ));
        }
        let time_known = matches!(m.st, St::StepComplete | St::Event | St::Continuous)
            || (m.st == St::Terminated && m.kind == Kind::Cs);
        if time_known && !m.crafted && time.to_bits() != m.time.to_bits() {
            self.fail(&format!(
                "after {}: the FMU's time is {time:e}, the model says {:e}",
                f.name(),
                m.time
            ));
        }
    }

    /// Re-reads what the model cannot know after restoring crafted bytes.
    fn resync(&mut self, i: usize) {
        let (state, time) = self.actual(i);
        let st = [
            St::Instantiated,
            St::Init,
            St::Event,
            St::Continuous,
            St::StepComplete,
            St::Terminated,
            St::Error,
        ]
        .into_iter()
        .find(|s| s.fmu_name() == state)
        .unwrap_or_else(|| self.fail(&format!("restored into unexpected state {state}")));
        let kind = self.insts[i].m.kind;
        let ok_for_kind = match kind {
            Kind::Cs => !matches!(st, St::Event | St::Continuous),
            Kind::Me => st != St::StepComplete,
        };
        if !ok_for_kind {
            self.fail(&format!("a {kind:?} instance was restored into state {state}"));
        }
        let m = &mut self.insts[i].m;
        *m = Snap {
            st,
            time,
            clock: time,
            values: None,
            dirty: true,
            slopes: true,
            init: None,
            x: None,
            crafted: true,
            ..m.clone()
        };
    }

    fn describe_vrs(a: &VrArgs) -> String {
        if a.n > 16 {
            format!("n={} vr={}", a.n, if a.vr_null { "NULL" } else { "[..]" })
        } else {
            format!(
                "n={} vr={}{:?} values{}",
                a.n,
                if a.vr_null { "NULL" } else { "" },
                a.vrs,
                if a.values_null { "=NULL" } else { "" }
            )
        }
    }

    fn gen_vr_args(&mut self, base: Base) -> VrArgs {
        let r = self.rng.below(100);
        if r < 4 {
            return VrArgs {
                vrs: vec![],
                n: usize::MAX,
                vr_null: true,
                values_null: true,
                refs_valid: false,
            };
        }
        let n = if r < 10 { 0 } else { 1 + self.rng.below(8) };
        let all_valid = self.rng.chance(0.75);
        let vrs: Vec<u32> = (0..n)
            .map(|_| {
                let valid = all_valid || self.rng.chance(0.8);
                self.table.vr(&mut self.rng, base, valid)
            })
            .collect();
        let refs_valid = vrs.iter().all(|&vr| self.table.find(base, vr).is_some());
        let (vr_null, values_null) = match self.rng.below(20) {
            0 => (true, false),
            1 => (false, true),
            2 => (true, true),
            _ => (false, false),
        };
        VrArgs {
            vrs,
            n,
            vr_null,
            values_null,
            refs_valid,
        }
    }

    // ------------------------------------------------------------ the loop

    fn step(&mut self) {
        if self.calls > 0 && self.calls % EPISODE == 0 {
            self.teardown();
        }
        if self.insts.is_empty() || (self.insts.len() < MAX_INSTANCES && self.rng.chance(0.01)) {
            return self.op_instantiate();
        }
        if self.rng.chance(0.004) {
            return self.op_null_component();
        }
        let i = self.rng.below(self.insts.len());
        let f = if self.rng.chance(0.8) {
            let (kind, st) = (self.insts[i].m.kind, self.insts[i].m.st);
            let legal: Vec<F> = ALL
                .into_iter()
                .filter(|&f| f != Instantiate && standard_allows(f, kind, st))
                .collect();
            let total: u32 = legal.iter().map(|f| f.weight()).sum();
            let mut r = self.rng.below(total as usize) as u32;
            *legal
                .iter()
                .find(|f| {
                    if r < f.weight() {
                        true
                    } else {
                        r -= f.weight();
                        false
                    }
                })
                .unwrap()
        } else {
            ALL[self.rng.below(ALL.len())]
        };
        *self
            .visits
            .entry((self.insts[i].m.kind, self.insts[i].m.st))
            .or_default() += 1;
        self.dispatch(f, i);
    }

    fn dispatch(&mut self, f: F, i: usize) {
        match f {
            GetTypesPlatform | GetVersion => self.op_platform(f),
            Instantiate => self.op_instantiate(),
            FreeInstance => self.op_free_instance(i),
            SetDebugLogging => self.op_set_debug_logging(i),
            SetupExperiment => self.op_setup_experiment(i),
            EnterInitializationMode
            | ExitInitializationMode
            | Terminate
            | Reset
            | CancelStep
            | EnterEventMode
            | EnterContinuousTimeMode => self.op_simple(f, i),
            GetReal | GetInteger | GetBoolean => self.op_get(f, i),
            SetReal | SetInteger | SetBoolean => self.op_set(f, i),
            GetString | SetString => self.op_string(f, i),
            GetFMUstate => self.op_get_fmu_state(i),
            SetFMUstate => self.op_set_fmu_state(i),
            FreeFMUstate => self.op_free_fmu_state(i),
            SerializedFMUstateSize => self.op_serialized_size(i),
            SerializeFMUstate => self.op_serialize(i),
            DeSerializeFMUstate => self.op_deserialize(i),
            GetDirectionalDerivative => self.op_directional(i),
            NewDiscreteStates => self.op_new_discrete_states(i),
            CompletedIntegratorStep => self.op_completed_integrator_step(i),
            SetTime => self.op_set_time(i),
            SetContinuousStates => self.op_set_continuous_states(i),
            GetDerivatives | GetEventIndicators | GetContinuousStates | GetNominalsOfContinuousStates => {
                self.op_me_get(f, i)
            }
            SetRealInputDerivatives => self.op_input_derivatives(i),
            GetRealOutputDerivatives => self.op_output_derivatives(i),
            DoStep => self.op_do_step(i),
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                self.op_status(f, i)
            }
        }
        if f != FreeInstance && i < self.insts.len() {
            self.agree(f, i);
        }
    }

    /// Frees every FMU state and instance.
    fn teardown(&mut self) {
        if self.insts.is_empty() && !self.saved.is_empty() {
            self.op_instantiate_valid(Kind::Cs);
        }
        while let Some(s) = self.saved.pop() {
            let c = self.insts[0].c;
            let mut ptr = s.ptr;
            self.begin(format!(
                "teardown fmi2FreeFMUstate(i{}, {ptr:p})",
                self.insts[0].id
            ));
            // SAFETY: a live instance and a state this library made, not yet freed.
            let status = unsafe { fmi2FreeFMUstate(c, &mut ptr) };
            self.check(FreeFMUstate, Some(0), status, &Expect::ok());
            assert!(ptr.is_null());
        }
        self.blobs.clear();
        while !self.insts.is_empty() {
            let last = self.insts.len() - 1;
            self.op_free(last);
        }
    }

    // ------------------------------------------------------------ common functions

    fn op_platform(&mut self, f: F) {
        self.begin(f.name());
        let (got, want) = if f == GetTypesPlatform {
            (fmi2GetTypesPlatform(), "default")
        } else {
            (fmi2GetVersion(), "2.0")
        };
        self.end();
        // SAFETY: the FMU returns a pointer to a static NUL-terminated string.
        let got = unsafe { CStr::from_ptr(got) }.to_str().unwrap_or("<not UTF-8>");
        self.tally(f, 0);
        if got != want {
            self.fail(&format!("{} returned {got:?}, not {want:?}", f.name()));
        }
    }

    fn op_instantiate_valid(&mut self, kind: Kind) {
        self.instantiate(Some(kind));
    }

    fn op_instantiate(&mut self) {
        self.instantiate(None);
    }

    /// fmi2Instantiate with random (or, with `valid`, good) arguments.
    fn instantiate(&mut self, valid: Option<Kind>) {
        let id = self.next_id;
        self.next_id += 1;
        let rng = &mut self.rng;
        let good = valid.is_some() || rng.chance(0.85);
        let name = CString::new(format!("fuzz{id}")).unwrap();
        let bad_name: &[u8] = rng.pick(&[&b"\xff\xfename\0"[..], &b"\0"[..]]);
        let (name_ptr, name_ok) = match (good, rng.below(3)) {
            (true, _) | (false, 0) => (name.as_ptr(), true),
            (false, 1) => (null(), false),
            (false, _) => (bad_name.as_ptr() as *const c_char, false),
        };
        let fmu_type: c_int = match valid {
            Some(Kind::Me) => FMI2_MODEL_EXCHANGE,
            Some(Kind::Cs) => FMI2_CO_SIMULATION,
            None if good || rng.chance(0.5) => rng.pick(&[FMI2_MODEL_EXCHANGE, FMI2_CO_SIMULATION]),
            None => rng.pick(&[2, -1, i32::MAX, i32::MIN]),
        };
        let wrong_guid = c"{00000000-0000-0000-0000-000000000000}";
        let (guid_ptr, guid_ok) = match (good, rng.below(3)) {
            (true, _) | (false, 0) => (self.guid.as_ptr(), true),
            (false, 1) => (null(), false),
            (false, _) => (wrong_guid.as_ptr(), false),
        };
        let resource = rng.pick(&[c"".as_ptr(), null(), c"file:///nonexistent/resources".as_ptr()]);
        let log = Box::new(Log::default());
        let mut functions = callbacks(&log);
        let (functions_ptr, functions_ok) = match (good, rng.below(3)) {
            (true, _) | (false, 0) => (&functions as *const fmi2CallbackFunctions, true),
            (false, 1) => (null(), false),
            (false, _) => {
                functions.logger = None;
                (&functions as *const fmi2CallbackFunctions, false)
            }
        };
        let visible = rng.pick(&[FMI2_FALSE, FMI2_TRUE, 7]);
        let logging_on = rng.pick(&[FMI2_FALSE, FMI2_FALSE, FMI2_TRUE, -3]);
        let kind = match fmu_type {
            FMI2_MODEL_EXCHANGE => Some(Kind::Me),
            FMI2_CO_SIMULATION => Some(Kind::Cs),
            _ => None,
        };
        let expected = name_ok && guid_ok && functions_ok && kind.is_some();
        self.begin(format!(
            "fmi2Instantiate(name={}, type={fmu_type}, guid={}, functions={}, visible={visible}, loggingOn={logging_on}) -> i{id}",
            if name_ok { "ok" } else if name_ptr.is_null() { "NULL" } else { "bad" },
            if guid_ok { "ok" } else if guid_ptr.is_null() { "NULL" } else { "wrong" },
            if functions_ok { "ok" } else if functions_ptr.is_null() { "NULL" } else { "no logger" },
        ));
        // SAFETY: every pointer is NULL or valid for the call; the callback
        // table and the Log it points to outlive the instance (kept in Inst).
        let c = unsafe {
            fmi2Instantiate(
                name_ptr,
                fmu_type,
                guid_ptr,
                resource,
                functions_ptr,
                visible,
                logging_on,
            )
        };
        self.end();
        self.tally(Instantiate, if c.is_null() { 3 } else { 0 });
        let messages = log.take();
        if c.is_null() == expected {
            self.fail(&format!(
                "fmi2Instantiate returned {c:p}, expected {} (logged {messages:?})",
                if expected { "an instance" } else { "NULL" }
            ));
        }
        if c.is_null() {
            let logger = !functions_ptr.is_null() && functions_ok;
            let named = messages
                .iter()
                .any(|m| m.status == 3 && m.text.starts_with("fmi2Instantiate: "));
            if logger && !named {
                self.fail(&format!(
                    "fmi2Instantiate failed without an error message: {messages:?}"
                ));
            }
            if !logger && !messages.is_empty() {
                self.fail("fmi2Instantiate logged through a logger it was not given");
            }
            return;
        }
        let on = logging_on != FMI2_FALSE;
        let inst = Inst {
            id,
            c,
            name: format!("fuzz{id}"),
            log,
            m: Snap::fresh(kind.unwrap(), &self.table),
            logging: [on, true, true, true, true, on],
        };
        self.insts.push(inst);
        let i = self.insts.len() - 1;
        // Each message names fmi2Instantiate (check_log), also the logEvents
        // line that loggingOn = true produces.
        if on && messages.iter().any(|m| m.category == "logEvents") {
            self.reach("fmi2Instantiate logged an event (loggingOn)");
        }
        self.check_log(Instantiate, i, fmi2OK, &messages);
        self.agree(Instantiate, i);
    }

    fn op_free_instance(&mut self, i: usize) {
        self.op_free(i);
    }

    fn op_free(&mut self, i: usize) {
        let inst = self.insts.remove(i);
        self.begin(format!("fmi2FreeInstance(i{})", inst.id));
        // SAFETY: a live instance, freed exactly once; nothing uses it after.
        unsafe { fmi2FreeInstance(inst.c) };
        self.end();
        self.tally(FreeInstance, 0);
        let messages = inst.log.take();
        if messages.iter().any(|m| m.status > 0) {
            self.fail(&format!("fmi2FreeInstance logged a problem: {messages:?}"));
        }
    }

    /// Any function with a NULL component: fmi2Error (FreeInstance: nothing).
    fn op_null_component(&mut self) {
        let f = ALL[self.rng.below(ALL.len())];
        if matches!(f, GetTypesPlatform | GetVersion | Instantiate) {
            return;
        }
        self.begin(format!("{}(NULL component, ...)", f.name()));
        let c: fmi2Component = null_mut();
        let mut state: fmi2FMUstate = null_mut();
        let mut size = 0usize;
        let mut real = 0.0f64;
        let mut int: fmi2Integer = 0;
        let mut flag: fmi2Boolean = 0;
        let mut string: fmi2String = null();
        let mut status_out = fmi2OK;
        let mut info = fmi2EventInfo::default();
        let (mut b1, mut b2) = (0, 0);
        let mut x = [0.0; NX];
        // SAFETY: a NULL component is refused before anything else is read;
        // every other pointer is valid anyway.
        let status = unsafe {
            match f {
                FreeInstance => {
                    fmi2FreeInstance(c);
                    self.end();
                    return;
                }
                SetDebugLogging => fmi2SetDebugLogging(c, 1, 0, null()),
                SetupExperiment => fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
                EnterInitializationMode => fmi2EnterInitializationMode(c),
                ExitInitializationMode => fmi2ExitInitializationMode(c),
                Terminate => fmi2Terminate(c),
                Reset => fmi2Reset(c),
                GetReal => fmi2GetReal(c, null(), 0, null_mut()),
                GetInteger => fmi2GetInteger(c, null(), 0, null_mut()),
                GetBoolean => fmi2GetBoolean(c, null(), 0, null_mut()),
                GetString => fmi2GetString(c, null(), 0, null_mut()),
                SetReal => fmi2SetReal(c, null(), 0, null()),
                SetInteger => fmi2SetInteger(c, null(), 0, null()),
                SetBoolean => fmi2SetBoolean(c, null(), 0, null()),
                SetString => fmi2SetString(c, null(), 0, null()),
                GetFMUstate => fmi2GetFMUstate(c, &mut state),
                SetFMUstate => fmi2SetFMUstate(c, null_mut()),
                FreeFMUstate => fmi2FreeFMUstate(c, &mut state),
                SerializedFMUstateSize => fmi2SerializedFMUstateSize(c, null_mut(), &mut size),
                SerializeFMUstate => fmi2SerializeFMUstate(c, null_mut(), null_mut(), 0),
                DeSerializeFMUstate => fmi2DeSerializeFMUstate(c, null(), 0, &mut state),
                GetDirectionalDerivative => {
                    fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut())
                }
                EnterEventMode => fmi2EnterEventMode(c),
                NewDiscreteStates => fmi2NewDiscreteStates(c, &mut info),
                EnterContinuousTimeMode => fmi2EnterContinuousTimeMode(c),
                CompletedIntegratorStep => fmi2CompletedIntegratorStep(c, 1, &mut b1, &mut b2),
                SetTime => fmi2SetTime(c, 0.0),
                SetContinuousStates => fmi2SetContinuousStates(c, x.as_ptr(), NX),
                GetDerivatives => fmi2GetDerivatives(c, x.as_mut_ptr(), NX),
                GetEventIndicators => fmi2GetEventIndicators(c, x.as_mut_ptr(), NZ),
                GetContinuousStates => fmi2GetContinuousStates(c, x.as_mut_ptr(), NX),
                GetNominalsOfContinuousStates => fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), NX),
                SetRealInputDerivatives => fmi2SetRealInputDerivatives(c, null(), 0, null(), null()),
                GetRealOutputDerivatives => fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()),
                DoStep => fmi2DoStep(c, 0.0, 1e-3, 1),
                CancelStep => fmi2CancelStep(c),
                GetStatus => fmi2GetStatus(c, 0, &mut status_out),
                GetRealStatus => fmi2GetRealStatus(c, 2, &mut real),
                GetIntegerStatus => fmi2GetIntegerStatus(c, 0, &mut int),
                GetBooleanStatus => fmi2GetBooleanStatus(c, 3, &mut flag),
                GetStringStatus => fmi2GetStringStatus(c, 1, &mut string),
                GetTypesPlatform | GetVersion | Instantiate => unreachable!(),
            }
        };
        self.check(f, None, status, &Expect::error("NULL component"));
        for j in 0..self.insts.len() {
            let messages = self.insts[j].log.take();
            if !messages.is_empty() {
                self.fail(&format!(
                    "a call with a NULL component logged to instance {j}: {messages:?}"
                ));
            }
        }
    }

    fn op_set_debug_logging(&mut self, i: usize) {
        let illegal = self.gate(SetDebugLogging, i);
        let rng = &mut self.rng;
        let on = rng.pick(&[FMI2_TRUE, FMI2_FALSE, FMI2_TRUE, 2]);
        let n = match rng.below(10) {
            0..=3 => 0,
            4 => usize::MAX,
            _ => 1 + rng.below(3),
        };
        let unknown = c"logNonsense";
        let non_utf8 = b"log\xffAll\0";
        let mut names: Vec<fmi2String> = vec![];
        let mut valid = true;
        let mut chosen = vec![];
        if n != usize::MAX {
            for _ in 0..n {
                match rng.below(12) {
                    0 => {
                        names.push(unknown.as_ptr());
                        valid = false;
                    }
                    1 => {
                        names.push(null());
                        valid = false;
                    }
                    2 => {
                        names.push(non_utf8.as_ptr() as *const c_char);
                        valid = false;
                    }
                    _ => {
                        // Rarely switch error logging off: an Error then logs nothing.
                        let k = if on == FMI2_FALSE && rng.chance(0.7) {
                            rng.pick(&[0, 1, 2, 5])
                        } else {
                            rng.below(6)
                        };
                        names.push(CATEGORY_C[k].as_ptr());
                        chosen.push(k);
                    }
                }
            }
        }
        let array_null = n == usize::MAX || (n > 0 && rng.chance(0.05));
        if array_null && n > 0 {
            valid = false;
        }
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2SetDebugLogging(i{}, {on}, n={n}, {})",
            self.insts[i].id,
            if array_null {
                "NULL".into()
            } else {
                format!("{:?}", chosen.iter().map(|&k| CATEGORIES[k]).collect::<Vec<_>>())
            }
        ));
        let ptr = if array_null { null() } else { names.as_ptr() };
        // SAFETY: `ptr` is NULL or holds `n` entries, each NULL or NUL-terminated.
        let status = unsafe { fmi2SetDebugLogging(c, on, n, ptr) };
        let expect = illegal.unwrap_or_else(|| {
            if valid {
                Expect::ok()
            } else {
                Expect::error("a NULL, unknown or non-UTF-8 category")
            }
        });
        self.check(SetDebugLogging, Some(i), status, &expect);
        if status == fmi2OK {
            let logging = &mut self.insts[i].logging;
            let on = on != FMI2_FALSE;
            if n == 0 {
                *logging = [on, true, true, true, true, on];
            } else {
                for k in chosen {
                    logging[k] = on;
                }
            }
        }
    }

    fn op_setup_experiment(&mut self, i: usize) {
        let illegal = self.gate(SetupExperiment, i);
        let rng = &mut self.rng;
        let tolerance_defined = rng.pick(&[FMI2_FALSE, FMI2_TRUE]);
        let tolerance = rng.pick(&[1e-6, 0.0, -1.0, f64::NAN, f64::INFINITY, 5e-324]);
        let start = match rng.below(10) {
            0..=4 => 0.0,
            5 => rng.pick(&[1.0, -5.0, 1e6, -1e6, 1e9, 5e-324, -0.0]),
            // Where control_period 1e-3 is below the time's resolution (from ~1e13).
            6 => rng.pick(&[1e308, -1e308, 1e13, 1e15, 1e18, f64::MAX]),
            7 => non_finite(rng),
            _ => rng.range(-100.0, 100.0),
        };
        let stop_defined = rng.pick(&[FMI2_FALSE, FMI2_TRUE, FMI2_TRUE]);
        let stop_kind = rng.below(7);
        let (stop_a, stop_b) = (rng.range(0.0, 5.0), rng.range(5.0, 1000.0));
        let stop_special = rng.pick(&[f64::NAN, -f64::INFINITY, 1e308, 1e308]);
        let stop = match stop_kind {
            0 => start + stop_a,
            1 => start + stop_b,
            2 => start,
            3 => f64::INFINITY,
            4 => start - 1.0 - start.abs() * 1e-3,
            // Far enough for a step beyond the work limit.
            5 => start + 1e12,
            _ => stop_special,
        };
        let stop_ok = stop_defined == FMI2_FALSE || (!stop.is_nan() && stop >= start);
        let valid = start.is_finite() && stop_ok;
        self.begin(format!(
            "fmi2SetupExperiment(i{}, {tolerance_defined}, {tolerance:e}, {start:e}, {stop_defined}, {stop:e})",
            self.insts[i].id
        ));
        let c = self.insts[i].c;
        // SAFETY: `c` is a live instance of this driver.
        let status =
            unsafe { fmi2SetupExperiment(c, tolerance_defined, tolerance, start, stop_defined, stop) };
        let expect = illegal.unwrap_or_else(|| {
            if valid {
                Expect::ok()
            } else if !start.is_finite() {
                Expect::refusal("startTime not finite", &["startTime"])
            } else {
                Expect::refusal("stopTime < startTime", &["stopTime"])
            }
        });
        self.check(SetupExperiment, Some(i), status, &expect);
        if status == fmi2OK {
            let m = &mut self.insts[i].m;
            m.start = start;
            m.stop = (stop_defined != FMI2_FALSE).then_some(stop);
        }
    }

    /// Building the model from the current parameters (fmi2ExitInitializationMode,
    /// or a read in Initialization Mode after a change) must fail if an airframe
    /// parameter exceeds `MAGNITUDE_LIMIT`; the message says so unless an
    /// earlier check (z0 < 0 with ground contact) speaks first.
    fn too_large(&self, i: usize) -> Option<Expect> {
        let values = self.insts[i].m.values.as_ref()?;
        let (name, says) = self.table.too_large(values)?;
        let why = format!("an airframe parameter ({name}, perhaps others) exceeds 1e50 in magnitude");
        Some(if says {
            Expect::refusal(why, &["exceeds 1e50"])
        } else {
            Expect::error(why)
        })
    }

    /// The functions without arguments (besides the instance).
    fn op_simple(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let c = self.insts[i].c;
        self.begin(format!("{}(i{})", f.name(), self.insts[i].id));
        // SAFETY: `c` is a live instance of this driver.
        let status = unsafe {
            match f {
                EnterInitializationMode => fmi2EnterInitializationMode(c),
                ExitInitializationMode => fmi2ExitInitializationMode(c),
                Terminate => fmi2Terminate(c),
                Reset => fmi2Reset(c),
                CancelStep => fmi2CancelStep(c),
                EnterEventMode => fmi2EnterEventMode(c),
                EnterContinuousTimeMode => fmi2EnterContinuousTimeMode(c),
                _ => unreachable!(),
            }
        };
        let too_large = self.too_large(i);
        let m = &self.insts[i].m;
        let expect = illegal.unwrap_or_else(|| match f {
            // Default parameters: the paper's inertia (Izz > Ixx + Iyy) is only a note.
            ExitInitializationMode if !m.dirty => Expect::only(fmi2OK, "default parameters"),
            ExitInitializationMode if too_large.is_some() => too_large.unwrap(),
            ExitInitializationMode => Expect::any(
                &[fmi2OK, fmi2Warning, fmi2Error],
                "changed parameters may be invalid or implausible",
            ),
            _ => Expect::ok(),
        });
        let refused_large = expect.why.starts_with("an airframe parameter");
        self.check(f, Some(i), status, &expect);
        if refused_large {
            self.reach("fmi2ExitInitializationMode refused an airframe parameter above 1e50");
        }
        if status > fmi2Warning {
            return;
        }
        let table = &self.table;
        let m = &mut self.insts[i].m;
        match f {
            EnterInitializationMode => m.st = St::Init,
            ExitInitializationMode => {
                m.st = if m.kind == Kind::Cs {
                    St::StepComplete
                } else {
                    St::Event
                };
                m.time = m.start;
                m.clock = m.start;
                m.x = None;
                m.init = m.values.as_ref().map(|v| InitInfo::from_values(table, v));
            }
            Terminate => m.st = St::Terminated,
            Reset => *m = Snap::fresh(m.kind, table),
            EnterEventMode => m.st = St::Event,
            EnterContinuousTimeMode => m.st = St::Continuous,
            _ => {}
        }
    }

    // ------------------------------------------------------------ values

    fn op_get(&mut self, f: F, i: usize) {
        let base = match f {
            GetReal => Base::Real,
            GetInteger => Base::Integer,
            _ => Base::Boolean,
        };
        let illegal = self.gate(f, i);
        let a = self.gen_vr_args(base);
        let buffer = if a.n > 16 { 0 } else { a.n };
        let mut reals = vec![f64::from_bits(SENTINEL); buffer];
        let mut ints: Vec<c_int> = vec![i32::MIN + 7; buffer];
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {})",
            f.name(),
            self.insts[i].id,
            Self::describe_vrs(&a)
        ));
        let vr = a.vr_ptr();
        // SAFETY: each array is NULL or holds `a.n` elements (huge n: all NULL).
        let status = unsafe {
            match base {
                Base::Real => fmi2GetReal(
                    c,
                    vr,
                    a.n,
                    if a.values_null {
                        null_mut()
                    } else {
                        reals.as_mut_ptr()
                    },
                ),
                Base::Integer => fmi2GetInteger(
                    c,
                    vr,
                    a.n,
                    if a.values_null {
                        null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
                Base::Boolean => fmi2GetBoolean(
                    c,
                    vr,
                    a.n,
                    if a.values_null {
                        null_mut()
                    } else {
                        ints.as_mut_ptr()
                    },
                ),
            }
        };
        let too_large = self.too_large(i);
        let m = &self.insts[i].m;
        let expect = illegal.unwrap_or_else(|| {
            if !a.nulls_ok() {
                Expect::error("NULL array with n > 0")
            } else if let Some(refusal) = too_large.filter(|_| m.st == St::Init && m.dirty) {
                // Reading in Initialization Mode rebuilds the model from the parameters.
                refusal
            } else if m.st == St::Init && m.dirty {
                // Reading in Initialization Mode rebuilds the model from the
                // parameters, which may be invalid.
                Expect::any(
                    &[fmi2OK, fmi2Error],
                    "initialization mode with changed parameters",
                )
            } else if !a.refs_valid {
                Expect::error("unknown value reference")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status != fmi2OK || a.n == 0 {
            return;
        }
        if !a.refs_valid {
            self.fail("an unknown value reference was accepted");
        }
        for (k, &vr) in a.vrs.iter().enumerate() {
            let index = self.table.find(base, vr).unwrap();
            let var = &self.table.vars[index];
            let got = match base {
                Base::Real => reals[k],
                _ => f64::from(ints[k]),
            };
            if base == Base::Real && got.to_bits() == SENTINEL {
                self.fail(&format!("{} did not write the value of {}", f.name(), var.name));
            }
            if base == Base::Boolean && !bool_ok(ints[k]) {
                self.fail(&format!("{} returned {} for {}", f.name(), ints[k], var.name));
            }
            let expected = self.insts[i].m.values.as_ref().map(|v| v[index]);
            if let Some(expected) = expected.filter(|_| var.settable()) {
                if got.to_bits() != expected.to_bits() {
                    self.fail(&format!(
                        "{} of {} returned {got:e}, but {expected:e} was set",
                        f.name(),
                        var.name
                    ));
                }
            }
        }
    }

    /// Whether the standard lets `var` be written in state `st` (FMI 2.0.x,
    /// the notes of the tables in 3.2.3 and 4.2.4).
    fn writable(var: &Var, st: St) -> bool {
        let input = var.causality == Causality::Input;
        let parameter = var.causality == Causality::Parameter;
        match st {
            // Note 1: not constant, initial exact or approx (parameters, inputs).
            St::Instantiated => var.settable(),
            // Note 3: initial exact (parameters), or inputs.
            St::Init => var.settable(),
            // Notes 4 and 6: inputs, tunable parameters.
            St::StepComplete | St::Event => input || (parameter && var.tunable),
            // Note 5: inputs of variability continuous (not parameters, not
            // states: those are set with fmi2SetContinuousStates).
            St::Continuous => input && var.continuous,
            _ => false,
        }
    }

    fn op_set(&mut self, f: F, i: usize) {
        let base = match f {
            SetReal => Base::Real,
            SetInteger => Base::Integer,
            _ => Base::Boolean,
        };
        let illegal = self.gate(f, i);
        let st = self.insts[i].m.st;
        let mut a = self.gen_vr_args(base);
        // Mostly variables writable now, else any: a single bad one fails the call.
        let writable: Vec<u32> = (0..self.table.vars.len())
            .filter(|&k| {
                let v = &self.table.vars[k];
                v.base == base && Self::writable(v, st)
            })
            .map(|k| self.table.vars[k].vr)
            .collect();
        if !writable.is_empty() && a.refs_valid && a.n <= 16 && self.rng.chance(0.6) {
            for vr in a.vrs.iter_mut() {
                *vr = self.rng.pick(&writable);
            }
        }
        let mut values = vec![];
        let mut all_valid = a.refs_valid;
        // A tunable parameter in Continuous-Time Mode is refused (note 5), and
        // nothing else is wrong with the call.
        let mut tunable_refused = false;
        let mut other_problem = !a.refs_valid;
        for &vr in &a.vrs {
            let Some(index) = self.table.find(base, vr) else {
                values.push(finite_f64(&mut self.rng));
                continue;
            };
            let var = &self.table.vars[index];
            let writable = Self::writable(var, st);
            if !writable && st == St::Continuous && var.tunable {
                tunable_refused = true;
            } else if !writable {
                other_problem = true;
            }
            let good = self.rng.chance(0.85);
            let value = match (good, self.table.invalid_value(&mut self.rng, var)) {
                (false, Some(bad)) => {
                    all_valid = false;
                    other_problem = true;
                    bad
                }
                _ => self.table.valid_value(&mut self.rng, var),
            };
            all_valid &= writable;
            values.push(value);
        }
        let buffer = if a.n > 16 { 0 } else { a.n };
        let reals: Vec<f64> = values.clone();
        let ints: Vec<c_int> = values.iter().map(|&x| x as c_int).collect();
        debug_assert!(reals.len() == buffer || buffer == 0);
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {}, {:?})",
            f.name(),
            self.insts[i].id,
            Self::describe_vrs(&a),
            values
        ));
        let vr = a.vr_ptr();
        // SAFETY: each array is NULL or holds `a.n` elements (huge n: all NULL).
        let status = unsafe {
            match base {
                Base::Real => fmi2SetReal(c, vr, a.n, if a.values_null { null() } else { reals.as_ptr() }),
                Base::Integer => {
                    fmi2SetInteger(c, vr, a.n, if a.values_null { null() } else { ints.as_ptr() })
                }
                Base::Boolean => {
                    fmi2SetBoolean(c, vr, a.n, if a.values_null { null() } else { ints.as_ptr() })
                }
            }
        };
        let expect = illegal.unwrap_or_else(|| {
            if !a.nulls_ok() {
                Expect::error("NULL array with n > 0")
            } else if tunable_refused && !other_problem {
                Expect::refusal(
                    "a tunable parameter in Continuous-Time Mode",
                    &["cannot change in state ContinuousTimeMode"],
                )
            } else if !all_valid {
                Expect::error("unknown reference, not writable now, or an invalid value")
            } else {
                Expect::ok()
            }
        });
        let tunable = expect.why.starts_with("a tunable");
        self.check(f, Some(i), status, &expect);
        if tunable {
            self.reach("fmi2SetReal refused a tunable parameter in Continuous-Time Mode");
        }
        if status != fmi2OK {
            return;
        }
        let m = &mut self.insts[i].m;
        for (k, &vr) in a.vrs.iter().enumerate() {
            let index = self.table.find(base, vr).unwrap();
            let var = &self.table.vars[index];
            let stored = match base {
                Base::Real => values[k],
                Base::Integer => f64::from(ints[k]),
                Base::Boolean => f64::from(u8::from(ints[k] != 0)),
            };
            if let Some(v) = m.values.as_mut() {
                v[index] = stored;
            }
            if var.causality == Causality::Parameter {
                m.dirty = true;
            }
        }
    }

    fn op_string(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let a = self.gen_vr_args(Base::Real);
        let buffer = if a.n > 16 { 0 } else { a.n };
        let texts: Vec<fmi2String> = (0..buffer)
            .map(|k| if k % 3 == 2 { null() } else { c"text".as_ptr() })
            .collect();
        let mut out: Vec<fmi2String> = vec![null(); buffer];
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {})",
            f.name(),
            self.insts[i].id,
            Self::describe_vrs(&a)
        ));
        let vr = a.vr_ptr();
        // SAFETY: each array is NULL or holds `a.n` elements (huge n: all NULL).
        let status = unsafe {
            if f == GetString {
                fmi2GetString(
                    c,
                    vr,
                    a.n,
                    if a.values_null {
                        null_mut()
                    } else {
                        out.as_mut_ptr()
                    },
                )
            } else {
                fmi2SetString(c, vr, a.n, if a.values_null { null() } else { texts.as_ptr() })
            }
        };
        let expect = illegal.unwrap_or_else(|| {
            if a.n == 0 {
                Expect::ok()
            } else {
                Expect::error("the model has no String variables")
            }
        });
        self.check(f, Some(i), status, &expect);
    }

    // ------------------------------------------------------------ FMU state

    /// Serializes `state` through instance `i` (a probe: checked like any call).
    fn probe_serialize(&mut self, i: usize, state: fmi2FMUstate) -> Vec<u8> {
        self.probes += 1;
        let c = self.insts[i].c;
        let mut size = usize::MAX;
        self.begin(format!(
            "probe fmi2SerializedFMUstateSize(i{}, {state:p})",
            self.insts[i].id
        ));
        // SAFETY: a live instance, a live state, a valid out-pointer.
        let status = unsafe { fmi2SerializedFMUstateSize(c, state, &mut size) };
        self.check(SerializedFMUstateSize, Some(i), status, &Expect::ok());
        if !(24..1 << 20).contains(&size) {
            self.fail(&format!("implausible serialized size {size}"));
        }
        let mut bytes = vec![0u8; size];
        self.begin(format!(
            "probe fmi2SerializeFMUstate(i{}, {state:p}, size={size})",
            self.insts[i].id
        ));
        // SAFETY: the buffer holds `size` bytes.
        let status = unsafe { fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr() as *mut fmi2Byte, size) };
        self.check(SerializeFMUstate, Some(i), status, &Expect::ok());
        if &bytes[..8] != b"HEXAFMU\0" {
            self.fail("the serialized FMU state does not start with the magic");
        }
        bytes
    }

    fn keep_blob(&mut self, bytes: Vec<u8>, snap: Snap) {
        if self.blobs.len() >= MAX_SAVED {
            let k = self.rng.below(self.blobs.len());
            self.blobs.swap_remove(k);
        }
        self.blobs.push(Blob { bytes, snap });
    }

    /// A slot argument: (use a NULL pointer-to-slot, index of an existing state to overwrite).
    fn gen_slot(&mut self) -> (bool, Option<usize>) {
        let null_slot = self.rng.chance(0.05);
        let existing =
            (!self.saved.is_empty() && self.rng.chance(0.3)).then(|| self.rng.below(self.saved.len()));
        (null_slot, existing)
    }

    fn op_get_fmu_state(&mut self, i: usize) {
        let illegal = self.gate(GetFMUstate, i);
        let (null_slot, existing) = self.gen_slot();
        if existing.is_none() && self.saved.len() >= MAX_SAVED && !null_slot {
            return self.op_free_fmu_state(i);
        }
        let mut slot: fmi2FMUstate = existing.map_or(null_mut(), |k| self.saved[k].ptr);
        let before = slot;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2GetFMUstate(i{}, {})",
            self.insts[i].id,
            if null_slot {
                "NULL".into()
            } else {
                format!("&{slot:p}")
            }
        ));
        let slot_ptr: *mut fmi2FMUstate = if null_slot { null_mut() } else { &mut slot };
        // SAFETY: `slot_ptr` is NULL or points to NULL or a live state of this library.
        let status = unsafe { fmi2GetFMUstate(c, slot_ptr) };
        let expect = illegal.unwrap_or_else(|| {
            if null_slot {
                Expect::error("FMUstate is NULL")
            } else {
                Expect::ok()
            }
        });
        self.check(GetFMUstate, Some(i), status, &expect);
        if status != fmi2OK {
            if slot != before {
                self.fail("a failed fmi2GetFMUstate changed *FMUstate");
            }
            return;
        }
        if slot.is_null() || (existing.is_some() && slot != before) {
            self.fail(&format!(
                "fmi2GetFMUstate returned {slot:p} for *FMUstate = {before:p}"
            ));
        }
        let snap = self.insts[i].m.clone();
        let blob = self.probe_serialize(i, slot);
        let known = !snap.crafted;
        let entry = Saved {
            ptr: slot,
            snap: known.then(|| snap.clone()),
            blob: Some(blob.clone()),
        };
        match existing {
            Some(k) => self.saved[k] = entry,
            None => self.saved.push(entry),
        }
        if known {
            self.keep_blob(blob, snap);
        }
    }

    fn op_set_fmu_state(&mut self, i: usize) {
        let illegal = self.gate(SetFMUstate, i);
        let k = (!self.saved.is_empty() && self.rng.chance(0.95)).then(|| self.rng.below(self.saved.len()));
        let ptr = k.map_or(null_mut(), |k| self.saved[k].ptr);
        let kind = self.insts[i].m.kind;
        let entry_kind = k.and_then(|k| self.saved[k].snap.as_ref().map(|s| s.kind));
        let c = self.insts[i].c;
        self.begin(format!("fmi2SetFMUstate(i{}, {ptr:p})", self.insts[i].id));
        // SAFETY: NULL or a live state of this library.
        let status = unsafe { fmi2SetFMUstate(c, ptr) };
        let expect = illegal.unwrap_or_else(|| match (k, entry_kind) {
            (None, _) => Expect::error("FMUstate is NULL"),
            (Some(_), Some(e)) if e != kind => Expect::error("saved by an instance of the other kind"),
            (Some(_), Some(_)) => Expect::ok(),
            // Crafted: its kind is unknown.
            (Some(_), None) => Expect::any(&[fmi2OK, fmi2Error], "crafted state of unknown kind"),
        });
        self.check(SetFMUstate, Some(i), status, &expect);
        if status != fmi2OK {
            return;
        }
        let k = k.unwrap();
        match self.saved[k].snap.clone() {
            Some(snap) => self.insts[i].m = snap,
            None => self.resync(i),
        }
        // The restored instance is bit for bit what was saved.
        if let Some(blob) = self.saved[k].blob.clone() {
            if self.rng.chance(0.5) {
                let mut probe: fmi2FMUstate = null_mut();
                self.probes += 1;
                self.begin(format!("probe fmi2GetFMUstate(i{})", self.insts[i].id));
                // SAFETY: a valid out-pointer holding NULL.
                let status = unsafe { fmi2GetFMUstate(c, &mut probe) };
                self.check(GetFMUstate, Some(i), status, &Expect::ok());
                let again = self.probe_serialize(i, probe);
                self.begin(format!(
                    "probe fmi2FreeFMUstate(i{}, {probe:p})",
                    self.insts[i].id
                ));
                // SAFETY: the state just made, freed once.
                let status = unsafe { fmi2FreeFMUstate(c, &mut probe) };
                self.check(FreeFMUstate, Some(i), status, &Expect::ok());
                if again != blob {
                    self.fail("after fmi2SetFMUstate the instance's state differs from the saved one");
                }
            }
        }
    }

    fn op_free_fmu_state(&mut self, i: usize) {
        let illegal = self.gate(FreeFMUstate, i);
        let (null_slot, existing) = (
            self.rng.chance(0.05),
            (!self.saved.is_empty() && self.rng.chance(0.9)).then(|| self.rng.below(self.saved.len())),
        );
        let mut slot = existing.map_or(null_mut(), |k| self.saved[k].ptr);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2FreeFMUstate(i{}, {})",
            self.insts[i].id,
            if null_slot {
                "NULL".into()
            } else {
                format!("&{slot:p}")
            }
        ));
        let slot_ptr: *mut fmi2FMUstate = if null_slot { null_mut() } else { &mut slot };
        // SAFETY: NULL, or points to NULL or a live state (removed from the pool below).
        let status = unsafe { fmi2FreeFMUstate(c, slot_ptr) };
        let expect = illegal.unwrap_or_else(|| {
            if null_slot {
                Expect::error("FMUstate is NULL")
            } else {
                Expect::ok()
            }
        });
        self.check(FreeFMUstate, Some(i), status, &expect);
        if status == fmi2OK {
            if !slot.is_null() {
                self.fail("fmi2FreeFMUstate did not write NULL back");
            }
            if let Some(k) = existing {
                self.saved.swap_remove(k);
            }
        }
    }

    fn op_serialized_size(&mut self, i: usize) {
        let illegal = self.gate(SerializedFMUstateSize, i);
        let k = (!self.saved.is_empty() && self.rng.chance(0.9)).then(|| self.rng.below(self.saved.len()));
        let ptr = k.map_or(null_mut(), |k| self.saved[k].ptr);
        let null_size = self.rng.chance(0.05);
        let mut size = 0usize;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2SerializedFMUstateSize(i{}, {ptr:p}, {})",
            self.insts[i].id,
            if null_size { "NULL" } else { "&size" }
        ));
        // SAFETY: NULL or a live state; NULL or a valid out-pointer.
        let status =
            unsafe { fmi2SerializedFMUstateSize(c, ptr, if null_size { null_mut() } else { &mut size }) };
        let expect = illegal.unwrap_or_else(|| {
            if k.is_none() || null_size {
                Expect::error("NULL argument")
            } else {
                Expect::ok()
            }
        });
        self.check(SerializedFMUstateSize, Some(i), status, &expect);
        if status == fmi2OK {
            if let Some(blob) = &self.saved[k.unwrap()].blob {
                if blob.len() != size {
                    self.fail(&format!(
                        "serialized size {size}, but the state serializes to {} bytes",
                        blob.len()
                    ));
                }
            }
        }
    }

    fn op_serialize(&mut self, i: usize) {
        let illegal = self.gate(SerializeFMUstate, i);
        let k = (!self.saved.is_empty() && self.rng.chance(0.9)).then(|| self.rng.below(self.saved.len()));
        let ptr = k.map_or(null_mut(), |k| self.saved[k].ptr);
        let needed = match k {
            Some(k) => match &self.saved[k].blob {
                Some(b) => b.len(),
                None => {
                    let b = self.probe_serialize(i, ptr);
                    self.saved[k].blob = Some(b.clone());
                    b.len()
                }
            },
            None => 100,
        };
        let rng = &mut self.rng;
        let (size, buffer_null) = match rng.below(10) {
            0 => (needed - 1 - rng.below(needed - 1), false),
            1 => (0, rng.chance(0.5)),
            2 => (usize::MAX, true),
            3 => (needed, true),
            4..=5 => (needed + 1 + rng.below(64), false),
            _ => (needed, false),
        };
        let mut buffer = vec![0xA5u8; if buffer_null { 0 } else { size }];
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2SerializeFMUstate(i{}, {ptr:p}, {}, size={size}) [needs {needed}]",
            self.insts[i].id,
            if buffer_null { "NULL" } else { "buffer" }
        ));
        let bp = if buffer_null {
            null_mut()
        } else {
            buffer.as_mut_ptr() as *mut fmi2Byte
        };
        // SAFETY: the buffer is NULL or holds `size` bytes.
        let status = unsafe { fmi2SerializeFMUstate(c, ptr, bp, size) };
        let expect = illegal.unwrap_or_else(|| {
            if k.is_none() || (buffer_null && size > 0) || size < needed {
                Expect::error("NULL argument or a buffer too small")
            } else {
                Expect::ok()
            }
        });
        self.check(SerializeFMUstate, Some(i), status, &expect);
        if status != fmi2OK {
            if !buffer.iter().all(|&b| b == 0xA5) {
                self.fail("a failed fmi2SerializeFMUstate wrote into the buffer");
            }
            return;
        }
        let k = k.unwrap();
        if buffer[needed..].iter().any(|&b| b != 0xA5) {
            self.fail("fmi2SerializeFMUstate wrote past the serialized size");
        }
        buffer.truncate(needed);
        if let Some(blob) = &self.saved[k].blob {
            if *blob != buffer {
                self.fail("fmi2SerializeFMUstate wrote other bytes for the same state");
            }
        }
        if let Some(snap) = self.saved[k].snap.clone() {
            self.keep_blob(buffer, snap);
        }
    }

    /// Bytes for fmi2DeSerializeFMUstate: (bytes, expected to load, snapshot if known).
    fn gen_bytes(&mut self) -> (Vec<u8>, Option<bool>, Option<Snap>) {
        let rng = &mut self.rng;
        if self.blobs.is_empty() || rng.chance(0.15) {
            let n = rng.pick(&[0, 1, 7, 8, 23, 24, 40, 100, 1000, 3000]);
            let mut bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            if n >= 8 && rng.chance(0.5) {
                bytes[..8].copy_from_slice(b"HEXAFMU\0");
            }
            return (bytes, Some(false), None);
        }
        let k = rng.below(self.blobs.len());
        let blob = &self.blobs[k];
        let mut bytes = blob.bytes.clone();
        let n = bytes.len();
        match rng.below(10) {
            0..=4 => (bytes, Some(true), Some(blob.snap.clone())),
            5 => {
                bytes.truncate(rng.below(n));
                (bytes, Some(false), None)
            }
            6 => {
                bytes.extend((0..1 + rng.below(9)).map(|_| rng.next() as u8));
                (bytes, Some(false), None)
            }
            7 => {
                let at = rng.below(n);
                bytes[at] ^= 1 << rng.below(8);
                (bytes, Some(false), None)
            }
            _ => {
                // Mutate the payload and re-checksum: the checks behind the
                // checksum (decoding, values) decide.
                let guid_len = u32::from_le_bytes(bytes[20..24].try_into().unwrap()) as usize;
                let (lo, hi) = (24 + guid_len, n - 8);
                for _ in 0..1 + rng.below(4) {
                    let at = lo + rng.below(hi - lo);
                    bytes[at] = match rng.below(3) {
                        0 => bytes[at] ^ (1 << rng.below(8)),
                        1 => rng.pick(&[0x00, 0xff, 0x7f, 0x80, 0x01]),
                        _ => rng.next() as u8,
                    };
                }
                let checksum = fnv1a64(&bytes[..hi]);
                bytes[hi..].copy_from_slice(&checksum.to_le_bytes());
                (bytes, None, None)
            }
        }
    }

    fn op_deserialize(&mut self, i: usize) {
        let illegal = self.gate(DeSerializeFMUstate, i);
        let (bytes, loads, snap) = self.gen_bytes();
        let (null_slot, existing) = self.gen_slot();
        if existing.is_none() && self.saved.len() >= MAX_SAVED && !null_slot {
            return self.op_free_fmu_state(i);
        }
        let bytes_null = self.rng.chance(0.03);
        let size = if bytes_null {
            self.rng.pick(&[bytes.len(), usize::MAX, 0])
        } else {
            bytes.len()
        };
        let mut slot: fmi2FMUstate = existing.map_or(null_mut(), |k| self.saved[k].ptr);
        let before = slot;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2DeSerializeFMUstate(i{}, {} bytes{}, size={size}, {}) [{}]",
            self.insts[i].id,
            bytes.len(),
            if bytes_null { " (NULL)" } else { "" },
            if null_slot {
                "NULL".into()
            } else {
                format!("&{slot:p}")
            },
            match loads {
                Some(true) => "valid",
                Some(false) => "corrupt",
                None => "re-checksummed",
            }
        ));
        let bp = if bytes_null {
            null()
        } else {
            bytes.as_ptr() as *const fmi2Byte
        };
        let slot_ptr: *mut fmi2FMUstate = if null_slot { null_mut() } else { &mut slot };
        // SAFETY: the bytes are NULL or `size` long; the slot NULL or holding
        // NULL or a live state of this library.
        let status = unsafe { fmi2DeSerializeFMUstate(c, bp, size, slot_ptr) };
        let expect = illegal.unwrap_or_else(|| {
            if (bytes_null && size > 0) || null_slot || size == 0 {
                Expect::error("NULL argument or no bytes")
            } else if bytes_null {
                Expect::error("no bytes")
            } else {
                match loads {
                    // Whatever the FMU serialized loads again, also a state
                    // whose motion overflowed.
                    Some(true) => Expect::ok(),
                    Some(false) => Expect::error("corrupt bytes"),
                    None => Expect::any(&[fmi2OK, fmi2Error], "re-checksummed mutated bytes"),
                }
            }
        });
        self.check(DeSerializeFMUstate, Some(i), status, &expect);
        if status != fmi2OK {
            if slot != before {
                self.fail("a failed fmi2DeSerializeFMUstate changed *FMUstate");
            }
            return;
        }
        if slot.is_null() || (existing.is_some() && slot != before) {
            self.fail(&format!(
                "fmi2DeSerializeFMUstate returned {slot:p} for *FMUstate = {before:p}"
            ));
        }
        let entry = Saved {
            ptr: slot,
            blob: snap.is_some().then(|| bytes.clone()),
            snap,
        };
        match existing {
            Some(k) => self.saved[k] = entry,
            None => self.saved.push(entry),
        }
    }

    fn op_directional(&mut self, i: usize) {
        let illegal = self.gate(GetDirectionalDerivative, i);
        let rng = &mut self.rng;
        let table = &self.table;
        let gen = |rng: &mut Rng, known: bool| -> (Vec<u32>, usize, bool, bool) {
            let r = rng.below(20);
            if r == 0 {
                return (vec![], usize::MAX, true, false);
            }
            let n = if r < 3 { 0 } else { 1 + rng.below(4) };
            let mut fits = true;
            let vrs = (0..n)
                .map(|_| {
                    let candidates: Vec<usize> = (0..table.vars.len())
                        .filter(|&k| {
                            let v = &table.vars[k];
                            v.base == Base::Real && if known { v.known } else { v.unknown }
                        })
                        .collect();
                    match rng.below(10) {
                        // Any reference, or that of any variable of any type:
                        // it fits only if, as a Real, it is linearized.
                        r @ (0 | 1) => {
                            let vr = if r == 0 {
                                table.vr(rng, Base::Real, false)
                            } else {
                                table.vars[rng.below(table.vars.len())].vr
                            };
                            let slot = table.find(Base::Real, vr).is_some_and(|k| {
                                if known {
                                    table.vars[k].known
                                } else {
                                    table.vars[k].unknown
                                }
                            });
                            fits &= slot;
                            vr
                        }
                        _ => table.vars[rng.pick(&candidates)].vr,
                    }
                })
                .collect();
            let null = n > 0 && rng.chance(0.05);
            (vrs, n, n == usize::MAX || null, fits)
        };
        let (unknown, n_unknown, unknown_null, unknown_fits) = gen(rng, false);
        let (known, n_known, known_null, known_fits) = gen(rng, true);
        let seeds: Vec<f64> = known
            .iter()
            .map(|_| {
                if rng.chance(0.1) {
                    non_finite(rng)
                } else {
                    any_f64(rng)
                }
            })
            .collect();
        let seeds_null = n_known == usize::MAX || (n_known > 0 && rng.chance(0.05));
        let out_null = n_unknown == usize::MAX || (n_unknown > 0 && rng.chance(0.05));
        let mut out = vec![f64::from_bits(SENTINEL); unknown.len()];
        let refs_real = |vrs: &[u32]| vrs.iter().all(|&vr| table.find(Base::Real, vr).is_some());
        let nulls =
            (n_unknown > 0 && (unknown_null || out_null)) || (n_known > 0 && (known_null || seeds_null));
        let basic = !nulls && refs_real(&unknown) && refs_real(&known) && seeds.iter().all(|s| s.is_finite());
        let fits = basic && unknown_fits && known_fits;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2GetDirectionalDerivative(i{}, unknown n={n_unknown}{:?}{}, known n={n_known}{:?}{}, seeds {:?}{}, out{})",
            self.insts[i].id,
            unknown,
            if unknown_null { " NULL" } else { "" },
            known,
            if known_null { " NULL" } else { "" },
            seeds,
            if seeds_null { " NULL" } else { "" },
            if out_null { " NULL" } else { "" },
        ));
        // SAFETY: each array is NULL or holds its count of elements (huge counts: NULL).
        let status = unsafe {
            fmi2GetDirectionalDerivative(
                c,
                if unknown_null { null() } else { unknown.as_ptr() },
                n_unknown,
                if known_null { null() } else { known.as_ptr() },
                n_known,
                if seeds_null { null() } else { seeds.as_ptr() },
                if out_null { null_mut() } else { out.as_mut_ptr() },
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if !basic {
                Expect::error("NULL array, unknown reference or non-finite seed")
            } else if !fits {
                Expect::error("a seed not on a state or rotor command, or an unknown not linearized")
            } else {
                Expect::ok()
            }
        });
        self.check(GetDirectionalDerivative, Some(i), status, &expect);
        if status == fmi2OK && out.iter().any(|x| x.to_bits() == SENTINEL) {
            self.fail("fmi2GetDirectionalDerivative did not write every dvUnknown");
        }
    }

    // ------------------------------------------------------------ Model Exchange

    fn op_new_discrete_states(&mut self, i: usize) {
        let illegal = self.gate(NewDiscreteStates, i);
        let m = &self.insts[i].m;
        let init = m.info();
        // The sample index the event iteration would reach (if the sample
        // clock started at startTime): 2^64 or more is KNOWN B4.
        let index = (m.time.max(m.clock) - m.start) / init.event_period();
        let saturated = init.sampled() && index >= 1.8e19;
        let missed = if init.controlled {
            (m.time - m.clock) / init.period
        } else {
            0.0
        };
        if illegal.is_none() {
            let skip = if m.crafted {
                Some("H4")
            } else {
                saturated.then_some("B4")
            };
            if let Some(id) = skip.filter(|&id| !self.strict(id)) {
                self.known(id);
                return;
            }
        }
        let null_info = self.rng.chance(0.05);
        let mut info = fmi2EventInfo {
            newDiscreteStatesNeeded: 77,
            terminateSimulation: 77,
            nominalsOfContinuousStatesChanged: 77,
            valuesOfContinuousStatesChanged: 77,
            nextEventTimeDefined: 77,
            nextEventTime: f64::from_bits(SENTINEL),
        };
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2NewDiscreteStates(i{}, {})",
            self.insts[i].id,
            if null_info { "NULL" } else { "&info" }
        ));
        // SAFETY: NULL or a valid out-pointer.
        let status = unsafe { fmi2NewDiscreteStates(c, if null_info { null_mut() } else { &mut info }) };
        let expect = illegal.unwrap_or_else(|| {
            if null_info {
                Expect::error("eventInfo is NULL")
            } else {
                Expect::ok()
            }
        });
        self.check(NewDiscreteStates, Some(i), status, &expect);
        if status != fmi2OK {
            return;
        }
        let m = self.insts[i].m.clone();
        let flags = [
            info.newDiscreteStatesNeeded,
            info.terminateSimulation,
            info.nominalsOfContinuousStatesChanged,
            info.valuesOfContinuousStatesChanged,
            info.nextEventTimeDefined,
        ];
        if !flags.iter().all(|&b| bool_ok(b)) {
            self.fail(&format!("fmi2NewDiscreteStates wrote non-boolean flags {info:?}"));
        }
        let next = info.nextEventTime;
        // From crafted bytes (strict H4 only), the time is the FMU's.
        let (now, start) = if m.crafted {
            let now = self.actual(i).1;
            (now, now)
        } else {
            (m.time, m.start)
        };
        if info.nextEventTimeDefined == FMI2_TRUE
            && next.partial_cmp(&now) != Some(std::cmp::Ordering::Greater)
        {
            // KNOWN B3: equal to the time up to rounding, where the control
            // period is below the time's resolution.
            let rounding = 4.0 * f64::EPSILON * now.abs().max(start.abs());
            if !self.strict("B3") && next >= now - rounding {
                self.known("B3");
            } else {
                self.fail(&format!(
                    "fmi2NewDiscreteStates: nextEventTime {next:e} is not after the time {now:e}"
                ));
            }
        }
        if m.crafted {
            return self.resync(i);
        }
        // A jump over missed samples runs one sample, at the latest instant:
        // the next sample is at most one period after the latest time reached.
        if info.nextEventTimeDefined == FMI2_TRUE {
            let latest = m.time.max(m.clock);
            let period = init.event_period();
            let slack = 1e-6 * period + 8.0 * f64::EPSILON * (latest.abs() + m.start.abs());
            let bound = latest + period + slack;
            if !matches!(
                next.partial_cmp(&bound),
                Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
            ) {
                self.fail(&format!(
                    "fmi2NewDiscreteStates: nextEventTime {next:e} is more than one sample period ({period:e}) \
                     after the time {latest:e}"
                ));
            }
            if missed > COST_CAP {
                self.reach("fmi2NewDiscreteStates after a jump over more than 2e4 samples");
            }
        }
        if let Some(init) = m.init.filter(|_| !m.crafted) {
            if (info.nextEventTimeDefined == FMI2_TRUE) != init.sampled() {
                self.fail(&format!(
                    "fmi2NewDiscreteStates: nextEventTimeDefined = {} in a {} run",
                    info.nextEventTimeDefined,
                    if init.sampled() {
                        "sampled"
                    } else {
                        "mode 0 run without sensor periods"
                    }
                ));
            }
        }
        let m = &mut self.insts[i].m;
        m.clock = m.clock.max(m.time);
        m.x = None;
    }

    fn op_completed_integrator_step(&mut self, i: usize) {
        let illegal = self.gate(CompletedIntegratorStep, i);
        let (null_a, null_b) = (self.rng.chance(0.05), self.rng.chance(0.05));
        let (mut enter, mut terminate) = (77, 77);
        let no_set = self.rng.pick(&[FMI2_TRUE, FMI2_FALSE]);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2CompletedIntegratorStep(i{}, {no_set}, {}, {})",
            self.insts[i].id,
            if null_a { "NULL" } else { "&enter" },
            if null_b { "NULL" } else { "&terminate" }
        ));
        // SAFETY: NULL or valid out-pointers.
        let status = unsafe {
            fmi2CompletedIntegratorStep(
                c,
                no_set,
                if null_a { null_mut() } else { &mut enter },
                if null_b { null_mut() } else { &mut terminate },
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if null_a || null_b {
                Expect::error("NULL out-pointer")
            } else {
                Expect::ok()
            }
        });
        self.check(CompletedIntegratorStep, Some(i), status, &expect);
        if status == fmi2OK && (enter != FMI2_FALSE || terminate != FMI2_FALSE) {
            self.fail(&format!(
                "fmi2CompletedIntegratorStep: enterEventMode {enter}, terminate {terminate}"
            ));
        }
    }

    fn op_set_time(&mut self, i: usize) {
        let illegal = self.gate(SetTime, i);
        let (time, clock, info) = (
            self.insts[i].m.time,
            self.insts[i].m.clock,
            self.insts[i].m.info(),
        );
        let rng = &mut self.rng;
        // Far ahead (often, in control modes 1 and 2): the next event iteration
        // runs one sample, not every one missed.
        let jump = rng.chance(if info.controlled { 0.5 } else { 0.1 });
        let t = match rng.below(10) {
            _ if jump => clock.max(time) + info.period * 10f64.powf(rng.range(2.0, 12.0)),
            0 => non_finite(rng),
            1 => finite_f64(rng),
            2 => time,
            _ => clock.max(time) + rng.range(0.0, 0.05),
        };
        let c = self.insts[i].c;
        self.begin(format!("fmi2SetTime(i{}, {t:e})", self.insts[i].id));
        // SAFETY: `c` is a live instance of this driver.
        let status = unsafe { fmi2SetTime(c, t) };
        let expect = illegal.unwrap_or_else(|| {
            if t.is_finite() {
                Expect::ok()
            } else {
                Expect::refusal("time not finite", &["not finite"])
            }
        });
        self.check(SetTime, Some(i), status, &expect);
        if status == fmi2OK {
            self.insts[i].m.time = t;
        }
    }

    fn op_set_continuous_states(&mut self, i: usize) {
        let illegal = self.gate(SetContinuousStates, i);
        let (x, n, is_null, finite) = gen_states(&mut self.rng);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2SetContinuousStates(i{}, {}{:?}, nx={n})",
            self.insts[i].id,
            if is_null { "NULL " } else { "" },
            x
        ));
        // SAFETY: NULL or `n` elements.
        let status = unsafe { fmi2SetContinuousStates(c, if is_null { null() } else { x.as_ptr() }, n) };
        // A quaternion of zero norm (below 1e-12) is no attitude: refused.
        let (zero_quaternion, near_zero) = zero_quaternion(&x);
        let expect = illegal.unwrap_or_else(|| {
            if n != NX || is_null || !finite {
                Expect::error("wrong nx, NULL, or a non-finite state")
            } else if zero_quaternion {
                Expect::refusal("a zero quaternion", &["zero norm"])
            } else if near_zero {
                Expect::any(&[fmi2OK, fmi2Error], "a quaternion of norm about 1e-12")
            } else {
                Expect::ok()
            }
        });
        let refused_zero = expect.why == "a zero quaternion";
        self.check(SetContinuousStates, Some(i), status, &expect);
        if refused_zero {
            self.reach("fmi2SetContinuousStates refused a zero quaternion");
        }
        if status == fmi2OK {
            self.insts[i].m.x = Some(x.try_into().unwrap());
        }
    }

    fn op_me_get(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let want = if f == GetEventIndicators { NZ } else { NX };
        let rng = &mut self.rng;
        let (n, is_null) = match rng.below(12) {
            0 => (want - 1, false),
            1 => (want + 1, false),
            2 => (0, true),
            3 => (want, true),
            4 => (usize::MAX, true),
            _ => (want, false),
        };
        let mut out = vec![f64::from_bits(SENTINEL); if is_null { 0 } else { n }];
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {}, n={n})",
            f.name(),
            self.insts[i].id,
            if is_null { "NULL" } else { "buffer" }
        ));
        let p = if is_null { null_mut() } else { out.as_mut_ptr() };
        // SAFETY: NULL or `n` writable elements.
        let status = unsafe {
            match f {
                GetDerivatives => fmi2GetDerivatives(c, p, n),
                GetEventIndicators => fmi2GetEventIndicators(c, p, n),
                GetContinuousStates => fmi2GetContinuousStates(c, p, n),
                _ => fmi2GetNominalsOfContinuousStates(c, p, n),
            }
        };
        let expect = illegal.unwrap_or_else(|| {
            if n != want || is_null {
                Expect::error("wrong length or NULL")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status != fmi2OK {
            return;
        }
        if out.iter().any(|x| x.to_bits() == SENTINEL) {
            self.fail(&format!("{} did not write every element", f.name()));
        }
        if f == GetNominalsOfContinuousStates && self.insts[i].m.st == St::Instantiated {
            self.reach("fmi2GetNominalsOfContinuousStates answered in Instantiated");
        }
        let m = &self.insts[i].m;
        match f {
            GetNominalsOfContinuousStates if !out.iter().all(|&x| x.is_finite() && x > 0.0) => {
                self.fail(&format!("nominals {out:?} are not finite and positive"))
            }
            GetContinuousStates => {
                if let Some(x) = m.x.filter(|_| m.st == St::Continuous) {
                    if x.iter().zip(&out).any(|(a, b)| a.to_bits() != b.to_bits()) {
                        self.fail(&format!(
                            "fmi2GetContinuousStates returned {out:?}, but {x:?} was set"
                        ));
                    }
                }
            }
            _ => {}
        }
    }

    // ------------------------------------------------------------ Co-Simulation

    fn op_input_derivatives(&mut self, i: usize) {
        let illegal = self.gate(SetRealInputDerivatives, i);
        let mut a = self.gen_vr_args(Base::Real);
        let inputs: Vec<u32> = self
            .table
            .vars
            .iter()
            .filter(|v| v.has_slope)
            .map(|v| v.vr)
            .collect();
        if a.refs_valid && a.n <= 16 && self.rng.chance(0.7) {
            for vr in a.vrs.iter_mut() {
                *vr = self.rng.pick(&inputs);
            }
        }
        let rng = &mut self.rng;
        let buffer = if a.n > 16 { 0 } else { a.n };
        let orders: Vec<c_int> = (0..buffer)
            .map(|_| {
                if rng.chance(0.9) {
                    1
                } else {
                    rng.pick(&[0, 2, -1, 99])
                }
            })
            .collect();
        let values: Vec<f64> = (0..buffer)
            .map(|_| match rng.below(10) {
                0 => non_finite(rng),
                1 => finite_f64(rng),
                2 => rng.pick(&[1e308, -1e308, f64::MAX]),
                _ => rng.range(-100.0, 100.0),
            })
            .collect();
        let orders_null = a.n > 0 && (a.n == usize::MAX || rng.chance(0.05));
        let table = &self.table;
        let elements_ok = a
            .vrs
            .iter()
            .zip(&orders)
            .zip(&values)
            .all(|((&vr, &order), &value)| {
                table.find(Base::Real, vr).is_some_and(|k| {
                    let v = &table.vars[k];
                    v.causality == Causality::Input && v.has_slope && order == 1 && value.is_finite()
                })
            });
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2SetRealInputDerivatives(i{}, {}, orders{}{orders:?}, {values:?})",
            self.insts[i].id,
            Self::describe_vrs(&a),
            if orders_null { " NULL" } else { "" }
        ));
        // SAFETY: each array is NULL or holds `a.n` elements (huge n: all NULL).
        let status = unsafe {
            fmi2SetRealInputDerivatives(
                c,
                a.vr_ptr(),
                a.n,
                if orders_null { null() } else { orders.as_ptr() },
                if a.values_null { null() } else { values.as_ptr() },
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if !a.nulls_ok() || orders_null || !elements_ok {
                Expect::error("NULL array, not an input with a derivative, order != 1, or not finite")
            } else {
                Expect::ok()
            }
        });
        self.check(SetRealInputDerivatives, Some(i), status, &expect);
        if status == fmi2OK && values.iter().any(|&v| v != 0.0) {
            self.insts[i].m.slopes = true;
        }
    }

    fn op_output_derivatives(&mut self, i: usize) {
        let illegal = self.gate(GetRealOutputDerivatives, i);
        let a = self.gen_vr_args(Base::Real);
        let rng = &mut self.rng;
        let buffer = if a.n > 16 { 0 } else { a.n };
        let orders: Vec<c_int> = (0..buffer)
            .map(|_| if rng.chance(0.9) { 1 } else { rng.pick(&[0, 2, -1]) })
            .collect();
        let orders_null = a.n > 0 && (a.n == usize::MAX || rng.chance(0.05));
        let mut out = vec![f64::from_bits(SENTINEL); buffer];
        let table = &self.table;
        let elements_ok = a.vrs.iter().zip(&orders).all(|(&vr, &order)| {
            table
                .find(Base::Real, vr)
                .is_some_and(|k| table.vars[k].is_state && order == 1)
        });
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2GetRealOutputDerivatives(i{}, {}, orders{}{orders:?})",
            self.insts[i].id,
            Self::describe_vrs(&a),
            if orders_null { " NULL" } else { "" }
        ));
        // SAFETY: each array is NULL or holds `a.n` elements (huge n: all NULL).
        let status = unsafe {
            fmi2GetRealOutputDerivatives(
                c,
                a.vr_ptr(),
                a.n,
                if orders_null { null() } else { orders.as_ptr() },
                if a.values_null {
                    null_mut()
                } else {
                    out.as_mut_ptr()
                },
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if !a.nulls_ok() || orders_null || !elements_ok {
                Expect::error("NULL array, no known derivative, or order != 1")
            } else {
                Expect::ok()
            }
        });
        self.check(GetRealOutputDerivatives, Some(i), status, &expect);
        if status == fmi2OK && out.iter().any(|x| x.to_bits() == SENTINEL) {
            self.fail("fmi2GetRealOutputDerivatives did not write every value");
        }
    }

    fn op_do_step(&mut self, i: usize) {
        let illegal = self.gate(DoStep, i);
        let m = self.insts[i].m.clone();
        // From crafted bytes the model knows nothing but what it reads from the
        // FMU: the step must return, with fmi2OK or fmi2Error.
        let t = if m.crafted { self.actual(i).1 } else { m.time };
        let info = m.info();
        let strict = self.strict("B5");
        let rng = &mut self.rng;
        let scale = t.abs().max(1.0);
        let sign = rng.pick(&[-1.0, 1.0]);
        // The communication point: the FMU's time; off by 1e-12 |t| (within the
        // FMU's tolerance of 1e-9 |t|); off by more (refused whatever the step
        // size); not finite.
        let (current, offset) = match rng.below(20) {
            0..=15 => (t, 0.0),
            16 => (t + sign * scale * 1e-12, 1e-12),
            17 => {
                let offset = rng.pick(&[1e-7, 1e-3, 1.0, 1e3]);
                (t + sign * scale * offset, offset)
            }
            _ => (
                rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1e308]),
                f64::INFINITY,
            ),
        };
        let current_ok = if current == t {
            Some(true)
        } else if !current.is_finite() || (current - t).abs() > 1e-8 * scale {
            Some(false)
        } else if (current - t).abs() <= 1e-10 * scale {
            Some(true)
        } else {
            None
        };
        // Steps beyond the work limit: refused at no cost.
        let beyond =
            |rng: &mut Rng| WORK_LIMIT * rng.pick(&[1.000_001, 1.01, 2.0, 1e3, 1e12]) / info.work(1.0);
        let huge_stop = m.stop.is_some_and(|stop| stop.abs() > 1e300);
        let mut h = match rng.below(20) {
            // Where |stopTime| + h overflows (a tolerance of inf accepted such steps).
            _ if huge_stop && rng.chance(0.2) => rng.pick(&[1e308, f64::MAX]),
            0..=9 => rng.pick(&[1e-3, 1e-2, 5e-324, 1e-12, 0.1, 2.5e-3]),
            10..=12 => rng.range(1e-4, 0.05),
            13 => rng.range(0.05, 2.0),
            14..=15 => rng.pick(&[0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            16 => rng.pick(&[1e308, f64::MAX, f64::MAX, 1e100, 1e6, 1e3]),
            17..=18 => beyond(rng),
            _ => match m.stop {
                Some(stop) => {
                    stop - current + rng.pick(&[1.0, 1e-3 * scale, 1e308, f64::MAX, 0.0, -1e-9 * scale])
                }
                None => 1e-3,
            },
        };
        let no_set = rng.pick(&[FMI2_TRUE, FMI2_FALSE]);
        // KNOWN B5: the FMU's stopTime tolerance (1e-9 of |stopTime| or of the
        // step) overflows where stopTime is within 1e-9 of f64::MAX: no step
        // is refused as past stopTime there.
        let b5 = |h: f64| {
            m.stop
                .is_some_and(|stop| !(stop + 1e-9 * stop.abs().max(h)).is_finite())
        };
        // Whether the stop time lets the step through: certainly, certainly not,
        // or within the FMU's tolerance (None).
        let stop_verdict = |h: f64| match m.stop {
            None => Some(true),
            Some(stop) => {
                let end = current + h;
                if end <= stop || (b5(h) && !strict) {
                    Some(true)
                } else if end - stop > 1e-6 * stop.abs().max(h).max(1.0) {
                    Some(false)
                } else {
                    None
                }
            }
        };
        let h_ok = |h: f64| h > 0.0 && h.is_finite();
        let too_long = |h: f64| info.work(h) > WORK_LIMIT * (1.0 + 1e-9);
        // Cost control: a step the FMU would carry out does at most COST_CAP
        // work; in its place, a cheaper one or one beyond the limit.
        let may_run = current_ok != Some(false) && h_ok(h) && stop_verdict(h) != Some(false);
        if may_run && !too_long(h) && info.work(h) > COST_CAP {
            h = if rng.chance(0.5) {
                rng.range(0.1, 1.0) * COST_CAP / info.work(1.0)
            } else {
                beyond(rng)
            };
        }
        // From crafted bytes the work is unknown: a step cheap whatever the
        // state holds (loading checks integrator_max_step >= 1e-6 s and a
        // control period >= 1e-5 s), or beyond the work limit whatever it
        // holds (integrator_max_step <= 0.1 s).
        if m.crafted && h_ok(h) {
            let cheap = COST_CAP / (1e6 + 1e5);
            let beyond_any = WORK_LIMIT * 0.1;
            if h > cheap && h < beyond_any {
                h = if rng.chance(0.5) {
                    rng.range(1e-4, cheap)
                } else {
                    beyond_any * rng.pick(&[1.01, 1e3])
                };
            }
        }
        let (h_ok, stop_verdict, too_long) = (h_ok(h), stop_verdict(h), too_long(h));
        let end = current + h;
        let past_b5 = h_ok && b5(h) && m.stop.is_some_and(|stop| end > stop);
        let resolution = info.unresolved_at(end);
        // The checks before the model steps are certain to pass, or to fail.
        let passes = current_ok == Some(true) && h_ok && stop_verdict == Some(true);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi2DoStep(i{}, {current:e}, {h:e}, {no_set}) [time {t:e}, stop {:?}, work {:e}]",
            self.insts[i].id,
            m.stop,
            info.work(h)
        ));
        // SAFETY: `c` is a live instance of this driver.
        let status = unsafe { fmi2DoStep(c, current, h, no_set) };
        let legal = illegal.is_none();
        if legal && past_b5 && current_ok == Some(true) {
            self.known("B5");
        }
        let expect = illegal.unwrap_or_else(|| {
            if current_ok == Some(false) {
                Expect::refusal("wrong communication point", &["currentCommunicationPoint"])
            } else if !h_ok {
                Expect::refusal("step size not finite and > 0", &["communicationStepSize"])
            } else if m.crafted {
                // Stop time and parameters unknown.
                Expect::any(&[fmi2OK, fmi2Error], "restored from crafted bytes")
            } else if stop_verdict == Some(false) {
                Expect::refusal("past stopTime", &["stopTime"])
            } else if !passes && (too_long || resolution) {
                Expect::error("at the tolerance of the time or stopTime, and the step fails anyway")
            } else if !passes {
                Expect::any(&[fmi2OK, fmi2Error], "at the tolerance of the time or stopTime")
            } else if too_long {
                // Refused before any work is done: the instance goes to Error.
                Expect::refusal(
                    "more than 1e8 sub-steps and samples",
                    &["use shorter communication steps"],
                )
            } else if resolution {
                Expect::refusal(
                    "control_period below the resolution of the time",
                    &["below the resolution of the time"],
                )
            } else if m.slopes {
                // A ramped input may overflow: the step fails, the instance goes to Error.
                Expect::any(&[fmi2OK, fmi2Error], "ramped inputs")
            } else {
                Expect::ok()
            }
        });
        self.check(DoStep, Some(i), status, &expect);
        if m.crafted && legal {
            return self.resync(i);
        }
        if status == fmi2OK {
            self.insts[i].m.time = end;
            if offset > 0.0 && offset < 1e-9 {
                self.reach("fmi2DoStep accepted a communication point off by 1e-12 |t|");
            }
            return;
        }
        if !legal {
            return;
        }
        // A failure in the model's step (after the argument checks) leaves the
        // instance in Error; so do the refusals of a step too long or too fine.
        let in_model = passes && (too_long || resolution || m.slopes);
        let unsure = !passes && current_ok != Some(false) && h_ok && stop_verdict != Some(false);
        if in_model || (unsure && self.actual(i).0 == "Error") {
            self.insts[i].m.st = St::Error;
        }
        if passes && too_long {
            self.reach("fmi2DoStep refused a step of more than 1e8 sub-steps and samples");
        } else if passes && resolution {
            self.reach("fmi2DoStep refused a step where control_period is below the time's resolution");
        }
        // Within the former tolerance of 1e-9 (|t| + h).
        if current_ok == Some(false) && current.is_finite() && offset < 1e-6 && h_ok && h > 1e2 * scale {
            self.reach("fmi2DoStep refused a communication point off by 1e-7 |t| with a step > 100 |t|");
        }
        let overflows = m.stop.is_some_and(|stop| !(stop.abs() + h).is_finite());
        if current_ok == Some(true) && h_ok && stop_verdict == Some(false) && overflows {
            self.reach("fmi2DoStep refused a step past stopTime where |stopTime| + h overflows");
        }
    }

    fn op_status(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let rng = &mut self.rng;
        let kind: c_int = rng.pick(&[0, 1, 2, 3, 2, 3, -1, 4, 1000, i32::MIN]);
        let is_null = rng.chance(0.05);
        let mut status_out = fmi2Fatal;
        let mut real = f64::from_bits(SENTINEL);
        let mut int: c_int = 77;
        let mut flag: fmi2Boolean = 77;
        let mut string: fmi2String = null();
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {kind}, {})",
            f.name(),
            self.insts[i].id,
            if is_null { "NULL" } else { "&value" }
        ));
        // SAFETY: NULL or a valid out-pointer of the right type.
        let status = unsafe {
            match f {
                GetStatus => fmi2GetStatus(c, kind, if is_null { null_mut() } else { &mut status_out }),
                GetRealStatus => fmi2GetRealStatus(c, kind, if is_null { null_mut() } else { &mut real }),
                GetIntegerStatus => {
                    fmi2GetIntegerStatus(c, kind, if is_null { null_mut() } else { &mut int })
                }
                GetBooleanStatus => {
                    fmi2GetBooleanStatus(c, kind, if is_null { null_mut() } else { &mut flag })
                }
                _ => fmi2GetStringStatus(c, kind, if is_null { null_mut() } else { &mut string }),
            }
        };
        let answered = (f == GetRealStatus && kind == FMI2_LAST_SUCCESSFUL_TIME)
            || (f == GetBooleanStatus && kind == FMI2_TERMINATED);
        let expect = illegal.unwrap_or_else(|| {
            if is_null {
                Expect::error("value is NULL")
            } else if answered {
                Expect::ok()
            } else {
                Expect::only(fmi2Discard, "status kind not provided (no asynchronous steps)")
            }
        });
        self.check(f, Some(i), status, &expect);
        if status != fmi2OK {
            return;
        }
        let m = &self.insts[i].m;
        if f == GetRealStatus && !m.crafted && real.to_bits() != m.time.to_bits() {
            self.fail(&format!(
                "fmi2LastSuccessfulTime is {real:e}, the model says {:e}",
                m.time
            ));
        }
        if f == GetBooleanStatus && flag != FMI2_FALSE {
            self.fail(&format!("fmi2Terminated is {flag}: the model never asks to stop"));
        }
    }
}

/// The category names as C strings, in `CATEGORIES` order.
const CATEGORY_C: [&CStr; 6] = [
    c"logEvents",
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logAll",
];

/// The `FMI_FUZZ_STRICT=...` part of a command that reproduces a run.
fn strict_env(strict: &str) -> String {
    if strict.is_empty() {
        String::new()
    } else {
        format!(" FMI_FUZZ_STRICT={strict}")
    }
}

/// The rare paths a run must reach (each counted by `Fuzz::reach`, asserted
/// at the end): the refusals and fixes the FMU documents.
const PATHS: [&str; 11] = [
    "fmi2Instantiate logged an event (loggingOn)",
    "fmi2ExitInitializationMode refused an airframe parameter above 1e50",
    "fmi2SetReal refused a tunable parameter in Continuous-Time Mode",
    "fmi2GetNominalsOfContinuousStates answered in Instantiated",
    "fmi2NewDiscreteStates after a jump over more than 2e4 samples",
    "fmi2SetContinuousStates refused a zero quaternion",
    "fmi2DoStep accepted a communication point off by 1e-12 |t|",
    "fmi2DoStep refused a communication point off by 1e-7 |t| with a step > 100 |t|",
    "fmi2DoStep refused a step past stopTime where |stopTime| + h overflows",
    "fmi2DoStep refused a step of more than 1e8 sub-steps and samples",
    "fmi2DoStep refused a step where control_period is below the time's resolution",
];

#[test]
fn fuzz_the_c_boundary() {
    let seconds: f64 = env("FMI_FUZZ_SECONDS").unwrap_or(60.0);
    let seed: u64 = env("FMI_FUZZ_SEED").unwrap_or_else(|| {
        let t = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        t.as_secs() ^ u64::from(t.subsec_nanos()) << 20
    });
    let fixed_calls: Option<u64> = env("FMI_FUZZ_CALLS");
    let strict: String = env("FMI_FUZZ_STRICT").unwrap_or_default();
    let watchdog: f64 = env("FMI_FUZZ_WATCHDOG").unwrap_or(30.0);
    println!(
        "fmi_fuzz: seed {seed} (FMI_FUZZ_SEED), {}{}",
        match fixed_calls {
            Some(n) => format!("{n} calls (FMI_FUZZ_CALLS)"),
            None => format!("{seconds} s (FMI_FUZZ_SECONDS) and at least {MIN_CALLS} calls"),
        },
        if strict.is_empty() {
            String::new()
        } else {
            format!(", strict: {strict}")
        }
    );

    let watch = Arc::new(Watch {
        tail: Mutex::new(VecDeque::with_capacity(TAIL)),
        started_ms: AtomicU64::new(0),
        calls: AtomicU64::new(0),
        epoch: Instant::now(),
        tail_len: env("FMI_FUZZ_TAIL").unwrap_or(TAIL),
    });
    // A call that never returns fails the run with its seed and calls.
    let strict_for_dog = strict.clone();
    watch.spawn_watchdog("fmi_fuzz", watchdog, move |calls| {
        format!(
            "seed {seed} (reproduce: FMI_FUZZ_SEED={seed} FMI_FUZZ_CALLS={calls}{})",
            strict_env(&strict_for_dog)
        )
    });

    // The run: a fixed number of calls (reproducible: CI), or until the
    // deadline but at least MIN_CALLS (local exploration).
    let mut fuzz = Fuzz::new(seed, strict.clone(), Arc::clone(&watch));
    let plan = Plan::new(fixed_calls, seconds, MIN_CALLS, REPRO_CALLS);
    let (checkpoint, (calls, digest), elapsed) = plan.run(&mut fuzz);

    println!(
        "fmi_fuzz: {calls} calls ({} of them probes) in {elapsed:.1} s: {:.0} calls/s, seed {seed}, \
         digest {digest:016x}",
        fuzz.probes,
        calls as f64 / elapsed
    );
    println!(
        "  {:<36} {:>8} {:>8} {:>8} {:>8}",
        "function", "OK", "Warning", "Discard", "Error"
    );
    for f in ALL {
        let s = fuzz.stats.get(&f).copied().unwrap_or_default();
        println!(
            "  {:<36} {:>8} {:>8} {:>8} {:>8}",
            f.name(),
            s[0],
            s[1],
            s[2],
            s[3]
        );
    }
    let visits: Vec<String> = fuzz
        .visits
        .iter()
        .map(|((k, s), n)| format!("{k:?}/{s:?} {n}"))
        .collect();
    println!("  calls per state: {}", visits.join(", "));
    for path in PATHS {
        println!(
            "  reached x{}: {path}",
            fuzz.reached.get(path).copied().unwrap_or_default()
        );
    }
    for (id, count) in &fuzz.known {
        let text = KNOWN.iter().find(|(k, _)| k == id).map_or("", |(_, t)| t);
        println!("  known {id} x{count}: {text}");
    }

    // Coverage, whatever the run's length: every function was called, every
    // one that can succeed did, and every documented refusal path was reached.
    let short = format!(
        "in {calls} calls (seed {seed}{})",
        if fixed_calls.is_some_and(|n| n < MIN_CALLS) {
            format!("; FMI_FUZZ_CALLS below {MIN_CALLS} may be too few")
        } else {
            String::new()
        }
    );
    for f in ALL {
        let s = fuzz.stats.get(&f).copied().unwrap_or_default();
        assert!(s.iter().sum::<u64>() > 0, "{} was never called {short}", f.name());
        let never_ok = matches!(
            f,
            CancelStep | GetStatus | GetIntegerStatus | GetStringStatus | ExitInitializationMode
        );
        assert!(never_ok || s[0] > 0, "{} never returned fmi2OK {short}", f.name());
    }
    let initialized = fuzz.stats.get(&ExitInitializationMode).map_or(0, |s| s[0] + s[1]);
    assert!(
        initialized > 0,
        "fmi2ExitInitializationMode never succeeded {short}"
    );
    for path in PATHS {
        assert!(fuzz.reached.contains_key(path), "never reached: {path} {short}");
    }

    // Reproducibility: the same seed and count make the same calls with the
    // same statuses (a second, short run against the first one's digest there).
    plan.assert_repeats("fmi_fuzz", seed, Fuzz::new(seed, strict, watch), checkpoint);
}

impl Driver for Fuzz {
    fn step(&mut self) {
        Fuzz::step(self)
    }
    fn calls(&self) -> u64 {
        self.calls
    }
    fn digest(&self) -> u64 {
        self.digest
    }
    fn teardown(&mut self) {
        Fuzz::teardown(self)
    }
}
