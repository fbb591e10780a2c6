//! The `beam-plan` binary: CSV columns and the pulse table's carried rounding.

use std::process::Command;

fn run(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_beam-plan"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn csv_has_the_planned_trajectory() {
    let (ok, out, _) = run(&["--dt", "0.5"]);
    assert!(ok);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "t,f,df,ddf,y1,y2");
    assert_eq!(lines.len(), 1 + 7);
    let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    let last: Vec<f64> = lines[7].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(first, vec![0.0, 0.3, 0.0, 0.0, 0.3, 0.0]);
    assert_eq!(last, vec![3.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
}

#[test]
fn pulses_carry_the_rounding_and_end_on_target() {
    // A resolution where per-period displacements are fractional pulses.
    let resolution = 3333.0;
    let (ok, out, _) = run(&["--pulses", "--resolution", "3333", "--period", "0.02"]);
    assert!(ok);
    let mut total = 0i64;
    let mut rows = 0;
    for line in out.lines().skip(1) {
        let v: Vec<&str> = line.split(',').collect();
        let n: i64 = v[3].parse().unwrap();
        let commanded: f64 = v[4].parse().unwrap();
        let planned: f64 = v[5].parse().unwrap();
        total += n;
        rows += 1;
        // The commanded position never lags the plan by more than half a pulse.
        assert!(
            (commanded - planned).abs() <= 0.5 / resolution + 1e-9,
            "{line}"
        );
    }
    assert_eq!(rows, 150);
    // From 0.3 m to 0 m: exactly round(-0.3 * 3333) = -1000 pulses.
    assert_eq!(total, (-0.3f64 * resolution).round() as i64);
}

#[test]
fn bad_flags_are_errors() {
    for args in [
        &["--s", "2"][..],
        &["--N", "41"],
        &["--rho", "0.1*("],
        &["--nope", "1"],
        &["--T"],
    ] {
        let (ok, _, err) = run(args);
        assert!(!ok, "{args:?}");
        assert!(err.starts_with("beam-plan: "), "{err}");
    }
    let (ok, out, _) = run(&["--help"]);
    assert!(ok && out.contains("--pulses"));
}
