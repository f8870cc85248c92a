//! Shared by the FMI 2.0 and FMI 3.0 fuzz drivers (`tests/fmi_fuzz.rs`,
//! `tests/fmi3_fuzz.rs`): what does not depend on the FMI version. The
//! random numbers and the values that break naive code, the variable table
//! as an importer sees it (read from the model's own table, the same for
//! both versions: the value references are the same), the cost model of a
//! step (the README's limits, enforced by the shared instance), the
//! watchdog's view of the call sequence, and the digest of a run.
//!
//! `tests/fmi_fuzz.rs` includes this file with `#[path]`; `tests/fmi3_fuzz.rs`
//! through `tests/fmi3_common/mod.rs`.

#![allow(dead_code)]

use std::collections::VecDeque;
use std::fmt::Write as _;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use hexacopter::simulator::Simulator;
use hexacopter::variables::{Access, BaseType, Causality, FmuModel, Slot, Variability};

// ---------------------------------------------------------------- limits

/// Cost control: the most RK4 sub-steps plus controller samples the generator
/// lets a call do that the FMU will carry out (keeps a call in the
/// milliseconds). Steps beyond `WORK_LIMIT` are generated freely: the FMU
/// refuses them without doing the work.
pub const COST_CAP: f64 = 2e4;
/// The README's limit: a step needing more RK4 sub-steps plus controller
/// samples than this is refused with an error ("use shorter communication
/// steps") and the instance goes to state Error.
pub const WORK_LIMIT: f64 = 1e8;
/// The README's limit: an airframe parameter above this magnitude is refused
/// at initialization.
pub const MAGNITUDE_LIMIT: f64 = 1e50;
/// The airframe parameters, to which `MAGNITUDE_LIMIT` applies.
pub const AIRFRAME: [&str; 16] = [
    "motor_time_constant_up",
    "motor_time_constant_down",
    "Cd_x",
    "Cd_y",
    "Cd_z",
    "rotor_drag_coefficient",
    "mass",
    "g",
    "arm_length",
    "C_T",
    "C_tau",
    "Jxx",
    "Jyy",
    "Jzz",
    "J_r",
    "motor_speed_max",
];
/// Number of continuous states and event indicators (Model Exchange).
pub const NX: usize = 19;
pub const NZ: usize = 1;
/// Written into out-buffers before a call, to see what the FMU wrote.
pub const SENTINEL: u64 = 0x7ff8_dead_beef_0001;

// ---------------------------------------------------------------- random numbers

/// SplitMix64: small, fast, reproducible.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
}

/// Values that break naive code.
pub const SPECIAL: [f64; 17] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e308,
    -1e308,
    5e-324,
    -5e-324,
    0.0,
    -0.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    1.0,
    -1.0,
    1e-300,
    1e300,
    -7.5,
];

pub fn any_f64(rng: &mut Rng) -> f64 {
    match rng.below(3) {
        0 => rng.pick(&SPECIAL),
        1 => rng.range(-1e3, 1e3),
        _ => {
            let sign = if rng.chance(0.5) { -1.0 } else { 1.0 };
            sign * 10f64.powf(rng.range(-320.0, 308.0))
        }
    }
}

pub fn finite_f64(rng: &mut Rng) -> f64 {
    loop {
        let x = any_f64(rng);
        if x.is_finite() {
            return x;
        }
    }
}

pub fn non_finite(rng: &mut Rng) -> f64 {
    rng.pick(&[f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN])
}

// ---------------------------------------------------------------- the variable table

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Base {
    Real,
    Integer,
    Boolean,
}

pub struct Var {
    pub name: String,
    pub vr: u32,
    pub base: Base,
    pub causality: Causality,
    pub tunable: bool,
    /// variability = "continuous".
    pub continuous: bool,
    /// An airframe parameter (`AIRFRAME`).
    pub airframe: bool,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub default: f64,
    /// A continuous-time state (some variable is declared its derivative).
    pub is_state: bool,
    /// An input that takes a first-order derivative.
    pub has_slope: bool,
    /// Seeds of a directional derivative may go on it (a state or a rotor command).
    pub known: bool,
    /// A directional derivative answers for it (a state, derivative or linearized output).
    pub unknown: bool,
}

impl Var {
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }
}

pub struct Table {
    pub vars: Vec<Var>,
}

impl Table {
    /// The table with FMI 2.0's value references, without the independent
    /// variable, which FMI 2.0 leaves implicit (its value reference is unknown there).
    pub fn new() -> Self {
        Self::numbered(|v| v.value_reference, false)
    }

    /// The table with FMI 3.0's value references (unique across types:
    /// Int32 from 1000, Boolean from 2000).
    pub fn fmi3() -> Self {
        Self::numbered(|v| v.fmi3_value_reference(), true)
    }

    fn numbered(vr: impl Fn(&hexacopter::variables::Variable<Simulator>) -> u32, independent: bool) -> Self {
        let model = Simulator::default();
        let raw = Simulator::variables();
        let derivative_of: Vec<&str> = raw.iter().filter_map(|v| v.derivative_of).collect();
        let vars = raw
            .iter()
            .filter(|v| independent || !v.independent)
            .map(|v| {
                let (base, default) = match v.access {
                    Access::Real { get, .. } => (Base::Real, get(&model)),
                    Access::Integer { get, .. } => (Base::Integer, f64::from(get(&model))),
                    Access::Boolean { get, .. } => (Base::Boolean, if get(&model) { 1.0 } else { 0.0 }),
                };
                assert_eq!(
                    matches!(v.base_type(), BaseType::Real),
                    base == Base::Real,
                    "base type of {}",
                    v.name
                );
                Var {
                    name: v.name.to_string(),
                    vr: vr(v),
                    base,
                    causality: v.causality,
                    tunable: v.variability == Variability::Tunable,
                    continuous: v.variability == Variability::Continuous,
                    airframe: v.causality == Causality::Parameter && AIRFRAME.contains(&v.name.as_ref()),
                    min: v.min,
                    max: v.max,
                    default,
                    is_state: derivative_of.contains(&v.name.as_ref()),
                    has_slope: v.set_slope.is_some(),
                    known: matches!(v.slot, Some(Slot::State(_) | Slot::Input(_))),
                    unknown: matches!(
                        v.slot,
                        Some(Slot::State(_) | Slot::Derivative(_) | Slot::Output(_))
                    ),
                }
            })
            .collect::<Vec<_>>();
        assert_eq!(vars.iter().filter(|v| v.is_state).count(), NX);
        assert_eq!(vars.iter().filter(|v| v.airframe).count(), AIRFRAME.len());
        Self { vars }
    }

    pub fn find(&self, base: Base, vr: u32) -> Option<usize> {
        self.vars.iter().position(|v| v.base == base && v.vr == vr)
    }

    pub fn index_of(&self, name: &str) -> usize {
        self.vars.iter().position(|v| v.name == name).unwrap()
    }

    pub fn of(&self, base: Base) -> Vec<usize> {
        (0..self.vars.len())
            .filter(|&i| self.vars[i].base == base)
            .collect()
    }

    /// A value reference of `base`: mostly a real one, else one that is not.
    pub fn vr(&self, rng: &mut Rng, base: Base, valid: bool) -> u32 {
        if valid {
            let all = self.of(base);
            return self.vars[rng.pick(&all)].vr;
        }
        loop {
            let vr = match rng.below(4) {
                0 => rng.pick(&[u32::MAX, 9999, 60, 99, 112, 222, 324, 1000]),
                1 => rng.next() as u32,
                2 => self.vars[rng.below(self.vars.len())].vr, // of another base type, perhaps
                _ => rng.below(400) as u32,
            };
            if self.find(base, vr).is_none() {
                return vr;
            }
        }
    }

    /// A value `var` accepts (finite, within min/max).
    pub fn valid_value(&self, rng: &mut Rng, var: &Var) -> f64 {
        let (lo, hi) = (var.min.unwrap_or(f64::MIN), var.max.unwrap_or(f64::MAX));
        match var.base {
            Base::Boolean => f64::from(rng.pick(&[0, 1, -1, 2, i32::MIN, i32::MAX])),
            Base::Integer => {
                let (lo, hi) = (lo.max(f64::from(i32::MIN)), hi.min(f64::from(i32::MAX)));
                (lo + rng.below((hi - lo) as usize + 1) as f64).round()
            }
            Base::Real => {
                let plausible = match var.name.as_str() {
                    // Rarely the largest double: a ramp on it overflows in fmi2DoStep.
                    n if n.starts_with("motor_speed_cmd") && rng.chance(0.03) => f64::MAX,
                    n if n.starts_with("motor_speed_cmd") => rng.range(0.0, 450.0),
                    "roll_ref" | "pitch_ref" => rng.range(-0.3, 0.3),
                    "yaw_ref" => rng.range(-1.0, 1.0),
                    "x_ref" | "y_ref" => rng.range(-10.0, 10.0),
                    "z_ref" => rng.range(0.0, 10.0),
                    "x0" | "y0" | "roll0" | "pitch0" | "yaw0" => rng.range(-0.5, 0.5),
                    "z0" => rng.range(0.0, 5.0),
                    // Around the magnitude limit (1e50 is accepted, above it refused);
                    // f64::MAX for arm_length and C_T once hung the allocation's SVD.
                    _ if var.airframe && rng.chance(0.02) => {
                        rng.pick(&[MAGNITUDE_LIMIT, 1.000_001e50, 1e51, 1e154, f64::MAX])
                    }
                    _ if var.default != 0.0 => var.default * rng.range(0.8, 1.25),
                    _ => rng.range(0.0, 1.0),
                };
                let x = match rng.below(10) {
                    0..=6 => plausible,
                    7 => rng.pick(&[lo, hi]),
                    _ => finite_f64(rng),
                };
                if x.is_finite() && x >= lo && x <= hi {
                    x
                } else if lo > f64::MIN && hi < f64::MAX {
                    rng.range(lo, hi)
                } else {
                    var.default
                }
            }
        }
    }

    /// A value `var` refuses, if there is one.
    pub fn invalid_value(&self, rng: &mut Rng, var: &Var) -> Option<f64> {
        match var.base {
            Base::Boolean => None,
            Base::Integer => {
                let mut candidates = vec![];
                if let Some(min) = var.min.filter(|&m| m > f64::from(i32::MIN)) {
                    candidates.extend([min - 1.0, f64::from(i32::MIN)]);
                }
                if let Some(max) = var.max.filter(|&m| m < f64::from(i32::MAX)) {
                    candidates.extend([max + 1.0, f64::from(i32::MAX)]);
                }
                (!candidates.is_empty()).then(|| rng.pick(&candidates))
            }
            Base::Real => Some(match (rng.below(3), var.min, var.max) {
                (0, Some(min), _) if min > f64::MIN => min - min.abs().max(1.0) * rng.range(1e-3, 10.0),
                (1, _, Some(max)) => max + max.abs().max(1.0) * rng.range(1e-3, 10.0),
                _ => non_finite(rng),
            }),
        }
    }
}

// ---------------------------------------------------------------- the cost of a step

/// What the model must know about the last initialization: the cost of a step.
#[derive(Clone, Copy, Debug)]
pub struct InitInfo {
    pub controlled: bool,
    /// Controller sample period (s).
    pub period: f64,
    /// RK4 sub-step (s).
    pub max_step: f64,
    /// Sample periods (s) of the IMU, GPS, barometer and magnetometer; 0: no
    /// clock of its own.
    pub sensor_periods: [f64; 4],
}

impl InitInfo {
    pub const WORST: Self = Self {
        controlled: true,
        period: 1e-5,
        max_step: 1e-6,
        sensor_periods: [1e-6, 0.0, 0.0, 0.0],
    };

    /// The periods of the sensors that have a clock (s).
    fn sensor_clocks(&self) -> impl Iterator<Item = f64> + '_ {
        self.sensor_periods.iter().copied().filter(|&p| p > 0.0)
    }

    /// The shortest period of the sample clocks that run (s).
    pub fn event_period(&self) -> f64 {
        let controller = if self.controlled {
            self.period
        } else {
            f64::INFINITY
        };
        self.sensor_clocks().fold(controller, f64::min)
    }

    /// Whether time events come (the controller's or the sensors' samples).
    pub fn sampled(&self) -> bool {
        self.controlled || self.sensor_clocks().next().is_some()
    }

    /// Whether a step ending at `end` is refused because a sample period is
    /// below the resolution of the time there.
    pub fn unresolved_at(&self, end: f64) -> bool {
        let unresolved = |period: f64| (end + period) - end <= 0.5 * period;
        (self.controlled && unresolved(self.period)) || self.sensor_clocks().any(unresolved)
    }

    /// The work of a step of `h` seconds as the README counts it: RK4
    /// sub-steps plus controller and sensor samples.
    pub fn work(&self, h: f64) -> f64 {
        let sensors: f64 = self.sensor_clocks().map(|period| h / period).sum();
        h / self.max_step + if self.controlled { h / self.period } else { 0.0 } + sensors
    }
}

// ---------------------------------------------------------------- watchdog

/// What the watchdog thread sees: the tail of the call sequence and the
/// start of the call under way.
pub struct Watch {
    pub tail: Mutex<VecDeque<String>>,
    /// Milliseconds since `epoch` at which the current call began; 0 if none.
    pub started_ms: AtomicU64,
    pub calls: AtomicU64,
    pub epoch: Instant,
    pub tail_len: usize,
}

impl Watch {
    /// Fails the run of `driver` when a call has not returned after
    /// `limit_s` seconds (a hang), with the last calls and `reproduce(n)`,
    /// how to repeat the run up to call n.
    pub fn spawn_watchdog(
        self: &Arc<Self>,
        driver: &'static str,
        limit_s: f64,
        reproduce: impl Fn(u64) -> String + Send + 'static,
    ) {
        let dog = Arc::clone(self);
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(250));
            let started = dog.started_ms.load(Ordering::Relaxed);
            let now = dog.epoch.elapsed().as_millis() as u64;
            if started != 0 && now.saturating_sub(started) as f64 > limit_s * 1e3 {
                let calls = dog.calls.load(Ordering::Relaxed);
                eprintln!(
                    "\n{driver} FAILED: call #{calls} has not returned after {limit_s} s (a hang)\n  {}\n  last calls:\n{}",
                    reproduce(calls),
                    dog.tail_text()
                );
                std::process::abort();
            }
        });
    }

    pub fn tail_text(&self) -> String {
        let tail = self.tail.lock().unwrap_or_else(|e| e.into_inner());
        tail.iter().fold(String::new(), |mut s, line| {
            let _ = writeln!(s, "    {line}");
            s
        })
    }
}

// ---------------------------------------------------------------- digest, environment

/// 64-bit FNV-1a (written here, not taken from the crate).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    fnv1a64_from(0xcbf2_9ce4_8422_2325, bytes)
}

/// FNV-1a of `bytes`, continuing from `hash`.
pub fn fnv1a64_from(hash: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(hash, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// FNV-1a of a call's description without the pointers in it ("0x..."),
/// which differ from run to run.
pub fn digest_text(mut hash: u64, text: &str) -> u64 {
    let bytes = text.as_bytes();
    let mut k = 0;
    while k < bytes.len() {
        hash = (hash ^ u64::from(bytes[k])).wrapping_mul(0x0000_0100_0000_01b3);
        if bytes[k] == b'0' && bytes.get(k + 1) == Some(&b'x') {
            k += 2;
            while k < bytes.len() && bytes[k].is_ascii_hexdigit() {
                k += 1;
            }
        } else {
            k += 1;
        }
    }
    hash
}

pub fn env<T: std::str::FromStr>(name: &str) -> Option<T> {
    std::env::var(name).ok().and_then(|v| v.trim().parse().ok())
}

/// A seed from the clock, for a run without `FMI_FUZZ_SEED`.
pub fn clock_seed() -> u64 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap_or_default();
    t.as_secs() ^ u64::from(t.subsec_nanos()) << 20
}

impl Table {
    /// The first airframe parameter above `MAGNITUDE_LIMIT` in magnitude among
    /// `values` (table order), if any, and whether the refusal's message is
    /// certain to say "exceeds 1e50" (not when a ground contact with z0 < 0 is
    /// refused first).
    pub fn too_large(&self, values: &[f64]) -> Option<(String, bool)> {
        let name = self
            .vars
            .iter()
            .zip(values)
            .find(|(v, x)| v.airframe && x.abs() > MAGNITUDE_LIMIT)
            .map(|(v, _)| v.name.clone())?;
        let ground = values[self.index_of("ground_contact")] != 0.0;
        let z0_first = ground && values[self.index_of("z0")] < 0.0;
        Some((name, !z0_first))
    }
}

impl InitInfo {
    /// What an initialization from `values` (table order) sets up.
    pub fn from_values(table: &Table, values: &[f64]) -> Self {
        Self {
            controlled: values[table.index_of("control_mode")] != 0.0,
            period: values[table.index_of("control_period")],
            max_step: values[table.index_of("integrator_max_step")],
            sensor_periods: ["imu_period", "gps_period", "baro_period", "mag_period"]
                .map(|name| values[table.index_of(name)]),
        }
    }
}

impl Watch {
    /// A watch of the last `tail_len` calls.
    pub fn new(tail_len: usize) -> Self {
        Self {
            tail: Mutex::new(VecDeque::with_capacity(tail_len)),
            started_ms: AtomicU64::new(0),
            calls: AtomicU64::new(0),
            epoch: Instant::now(),
            tail_len,
        }
    }
}

// ---------------------------------------------------------------- Model Exchange states

/// A continuous-state vector for `SetContinuousStates`: its length (NX,
/// NX +- 1, 0, huge), whether the pointer is NULL, whether every value is
/// finite. Around a plausible flight: position, velocity, the quaternion
/// (indices 6..10) now and then scaled around the refusal threshold (norm
/// 1e-12), to a denormal or so far that its norm overflows, or all zero.
pub fn gen_states(rng: &mut Rng) -> (Vec<f64>, usize, bool, bool) {
    let (n, is_null) = match rng.below(12) {
        0 => (NX - 1, false),
        1 => (NX + 1, false),
        2 => (0, true),
        3 => (NX, true),
        4 => (usize::MAX, true),
        _ => (NX, false),
    };
    let mut x: Vec<f64> = (0..n.min(NX + 1))
        .map(|k| match k {
            0..=2 => rng.range(-20.0, 20.0),
            3..=5 => rng.range(-5.0, 5.0),
            6 => rng.range(0.5, 1.0),
            7..=9 => rng.range(-0.3, 0.3),
            _ => rng.range(-2.0, 2.0),
        })
        .collect();
    let finite = match rng.below(9) {
        0 if !x.is_empty() => {
            let k = rng.below(x.len());
            x[k] = non_finite(rng);
            false
        }
        1 if !x.is_empty() => {
            let k = rng.below(x.len());
            x[k] = finite_f64(rng);
            true
        }
        2 => {
            x.iter_mut().for_each(|v| *v = 0.0);
            true
        }
        3 if x.len() >= 10 => {
            let scale = rng.pick(&[1e-14, 1e-13, 1e-11, 1e-6, 5e-324, 1e200]);
            x[6..10].iter_mut().for_each(|q| *q *= scale);
            true
        }
        _ => true,
    };
    (x, n, is_null, finite)
}

/// Whether the quaternion of a state vector is refused as of zero norm
/// (below 1e-12): certainly (`(true, _)`), or perhaps (`(_, true)`, near the
/// threshold). Its largest component decides, away from the threshold:
/// norm <= 2 max|q|.
pub fn zero_quaternion(x: &[f64]) -> (bool, bool) {
    let largest = if x.len() >= 10 {
        x[6..10].iter().fold(0.0f64, |m, q| m.max(q.abs()))
    } else {
        1.0
    };
    let zero = largest <= 0.5e-12;
    (zero, !zero && largest <= 1e-12)
}

// ---------------------------------------------------------------- the run

/// What the run loop needs of a driver.
pub trait Driver {
    /// Makes one call.
    fn step(&mut self);
    /// Calls made so far.
    fn calls(&self) -> u64;
    /// The digest of the calls and their statuses so far.
    fn digest(&self) -> u64;
    /// Frees every instance.
    fn teardown(&mut self);
}

/// How long a run goes: `fixed_calls` calls (CI: the same sequence however
/// fast the machine), or until `seconds` but at least `min_calls`; and after
/// how many calls its digest is kept for the reproducibility check.
pub struct Plan {
    pub fixed_calls: Option<u64>,
    pub seconds: f64,
    pub min_calls: u64,
    pub checkpoint_at: u64,
}

impl Plan {
    pub fn new(fixed_calls: Option<u64>, seconds: f64, min_calls: u64, repro_calls: u64) -> Self {
        let checkpoint_at = fixed_calls.map_or(repro_calls, |n| n.min(repro_calls));
        Self {
            fixed_calls,
            seconds,
            min_calls,
            checkpoint_at,
        }
    }

    /// Runs `fuzz` to the plan's end and tears it down; returns the
    /// (calls, digest) at the checkpoint, at the end, and the seconds taken.
    pub fn run(&self, fuzz: &mut impl Driver) -> ((u64, u64), (u64, u64), f64) {
        let mut checkpoint = (self.checkpoint_at == 0).then_some((0, fuzz.digest()));
        let start = Instant::now();
        let deadline = start + Duration::from_secs_f64(self.seconds);
        loop {
            let more = match self.fixed_calls {
                Some(n) => fuzz.calls() < n,
                None => fuzz.calls() < self.min_calls || Instant::now() < deadline,
            };
            if !more {
                break;
            }
            fuzz.step();
            if checkpoint.is_none() && fuzz.calls() >= self.checkpoint_at {
                checkpoint = Some((fuzz.calls(), fuzz.digest()));
            }
        }
        let end = (fuzz.calls(), fuzz.digest());
        fuzz.teardown();
        let checkpoint = checkpoint.expect("the run made at least the checkpoint's calls");
        (checkpoint, end, start.elapsed().as_secs_f64())
    }

    /// Reproducibility: a second driver from the same seed makes the same
    /// calls with the same statuses up to the checkpoint.
    pub fn assert_repeats(
        &self,
        driver: &str,
        seed: u64,
        mut again: impl Driver,
        (at, expected): (u64, u64),
    ) {
        while again.calls() < self.checkpoint_at {
            again.step();
        }
        let repeated = (again.calls(), again.digest());
        again.teardown();
        println!(
            "{driver}: digest {expected:016x} after {at} calls, {:016x} when repeated",
            repeated.1
        );
        assert_eq!(
            repeated,
            (at, expected),
            "seed {seed} did not repeat its first {at} calls and statuses (calls, digest)"
        );
    }
}
