//! Wall-clock cost of the hot calls through the C ABI, default model, 1 ms steps: `fmi2DoStep`
//! during the move (t in [0, 3) s), `fmi2DoStep` at rest after it, and `fmi2GetReal` of the ten
//! most plotted outputs (the `PLOTTED` list of the `do_step` bench) right after each step of the
//! move (and of the first eight of them, without the two residual norms, over the next 3000
//! steps, 3 s to 6 s: at rest). Every call is timed alone; prints one JSON line: the median call over `reps`
//! repetitions, ns, less the median cost of reading the clock (robust to the preemptions of a
//! loaded machine, which a mean is not). It uses only the C ABI, so the same file measures any commit. A second argument
//! `move`, `rest` or `read` runs that part alone: under callgrind
//! `--toggle-collect=fmi2DoStep` (or `fmi2GetReal`) then counts the instructions of those calls
//! (3000 steps of the move, 20,000 at rest, 3000 reads):
//!
//!     cargo run --release -p moving-beam-fmu --example hotpath -- 15
//!     valgrind --tool=callgrind --toggle-collect=fmi2DoStep target/release/examples/hotpath 1 move

use std::ffi::{c_char, c_int, c_void, CString};
use std::time::Instant;

use fmi2::c_types::{CallbackFunctions, CallbackLogger, Fmi2Component, FMI2_CO_SIMULATION};
use fmi2::fmu_core::Model;
use MovingCantileverBeam::__fmi2_exports as abi;
use MovingCantileverBeam::MovingBeam;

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
const H: f64 = 1e-3;
const MOVE_STEPS: u64 = 3000;
const REST_STEPS: u64 = 20_000;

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

fn initialized(cb: &CallbackFunctions, guid: &CString) -> Fmi2Component {
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe {
        let c = abi::fmi2Instantiate(
            c"hotpath".as_ptr(),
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

fn step(c: Fmi2Component, k: u64) {
    // SAFETY: live instance, communication point = end of the previous step.
    assert_eq!(unsafe { abi::fmi2DoStep(c, k as f64 * H, H, 1) }, 0);
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Time `f` alone, ns.
fn timed(f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    start.elapsed().as_nanos() as f64
}

fn main() {
    let reps: usize = std::env::args()
        .nth(1)
        .map_or(15, |a| a.parse().expect("a repetition count"));
    let only = std::env::args().nth(2);
    let runs = |part: &str| only.as_deref().is_none_or(|o| o == part);
    // SAFETY: x86-64 / aarch64 Linux: the variadic logger call lands in this 6-argument function.
    let log: CallbackLogger = unsafe { std::mem::transmute::<Logger6, CallbackLogger>(silent) };
    let cb = CallbackFunctions {
        logger: Some(log),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let guid = CString::new(MovingBeam::DEFINITION.guid()).unwrap();
    let plotted: Vec<u32> = PLOTTED
        .iter()
        .map(|n| {
            MovingBeam::DEFINITION
                .variable_by_name(n)
                .expect("in the table")
                .value_reference
        })
        .collect();
    let mut ten = [0.0; 10];
    // Every call timed alone: the median is what one call costs when the process is not
    // preempted (the machine may be loaded), less the clock's own cost.
    let clock = median((0..10_000).map(|_| timed(|| ())).collect());
    let (mut moving, mut rest, mut read) = (Vec::new(), Vec::new(), Vec::new());
    // The same read without the two residual norms (the first eight of `PLOTTED`).
    let mut read8 = Vec::new();
    for _ in 0..reps {
        if runs("move") || runs("rest") {
            let c = initialized(&cb, &guid);
            for k in 0..MOVE_STEPS {
                moving.push(timed(|| step(c, k)));
            }
            if runs("rest") {
                for k in MOVE_STEPS..MOVE_STEPS + REST_STEPS {
                    rest.push(timed(|| step(c, k)));
                }
            }
            // SAFETY: freed exactly once.
            unsafe { abi::fmi2FreeInstance(c) };
        }
        if runs("read") {
            let c = initialized(&cb, &guid);
            for k in 0..MOVE_STEPS {
                step(c, k);
                // SAFETY: live instance, buffers of matching length.
                let t = timed(|| unsafe {
                    assert_eq!(
                        abi::fmi2GetReal(c, plotted.as_ptr(), 10, ten.as_mut_ptr()),
                        0
                    );
                });
                read.push(t);
            }
            // SAFETY: freed exactly once.
            unsafe { abi::fmi2FreeInstance(c) };
        }
        if runs("read8") {
            let c = initialized(&cb, &guid);
            for k in 0..MOVE_STEPS {
                step(c, k);
            }
            for k in MOVE_STEPS..2 * MOVE_STEPS {
                step(c, k);
                // SAFETY: live instance, buffers of matching length.
                let t = timed(|| unsafe {
                    assert_eq!(
                        abi::fmi2GetReal(c, plotted.as_ptr(), 8, ten.as_mut_ptr()),
                        0
                    );
                });
                read8.push(t);
            }
            // SAFETY: freed exactly once.
            unsafe { abi::fmi2FreeInstance(c) };
        }
    }
    let net = |v: Vec<f64>| (median(v) - clock).max(0.0);
    println!(
        "{{\"reps\": {reps}, \"clock_ns\": {clock:.1}, \"do_step_move_ns\": {:.1}, \
         \"do_step_rest_ns\": {:.1}, \"get_real_10_ns\": {:.1}, \"get_real_8_ns\": {:.1}}}",
        net(moving),
        net(rest),
        net(read),
        net(read8)
    );
}
