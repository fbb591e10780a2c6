//! The planner refuses a plan whose input series has not begun to converge (issue 7: extreme but
//! legal parameters give correct results or a clear error).

use planner::plan::SERIES_TOLERANCE;
use planner::{PlanError, Planner, PlannerConfig};

fn config(duration: f64, s: f64, n_terms: usize) -> PlannerConfig {
    PlannerConfig {
        duration,
        s,
        n_terms,
        ..PlannerConfig::paper_example1()
    }
}

#[test]
fn series_tail_table() {
    println!("   T      s     N   last kept     first omitted  scale (m/s^2)");
    for (t, s, n) in [
        (3.0, 1.5, 10),
        (1.0, 1.5, 10),
        (0.3, 1.5, 10),
        (0.2, 1.5, 10),
        (0.1, 1.5, 10),
        (0.05, 1.5, 10),
        (3.0, 1.05, 10),
        (3.0, 1.1, 10),
        (3.0, 1.2, 10),
        (3.0, 1.95, 10),
        (3.0, 1.5, 0),
        (3.0, 1.5, 1),
        (3.0, 1.5, 2),
        (3.0, 1.5, 3),
        (3.0, 1.5, 40),
    ] {
        match Planner::new(&config(t, s, n)) {
            Ok(p) => {
                let tail = p.series_tail();
                println!(
                    "{t:6.2} {s:5.2} {n:4}   {:.3e}     {:.3e}      {:.3e}  ratio {:.2e}",
                    tail.last_kept,
                    tail.first_omitted,
                    tail.scale,
                    tail.first_omitted / tail.scale
                );
            }
            Err(e) => println!("{t:6.2} {s:5.2} {n:4}   refused: {e}"),
        }
    }
}

#[test]
fn paper_example_series_has_converged() {
    let p = Planner::new(&config(3.0, 1.5, 10)).unwrap();
    let tail = p.series_tail();
    assert!(tail.first_omitted < tail.last_kept);
    assert!(tail.first_omitted < 1e-12 * tail.scale);
}

fn refused(duration: f64, s: f64, n_terms: usize) -> (f64, f64, f64) {
    match Planner::new(&config(duration, s, n_terms)) {
        Err(PlanError::SeriesDiverges {
            last_kept,
            first_omitted,
            scale,
            ..
        }) => (last_kept, first_omitted, scale),
        Err(other) => panic!("expected SeriesDiverges, got {other}"),
        Ok(p) => panic!(
            "expected SeriesDiverges, got a plan with {:?}",
            p.series_tail()
        ),
    }
}

#[test]
fn too_short_a_move_is_refused_with_the_figures() {
    let (_, first_omitted, scale) = refused(0.05, 1.5, 10);
    assert!(first_omitted > SERIES_TOLERANCE * scale);
    assert!(Planner::new(&config(0.1, 1.5, 10)).is_ok());
}

#[test]
fn growing_terms_are_refused() {
    // N = 0 (f = y): the first correction is larger than y'' itself.
    let (last_kept, first_omitted, _) = refused(3.0, 1.5, 0);
    assert!(first_omitted > last_kept);
    // s near 1: the bump is nearly a step at T/2 and the terms grow for many orders.
    let (last_kept, first_omitted, _) = refused(3.0, 1.05, 10);
    assert!(first_omitted > last_kept);
    assert!(Planner::new(&config(3.0, 1.5, 1)).is_ok());
}
