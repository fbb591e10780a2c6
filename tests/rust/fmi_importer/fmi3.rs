//! The FMI 3.0 Co-Simulation FMUs (`target/fmu/fmi3/*.fmu`) through the `fmi` crate's FMI 3.0
//! importer (feature `fmi3` of the pinned `fmi` 0.8.0: `fmi::fmi3::import::Fmi3Import`, its own
//! schema parser `fmi-schema` and the `fmi-sys` FMI 3.0 bindings, which load all 75 functions).
//!
//! Checked: the importer parses both descriptions (`instantiationToken` = the FMI 2.0 FMU's
//! `guid`, `time` as the independent variable, `shape.w` and `shape.v` arrays of 11) and
//! instantiates them; the default experiment run through it (0..4 s, 1 ms steps) equals the
//! FMI 2.0 FMU's run through the same crate's FMI 2.0 importer bitwise at every communication
//! point, the arrays included (against the FMI 2.0 scalars `shape.w0` .. `shape.v10`);
//! parameters of the four types set through `set_float64`, `set_int32`, `set_boolean`,
//! `set_string` take effect and read back; output derivatives; refusals come back as
//! `Fmi3Error::Error` (`nValues` off by one, `fmi3EnterStepMode`, a fixed parameter in Step
//! Mode); `terminate` and `reset`; the ServoAxis FMU likewise against its FMI 2.0 run.
//!
//! **The packaged archives are refused by `fmi` 0.8.0**: its schema (`fmi-schema` 0.8.0,
//! `FmiFloat64`, parsed with unknown attributes refused) has no `unit` attribute on `<Float64>`,
//! which the FMI 3.0 standard allows (`fmi3RealVariableAttributes`) and these descriptions use,
//! so `fmi::import::from_path` fails with
//! `unknown field "unit" in element "FmiFloat64" (Schema(XmlParse(UnknownField { name:
//! "FmiFloat64", field: "unit" })))`. [`the_packaged_archives_are_refused_over_unit`] asserts
//! exactly that (it fails, as a reminder, once a version of the crate loads them). Every other
//! test here imports a copy of the packaged archive written by [`without_units`]: the same
//! binary and files, `modelDescription.xml` with only its `unit="..."` attributes removed
//! (units do not enter the simulation), so the crate's FMI 3.0 calls run on the real cdylib.
//!
//! Not covered, because `fmi` 0.8.0 does not provide it: the FMU-state functions
//! (`get_fmu_state` / `set_fmu_state` are compiled out, `#[cfg(false)]`, in the crate's FMI 3.0
//! `GetSet` trait and instance); they are tested through the C ABI (`c_abi3.rs`).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Error, Fmi3Model, GetSet};
use fmi::traits::FmiImport;
use std::io::{Read, Write};
use std::path::PathBuf;

use fmu_e2e::{packaged, packaged_fmi3, target_dir};

use super::COLUMNS;

/// A copy of the packaged FMI 3.0 archive of `model` in `<target>/fmu-e2e/`, every entry as
/// it is except `modelDescription.xml`, whose `unit="..."` attributes are removed (and
/// nothing else; checked by the lengths).
fn without_units(model: &str) -> PathBuf {
    let src = packaged_fmi3(model).unwrap_or_else(|e| panic!("{e}"));
    let dir = target_dir().join("fmu-e2e");
    std::fs::create_dir_all(&dir).expect("scratch directory");
    static COPIES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dst = dir.join(format!(
        "{model}-fmi3-nounit-{}-{k}.fmu",
        std::process::id()
    ));
    let mut zin = zip::ZipArchive::new(std::fs::File::open(&src).unwrap()).unwrap();
    let mut zout = zip::ZipWriter::new(std::fs::File::create(&dst).unwrap());
    let mut removed = 0;
    for i in 0..zin.len() {
        let mut e = zin.by_index(i).unwrap();
        let name = e.name().to_owned();
        let mut bytes = Vec::new();
        e.read_to_end(&mut bytes).unwrap();
        if name == "modelDescription.xml" {
            let xml = String::from_utf8(bytes).unwrap();
            let mut out = String::with_capacity(xml.len());
            let mut rest = xml.as_str();
            while let Some(k) = rest.find(" unit=\"") {
                out.push_str(&rest[..k]);
                let end = rest[k + 7..].find('"').unwrap() + k + 8;
                removed += 1;
                rest = &rest[end..];
            }
            out.push_str(rest);
            assert!(
                removed > 0 || model == "ServoAxis",
                "no unit attribute in {model}"
            );
            bytes = out.into_bytes();
        }
        zout.start_file(name, zip::write::SimpleFileOptions::default())
            .unwrap();
        zout.write_all(&bytes).unwrap();
    }
    zout.finish().unwrap();
    dst
}

fn import3(model: &str) -> Fmi3Import {
    let fmu = without_units(model);
    let import = fmi::import::from_path(&fmu).unwrap_or_else(|e| {
        panic!(
            "the fmi 0.8 FMI 3.0 importer refuses {} (units removed): {e} ({e:?})",
            fmu.display()
        )
    });
    std::fs::remove_file(&fmu).ok();
    import
}

#[test]
fn the_packaged_archives_are_refused_over_unit() {
    for model in ["MovingCantileverBeam", "ServoAxis"] {
        let fmu = packaged_fmi3(model).unwrap_or_else(|e| panic!("{e}"));
        match fmi::import::from_path::<Fmi3Import>(&fmu) {
            Ok(_) => panic!(
                "fmi now imports {} as packaged: import it directly in these tests",
                fmu.display()
            ),
            Err(e) => {
                let m = format!("{e} ({e:?})");
                assert!(
                    m.contains("unknown field \"unit\" in element \"FmiFloat64\""),
                    "{model}: another refusal: {m}"
                );
            }
        }
    }
}

fn import2(model: &str) -> Fmi2Import {
    let fmu = packaged(model).unwrap_or_else(|e| panic!("{e}"));
    fmi::import::from_path(&fmu).unwrap_or_else(|e| panic!("{}: {e}", fmu.display()))
}

fn vr3(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .find_by_name(name)
        .unwrap_or_else(|| panic!("{name} not in the FMI 3.0 description"))
        .value_reference()
}

fn vr2(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .value_reference
}

type Cs3 = <Fmi3Import as Fmi3Model>::InstanceCS;

fn instantiate3(import: &Fmi3Import, name: &str) -> Cs3 {
    import
        .instantiate_cs(name, false, false, false, false, &[])
        .unwrap_or_else(|e| panic!("fmi3InstantiateCoSimulation: {e}"))
}

fn step3(inst: &mut Cs3, t: f64, h: f64) -> Result<f64, Fmi3Error> {
    let (mut ev, mut term, mut early, mut last) = (true, true, true, f64::NAN);
    inst.do_step(t, h, false, &mut ev, &mut term, &mut early, &mut last)?;
    assert!(!ev && !term && !early, "flags {ev} {term} {early}");
    Ok(last)
}

#[test]
fn fmi3_importer_reads_both_descriptions() {
    for model in ["MovingCantileverBeam", "ServoAxis"] {
        let import = import3(model);
        let md = import.model_description();
        assert_eq!(md.fmi_version, "3.0");
        assert_eq!(
            md.instantiation_token,
            import2(model).model_description().guid
        );
        let cs = md.co_simulation.as_ref().expect("CoSimulation element");
        assert_eq!(cs.model_identifier, model);
        let me = md.model_exchange.as_ref().expect("ModelExchange element");
        assert_eq!(me.model_identifier, model);
        let de = md.default_experiment.as_ref().expect("DefaultExperiment");
        assert_eq!(de.start_time, Some(0.0));
        assert_eq!(vr3(&import, "time"), 1_000_000);
        let arrays: Vec<(String, Vec<Option<u64>>)> = md
            .model_variables
            .iter_floating()
            .filter(|v| !v.dimensions().is_empty())
            .map(|v| {
                (
                    v.name().to_owned(),
                    v.dimensions().iter().map(|d| d.as_fixed()).collect(),
                )
            })
            .collect();
        let want: Vec<(String, Vec<Option<u64>>)> = if model == "MovingCantileverBeam" {
            vec![
                ("shape.w".into(), vec![Some(11)]),
                ("shape.v".into(), vec![Some(11)]),
            ]
        } else {
            vec![]
        };
        assert_eq!(arrays, want, "{model}");
        drop(instantiate3(&import, "probe"));
    }
}

/// Both importers on the default grid `t_n = n h` to `stop`: the bits of `columns` (and for
/// the beam the 22 shape values) at every point.
fn both_runs(
    model: &str,
    columns: &[&str],
    shape: bool,
    stop: f64,
    h: f64,
) -> (Vec<u64>, Vec<u64>) {
    let i3 = import3(model);
    let i2 = import2(model);
    let v3: Vec<u32> = columns.iter().map(|n| vr3(&i3, n)).collect();
    let v2: Vec<u32> = columns.iter().map(|n| vr2(&i2, n)).collect();
    let elements: Vec<u32> = if shape {
        (0..11)
            .map(|i| format!("shape.w{i}"))
            .chain((0..11).map(|i| format!("shape.v{i}")))
            .map(|n| vr2(&i2, &n))
            .collect()
    } else {
        vec![]
    };
    let arrays: Vec<u32> = if shape {
        vec![vr3(&i3, "shape.w"), vr3(&i3, "shape.v")]
    } else {
        vec![]
    };
    let mut a = instantiate3(&i3, "fmi3");
    let mut b = i2
        .instantiate_cs("fmi2", false, false)
        .expect("fmi2Instantiate");
    a.enter_initialization_mode(None, 0.0, Some(stop))
        .expect("fmi3EnterInitializationMode");
    a.exit_initialization_mode()
        .expect("fmi3ExitInitializationMode");
    b.setup_experiment(None, 0.0, Some(stop)).unwrap();
    b.enter_initialization_mode().unwrap();
    b.exit_initialization_mode().unwrap();
    let (mut out3, mut out2) = (Vec::new(), Vec::new());
    let n = (stop / h).round() as usize;
    let mut t = 0.0;
    for k in 0..=n {
        let mut x = vec![0.0; v3.len()];
        a.get_float64(&v3, &mut x).expect("fmi3GetFloat64");
        let mut s = vec![0.0; 22 * usize::from(shape)];
        a.get_float64(&arrays, &mut s)
            .expect("fmi3GetFloat64 of the arrays");
        out3.extend(x.iter().chain(&s).map(|v| v.to_bits()));
        let mut y = vec![0.0; v2.len()];
        b.get_real(&v2, &mut y).expect("fmi2GetReal");
        let mut e = vec![0.0; elements.len()];
        b.get_real(&elements, &mut e)
            .expect("fmi2GetReal of the shape");
        out2.extend(y.iter().chain(&e).map(|v| v.to_bits()));
        if k == n {
            break;
        }
        let next = (k + 1) as f64 * h;
        let last = step3(&mut a, t, next - t).expect("fmi3DoStep");
        assert_eq!(
            last.to_bits(),
            (t + (next - t)).to_bits(),
            "lastSuccessfulTime"
        );
        b.do_step(t, next - t, true).expect("fmi2DoStep");
        t = next;
    }
    a.terminate().expect("fmi3Terminate");
    (out3, out2)
}

#[test]
fn fmi3_default_experiment_equals_the_fmi2_run_bitwise() {
    let (three, two) = both_runs("MovingCantileverBeam", &COLUMNS, true, 4.0, 1e-3);
    assert_eq!(three.len(), 4001 * (COLUMNS.len() + 22));
    let differ = three.iter().zip(&two).filter(|(a, b)| a != b).count();
    println!(
        "fmi 0.8 importer, MovingCantileverBeam FMI 3.0 vs FMI 2.0: {} values, {differ} differ",
        three.len()
    );
    assert_eq!(differ, 0, "the FMI 3.0 run differs from the FMI 2.0 run");
    // Not a run of zeros: the tip moves from 0.3 m.
    assert_eq!(f64::from_bits(three[0]), 0.3);
}

#[test]
fn fmi3_servo_axis_equals_its_fmi2_run_bitwise() {
    let cols = [
        "cart.position",
        "cart.velocity",
        "motor.force",
        "servo.error",
    ];
    let (three, two) = both_runs("ServoAxis", &cols, false, 1.0, 1e-3);
    assert_eq!(three.len(), 1001 * cols.len());
    assert_eq!(three, two, "ServoAxis FMI 3.0 vs FMI 2.0");
}

#[test]
fn fmi3_parameters_of_every_type_take_effect_and_refusals_are_errors() {
    let import = import3("MovingCantileverBeam");
    let v = |n: &str| vr3(&import, n);
    let omega1 = |inst: &mut Cs3| {
        let mut w = [0.0];
        inst.get_float64(&[v("beam.omega1")], &mut w).unwrap();
        w[0]
    };
    let mut base = instantiate3(&import, "base");
    base.enter_initialization_mode(None, 0.0, None).unwrap();
    base.exit_initialization_mode().unwrap();
    let w_default = omega1(&mut base);

    let mut inst = instantiate3(&import, "typed");
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.set_float64(&[v("planner.T")], &[1.5]).unwrap();
    inst.set_int32(&[v("model.modes")], &[8]).unwrap();
    inst.set_boolean(&[v("model.staticCorrection")], &[false])
        .unwrap();
    let ei = std::ffi::CString::new("4*0.29*(1+3*x)").unwrap();
    inst.set_string(&[v("beam.EI")], std::slice::from_ref(&ei))
        .unwrap();
    inst.exit_initialization_mode().unwrap();
    let mut modes = [0];
    inst.get_int32(&[v("model.modes")], &mut modes).unwrap();
    let mut sc = [true];
    inst.get_boolean(&[v("model.staticCorrection")], &mut sc)
        .unwrap();
    let mut s = [std::ffi::CString::default()];
    inst.get_string(&[v("beam.EI")], &mut s).unwrap();
    assert_eq!((modes[0], sc[0], &s[0]), (8, false, &ei));
    // EI scaled by 4 scales every frequency by exactly 2 (same mass, K -> 4 K).
    let w_stiff = omega1(&mut inst);
    println!("omega1 through the FMI 3.0 importer: default {w_default}, EI x4 {w_stiff} rad/s");
    assert!(
        (w_stiff / w_default - 2.0).abs() < 1e-9,
        "{w_stiff} / {w_default}"
    );
    // The 1.5 s move: the tip half way (0.15 m) at 0.75 s.
    let tip = v("tip.position");
    let mut t = 0.0;
    for k in 0..750 {
        let next = (k + 1) as f64 * 1e-3;
        step3(&mut inst, t, next - t).unwrap();
        t = next;
    }
    let mut x = [0.0];
    inst.get_float64(&[tip], &mut x).unwrap();
    assert!((x[0] - 0.15).abs() < 1e-6, "tip at 0.75 s: {}", x[0]);
    // The first derivative of ff.acceleration is the output ff.jerk.
    let acc = v("ff.acceleration");
    let mut d = [f64::NAN; 2];
    inst.get_output_derivatives(&[acc, acc], &[1, 2], &mut d)
        .expect("fmi3GetOutputDerivatives");
    let mut jerk = [0.0];
    inst.get_float64(&[v("ff.jerk")], &mut jerk).unwrap();
    assert!(d.iter().all(|x| x.is_finite()), "{d:?}");
    assert!(
        (d[0] - jerk[0]).abs() <= 1e-9 * jerk[0].abs().max(1.0),
        "d/dt ff.acceleration {} vs ff.jerk {}",
        d[0],
        jerk[0]
    );

    // Refusals: nValues of an array off by one, Event Mode, a fixed parameter in Step Mode.
    let mut ten = [0.0; 10];
    assert_eq!(
        inst.get_float64(&[v("shape.w")], &mut ten),
        Err(Fmi3Error::Error)
    );
    assert_eq!(inst.enter_step_mode(), Err(Fmi3Error::Error));
    assert_eq!(
        inst.set_float64(&[v("beam.L")], &[0.6]),
        Err(Fmi3Error::Error)
    );
    // Refused calls change nothing; terminate and reset work.
    step3(&mut inst, t, 1e-3).expect("a step after the refusals");
    inst.terminate().unwrap();
    inst.reset().unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(omega1(&mut inst), w_default, "after reset: the defaults");
}
