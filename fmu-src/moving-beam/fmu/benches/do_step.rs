//! `fmi2DoStep` through the exported C ABI (the code the cdylib exports), planner-driven default
//! model at 1 ms steps during the move (t in [0, 3) s) and at rest after it (t >= 3 s);
//! `fmi2GetReal` of the ten most plotted outputs ([`PLOTTED`]) once right after every step and
//! repeatedly at one state, and of every output; `fmi2ExitInitializationMode` (planner and plant
//! construction). It uses only the C ABI, so the same file measures any commit:
//!
//!     cargo bench -p moving-beam-fmu --bench do_step
// criterion_main! writes an undocumented `main`.
#![allow(missing_docs)]

use std::ffi::{c_char, c_int, c_void, CString};
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use fmi2::c_types::{CallbackFunctions, CallbackLogger, Fmi2Component, FMI2_CO_SIMULATION};
use fmi2::fmu_core::{Causality, Model, VarType};
use MovingCantileverBeam::__fmi2_exports as abi;
use MovingCantileverBeam::MovingBeam;

/// The ten outputs the examples, tests and documentation read most often (counted over
/// `examples/`, `tests/python/`, `docs/` and the README): what a user plots.
const PLOTTED: [&str; 10] = [
    "tip.position",
    "drive.position",
    "ff.position",
    "ff.velocity",
    "ff.acceleration",
    "ff.tipPosition",
    "beam.vibrationEnergy",
    "base.force",
    "beam.normH2",
    "beam.velocityNormL2",
];

/// Communication step, s.
const H: f64 = 1e-3;
/// Steps of the move (t in [0, 3) s at 1 ms).
const MOVE_STEPS: u64 = 3000;

extern "C" fn silent(
    _: *mut c_void,
    _: *const c_char,
    _: c_int,
    _: *const c_char,
    _: *const c_char,
    _: *const c_char,
) {
}

type Logger6 =
    extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);

fn callbacks() -> CallbackFunctions {
    // SAFETY: x86-64 / aarch64 Linux: the variadic logger call lands in this 6-argument function.
    let log: CallbackLogger = unsafe { std::mem::transmute::<Logger6, CallbackLogger>(silent) };
    CallbackFunctions {
        logger: Some(log),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    }
}

fn initialized(cb: &CallbackFunctions, guid: &CString) -> Fmi2Component {
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        let c = abi::fmi2Instantiate(
            c"bench".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            cb,
            0,
            0,
        );
        assert!(!c.is_null());
        assert_eq!(abi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), 0);
        assert_eq!(abi::fmi2EnterInitializationMode(c), 0);
        assert_eq!(abi::fmi2ExitInitializationMode(c), 0);
        c
    }
}

/// One 1 ms step of `inst` from step index `k`.
fn step(inst: Fmi2Component, k: u64) {
    // SAFETY: live instance, communication point = end of the previous step.
    assert_eq!(unsafe { abi::fmi2DoStep(inst, k as f64 * H, H, 1) }, 0);
}

/// `iters` timed steps over fresh instances, each first stepped untimed over `skip` steps and
/// then timed over at most `per_instance` steps; `read` runs after every timed step and
/// returns the time it wants counted instead of the step's (`None`: count the step).
fn timed_steps(
    cb: &CallbackFunctions,
    guid: &CString,
    iters: u64,
    skip: u64,
    per_instance: u64,
    mut read: impl FnMut(Fmi2Component) -> Option<Duration>,
) -> Duration {
    let mut total = Duration::ZERO;
    let mut done = 0;
    while done < iters {
        let inst = initialized(cb, guid);
        for k in 0..skip {
            step(inst, k);
        }
        let n = (iters - done).min(per_instance);
        for k in skip..skip + n {
            let start = Instant::now();
            step(inst, k);
            let stepped = start.elapsed();
            total += read(inst).unwrap_or(stepped);
        }
        // SAFETY: freed exactly once.
        unsafe { abi::fmi2FreeInstance(inst) };
        done += n;
    }
    total
}

/// The same loops without a clock read per step (the clock costs about 20 ns a call).
fn steps_only(cb: &CallbackFunctions, guid: &CString, iters: u64, skip: u64, per: u64) -> Duration {
    let mut total = Duration::ZERO;
    let mut done = 0;
    while done < iters {
        let inst = initialized(cb, guid);
        for k in 0..skip {
            step(inst, k);
        }
        let n = (iters - done).min(per);
        let start = Instant::now();
        for k in skip..skip + n {
            step(inst, k);
        }
        total += start.elapsed();
        // SAFETY: freed exactly once.
        unsafe { abi::fmi2FreeInstance(inst) };
        done += n;
    }
    total
}

fn vrs(names: &[&str]) -> Vec<u32> {
    names
        .iter()
        .map(|n| {
            MovingBeam::DEFINITION
                .variable_by_name(n)
                .unwrap_or_else(|| panic!("{n} is in the table"))
                .value_reference
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let cb = callbacks();
    let guid = CString::new(MovingBeam::DEFINITION.guid()).unwrap();
    let outputs: Vec<u32> = MovingBeam::DEFINITION
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && v.var_type() == VarType::Real)
        .map(|v| v.value_reference)
        .collect();
    let mut values = vec![0.0; outputs.len()];
    let plotted = vrs(&PLOTTED);
    let mut ten = [0.0; PLOTTED.len()];

    c.bench_function("fmi2DoStep, 1 ms, during the move (default model)", |b| {
        b.iter_custom(|iters| steps_only(&cb, &guid, iters, 0, MOVE_STEPS))
    });
    // After the move (t >= 3 s) the cart is at rest; one instance steps on for 10^6 steps.
    c.bench_function(
        "fmi2DoStep, 1 ms, at rest after the move (default model)",
        |b| b.iter_custom(|iters| steps_only(&cb, &guid, iters, MOVE_STEPS, 1_000_000)),
    );
    // The read a master makes after every step: the outputs' first evaluation at a new state
    // (the clock around each call is counted, about 20 ns).
    c.bench_function(
        "fmi2GetReal of the 10 plotted outputs, after each step of the move",
        |b| {
            b.iter_custom(|iters| {
                timed_steps(&cb, &guid, iters, 0, MOVE_STEPS, |inst| {
                    let start = Instant::now();
                    // SAFETY: live instance and buffers of matching length.
                    let s = unsafe {
                        abi::fmi2GetReal(inst, plotted.as_ptr(), plotted.len(), ten.as_mut_ptr())
                    };
                    let t = start.elapsed();
                    assert_eq!(s, 0);
                    Some(t)
                })
            })
        },
    );
    let inst = initialized(&cb, &guid);
    for k in 0..1500 {
        step(inst, k);
    }
    c.bench_function(
        "fmi2GetReal of the 10 plotted outputs, repeated at t = 1.5 s",
        |b| {
            b.iter(|| {
                // SAFETY: live instance and buffers of matching length.
                unsafe { abi::fmi2GetReal(inst, plotted.as_ptr(), plotted.len(), ten.as_mut_ptr()) }
            })
        },
    );
    c.bench_function("fmi2GetReal of every output, repeated at t = 1.5 s", |b| {
        b.iter(|| {
            // SAFETY: live instance and buffers of matching length.
            unsafe { abi::fmi2GetReal(inst, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()) }
        })
    });
    // SAFETY: freed exactly once.
    unsafe { abi::fmi2FreeInstance(inst) };
    c.bench_function("instantiate + exit initialization + free", |b| {
        b.iter(|| {
            let c = initialized(&cb, &guid);
            // SAFETY: freed exactly once.
            unsafe { abi::fmi2FreeInstance(c) };
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
