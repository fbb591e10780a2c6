//! `fmu-run name=value ... [--steps N]`: instantiates the packaged FMU through its C ABI, sets
//! the parameters (typed by modelDescription.xml), initializes and takes N steps of 1 ms
//! (default 10), printing each status and the last logged message. It lets tests run calls
//! that might take the process down (an abort in the FMU) in a child process; the exit code is
//! 0 when the process survived every call, whatever the FMU answered.

use fmu_e2e::abi::{Fmu, Value, OK};
use fmu_e2e::VarType;

fn main() {
    let mut steps = 10usize;
    let mut params = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--steps" {
            let n = args.next().expect("--steps N");
            steps = n.parse().unwrap_or_else(|e| panic!("--steps {n:?}: {e}"));
            continue;
        }
        let (name, value) = a
            .split_once('=')
            .unwrap_or_else(|| panic!("expected name=value, got {a:?}"));
        params.push((name.to_owned(), value.to_owned()));
    }
    let fmu = Fmu::get();
    let inst = fmu.instantiate();
    let last = |inst: &fmu_e2e::abi::Instance<'_>| {
        inst.log
            .lock()
            .unwrap()
            .last()
            .map(|m| m.2.clone())
            .unwrap_or_default()
    };
    println!("setupExperiment: {}", inst.setup(0.0, None));
    println!(
        "enterInitializationMode: {}",
        inst.call0("fmi2EnterInitializationMode")
    );
    for (name, text) in &params {
        let var = fmu.description.var(name).unwrap_or_else(|e| panic!("{e}"));
        let value = match var.ty {
            VarType::Real => Value::Real(text.parse().unwrap_or_else(|e| panic!("{name}: {e}"))),
            VarType::Integer => {
                Value::Integer(text.parse().unwrap_or_else(|e| panic!("{name}: {e}")))
            }
            VarType::Boolean => Value::Boolean(text == "true" || text == "1"),
            VarType::String => Value::String(text.clone()),
        };
        let s = inst.set(name, &value);
        println!(
            "set {name} = {text}: {s} {}",
            if s == OK { String::new() } else { last(&inst) }
        );
    }
    let s = inst.call0("fmi2ExitInitializationMode");
    println!(
        "exitInitializationMode: {s} {}",
        if s == OK { String::new() } else { last(&inst) }
    );
    if s == OK {
        let mut t = 0.0;
        for k in 0..steps {
            let next = (k + 1) as f64 * 1e-3;
            let s = inst.step(t, next - t);
            if s != OK {
                println!("doStep at {t}: {s} {}", last(&inst));
                break;
            }
            t = next;
        }
        println!("steps done: t = {t}");
    }
}
