//! The packaged FMU run through the Rust `fmi` crate's importer (crates.io `fmi` 0.8), an
//! importer written independently of this project: it unpacks the archive, parses
//! `modelDescription.xml` with its own schema and loads the binary.
//!
//! Checked: the importer accepts the archive and reads the default experiment; the default run
//! (0..4 s, 1 ms steps) moves the tip from 0.3 m to 0 and leaves the beam at rest; the run
//! agrees with fmpy's (a second independent importer, `fmpy_reference.py`) to 1e-12 at every
//! communication point; parameters set through the importer take effect.
//!
//! The FMI 3.0 FMUs go through the same crate's FMI 3.0 importer ([`fmi3`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiImport;
use fmu_e2e::{fmu_path, python, target_dir};

#[path = "fmi_importer/fmi3.rs"]
mod fmi3;

/// Columns compared with fmpy, after `time`.
const COLUMNS: [&str; 4] = [
    "tip.position",
    "tip.velocity",
    "base.force",
    "beam.vibrationEnergy",
];
/// Agreement required between the two importers, in each column's unit (m, m/s, N, J).
const AGREEMENT: f64 = 1e-12;
/// "At rest": vibration energy bound after the move, J.
const REST_ENERGY: f64 = 1e-12;

fn import() -> Fmi2Import {
    let fmu = fmu_path().unwrap_or_else(|e| panic!("{e}"));
    fmi::import::from_path(&fmu).unwrap_or_else(|e| {
        panic!(
            "the fmi 0.8 importer refuses {}: {e} ({e:?})",
            fmu.display()
        )
    })
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .value_reference
}

/// One run's samples: `time` then the [`COLUMNS`], one row per communication point.
type Table = Vec<[f64; 5]>;

/// Runs `inst` (already instantiated) on the communication grid fmpy uses:
/// `t_n = start + n h`, step `t_{n+1} - t_n`, with `setup` applied in initialization mode.
fn run(
    import: &Fmi2Import,
    inst: &mut InstanceCS,
    stop: f64,
    h: f64,
    setup: impl FnOnce(&mut InstanceCS),
) -> Table {
    let vrs: Vec<u32> = COLUMNS.iter().map(|n| vr(import, n)).collect();
    Common::setup_experiment(inst, None, 0.0, Some(stop)).expect("fmi2SetupExperiment");
    Common::enter_initialization_mode(inst).expect("fmi2EnterInitializationMode");
    setup(inst);
    Common::exit_initialization_mode(inst).expect("fmi2ExitInitializationMode");
    let mut table = Table::new();
    let mut sample = |inst: &mut InstanceCS, t: f64| {
        let mut v = [0.0; 4];
        inst.get_real(&vrs, &mut v).expect("fmi2GetReal");
        table.push([t, v[0], v[1], v[2], v[3]]);
    };
    let mut t = 0.0;
    sample(inst, t);
    let n = (stop / h).round() as usize;
    for k in 1..=n {
        let next = k as f64 * h;
        inst.do_step(t, next - t, true).expect("fmi2DoStep");
        t = next;
        sample(inst, t);
    }
    Common::terminate(inst).expect("fmi2Terminate");
    table
}

/// fmpy's run of the default experiment, written by `fmpy_reference.py` and read back.
fn fmpy_reference(fmu: &Path) -> Table {
    let py = python().unwrap_or_else(|| {
        panic!(
            "no Python with fmpy: set FMPY_PYTHON, or create <workspace>/.venv \
             (make venv)"
        )
    });
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("rust/fmpy_reference.py");
    let dir = target_dir().join("fmu-e2e");
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    let csv: PathBuf = dir.join(format!("fmpy-reference-{}.csv", std::process::id()));
    let out = Command::new(&py)
        .arg(&script)
        .arg(fmu)
        .arg(&csv)
        .output()
        .unwrap_or_else(|e| panic!("run {}: {e}", py.display()));
    assert!(
        out.status.success(),
        "{} {} failed: {}",
        py.display(),
        script.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("fmpy reference CSV");
    std::fs::remove_file(&csv).ok();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("CSV header").split(',').collect();
    assert_eq!(header[0], "time");
    assert_eq!(&header[1..], &COLUMNS);
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or_else(|e| panic!("{x:?}: {e}")))
                .collect();
            v.try_into().unwrap_or_else(|v| panic!("row {v:?}"))
        })
        .collect()
}

#[test]
fn importer_reads_the_description() {
    let import = import();
    let md = import.model_description();
    assert_eq!(md.fmi_version, "2.0");
    let cs = md.co_simulation.as_ref().expect("CoSimulation element");
    assert_eq!(cs.model_identifier, "MovingCantileverBeam");
    let de = md.default_experiment.as_ref().expect("DefaultExperiment");
    assert_eq!(de.start_time(), 0.0);
    assert_eq!(de.stop_time(), 4.0);
    assert_eq!(de.step_size(), Some(1e-3));
    for name in [
        "beam.L",
        "planner.T",
        "beam.EI",
        "cart.acceleration",
        "shape.w10",
    ] {
        vr(&import, name);
    }
}

#[test]
fn default_experiment_rests_and_agrees_with_fmpy() {
    let import = import();
    let de = import
        .model_description()
        .default_experiment
        .clone()
        .expect("DefaultExperiment");
    let (stop, h) = (de.stop_time(), de.step_size().expect("stepSize"));
    let mut inst = import
        .instantiate_cs("rust-importer", false, false)
        .expect("fmi2Instantiate");
    let rust = run(&import, &mut inst, stop, h, |_| {});
    assert_eq!(rust.len(), 4001);

    // The move: tip from 0.3 m (at rest, no vibration) to 0, at rest after the move (T = 3 s).
    assert_eq!(rust[0][1], 0.3);
    assert_eq!(rust[0][4], 0.0);
    assert!(
        (rust[1500][1] - 0.15).abs() < 1e-9,
        "tip at T/2: {:?}",
        rust[1500]
    );
    let peak = rust.iter().map(|r| r[4]).fold(0.0, f64::max);
    assert!(
        peak > 1e-3,
        "the beam vibrates during the move: peak {peak} J"
    );
    let after: Vec<&[f64; 5]> = rust.iter().filter(|r| r[0] >= 3.0).collect();
    let e_after = after.iter().map(|r| r[4]).fold(0.0, f64::max);
    let w_after = after.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
    let v_after = after.iter().map(|r| r[2].abs()).fold(0.0, f64::max);
    println!(
        "after 3 s: max energy {e_after:e} J, max |tip| {w_after:e} m, max |v| {v_after:e} m/s"
    );
    assert!(
        e_after < REST_ENERGY,
        "vibration energy after 3 s: {e_after} J"
    );
    assert!(w_after < 1e-9, "tip after 3 s: {w_after} m");
    assert!(v_after < 1e-9, "tip velocity after 3 s: {v_after} m/s");

    let fmu = fmu_path().unwrap_or_else(|e| panic!("{e}"));
    let reference = fmpy_reference(&fmu);
    assert_eq!(reference.len(), rust.len(), "rows: fmpy vs Rust importer");
    let mut worst = [0.0f64; 5];
    for (a, b) in rust.iter().zip(&reference) {
        for j in 0..5 {
            worst[j] = worst[j].max((a[j] - b[j]).abs());
        }
    }
    println!(
        "max |Rust importer - fmpy|: time {:e} s, {} {:e} m, {} {:e} m/s, {} {:e} N, {} {:e} J",
        worst[0],
        COLUMNS[0],
        worst[1],
        COLUMNS[1],
        worst[2],
        COLUMNS[2],
        worst[3],
        COLUMNS[3],
        worst[4]
    );
    assert!(worst[0] < 1e-15, "communication grids differ: {}", worst[0]);
    for (j, name) in COLUMNS.iter().enumerate() {
        assert!(
            worst[j + 1] <= AGREEMENT,
            "{name}: Rust importer and fmpy differ by {}",
            worst[j + 1]
        );
    }
}

#[test]
fn parameters_set_through_the_importer_take_effect() {
    let import = import();
    let t_vr = vr(&import, "planner.T");
    let mass_vr = vr(&import, "beam.tipMass");
    let omega_vr = vr(&import, "beam.omega1");
    let ei_vr = vr(&import, "beam.EI");
    let omega1 = |inst: &mut InstanceCS| {
        let mut w = [0.0];
        inst.get_real(&[omega_vr], &mut w).expect("beam.omega1");
        w[0]
    };

    let mut base = import.instantiate_cs("base", false, false).unwrap();
    run(&import, &mut base, 0.01, 1e-3, |_| {});
    let w_default = omega1(&mut base);

    // A move of 1.5 s is over, and the beam at rest, by 1.5 s. The planned transition is
    // symmetric about T/2, where the tip is half way: 0.15 m at 0.75 s (at 1.5 s with T = 3 s).
    let mut fast = import.instantiate_cs("fast", false, false).unwrap();
    let table = run(&import, &mut fast, 2.0, 1e-3, |i| {
        i.set_real(&[t_vr], &[1.5]).expect("planner.T");
    });
    let at = |t: f64| table.iter().find(|r| (r[0] - t).abs() < 1e-9).unwrap();
    assert!(
        (at(0.75)[1] - 0.15).abs() < 1e-9,
        "tip at 0.75 s: {}",
        at(0.75)[1]
    );
    let rest = table
        .iter()
        .filter(|r| r[0] >= 1.5)
        .map(|r| r[4])
        .fold(0.0, f64::max);
    assert!(rest < REST_ENERGY, "energy after 1.5 s: {rest} J");
    assert!(at(1.5)[1].abs() < 1e-9, "tip at 1.5 s: {}", at(1.5)[1]);

    // A heavier tip lowers the first frequency; a stiffer EI (String parameter) raises it.
    let mut heavy = import.instantiate_cs("heavy", false, false).unwrap();
    run(&import, &mut heavy, 0.01, 1e-3, |i| {
        i.set_real(&[mass_vr], &[1.6]).expect("beam.tipMass");
    });
    let w_heavy = omega1(&mut heavy);
    let mut stiff = import.instantiate_cs("stiff", false, false).unwrap();
    run(&import, &mut stiff, 0.01, 1e-3, |i| {
        let ei = std::ffi::CString::new("4*0.29*(1+3*x)").unwrap();
        i.set_string(&[ei_vr], &[ei]).expect("beam.EI");
    });
    let w_stiff = omega1(&mut stiff);
    println!("omega1: default {w_default}, tipMass 1.6 kg {w_heavy}, EI x4 {w_stiff} rad/s");
    assert!(w_heavy < 0.7 * w_default, "{w_heavy} vs {w_default}");
    // EI scaled by 4 scales every frequency by exactly 2 (same mass, K -> 4 K).
    assert!(
        (w_stiff / w_default - 2.0).abs() < 1e-9,
        "{w_stiff} / {w_default}"
    );
}
