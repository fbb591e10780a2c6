//! Call-sequence fuzzing of the packaged cdylib through its C ABI: proptest generates random
//! sequences of FMI calls on two instance slots, with random value references (known and
//! unknown), values (NaN, infinities, extremes, good and bad expressions, expressions past and
//! near the length, nesting and instruction limits, the `planner.timing` and `ff.method` values,
//! command schedules (`planner.schedule`, also with commands a millisecond apart), drive limits
//! `limits.*` from none to tight), step sizes (from 5e-324 s to 1e300 s), communication points,
//! FMU states, corrupted serialized states, NULL pointers and length 0. The second slot starts
//! as a Model Exchange instance and a third of the re-instantiated slots are: the Model
//! Exchange calls (time, states of the right and wrong lengths, non-finite values, Event and
//! Continuous-Time Mode, completed integrator steps) are made on them and on the Co-Simulation
//! ones.
//!
//! Checked after every call, against an oracle written here from the FMI 2.0 standard:
//! - the status is one of OK, Warning, Discard, Error (never Fatal, Pending or garbage), and the
//!   process is alive;
//! - every Error comes with a logged message of category logStatusError;
//! - calls the standard forbids return Error: NULL arrays with nvr > 0, unknown value
//!   references, NaN reals, setting an output, doStep outside stepComplete or with h <= 0,
//!   non-finite or at a wrong communication point, enter/exit initialization out of order,
//!   a truncated serialized state; a Model Exchange function on a Co-Simulation instance and
//!   a step on a Model Exchange one; a Model Exchange call out of its modes, with an array of
//!   the wrong length, a non-finite state or time, a time before the start, a NULL event info;
//! - every Real a successful getter returns is finite.
//!
//! Resealed bit-flipped bodies (valid checksum, corrupted payload) are generated too
//! (`FMU_FUZZ_RESEALED=0` turns them off).
//!
//! Size: about `FMU_FUZZ_CALLS` FMI calls in total (default 20,000, the `make test` run); the
//! generator is seeded with `FMU_FUZZ_SEED` (default 0, so a run is reproducible). The long run:
//! `FMU_FUZZ_CALLS=1000000 FMU_FUZZ_SEED=1 cargo test -p fmu-e2e --release --test call_fuzz -- --nocapture`.
//!
//! The FMI 3.0 Co-Simulation FMUs of both models get the same fuzz through their `fmi3Xxx`
//! functions, with the same pools and oracles in FMI 3.0 terms ([`fmi3`]; also `FMU_FUZZ_CALLS`
//! calls, half per FMU, so the long run makes about 10^6 FMI 2.0 and 10^6 FMI 3.0 calls), and
//! a Model Exchange run with a Model Exchange slot (until `FMU_FUZZ_ME_CALLS` calls on Model
//! Exchange instances, default 10,000).

use std::ffi::{c_int, CStr, CString};
use std::ptr::{null, null_mut};

use fmu_e2e::abi::*;
use fmu_e2e::{VarType, Variable};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

#[path = "call_fuzz/fmi3.rs"]
mod fmi3;

/// Calls in one generated sequence (at most; a few ops make two or three calls).
const OPS_PER_CASE: usize = 120;

fn total_calls() -> usize {
    std::env::var("FMU_FUZZ_CALLS")
        .ok()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("FMU_FUZZ_CALLS={s:?}: {e}"))
        })
        .unwrap_or(20_000)
}

/// The generator's seed: `FMU_FUZZ_SEED`, default 0 (so a run is reproducible).
fn seed() -> u64 {
    std::env::var("FMU_FUZZ_SEED")
        .ok()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("FMU_FUZZ_SEED={s:?}: {e}"))
        })
        .unwrap_or(0)
}

/// Whether to deserialize validly sealed envelopes around bit-flipped bodies (default; off with
/// `FMU_FUZZ_RESEALED=0`). A flipped bit in a serialized `model.elements` or `beam.L` once asked
/// the rebuild for gigabytes and aborted the process; the model now refuses more than
/// `MAX_DOFS` degrees of freedom (`c_abi.rs`, `huge_discretizations_are_refused_not_an_abort`).
fn resealed_bodies() -> bool {
    std::env::var("FMU_FUZZ_RESEALED").map_or(true, |v| v != "0")
}

/// One generated FMI call; selectors are resolved against the model description at run time.
#[derive(Debug, Clone)]
enum Op {
    Setup {
        start: u8,
        stop: u8,
    },
    EnterInit,
    ExitInit,
    Terminate,
    Reset,
    CancelStep,
    /// Free the slot and instantiate it again: Model Exchange when the selector is a
    /// multiple of 3.
    FreeAndInstantiate(u8),
    /// One Model Exchange call (`call` selects it, `val` its values, `n` its array length).
    Me {
        call: u8,
        val: u16,
        n: u8,
    },
    Set {
        ty: u8,
        vrs: Vec<u16>,
        vals: Vec<u16>,
        null_vr: bool,
        null_val: bool,
    },
    Get {
        ty: u8,
        vrs: Vec<u16>,
        null_vr: bool,
        null_val: bool,
    },
    DoStep {
        at: u8,
        h: u8,
    },
    /// `n` steps of 1 ms from the current communication point.
    Burst(u8),
    /// setupExperiment, enterInitializationMode, exitInitializationMode with the values set so far.
    Lifecycle,
    GetState,
    SetState(u8),
    FreeState(u8),
    Serialize(u8),
    Deserialize {
        blob: u8,
        mutation: u8,
        at: u16,
    },
    InputDerivative {
        order: i8,
        val: u16,
        null_order: bool,
    },
    OutputDerivative {
        vr: u16,
        order: i8,
    },
    Status {
        kind: u8,
    },
}

fn op() -> impl Strategy<Value = (bool, Op)> {
    let vrs = prop::collection::vec(any::<u16>(), 0..3);
    let op = prop_oneof![
        1 => (any::<u8>(), any::<u8>()).prop_map(|(start, stop)| Op::Setup { start, stop }),
        3 => Just(Op::EnterInit),
        3 => Just(Op::ExitInit),
        6 => any::<u8>().prop_map(|n| Op::Burst(n % 25 + 1)),
        3 => Just(Op::Lifecycle),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        1 => Just(Op::CancelStep),
        1 => any::<u8>().prop_map(Op::FreeAndInstantiate),
        14 => (any::<u8>(), any::<u16>(), any::<u8>()).prop_map(|(call, val, n)| Op::Me { call, val, n }),
        12 => (0u8..4, vrs.clone(), prop::collection::vec(any::<u16>(), 3), prop::bool::weighted(0.05), prop::bool::weighted(0.05))
            .prop_map(|(ty, vrs, vals, null_vr, null_val)| Op::Set { ty, vrs, vals, null_vr, null_val }),
        8 => (0u8..4, vrs, prop::bool::weighted(0.05), prop::bool::weighted(0.05))
            .prop_map(|(ty, vrs, null_vr, null_val)| Op::Get { ty, vrs, null_vr, null_val }),
        14 => (any::<u8>(), any::<u8>()).prop_map(|(at, h)| Op::DoStep { at, h }),
        2 => Just(Op::GetState),
        2 => any::<u8>().prop_map(Op::SetState),
        1 => any::<u8>().prop_map(Op::FreeState),
        2 => any::<u8>().prop_map(Op::Serialize),
        3 => (any::<u8>(), any::<u8>(), any::<u16>())
            .prop_map(|(blob, mutation, at)| Op::Deserialize { blob, mutation, at }),
        2 => (-1i8..4, any::<u16>(), prop::bool::weighted(0.05))
            .prop_map(|(order, val, null_order)| Op::InputDerivative { order, val, null_order }),
        2 => (any::<u16>(), -1i8..4).prop_map(|(vr, order)| Op::OutputDerivative { vr, order }),
        1 => any::<u8>().prop_map(|kind| Op::Status { kind }),
    ];
    (any::<bool>(), op)
}

const REALS: [f64; 22] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    -1.0,
    1e-300,
    0.01,
    0.1,
    0.25,
    0.3,
    0.5,
    1.0,
    1.5,
    1.95,
    5.0,
    1e4,
    1e200,
    1e300,
    -1e300,
    // The travel limits' "unbounded" ends.
    -1e301,
    1e301,
];

/// Integer pools per variable; `model.elements` and `model.degree` stay small here because
/// tens of thousands of elements make the build allocate gigabytes (reported separately).
fn integer_pool(name: &str) -> &'static [i32] {
    match name {
        "model.elements" => &[-1, 0, 1, 2, 4, 8],
        "model.degree" => &[-1, 0, 2, 3, 8, 32, 81],
        "model.modes" => &[-1, 0, 1, 4, 16, 1000, i32::MAX],
        "planner.N" => &[-1, 0, 1, 10, 40, 41, i32::MIN],
        _ => &[i32::MIN, -1, 0, 1, 7, i32::MAX],
    }
}

const FIXED_STRINGS: [&str; 28] = [
    "0.11*(1+3*x)",
    "0.29*(1+3*x)",
    "0.11*(1+3*",
    "",
    "x/0",
    "sqrt(-1)",
    "exp(1000)",
    "%s%n%p",
    "fem",
    "fd",
    "0.3",
    "1 + 10*t^2*exp(-2*t)",
    "0.5*sin(t)",
    "1e308*10",
    "0.2 + x",
    "((((((((((((((((((((x))))))))))))))))))))",
    "minimal",
    "fixed",
    "fastest",
    "sqrt(1-t)",
    "cos(1000*x) + 0.9999",
    "zv",
    "zvd",
    "ei",
    "rigid",
    "flatness",
    "1:0.2; 2:-0.1; 6:0.15",
    "0.001:0.1; 0.002:0.2; 0.003:0",
];

/// The string pool: [`FIXED_STRINGS`] and hostile expressions past and near the documented
/// limits (length 4096, nesting 64, 1024 instructions): deep parentheses, chains of unary
/// minus, `^`, `+`, nested calls.
fn strings() -> &'static [String] {
    static CELL: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    CELL.get_or_init(|| {
        let nested = |n: usize, inner: &str| format!("{}{inner}{}", "(".repeat(n), ")".repeat(n));
        let mut v: Vec<String> = FIXED_STRINGS.iter().map(|s| s.to_string()).collect();
        v.extend([
            nested(10_000, "x"),
            nested(2_000, "0.3"),
            nested(60, "0.11*(1+3*x)"),
            format!("{}1", "-".repeat(100_000)),
            format!("{}0.29", "-".repeat(4_000)),
            format!("t{}", "^t".repeat(1_500)),
            format!("{}t", "t+".repeat(1_500)),
            format!("0.3{}", "+0*t".repeat(300)),
            format!("{}x{}", "sin(".repeat(800), ")".repeat(800)),
        ]);
        v
    })
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Init,
    Step,
    Terminated,
    /// Model Exchange: Event Mode.
    Event,
    /// Model Exchange: Continuous-Time Mode.
    Continuous,
    /// After a refused or failed call whose effect the oracle does not model.
    Unknown,
}

struct Slot<'a> {
    inst: Instance<'a>,
    /// A Model Exchange instance.
    me: bool,
    phase: Phase,
    /// The communication point the instance is at, as far as the oracle knows.
    time: f64,
    /// The start time of the experiment (NaN: not known to the oracle).
    start: f64,
    stop: Option<f64>,
    /// States taken, with the time and start time they were taken at (NaN: not known).
    states: Vec<(FmuState, f64, f64)>,
}

struct Harness<'a> {
    fmu: &'a Fmu,
    vars: Vec<Variable>,
    slots: [Slot<'a>; 2],
    blobs: Vec<Vec<u8>>,
    calls: usize,
    stats: Stats,
}

/// What a run exercised (printed, and checked so the fuzz cannot silently degrade into
/// sequences that are all refused).
#[derive(Debug, Default, Clone, Copy)]
struct Stats {
    ok: usize,
    errors: usize,
    steps_ok: usize,
    inits_ok: usize,
    deserialized_ok: usize,
    discarded: usize,
    mutated_refused: usize,
    /// Successful Model Exchange calls.
    me_ok: usize,
    /// Calls on Model Exchange instances (every function).
    me_calls: usize,
    /// Calls of the Model Exchange functions (on either kind of instance).
    me_fn_calls: usize,
}

impl Stats {
    fn add(&mut self, o: &Stats) {
        self.ok += o.ok;
        self.errors += o.errors;
        self.steps_ok += o.steps_ok;
        self.inits_ok += o.inits_ok;
        self.deserialized_ok += o.deserialized_ok;
        self.discarded += o.discarded;
        self.mutated_refused += o.mutated_refused;
        self.me_ok += o.me_ok;
        self.me_calls += o.me_calls;
        self.me_fn_calls += o.me_fn_calls;
    }
}

fn new_slot(fmu: &Fmu, me: bool) -> Slot<'_> {
    Slot {
        inst: fmu.instantiate_as(if me { MODEL_EXCHANGE } else { CO_SIMULATION }),
        me,
        phase: Phase::Instantiated,
        time: 0.0,
        start: 0.0,
        stop: None,
        states: Vec::new(),
    }
}

impl<'a> Harness<'a> {
    fn new(fmu: &'a Fmu) -> Self {
        Harness {
            fmu,
            vars: fmu.description.variables.clone(),
            slots: [new_slot(fmu, false), new_slot(fmu, true)],
            blobs: Vec::new(),
            calls: 0,
            stats: Stats::default(),
        }
    }

    /// A value reference: mostly a known one, sometimes unknown.
    fn vr(&self, sel: u16) -> (u32, Option<&Variable>) {
        let n = self.vars.len();
        match sel as usize % (n + 3) {
            i if i < n => (self.vars[i].value_reference, Some(&self.vars[i])),
            i if i == n => (9999, None),
            i if i == n + 1 => (u32::MAX, None),
            _ => (
                1 + self
                    .vars
                    .iter()
                    .map(|v| v.value_reference)
                    .max()
                    .unwrap_or(0),
                None,
            ),
        }
    }

    /// Checks a status against the oracle: valid code, error logged, `must_fail` honoured.
    fn check(
        &mut self,
        s: usize,
        status: c_int,
        before: usize,
        must_fail: Option<&str>,
        what: &str,
    ) {
        self.calls += 1;
        self.stats.me_calls += usize::from(self.slots[s].me);
        match status {
            OK => self.stats.ok += 1,
            ERROR => self.stats.errors += 1,
            _ => {}
        }
        assert!(
            matches!(status, OK | WARNING | DISCARD | ERROR),
            "{what}: status {status}"
        );
        let inst = &self.slots[s].inst;
        if status == ERROR {
            let log = inst.log.lock().unwrap();
            assert!(
                log.len() > before
                    && log[before..]
                        .iter()
                        .any(|(st, cat, _)| *st == ERROR && cat == "logStatusError"),
                "{what}: fmi2Error without a logged error message"
            );
        }
        if let Some(why) = must_fail {
            assert_eq!(status, ERROR, "{what}: must be refused ({why})");
        }
    }

    fn run(&mut self, ops: &[(bool, Op)]) {
        for (second, op) in ops {
            self.apply(usize::from(*second), op);
        }
        for s in 0..2 {
            let slot = &mut self.slots[s];
            for (st, _, _) in std::mem::take(&mut slot.states) {
                assert_eq!(slot.inst.free_state(st), OK);
            }
        }
    }

    fn apply(&mut self, s: usize, op: &Op) {
        let fmu = self.fmu;
        let before = self.slots[s].inst.log_len();
        let c = self.slots[s].inst.c;
        let phase = self.slots[s].phase;
        let known = phase != Phase::Unknown;
        // SAFETY (all calls below): `c` is a live instance of this FMU; every array passed is
        // valid for the length passed, or NULL where the test probes the layer's checks.
        unsafe {
            match op {
                Op::Setup { start, stop } => {
                    let start = [0.0, 0.0, 1.0, -1.0, f64::NAN][*start as usize % 5];
                    let stop = [None, Some(4.0), Some(0.5), Some(start - 1.0)][*stop as usize % 4];
                    let st = fmu.f::<Setup>("fmi2SetupExperiment")(
                        c,
                        0,
                        0.0,
                        start,
                        c_int::from(stop.is_some()),
                        stop.unwrap_or(0.0),
                    );
                    let must = (known && phase != Phase::Instantiated)
                        .then_some("only in the instantiated state");
                    self.check(s, st, before, must, "fmi2SetupExperiment");
                    if st == OK {
                        self.slots[s].time = start;
                        self.slots[s].start = start;
                        self.slots[s].stop = stop;
                    }
                }
                Op::EnterInit => {
                    let st = self.slots[s].inst.call0("fmi2EnterInitializationMode");
                    let must = (known && phase != Phase::Instantiated).then_some("out of order");
                    self.check(s, st, before, must, "fmi2EnterInitializationMode");
                    if st == OK {
                        self.slots[s].phase = Phase::Init;
                    }
                }
                Op::ExitInit => {
                    let st = self.slots[s].inst.call0("fmi2ExitInitializationMode");
                    let must = (known && phase != Phase::Init).then_some("out of order");
                    self.check(s, st, before, must, "fmi2ExitInitializationMode");
                    self.stats.inits_ok += usize::from(st == OK);
                    let me = self.slots[s].me;
                    self.slots[s].phase = match st {
                        OK if me => Phase::Event,
                        OK => Phase::Step,
                        _ if phase == Phase::Init => Phase::Unknown,
                        _ => phase,
                    };
                }
                Op::Terminate => {
                    let st = self.slots[s].inst.call0("fmi2Terminate");
                    self.check(s, st, before, None, "fmi2Terminate");
                    if st == OK {
                        self.slots[s].phase = Phase::Terminated;
                    }
                }
                Op::Reset => {
                    let st = self.slots[s].inst.call0("fmi2Reset");
                    self.check(s, st, before, None, "fmi2Reset");
                    if st == OK {
                        let slot = &mut self.slots[s];
                        slot.phase = Phase::Instantiated;
                        slot.time = 0.0;
                        slot.start = 0.0;
                        slot.stop = None;
                    }
                }
                Op::CancelStep => {
                    let st = self.slots[s].inst.call0("fmi2CancelStep");
                    // doStep is synchronous: there is never a pending step to cancel.
                    self.check(
                        s,
                        st,
                        before,
                        Some("no asynchronous step"),
                        "fmi2CancelStep",
                    );
                }
                Op::FreeAndInstantiate(kind) => {
                    let slot = &mut self.slots[s];
                    for (st, _, _) in std::mem::take(&mut slot.states) {
                        assert_eq!(slot.inst.free_state(st), OK);
                    }
                    self.slots[s] = new_slot(fmu, kind % 3 == 0);
                    self.calls += 2;
                }
                Op::Me { call, val, n } => self.model_exchange(s, *call, *val, *n, before),
                Op::Set {
                    ty,
                    vrs,
                    vals,
                    null_vr,
                    null_val,
                } => self.set(s, *ty, vrs, vals, *null_vr, *null_val, before),
                Op::Get {
                    ty,
                    vrs,
                    null_vr,
                    null_val,
                } => self.get(s, *ty, vrs, *null_vr, *null_val, before),
                Op::DoStep { at, h } => {
                    let slot = &self.slots[s];
                    let t = match at % 8 {
                        0 => slot.time + 0.5,
                        1 => f64::NAN,
                        _ => slot.time,
                    };
                    let hs = [
                        1e-3,
                        1e-3,
                        1e-3,
                        1e-4,
                        0.05,
                        0.3,
                        1e-12,
                        1e-120,
                        5e-324,
                        0.8,
                        10.0,
                        1e4,
                        1e300,
                        0.0,
                        -1e-3,
                        f64::NAN,
                        f64::INFINITY,
                    ];
                    let hv = hs[*h as usize % hs.len()];
                    let st = fmu.f::<DoStep>("fmi2DoStep")(c, t, hv, 1);
                    let must = if slot.me {
                        Some("a Model Exchange instance does not step")
                    } else if !(hv > 0.0 && hv.is_finite()) {
                        Some("h must be finite and > 0")
                    } else if !t.is_finite() {
                        Some("non-finite communication point")
                    } else if known && phase != Phase::Step {
                        Some("only in stepComplete")
                    } else if known && (t - slot.time).abs() > 1e-6 {
                        Some("wrong communication point")
                    } else {
                        None
                    };
                    self.check(s, st, before, must, "fmi2DoStep");
                    self.stats.steps_ok += usize::from(st == OK);
                    self.stats.discarded += usize::from(st == DISCARD);
                    let slot = &mut self.slots[s];
                    if st == OK {
                        slot.phase = Phase::Step;
                        slot.time = t + hv;
                    } else if must.is_none() {
                        // A legal-looking step refused (stop time) or failed (model error).
                        if !slot.stop.is_some_and(|stop| t + hv > stop) {
                            slot.phase = Phase::Unknown;
                        }
                    }
                }
                Op::Burst(n) => {
                    for _ in 0..*n {
                        self.apply(s, &Op::DoStep { at: 2, h: 0 });
                    }
                }
                Op::Lifecycle => {
                    self.apply(s, &Op::Setup { start: 0, stop: 0 });
                    self.apply(s, &Op::EnterInit);
                    self.apply(s, &Op::ExitInit);
                }
                Op::GetState => {
                    let (st, state) = self.slots[s].inst.get_state();
                    self.check(s, st, before, None, "fmi2GetFMUstate");
                    if st == OK {
                        assert!(!state.is_null());
                        let (t, start) = (self.slots[s].time, self.slots[s].start);
                        self.slots[s].states.push((state, t, start));
                    }
                }
                Op::SetState(i) => {
                    // A state of either slot: states belong to the FMU, not the instance.
                    let other = &self.slots[usize::from(i % 2 == 1) ^ s];
                    let Some(&(state, t, start)) = other
                        .states
                        .get(*i as usize / 2 % other.states.len().max(1))
                    else {
                        return;
                    };
                    let st = self.slots[s].inst.set_state(state);
                    self.check(s, st, before, None, "fmi2SetFMUstate");
                    if st == OK {
                        let slot = &mut self.slots[s];
                        slot.phase = Phase::Unknown;
                        slot.time = t;
                        slot.start = start;
                    }
                }
                Op::FreeState(i) => {
                    let slot = &mut self.slots[s];
                    if slot.states.is_empty() {
                        let mut n: FmuState = null_mut();
                        let st = fmu.f::<GetState>("fmi2FreeFMUstate")(c, &mut n);
                        self.check(s, st, before, None, "fmi2FreeFMUstate(NULL)");
                        return;
                    }
                    let k = *i as usize % slot.states.len();
                    let (state, _, _) = slot.states.swap_remove(k);
                    let st = slot.inst.free_state(state);
                    assert_eq!(st, OK, "fmi2FreeFMUstate");
                    self.calls += 1;
                }
                Op::Serialize(i) => {
                    let slot = &self.slots[s];
                    let Some(&(state, _, _)) =
                        slot.states.get(*i as usize % slot.states.len().max(1))
                    else {
                        return;
                    };
                    let blob = slot.inst.serialize(state);
                    self.calls += 2;
                    if self.blobs.len() < 8 {
                        self.blobs.push(blob);
                    } else {
                        let k = *i as usize % 8;
                        self.blobs[k] = blob;
                    }
                }
                Op::Deserialize { blob, mutation, at } => {
                    self.deserialize(s, *blob, *mutation, *at, before)
                }
                Op::InputDerivative {
                    order,
                    val,
                    null_order,
                } => {
                    let vr = fmu.vr("cart.acceleration");
                    let v = REALS[*val as usize % REALS.len()];
                    let o = c_int::from(*order);
                    let st = fmu.f::<InDerivs>("fmi2SetRealInputDerivatives")(
                        c,
                        &vr,
                        1,
                        if *null_order { null() } else { &o },
                        &v,
                    );
                    let must = if *null_order {
                        Some("NULL order array")
                    } else if v.is_nan() {
                        Some("NaN")
                    } else if !(1..=2).contains(&o) {
                        Some("order outside 1..=maxInputDerivativeOrder")
                    } else {
                        None
                    };
                    self.check(s, st, before, must, "fmi2SetRealInputDerivatives");
                }
                Op::OutputDerivative { vr, order } => {
                    let (vr, var) = self.vr(*vr);
                    let o = c_int::from(*order);
                    let mut out = f64::NAN;
                    let st =
                        fmu.f::<OutDerivs>("fmi2GetRealOutputDerivatives")(c, &vr, 1, &o, &mut out);
                    let must = if var.is_none() {
                        Some("unknown value reference")
                    } else if !(1..=2).contains(&o) {
                        Some("order outside 1..=maxOutputDerivativeOrder")
                    } else {
                        None
                    };
                    self.check(s, st, before, must, "fmi2GetRealOutputDerivatives");
                    if st == OK {
                        assert!(out.is_finite(), "output derivative of {vr}: {out}");
                    }
                }
                Op::Status { kind } => {
                    let k = c_int::from(*kind % 6) - 1;
                    let mut r = f64::NAN;
                    let st = fmu.f::<RealStatus>("fmi2GetRealStatus")(c, k, &mut r);
                    self.check(s, st, before, None, "fmi2GetRealStatus");
                    // Not an fmi2StatusKind, or not a Real one: Discard (information not
                    // available, as the standard words it) or Error, never OK.
                    if k != LAST_SUCCESSFUL_TIME {
                        assert_ne!(st, OK, "fmi2GetRealStatus({k})");
                    } else if st == OK {
                        assert!(r.is_finite(), "lastSuccessfulTime {r}");
                    }
                }
            }
        }
    }

    /// One Model Exchange call on slot `s`, checked against the Model Exchange state table
    /// (FMI 2.0 standard, section 3.2.3) and the argument rules.
    fn model_exchange(&mut self, s: usize, call: u8, val: u16, n: u8, before: usize) {
        /// The beam's continuous states (2 x 32 modes).
        const NX: usize = 64;
        type SetTime = unsafe extern "C" fn(Component, f64) -> c_int;
        type Array = unsafe extern "C" fn(Component, *mut f64, usize) -> c_int;
        type SetArray = unsafe extern "C" fn(Component, *const f64, usize) -> c_int;
        type NewDiscrete = unsafe extern "C" fn(Component, *mut [f64; 4]) -> c_int;
        type Completed = unsafe extern "C" fn(Component, c_int, *mut c_int, *mut c_int) -> c_int;
        use Phase::*;
        let fmu = self.fmu;
        let slot = &self.slots[s];
        let (c, phase, me, time) = (slot.inst.c, slot.phase, slot.me, slot.time);
        let known = phase != Unknown;
        let in_phase = |allowed: &[Phase]| !known || allowed.contains(&phase);
        let v = REALS[val as usize % REALS.len()];
        let len = [NX, NX, NX, NX, NX, NX - 1, 0, NX + 1][n as usize % 8];
        let mut buf = vec![0.0; NX + 1];
        let mut why: Option<&str> = None;
        let mut note = |cond: bool, reason: &'static str| {
            if cond && why.is_none() {
                why = Some(reason);
            }
        };
        note(!me, "a Model Exchange function on a Co-Simulation instance");
        let mut next = None;
        // SAFETY: a live instance; every array is valid for the length passed (buf holds
        // NX + 1 values), or NULL where the layer's checks are probed.
        let (st, what) = unsafe {
            match call % 10 {
                0 => {
                    let t = [time, time + 1e-3, time + 0.37, f64::NAN, -1.0, v][val as usize % 6];
                    note(
                        !in_phase(&[Event, Continuous]),
                        "fmi2SetTime out of its modes",
                    );
                    note(!t.is_finite(), "non-finite time");
                    let start = self.slots[s].start;
                    note(
                        t < start - 1e-9 * (1.0 + start.abs()),
                        "a time before the start time",
                    );
                    let st = fmu.f::<SetTime>("fmi2SetTime")(c, t);
                    if st == OK {
                        self.slots[s].time = t;
                    }
                    (st, "fmi2SetTime")
                }
                1 => {
                    buf.fill(0.0);
                    buf[val as usize % NX] = v;
                    note(
                        !in_phase(&[Continuous]),
                        "fmi2SetContinuousStates out of CT mode",
                    );
                    note(len != NX, "wrong number of states");
                    note(!v.is_finite() && len == NX, "non-finite state");
                    let p = if n % 17 == 16 { null() } else { buf.as_ptr() };
                    note(p.is_null(), "NULL states");
                    (
                        fmu.f::<SetArray>("fmi2SetContinuousStates")(c, p, len),
                        "fmi2SetContinuousStates",
                    )
                }
                k @ 2..=4 => {
                    let (name, allowed): (&str, &[Phase]) = match k {
                        2 => ("fmi2GetDerivatives", &[Event, Continuous, Terminated]),
                        3 => (
                            "fmi2GetContinuousStates",
                            &[Init, Event, Continuous, Terminated],
                        ),
                        _ => (
                            "fmi2GetNominalsOfContinuousStates",
                            &[Instantiated, Event, Continuous, Terminated],
                        ),
                    };
                    note(!in_phase(allowed), "a getter out of its modes");
                    note(len != NX, "wrong number of states");
                    let st = fmu.f::<Array>(name)(c, buf.as_mut_ptr(), len);
                    if st == OK {
                        assert!(buf[..len].iter().all(|x| x.is_finite()), "{name}: {buf:?}");
                    }
                    (st, name)
                }
                5 => {
                    note(
                        !in_phase(&[Event, Continuous]),
                        "fmi2EnterEventMode out of its modes",
                    );
                    next = Some(Event);
                    (fmu.f::<C0>("fmi2EnterEventMode")(c), "fmi2EnterEventMode")
                }
                6 => {
                    note(
                        !in_phase(&[Event]),
                        "fmi2NewDiscreteStates out of Event Mode",
                    );
                    let mut info = [0.0f64; 4];
                    let p: *mut [f64; 4] = if n % 5 == 4 { null_mut() } else { &mut info };
                    note(p.is_null(), "NULL event info");
                    (
                        fmu.f::<NewDiscrete>("fmi2NewDiscreteStates")(c, p),
                        "fmi2NewDiscreteStates",
                    )
                }
                7 => {
                    note(
                        !in_phase(&[Event]),
                        "fmi2EnterContinuousTimeMode out of Event Mode",
                    );
                    next = Some(Continuous);
                    (
                        fmu.f::<C0>("fmi2EnterContinuousTimeMode")(c),
                        "fmi2EnterContinuousTimeMode",
                    )
                }
                8 => {
                    note(
                        !in_phase(&[Continuous]),
                        "fmi2CompletedIntegratorStep out of CT mode",
                    );
                    let (mut enter, mut stop) = (7, 7);
                    let st = fmu.f::<Completed>("fmi2CompletedIntegratorStep")(
                        c, 1, &mut enter, &mut stop,
                    );
                    if st == OK {
                        assert_eq!((enter, stop), (0, 0));
                    }
                    (st, "fmi2CompletedIntegratorStep")
                }
                _ => {
                    let ni = n as usize % 2;
                    note(
                        !in_phase(&[Init, Event, Continuous, Terminated]),
                        "out of its modes",
                    );
                    note(ni != 0, "the model has no event indicators");
                    (
                        fmu.f::<Array>("fmi2GetEventIndicators")(c, buf.as_mut_ptr(), ni),
                        "fmi2GetEventIndicators",
                    )
                }
            }
        };
        self.check(s, st, before, why, what);
        self.stats.me_ok += usize::from(st == OK);
        self.stats.me_fn_calls += 1;
        if st == OK {
            if let Some(p) = next {
                self.slots[s].phase = p;
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn set(
        &mut self,
        s: usize,
        ty: u8,
        sels: &[u16],
        vals: &[u16],
        null_vr: bool,
        null_val: bool,
        before: usize,
    ) {
        let fmu = self.fmu;
        let c = self.slots[s].inst.c;
        let phase = self.slots[s].phase;
        let resolved: Vec<(u32, Option<Variable>)> = sels
            .iter()
            .map(|&x| {
                let (v, var) = self.vr(x);
                (v, var.cloned())
            })
            .collect();
        let vrs: Vec<u32> = resolved.iter().map(|r| r.0).collect();
        let n = vrs.len();
        let vp = if null_vr { null() } else { vrs.as_ptr() };
        let mut why = None;
        if n > 0 && (null_vr || null_val) {
            why = Some("NULL array with nvr > 0");
        }
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][ty as usize];
        for (k, (_, var)) in resolved.iter().enumerate() {
            match var {
                None => why = why.or(Some("unknown value reference")),
                Some(v) if v.ty != ty => why = why.or(Some("wrong type")),
                Some(v) if v.causality == "output" || v.causality == "calculatedParameter" => {
                    why = why.or(Some("outputs cannot be set"))
                }
                Some(v)
                    if v.causality == "parameter"
                        && v.variability == "fixed"
                        && matches!(phase, Phase::Step | Phase::Event | Phase::Continuous) =>
                {
                    why = why.or(Some("fixed parameter after initialization"))
                }
                Some(_)
                    if ty == VarType::Real && REALS[vals[k] as usize % REALS.len()].is_nan() =>
                {
                    why = why.or(Some("NaN"))
                }
                Some(_) => {}
            }
        }
        // SAFETY: arrays of `n` elements or NULL.
        let st = unsafe {
            match ty {
                VarType::Real => {
                    let v: Vec<f64> = (0..n)
                        .map(|k| REALS[vals[k] as usize % REALS.len()])
                        .collect();
                    fmu.f::<SetR>("fmi2SetReal")(
                        c,
                        vp,
                        n,
                        if null_val { null() } else { v.as_ptr() },
                    )
                }
                VarType::Integer => {
                    let v: Vec<i32> = (0..n)
                        .map(|k| {
                            let pool = integer_pool(
                                resolved[k].1.as_ref().map_or("", |v| v.name.as_str()),
                            );
                            pool[vals[k] as usize % pool.len()]
                        })
                        .collect();
                    fmu.f::<SetI>("fmi2SetInteger")(
                        c,
                        vp,
                        n,
                        if null_val { null() } else { v.as_ptr() },
                    )
                }
                VarType::Boolean => {
                    let v: Vec<c_int> = (0..n)
                        .map(|k| [0, 1, 2, -1][vals[k] as usize % 4])
                        .collect();
                    fmu.f::<SetI>("fmi2SetBoolean")(
                        c,
                        vp,
                        n,
                        if null_val { null() } else { v.as_ptr() },
                    )
                }
                VarType::String => {
                    let owned: Vec<CString> = (0..n)
                        .map(|k| {
                            CString::new(strings()[vals[k] as usize % strings().len()].as_str())
                                .unwrap()
                        })
                        .collect();
                    let ptrs: Vec<CStrPtr> = owned.iter().map(|x| x.as_ptr()).collect();
                    fmu.f::<SetS>("fmi2SetString")(
                        c,
                        vp,
                        n,
                        if null_val { null() } else { ptrs.as_ptr() },
                    )
                }
            }
        };
        let what = format!("fmi2Set{ty:?} {vrs:?}");
        self.check(
            s,
            st,
            before,
            if phase == Phase::Unknown {
                why.filter(|w| !w.starts_with("fixed"))
            } else {
                why
            },
            &what,
        );
    }

    fn get(
        &mut self,
        s: usize,
        ty: u8,
        sels: &[u16],
        null_vr: bool,
        null_val: bool,
        before: usize,
    ) {
        let fmu = self.fmu;
        let c = self.slots[s].inst.c;
        let resolved: Vec<(u32, Option<Variable>)> = sels
            .iter()
            .map(|&x| {
                let (v, var) = self.vr(x);
                (v, var.cloned())
            })
            .collect();
        let vrs: Vec<u32> = resolved.iter().map(|r| r.0).collect();
        let n = vrs.len();
        let vp = if null_vr { null() } else { vrs.as_ptr() };
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][ty as usize];
        let mut why = (n > 0 && (null_vr || null_val)).then_some("NULL array with nvr > 0");
        for (_, var) in &resolved {
            match var {
                None => why = why.or(Some("unknown value reference")),
                Some(v) if v.ty != ty => why = why.or(Some("wrong type")),
                Some(_) => {}
            }
        }
        let what = format!("fmi2Get{ty:?} {vrs:?}");
        // SAFETY: arrays of `n` elements or NULL.
        unsafe {
            match ty {
                VarType::Real => {
                    let mut v = vec![f64::NAN; n];
                    let st = fmu.f::<GetR>("fmi2GetReal")(
                        c,
                        vp,
                        n,
                        if null_val { null_mut() } else { v.as_mut_ptr() },
                    );
                    self.check(s, st, before, why, &what);
                    if st == OK {
                        assert!(v.iter().all(|x| x.is_finite()), "{what}: {v:?}");
                    }
                }
                VarType::Integer | VarType::Boolean => {
                    let mut v = vec![0; n];
                    let name = if ty == VarType::Integer {
                        "fmi2GetInteger"
                    } else {
                        "fmi2GetBoolean"
                    };
                    let st = fmu.f::<GetI>(name)(
                        c,
                        vp,
                        n,
                        if null_val { null_mut() } else { v.as_mut_ptr() },
                    );
                    self.check(s, st, before, why, &what);
                    if st == OK && ty == VarType::Boolean {
                        assert!(v.iter().all(|b| *b == 0 || *b == 1), "{what}: {v:?}");
                    }
                }
                VarType::String => {
                    let mut v: Vec<CStrPtr> = vec![null(); n];
                    let st = fmu.f::<GetS>("fmi2GetString")(
                        c,
                        vp,
                        n,
                        if null_val { null_mut() } else { v.as_mut_ptr() },
                    );
                    self.check(s, st, before, why, &what);
                    if st == OK {
                        for p in &v {
                            assert!(!p.is_null(), "{what}: NULL string");
                            assert!(CStr::from_ptr(*p).to_str().is_ok(), "{what}: not UTF-8");
                        }
                    }
                }
            }
        }
    }

    fn deserialize(&mut self, s: usize, blob: u8, mutation: u8, at: u16, before: usize) {
        let Some(orig) =
            (!self.blobs.is_empty()).then(|| self.blobs[blob as usize % self.blobs.len()].clone())
        else {
            return;
        };
        let guid = self.fmu.description.guid.clone();
        let at = at as usize;
        let (bytes, must) = match mutation % 8 {
            0 => (orig.clone(), None),
            1 => (orig[..at % orig.len()].to_vec(), Some("truncated")),
            2 => {
                let mut b = orig.clone();
                b[at % orig.len()] ^= 1 << (at % 8);
                (b, Some("bit flipped under the checksum"))
            }
            3 => {
                let mut b = orig.clone();
                b.push(0);
                (b, Some("trailing byte"))
            }
            4 => (
                seal(
                    ENVELOPE_VERSION,
                    "{00000000-0000-0000-0000-000000000000}",
                    body(&orig),
                ),
                Some("foreign GUID"),
            ),
            5 if !resealed_bodies() => (orig.clone(), None),
            5 => {
                // A valid envelope around a body with one bit flipped: the model may accept a
                // different but valid state, or refuse it; it must not crash.
                let mut b = body(&orig).to_vec();
                if !b.is_empty() {
                    let k = at % b.len();
                    b[k] ^= 1 << (at % 8);
                }
                (seal(ENVELOPE_VERSION, &guid, &b), None)
            }
            6 => {
                let b = body(&orig);
                (
                    seal(ENVELOPE_VERSION, &guid, &b[..at % b.len().max(1)]),
                    Some("body truncated"),
                )
            }
            _ => (
                (0..at % 300).map(|k| (k * 131 + at) as u8).collect(),
                Some("random bytes"),
            ),
        };
        let (st, state) = self.slots[s].inst.deserialize(&bytes);
        self.check(s, st, before, must, "fmi2DeSerializeFMUstate");
        self.stats.deserialized_ok += usize::from(st == OK);
        self.stats.mutated_refused += usize::from(must.is_some() && st == ERROR);
        if st == OK {
            assert!(!state.is_null());
            self.slots[s].states.push((state, f64::NAN, f64::NAN));
        }
    }
}

#[test]
fn random_call_sequences_never_crash_and_refusals_are_errors() {
    let fmu = Fmu::get();
    let calls = total_calls();
    // Sequences of 1..=OPS_PER_CASE ops (about OPS_PER_CASE / 2 on average, some of them bursts).
    let cases = calls.div_ceil(OPS_PER_CASE);
    let seed = seed();
    let mut seed_bytes = [0u8; 32];
    seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases: cases as u32,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
    );
    let done = std::cell::Cell::new(0usize);
    let stats = std::cell::Cell::new(Stats::default());
    let result = runner.run(&prop::collection::vec(op(), 1..=OPS_PER_CASE), |ops| {
        let mut h = Harness::new(fmu);
        h.run(&ops);
        done.set(done.get() + h.calls);
        let mut total = stats.get();
        total.add(&h.stats);
        stats.set(total);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    println!(
        "{} FMI calls in {cases} random sequences (seed {seed}): no crash, every refusal an error",
        done.get()
    );
    let st = stats.get();
    println!("{st:?}");
    assert!(done.get() >= calls / 2, "only {} calls made", done.get());
    // Coverage: the sequences reach stepping and state restores, not only refusals.
    let n = done.get();
    assert!(st.inits_ok * 200 >= n, "successful initializations: {st:?}");
    assert!(st.steps_ok * 50 >= n, "successful steps: {st:?}");
    assert!(st.deserialized_ok > 0 && st.mutated_refused > 0, "{st:?}");
    assert!(
        st.me_ok * 200 >= n,
        "successful Model Exchange calls: {st:?}"
    );
}
