//! Every Real, Integer and Boolean output (and the Real outputs' first and second derivatives
//! where the table has them) at every communication point of a set of runs through the C ABI,
//! printed as the bits of each value (hexadecimal), one line per communication point. Two
//! builds print the same text exactly when every output is bitwise the same:
//!
//!     cargo run --release -p moving-beam-fmu --example dump_outputs > a.txt
//!
//! The runs: the default experiment (paper Example 1), paper Example 2 (`planner.y0 = 1 + 10
//! t^2 exp(-2t)`), a `planner.schedule` with `cmd.position` commands given mid-move and an FMU
//! state saved and restored, a minimal-time move (`planner.timing = minimal` within limits), a
//! shaped input (`ff.method = zvd`), and `planner.drivesCart = false` with the `cart.*` inputs
//! and the acceleration's input derivatives set at every communication point; each at 1 ms and
//! at 10 ms steps, and the default experiment once more with the outputs read only every 7th
//! step (outputs that are computed when read must not depend on which points were read).
//! The first three lines (`## real`, `## integer`, `## boolean`) name the columns.

use std::ffi::{c_char, c_int, c_void, CString};
use std::fmt::Write as _;

use fmi2::c_types::{CallbackFunctions, CallbackLogger, Fmi2Component, FMI2_CO_SIMULATION};
use fmi2::fmu_core::{Causality, Model, VarType};
use MovingCantileverBeam::__fmi2_exports as abi;
use MovingCantileverBeam::MovingBeam;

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

/// A parameter or input value to set.
#[derive(Clone, Copy)]
enum Value {
    Real(f64),
    Int(i32),
    Bool(bool),
    Str(&'static str),
}

/// Parameters and their values, set before initialization.
type Params = Vec<(&'static str, Value)>;

/// One run: parameters set before initialization, the stop time, the step, the read stride,
/// and what happens at the communication points.
struct Run {
    name: &'static str,
    params: Params,
    stop: f64,
    h: f64,
    stride: u64,
    events: Events,
}

#[derive(Clone, Copy)]
enum Events {
    None,
    /// `cmd.position` set at given steps, an FMU state saved at one step and restored later.
    Commands,
    /// The cart inputs and input derivatives of a smooth motion set at every point.
    Inputs,
}

fn vr(name: &str) -> u32 {
    MovingBeam::DEFINITION
        .variable_by_name(name)
        .unwrap_or_else(|| panic!("{name} is in the table"))
        .value_reference
}

/// Set `name` to `v`; the status must be OK or warning.
unsafe fn set(c: Fmi2Component, name: &str, v: Value) {
    let r = [vr(name)];
    // SAFETY: live instance, one value reference and one value.
    let s = unsafe {
        match v {
            Value::Real(x) => abi::fmi2SetReal(c, r.as_ptr(), 1, &x),
            Value::Int(x) => abi::fmi2SetInteger(c, r.as_ptr(), 1, &x),
            Value::Bool(x) => abi::fmi2SetBoolean(c, r.as_ptr(), 1, &c_int::from(x)),
            Value::Str(x) => {
                let cs = CString::new(x).unwrap();
                abi::fmi2SetString(c, r.as_ptr(), 1, &cs.as_ptr())
            }
        }
    };
    assert!(s <= 1, "setting {name}: status {s}");
}

/// The smooth cart motion of the `Inputs` runs at `t`: position, velocity, acceleration, jerk,
/// snap (m .. m/s^4); the snap is zero on every fourth step so both the linear and the
/// polynomial input steps run.
fn inputs_at(t: f64, k: u64) -> [f64; 5] {
    let w = 3.0;
    let (s, c) = (w * t).sin_cos();
    let snap = if k % 4 == 3 {
        0.0
    } else {
        0.02 * w.powi(4) * s
    };
    [
        0.02 * s,
        0.02 * w * c,
        -0.02 * w * w * s,
        -0.02 * w.powi(3) * c,
        snap,
    ]
}

struct Outputs {
    real: Vec<u32>,
    int: Vec<u32>,
    boolean: Vec<u32>,
    /// Real outputs with output derivatives (orders 1 and 2).
    derivative: Vec<u32>,
}

fn outputs() -> Outputs {
    let of = |ty: VarType| -> Vec<u32> {
        MovingBeam::DEFINITION
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.var_type() == ty)
            .map(|v| v.value_reference)
            .collect()
    };
    let derivative = [
        "drive.position",
        "drive.velocity",
        "drive.acceleration",
        "ff.position",
        "ff.velocity",
        "ff.acceleration",
    ]
    .iter()
    .map(|n| vr(n))
    .collect();
    Outputs {
        real: of(VarType::Real),
        int: of(VarType::Integer),
        boolean: of(VarType::Boolean),
        derivative,
    }
}

/// The names of the columns: `## real` with the Real outputs and then each output derivative
/// (`name'` order 1, `name''` order 2), `## integer`, `## boolean`, in the order of [`dump`].
fn header(o: &Outputs) -> String {
    let name = |r: &u32| {
        MovingBeam::DEFINITION
            .variables
            .iter()
            .find(|v| v.value_reference == *r && v.causality == Causality::Output)
            .map_or("?", |v| v.name)
            .to_string()
    };
    let real: Vec<String> = o
        .real
        .iter()
        .map(name)
        .chain(o.derivative.iter().map(|r| name(r) + "'"))
        .chain(o.derivative.iter().map(|r| name(r) + "''"))
        .collect();
    let list = |v: &[u32]| v.iter().map(name).collect::<Vec<_>>().join(" ");
    format!(
        "## real {}\n## integer {}\n## boolean {}\n",
        real.join(" "),
        list(&o.int),
        list(&o.boolean)
    )
}

/// One line: the time's bits and every output's.
unsafe fn dump(c: Fmi2Component, o: &Outputs, t: f64, line: &mut String) {
    let mut r = vec![0.0; o.real.len()];
    let mut i = vec![0; o.int.len()];
    let mut b = vec![0; o.boolean.len()];
    let n = o.derivative.len();
    let mut d = vec![0.0; 2 * n];
    let dvr: Vec<u32> = o.derivative.iter().chain(&o.derivative).copied().collect();
    let orders: Vec<c_int> = (0..2 * n).map(|k| 1 + (k / n) as c_int).collect();
    // SAFETY: live instance, arrays of the lengths passed.
    unsafe {
        assert_eq!(
            abi::fmi2GetReal(c, o.real.as_ptr(), r.len(), r.as_mut_ptr()),
            0
        );
        assert_eq!(
            abi::fmi2GetInteger(c, o.int.as_ptr(), i.len(), i.as_mut_ptr()),
            0
        );
        assert_eq!(
            abi::fmi2GetBoolean(c, o.boolean.as_ptr(), b.len(), b.as_mut_ptr()),
            0
        );
        assert_eq!(
            abi::fmi2GetRealOutputDerivatives(
                c,
                dvr.as_ptr(),
                dvr.len(),
                orders.as_ptr(),
                d.as_mut_ptr()
            ),
            0
        );
    }
    let _ = write!(line, "{:016x}", t.to_bits());
    for x in r.iter().chain(&d) {
        let _ = write!(line, " {:016x}", x.to_bits());
    }
    for x in &i {
        let _ = write!(line, " {x}");
    }
    for x in &b {
        let _ = write!(line, " {x}");
    }
    line.push('\n');
}

unsafe fn run(cb: &CallbackFunctions, guid: &CString, o: &Outputs, run: &Run) -> String {
    let mut out = format!("# {} h = {} stride {}\n", run.name, run.h, run.stride);
    // SAFETY (whole body): a live instance from fmi2Instantiate, freed once at the end.
    unsafe {
        let c = abi::fmi2Instantiate(
            c"dump".as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            cb,
            0,
            0,
        );
        assert!(!c.is_null());
        for &(name, v) in &run.params {
            set(c, name, v);
        }
        assert_eq!(abi::fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, run.stop), 0);
        assert_eq!(abi::fmi2EnterInitializationMode(c), 0);
        assert!(abi::fmi2ExitInitializationMode(c) <= 1);
        let steps = (run.stop / run.h).round() as u64;
        let mut saved: fmi2::c_types::Fmi2FmuState = std::ptr::null_mut();
        let at = |x: f64| (x / run.h).round() as u64;
        dump(c, o, 0.0, &mut out);
        let mut k = 0;
        let mut restored = false;
        while k < steps {
            let t = k as f64 * run.h;
            match run.events {
                Events::None => {}
                Events::Commands => {
                    if k == at(0.8) || k == at(2.3) {
                        set(
                            c,
                            "cmd.position",
                            Value::Real(if k == at(0.8) { -0.2 } else { 0.15 }),
                        );
                    }
                    if k == at(1.2) && !restored {
                        assert_eq!(abi::fmi2GetFMUstate(c, &mut saved), 0);
                    }
                    if k == at(1.5) && !restored {
                        assert_eq!(abi::fmi2SetFMUstate(c, saved), 0);
                        assert_eq!(abi::fmi2FreeFMUstate(c, &mut saved), 0);
                        restored = true;
                        k = at(1.2);
                        let _ = writeln!(out, "# restored to step {k}");
                        continue;
                    }
                }
                Events::Inputs => {
                    let d = inputs_at(t, k);
                    let r = [
                        vr("cart.position"),
                        vr("cart.velocity"),
                        vr("cart.acceleration"),
                    ];
                    assert_eq!(abi::fmi2SetReal(c, r.as_ptr(), 3, d.as_ptr()), 0);
                    let a = [r[2], r[2]];
                    let orders: [c_int; 2] = [1, 2];
                    assert_eq!(
                        abi::fmi2SetRealInputDerivatives(
                            c,
                            a.as_ptr(),
                            2,
                            orders.as_ptr(),
                            d[3..].as_ptr()
                        ),
                        0
                    );
                }
            }
            let s = abi::fmi2DoStep(c, t, run.h, 1);
            assert!(s <= 1, "{} step {k}: status {s}", run.name);
            k += 1;
            if k % run.stride == 0 || k == steps {
                dump(c, o, k as f64 * run.h, &mut out);
            }
        }
        abi::fmi2FreeInstance(c);
    }
    out
}

fn main() {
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
    let o = outputs();
    use Value::*;
    let cases: Vec<(&'static str, Params, Events)> = vec![
        ("default experiment (paper Example 1)", vec![], Events::None),
        (
            "paper Example 2",
            vec![("planner.y0", Str("1 + 10*t^2*exp(-2*t)"))],
            Events::None,
        ),
        (
            "schedule with commands mid-move and a state restore",
            vec![("planner.schedule", Str("0.5:0.1; 1.0:0.4; 3.1:-0.1"))],
            Events::Commands,
        ),
        (
            "minimal timing",
            vec![
                ("planner.timing", Str("minimal")),
                ("limits.velocity", Real(0.5)),
                ("limits.acceleration", Real(2.0)),
                ("limits.jerk", Real(20.0)),
            ],
            Events::None,
        ),
        (
            "shaped ff.method = zvd",
            vec![("ff.method", Str("zvd")), ("ff.shapedModes", Int(2))],
            Events::None,
        ),
        (
            "drivesCart = false with inputs",
            vec![
                ("planner.drivesCart", Bool(false)),
                ("beam.damping", Real(0.01)),
            ],
            Events::Inputs,
        ),
    ];
    let mut text = header(&o);
    for (name, params, events) in cases {
        for h in [1e-3, 1e-2] {
            let r = Run {
                name,
                params: params.clone(),
                stop: 4.0,
                h,
                stride: 1,
                events,
            };
            // SAFETY: callbacks and GUID outlive the run.
            text += &unsafe { run(&cb, &guid, &o, &r) };
        }
    }
    let sparse = Run {
        name: "default experiment, read every 7th step",
        params: vec![],
        stop: 4.0,
        h: 1e-3,
        stride: 7,
        events: Events::None,
    };
    // SAFETY: as above.
    text += &unsafe { run(&cb, &guid, &o, &sparse) };
    print!("{text}");
}
