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
    /// After a refused or failed call whose effect the oracle does not model.
    Unknown,
}

/// What the oracle knows of an FMU state: the slot's phase, time and stop time when it was
/// taken, and the bits of every Float64 value then (`None`: not readable, or not known).
#[derive(Debug, Clone)]
struct Taken {
    phase: Phase,
    time: f64,
    stop: Option<f64>,
    values: Option<Vec<u64>>,
}

impl Taken {
    fn unknown() -> Taken {
        Taken {
            phase: Phase::Unknown,
            time: f64::NAN,
            stop: None,
            values: None,
        }
    }
}

struct Slot<'a> {
    inst: Instance3<'a>,
    phase: Phase,
    time: f64,
    stop: Option<f64>,
    states: Vec<(State, Taken)>,
}

fn new_slot(fmu: &Fmu3) -> Slot<'_> {
    Slot {
        inst: fmu.instantiate(),
        phase: Phase::Instantiated,
        time: 0.0,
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
    fn new(fmu: &'a Fmu3, undeclared: &'a [u32], max_order: i32) -> Self {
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
            slots: [new_slot(fmu), new_slot(fmu)],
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
                        slot.stop = stop;
                    }
                }
                Op::ExitInit => {
                    let st = self.slots[s].inst.call0("fmi3ExitInitializationMode");
                    let must = (known && phase != Phase::Init).then_some("out of order");
                    self.check(s, st, before, must, "fmi3ExitInitializationMode");
                    self.stats.inits_ok += usize::from(done(st));
                    self.slots[s].phase = match st {
                        _ if done(st) => Phase::Step,
                        _ if phase == Phase::Init => Phase::Unknown,
                        _ => phase,
                    };
                }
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
                        slot.stop = None;
                    }
                }
                Op::FreeAndInstantiate => {
                    let slot = &mut self.slots[s];
                    for (st, _) in std::mem::take(&mut slot.states) {
                        assert_eq!(slot.inst.free_state(st), OK);
                    }
                    self.slots[s] = new_slot(fmu);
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
        let must = if which != 0 {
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
        let st = self.slots[s].inst.set_state(state);
        self.check(s, st, before, None, "fmi3SetFMUState");
        if !done(st) {
            return;
        }
        let slot = &mut self.slots[s];
        slot.phase = taken.phase;
        slot.time = taken.time;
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
                        && phase == Phase::Step =>
                {
                    why = why.or(Some("fixed parameter in Step Mode"))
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
                                && matches!(phase, Phase::Init | Phase::Step | Phase::Terminated)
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
/// calls made, the sequences run and what they exercised.
pub(super) fn fuzz(
    fmu: &Fmu3,
    fmi2: &[Variable],
    max_order: i32,
    calls: usize,
    seed: u64,
) -> (usize, usize, Stats) {
    let und = undeclared(fmi2, &fmu.description.variables);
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
        let mut runner = TestRunner::new_with_rng(
            Config {
                cases: cases as u32,
                failure_persistence: None,
                ..Config::default()
            },
            TestRng::from_seed(RngAlgorithm::ChaCha, &seed_bytes),
        );
        let result = runner.run(&prop::collection::vec(op(), 1..=OPS_PER_CASE), |ops| {
            let mut h = Harness::new(fmu, &und, max_order);
            h.run(&ops);
            done.set(done.get() + h.calls);
            let mut total = stats.get();
            total.add(&h.stats);
            stats.set(total);
            Ok(())
        });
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
        let (n, cases, st) = fuzz(fmu, fmi2, max_order, calls / 2, seed);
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
