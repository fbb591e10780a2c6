//! The same call-sequence fuzz on the FMI 3.0 Co-Simulation FMUs (`target/fmu/fmi3/`, both
//! models), through their `fmi3Xxx` C ABI ([`fmu_e2e::abi3`]): proptest sequences on two instance
//! slots of instantiation (also refused ones: NULL name, wrong or NULL instantiationToken,
//! `eventModeUsed`, required intermediate variables), `fmi3EnterInitializationMode` (start and
//! stop times, also NaN and stop < start), `fmi3ExitInitializationMode`, `fmi3EnterStepMode`
//! and `fmi3EnterEventMode` (no Event Mode), `fmi3DoStep` (the step pool of the FMI 2.0 fuzz,
//! NULL out-pointers), Get/Set of Float64, Int32, Boolean (bytes 0, 1, 2, 255) and String
//! (the FMI 2.0 pools, NULL elements) with known, unknown and undeclared value references
//! (the array elements' FMI 2.0 references), the arrays `shape.w` and `shape.v`, `nValues`
//! off by -2..2, NULL arrays; a type the FMUs do not have (`fmi3GetFloat32`, ...); output
//! derivatives of orders -1..3; `fmi3SetDebugLogging`; Get/Set/Free/Serialize/Deserialize
//! FMUState (the mutations of the FMI 2.0 fuzz), Reset, Terminate, FreeInstance.
//!
//! Oracle after every call, from the FMI 3.0 standard (sections 2.2 and 4.2):
//! - the status is OK, Warning, Discard or Error and the process is alive; every Error comes
//!   with a logged `logStatusError` message;
//! - calls the standard forbids return Error: NULL arrays with a non-zero count, `nValues`
//!   different from the number of values the references name (an array counts its elements),
//!   unknown or undeclared value references, wrong types, NaN Float64, setting an output, a
//!   calculated parameter or `time`, a fixed parameter in Step Mode, `fmi3DoStep` outside
//!   Step Mode or with h <= 0, non-finite or at a wrong communication point, initialization
//!   out of order or with unusable times, `fmi3EnterStepMode` / `fmi3EnterEventMode` (no
//!   Event Mode), the functions of absent types, truncated or foreign serialized states,
//!   output derivatives of an order outside `1..=maxOutputDerivativeOrder`;
//! - every Float64 a successful getter returns is finite, Booleans are 0 or 1, strings are
//!   non-NULL UTF-8; `time` is the communication point the oracle tracks; `fmi3DoStep` leaves
//!   its three flags false and `lastSuccessfulTime` finite;
//! - no state corruption: an FMU state restored (also into the other slot, also after an exact
//!   serialization round trip) gives bitwise the Float64 values (every Float64 variable and
//!   array) of the moment it was taken, and the state machine's state and time of then.
//!
//! Size: at least [`super::total_calls`] calls in all, at least half per FMU (rounds of
//! sequences until the count is reached); seeded with `FMU_FUZZ_SEED`.
//!
//! The Model Exchange run (a test of its own, so the Co-Simulation run above keeps its
//! sequences and budget): the second slot is an `fmi3InstantiateModelExchange` instance (also
//! after free + instantiate), the ops are those above and as many Model Exchange calls
//! (`fmi3EnterEventMode`, `fmi3UpdateDiscreteStates` with each out-pointer NULL,
//! `fmi3EnterContinuousTimeMode`, `fmi3SetTime` forward, backward, before the start, NaN and
//! infinite, `fmi3SetContinuousStates` of nx, nx - 1, 0 and nx + 1 values, pool values (NaN,
//! infinities, ±1e300) and NULL, the state, derivative, nominal and event-indicator getters,
//! `fmi3CompletedIntegratorStep` with NULL out-pointers, `fmi3GetNumberOfContinuousStates` /
//! `EventIndicators`, refused Model Exchange instantiations), 7 in 8 on the Model Exchange
//! slot and the rest on the Co-Simulation one. Its oracle adds, from the Model Exchange state
//! table of FMI 3.0 (its chapter 3): every Model Exchange function on a Co-Simulation instance,
//! every step of a Model Exchange one and every call out of its modes is an Error, and so are
//! arrays of the wrong length, NULL arrays, non-finite states and times before the start;
//! legal mode changes, times and counts succeed; states read back as set (0 for unused
//! modes); derivatives at a time and states revisited after another time and other states
//! are bitwise the first ones; a Model Exchange state does not restore into a Co-Simulation
//! instance nor a Step Mode one into a Model Exchange instance, and a restored state gives
//! the Float64 values of then. Size: until each FMU has had half of `FMU_FUZZ_ME_CALLS`
//! (default 10,000) calls on Model Exchange instances.

use std::ffi::{c_int, c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use fmu_e2e::abi::{body, seal, Log, DISCARD, ENVELOPE_VERSION, ERROR, OK, WARNING};
use fmu_e2e::abi3::*;
use fmu_e2e::{VarType, Variable};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

use super::{integer_pool, resealed_bodies, strings, OPS_PER_CASE, REALS};

#[derive(Debug, Clone)]
enum Op {
    Instantiate(u8),
    EnterInit {
        start: u8,
        stop: u8,
    },
    ExitInit,
    EnterStepMode,
    EnterEventMode,
    Terminate,
    Reset,
    FreeAndInstantiate,
    Set(Access),
    Get(Access),
    /// `fmi3GetFloat64` of arrays (and `time`) only, `nValues` off by `delta`.
    GetArrays {
        pick: u8,
        delta: i8,
    },
    AbsentType(u8),
    DoStep {
        at: u8,
        h: u8,
        null_out: u8,
    },
    Burst(u8),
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
    OutputDerivative {
        vr: u16,
        order: i8,
        delta: i8,
    },
    DebugLogging {
        on: bool,
        cat: u8,
    },
    /// One Model Exchange call (`call` selects it, `val` its values, `n` its array length or
    /// NULL pointer), in the Model Exchange run only.
    Me {
        call: u8,
        val: u16,
        n: u8,
    },
    /// [`Op::Lifecycle`] and `fmi3EnterContinuousTimeMode` (Model Exchange run only).
    MeLifecycle,
}

/// One Get or Set: type, value-reference selectors, value selectors, NULL arrays, `nValues`
/// offset, a NULL string element.
#[derive(Debug, Clone)]
struct Access {
    ty: u8,
    vrs: Vec<u16>,
    vals: Vec<u16>,
    null_vr: bool,
    null_val: bool,
    delta: i8,
    null_elem: bool,
}

fn access() -> impl Strategy<Value = Access> {
    (
        0u8..4,
        prop::collection::vec(any::<u16>(), 0..3),
        prop::collection::vec(any::<u16>(), 26),
        prop::bool::weighted(0.04),
        prop::bool::weighted(0.04),
        prop_oneof![12 => Just(0i8), 1 => -2i8..=2],
        prop::bool::weighted(0.03),
    )
        .prop_map(
            |(ty, vrs, vals, null_vr, null_val, delta, null_elem)| Access {
                ty,
                vrs,
                vals,
                null_vr,
                null_val,
                delta,
                null_elem,
            },
        )
}

fn op() -> impl Strategy<Value = (bool, Op)> {
    let op = prop_oneof![
        1 => any::<u8>().prop_map(Op::Instantiate),
        4 => (any::<u8>(), any::<u8>()).prop_map(|(start, stop)| Op::EnterInit { start, stop }),
        3 => Just(Op::ExitInit),
        1 => Just(Op::EnterStepMode),
        1 => Just(Op::EnterEventMode),
        6 => any::<u8>().prop_map(|n| Op::Burst(n % 25 + 1)),
        3 => Just(Op::Lifecycle),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        1 => Just(Op::FreeAndInstantiate),
        12 => access().prop_map(Op::Set),
        8 => access().prop_map(Op::Get),
        3 => (any::<u8>(), prop_oneof![6 => Just(0i8), 1 => -2i8..=2])
            .prop_map(|(pick, delta)| Op::GetArrays { pick, delta }),
        1 => any::<u8>().prop_map(Op::AbsentType),
        14 => (any::<u8>(), any::<u8>(), any::<u8>())
            .prop_map(|(at, h, null_out)| Op::DoStep { at, h, null_out }),
        2 => Just(Op::GetState),
        2 => any::<u8>().prop_map(Op::SetState),
        1 => any::<u8>().prop_map(Op::FreeState),
        2 => any::<u8>().prop_map(Op::Serialize),
        3 => (any::<u8>(), any::<u8>(), any::<u16>())
            .prop_map(|(blob, mutation, at)| Op::Deserialize { blob, mutation, at }),
        2 => (any::<u16>(), -1i8..4, prop_oneof![8 => Just(0i8), 1 => -1i8..=1])
            .prop_map(|(vr, order, delta)| Op::OutputDerivative { vr, order, delta }),
        1 => (any::<bool>(), any::<u8>()).prop_map(|(on, cat)| Op::DebugLogging { on, cat }),
    ];
    (any::<bool>(), op)
}

/// The ops of the Model Exchange run: those of [`op`] and as many Model Exchange calls, 7 in 8
/// of them on the second slot (the Model Exchange instance), and lifecycles into
/// Continuous-Time Mode.
fn me_op() -> impl Strategy<Value = (bool, Op)> {
    prop_oneof![
        8 => op(),
        8 => (prop::bool::weighted(0.875), any::<u8>(), any::<u16>(), any::<u8>())
            .prop_map(|(second, call, val, n)| (second, Op::Me { call, val, n })),
        1 => Just((true, Op::MeLifecycle)),
    ]
}

/// The step sizes of the FMI 2.0 fuzz, s.
const STEPS: [f64; 17] = [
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

/// Functions of types these FMUs have no variable of (same C shape as `fmi3GetFloat32`).
const ABSENT: [&str; 6] = [
    "fmi3GetFloat32",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetUInt16",
    "fmi3GetInt64",
    "fmi3GetUInt64",
];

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

/// What the oracle knows of an FMU state: the slot's phase, time and stop time when it was
/// taken, and the bits of every Float64 value then (`None`: not readable, or not known).
#[derive(Debug, Clone)]
struct Taken {
    phase: Phase,
    time: f64,
    start: f64,
    stop: Option<f64>,
    values: Option<Vec<u64>>,
}

impl Taken {
    fn unknown() -> Taken {
        Taken {
            phase: Phase::Unknown,
            time: f64::NAN,
            start: f64::NAN,
            stop: None,
            values: None,
        }
    }
}

struct Slot<'a> {
    inst: Instance3<'a>,
    /// A Model Exchange instance.
    me: bool,
    phase: Phase,
    time: f64,
    /// The start time of the experiment (Model Exchange refuses times before it).
    start: f64,
    stop: Option<f64>,
    states: Vec<(State, Taken)>,
}

fn new_slot(fmu: &Fmu3, me: bool) -> Slot<'_> {
    Slot {
        inst: if me {
            fmu.instantiate_me()
        } else {
            fmu.instantiate()
        },
        me,
        phase: Phase::Instantiated,
        time: 0.0,
        start: 0.0,
        stop: None,
        states: Vec::new(),
    }
}

/// What a run exercised (printed, and checked so the fuzz cannot degrade into refusals only).
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct Stats {
    ok: usize,
    errors: usize,
    steps_ok: usize,
    inits_ok: usize,
    deserialized_ok: usize,
    discarded: usize,
    mutated_refused: usize,
    array_reads: usize,
    restores_compared: usize,
    /// Calls on Model Exchange instances (every function).
    me_calls: usize,
    /// Calls of the Model Exchange functions (on either kind of instance).
    me_fn_calls: usize,
    /// Successful Model Exchange function calls.
    me_ok: usize,
    /// Successful calls in Continuous-Time Mode.
    continuous_ok: usize,
    /// Derivatives at a time and state revisited after another one, compared bitwise.
    revisits: usize,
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
        self.array_reads += o.array_reads;
        self.restores_compared += o.restores_compared;
        self.me_calls += o.me_calls;
        self.me_fn_calls += o.me_fn_calls;
        self.me_ok += o.me_ok;
        self.continuous_ok += o.continuous_ok;
        self.revisits += o.revisits;
    }
}

struct Harness<'a> {
    fmu: &'a Fmu3,
    vars: &'a [Variable],
    /// Value references the FMI 2.0 FMU declares and the FMI 3.0 one does not (the array
    /// elements): refused by the FMI 3.0 FMU.
    undeclared: &'a [u32],
    /// Every Float64 variable (arrays included) and its number of values.
    floats: (Vec<u32>, usize),
    max_order: i32,
    /// The Model Exchange run: the second slot is a Model Exchange instance.
    me_run: bool,
    /// The number of continuous states (`fmi3GetNumberOfContinuousStates`).
    nx: usize,
    slots: [Slot<'a>; 2],
    blobs: Vec<(Vec<u8>, Taken)>,
    calls: usize,
    stats: Stats,
}

/// Whether a call succeeded: `fmi3OK` or `fmi3Warning` (FMI 3.0, section 2.2.3: the output
/// values are defined and the computation continues, so the state changes as for OK).
fn done(st: c_int) -> bool {
    st == OK || st == WARNING
}

/// The value count of `v`: its array length or 1.
fn count(v: &Variable) -> usize {
    v.array_len.unwrap_or(1)
}

impl<'a> Harness<'a> {
    fn new(fmu: &'a Fmu3, undeclared: &'a [u32], max_order: i32, me_run: bool, nx: usize) -> Self {
        let vars = &fmu.description.variables[..];
        let reals: Vec<&Variable> = vars.iter().filter(|v| v.ty == VarType::Real).collect();
        let floats = (
            reals.iter().map(|v| v.value_reference).collect(),
            reals.iter().map(|v| count(v)).sum(),
        );
        Harness {
            fmu,
            vars,
            undeclared,
            floats,
            max_order,
            me_run,
            nx,
            slots: [new_slot(fmu, false), new_slot(fmu, me_run)],
            blobs: Vec::new(),
            calls: 0,
            stats: Stats::default(),
        }
    }

    /// A value reference: mostly a declared one, sometimes undeclared or unknown.
    fn vr(&self, sel: u16) -> (u32, Option<&'a Variable>) {
        let n = self.vars.len();
        let u = self.undeclared.len();
        match sel as usize % (n + u.min(3) + 3) {
            i if i < n => (self.vars[i].value_reference, Some(&self.vars[i])),
            i if i < n + u.min(3) => (self.undeclared[(sel as usize / 7) % u], None),
            i if i == n + u.min(3) => (9999, None),
            i if i == n + u.min(3) + 1 => (u32::MAX, None),
            _ => (1_000_001, None),
        }
    }

    fn check(&mut self, s: usize, st: c_int, before: usize, must: Option<&str>, what: &str) {
        self.calls += 1;
        self.stats.me_calls += usize::from(self.slots[s].me);
        self.stats.continuous_ok +=
            usize::from(done(st) && self.slots[s].phase == Phase::Continuous);
        match st {
            OK => self.stats.ok += 1,
            ERROR => self.stats.errors += 1,
            _ => {}
        }
        assert!(
            matches!(st, OK | WARNING | DISCARD | ERROR),
            "{what}: status {st}"
        );
        if st == ERROR {
            let log = self.slots[s].inst.log.lock().unwrap();
            assert!(
                log.len() > before
                    && log[before..]
                        .iter()
                        .any(|(l, cat, _)| *l == ERROR && cat == "logStatusError"),
                "{what}: fmi3Error without a logged error message"
            );
        }
        if let Some(why) = must {
            assert_eq!(st, ERROR, "{what}: must be refused ({why})");
        }
    }

    /// Bits of every Float64 value of slot `s` (one `fmi3GetFloat64` of all of them).
    fn fingerprint(&mut self, s: usize) -> Option<Vec<u64>> {
        let (vrs, n) = (&self.floats.0, self.floats.1);
        let (st, v) = self.slots[s].inst.get_f64(vrs, n);
        self.calls += 1;
        assert!(
            matches!(st, OK | WARNING | DISCARD | ERROR),
            "fmi3GetFloat64 of all: {st}"
        );
        (done(st)).then(|| v.iter().map(|x| x.to_bits()).collect())
    }

    fn taken(&mut self, s: usize) -> Taken {
        let values = self.fingerprint(s);
        let slot = &self.slots[s];
        Taken {
            phase: slot.phase,
            time: slot.time,
            start: slot.start,
            stop: slot.stop,
            values,
        }
    }

    fn run(&mut self, ops: &[(bool, Op)]) {
        for (second, op) in ops {
            self.apply(usize::from(*second), op);
        }
        for slot in &mut self.slots {
            for (st, _) in std::mem::take(&mut slot.states) {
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
                Op::Instantiate(k) => self.instantiate(*k),
                Op::EnterInit { start, stop } => {
                    let start = [0.0, 0.0, 1.0, -1.0, f64::NAN][*start as usize % 5];
                    let stop = [None, Some(4.0), Some(0.5), Some(start - 1.0)][*stop as usize % 4];
                    let st = self.slots[s].inst.enter_init(start, stop);
                    let must = if known && phase != Phase::Instantiated {
                        Some("only in Instantiated")
                    } else if !start.is_finite() {
                        Some("non-finite startTime")
                    } else if stop.is_some_and(|t| t < start) {
                        Some("stopTime < startTime")
                    } else {
                        None
                    };
                    self.check(s, st, before, must, "fmi3EnterInitializationMode");
                    if done(st) {
                        let slot = &mut self.slots[s];
                        slot.phase = Phase::Init;
                        slot.time = start;
                        slot.start = start;
                        slot.stop = stop;
                    }
                }
                Op::ExitInit => {
                    let st = self.slots[s].inst.call0("fmi3ExitInitializationMode");
                    let must = (known && phase != Phase::Init).then_some("out of order");
                    self.check(s, st, before, must, "fmi3ExitInitializationMode");
                    self.stats.inits_ok += usize::from(done(st));
                    let me = self.slots[s].me;
                    self.slots[s].phase = match st {
                        _ if done(st) && me => Phase::Event,
                        _ if done(st) => Phase::Step,
                        _ if phase == Phase::Init => Phase::Unknown,
                        _ => phase,
                    };
                }
                Op::EnterEventMode if self.slots[s].me => self.model_exchange(s, 5, 0, 0, before),
                Op::EnterStepMode | Op::EnterEventMode => {
                    let name = if matches!(op, Op::EnterStepMode) {
                        "fmi3EnterStepMode"
                    } else {
                        "fmi3EnterEventMode"
                    };
                    let st = self.slots[s].inst.call0(name);
                    self.check(s, st, before, Some("no Event Mode"), name);
                }
                Op::Terminate => {
                    let st = self.slots[s].inst.call0("fmi3Terminate");
                    self.check(s, st, before, None, "fmi3Terminate");
                    if done(st) {
                        self.slots[s].phase = Phase::Terminated;
                    }
                }
                Op::Reset => {
                    let st = self.slots[s].inst.call0("fmi3Reset");
                    self.check(s, st, before, None, "fmi3Reset");
                    if done(st) {
                        let slot = &mut self.slots[s];
                        slot.phase = Phase::Instantiated;
                        slot.time = 0.0;
                        slot.start = 0.0;
                        slot.stop = None;
                    }
                }
                Op::FreeAndInstantiate => {
                    let slot = &mut self.slots[s];
                    for (st, _) in std::mem::take(&mut slot.states) {
                        assert_eq!(slot.inst.free_state(st), OK);
                    }
                    self.slots[s] = new_slot(fmu, self.me_run && s == 1);
                    self.calls += 2;
                }
                Op::Set(a) => self.set(s, a, before),
                Op::Get(a) => self.get(s, a, before),
                Op::GetArrays { pick, delta } => {
                    let sel = |v: &Variable| {
                        self.vars.iter().position(|w| w.name == v.name).unwrap() as u16
                    };
                    let arrays: Vec<u16> = self
                        .vars
                        .iter()
                        .filter(|v| v.array_len.is_some() || v.causality == "independent")
                        .map(sel)
                        .collect();
                    let vrs = (0..1 + *pick as usize % 3)
                        .map(|k| arrays[(*pick as usize / 3 + k) % arrays.len()])
                        .collect();
                    let a = Access {
                        ty: 0,
                        vrs,
                        vals: vec![0],
                        null_vr: false,
                        null_val: false,
                        delta: *delta,
                        null_elem: false,
                    };
                    self.get(s, &a, before)
                }
                Op::AbsentType(k) => {
                    let name = ABSENT[*k as usize % ABSENT.len()];
                    let vr = self.vr(u16::from(*k)).0;
                    let mut buf = [0f32; 2];
                    let st = fmu.f::<GetF32>(name)(c, &vr, 1, buf.as_mut_ptr(), 1);
                    self.check(s, st, before, Some("no variable of this type"), name);
                }
                Op::DoStep { at, h, null_out } => self.step(s, *at, *h, *null_out, before),
                Op::Burst(n) => {
                    for _ in 0..*n {
                        self.apply(
                            s,
                            &Op::DoStep {
                                at: 2,
                                h: 0,
                                null_out: 0,
                            },
                        );
                    }
                }
                Op::Lifecycle => {
                    self.apply(s, &Op::EnterInit { start: 0, stop: 0 });
                    self.apply(s, &Op::ExitInit);
                }
                Op::GetState => {
                    let (st, state) = self.slots[s].inst.get_state();
                    self.check(s, st, before, None, "fmi3GetFMUState");
                    if done(st) {
                        assert!(!state.is_null());
                        let t = self.taken(s);
                        self.slots[s].states.push((state, t));
                    }
                }
                Op::SetState(i) => self.set_state(s, *i, before),
                Op::FreeState(i) => {
                    let slot = &mut self.slots[s];
                    if slot.states.is_empty() {
                        let mut n: State = null_mut();
                        let st = fmu.f::<GetState>("fmi3FreeFMUState")(c, &mut n);
                        self.check(s, st, before, None, "fmi3FreeFMUState(NULL)");
                        return;
                    }
                    let k = *i as usize % slot.states.len();
                    let (state, _) = slot.states.swap_remove(k);
                    assert_eq!(slot.inst.free_state(state), OK, "fmi3FreeFMUState");
                    self.calls += 1;
                }
                Op::Serialize(i) => {
                    let slot = &self.slots[s];
                    let Some((state, taken)) =
                        slot.states.get(*i as usize % slot.states.len().max(1))
                    else {
                        return;
                    };
                    let entry = (slot.inst.serialize(*state), taken.clone());
                    self.calls += 2;
                    if self.blobs.len() < 8 {
                        self.blobs.push(entry);
                    } else {
                        self.blobs[*i as usize % 8] = entry;
                    }
                }
                Op::Deserialize { blob, mutation, at } => {
                    self.deserialize(s, *blob, *mutation, *at, before)
                }
                Op::OutputDerivative { vr, order, delta } => {
                    let (v, var) = self.vr(*vr);
                    let o = i32::from(*order);
                    let n = var.map_or(1, count);
                    let nv = (n as isize + isize::from(*delta)).max(0) as usize;
                    let mut out = vec![f64::NAN; nv.max(1)];
                    let st = fmu.f::<OutDerivs>("fmi3GetOutputDerivatives")(
                        c,
                        &v,
                        1,
                        &o,
                        out.as_mut_ptr(),
                        nv,
                    );
                    let must = if var.is_none() {
                        Some("unknown value reference")
                    } else if !(1..=self.max_order).contains(&o) {
                        Some("order outside 1..=maxOutputDerivativeOrder")
                    } else if nv != n {
                        Some("nValues mismatch")
                    } else {
                        None
                    };
                    self.check(s, st, before, must, "fmi3GetOutputDerivatives");
                    if done(st) {
                        assert!(
                            out.iter().all(|x| x.is_finite()),
                            "derivative of {v}: {out:?}"
                        );
                    }
                }
                Op::DebugLogging { on, cat } => {
                    let names = [c"logStatusError", c"logCalls", c"logAll", c"noSuchCategory"];
                    let k = *cat as usize % (names.len() + 1);
                    let ptrs: Vec<CStrPtr> = names.iter().take(k).map(|n| n.as_ptr()).collect();
                    let st = fmu.f::<DebugLogging>("fmi3SetDebugLogging")(
                        c,
                        u8::from(*on),
                        ptrs.len(),
                        if ptrs.is_empty() {
                            null()
                        } else {
                            ptrs.as_ptr()
                        },
                    );
                    self.check(s, st, before, None, "fmi3SetDebugLogging");
                }
                Op::Me { call, val, n } => self.model_exchange(s, *call, *val, *n, before),
                Op::MeLifecycle => {
                    self.apply(s, &Op::Lifecycle);
                    let before = self.slots[s].inst.log_len();
                    self.model_exchange(s, 7, 0, 0, before);
                }
            }
        }
    }

    /// A fresh instantiation with a good or a bad argument; a refused one is NULL with the
    /// reason logged, a good one is freed at once.
    fn instantiate(&mut self, k: u8) {
        let fmu = self.fmu;
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let env = &*log as *const Log as *mut c_void;
        let guid = fmu.description.guid.as_str();
        let kind = k % 6;
        let (name, token, event_mode, required): (Option<&CStr>, Option<&str>, u8, &[u32]) =
            match kind {
                0 => (Some(c"fuzz"), Some(guid), 0, &[]),
                1 => (None, Some(guid), 0, &[]),
                2 => (
                    Some(c"fuzz"),
                    Some("{00000000-0000-0000-0000-000000000000}"),
                    0,
                    &[],
                ),
                3 => (Some(c"fuzz"), None, 0, &[]),
                4 => (Some(c"fuzz"), Some(guid), 1, &[]),
                _ => (Some(c"fuzz"), Some(guid), 0, &[0]),
            };
        let c = fmu.instantiate_raw(name, token, event_mode, required, env, Some(record));
        self.calls += 1;
        if kind == 0 {
            assert!(
                !c.is_null(),
                "fmi3InstantiateCoSimulation: {:?}",
                log.lock()
            );
            // SAFETY: a live instance, freed once.
            unsafe { fmu.f::<Free>("fmi3FreeInstance")(c) };
            self.calls += 1;
        } else {
            assert!(c.is_null(), "bad instantiation {k} accepted");
            let l = log.lock().unwrap();
            assert!(
                l.iter()
                    .any(|(st, cat, _)| *st == ERROR && cat == "logStatusError"),
                "refused instantiation {kind} without a logged error"
            );
        }
    }

    fn step(&mut self, s: usize, at: u8, h: u8, null_out: u8, before: usize) {
        let fmu = self.fmu;
        let slot = &self.slots[s];
        let (phase, known) = (slot.phase, slot.phase != Phase::Unknown);
        let c = slot.inst.c;
        let t = match at % 8 {
            0 => slot.time + 0.5,
            1 => f64::NAN,
            _ => slot.time,
        };
        let hv = STEPS[h as usize % STEPS.len()];
        let (mut ev, mut term, mut early, mut last) = (0xAAu8, 0xAAu8, 0xAAu8, f64::NAN);
        let which = if null_out < 240 { 0 } else { null_out % 4 + 1 };
        let p = |k: u8, r: &mut u8| -> *mut u8 {
            if which == k {
                null_mut()
            } else {
                r
            }
        };
        // SAFETY: a live instance; the out-pointers are valid or NULL (probed).
        let st = unsafe {
            fmu.f::<DoStep>("fmi3DoStep")(
                c,
                t,
                hv,
                0,
                p(1, &mut ev),
                p(2, &mut term),
                p(3, &mut early),
                if which == 4 { null_mut() } else { &mut last },
            )
        };
        let must = if slot.me {
            Some("a Model Exchange instance does not step")
        } else if which != 0 {
            Some("NULL out-pointer")
        } else if !(hv > 0.0 && hv.is_finite()) {
            Some("h must be finite and > 0")
        } else if !t.is_finite() {
            Some("non-finite communication point")
        } else if known && phase != Phase::Step {
            Some("only in Step Mode")
        } else if known && (t - slot.time).abs() > 1e-6 {
            Some("wrong communication point")
        } else {
            None
        };
        self.check(s, st, before, must, "fmi3DoStep");
        if st != ERROR {
            assert_eq!((ev, term, early), (0, 0, 0), "fmi3DoStep flags");
            assert!(last.is_finite(), "lastSuccessfulTime {last}");
        }
        self.stats.steps_ok += usize::from(done(st));
        self.stats.discarded += usize::from(st == DISCARD);
        let slot = &mut self.slots[s];
        if done(st) {
            slot.phase = Phase::Step;
            slot.time = t + hv;
            assert!(
                (last - slot.time).abs() <= 1e-9 * slot.time.abs().max(1.0),
                "lastSuccessfulTime {last} after a step to {}",
                slot.time
            );
        } else if must.is_none() && !slot.stop.is_some_and(|stop| t + hv > stop) {
            // A legal-looking step refused (stop time) or failed (model error).
            slot.phase = Phase::Unknown;
        }
    }

    fn set_state(&mut self, s: usize, i: u8, before: usize) {
        // A state of either slot: states belong to the FMU, not the instance.
        let other = &self.slots[usize::from(i % 2 == 1) ^ s];
        let Some((state, taken)) = other
            .states
            .get(i as usize / 2 % other.states.len().max(1))
            .cloned()
        else {
            return;
        };
        // A state of a mode of the other interface (Step Mode; Event or Continuous-Time Mode)
        // does not fit this instance.
        let me = self.slots[s].me;
        let must = match taken.phase {
            Phase::Step if me => Some("a Co-Simulation state into a Model Exchange instance"),
            Phase::Event | Phase::Continuous if !me => {
                Some("a Model Exchange state into a Co-Simulation instance")
            }
            _ => None,
        };
        let st = self.slots[s].inst.set_state(state);
        self.check(s, st, before, must, "fmi3SetFMUState");
        if !done(st) {
            return;
        }
        let slot = &mut self.slots[s];
        slot.phase = taken.phase;
        slot.time = taken.time;
        slot.start = taken.start;
        slot.stop = taken.stop;
        if let Some(then) = taken.values {
            let now = self.fingerprint(s);
            assert_eq!(
                now.as_ref(),
                Some(&then),
                "the Float64 values after fmi3SetFMUState differ from the state's"
            );
            self.stats.restores_compared += 1;
        }
    }

    /// One Model Exchange call on slot `s`, checked against the Model Exchange state table of
    /// the FMI 3.0 standard (chapter 3, Model Exchange) and its argument rules: the function
    /// on a Co-Simulation instance, out of its modes, with an array of the wrong length, a NULL
    /// array or out-pointer, a non-finite state or time, a time before the start time is an
    /// Error; a legal mode change, time or count succeeds; the arrays an OK getter fills are
    /// finite (nominals > 0), the states set are the states read back (or 0 for unused
    /// modes), the event update and the integrator step leave their flags as this FMU has
    /// them (no event indicators, no step events, nominals unchanged).
    fn model_exchange(&mut self, s: usize, call: u8, val: u16, n: u8, before: usize) {
        use Phase::*;
        let fmu = self.fmu;
        let nx = self.nx;
        let slot = &self.slots[s];
        let (c, phase, me, time, start) = (slot.inst.c, slot.phase, slot.me, slot.time, slot.start);
        let known = phase != Unknown;
        let in_phase = |allowed: &[Phase]| !known || allowed.contains(&phase);
        let v = REALS[val as usize % REALS.len()];
        let len = [nx, nx, nx, nx, nx, nx - 1, 0, nx + 1][n as usize % 8];
        let null_array = n % 17 == 16;
        let mut buf = vec![0.0; nx + 1];
        let mut why: Option<&str> = None;
        let mut note = |cond: bool, reason: &'static str| {
            if cond && why.is_none() {
                why = Some(reason);
            }
        };
        note(!me, "a Model Exchange function on a Co-Simulation instance");
        let mut next = None;
        // Whether the call must succeed (a legal call on a Model Exchange instance in a mode the
        // oracle knows).
        let mut legal = false;
        // SAFETY: a live instance; every array is valid for the length passed (buf holds
        // nx + 1 values), out-pointers are valid or NULL where the layer's checks are probed.
        let (st, what) = unsafe {
            match call % 14 {
                0 => {
                    // Forward, backward (also before the start), non-finite.
                    let t = [
                        time,
                        time + 1e-3,
                        time + 0.37,
                        time - 0.37,
                        time - 1e-3,
                        start,
                        f64::NAN,
                        -1.0,
                        f64::INFINITY,
                        v,
                    ][val as usize % 10];
                    note(
                        !in_phase(&[Event, Continuous]),
                        "fmi3SetTime out of Event and Continuous-Time Mode",
                    );
                    note(!t.is_finite(), "non-finite time");
                    let early = known && t < start - 1e-9 * (1.0 + start.abs());
                    note(early, "a time before the start time");
                    legal = me && known && why.is_none() && t >= start + 1e-9 * (1.0 + start.abs());
                    let st = fmu.f::<SetTime>("fmi3SetTime")(c, t);
                    if done(st) {
                        self.slots[s].time = t;
                    }
                    (st, "fmi3SetTime")
                }
                1 => {
                    let base = (val / 2) % 3;
                    if base == 1 {
                        for (k, x) in buf.iter_mut().enumerate() {
                            *x = 1e-4 * k as f64 * if k % 2 == 0 { 1.0 } else { -1.0 };
                        }
                    } else if base == 2 {
                        let st =
                            fmu.f::<GetArray>("fmi3GetContinuousStates")(c, buf.as_mut_ptr(), nx);
                        self.check(s, st, before, None, "fmi3GetContinuousStates");
                    }
                    let before = self.slots[s].inst.log_len();
                    let poke = val.is_multiple_of(2);
                    if poke {
                        buf[val as usize / 6 % nx] = v;
                    }
                    note(
                        !in_phase(&[Continuous]),
                        "fmi3SetContinuousStates out of Continuous-Time Mode",
                    );
                    note(null_array, "NULL states");
                    note(len != nx, "wrong number of states");
                    note(buf[..nx].iter().any(|x| !x.is_finite()), "non-finite state");
                    let p = if null_array { null() } else { buf.as_ptr() };
                    let st = fmu.f::<SetArray>("fmi3SetContinuousStates")(c, p, len);
                    self.check(s, st, before, why, "fmi3SetContinuousStates");
                    if done(st) {
                        let mut back = vec![f64::NAN; nx];
                        let st2 =
                            fmu.f::<GetArray>("fmi3GetContinuousStates")(c, back.as_mut_ptr(), nx);
                        self.check(s, st2, before, None, "fmi3GetContinuousStates after set");
                        // Each state reads back as set (equal: -0.0 may read as 0.0), or as 0
                        // for the beam's modes beyond `model.modes`, which the model does not
                        // use.
                        if done(st2) {
                            assert!(
                                back.iter().zip(&buf).all(|(b, x)| b == x || *b == 0.0),
                                "the states read back {back:?} are not those set {:?}",
                                &buf[..nx]
                            );
                        }
                    }
                    self.after_me(s, st, why, None);
                    return;
                }
                k @ 2..=4 => {
                    let (name, allowed): (&str, &[Phase]) = match k {
                        2 => (
                            "fmi3GetContinuousStateDerivatives",
                            &[Init, Event, Continuous, Terminated],
                        ),
                        3 => (
                            "fmi3GetContinuousStates",
                            &[Init, Event, Continuous, Terminated],
                        ),
                        // FMI 3.0 (unlike 2.0): in Initialization Mode, not in Instantiated.
                        _ => (
                            "fmi3GetNominalsOfContinuousStates",
                            &[Init, Event, Continuous, Terminated],
                        ),
                    };
                    note(!in_phase(allowed), "a getter out of its modes");
                    note(null_array && len > 0, "NULL values");
                    note(len != nx, "wrong number of states");
                    let p = if null_array {
                        null_mut()
                    } else {
                        buf.as_mut_ptr()
                    };
                    let st = fmu.f::<GetArray>(name)(c, p, len);
                    if done(st) {
                        assert!(buf[..len].iter().all(|x| x.is_finite()), "{name}: {buf:?}");
                        if k == 4 {
                            assert!(buf[..len].iter().all(|x| *x > 0.0), "{name}: {buf:?}");
                        }
                    }
                    (st, name)
                }
                5 => {
                    note(
                        !in_phase(&[Event, Continuous]),
                        "fmi3EnterEventMode out of its modes",
                    );
                    legal = me && known && why.is_none();
                    next = Some(Event);
                    (fmu.f::<C0>("fmi3EnterEventMode")(c), "fmi3EnterEventMode")
                }
                6 => {
                    note(
                        !in_phase(&[Event]),
                        "fmi3UpdateDiscreteStates out of Event Mode",
                    );
                    let mut flags = [0xAAu8; 5];
                    let mut next_time = f64::NAN;
                    let hole = if n % 4 == 3 { n as usize / 4 % 6 } else { 6 };
                    note(hole < 6, "a NULL out-pointer");
                    legal = me && known && why.is_none();
                    let [a, b, cc, d, e] = &mut flags;
                    let ptr = |k: usize, r: &mut u8| -> *mut u8 {
                        if hole == k {
                            null_mut()
                        } else {
                            r
                        }
                    };
                    let st = fmu.f::<UpdateDiscrete>("fmi3UpdateDiscreteStates")(
                        c,
                        ptr(0, a),
                        ptr(1, b),
                        ptr(2, cc),
                        ptr(3, d),
                        ptr(4, e),
                        if hole == 5 {
                            null_mut()
                        } else {
                            &mut next_time
                        },
                    );
                    if done(st) {
                        assert!(flags.iter().all(|f| *f <= 1), "flags {flags:?}");
                        assert_eq!(flags[0], 0, "discreteStatesNeedUpdate after one update");
                        assert_eq!(flags[2], 0, "nominalsOfContinuousStatesChanged");
                        if flags[4] == 1 {
                            assert!(next_time.is_finite(), "nextEventTime {next_time}");
                            if known {
                                assert!(
                                    next_time > time,
                                    "nextEventTime {next_time} not after the time {time}"
                                );
                            }
                        }
                    }
                    (st, "fmi3UpdateDiscreteStates")
                }
                7 => {
                    note(
                        !in_phase(&[Event]),
                        "fmi3EnterContinuousTimeMode out of Event Mode",
                    );
                    legal = me && known && why.is_none();
                    next = Some(Continuous);
                    (
                        fmu.f::<C0>("fmi3EnterContinuousTimeMode")(c),
                        "fmi3EnterContinuousTimeMode",
                    )
                }
                8 => {
                    note(
                        !in_phase(&[Continuous]),
                        "fmi3CompletedIntegratorStep out of Continuous-Time Mode",
                    );
                    let hole = if n % 8 == 7 {
                        1 + n as usize / 8 % 2
                    } else {
                        0
                    };
                    note(hole != 0, "a NULL out-pointer");
                    legal = me && known && why.is_none();
                    let (mut enter, mut stop) = (0xAAu8, 0xAAu8);
                    let st = fmu.f::<Completed>("fmi3CompletedIntegratorStep")(
                        c,
                        u8::from(val.is_multiple_of(2)),
                        if hole == 1 { null_mut() } else { &mut enter },
                        if hole == 2 { null_mut() } else { &mut stop },
                    );
                    if done(st) {
                        assert_eq!((enter, stop), (0, 0), "no step event, no termination");
                    }
                    (st, "fmi3CompletedIntegratorStep")
                }
                9 => {
                    let ni = n as usize % 2;
                    note(
                        !in_phase(&[Init, Event, Continuous, Terminated]),
                        "fmi3GetEventIndicators out of its modes",
                    );
                    note(ni != 0, "the model has no event indicators");
                    (
                        fmu.f::<GetArray>("fmi3GetEventIndicators")(c, buf.as_mut_ptr(), ni),
                        "fmi3GetEventIndicators",
                    )
                }
                k @ 10..=11 => {
                    let (name, count) = if k == 10 {
                        ("fmi3GetNumberOfContinuousStates", nx)
                    } else {
                        ("fmi3GetNumberOfEventIndicators", 0)
                    };
                    let mut got = usize::MAX;
                    note(n % 13 == 12, "a NULL count");
                    legal = me
                        && why.is_none()
                        && matches!(phase, Instantiated | Init | Event | Continuous | Terminated);
                    let p: *mut usize = if n % 13 == 12 { null_mut() } else { &mut got };
                    let st = fmu.f::<GetNumber>(name)(c, p);
                    if done(st) {
                        assert_eq!(got, count, "{name}");
                    }
                    (st, name)
                }
                12 => {
                    self.revisit(s, val, before);
                    return;
                }
                _ => {
                    self.instantiate_me(n);
                    return;
                }
            }
        };
        self.check(s, st, before, why, what);
        if legal {
            assert!(
                done(st),
                "{what}: a legal call failed in {phase:?}: {:?}",
                self.slots[s].inst.last_error()
            );
        }
        self.after_me(s, st, why, next);
    }

    /// Counts a Model Exchange call and moves the oracle's mode: to `next` on success; to
    /// [`Phase::Unknown`] when a call the oracle does not refuse fails.
    fn after_me(&mut self, s: usize, st: c_int, why: Option<&str>, next: Option<Phase>) {
        self.stats.me_fn_calls += 1;
        self.stats.me_ok += usize::from(done(st));
        let slot = &mut self.slots[s];
        if done(st) {
            if let Some(p) = next {
                slot.phase = p;
            }
        } else if why.is_none() && slot.me {
            slot.phase = Phase::Unknown;
        }
    }

    /// States and times forward and backward (Continuous-Time Mode of a Model Exchange
    /// instance): the derivatives at the current time and states, then at a later time and
    /// other states, then at the first ones again, which must give the first derivatives
    /// bitwise (the right-hand side is a function of the time, the states, the inputs and
    /// the parameters only).
    fn revisit(&mut self, s: usize, val: u16, before: usize) {
        let fmu = self.fmu;
        let nx = self.nx;
        let slot = &self.slots[s];
        if !(slot.me && slot.phase == Phase::Continuous) {
            return;
        }
        let (c, t0) = (slot.inst.c, slot.time);
        let mut x0 = vec![0.0; nx];
        let mut d0 = vec![0.0; nx];
        let mut d1 = vec![0.0; nx];
        let dt = [1e-3, 0.37, 5.0][val as usize % 3];
        let dx = [1e-3, -0.5, 10.0][val as usize / 3 % 3];
        let mut x1 = vec![0.0; nx];
        // SAFETY: a live instance; arrays of nx values.
        unsafe {
            let get_x = fmu.f::<GetArray>("fmi3GetContinuousStates");
            let get_d = fmu.f::<GetArray>("fmi3GetContinuousStateDerivatives");
            let set_x = fmu.f::<SetArray>("fmi3SetContinuousStates");
            let set_t = fmu.f::<SetTime>("fmi3SetTime");
            let ok = |h: &mut Self, st: c_int, what: &str| -> bool {
                h.check(s, st, before, None, what);
                h.stats.me_fn_calls += 1;
                h.stats.me_ok += usize::from(done(st));
                if !done(st) {
                    h.slots[s].phase = Phase::Unknown;
                }
                done(st)
            };
            if !(ok(
                self,
                get_x(c, x0.as_mut_ptr(), nx),
                "fmi3GetContinuousStates",
            ) && ok(
                self,
                get_d(c, d0.as_mut_ptr(), nx),
                "fmi3GetContinuousStateDerivatives",
            )) {
                return;
            }
            for (k, x) in x1.iter_mut().enumerate() {
                *x = x0[k] + dx * (k + 1) as f64 / nx as f64;
            }
            if !(ok(self, set_t(c, t0 + dt), "fmi3SetTime forward")
                && ok(
                    self,
                    set_x(c, x1.as_ptr(), nx),
                    "fmi3SetContinuousStates other",
                )
                && ok(
                    self,
                    get_d(c, d1.as_mut_ptr(), nx),
                    "fmi3GetContinuousStateDerivatives",
                ))
            {
                return;
            }
            assert!(d1.iter().all(|x| x.is_finite()), "derivatives {d1:?}");
            self.slots[s].time = t0 + dt;
            if !(ok(self, set_t(c, t0), "fmi3SetTime back")
                && ok(
                    self,
                    set_x(c, x0.as_ptr(), nx),
                    "fmi3SetContinuousStates back",
                )
                && ok(
                    self,
                    get_d(c, d1.as_mut_ptr(), nx),
                    "fmi3GetContinuousStateDerivatives",
                ))
            {
                return;
            }
            self.slots[s].time = t0;
            let bits = |x: &[f64]| x.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
            assert_eq!(
                bits(&d1),
                bits(&d0),
                "derivatives at time {t0} and the same states, after time {} and other states",
                t0 + dt
            );
            self.stats.revisits += 1;
        }
    }

    /// `fmi3InstantiateModelExchange` with a good or a bad argument (NULL name, foreign or
    /// NULL instantiationToken): a refused one is NULL with the reason logged, a good one is
    /// freed at once.
    fn instantiate_me(&mut self, k: u8) {
        let fmu = self.fmu;
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let env = &*log as *const Log as *mut c_void;
        let guid = fmu.description.guid.as_str();
        let kind = k % 4;
        let (name, token): (Option<&CStr>, Option<&str>) = match kind {
            0 => (Some(c"fuzz-me"), Some(guid)),
            1 => (None, Some(guid)),
            2 => (
                Some(c"fuzz-me"),
                Some("{00000000-0000-0000-0000-000000000000}"),
            ),
            _ => (Some(c"fuzz-me"), None),
        };
        let c = fmu.instantiate_me_raw(name, token, env, Some(record));
        self.calls += 1;
        self.stats.me_calls += 1;
        self.stats.me_fn_calls += 1;
        if kind == 0 {
            assert!(
                !c.is_null(),
                "fmi3InstantiateModelExchange: {:?}",
                log.lock()
            );
            self.stats.me_ok += 1;
            // SAFETY: a live instance, freed once.
            unsafe { fmu.f::<Free>("fmi3FreeInstance")(c) };
            self.calls += 1;
            self.stats.me_calls += 1;
        } else {
            assert!(
                c.is_null(),
                "bad Model Exchange instantiation {kind} accepted"
            );
            let l = log.lock().unwrap();
            assert!(
                l.iter()
                    .any(|(st, cat, _)| *st == ERROR && cat == "logStatusError"),
                "refused Model Exchange instantiation {kind} without a logged error"
            );
        }
    }

    fn access_values(&self, a: &Access, resolved: &[(u32, Option<&Variable>)]) -> (usize, usize) {
        let needed: usize = resolved.iter().map(|(_, v)| v.map_or(1, count)).sum();
        let given = (needed as isize + isize::from(a.delta)).max(0) as usize;
        (needed, given)
    }

    fn set(&mut self, s: usize, a: &Access, before: usize) {
        let fmu = self.fmu;
        let c = self.slots[s].inst.c;
        let phase = self.slots[s].phase;
        let resolved: Vec<(u32, Option<&Variable>)> = a.vrs.iter().map(|&x| self.vr(x)).collect();
        let vrs: Vec<u32> = resolved.iter().map(|r| r.0).collect();
        let (needed, n) = self.access_values(a, &resolved);
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][a.ty as usize];
        let mut why = None;
        if (!vrs.is_empty() && a.null_vr) || (n > 0 && a.null_val) {
            why = Some("NULL array with a non-zero count");
        }
        let val = |k: usize| a.vals[k % a.vals.len()] as usize;
        let mut k = 0;
        for (_, var) in &resolved {
            match var {
                None => why = why.or(Some("unknown value reference")),
                Some(v) if v.ty != ty => why = why.or(Some("wrong type")),
                Some(v)
                    if matches!(
                        v.causality.as_str(),
                        "output" | "calculatedParameter" | "independent"
                    ) =>
                {
                    why = why.or(Some(
                        "outputs, calculated parameters and time cannot be set",
                    ))
                }
                Some(v)
                    if v.causality == "parameter"
                        && v.variability == "fixed"
                        && matches!(phase, Phase::Step | Phase::Event | Phase::Continuous) =>
                {
                    why = why.or(Some("fixed parameter after initialization"))
                }
                Some(v) if phase == Phase::Continuous && v.variability != "continuous" => {
                    why = why.or(Some("only continuous inputs in Continuous-Time Mode"))
                }
                Some(v) => {
                    for j in k..k + count(v) {
                        if ty == VarType::Real && REALS[val(j) % REALS.len()].is_nan() {
                            why = why.or(Some("NaN"));
                        }
                    }
                }
            }
            k += var.map_or(1, count);
        }
        if needed != n {
            why = Some("nValues mismatch");
        }
        if ty == VarType::String && a.null_elem && n > 0 && needed == n {
            why = why.or(Some("NULL string element"));
        }
        let vp = if a.null_vr { null() } else { vrs.as_ptr() };
        let nvr = vrs.len();
        // SAFETY: arrays of `nvr` and `n` elements or NULL.
        let st = unsafe {
            match ty {
                VarType::Real => {
                    let v: Vec<f64> = (0..n).map(|k| REALS[val(k) % REALS.len()]).collect();
                    let p = if a.null_val { null() } else { v.as_ptr() };
                    fmu.f::<SetF64>("fmi3SetFloat64")(c, vp, nvr, p, n)
                }
                VarType::Integer => {
                    let v: Vec<i32> = (0..n)
                        .map(|k| {
                            let name = resolved
                                .get(k)
                                .and_then(|r| r.1)
                                .map_or("", |v| v.name.as_str());
                            let pool = integer_pool(name);
                            pool[val(k) % pool.len()]
                        })
                        .collect();
                    let p = if a.null_val { null() } else { v.as_ptr() };
                    fmu.f::<SetI32>("fmi3SetInt32")(c, vp, nvr, p, n)
                }
                VarType::Boolean => {
                    let v: Vec<u8> = (0..n).map(|k| [0, 1, 2, 255][val(k) % 4]).collect();
                    let p = if a.null_val { null() } else { v.as_ptr() };
                    fmu.f::<SetBool>("fmi3SetBoolean")(c, vp, nvr, p, n)
                }
                VarType::String => {
                    let owned: Vec<CString> = (0..n)
                        .map(|k| {
                            CString::new(strings()[val(k) % strings().len()].as_str()).unwrap()
                        })
                        .collect();
                    let mut ptrs: Vec<CStrPtr> = owned.iter().map(|x| x.as_ptr()).collect();
                    if a.null_elem && n > 0 {
                        ptrs[n - 1] = null();
                    }
                    let p = if a.null_val { null() } else { ptrs.as_ptr() };
                    fmu.f::<SetStr>("fmi3SetString")(c, vp, nvr, p, n)
                }
            }
        };
        let what = format!("fmi3Set{ty:?} {vrs:?} nValues {n}");
        let must = if phase == Phase::Unknown {
            why.filter(|w| !w.starts_with("fixed"))
        } else {
            why
        };
        self.check(s, st, before, must, &what);
    }

    fn get(&mut self, s: usize, a: &Access, before: usize) {
        let fmu = self.fmu;
        let slot = &self.slots[s];
        let c = slot.inst.c;
        let (phase, time) = (slot.phase, slot.time);
        let resolved: Vec<(u32, Option<&Variable>)> = a.vrs.iter().map(|&x| self.vr(x)).collect();
        let vrs: Vec<u32> = resolved.iter().map(|r| r.0).collect();
        let (needed, n) = self.access_values(a, &resolved);
        let ty = [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][a.ty as usize];
        let mut why = ((!vrs.is_empty() && a.null_vr) || (n > 0 && a.null_val))
            .then_some("NULL array with a non-zero count");
        for (_, var) in &resolved {
            match var {
                None => why = why.or(Some("unknown value reference")),
                Some(v) if v.ty != ty => why = why.or(Some("wrong type")),
                Some(_) => {}
            }
        }
        if needed != n {
            why = Some("nValues mismatch");
        }
        let what = format!("fmi3Get{ty:?} {vrs:?} nValues {n}");
        let vp = if a.null_vr { null() } else { vrs.as_ptr() };
        let nvr = vrs.len();
        // SAFETY: arrays of `nvr` and `n` elements or NULL.
        unsafe {
            match ty {
                VarType::Real => {
                    let mut v = vec![f64::NAN; n];
                    let p = if a.null_val {
                        null_mut()
                    } else {
                        v.as_mut_ptr()
                    };
                    let st = fmu.f::<GetF64>("fmi3GetFloat64")(c, vp, nvr, p, n);
                    self.check(s, st, before, why, &what);
                    if done(st) {
                        assert!(v.iter().all(|x| x.is_finite()), "{what}: {v:?}");
                        let mut k = 0;
                        for (_, var) in &resolved {
                            let v0 = var.expect("an OK get has declared references");
                            self.stats.array_reads += usize::from(v0.array_len.is_some());
                            if v0.causality == "independent"
                                && matches!(
                                    phase,
                                    Phase::Init
                                        | Phase::Step
                                        | Phase::Terminated
                                        | Phase::Event
                                        | Phase::Continuous
                                )
                            {
                                assert!(
                                    (v[k] - time).abs() <= 1e-9 * time.abs().max(1.0),
                                    "time {} where the oracle has {time} ({phase:?})",
                                    v[k]
                                );
                            }
                            k += count(v0);
                        }
                    }
                }
                VarType::Integer => {
                    let mut v = vec![0i32; n];
                    let p = if a.null_val {
                        null_mut()
                    } else {
                        v.as_mut_ptr()
                    };
                    let st = fmu.f::<GetI32>("fmi3GetInt32")(c, vp, nvr, p, n);
                    self.check(s, st, before, why, &what);
                }
                VarType::Boolean => {
                    let mut v = vec![0xAAu8; n];
                    let p = if a.null_val {
                        null_mut()
                    } else {
                        v.as_mut_ptr()
                    };
                    let st = fmu.f::<GetBool>("fmi3GetBoolean")(c, vp, nvr, p, n);
                    self.check(s, st, before, why, &what);
                    if done(st) {
                        assert!(v.iter().all(|b| *b <= 1), "{what}: {v:?}");
                    }
                }
                VarType::String => {
                    let mut v: Vec<CStrPtr> = vec![null(); n];
                    let p = if a.null_val {
                        null_mut()
                    } else {
                        v.as_mut_ptr()
                    };
                    let st = fmu.f::<GetStr>("fmi3GetString")(c, vp, nvr, p, n);
                    self.check(s, st, before, why, &what);
                    if done(st) {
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
        if self.blobs.is_empty() {
            return;
        }
        let (orig, taken) = self.blobs[blob as usize % self.blobs.len()].clone();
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
                Some("foreign instantiationToken"),
            ),
            5 if !resealed_bodies() => (orig.clone(), None),
            5 => {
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
        let exact = bytes == orig;
        let (st, state) = self.slots[s].inst.deserialize(&bytes);
        self.check(s, st, before, must, "fmi3DeserializeFMUState");
        self.stats.deserialized_ok += usize::from(done(st));
        self.stats.mutated_refused += usize::from(must.is_some() && st == ERROR);
        if done(st) {
            assert!(!state.is_null());
            let t = if exact { taken } else { Taken::unknown() };
            self.slots[s].states.push((state, t));
        }
    }
}

/// The FMI 2.0 value references the FMI 3.0 description does not declare.
fn undeclared(fmi2: &[Variable], fmi3: &[Variable]) -> Vec<u32> {
    fmi2.iter()
        .map(|v| v.value_reference)
        .filter(|r| fmi3.iter().all(|w| w.value_reference != *r))
        .collect()
}

/// Runs random sequences on `fmu` until at least `calls` calls are made (rounds of
/// `remaining / OPS_PER_CASE` sequences, each round seeded from `seed` and its index); the
/// calls made, the sequences run and what they exercised. `me_run`: the Model Exchange run
/// (the second slot a Model Exchange instance, [`me_op`]'s sequences, their own seeds);
/// otherwise the Co-Simulation run on two Co-Simulation instances.
pub(super) fn fuzz(
    fmu: &Fmu3,
    fmi2: &[Variable],
    max_order: i32,
    calls: usize,
    seed: u64,
    me_run: bool,
) -> (usize, usize, Stats) {
    let und = undeclared(fmi2, &fmu.description.variables);
    let nx = if me_run {
        let inst = fmu.instantiate_me();
        let mut nx = 0usize;
        // SAFETY: a live instance, a valid out-pointer.
        let st = unsafe { fmu.f::<GetNumber>("fmi3GetNumberOfContinuousStates")(inst.c, &mut nx) };
        assert_eq!(st, OK, "fmi3GetNumberOfContinuousStates");
        assert!(nx > 0);
        nx
    } else {
        0
    };
    let done = std::cell::Cell::new(0usize);
    let stats = std::cell::Cell::new(Stats::default());
    let mut sequences = 0;
    for round in 0u8.. {
        let remaining = calls.saturating_sub(done.get());
        if remaining == 0 {
            break;
        }
        let cases = remaining.div_ceil(OPS_PER_CASE).max(1);
        sequences += cases;
        let mut seed_bytes = [0u8; 32];
        seed_bytes[..8].copy_from_slice(&seed.to_le_bytes());
        seed_bytes[8] = 3;
        seed_bytes[9] = fmu.description.model_identifier.len() as u8;
        seed_bytes[10] = round;
        seed_bytes[11] = u8::from(me_run);
        let mut runner = TestRunner::new_with_rng(
            Config {
                cases: cases as u32,
                failure_persistence: None,
                ..Config::default()
            },
            TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
        );
        let body = |ops: Vec<(bool, Op)>| {
            let mut h = Harness::new(fmu, &und, max_order, me_run, nx);
            h.run(&ops);
            done.set(done.get() + h.calls);
            let mut total = stats.get();
            total.add(&h.stats);
            stats.set(total);
            Ok(())
        };
        let result = if me_run {
            runner.run(&prop::collection::vec(me_op(), 1..=OPS_PER_CASE), body)
        } else {
            runner.run(&prop::collection::vec(op(), 1..=OPS_PER_CASE), body)
        };
        if let Err(e) = result {
            panic!("{} (round {round}): {e}", fmu.description.model_identifier);
        }
    }
    (done.get(), sequences, stats.get())
}

#[test]
fn fmi3_random_call_sequences_never_crash_and_refusals_are_errors() {
    let calls = super::total_calls();
    let seed = super::seed();
    let start = std::time::Instant::now();
    let runs = [
        (Fmu3::beam(), &fmu_e2e::unpacked().description.variables, 2),
        (
            Fmu3::servo(),
            &fmu_e2e::unpacked_servo().description.variables,
            0,
        ),
    ];
    let mut all = 0;
    for (fmu, fmi2, max_order) in runs {
        let (n, cases, st) = fuzz(fmu, fmi2, max_order, calls / 2, seed, false);
        println!(
            "FMI 3.0 {}: {n} FMI calls in {cases} random sequences (seed {seed}): no crash, \
             every refusal an error, {:.1} s so far",
            fmu.description.model_identifier,
            start.elapsed().as_secs_f64()
        );
        println!("{st:?}");
        assert!(n >= calls / 2, "only {n} calls made");
        assert!(st.inits_ok * 200 >= n, "successful initializations: {st:?}");
        assert!(st.steps_ok * 50 >= n, "successful steps: {st:?}");
        assert!(st.deserialized_ok > 0 && st.mutated_refused > 0, "{st:?}");
        assert!(
            st.restores_compared > 0,
            "no restored state compared: {st:?}"
        );
        all += n;
    }
    println!(
        "FMI 3.0 total: {all} calls in {:.1} s",
        start.elapsed().as_secs_f64()
    );
}

/// The Model Exchange calls of the Model Exchange run: `FMU_FUZZ_ME_CALLS` (default 10,000, the
/// `make test` run), half per FMU.
fn me_calls() -> usize {
    std::env::var("FMU_FUZZ_ME_CALLS")
        .ok()
        .map(|s| {
            s.parse()
                .unwrap_or_else(|e| panic!("FMU_FUZZ_ME_CALLS={s:?}: {e}"))
        })
        .unwrap_or(10_000)
}

/// The Model Exchange run on both FMI 3.0 FMUs: a Co-Simulation and a Model Exchange slot,
/// the Co-Simulation ops and as many Model Exchange calls, until each FMU has had half of
/// [`me_calls`] calls on Model Exchange instances.
#[test]
fn fmi3_model_exchange_random_call_sequences_never_crash_and_refusals_are_errors() {
    let target = me_calls();
    let seed = super::seed();
    let start = std::time::Instant::now();
    let runs = [
        (Fmu3::beam(), &fmu_e2e::unpacked().description.variables, 2),
        (
            Fmu3::servo(),
            &fmu_e2e::unpacked_servo().description.variables,
            0,
        ),
    ];
    let (mut all, mut all_me) = (0, 0);
    for (fmu, fmi2, max_order) in runs {
        // Rounds until the Model Exchange share reaches the target (the other calls are made
        // on the Co-Simulation slot and before initialization).
        let (mut n, mut cases, mut st) = (0, 0, Stats::default());
        let mut round_seed = seed;
        while st.me_calls < target / 2 {
            let want = (target / 2 - st.me_calls) * 3 / 2;
            let (n1, c1, s1) = fuzz(fmu, fmi2, max_order, want.max(1_000), round_seed, true);
            n += n1;
            cases += c1;
            st.add(&s1);
            round_seed = round_seed.wrapping_add(0x9E37_79B9);
        }
        println!(
            "FMI 3.0 Model Exchange {}: {n} FMI calls in {cases} random sequences (seed {seed}), \
             {} on Model Exchange instances, {} Model Exchange function calls: no crash, every \
             refusal an error, {:.1} s so far",
            fmu.description.model_identifier,
            st.me_calls,
            st.me_fn_calls,
            start.elapsed().as_secs_f64()
        );
        println!("{st:?}");
        assert!(st.inits_ok > 0 && st.steps_ok > 0, "{st:?}");
        assert!(
            st.me_ok * 10 >= st.me_fn_calls,
            "successful Model Exchange calls: {st:?}"
        );
        assert!(
            st.continuous_ok * 50 >= st.me_calls,
            "Continuous-Time Mode: {st:?}"
        );
        assert!(st.revisits > 0, "no revisited derivatives: {st:?}");
        assert!(
            st.restores_compared > 0,
            "no restored state compared: {st:?}"
        );
        all += n;
        all_me += st.me_calls;
    }
    println!(
        "FMI 3.0 Model Exchange total: {all} calls, {all_me} Model Exchange calls, in {:.1} s",
        start.elapsed().as_secs_f64()
    );
}
