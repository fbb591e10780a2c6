//! Bad input gives a typed error naming the offending value, never a panic or NaN.

use planner::{
    natural_frequencies, BeamProfile, Expr, GevreyBump, PlanError, Planner, PlannerConfig,
};

fn with(f: impl FnOnce(&mut PlannerConfig)) -> Result<Planner, PlanError> {
    let mut c = PlannerConfig::paper_example1();
    f(&mut c);
    Planner::new(&c)
}

#[test]
fn gevrey_order_duration_and_terms() {
    for s in [1.0, 2.0, 0.5, 2.5, 1.01, f64::NAN, f64::INFINITY] {
        match with(|c| c.s = s) {
            Err(PlanError::BadGevreyOrder { s: got, .. }) => assert!(got.is_nan() || got == s),
            other => panic!("s = {s}: {other:?}"),
        }
    }
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(with(|c| c.duration = t), Err(PlanError::BadDuration { .. })),
            "T = {t}"
        );
    }
    assert!(matches!(
        with(|c| c.t0 = f64::NAN),
        Err(PlanError::BadStartTime { .. })
    ));
    assert_eq!(
        with(|c| c.n_terms = 41).unwrap_err(),
        PlanError::BadTermCount {
            n_terms: 41,
            max: 40
        }
    );
    assert!(with(|c| c.n_terms = 40).is_ok());
    // N = 0 is a legal count, but f^0 = y leaves the first correction (larger than y'' here)
    // out: the planner refuses it rather than plan a move that vibrates.
    assert!(matches!(
        with(|c| c.n_terms = 0),
        Err(PlanError::SeriesDiverges { n_terms: 0, .. })
    ));
    assert!(GevreyBump::new(1.5, -3.0).is_err());
}

#[test]
fn beam_data() {
    let bad = |l: f64, m: f64, j: f64, rho: &str, ei: &str| {
        BeamProfile::new(l, m, j, rho, ei).unwrap_err()
    };
    assert_eq!(
        bad(0.0, 0.4, 1e-4, "1", "1"),
        PlanError::BadLength { length: 0.0 }
    );
    assert_eq!(
        bad(-0.5, 0.4, 1e-4, "1", "1"),
        PlanError::BadLength { length: -0.5 }
    );
    assert_eq!(
        bad(0.5, -0.1, 1e-4, "1", "1"),
        PlanError::BadTipMass { tip_mass: -0.1 }
    );
    assert!(matches!(
        bad(0.5, 0.4, f64::NAN, "1", "1"),
        PlanError::BadTipInertia { .. }
    ));
    // Negative on [0, 0.1): the error names the first bad x.
    match bad(0.5, 0.4, 1e-4, "x - 0.1", "1") {
        PlanError::BadProfile {
            what: "rho",
            x,
            value,
            ..
        } => assert!(x == 0.0 && value < 0.0),
        other => panic!("{other:?}"),
    }
    // Zero only at x = 0.1.
    match bad(0.5, 0.4, 1e-4, "(x - 0.1)^2", "1") {
        PlanError::BadProfile { what, x, value, .. } => {
            assert_eq!(what, "rho");
            assert!(
                (x - 0.1).abs() < 1e-12 && value <= 0.0,
                "x = {x}, value = {value}"
            );
        }
        other => panic!("{other:?}"),
    }
    // Infinite at x = 0.25.
    match bad(0.5, 0.4, 1e-4, "1", "1/(x-0.25)^2") {
        PlanError::BadProfile { what, x, .. } => {
            assert_eq!(what, "EI");
            assert!((x - 0.25).abs() < 1e-12, "x = {x}");
        }
        other => panic!("{other:?}"),
    }
    match bad(0.5, 0.4, 1e-4, "0.11*(1+3*x", "1") {
        PlanError::Expression { what, source } => {
            assert_eq!(what, "rho");
            let msg = source.to_string();
            assert!(msg.contains("position 11"), "{msg}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        bad(0.5, 0.4, 1e-4, "1", "EI"),
        PlanError::Expression { what: "EI", .. }
    ));
}

#[test]
fn trajectories() {
    // NaN where the plan needs it (t - t0 in [0, T]).
    match with(|c| c.y0 = Expr::parse("sqrt(t - 1)", "t").unwrap()) {
        Err(PlanError::BadTrajectory { what, t, .. }) => {
            assert_eq!(what, "y0");
            assert!(t < 1.0);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        with(|c| c.yt = Expr::parse("1/t", "t").unwrap()),
        Err(PlanError::BadTrajectory { what: "yT", .. })
    ));
}

#[test]
fn valid_plans_never_give_nan() {
    for n in [1, 10, 40] {
        let p = with(|c| c.n_terms = n).unwrap();
        let mut d = [0.0; 8];
        for i in -100..=500 {
            let t = i as f64 * 0.01;
            let s = p.sample(t);
            assert!(
                [s.f, s.df, s.ddf, s.tip_position, s.tip_rotation]
                    .iter()
                    .all(|v| v.is_finite()),
                "N = {n}, t = {t}: {s:?}"
            );
            p.input_derivatives(t, &mut d);
            assert!(d.iter().all(|v| v.is_finite()), "N = {n}, t = {t}");
        }
        // Before and after the move: at rest at y0 = 0.3 and yT = 0.
        assert_eq!(p.sample(-1.0).f, 0.3);
        assert_eq!(p.sample(3.5).f, 0.0);
    }
    assert!(natural_frequencies(&BeamProfile::paper(), 0)
        .unwrap()
        .is_empty());
}
