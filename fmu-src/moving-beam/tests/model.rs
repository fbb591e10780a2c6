//! The adapter through the safe `Model` trait (the C ABI is tested through fmpy and libloading).

use fmi2::Model;
use MovingCantileverBeam::variables::{vr, Output};
use MovingCantileverBeam::MovingBeam;

fn output(m: &MovingBeam, o: Output) -> f64 {
    m.get_real(vr::OUTPUT_BASE + o as u32).unwrap()
}

#[test]
fn default_move_ends_at_rest() {
    let mut m = MovingBeam::new();
    let t = std::time::Instant::now();
    m.exit_initialization(0.0).unwrap();
    println!("initialization: {:?}", t.elapsed());
    assert!((output(&m, Output::TipPosition) - 0.3).abs() < 1e-12);
    let h = 1e-3;
    let t = std::time::Instant::now();
    for k in 0..3500 {
        m.do_step(k as f64 * h, h).unwrap();
    }
    println!("3500 steps: {:?}", t.elapsed());
    assert!(output(&m, Output::TipPosition).abs() < 1e-10);
    assert!(output(&m, Output::VibrationEnergy) < 1e-12);
}
