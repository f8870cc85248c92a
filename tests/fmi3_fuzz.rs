//! A seeded fuzz driver for the FMI 3.0 C boundary, in process, in the
//! spirit of `tests/fmi_fuzz.rs` (FMI 2.0), with which it shares
//! `tests/fmi3_common/fuzz.rs` (random numbers, the variable table, the cost
//! of a step, the watchdog, the digest).
//!
//! It drives up to four instances (Model Exchange and Co-Simulation) through
//! random sequences of all 75 exported `fmi3*` functions, with random
//! arguments: valid and unknown value references, value references of the
//! types this FMU has no variables of (Float32, Int8 ... UInt64, String,
//! Binary, Clock), NULL arrays with nonzero counts, nValues != nValueReferences,
//! NaN, +-inf, out-of-range values, wrong communication points, step sizes
//! <= 0 or past stopTime, steps beyond the work limit, SetTime backwards,
//! NULL out-pointers, FMU states (get, reuse, set, free, serialize,
//! deserialize, and truncated, mutated or random bytes to deserialize), and
//! the NULL instance.
//!
//! A reference model of the FMI 3.0 state machine, transcribed here from the
//! standard's text (FMI 3.0, sections 2.3 "State Machine and Semantics",
//! 3.2 "State Machine for Model Exchange", 4.2 "State Machine for
//! Co-Simulation": the "Allowed Function Calls" of each state, independent
//! of `core/src/fmi3/states.rs`) and from what this FMU declares
//! (hasEventMode="false", no clocks, no structural parameters, no Scheduled
//! Execution, providesEvaluateDiscreteStates="false", no per-element
//! dependencies, maxOutputDerivativeOrder="1", only Float64, Int32 and
//! Boolean variables) predicts every return status:
//! - a call that is not allowed in the current state returns fmi3Error;
//! - a legal call with an illegal argument returns fmi3Error;
//! - "If any function called in super state FMU State Settable returns
//!   fmi3Error, the FMU enters state Terminated" (2.3): the model follows the
//!   standard;
//! - a legal call with valid arguments returns fmi3OK (fmi3Warning where a
//!   changed parameter may be implausible), and moves the state as the
//!   standard says; the FMU's own limits (the README's: work limit, airframe
//!   parameters above 1e50, a zero quaternion) are refusals with a reason;
//! - nothing ever returns fmi3Fatal (a caught panic: a bug).
//!
//! After every call it checks what the log message callback received: every
//! fmi3Error logs a message of status fmi3Error (unless the importer switched
//! logStatusError off), every message starts with the function's name
//! ("fmi3Xxx: "), its category matches its status, and nothing but errors is
//! logged in a category that is switched off (2.2.3). It also checks that
//! the FMU's state and time agree with the model, that values set are read
//! back bit for bit, that a restored FMU state restores the state and time,
//! and that serialized bytes deserialize again.
//!
//! Where the FMU disagrees with the standard, `KNOWN` lists the case with a
//! call sequence that shows it; the model then accepts the FMU's behaviour
//! there (and counts the case). `FMI3_FUZZ_STRICT=1` (or a list of ids, e.g.
//! `FMI3_FUZZ_STRICT=E1,S1`) checks the standard instead, and fails.
//!
//! Every run asserts its coverage: every function was called, every one that
//! can succeed returned fmi3OK, every reachable (interface, state) pair saw
//! every function (legal or not), and every path of `PATHS` was reached. A
//! second, short run from the same seed must repeat the first `REPRO_CALLS`
//! calls and statuses (an FNV-1a digest, pointers left out; printed).
//!
//! Environment (each `FMI3_FUZZ_X` first, else `FMI_FUZZ_X`, as the FMI 2.0
//! driver reads them): `FMI3_FUZZ_CALLS` (exactly this many calls: with the
//! seed, a reproducible sequence), `FMI3_FUZZ_SEED` (default from the clock;
//! printed), `FMI3_FUZZ_SECONDS` (without a call count: run this long, default
//! 30, but at least `MIN_CALLS` calls), `FMI3_FUZZ_STRICT` (its own ids only),
//! `FMI3_FUZZ_WATCHDOG` (seconds one call may take, default 30),
//! `FMI3_FUZZ_TAIL` (calls printed on failure, default 60), `FMI3_FUZZ_TRACE=1`
//! (print every call as it starts: for a crash), `FMI3_FUZZ_SURVEY=1` (record
//! every disagreement with the calls before it, follow the FMU and go on;
//! with `FMI3_FUZZ_STRICT=1` this lists what `KNOWN` would have to say).
//!
//! Run: `cargo test --test fmi3_fuzz -- --nocapture`.

mod fmi3_common;

use std::collections::{BTreeMap, BTreeSet};
use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::atomic::Ordering;
use std::sync::Arc;

use fmi3_common::fuzz::*;
use fmi3_common::{log_message, Log3, Msg3};
use hexacopter::fmi2::instance::Instance;
use hexacopter::fmi3::ffi::*;
use hexacopter::fmi3::types::*;
use hexacopter::simulator::Simulator;
use hexacopter::variables::{guid, Causality};

type S = fmi3Status;

// ---------------------------------------------------------------- knobs

/// Instances alive at once.
const MAX_INSTANCES: usize = 4;
/// FMU states kept at once per instance, and serialized byte strings kept.
const MAX_SAVED: usize = 3;
const MAX_BLOBS: usize = 6;
/// Calls per episode: then everything is freed and the run starts afresh.
const EPISODE: u64 = 3000;
/// Tail of the call sequence printed on failure.
const TAIL: usize = 60;
/// A time-bounded run goes on past its deadline until it has made this many
/// calls, so that its coverage assertions hold on a slow machine.
const MIN_CALLS: u64 = 300_000;
/// Calls of the second, short run that checks that a seed repeats itself.
const REPRO_CALLS: u64 = 30_000;

/// Where the FMU disagrees with the FMI 3.0 standard. In the default mode the
/// model accepts the FMU's behaviour in exactly these cases (and counts
/// them); `FMI3_FUZZ_STRICT` checks the standard there instead.
const KNOWN: &[(&str, &str)] = &[
    (
        "G1",
        "Co-Simulation, Step Mode: fmi3SetFloat64(an input), then fmi3GetFloat64 without fmi3DoStep in between: \
         the standard (4.2: 'Calling fmi3Get{VariableType} is not allowed after fmi3Set{VariableType} without \
         calling fmi3DoStep in between') expects fmi3Error; returns fmi3OK (and the value set). Kept for \
         fmu-manipulation-toolbox 2.0's FMI 3.0 container, which sets its embedded FMUs' inputs after \
         fmi3ExitInitializationMode and reads their outputs before the first fmi3DoStep",
    ),
    (
        "S1",
        "Model Exchange: fmi3InstantiateModelExchange, fmi3EnterInitializationMode, fmi3ExitInitializationMode \
         (Event Mode; or then fmi3EnterContinuousTimeMode), fmi3SetFloat64 of a continuous-time state (e.g. x): \
         the standard allows it (2.3 Event Mode: '-- in Model Exchange only -- continuous-time states'; 3.2 \
         Continuous-Time Mode: '... and continuous-time states'): expected fmi3OK, returns fmi3Error (the FMU \
         sets states through fmi3SetContinuousStates only)",
    ),
];

// ---------------------------------------------------------------- the functions

macro_rules! functions {
    ($($f:ident),* $(,)?) => {
        /// The 75 functions of fmi3FunctionTypes.h.
        #[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord, Hash)]
        enum F {
            $($f),*
        }

        const ALL: [F; 75] = [$(F::$f),*];
    };
}

functions!(
    GetVersion,
    SetDebugLogging,
    InstantiateModelExchange,
    InstantiateCoSimulation,
    InstantiateScheduledExecution,
    FreeInstance,
    EnterInitializationMode,
    ExitInitializationMode,
    EnterEventMode,
    Terminate,
    Reset,
    GetFloat32,
    GetFloat64,
    GetInt8,
    GetUInt8,
    GetInt16,
    GetUInt16,
    GetInt32,
    GetUInt32,
    GetInt64,
    GetUInt64,
    GetBoolean,
    GetString,
    GetBinary,
    GetClock,
    SetFloat32,
    SetFloat64,
    SetInt8,
    SetUInt8,
    SetInt16,
    SetUInt16,
    SetInt32,
    SetUInt32,
    SetInt64,
    SetUInt64,
    SetBoolean,
    SetString,
    SetBinary,
    SetClock,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    GetDirectionalDerivative,
    GetAdjointDerivative,
    EnterConfigurationMode,
    ExitConfigurationMode,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetContinuousStateDerivatives,
    GetEventIndicators,
    GetContinuousStates,
    GetNominalsOfContinuousStates,
    GetNumberOfEventIndicators,
    GetNumberOfContinuousStates,
    EnterStepMode,
    GetOutputDerivatives,
    DoStep,
    ActivateModelPartition,
);

use F::*;

/// The Get{VariableType} and Set{VariableType} functions of the types this FMU
/// has no variables of (Clock apart: it has no nValues).
const UNTYPED_GET: [F; 10] = [
    GetFloat32, GetInt8, GetUInt8, GetInt16, GetUInt16, GetUInt32, GetInt64, GetUInt64, GetString, GetBinary,
];
const UNTYPED_SET: [F; 10] = [
    SetFloat32, SetInt8, SetUInt8, SetInt16, SetUInt16, SetUInt32, SetInt64, SetUInt64, SetString, SetBinary,
];
/// The functions on Clocks (this FMU has none).
const CLOCKS: [F; 10] = [
    GetClock,
    SetClock,
    GetIntervalDecimal,
    GetIntervalFraction,
    GetShiftDecimal,
    GetShiftFraction,
    SetIntervalDecimal,
    SetIntervalFraction,
    SetShiftDecimal,
    SetShiftFraction,
];

impl F {
    fn name(self) -> String {
        format!("fmi3{self:?}")
    }

    fn is_get(self) -> bool {
        matches!(self, GetFloat64 | GetInt32 | GetBoolean) || UNTYPED_GET.contains(&self)
    }

    fn is_set(self) -> bool {
        matches!(self, SetFloat64 | SetInt32 | SetBoolean) || UNTYPED_SET.contains(&self)
    }

    /// Functions without an instance.
    fn no_instance(self) -> bool {
        matches!(
            self,
            GetVersion | InstantiateModelExchange | InstantiateCoSimulation | InstantiateScheduledExecution
        )
    }

    /// How often the generator picks it among the legal calls.
    fn weight(self) -> u32 {
        match self {
            DoStep => 40,
            SetFloat64 | GetFloat64 => 20,
            SetTime
            | SetContinuousStates
            | GetContinuousStateDerivatives
            | UpdateDiscreteStates
            | SetInt32 => 10,
            EnterEventMode | EnterContinuousTimeMode | EnterInitializationMode | ExitInitializationMode => 8,
            CompletedIntegratorStep | GetContinuousStates => 6,
            FreeInstance => 1,
            Reset | Terminate => 2,
            _ => 3,
        }
    }
}

// ---------------------------------------------------------------- the reference model

#[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord, Hash)]
enum Kind {
    Me,
    Cs,
}

/// The states an instance of this FMU can reach. Configuration and
/// Reconfiguration Mode are not (no structural parameters), Intermediate
/// Update Mode is not (no intermediate update), Event Mode is not in
/// Co-Simulation (hasEventMode="false"); Fatal only after a panic. `Error`,
/// the shared instance's state after a refused step, is never reached
/// through FMI 3.0, where every fmi3Error ends in Terminated; the standard
/// would allow there what it allows in Terminated.
#[derive(Clone, Copy, PartialEq, Eq, Debug, PartialOrd, Ord, Hash)]
enum St {
    Instantiated,
    Init,
    Event,
    Continuous,
    Step,
    Terminated,
    Error,
}

const STATES: [St; 7] = [
    St::Instantiated,
    St::Init,
    St::Event,
    St::Continuous,
    St::Step,
    St::Terminated,
    St::Error,
];

impl St {
    /// The name the FMU uses for it (`State::name`).
    fn fmu_name(self) -> &'static str {
        match self {
            St::Instantiated => "Instantiated",
            St::Init => "InitializationMode",
            St::Event => "EventMode",
            St::Continuous => "ContinuousTimeMode",
            St::Step => "StepComplete",
            St::Terminated => "Terminated",
            St::Error => "Error",
        }
    }

    /// The (interface, state) pairs an instance can be in.
    fn reachable(kind: Kind, st: St) -> bool {
        match kind {
            Kind::Me => !matches!(st, St::Step | St::Error),
            // Every fmi3Error ends in Terminated: nothing reaches `Error`
            // (kept for FMU states that name it).
            Kind::Cs => !matches!(st, St::Event | St::Continuous | St::Error),
        }
    }
}

/// FMI 3.0, the "Allowed Function Calls" of sections 2.3, 3.2 and 4.2, for
/// this FMU: is `f` allowed in state `st` of an instance of `kind`?
/// (Whether an argument is allowed, e.g. which variables fmi3Set{VariableType}
/// may set in a state, is decided by each operation.)
fn standard_allows(f: F, kind: Kind, st: St) -> bool {
    use St::*;
    let me = kind == Kind::Me;
    // The standard's Terminated, also after an fmi3Error.
    let st = if st == Error { Terminated } else { st };
    match f {
        GetVersion | InstantiateModelExchange | InstantiateCoSimulation | InstantiateScheduledExecution => {
            true
        }
        // Super state FMU State Settable: every state.
        SetDebugLogging
        | FreeInstance
        | Reset
        | GetFMUState
        | SetFMUState
        | FreeFMUState
        | SerializedFMUStateSize
        | SerializeFMUState
        | DeserializeFMUState => true,
        EnterInitializationMode => st == Instantiated,
        ExitInitializationMode => st == Init,
        // Super state Initialized.
        Terminate => matches!(st, Event | Continuous | Step),
        // "must not be called if the FMU contains no structural parameters".
        EnterConfigurationMode => false,
        // Only in Configuration and Reconfiguration Mode, never entered.
        ExitConfigurationMode => false,
        // Get{VariableType}: Instantiated, Initialization, Event, Continuous-Time,
        // Step Mode and Terminated (CS: not after a Set without a step, see `gate`).
        _ if f.is_get() => true_in(st, &[Instantiated, Init, Event, Continuous, Step, Terminated]),
        // Set{VariableType}: every state but Terminated (which variables: `writable`).
        _ if f.is_set() => true_in(st, &[Instantiated, Init, Event, Continuous, Step]),
        // Clocks: Event Mode (Get/SetClock, GetInterval, SetInterval of tunable
        // clocks), Initialization Mode (Get/SetInterval, Get/SetShift).
        GetClock | SetClock => st == Event,
        GetIntervalDecimal | GetIntervalFraction | SetIntervalDecimal | SetIntervalFraction => {
            matches!(st, Init | Event)
        }
        GetShiftDecimal | GetShiftFraction | SetShiftDecimal | SetShiftFraction => st == Init,
        // Only with providesPerElementDependencies="true": not this FMU.
        GetNumberOfVariableDependencies | GetVariableDependencies => false,
        GetDirectionalDerivative | GetAdjointDerivative => {
            true_in(st, &[Init, Event, Continuous, Step, Terminated])
        }
        // Only with providesEvaluateDiscreteStates="true": not this FMU.
        EvaluateDiscreteStates => false,
        UpdateDiscreteStates => st == Event,
        // Co-Simulation's Event Mode is not offered (eventModeUsed is always false).
        EnterStepMode => false,
        // Scheduled Execution only.
        ActivateModelPartition => false,
        // Model Exchange only.
        EnterEventMode => me && st == Continuous,
        EnterContinuousTimeMode => me && st == Event,
        CompletedIntegratorStep | SetTime | SetContinuousStates => me && st == Continuous,
        GetContinuousStateDerivatives | GetEventIndicators | GetContinuousStates => {
            me && true_in(st, &[Init, Event, Continuous, Terminated])
        }
        GetNominalsOfContinuousStates => me && true_in(st, &[Init, Event, Continuous, Terminated]),
        // Listed in Instantiated and Event Mode only.
        GetNumberOfContinuousStates | GetNumberOfEventIndicators => me && matches!(st, Instantiated | Event),
        // Co-Simulation only.
        GetOutputDerivatives => !me && matches!(st, Step | Terminated),
        DoStep => !me && st == Step,
        _ => unreachable!("{f:?}"),
    }
}

fn true_in(st: St, states: &[St]) -> bool {
    states.contains(&st)
}

/// What the model knows of one instance; what fmi3GetFMUState saves.
#[derive(Clone, Debug)]
struct Snap {
    kind: Kind,
    st: St,
    /// The FMU's time (s), meaningful after initialization.
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// Current value of every variable (table order); of the settable ones
    /// exact, the others not used.
    values: Vec<f64>,
    /// A parameter may differ from its default (initialization may fail).
    dirty: bool,
    init: Option<InitInfo>,
    /// Model Exchange: the time of the last fmi3EnterEventMode and of the
    /// last two fmi3CompletedIntegratorStep (fmi3SetTime may not go before them).
    last_event: f64,
    completed: [f64; 2],
    /// Co-Simulation, Step Mode: a Set since the last step (Get not allowed).
    set_since_step: bool,
}

impl Snap {
    fn fresh(kind: Kind, table: &Table) -> Self {
        Self {
            kind,
            st: St::Instantiated,
            time: 0.0,
            start: 0.0,
            stop: None,
            values: table.vars.iter().map(|v| v.default).collect(),
            dirty: false,
            init: None,
            last_event: f64::NEG_INFINITY,
            completed: [f64::NEG_INFINITY; 2],
            set_since_step: false,
        }
    }

    fn info(&self) -> InitInfo {
        self.init.unwrap_or(InitInfo::WORST)
    }

    /// The earliest time fmi3SetTime may set (3.2, fmi3SetTime).
    fn earliest(&self) -> f64 {
        self.start.max(self.last_event).max(self.completed[0])
    }
}

/// Log categories of this FMU, in the order of `Category::ALL`.
const CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

fn category_of(status: S) -> usize {
    match status {
        S::Warning => 1,
        S::Discard => 2,
        S::Error => 3,
        S::Fatal => 4,
        S::OK => 0,
    }
}

struct Inst {
    id: u32,
    c: fmi3Instance,
    log: Box<Log3>,
    m: Snap,
    /// Which categories the importer enabled, as the standard counts them
    /// (loggingOn, then fmi3SetDebugLogging).
    enabled: [bool; 6],
    /// The importer switched logStatusError off by name (errors need not be logged).
    error_off: bool,
    /// A log message callback was given (else nothing can be logged).
    callback: bool,
    /// FMU states this instance made, with what the model knows of them.
    saved: Vec<(fmi3FMUState, Snap)>,
}

/// Bytes fmi3SerializeFMUState wrote, and the state they hold.
struct Blob {
    bytes: Vec<u8>,
    snap: Snap,
}

// ---------------------------------------------------------------- expectations

struct Expect {
    allowed: Vec<S>,
    why: String,
    /// On fmi3Error: some message of status fmi3Error contains all of these.
    says: Vec<String>,
}

impl Expect {
    fn any(allowed: &[S], why: impl Into<String>) -> Self {
        Self {
            allowed: allowed.to_vec(),
            why: why.into(),
            says: vec![],
        }
    }
    fn only(status: S, why: impl Into<String>) -> Self {
        Self::any(&[status], why)
    }
    fn error(why: impl Into<String>) -> Self {
        Self::only(S::Error, why)
    }
    fn refusal(why: impl Into<String>, says: &[&str]) -> Self {
        Self {
            says: says.iter().map(|s| s.to_string()).collect(),
            ..Self::error(why)
        }
    }
    fn ok() -> Self {
        Self::only(S::OK, "legal call, valid arguments")
    }
}

fn status_index(s: S) -> usize {
    s as usize
}

fn status_name(s: S) -> &'static str {
    match s {
        S::OK => "OK",
        S::Warning => "Warning",
        S::Discard => "Discard",
        S::Error => "Error",
        S::Fatal => "Fatal",
    }
}

/// Value-reference arguments of a Get/Set-like call.
struct VrArgs {
    vrs: Vec<u32>,
    n: usize,
    n_values: usize,
    vr_null: bool,
    values_null: bool,
}

impl VrArgs {
    fn nulls_ok(&self) -> bool {
        self.n == 0 || (!self.vr_null && !self.values_null)
    }
    fn vr_ptr(&self) -> *const fmi3ValueReference {
        if self.vr_null {
            null()
        } else {
            self.vrs.as_ptr()
        }
    }
    fn describe(&self) -> String {
        if self.n > 16 {
            format!("n={} vr=NULL nValues={}", self.n, self.n_values)
        } else {
            format!(
                "n={} vr={}{:?} values{} nValues={}",
                self.n,
                if self.vr_null { "NULL" } else { "" },
                self.vrs,
                if self.values_null { "=NULL" } else { "" },
                self.n_values
            )
        }
    }
}

// ---------------------------------------------------------------- the driver

struct Fuzz {
    rng: Rng,
    seed: u64,
    strict: String,
    table: Table,
    token: CString,
    insts: Vec<Inst>,
    next_id: u32,
    blobs: Vec<Blob>,
    calls: u64,
    probes: u64,
    stats: BTreeMap<F, [u64; 5]>,
    /// Calls per (interface, state, function), legal or not.
    pairs: BTreeMap<(Kind, St, F), [u64; 2]>,
    known: BTreeMap<&'static str, u64>,
    reached: BTreeMap<&'static str, u64>,
    digest: u64,
    watch: Arc<Watch>,
    current: String,
    /// `FMI3_FUZZ_TRACE=1`: every call printed to stderr as it starts.
    trace: bool,
    /// `FMI3_FUZZ_SURVEY=1`: record disagreements (with the calls before
    /// them) and go on, following the FMU, instead of failing at the first.
    survey: Option<std::cell::RefCell<BTreeMap<String, (u64, String)>>>,
}

/// The rare paths a run must reach (counted by `Fuzz::reach`).
const PATHS: [&str; 14] = [
    "fmi3InstantiateCoSimulation refused eventModeUsed",
    "fmi3InstantiateScheduledExecution refused",
    "an instance name of white space only",
    "fmi3ExitInitializationMode refused an airframe parameter above 1e50",
    "fmi3SetFloat64 refused a tunable parameter in Continuous-Time Mode",
    "fmi3SetContinuousStates refused a zero quaternion",
    "fmi3SetTime went back before an event or integrator step",
    "fmi3DoStep refused a wrong communication point",
    "fmi3DoStep refused a step past stopTime",
    "fmi3DoStep refused a step of more than 1e8 sub-steps and samples",
    "fmi3DeserializeFMUState refused corrupted bytes",
    "fmi3GetFMUState overwrote a state it made",
    "an FMU state restored across states (Set in another state than saved)",
    "a Get after a Set in Step Mode",
];

impl Fuzz {
    fn new(seed: u64, strict: String, watch: Arc<Watch>) -> Self {
        Self {
            rng: Rng(seed),
            seed,
            strict,
            table: Table::fmi3(),
            token: CString::new(guid::<Simulator>()).unwrap(),
            insts: vec![],
            next_id: 0,
            blobs: vec![],
            calls: 0,
            probes: 0,
            stats: BTreeMap::new(),
            pairs: BTreeMap::new(),
            known: BTreeMap::new(),
            reached: BTreeMap::new(),
            digest: 0xcbf2_9ce4_8422_2325,
            watch,
            current: String::new(),
            trace: env::<u8>("FMI3_FUZZ_TRACE") == Some(1),
            survey: (env::<u8>("FMI3_FUZZ_SURVEY") == Some(1)).then(Default::default),
        }
    }

    // ------------------------------------------------------------ bookkeeping

    fn begin(&mut self, description: String) {
        self.calls += 1;
        self.digest = digest_text(self.digest, &description);
        self.current = format!("#{} {description}", self.calls);
        if self.trace {
            eprintln!("{}", self.current);
        }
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

    fn fail(&self, what: &str) {
        let key: String = what.chars().take(160).collect();
        if self.note(format!(
            "{key} [at {}]",
            self.current.chars().take(60).collect::<String>()
        )) {
            return;
        }
        panic!(
            "\nfmi3_fuzz FAILED: {what}\n  at call {}\n  seed {} (reproduce: FMI3_FUZZ_SEED={} FMI3_FUZZ_CALLS={}{} \
             cargo test --test fmi3_fuzz -- --nocapture)\n  last calls:\n{}",
            self.current,
            self.seed,
            self.seed,
            self.calls,
            strict_env(&self.strict),
            self.watch.tail_text()
        )
    }

    /// A disagreement in survey mode (true: recorded, go on).
    fn note(&self, key: String) -> bool {
        match &self.survey {
            Some(survey) => {
                let tail = self.watch.tail_text();
                let mut survey = survey.borrow_mut();
                let e = survey.entry(key).or_insert((0, tail));
                e.0 += 1;
                true
            }
            None => false,
        }
    }

    fn strict(&self, id: &str) -> bool {
        self.strict == "1" || self.strict.split(',').any(|s| s.trim() == id)
    }

    fn known(&mut self, id: &'static str) {
        debug_assert!(KNOWN.iter().any(|(k, _)| *k == id), "{id} is not in KNOWN");
        *self.known.entry(id).or_default() += 1;
    }

    fn reach(&mut self, path: &'static str) {
        debug_assert!(PATHS.contains(&path), "{path} is not in PATHS");
        *self.reached.entry(path).or_default() += 1;
    }

    fn tally(&mut self, f: F, status: S) {
        self.stats.entry(f).or_default()[status_index(status)] += 1;
        self.digest = fnv1a64_from(self.digest, &[f as u8, status as u8]);
    }

    /// The state-machine verdict for `f` on instance `i`: None if legal, else
    /// the expectation of an illegal call. Counts the (state, function) pair.
    fn gate(&mut self, f: F, i: usize) -> Option<Expect> {
        let (kind, st, set_since_step) = {
            let m = &self.insts[i].m;
            (m.kind, m.st, m.set_since_step)
        };
        let mut legal = standard_allows(f, kind, st);
        let mut why = format!("{} is not allowed in {st:?} ({kind:?})", f.name());
        // 4.2, Step Mode: "Calling fmi3Get{VariableType} is not allowed after
        // fmi3Set{VariableType} without calling fmi3DoStep in between."
        if legal && f.is_get() && kind == Kind::Cs && st == St::Step && set_since_step {
            self.reach("a Get after a Set in Step Mode");
            self.known("G1");
            if self.strict("G1") {
                legal = false;
                why = format!("{} after a Set in Step Mode without fmi3DoStep", f.name());
            }
        }
        self.pairs.entry((kind, st, f)).or_default()[usize::from(legal)] += 1;
        (!legal).then(|| Expect::error(why))
    }

    /// After an fmi3Error on instance `i` (whose call was legal or not): the
    /// standard's Terminated (2.3: "If any function called in super state FMU
    /// State Settable returns fmi3Error, the FMU enters state Terminated").
    fn after_error(&mut self, i: usize) {
        self.insts[i].m.st = St::Terminated;
    }

    /// Checks a returned status and what was logged, for a call on instance
    /// `i` (None: no instance, or its log is `log`).
    fn check(&mut self, f: F, i: Option<usize>, status: S, expect: &Expect) -> Vec<Msg3> {
        self.end();
        self.tally(f, status);
        let messages = i.map(|i| self.insts[i].log.take()).unwrap_or_default();
        if status == S::Fatal {
            self.fail(&format!(
                "{} returned fmi3Fatal (a panic was caught); logged: {messages:?}",
                f.name()
            ));
        }
        if !expect.allowed.contains(&status) {
            let allowed: Vec<_> = expect.allowed.iter().map(|&s| status_name(s)).collect();
            let at = i.map(|i| format!("{:?}/{:?}", self.insts[i].m.kind, self.insts[i].m.st));
            let key = format!(
                "{} in {at:?}: {} where {allowed:?} ({})",
                f.name(),
                status_name(status),
                expect.why
            );
            if self.note(key) {
                if let Some(i) = i {
                    if status == S::Error {
                        self.after_error(i);
                    }
                }
                return messages;
            }
            self.fail(&format!(
                "{} returned {} but the model expects {allowed:?} ({}); logged: {messages:?}",
                f.name(),
                status_name(status),
                expect.why
            ));
        }
        if let Some(i) = i {
            let inst = &self.insts[i];
            let (enabled, error_off) = if inst.callback {
                (inst.enabled, inst.error_off)
            } else {
                ([false; 6], true)
            };
            self.check_log(f, status, &messages, enabled, error_off, &expect.says);
            if status == S::Error {
                self.after_error(i);
            }
        }
        messages
    }

    /// What the callback received for one call that returned `status`.
    fn check_log(
        &mut self,
        f: F,
        status: S,
        messages: &[Msg3],
        enabled: [bool; 6],
        error_off: bool,
        says: &[String],
    ) {
        let prefix = format!("{}: ", f.name());
        let on = |c: usize| enabled[c] || enabled[5];
        for m in messages {
            let problem = if !m.text.starts_with(&prefix) {
                Some("it does not start with the function's name")
            } else if m.status > status {
                Some("its status is worse than the call's")
            } else if !CATEGORIES.contains(&m.category.as_str()) {
                Some("its category is not one of the model description's")
            } else if m.status != S::OK && m.category != CATEGORIES[category_of(m.status)] {
                Some("its category does not match its status")
            } else {
                None
            };
            if let Some(problem) = problem {
                self.fail(&format!("{} logged {m:?}: {problem}", f.name()));
            }
            // 2.2.3: with logging off (loggingOn = false, or fmi3SetDebugLogging),
            // "the FMU must not call logMessage, except for fmi3Error and fmi3Fatal".
            let category = CATEGORIES.iter().position(|c| *c == m.category).unwrap();
            if m.status < S::Error && !on(category) {
                self.fail(&format!(
                    "{} logged {m:?} in category {}, which the importer did not enable",
                    f.name(),
                    m.category
                ));
            }
        }
        if status == S::Error && !error_off {
            let logged = messages.iter().any(|m| m.status == S::Error);
            if !logged {
                self.fail(&format!(
                    "{} returned fmi3Error without logging an error (logged: {messages:?})",
                    f.name()
                ));
            }
            let said = messages
                .iter()
                .any(|m| m.status == S::Error && says.iter().all(|s| m.text.contains(s.as_str())));
            if !said {
                self.fail(&format!(
                    "{} returned fmi3Error without a message saying {says:?}; logged: {messages:?}",
                    f.name()
                ));
            }
        }
        let must_log = matches!(status, S::Warning | S::Discard) && on(category_of(status)) && !error_off;
        if must_log && !messages.iter().any(|m| m.status == status) {
            self.fail(&format!(
                "{} returned {} without logging a message of that status (logged: {messages:?})",
                f.name(),
                status_name(status)
            ));
        }
    }

    /// The FMU's own state and time (the instance behind the pointer is the
    /// shared `Instance<Simulator>`, see `core/src/fmi3/ffi.rs`).
    fn actual(&self, i: usize) -> (&'static str, f64) {
        // SAFETY: `c` is live and no call into it is under way; the read is
        // shared and ends before the next call.
        let instance = unsafe { &*(self.insts[i].c as *const Instance<Simulator>) };
        (instance.state.name(), instance.time())
    }

    /// After every call on a live instance: the FMU's state (and time, where
    /// the model knows it) agrees with the model.
    fn agree(&mut self, f: F, i: usize) {
        let (state, time) = self.actual(i);
        let m = &self.insts[i].m;
        if state != m.st.fmu_name() {
            let key = format!(
                "after {} in {:?}/{:?}: the FMU is in {state}",
                f.name(),
                m.kind,
                m.st
            );
            if self.note(key) {
                let st = STATES.into_iter().find(|s| s.fmu_name() == state).unwrap();
                self.insts[i].m.st = st;
                return;
            }
            self.fail(&format!(
                "after {}: the FMU is in state {state}, the model says {:?}",
                f.name(),
                self.insts[i].m.st
            ));
        }
        let m = &self.insts[i].m;
        let time_known = matches!(m.st, St::Step | St::Event | St::Continuous);
        if time_known && time.to_bits() != m.time.to_bits() {
            self.fail(&format!(
                "after {}: the FMU's time is {time:e}, the model says {:e}",
                f.name(),
                m.time
            ));
        }
    }

    fn gen_vr_args(&mut self, base: Option<Base>) -> VrArgs {
        let r = self.rng.below(100);
        if r < 4 {
            return VrArgs {
                vrs: vec![],
                n: usize::MAX,
                n_values: usize::MAX,
                vr_null: true,
                values_null: true,
            };
        }
        let n = if r < 14 { 0 } else { 1 + self.rng.below(6) };
        let all_valid = self.rng.chance(0.8);
        let vrs: Vec<u32> = (0..n)
            .map(|_| match base {
                Some(base) => {
                    let valid = all_valid || self.rng.chance(0.8);
                    self.table.vr(&mut self.rng, base, valid)
                }
                // A type without variables: any reference, mostly one of another type's variable.
                None if self.rng.chance(0.7) => self.table.vars[self.rng.below(self.table.vars.len())].vr,
                None => self.rng.next() as u32,
            })
            .collect();
        let n_values = match self.rng.below(12) {
            0 => n + 1,
            1 if n > 0 => n - 1,
            _ => n,
        };
        let (vr_null, values_null) = match self.rng.below(24) {
            0 => (true, false),
            1 => (false, true),
            2 => (true, true),
            _ => (false, false),
        };
        VrArgs {
            vrs,
            n,
            n_values,
            vr_null,
            values_null,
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
            return self.op_null_instance();
        }
        if self.rng.chance(0.002) {
            return self.op_version();
        }
        let i = self.rng.below(self.insts.len());
        // Every fmi3Error ends in Terminated (2.3): reset often, so that the
        // instances also live long enough to reach the deeper states.
        if self.insts[i].m.st == St::Terminated {
            if self.rng.chance(0.3) {
                return self.dispatch(F::Reset, i);
            }
            // Or back to where a snapshot was taken, often a deeper state.
            if self.rng.chance(0.5) {
                return self.dispatch(F::SetFMUState, i);
            }
        }
        // Toward the deeper states, as an importer goes, now and then.
        let onward = match (self.insts[i].m.kind, self.insts[i].m.st) {
            (_, St::Instantiated) => Some(F::EnterInitializationMode),
            (_, St::Init) => Some(F::ExitInitializationMode),
            (Kind::Me, St::Event) => Some(F::EnterContinuousTimeMode),
            _ => None,
        };
        if let Some(f) = onward.filter(|_| self.rng.chance(0.1)) {
            return self.dispatch(f, i);
        }
        // Deep states are reached rarely: fewer illegal calls there.
        let deep = matches!(self.insts[i].m.st, St::Event | St::Continuous | St::Step);
        let f = if self.rng.chance(if deep { 0.92 } else { 0.85 }) {
            let (kind, st) = (self.insts[i].m.kind, self.insts[i].m.st);
            let legal: Vec<F> = ALL
                .into_iter()
                .filter(|&f| !f.no_instance() && standard_allows(f, kind, st))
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
            loop {
                let f = ALL[self.rng.below(ALL.len())];
                if !f.no_instance() {
                    break f;
                }
            }
        };
        self.dispatch(f, i);
    }

    fn dispatch(&mut self, f: F, i: usize) {
        match f {
            FreeInstance => return self.op_free(i),
            SetDebugLogging => self.op_set_debug_logging(i),
            EnterInitializationMode => self.op_enter_init(i),
            ExitInitializationMode | EnterEventMode | Terminate | Reset | EnterContinuousTimeMode => {
                self.op_simple(f, i)
            }
            EnterConfigurationMode
            | ExitConfigurationMode
            | EvaluateDiscreteStates
            | EnterStepMode
            | ActivateModelPartition
            | GetNumberOfVariableDependencies
            | GetVariableDependencies => self.op_not_offered(f, i),
            GetFloat64 | GetInt32 | GetBoolean => self.op_get(f, i),
            SetFloat64 | SetInt32 | SetBoolean => self.op_set(f, i),
            _ if UNTYPED_GET.contains(&f) || UNTYPED_SET.contains(&f) => self.op_untyped(f, i),
            _ if CLOCKS.contains(&f) => self.op_clock(f, i),
            GetFMUState => self.op_get_fmu_state(i),
            SetFMUState => self.op_set_fmu_state(i),
            FreeFMUState => self.op_free_fmu_state(i),
            SerializedFMUStateSize => self.op_serialized_size(i),
            SerializeFMUState => self.op_serialize(i),
            DeserializeFMUState => self.op_deserialize(i),
            GetDirectionalDerivative | GetAdjointDerivative => self.op_derivative(f, i),
            GetOutputDerivatives => self.op_output_derivatives(i),
            UpdateDiscreteStates => self.op_update_discrete_states(i),
            CompletedIntegratorStep => self.op_completed_integrator_step(i),
            SetTime => self.op_set_time(i),
            SetContinuousStates => self.op_set_continuous_states(i),
            GetContinuousStateDerivatives
            | GetEventIndicators
            | GetContinuousStates
            | GetNominalsOfContinuousStates => self.op_me_get(f, i),
            GetNumberOfContinuousStates | GetNumberOfEventIndicators => self.op_me_count(f, i),
            DoStep => self.op_do_step(i),
            GetVersion
            | InstantiateModelExchange
            | InstantiateCoSimulation
            | InstantiateScheduledExecution => {
                unreachable!()
            }
            _ => unreachable!("{f:?}"),
        }
        self.agree(f, i);
    }

    /// Frees every FMU state, blob and instance.
    fn teardown(&mut self) {
        self.blobs.clear();
        while !self.insts.is_empty() {
            let last = self.insts.len() - 1;
            self.free_instance(last);
        }
    }

    // ------------------------------------------------------------ instances

    fn op_version(&mut self) {
        self.begin("fmi3GetVersion()".into());
        let got = fmi3GetVersion();
        self.end();
        // SAFETY: the FMU returns a static NUL-terminated string.
        let got = unsafe { CStr::from_ptr(got) }
            .to_str()
            .unwrap_or("<not UTF-8>")
            .to_string();
        self.tally(GetVersion, S::OK);
        if !got.starts_with("3.") {
            self.fail(&format!("fmi3GetVersion returned {got:?}"));
        }
    }

    /// One of the three instantiation functions, with random arguments.
    fn op_instantiate(&mut self) {
        let id = self.next_id;
        self.next_id += 1;
        let rng = &mut self.rng;
        let f = match rng.below(20) {
            0 => InstantiateScheduledExecution,
            1..=9 => InstantiateModelExchange,
            _ => InstantiateCoSimulation,
        };
        // The name: valid; NULL, empty, or white space only (2.3: "must be a
        // non empty string (... at least one character that is not a white space)").
        let (name, name_ok, blank) = match rng.below(40) {
            0 => (None, false, false),
            1 => (Some(CString::new("").unwrap()), false, false),
            2 => (Some(CString::new(" \t ").unwrap()), false, true),
            _ => (Some(CString::new(format!("fuzz3_{id}")).unwrap()), true, false),
        };
        let wrong_token = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
        let (token, token_ok) = match rng.below(40) {
            0 => (None, false),
            1 => (Some(wrong_token), false),
            _ => (Some(self.token.clone()), true),
        };
        let logging_on = rng.chance(0.3);
        let event_mode_used = rng.chance(0.05);
        let n_intermediate = if rng.chance(0.03) { 1 } else { 0 };
        let intermediate: [fmi3ValueReference; 1] = [self.table.vars[0].vr];
        let with_callback = rng.chance(0.97);
        let log = Box::new(Log3::default());
        let env = log.environment();
        let callback = if with_callback { log_message() } else { None };
        let name_ptr = name.as_ref().map_or(null(), |n| n.as_ptr());
        let token_ptr = token.as_ref().map_or(null(), |t| t.as_ptr());
        let resource = c"/tmp/resources/";
        self.begin(format!(
            "{}(name {:?}, token {}, loggingOn {logging_on}, eventModeUsed {event_mode_used}, \
             nRequiredIntermediateVariables {n_intermediate}, callback {with_callback})",
            f.name(),
            name.as_ref().map(|n| n.to_string_lossy().into_owned()),
            if token_ok { "ok" } else { "wrong" },
        ));
        // SAFETY: valid or NULL strings, a callback and its environment that
        // outlive the instance, an array of `n_intermediate` references.
        let c = unsafe {
            match f {
                InstantiateModelExchange => fmi3InstantiateModelExchange(
                    name_ptr,
                    token_ptr,
                    resource.as_ptr(),
                    FMI3_FALSE,
                    u8::from(logging_on),
                    env,
                    callback,
                ),
                InstantiateCoSimulation => fmi3InstantiateCoSimulation(
                    name_ptr,
                    token_ptr,
                    resource.as_ptr(),
                    FMI3_FALSE,
                    u8::from(logging_on),
                    u8::from(event_mode_used),
                    FMI3_FALSE,
                    intermediate.as_ptr(),
                    n_intermediate,
                    env,
                    callback,
                    None,
                ),
                _ => fmi3InstantiateScheduledExecution(
                    name_ptr,
                    token_ptr,
                    resource.as_ptr(),
                    FMI3_FALSE,
                    u8::from(logging_on),
                    env,
                    callback,
                    None,
                    None,
                    None,
                ),
            }
        };
        self.end();
        let messages = log.take();
        let kind = if f == InstantiateModelExchange {
            Kind::Me
        } else {
            Kind::Cs
        };
        // Co-Simulation: eventModeUsed needs hasEventMode = true; intermediate
        // variables need intermediateUpdate = "true" (none has it).
        let refused_cs = f == InstantiateCoSimulation && (event_mode_used || n_intermediate > 0);
        let expect_null = f == InstantiateScheduledExecution || !name_ok || !token_ok || refused_cs;
        if blank && name.is_some() && token_ok && !refused_cs && f != InstantiateScheduledExecution {
            self.reach("an instance name of white space only");
        }
        let status = if c.is_null() { S::Error } else { S::OK };
        self.tally(f, status);
        if c.is_null() != expect_null {
            self.fail(&format!(
                "{} returned {} but the model expects {}; logged: {messages:?}",
                f.name(),
                if c.is_null() { "NULL" } else { "an instance" },
                if expect_null { "NULL" } else { "an instance" }
            ));
        }
        if f == InstantiateScheduledExecution {
            self.reach("fmi3InstantiateScheduledExecution refused");
        }
        if f == InstantiateCoSimulation && event_mode_used && c.is_null() {
            self.reach("fmi3InstantiateCoSimulation refused eventModeUsed");
        }
        let enabled = [logging_on; 6];
        // The refusal of an instantiation is logged like an fmi3Error.
        let error_off = !with_callback;
        self.check_log(f, status, &messages, enabled, error_off, &[]);
        if c.is_null() {
            return;
        }
        self.insts.push(Inst {
            id,
            c,
            log,
            m: Snap::fresh(kind, &self.table),
            enabled,
            error_off,
            callback: with_callback,
            saved: vec![],
        });
        let i = self.insts.len() - 1;
        self.agree(f, i);
    }

    fn op_free(&mut self, i: usize) {
        self.pairs
            .entry((self.insts[i].m.kind, self.insts[i].m.st, FreeInstance))
            .or_default()[1] += 1;
        self.free_instance(i);
    }

    /// Frees the FMU states of instance `i` (fmi3FreeFMUState), then it.
    fn free_instance(&mut self, i: usize) {
        while let Some((mut ptr, _)) = self.insts[i].saved.pop() {
            let c = self.insts[i].c;
            self.begin(format!(
                "fmi3FreeFMUState(i{}, {ptr:p}) before freeing",
                self.insts[i].id
            ));
            // SAFETY: a live instance and a state it made, not yet freed.
            let status = unsafe { fmi3FreeFMUState(c, &mut ptr) };
            let st = self.insts[i].m.st;
            self.check(FreeFMUState, Some(i), status, &Expect::ok());
            self.insts[i].m.st = st;
            if !ptr.is_null() {
                self.fail("fmi3FreeFMUState did not set the FMU state to NULL");
            }
        }
        let inst = self.insts.remove(i);
        self.begin(format!("fmi3FreeInstance(i{})", inst.id));
        // SAFETY: a live instance, freed once; its log outlives the call.
        unsafe { fmi3FreeInstance(inst.c) };
        self.end();
        self.tally(FreeInstance, S::OK);
        let messages = inst.log.take();
        self.check_log(FreeInstance, S::OK, &messages, inst.enabled, true, &[]);
    }

    /// A function called with the NULL instance: fmi3Error (FreeInstance: ignored).
    fn op_null_instance(&mut self) {
        let f = loop {
            let f = ALL[self.rng.below(ALL.len())];
            if !f.no_instance() {
                break f;
            }
        };
        self.begin(format!("{}(NULL instance)", f.name()));
        let c: fmi3Instance = null_mut();
        let mut b = [0u8; 8];
        let mut x = [0.0f64; NX + 1];
        let mut n = 0usize;
        let mut state: fmi3FMUState = null_mut();
        let vr = [0u32];
        // SAFETY: the NULL instance is refused before any other argument is read;
        // the arguments are valid anyway.
        let status = unsafe {
            let bp = b.as_mut_ptr();
            let xp = x.as_mut_ptr();
            match f {
                FreeInstance => {
                    fmi3FreeInstance(c);
                    S::OK
                }
                SetDebugLogging => fmi3SetDebugLogging(c, FMI3_TRUE, 0, null()),
                EnterInitializationMode => fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
                ExitInitializationMode => fmi3ExitInitializationMode(c),
                EnterEventMode => fmi3EnterEventMode(c),
                Terminate => fmi3Terminate(c),
                Reset => fmi3Reset(c),
                GetFloat64 => fmi3GetFloat64(c, vr.as_ptr(), 1, xp, 1),
                GetInt32 => fmi3GetInt32(c, vr.as_ptr(), 1, xp as *mut i32, 1),
                GetBoolean => fmi3GetBoolean(c, vr.as_ptr(), 1, bp, 1),
                SetFloat64 => fmi3SetFloat64(c, vr.as_ptr(), 1, xp, 1),
                SetInt32 => fmi3SetInt32(c, vr.as_ptr(), 1, xp as *const i32, 1),
                SetBoolean => fmi3SetBoolean(c, vr.as_ptr(), 1, bp, 1),
                _ if UNTYPED_GET.contains(&f) || UNTYPED_SET.contains(&f) => {
                    self.call_untyped(f, c, null(), 0, xp as *mut c_void, 0)
                }
                _ if CLOCKS.contains(&f) => self.call_clock(f, c, null(), 0, xp as *mut c_void),
                GetNumberOfVariableDependencies => fmi3GetNumberOfVariableDependencies(c, 0, &mut n),
                GetVariableDependencies => {
                    fmi3GetVariableDependencies(c, 0, null_mut(), null_mut(), null_mut(), null_mut(), 0)
                }
                GetFMUState => fmi3GetFMUState(c, &mut state),
                SetFMUState => fmi3SetFMUState(c, null_mut()),
                FreeFMUState => fmi3FreeFMUState(c, &mut state),
                SerializedFMUStateSize => fmi3SerializedFMUStateSize(c, null_mut(), &mut n),
                SerializeFMUState => fmi3SerializeFMUState(c, null_mut(), bp, 8),
                DeserializeFMUState => fmi3DeserializeFMUState(c, bp, 8, &mut state),
                GetDirectionalDerivative => {
                    fmi3GetDirectionalDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
                }
                GetAdjointDerivative => {
                    fmi3GetAdjointDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
                }
                EnterConfigurationMode => fmi3EnterConfigurationMode(c),
                ExitConfigurationMode => fmi3ExitConfigurationMode(c),
                EvaluateDiscreteStates => fmi3EvaluateDiscreteStates(c),
                UpdateDiscreteStates => {
                    fmi3UpdateDiscreteStates(c, bp, bp.add(1), bp.add(2), bp.add(3), bp.add(4), xp)
                }
                EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
                CompletedIntegratorStep => fmi3CompletedIntegratorStep(c, 0, bp, bp.add(1)),
                SetTime => fmi3SetTime(c, 0.0),
                SetContinuousStates => fmi3SetContinuousStates(c, xp, NX),
                GetContinuousStateDerivatives => fmi3GetContinuousStateDerivatives(c, xp, NX),
                GetEventIndicators => fmi3GetEventIndicators(c, xp, NZ),
                GetContinuousStates => fmi3GetContinuousStates(c, xp, NX),
                GetNominalsOfContinuousStates => fmi3GetNominalsOfContinuousStates(c, xp, NX),
                GetNumberOfEventIndicators => fmi3GetNumberOfEventIndicators(c, &mut n),
                GetNumberOfContinuousStates => fmi3GetNumberOfContinuousStates(c, &mut n),
                EnterStepMode => fmi3EnterStepMode(c),
                GetOutputDerivatives => fmi3GetOutputDerivatives(c, null(), 0, null(), xp, 0),
                DoStep => fmi3DoStep(c, 0.0, 1e-3, 0, bp, bp.add(1), bp.add(2), xp),
                ActivateModelPartition => fmi3ActivateModelPartition(c, 0, 0.0),
                _ => unreachable!("{f:?}"),
            }
        };
        let expect = if f == FreeInstance {
            Expect::ok()
        } else {
            Expect::error("the NULL instance")
        };
        self.check(f, None, status, &expect);
    }

    fn op_set_debug_logging(&mut self, i: usize) {
        let illegal = self.gate(SetDebugLogging, i);
        let rng = &mut self.rng;
        let on = rng.chance(0.5);
        let names: Vec<&CStr> = (0..rng.below(3))
            .map(|_| {
                if rng.chance(0.1) {
                    c"logNoSuchCategory"
                } else {
                    rng.pick(&CATEGORY_C)
                }
            })
            .collect();
        let (n, null_array) = match rng.below(12) {
            0 => (1 + rng.below(3), true),
            _ => (names.len(), false),
        };
        let ptrs: Vec<fmi3String> = names.iter().map(|s| s.as_ptr()).collect();
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3SetDebugLogging(i{}, {on}, {n}, {}{names:?})",
            self.insts[i].id,
            if null_array { "NULL " } else { "" }
        ));
        // SAFETY: NULL or `n` valid strings.
        let status = unsafe {
            fmi3SetDebugLogging(
                c,
                u8::from(on),
                n,
                if null_array || n == 0 {
                    null()
                } else {
                    ptrs.as_ptr()
                },
            )
        };
        let unknown = names.iter().any(|s| !CATEGORY_C.contains(s));
        let expect = illegal.unwrap_or_else(|| {
            if null_array {
                Expect::refusal("NULL categories with nCategories > 0", &["categories"])
            } else if unknown {
                Expect::refusal(
                    "a category the model description does not define",
                    &["logNoSuchCategory"],
                )
            } else {
                Expect::ok()
            }
        });
        self.check(SetDebugLogging, Some(i), status, &expect);
        if status != S::OK {
            return;
        }
        let inst = &mut self.insts[i];
        if n == 0 {
            inst.enabled = [on; 6];
            if on {
                inst.error_off = false;
            }
        }
        for name in &names {
            let k = CATEGORY_C.iter().position(|c| c == name).unwrap();
            inst.enabled[k] = on;
            if k == 3 || k == 5 {
                inst.error_off = !on && !inst.enabled[3] && !inst.enabled[5];
            }
        }
        if inst.enabled[3] || inst.enabled[5] {
            inst.error_off = false;
        }
    }

    // ------------------------------------------------------------ life cycle

    fn op_enter_init(&mut self, i: usize) {
        let illegal = self.gate(EnterInitializationMode, i);
        let kind = self.insts[i].m.kind;
        let rng = &mut self.rng;
        let tolerance_defined = rng.chance(0.3);
        let tolerance = rng.pick(&[1e-6, 1e-4, 0.0, -1.0, f64::NAN, 1e300]);
        let start = match rng.below(30) {
            0 => non_finite(rng),
            1 if kind == Kind::Cs => rng.pick(&[1e9, -1e9, 1e12]),
            2..=5 => rng.range(-10.0, 10.0),
            6..=8 => rng.pick(&[1.0, -5.0, 1e3, 123.456]),
            _ => 0.0,
        };
        let stop_defined = rng.chance(0.4);
        let stop = match rng.below(12) {
            0 => f64::NAN,
            1 => start - rng.pick(&[1.0, 1e-9 * start.abs().max(1.0), 1e6]),
            2 => start,
            3 => f64::INFINITY,
            4..=6 => start + rng.range(0.0, 0.05),
            _ => start + rng.range(0.0, 20.0),
        };
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3EnterInitializationMode(i{}, {tolerance_defined}, {tolerance:e}, {start:e}, {stop_defined}, {stop:e})",
            self.insts[i].id
        ));
        // SAFETY: a live instance.
        let status = unsafe {
            fmi3EnterInitializationMode(
                c,
                u8::from(tolerance_defined),
                tolerance,
                start,
                u8::from(stop_defined),
                stop,
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if !start.is_finite() {
                Expect::refusal("startTime not finite", &["startTime"])
            } else if stop_defined && (stop.is_nan() || stop < start) {
                Expect::refusal("stopTime before startTime", &["stopTime"])
            } else {
                Expect::ok()
            }
        });
        self.check(EnterInitializationMode, Some(i), status, &expect);
        if status == S::OK {
            let m = &mut self.insts[i].m;
            m.st = St::Init;
            m.start = start;
            m.stop = stop_defined.then_some(stop);
        }
    }

    /// The functions without arguments besides the instance.
    fn op_simple(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let c = self.insts[i].c;
        self.begin(format!("{}(i{})", f.name(), self.insts[i].id));
        // SAFETY: a live instance.
        let status = unsafe {
            match f {
                ExitInitializationMode => fmi3ExitInitializationMode(c),
                EnterEventMode => fmi3EnterEventMode(c),
                Terminate => fmi3Terminate(c),
                Reset => fmi3Reset(c),
                EnterContinuousTimeMode => fmi3EnterContinuousTimeMode(c),
                _ => unreachable!(),
            }
        };
        let m = &self.insts[i].m;
        let too_large = self.table.too_large(&m.values);
        let expect = illegal.unwrap_or_else(|| match f {
            ExitInitializationMode if !m.dirty => Expect::ok(),
            ExitInitializationMode => match &too_large {
                Some((name, says)) => {
                    let why = format!("an airframe parameter ({name}, perhaps others) exceeds 1e50");
                    if *says {
                        Expect::refusal(why, &["exceeds 1e50"])
                    } else {
                        Expect::error(why)
                    }
                }
                None => Expect::any(
                    &[S::OK, S::Warning, S::Error],
                    "changed parameters may be invalid or implausible",
                ),
            },
            _ => Expect::ok(),
        });
        let refused_large = expect.why.starts_with("an airframe parameter");
        self.check(f, Some(i), status, &expect);
        if refused_large {
            self.reach("fmi3ExitInitializationMode refused an airframe parameter above 1e50");
        }
        if status > S::Warning {
            return;
        }
        let table = &self.table;
        let m = &mut self.insts[i].m;
        match f {
            ExitInitializationMode => {
                m.st = if m.kind == Kind::Cs { St::Step } else { St::Event };
                m.time = m.start;
                m.init = Some(InitInfo::from_values(table, &m.values));
                m.set_since_step = false;
            }
            EnterEventMode => {
                m.st = St::Event;
                m.last_event = m.time;
            }
            Terminate => m.st = St::Terminated,
            Reset => *m = Snap::fresh(m.kind, table),
            EnterContinuousTimeMode => m.st = St::Continuous,
            _ => {}
        }
    }

    /// What this FMU does not offer: never legal, always fmi3Error.
    fn op_not_offered(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let c = self.insts[i].c;
        let valid = self.rng.chance(0.5);
        let vr = self.table.vr(&mut self.rng, Base::Real, valid);
        let mut n = usize::MAX;
        let null_out = self.rng.chance(0.2);
        self.begin(format!(
            "{}(i{}, vr {vr}, out {})",
            f.name(),
            self.insts[i].id,
            if null_out { "NULL" } else { "ok" }
        ));
        let mut kinds = [0i32; 4];
        let mut idx = [0usize; 4];
        let mut vrs = [0u32; 4];
        // SAFETY: a live instance; out-arrays of 4 elements or NULL.
        let status = unsafe {
            match f {
                EnterConfigurationMode => fmi3EnterConfigurationMode(c),
                ExitConfigurationMode => fmi3ExitConfigurationMode(c),
                EvaluateDiscreteStates => fmi3EvaluateDiscreteStates(c),
                EnterStepMode => fmi3EnterStepMode(c),
                ActivateModelPartition => fmi3ActivateModelPartition(c, vr, self.insts[i].m.time),
                GetNumberOfVariableDependencies => {
                    fmi3GetNumberOfVariableDependencies(c, vr, if null_out { null_mut() } else { &mut n })
                }
                GetVariableDependencies => fmi3GetVariableDependencies(
                    c,
                    vr,
                    idx.as_mut_ptr(),
                    vrs.as_mut_ptr(),
                    idx.as_mut_ptr(),
                    kinds.as_mut_ptr(),
                    if null_out { 0 } else { 4 },
                ),
                _ => unreachable!(),
            }
        };
        let expect = illegal.unwrap_or_else(|| Expect::error("not offered"));
        self.check(f, Some(i), status, &expect);
    }

    // ------------------------------------------------------------ values

    fn base_of(f: F) -> Base {
        match f {
            GetFloat64 | SetFloat64 => Base::Real,
            GetInt32 | SetInt32 => Base::Integer,
            _ => Base::Boolean,
        }
    }

    fn op_get(&mut self, f: F, i: usize) {
        let base = Self::base_of(f);
        let illegal = self.gate(f, i);
        let a = self.gen_vr_args(Some(base));
        let buffer = if a.n_values > 16 { 0 } else { a.n_values.max(a.n) };
        let mut reals = vec![f64::from_bits(SENTINEL); buffer];
        let mut ints: Vec<i32> = vec![i32::MIN + 7; buffer];
        let mut bools: Vec<u8> = vec![0xa5; buffer];
        let c = self.insts[i].c;
        self.begin(format!("{}(i{}, {})", f.name(), self.insts[i].id, a.describe()));
        let vr = a.vr_ptr();
        let vn = a.values_null;
        // SAFETY: each array is NULL or holds max(n, nValues) elements (huge n: all NULL).
        let status = unsafe {
            match base {
                Base::Real => fmi3GetFloat64(
                    c,
                    vr,
                    a.n,
                    if vn { null_mut() } else { reals.as_mut_ptr() },
                    a.n_values,
                ),
                Base::Integer => fmi3GetInt32(
                    c,
                    vr,
                    a.n,
                    if vn { null_mut() } else { ints.as_mut_ptr() },
                    a.n_values,
                ),
                Base::Boolean => fmi3GetBoolean(
                    c,
                    vr,
                    a.n,
                    if vn { null_mut() } else { bools.as_mut_ptr() },
                    a.n_values,
                ),
            }
        };
        let m = &self.insts[i].m;
        let refs_valid = a.vrs.iter().all(|&vr| self.table.find(base, vr).is_some());
        let too_large = self.table.too_large(&m.values);
        let expect = illegal.unwrap_or_else(|| {
            if a.n_values != a.n {
                Expect::refusal("nValues != nValueReferences (all scalars)", &["nValues"])
            } else if !a.nulls_ok() {
                Expect::error("NULL array with n > 0")
            } else if m.st == St::Init && m.dirty && too_large.is_some() {
                // Reading in Initialization Mode rebuilds the model from the parameters.
                Expect::any(
                    &[S::OK, S::Error],
                    "initialization mode with an airframe parameter above 1e50",
                )
            } else if m.st == St::Init && m.dirty {
                Expect::any(&[S::OK, S::Error], "initialization mode with changed parameters")
            } else if !refs_valid {
                Expect::error("unknown value reference")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status != S::OK || a.n == 0 {
            return;
        }
        if !refs_valid {
            self.fail("an unknown value reference was accepted");
        }
        for (k, &vr) in a.vrs.iter().enumerate() {
            let index = self.table.find(base, vr).unwrap();
            let var = &self.table.vars[index];
            let got = match base {
                Base::Real => reals[k],
                Base::Integer => f64::from(ints[k]),
                Base::Boolean => f64::from(bools[k]),
            };
            if base == Base::Real && got.to_bits() == SENTINEL {
                self.fail(&format!("{} did not write the value of {}", f.name(), var.name));
            }
            if base == Base::Boolean && bools[k] > 1 {
                self.fail(&format!("{} returned {} for {}", f.name(), bools[k], var.name));
            }
            let expected = self.insts[i].m.values[index];
            if var.settable() && got.to_bits() != expected.to_bits() {
                self.fail(&format!(
                    "{} of {} returned {got:e}, but {expected:e} was set",
                    f.name(),
                    var.name
                ));
            }
        }
    }

    /// FMI 3.0: may `var` be set in state `st` of `kind`? (2.3 Instantiated:
    /// variability != constant and initial exact or approx, i.e. parameters and
    /// inputs here (states are initial = calculated); Initialization Mode:
    /// initial exact, and inputs; Event Mode: inputs, tunable parameters and,
    /// in Model Exchange, continuous-time states; 3.2 Continuous-Time Mode:
    /// continuous inputs and continuous-time states; 4.2 Step Mode: inputs,
    /// tunable parameters.)
    fn writable(var: &Var, st: St, kind: Kind) -> bool {
        let input = var.causality == Causality::Input;
        let parameter = var.causality == Causality::Parameter;
        match st {
            St::Instantiated | St::Init => var.settable(),
            St::Event => input || (parameter && var.tunable) || (kind == Kind::Me && var.is_state),
            St::Continuous => (input && var.continuous) || var.is_state,
            St::Step => input || (parameter && var.tunable),
            _ => false,
        }
    }

    fn op_set(&mut self, f: F, i: usize) {
        let base = Self::base_of(f);
        let illegal = self.gate(f, i);
        let mut a = self.gen_vr_args(Some(base));
        // Mostly variables this state lets be set.
        let (kind, st) = (self.insts[i].m.kind, self.insts[i].m.st);
        if a.n > 0 && a.n <= 16 && self.rng.chance(0.7) {
            let candidates: Vec<usize> = self
                .table
                .of(base)
                .into_iter()
                .filter(|&k| {
                    let v = &self.table.vars[k];
                    match st {
                        St::Instantiated | St::Init => v.settable(),
                        St::Event | St::Step => v.causality == Causality::Input || v.tunable,
                        _ => v.causality == Causality::Input && v.continuous,
                    }
                })
                .collect();
            if !candidates.is_empty() {
                for vr in a.vrs.iter_mut() {
                    *vr = self.table.vars[self.rng.pick(&candidates)].vr;
                }
            }
        }
        let mut values = vec![0.0; a.vrs.len().max(a.n_values.min(17))];
        let mut all_valid = true;
        let mut all_writable = true;
        let mut refs_valid = true;
        let mut tunable_in_ct = false;
        let mut wrote: Vec<(usize, f64)> = vec![];
        for (k, &vr) in a.vrs.iter().enumerate() {
            match self.table.find(base, vr) {
                Some(index) => {
                    let var = &self.table.vars[index];
                    let invalid = if self.rng.chance(0.1) {
                        self.table.invalid_value(&mut self.rng, var)
                    } else {
                        None
                    };
                    values[k] = invalid.unwrap_or_else(|| self.table.valid_value(&mut self.rng, var));
                    all_valid &= invalid.is_none();
                    let var = &self.table.vars[index];
                    let mut w = Self::writable(var, st, kind);
                    let (settable, tunable) = (var.settable(), var.tunable);
                    if w && var.is_state && !settable && !self.strict("S1") {
                        // The FMU sets states only through fmi3SetContinuousStates (KNOWN S1).
                        self.known("S1");
                        w = false;
                    }
                    all_writable &= w;
                    tunable_in_ct |= base == Base::Real && st == St::Continuous && settable && tunable;
                    let stored = if base == Base::Boolean {
                        f64::from(u8::from(values[k] != 0.0))
                    } else {
                        values[k]
                    };
                    wrote.push((index, stored));
                }
                None => {
                    refs_valid = false;
                    values[k] = any_f64(&mut self.rng);
                }
            }
        }
        let ints: Vec<i32> = values.iter().map(|&v| v as i32).collect();
        let bools: Vec<u8> = values
            .iter()
            .map(|&v| {
                if v == 0.0 {
                    0
                } else {
                    self.rng.pick(&[1u8, 1, 2, 255])
                }
            })
            .collect();
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {}, {:?})",
            f.name(),
            self.insts[i].id,
            a.describe(),
            &values[..a.vrs.len()]
        ));
        let vr = a.vr_ptr();
        let vn = a.values_null;
        // SAFETY: each array is NULL or holds max(n, nValues) elements (huge n: all NULL).
        let status = unsafe {
            match base {
                Base::Real => {
                    fmi3SetFloat64(c, vr, a.n, if vn { null() } else { values.as_ptr() }, a.n_values)
                }
                Base::Integer => {
                    fmi3SetInt32(c, vr, a.n, if vn { null() } else { ints.as_ptr() }, a.n_values)
                }
                Base::Boolean => {
                    fmi3SetBoolean(c, vr, a.n, if vn { null() } else { bools.as_ptr() }, a.n_values)
                }
            }
        };
        if illegal.is_none()
            && a.n_values == a.n
            && a.nulls_ok()
            && refs_valid
            && !all_writable
            && tunable_in_ct
        {
            self.reach("fmi3SetFloat64 refused a tunable parameter in Continuous-Time Mode");
        }
        let expect = illegal.unwrap_or_else(|| {
            if a.n_values != a.n {
                Expect::refusal("nValues != nValueReferences (all scalars)", &["nValues"])
            } else if !a.nulls_ok() {
                Expect::error("NULL array with n > 0")
            } else if !refs_valid {
                Expect::error("unknown value reference")
            } else if !all_writable {
                Expect::error(format!("a variable that may not be set in {st:?}"))
            } else if !all_valid {
                Expect::error("a value outside min/max, or not finite")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status != S::OK {
            return;
        }
        let m = &mut self.insts[i].m;
        for (index, v) in wrote {
            m.values[index] = v;
            if self.table.vars[index].causality == Causality::Parameter {
                m.dirty = true;
            }
        }
        if a.n > 0 && m.st == St::Step {
            m.set_since_step = true;
        }
    }

    /// fmi3Get/Set{VariableType} of a type without variables.
    unsafe fn call_untyped(
        &self,
        f: F,
        c: fmi3Instance,
        vr: *const u32,
        n: usize,
        values: *mut c_void,
        nv: usize,
    ) -> S {
        let sizes = values as *mut usize;
        match f {
            GetFloat32 => fmi3GetFloat32(c, vr, n, values.cast(), nv),
            GetInt8 => fmi3GetInt8(c, vr, n, values.cast(), nv),
            GetUInt8 => fmi3GetUInt8(c, vr, n, values.cast(), nv),
            GetInt16 => fmi3GetInt16(c, vr, n, values.cast(), nv),
            GetUInt16 => fmi3GetUInt16(c, vr, n, values.cast(), nv),
            GetUInt32 => fmi3GetUInt32(c, vr, n, values.cast(), nv),
            GetInt64 => fmi3GetInt64(c, vr, n, values.cast(), nv),
            GetUInt64 => fmi3GetUInt64(c, vr, n, values.cast(), nv),
            GetString => fmi3GetString(c, vr, n, values.cast(), nv),
            GetBinary => fmi3GetBinary(c, vr, n, sizes, values.cast(), nv),
            SetFloat32 => fmi3SetFloat32(c, vr, n, values.cast(), nv),
            SetInt8 => fmi3SetInt8(c, vr, n, values.cast(), nv),
            SetUInt8 => fmi3SetUInt8(c, vr, n, values.cast(), nv),
            SetInt16 => fmi3SetInt16(c, vr, n, values.cast(), nv),
            SetUInt16 => fmi3SetUInt16(c, vr, n, values.cast(), nv),
            SetUInt32 => fmi3SetUInt32(c, vr, n, values.cast(), nv),
            SetInt64 => fmi3SetInt64(c, vr, n, values.cast(), nv),
            SetUInt64 => fmi3SetUInt64(c, vr, n, values.cast(), nv),
            SetString => fmi3SetString(c, vr, n, values.cast(), nv),
            SetBinary => fmi3SetBinary(c, vr, n, sizes, values.cast(), nv),
            _ => unreachable!(),
        }
    }

    fn op_untyped(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let a = self.gen_vr_args(None);
        // Zeroed: NULL strings and binaries, zero sizes; 8 bytes per element
        // is enough for every type.
        let mut buffer = vec![0u64; if a.n_values > 16 { 0 } else { a.n_values.max(a.n) }];
        let c = self.insts[i].c;
        self.begin(format!("{}(i{}, {})", f.name(), self.insts[i].id, a.describe()));
        let values = if a.values_null {
            null_mut()
        } else {
            buffer.as_mut_ptr() as *mut c_void
        };
        // SAFETY: each array is NULL or holds max(n, nValues) elements of at most 8 bytes.
        let status = unsafe { self.call_untyped(f, c, a.vr_ptr(), a.n, values, a.n_values) };
        let expect = illegal.unwrap_or_else(|| {
            if a.n_values != a.n {
                Expect::refusal("nValues != nValueReferences", &["nValues"])
            } else if !a.nulls_ok() {
                Expect::error("NULL array with n > 0")
            } else if a.n > 0 {
                Expect::refusal("a value reference of a type without variables", &["no"])
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status == S::OK && f.is_set() && a.n > 0 && self.insts[i].m.st == St::Step {
            self.insts[i].m.set_since_step = true;
        }
    }

    unsafe fn call_clock(&self, f: F, c: fmi3Instance, vr: *const u32, n: usize, out: *mut c_void) -> S {
        let (p64, q) = (out as *mut u64, out as *mut i32);
        match f {
            GetClock => fmi3GetClock(c, vr, n, out.cast()),
            SetClock => fmi3SetClock(c, vr, n, out.cast()),
            GetIntervalDecimal => fmi3GetIntervalDecimal(c, vr, n, out.cast(), q),
            GetIntervalFraction => fmi3GetIntervalFraction(c, vr, n, p64, p64, q),
            GetShiftDecimal => fmi3GetShiftDecimal(c, vr, n, out.cast()),
            GetShiftFraction => fmi3GetShiftFraction(c, vr, n, p64, p64),
            SetIntervalDecimal => fmi3SetIntervalDecimal(c, vr, n, out.cast()),
            SetIntervalFraction => fmi3SetIntervalFraction(c, vr, n, p64, p64),
            SetShiftDecimal => fmi3SetShiftDecimal(c, vr, n, out.cast()),
            SetShiftFraction => fmi3SetShiftFraction(c, vr, n, p64, p64),
            _ => unreachable!(),
        }
    }

    fn op_clock(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let a = self.gen_vr_args(None);
        let mut buffer = vec![0u64; if a.n > 16 { 0 } else { a.n }];
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, n={} vr{}{:?})",
            f.name(),
            self.insts[i].id,
            a.n,
            if a.vr_null { "=NULL" } else { "" },
            a.vrs
        ));
        let out = if a.values_null {
            null_mut()
        } else {
            buffer.as_mut_ptr() as *mut c_void
        };
        // SAFETY: each array is NULL or holds n elements of at most 8 bytes.
        let status = unsafe { self.call_clock(f, c, a.vr_ptr(), a.n, out) };
        let expect = illegal.unwrap_or_else(|| {
            if a.n > 0 && a.vr_null {
                Expect::error("NULL valueReferences with n > 0")
            } else if a.n > 0 {
                Expect::refusal("this FMU has no clocks", &["Clock"])
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
    }

    // ------------------------------------------------------------ FMU state

    fn op_get_fmu_state(&mut self, i: usize) {
        let reuse = !self.insts[i].saved.is_empty() && self.rng.chance(0.3);
        let full = self.insts[i].saved.len() >= MAX_SAVED;
        if full && !reuse {
            // Keep at most MAX_SAVED: free one instead.
            return self.op_free_fmu_state(i);
        }
        let illegal = self.gate(GetFMUState, i);
        let null_arg = self.rng.chance(0.03);
        let k = if reuse {
            self.rng.below(self.insts[i].saved.len())
        } else {
            0
        };
        let mut ptr: fmi3FMUState = if reuse {
            self.insts[i].saved[k].0
        } else {
            null_mut()
        };
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3GetFMUState(i{}, {}{ptr:p})",
            self.insts[i].id,
            if null_arg { "NULL, was " } else { "" }
        ));
        // SAFETY: NULL, or a pointer to NULL or to a state this instance made.
        let status = unsafe { fmi3GetFMUState(c, if null_arg { null_mut() } else { &mut ptr }) };
        let expect = illegal.unwrap_or_else(|| {
            if null_arg {
                Expect::error("FMUState is NULL")
            } else {
                Expect::ok()
            }
        });
        let snap = self.insts[i].m.clone();
        self.check(GetFMUState, Some(i), status, &expect);
        if status != S::OK {
            return;
        }
        if ptr.is_null() {
            self.fail("fmi3GetFMUState returned fmi3OK and a NULL state");
        }
        if reuse {
            self.reach("fmi3GetFMUState overwrote a state it made");
            self.insts[i].saved[k] = (ptr, snap);
        } else {
            self.insts[i].saved.push((ptr, snap));
        }
    }

    fn op_set_fmu_state(&mut self, i: usize) {
        let illegal = self.gate(SetFMUState, i);
        let n = self.insts[i].saved.len();
        let null_arg = n == 0 || self.rng.chance(0.03);
        let k = if null_arg { 0 } else { self.rng.below(n) };
        let ptr = if null_arg {
            null_mut()
        } else {
            self.insts[i].saved[k].0
        };
        let c = self.insts[i].c;
        self.begin(format!("fmi3SetFMUState(i{}, {ptr:p})", self.insts[i].id));
        // SAFETY: NULL or a state this instance made, not yet freed.
        let status = unsafe { fmi3SetFMUState(c, ptr) };
        let expect = illegal.unwrap_or_else(|| {
            if null_arg {
                Expect::error("FMUState is NULL")
            } else {
                Expect::ok()
            }
        });
        self.check(SetFMUState, Some(i), status, &expect);
        if status == S::OK {
            let snap = self.insts[i].saved[k].1.clone();
            if snap.st != self.insts[i].m.st {
                self.reach("an FMU state restored across states (Set in another state than saved)");
            }
            self.insts[i].m = snap;
        }
    }

    fn op_free_fmu_state(&mut self, i: usize) {
        let illegal = self.gate(FreeFMUState, i);
        let n = self.insts[i].saved.len();
        let (mut ptr, k, null_arg) = match self.rng.below(10) {
            _ if n == 0 => (null_mut(), 0, false),
            0 => (null_mut(), 0, false),
            1 => (null_mut(), 0, true),
            _ => {
                let k = self.rng.below(n);
                (self.insts[i].saved[k].0, k, false)
            }
        };
        let freed = !ptr.is_null() && !null_arg;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3FreeFMUState(i{}, {}{ptr:p})",
            self.insts[i].id,
            if null_arg { "NULL " } else { "" }
        ));
        // SAFETY: NULL, a pointer to NULL, or to a state this instance made.
        let status = unsafe { fmi3FreeFMUState(c, if null_arg { null_mut() } else { &mut ptr }) };
        let expect = illegal.unwrap_or_else(|| {
            if null_arg {
                // "If a NULL pointer is provided, the call is ignored."
                Expect::any(&[S::OK, S::Error], "a NULL pointer to the FMU state")
            } else {
                Expect::ok()
            }
        });
        self.check(FreeFMUState, Some(i), status, &expect);
        if status == S::OK && freed {
            if !ptr.is_null() {
                self.fail("fmi3FreeFMUState did not set the FMU state to NULL");
            }
            self.insts[i].saved.remove(k);
        }
    }

    fn op_serialized_size(&mut self, i: usize) {
        let illegal = self.gate(SerializedFMUStateSize, i);
        let n = self.insts[i].saved.len();
        let null_state = n == 0 || self.rng.chance(0.05);
        let null_size = self.rng.chance(0.05);
        let ptr = if null_state {
            null_mut()
        } else {
            self.insts[i].saved[self.rng.below(n)].0
        };
        let mut size = 0usize;
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3SerializedFMUStateSize(i{}, {ptr:p}, {})",
            self.insts[i].id,
            if null_size { "NULL" } else { "&size" }
        ));
        // SAFETY: NULL or a state of this instance; NULL or a valid size.
        let status =
            unsafe { fmi3SerializedFMUStateSize(c, ptr, if null_size { null_mut() } else { &mut size }) };
        let expect = illegal.unwrap_or_else(|| {
            if null_state || null_size {
                Expect::error("NULL FMU state or size")
            } else {
                Expect::ok()
            }
        });
        self.check(SerializedFMUStateSize, Some(i), status, &expect);
        if status == S::OK && size == 0 {
            self.fail("fmi3SerializedFMUStateSize returned size 0");
        }
    }

    /// The size of a state, asked without counting it as a fuzz call.
    fn probe_size(&mut self, i: usize, state: fmi3FMUState) -> usize {
        self.probes += 1;
        let mut size = 0;
        // SAFETY: a live instance and a state it made.
        let status = unsafe { fmi3SerializedFMUStateSize(self.insts[i].c, state, &mut size) };
        self.insts[i].log.take();
        if status != S::OK {
            // Not allowed in the state the standard allows it in: the real
            // call reports it. Any size will do for the call that follows.
            return 64;
        }
        size
    }

    fn op_serialize(&mut self, i: usize) {
        let illegal = self.gate(SerializeFMUState, i);
        let n = self.insts[i].saved.len();
        if n == 0 {
            // Nothing to serialize: the NULL state.
            let c = self.insts[i].c;
            let mut buf = [0u8; 16];
            self.begin(format!("fmi3SerializeFMUState(i{}, NULL, 16)", self.insts[i].id));
            // SAFETY: a buffer of 16 bytes.
            let status = unsafe { fmi3SerializeFMUState(c, null_mut(), buf.as_mut_ptr(), 16) };
            let expect = illegal.unwrap_or_else(|| Expect::error("the NULL FMU state"));
            self.check(SerializeFMUState, Some(i), status, &expect);
            return;
        }
        let k = self.rng.below(n);
        let (ptr, snap) = (self.insts[i].saved[k].0, self.insts[i].saved[k].1.clone());
        let needed = self.probe_size(i, ptr);
        let (size, null_buf) = match self.rng.below(12) {
            0 => (needed.saturating_sub(1), false),
            1 => (needed / 2, false),
            2 => (needed, true),
            3 => (needed + 7, false),
            _ => (needed, false),
        };
        let mut buf = vec![0u8; size];
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3SerializeFMUState(i{}, {ptr:p}, {}{size}) [needs {needed}]",
            self.insts[i].id,
            if null_buf { "NULL, " } else { "" }
        ));
        // SAFETY: a state of this instance; NULL or a buffer of `size` bytes.
        let status = unsafe {
            fmi3SerializeFMUState(c, ptr, if null_buf { null_mut() } else { buf.as_mut_ptr() }, size)
        };
        let expect = illegal.unwrap_or_else(|| {
            if null_buf {
                Expect::error("NULL buffer")
            } else if size < needed {
                Expect::error("a buffer shorter than fmi3SerializedFMUStateSize")
            } else if size > needed {
                Expect::any(&[S::OK, S::Error], "a buffer longer than needed")
            } else {
                Expect::ok()
            }
        });
        self.check(SerializeFMUState, Some(i), status, &expect);
        if status == S::OK {
            buf.truncate(needed);
            if self.blobs.len() >= MAX_BLOBS {
                self.blobs.remove(0);
            }
            self.blobs.push(Blob { bytes: buf, snap });
        }
    }

    fn op_deserialize(&mut self, i: usize) {
        let illegal = self.gate(DeserializeFMUState, i);
        let kind = self.insts[i].m.kind;
        let own: Vec<usize> = (0..self.blobs.len())
            .filter(|&b| self.blobs[b].snap.kind == kind)
            .collect();
        let rng = &mut self.rng;
        // Bytes: good ones; truncated, mutated (one byte), random; NULL.
        let (bytes, snap, corrupt) = match rng.below(10) {
            _ if own.is_empty() => (
                (0..rng.below(300)).map(|_| rng.next() as u8).collect(),
                None,
                true,
            ),
            0 => (
                (0..rng.below(300)).map(|_| rng.next() as u8).collect(),
                None,
                true,
            ),
            1 => {
                let b = &self.blobs[rng.pick(&own)];
                (b.bytes[..rng.below(b.bytes.len())].to_vec(), None, true)
            }
            2 | 3 => {
                let b = &self.blobs[rng.pick(&own)];
                let mut bytes = b.bytes.clone();
                let k = rng.below(bytes.len());
                bytes[k] ^= 1 << rng.below(8);
                (bytes, None, true)
            }
            _ => {
                let b = &self.blobs[rng.pick(&own)];
                (b.bytes.clone(), Some(b.snap.clone()), false)
            }
        };
        let null_bytes = rng.chance(0.03);
        let null_out = rng.chance(0.03);
        let full = self.insts[i].saved.len() >= MAX_SAVED;
        let mut ptr: fmi3FMUState = null_mut();
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3DeserializeFMUState(i{}, {} {} bytes ({}), {})",
            self.insts[i].id,
            if null_bytes { "NULL" } else { "bytes" },
            bytes.len(),
            if corrupt { "corrupt" } else { "as serialized" },
            if null_out { "NULL" } else { "&state" }
        ));
        // SAFETY: NULL or `bytes.len()` bytes; NULL or a pointer to NULL.
        let status = unsafe {
            fmi3DeserializeFMUState(
                c,
                if null_bytes { null() } else { bytes.as_ptr() },
                bytes.len(),
                if null_out { null_mut() } else { &mut ptr },
            )
        };
        let legal = illegal.is_none();
        let expect = illegal.unwrap_or_else(|| {
            if (null_bytes && !bytes.is_empty()) || null_out {
                Expect::error("NULL bytes or NULL out-pointer")
            } else if corrupt {
                Expect::error("truncated, mutated or random bytes")
            } else {
                Expect::ok()
            }
        });
        let refused_corrupt = legal && corrupt && !null_out && !null_bytes;
        self.check(DeserializeFMUState, Some(i), status, &expect);
        if refused_corrupt {
            self.reach("fmi3DeserializeFMUState refused corrupted bytes");
        }
        if status == S::OK {
            if ptr.is_null() {
                self.fail("fmi3DeserializeFMUState returned fmi3OK and a NULL state");
            }
            self.insts[i].saved.push((ptr, snap.unwrap()));
            if full {
                // Keep MAX_SAVED + 1 at most: free the oldest now.
                let (mut old, _) = self.insts[i].saved.remove(0);
                self.probes += 1;
                // SAFETY: a state this instance made.
                let st = unsafe { fmi3FreeFMUState(c, &mut old) };
                self.insts[i].log.take();
                if st != S::OK {
                    self.fail("fmi3FreeFMUState (probe) failed");
                }
            }
        }
    }

    // ------------------------------------------------------------ derivatives

    fn op_derivative(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let rng = &mut self.rng;
        let table = &self.table;
        let gen = |rng: &mut Rng, known: bool| -> (Vec<u32>, usize, bool, bool) {
            let r = rng.below(20);
            if r == 0 {
                return (vec![], usize::MAX, true, false);
            }
            let n = if r < 3 { 0 } else { 1 + rng.below(4) };
            let mut fits = true;
            let candidates: Vec<usize> = (0..table.vars.len())
                .filter(|&k| {
                    let v = &table.vars[k];
                    v.base == Base::Real && if known { v.known } else { v.unknown }
                })
                .collect();
            let vrs = (0..n)
                .map(|_| match rng.below(10) {
                    r @ (0 | 1) => {
                        let vr = if r == 0 {
                            table.vr(rng, Base::Real, false)
                        } else {
                            table.vars[rng.below(table.vars.len())].vr
                        };
                        fits &= table.find(Base::Real, vr).is_some_and(|k| {
                            if known {
                                table.vars[k].known
                            } else {
                                table.vars[k].unknown
                            }
                        });
                        vr
                    }
                    _ => table.vars[rng.pick(&candidates)].vr,
                })
                .collect();
            let null = n > 0 && rng.chance(0.05);
            (vrs, n, n == usize::MAX || null, fits)
        };
        let (unknown, n_unknown, unknown_null, unknown_fits) = gen(rng, false);
        let (known, n_known, known_null, known_fits) = gen(rng, true);
        // Directional: the seed goes on the knowns, the sensitivity on the
        // unknowns; adjoint: the other way round.
        let adjoint = f == GetAdjointDerivative;
        let (n_seed_ok, n_sens_ok) = if adjoint {
            (n_unknown, n_known)
        } else {
            (n_known, n_unknown)
        };
        let n_seed = if rng.chance(0.05) && n_seed_ok < 16 {
            n_seed_ok + 1
        } else {
            n_seed_ok
        };
        let n_sens = if rng.chance(0.05) && n_sens_ok < 16 {
            n_sens_ok + 1
        } else {
            n_sens_ok
        };
        let seeds: Vec<f64> = (0..n_seed.min(17))
            .map(|_| {
                if rng.chance(0.1) {
                    non_finite(rng)
                } else {
                    any_f64(rng)
                }
            })
            .collect();
        let seeds_null = n_seed == usize::MAX || (n_seed > 0 && rng.chance(0.05));
        let out_null = n_sens == usize::MAX || (n_sens > 0 && rng.chance(0.05));
        let mut out = vec![f64::from_bits(SENTINEL); n_sens.min(17)];
        let refs_real = |vrs: &[u32]| vrs.iter().all(|&vr| table.find(Base::Real, vr).is_some());
        let nulls = (n_unknown > 0 && unknown_null)
            || (n_known > 0 && known_null)
            || (n_seed > 0 && seeds_null)
            || (n_sens > 0 && out_null);
        let counts = n_seed == n_seed_ok && n_sens == n_sens_ok;
        let basic = counts
            && !nulls
            && refs_real(&unknown)
            && refs_real(&known)
            && seeds.iter().all(|s| s.is_finite());
        let fits = basic && unknown_fits && known_fits;
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, unknowns n={n_unknown}{unknown:?}{}, knowns n={n_known}{known:?}{}, seed n={n_seed}{seeds:?}{}, \
             sensitivity n={n_sens}{})",
            f.name(),
            self.insts[i].id,
            if unknown_null { " NULL" } else { "" },
            if known_null { " NULL" } else { "" },
            if seeds_null { " NULL" } else { "" },
            if out_null { " NULL" } else { "" },
        ));
        let args = (
            if unknown_null { null() } else { unknown.as_ptr() },
            if known_null { null() } else { known.as_ptr() },
            if seeds_null { null() } else { seeds.as_ptr() },
            if out_null { null_mut() } else { out.as_mut_ptr() },
        );
        // SAFETY: each array is NULL or holds its count's elements (huge: NULL).
        let status = unsafe {
            if adjoint {
                fmi3GetAdjointDerivative(
                    c, args.0, n_unknown, args.1, n_known, args.2, n_seed, args.3, n_sens,
                )
            } else {
                fmi3GetDirectionalDerivative(
                    c, args.0, n_unknown, args.1, n_known, args.2, n_seed, args.3, n_sens,
                )
            }
        };

        let expect = illegal.unwrap_or_else(|| {
            if !counts {
                Expect::error("nSeed or nSensitivity does not match the (scalar) variables")
            } else if !basic {
                Expect::error("NULL array, unknown reference or non-finite seed")
            } else if !fits {
                Expect::error(
                    "a known that is no state or input with a derivative, or an unknown not linearized",
                )
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status == S::OK && out.iter().take(n_sens).any(|x| x.to_bits() == SENTINEL) {
            self.fail(&format!("{} did not write every sensitivity", f.name()));
        }
    }

    fn op_output_derivatives(&mut self, i: usize) {
        let illegal = self.gate(GetOutputDerivatives, i);
        let a = self.gen_vr_args(Some(Base::Real));
        let rng = &mut self.rng;
        let outputs: Vec<u32> = self
            .table
            .vars
            .iter()
            // The variables whose derivative the model knows: its states
            // (outputs or locals; 4.1 speaks of outputs, without a rule for others).
            .filter(|v| v.is_state)
            .map(|v| v.vr)
            .collect();
        let mut vrs = a.vrs.clone();
        if rng.chance(0.6) {
            vrs.iter_mut().for_each(|vr| *vr = rng.pick(&outputs));
        }
        let orders: Vec<i32> = vrs
            .iter()
            .map(|_| {
                if rng.chance(0.9) {
                    1
                } else {
                    rng.pick(&[0, 2, -1, 3])
                }
            })
            .collect();
        let mut values =
            vec![f64::from_bits(SENTINEL); if a.n_values > 16 { 0 } else { a.n_values.max(a.n) }];
        let orders_null = a.n > 0 && rng.chance(0.04);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3GetOutputDerivatives(i{}, n={} vr{}{vrs:?}, orders{}{orders:?}, values{}, nValues={})",
            self.insts[i].id,
            a.n,
            if a.vr_null { "=NULL" } else { "" },
            if orders_null { "=NULL" } else { "" },
            if a.values_null { "=NULL" } else { "" },
            a.n_values
        ));
        // SAFETY: each array is NULL or holds max(n, nValues) elements (huge: NULL).
        let status = unsafe {
            fmi3GetOutputDerivatives(
                c,
                if a.vr_null { null() } else { vrs.as_ptr() },
                a.n,
                if orders_null || a.vr_null {
                    null()
                } else {
                    orders.as_ptr()
                },
                if a.values_null {
                    null_mut()
                } else {
                    values.as_mut_ptr()
                },
                a.n_values,
            )
        };
        let fits = vrs
            .iter()
            .zip(&orders)
            .all(|(vr, &o)| outputs.contains(vr) && o == 1);
        let expect = illegal.unwrap_or_else(|| {
            if a.n_values != a.n {
                Expect::error("nValues != nValueReferences")
            } else if a.n > 0 && (a.vr_null || a.values_null || orders_null) {
                Expect::error("NULL array with n > 0")
            } else if !fits {
                Expect::error(
                    "not an output with a derivative, or an order other than 1 (maxOutputDerivativeOrder)",
                )
            } else {
                Expect::ok()
            }
        });
        self.check(GetOutputDerivatives, Some(i), status, &expect);
        if status == S::OK && values.iter().take(a.n).any(|x| x.to_bits() == SENTINEL) {
            self.fail("fmi3GetOutputDerivatives did not write every value");
        }
    }

    // ------------------------------------------------------------ Model Exchange

    fn op_update_discrete_states(&mut self, i: usize) {
        let illegal = self.gate(UpdateDiscreteStates, i);
        let null_k = if self.rng.chance(0.05) {
            self.rng.below(6)
        } else {
            6
        };
        let mut flags = [0xa5u8; 5];
        let mut next = f64::from_bits(SENTINEL);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3UpdateDiscreteStates(i{}, NULL at {null_k})",
            self.insts[i].id
        ));
        let p = flags.as_mut_ptr();
        // SAFETY: five flags and a float, one of them perhaps NULL.
        let status = unsafe {
            let ptr = |k: usize| if k == null_k { null_mut() } else { p.add(k) };
            fmi3UpdateDiscreteStates(
                c,
                ptr(0),
                ptr(1),
                ptr(2),
                ptr(3),
                ptr(4),
                if null_k == 5 { null_mut() } else { &mut next },
            )
        };
        let expect = illegal.unwrap_or_else(|| {
            if null_k < 6 {
                Expect::error("a NULL out-argument")
            } else {
                Expect::ok()
            }
        });
        self.check(UpdateDiscreteStates, Some(i), status, &expect);
        if status != S::OK {
            return;
        }
        if flags.iter().any(|&b| b > 1) {
            self.fail(&format!("fmi3UpdateDiscreteStates wrote flags {flags:?}"));
        }
        if flags[4] == 1 && !next.is_finite() {
            self.fail(&format!("fmi3UpdateDiscreteStates: nextEventTime {next:e}"));
        }
    }

    fn op_completed_integrator_step(&mut self, i: usize) {
        let illegal = self.gate(CompletedIntegratorStep, i);
        let null_k = if self.rng.chance(0.05) {
            self.rng.below(2)
        } else {
            2
        };
        let no_set = self.rng.pick(&[FMI3_TRUE, FMI3_FALSE]);
        let mut flags = [0xa5u8; 2];
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3CompletedIntegratorStep(i{}, {no_set}, NULL at {null_k})",
            self.insts[i].id
        ));
        let p = flags.as_mut_ptr();
        // SAFETY: two flags, one perhaps NULL.
        let status = unsafe {
            let ptr = |k: usize| if k == null_k { null_mut() } else { p.add(k) };
            fmi3CompletedIntegratorStep(c, no_set, ptr(0), ptr(1))
        };
        let expect = illegal.unwrap_or_else(|| {
            if null_k < 2 {
                Expect::error("a NULL out-argument")
            } else {
                Expect::ok()
            }
        });
        self.check(CompletedIntegratorStep, Some(i), status, &expect);
        if status == S::OK {
            if flags.iter().any(|&b| b > 1) {
                self.fail(&format!("fmi3CompletedIntegratorStep wrote flags {flags:?}"));
            }
            let m = &mut self.insts[i].m;
            m.completed = [m.completed[1], m.time];
        }
    }

    fn op_set_time(&mut self, i: usize) {
        let illegal = self.gate(SetTime, i);
        let m = &self.insts[i].m;
        let (t, earliest, start) = (m.time, m.earliest(), m.start);
        let scale = t.abs().max(1.0);
        let rng = &mut self.rng;
        let time = match rng.below(20) {
            0 => non_finite(rng),
            // Back: before an event or completed step, or before startTime.
            1 => earliest - rng.pick(&[1e-3, 1.0, 1e-9 * scale]),
            2 => start - rng.pick(&[1e-3, 1.0]),
            3 => rng.range(earliest.max(start), t.max(earliest)),
            // Jumps over many samples.
            4 => t + rng.pick(&[10.0, 1e3, 1e5]),
            _ => t + rng.range(0.0, 0.02),
        };
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3SetTime(i{}, {time:e}) [time {t:e}, earliest {earliest:e}]",
            self.insts[i].id
        ));
        // SAFETY: a live instance.
        let status = unsafe { fmi3SetTime(c, time) };
        let expect = illegal.unwrap_or_else(|| {
            if !time.is_finite() {
                Expect::refusal("time not finite", &["time"])
            } else if time < earliest {
                Expect::refusal(
                    "before startTime, the last fmi3EnterEventMode or the second last fmi3CompletedIntegratorStep",
                    &["time =", "is before"],
                )
            } else {
                Expect::ok()
            }
        });
        if expect.why.starts_with("before startTime") {
            self.reach("fmi3SetTime went back before an event or integrator step");
        }
        self.check(SetTime, Some(i), status, &expect);
        if status == S::OK {
            self.insts[i].m.time = time;
        }
    }

    fn op_set_continuous_states(&mut self, i: usize) {
        let illegal = self.gate(SetContinuousStates, i);
        let (x, n, is_null, finite) = gen_states(&mut self.rng);
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3SetContinuousStates(i{}, {}{x:?}, n={n})",
            self.insts[i].id,
            if is_null { "NULL " } else { "" }
        ));
        // SAFETY: NULL or `n` elements.
        let status = unsafe { fmi3SetContinuousStates(c, if is_null { null() } else { x.as_ptr() }, n) };
        let (zero, near_zero) = zero_quaternion(&x);
        let expect = illegal.unwrap_or_else(|| {
            if n != NX || is_null || !finite {
                Expect::error("wrong nContinuousStates, NULL, or a non-finite state")
            } else if zero {
                Expect::refusal("a zero quaternion", &["zero norm"])
            } else if near_zero {
                Expect::any(&[S::OK, S::Error], "a quaternion of norm about 1e-12")
            } else {
                Expect::ok()
            }
        });
        let refused_zero = expect.why == "a zero quaternion";
        self.check(SetContinuousStates, Some(i), status, &expect);
        if refused_zero {
            self.reach("fmi3SetContinuousStates refused a zero quaternion");
        }
    }

    fn op_me_get(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let want = if f == GetEventIndicators { NZ } else { NX };
        let rng = &mut self.rng;
        let (n, is_null) = match rng.below(14) {
            0 => (want + 1, false),
            1 => (want - 1, false),
            2 => (0, false),
            3 => (want, true),
            4 => (usize::MAX, true),
            _ => (want, false),
        };
        let mut out = vec![f64::from_bits(SENTINEL); n.min(want + 1)];
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {}n={n})",
            f.name(),
            self.insts[i].id,
            if is_null { "NULL, " } else { "" }
        ));
        let p = if is_null { null_mut() } else { out.as_mut_ptr() };
        // SAFETY: NULL or `n` elements.
        let status = unsafe {
            match f {
                GetContinuousStateDerivatives => fmi3GetContinuousStateDerivatives(c, p, n),
                GetEventIndicators => fmi3GetEventIndicators(c, p, n),
                GetContinuousStates => fmi3GetContinuousStates(c, p, n),
                _ => fmi3GetNominalsOfContinuousStates(c, p, n),
            }
        };
        let m = &self.insts[i].m;
        let expect = illegal.unwrap_or_else(|| {
            if n != want || is_null {
                Expect::error("the wrong size, or NULL")
            } else if m.st == St::Init && m.dirty {
                Expect::any(&[S::OK, S::Error], "initialization mode with changed parameters")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        if status == S::OK {
            if out.iter().take(n).any(|x| x.to_bits() == SENTINEL) {
                self.fail(&format!("{} did not write every element", f.name()));
            }
            if f == GetNominalsOfContinuousStates && out.iter().any(|&x| x.is_nan() || x <= 0.0) {
                self.fail(&format!(
                    "{} returned a nominal that is not > 0: {out:?}",
                    f.name()
                ));
            }
        }
    }

    fn op_me_count(&mut self, f: F, i: usize) {
        let illegal = self.gate(f, i);
        let null_out = self.rng.chance(0.05);
        let mut n = usize::MAX;
        let c = self.insts[i].c;
        self.begin(format!(
            "{}(i{}, {})",
            f.name(),
            self.insts[i].id,
            if null_out { "NULL" } else { "&n" }
        ));
        let p = if null_out {
            null_mut()
        } else {
            &mut n as *mut usize
        };
        // SAFETY: NULL or a valid size_t.
        let status = unsafe {
            if f == GetNumberOfContinuousStates {
                fmi3GetNumberOfContinuousStates(c, p)
            } else {
                fmi3GetNumberOfEventIndicators(c, p)
            }
        };
        let expect = illegal.unwrap_or_else(|| {
            if null_out {
                Expect::error("NULL out-argument")
            } else {
                Expect::ok()
            }
        });
        self.check(f, Some(i), status, &expect);
        let want = if f == GetNumberOfContinuousStates { NX } else { NZ };
        if status == S::OK && n != want {
            self.fail(&format!("{} returned {n}, not {want}", f.name()));
        }
    }

    // ------------------------------------------------------------ Co-Simulation

    fn op_do_step(&mut self, i: usize) {
        let illegal = self.gate(DoStep, i);
        let m = self.insts[i].m.clone();
        let t = m.time;
        let info = m.info();
        let rng = &mut self.rng;
        let scale = t.abs().max(1.0);
        let sign = rng.pick(&[-1.0, 1.0]);
        // The communication point: the FMU's time, far off, or not finite.
        let current = match rng.below(24) {
            0 => t + sign * scale * rng.pick(&[1e-6, 1e-3, 1.0, 1e3]),
            1 => rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            _ => t,
        };
        let current_ok = current == t;
        let beyond = |rng: &mut Rng| WORK_LIMIT * rng.pick(&[1.01, 2.0, 1e3, 1e12]) / info.work(1.0);
        let mut h = match rng.below(20) {
            0..=9 => rng.pick(&[1e-3, 1e-2, 5e-324, 1e-12, 0.1, 2.5e-3]),
            10..=12 => rng.range(1e-4, 0.05),
            13 => rng.range(0.05, 2.0),
            14 => rng.pick(&[0.0, -0.0, -1e-3, f64::NAN, f64::INFINITY, f64::NEG_INFINITY]),
            15 => rng.pick(&[1e308, f64::MAX, 1e100, 1e6]),
            16..=17 => beyond(rng),
            _ => match m.stop {
                Some(stop) if stop.is_finite() => {
                    (stop - t) * rng.pick(&[1.0, 1.5, 3.0]) + rng.pick(&[0.0, 1.0, 1e-3])
                }
                _ => 1e-3,
            },
        };
        let h_ok = |h: f64| h > 0.0 && h.is_finite();
        let too_long = |h: f64| info.work(h) > WORK_LIMIT * (1.0 + 1e-9);
        // Past stopTime: certainly (beyond the FMU's tolerance), not at all, or
        // within a tolerance (regenerated away).
        let stop_verdict = |h: f64| match m.stop {
            None => Some(true),
            Some(stop) => {
                let end = current + h;
                if end <= stop {
                    Some(true)
                } else if end - stop > 1e-6 * stop.abs().max(h).max(1.0) {
                    Some(false)
                } else {
                    None
                }
            }
        };
        if stop_verdict(h).is_none() {
            h = m.stop.unwrap() - current;
        }
        // Cost control: a step the FMU would carry out does at most COST_CAP work.
        let may_run = current_ok && h_ok(h) && stop_verdict(h) == Some(true);
        if may_run && !too_long(h) && info.work(h) > COST_CAP {
            h = if rng.chance(0.5) {
                rng.range(0.1, 1.0) * COST_CAP / info.work(1.0)
            } else {
                beyond(rng)
            };
        }
        if stop_verdict(h).is_none() {
            // Within the tolerance again: clearly past stopTime instead.
            h = 2.0 * (m.stop.unwrap() - current) + 1.0;
        }
        let (h_valid, stop_ok) = (h_ok(h), stop_verdict(h));
        let end = current + h;
        let resolution = info.unresolved_at(end);
        let no_set = rng.pick(&[FMI3_TRUE, FMI3_FALSE]);
        let null_k = if rng.chance(0.03) { rng.below(4) } else { 4 };
        let c = self.insts[i].c;
        self.begin(format!(
            "fmi3DoStep(i{}, {current:e}, {h:e}, {no_set}, NULL at {null_k}) [time {t:e}, stop {:?}, work {:e}]",
            self.insts[i].id,
            m.stop,
            info.work(h)
        ));
        let mut flags = [0xa5u8; 3];
        let mut last = f64::from_bits(SENTINEL);
        let p = flags.as_mut_ptr();
        // SAFETY: three flags and a float, one perhaps NULL.
        let status = unsafe {
            let ptr = |k: usize| if k == null_k { null_mut() } else { p.add(k) };
            fmi3DoStep(
                c,
                current,
                h,
                no_set,
                ptr(0),
                ptr(1),
                ptr(2),
                if null_k == 3 { null_mut() } else { &mut last },
            )
        };
        let legal = illegal.is_none();
        let expect = illegal.unwrap_or_else(|| {
            if null_k < 4 {
                Expect::error("a NULL out-argument")
            } else if !current_ok {
                Expect::refusal(
                    "currentCommunicationPoint is not the FMU's time",
                    &["currentCommunicationPoint"],
                )
            } else if !h_valid {
                Expect::refusal(
                    "communicationStepSize must be > 0 (and finite)",
                    &["communicationStepSize"],
                )
            } else if stop_ok == Some(false) {
                Expect::refusal("past stopTime", &["stopTime"])
            } else if too_long(h) {
                Expect::refusal(
                    "more than 1e8 sub-steps and samples",
                    &["use shorter communication steps"],
                )
            } else if resolution {
                Expect::refusal(
                    "a sample period below the resolution of the time",
                    &["below the resolution"],
                )
            } else {
                Expect::ok()
            }
        });
        let why = expect.why.clone();
        self.check(DoStep, Some(i), status, &expect);
        if legal && status == S::Error {
            match why.as_str() {
                "currentCommunicationPoint is not the FMU's time" => {
                    self.reach("fmi3DoStep refused a wrong communication point")
                }
                "past stopTime" => self.reach("fmi3DoStep refused a step past stopTime"),
                "more than 1e8 sub-steps and samples" => {
                    self.reach("fmi3DoStep refused a step of more than 1e8 sub-steps and samples")
                }
                _ => {}
            }
        }
        if status == S::OK {
            if flags.iter().any(|&b| b != 0) {
                self.fail(&format!(
                    "fmi3DoStep: eventHandlingNeeded, terminateSimulation, earlyReturn = {flags:?}"
                ));
            }
            if last.to_bits() != end.to_bits() {
                self.fail(&format!("fmi3DoStep: lastSuccessfulTime {last:e}, not {end:e}"));
            }
            let m = &mut self.insts[i].m;
            m.time = end;
            m.set_since_step = false;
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

/// The `FMI3_FUZZ_STRICT=...` part of a command that reproduces a run.
fn strict_env(strict: &str) -> String {
    if strict.is_empty() {
        String::new()
    } else {
        format!(" FMI3_FUZZ_STRICT={strict}")
    }
}

/// `FMI3_FUZZ_<name>`, else `FMI_FUZZ_<name>` (the FMI 2.0 driver's).
fn setting<T: std::str::FromStr>(name: &str) -> Option<T> {
    env(&format!("FMI3_FUZZ_{name}")).or_else(|| env(&format!("FMI_FUZZ_{name}")))
}

#[test]
fn fuzz_the_fmi3_c_boundary() {
    let seconds: f64 = setting("SECONDS").unwrap_or(30.0);
    let seed: u64 = setting("SEED").unwrap_or_else(clock_seed);
    let fixed_calls: Option<u64> = setting("CALLS");
    let strict: String = env("FMI3_FUZZ_STRICT").unwrap_or_default();
    let watchdog: f64 = setting("WATCHDOG").unwrap_or(30.0);
    println!(
        "fmi3_fuzz: seed {seed}, {} (reproduce: FMI3_FUZZ_SEED={seed}{} cargo test --test fmi3_fuzz -- --nocapture){}",
        match fixed_calls {
            Some(n) => format!("{n} calls"),
            None => format!("{seconds} s and at least {MIN_CALLS} calls"),
        },
        fixed_calls.map_or(String::new(), |n| format!(" FMI3_FUZZ_CALLS={n}")),
        if strict.is_empty() { String::new() } else { format!(", strict: {strict}") }
    );

    let watch = Arc::new(Watch::new(setting("TAIL").unwrap_or(TAIL)));
    let strict_for_dog = strict.clone();
    watch.spawn_watchdog("fmi3_fuzz", watchdog, move |calls| {
        format!(
            "seed {seed} (reproduce: FMI3_FUZZ_SEED={seed} FMI3_FUZZ_CALLS={calls}{})",
            strict_env(&strict_for_dog)
        )
    });

    let mut fuzz = Fuzz::new(seed, strict.clone(), Arc::clone(&watch));
    let plan = Plan::new(fixed_calls, seconds, MIN_CALLS, REPRO_CALLS);
    let (checkpoint, (calls, digest), elapsed) = plan.run(&mut fuzz);

    println!(
        "fmi3_fuzz: {calls} calls ({} probes) in {elapsed:.1} s: {:.0} calls/s, seed {seed}, digest {digest:016x}",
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
    let mut per_state: BTreeMap<(Kind, St), [u64; 3]> = BTreeMap::new();
    for (&(k, s, _), n) in &fuzz.pairs {
        let e = per_state.entry((k, s)).or_default();
        e[0] += n[1];
        e[1] += n[0];
        e[2] += 1;
    }
    for ((k, s), [legal, illegal, functions]) in &per_state {
        println!("  {k:?}/{s:?}: {legal} legal and {illegal} illegal calls, {functions} functions");
    }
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

    if let Some(survey) = &fuzz.survey {
        for (key, (count, tail)) in survey.borrow().iter() {
            println!("SURVEY x{count}: {key}\n{tail}");
        }
    }

    // Coverage: every function called, every one that can succeed did, every
    // reachable (interface, state) saw every function, every path reached.
    let short = format!("in {calls} calls (seed {seed})");
    let never_ok = [
        EnterConfigurationMode,
        ExitConfigurationMode,
        EvaluateDiscreteStates,
        EnterStepMode,
        ActivateModelPartition,
        GetNumberOfVariableDependencies,
        GetVariableDependencies,
        InstantiateScheduledExecution,
    ];
    for f in ALL {
        let s = fuzz.stats.get(&f).copied().unwrap_or_default();
        assert!(s.iter().sum::<u64>() > 0, "{} was never called {short}", f.name());
        assert!(
            never_ok.contains(&f) || s[0] > 0,
            "{} never returned fmi3OK {short}",
            f.name()
        );
    }
    let mut missing = BTreeSet::new();
    for kind in [Kind::Me, Kind::Cs] {
        for st in STATES.into_iter().filter(|&st| St::reachable(kind, st)) {
            for f in ALL.into_iter().filter(|f| !f.no_instance()) {
                if !fuzz.pairs.contains_key(&(kind, st, f)) {
                    missing.insert(format!("{kind:?}/{st:?}/{}", f.name()));
                }
            }
        }
    }
    assert!(missing.is_empty(), "never called {short}: {missing:?}");
    for path in PATHS {
        assert!(fuzz.reached.contains_key(path), "never reached: {path} {short}");
    }

    // Reproducibility: the same seed makes the same calls with the same statuses.
    plan.assert_repeats("fmi3_fuzz", seed, Fuzz::new(seed, strict, watch), checkpoint);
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
