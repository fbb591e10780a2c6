//! Exact stepping against closed-form oscillator solutions, energy
//! conservation, damping decay and communication-step invariance.

mod common;
use beam::{Cart, ModalState, Plant, PlantConfig, Stepper};
use common::*;

fn paper_plant(config: &PlantConfig) -> Plant {
    build(&paper_beam(), config)
}

#[test]
fn constant_acceleration_matches_closed_form() {
    let p = paper_plant(&PlantConfig::default());
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    let a = 2.5;
    let h = 1.7e-3;
    for _ in 0..1000 {
        p.step_linear(&mut st, &mut s, h, a, 0.0).unwrap();
    }
    // The exact elapsed time (the state's clock accumulates rounding).
    let t = 1000.0 * h;
    for n in 0..p.modes() {
        let (w, g) = (p.omegas()[n], p.participation()[n]);
        // eta'' + w^2 eta = -g a from rest: eta = -g a (1 - cos w t) / w^2.
        let eta = -g * a * (1.0 - (w * t).cos()) / (w * w);
        let eta_dot = -g * a * (w * t).sin() / w;
        let scale = (g * a / (w * w)).abs();
        assert!(
            (s.eta[n] - eta).abs() < 1e-11 * scale,
            "mode {n}: {} vs {eta}",
            s.eta[n]
        );
        assert!((s.eta_dot[n] - eta_dot).abs() < 1e-11 * scale * w);
    }
}

#[test]
fn linear_acceleration_matches_closed_form() {
    let p = paper_plant(&PlantConfig::default());
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    let (a0, a1) = (0.3, 4.0);
    // One long step and many short ones of a(t) = a0 + a1 t.
    let mut long = s.clone();
    p.step_linear(&mut st, &mut long, 0.9, a0, a1).unwrap();
    let h = 0.9 / 300.0;
    for k in 0..300 {
        let t = k as f64 * h;
        p.step_linear(&mut st, &mut s, h, a0 + a1 * t, a1).unwrap();
    }
    let t = 0.9;
    for n in 0..p.modes() {
        let (w, g) = (p.omegas()[n], p.participation()[n]);
        // Particular -g (a0 + a1 t) / w^2 plus the homogeneous part from rest.
        let eta = -g / (w * w) * (a0 + a1 * t - a0 * (w * t).cos() - a1 / w * (w * t).sin());
        let scale = (g * (a0 + a1 * t) / (w * w)).abs();
        assert!(
            (long.eta[n] - eta).abs() < 1e-11 * scale,
            "mode {n} long step"
        );
        assert!(
            (s.eta[n] - eta).abs() < 1e-11 * scale,
            "mode {n} short steps"
        );
    }
}

/// Undamped response from rest to `-g A sin(nu t)`.
fn sine_response(w: f64, g: f64, amp: f64, nu: f64, t: f64) -> (f64, f64) {
    let c = -g * amp / (w * w - nu * nu);
    (
        c * ((nu * t).sin() - nu / w * (w * t).sin()),
        c * nu * ((nu * t).cos() - (w * t).cos()),
    )
}

#[test]
fn smooth_step_matches_closed_form_for_any_step() {
    let p = paper_plant(&PlantConfig::default());
    let (amp, nu) = (3.0, 7.0);
    let mut accel = |t: f64, out: &mut [f64]| {
        let (s, c) = (nu * t).sin_cos();
        out[2..6].copy_from_slice(&[
            amp * s,
            amp * nu * c,
            -amp * nu * nu * s,
            -amp * nu.powi(3) * c,
        ]);
    };
    let t_end: f64 = 1.2;
    for h in [1e-4, 1e-3, 1e-2, 0.1, 0.4] {
        let mut st = Stepper::new(&p);
        let mut s = p.rest_state(0.0);
        let steps = (t_end / h).round() as usize;
        for _ in 0..steps {
            p.step_smooth(&mut st, &mut s, h, &mut accel).unwrap();
        }
        let mut worst: f64 = 0.0;
        for n in 0..p.modes() {
            let (w, g) = (p.omegas()[n], p.participation()[n]);
            let (eta, _) = sine_response(w, g, amp, nu, s.time);
            let scale = (g * amp / (w * w)).abs();
            worst = worst.max((s.eta[n] - eta).abs() / scale);
        }
        println!("h = {h:7.0e}: worst relative modal error {worst:.2e}");
        assert!(worst < 1e-11, "h {h}: {worst:e}");
    }
}

#[test]
fn energy_is_conserved_over_a_million_steps() {
    let p = paper_plant(&PlantConfig::default());
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    for n in 0..p.modes() {
        s.eta[n] = 1e-3 / (1.0 + n as f64);
        s.eta_dot[n] = 0.5 * p.omegas()[n] * 1e-3 / (2.0 + n as f64);
    }
    let e0 = p.vibration_energy(&s);
    let mut worst: f64 = 0.0;
    for k in 0..1_000_000 {
        p.step_linear(&mut st, &mut s, 1e-3, 0.0, 0.0).unwrap();
        if k % 1000 == 0 {
            worst = worst.max((p.vibration_energy(&s) / e0 - 1.0).abs());
        }
    }
    let end = (p.vibration_energy(&s) / e0 - 1.0).abs();
    println!("energy drift after 1e6 steps: {end:.2e}, worst sampled {worst:.2e}");
    assert!(end < 1e-12 && worst < 1e-12);
}

#[test]
fn damped_energy_decays_at_the_predicted_rate() {
    let zeta = 0.02;
    let cfg = PlantConfig {
        damping: zeta,
        ..PlantConfig::default()
    };
    let p = paper_plant(&cfg);
    let w = p.omegas()[0];
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let period = 2.0 * std::f64::consts::PI / wd;
    let per = 500;
    let h = period / per as f64;
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    s.eta[0] = 1e-2;
    let e0 = p.vibration_energy(&s);
    for cycle in 1..=10 {
        for _ in 0..per {
            p.step_linear(&mut st, &mut s, h, 0.0, 0.0).unwrap();
        }
        // After whole damped periods the state is scaled by exp(-zeta w t).
        let t = cycle as f64 * period;
        let expected = (-2.0 * zeta * w * t).exp();
        let ratio = p.vibration_energy(&s) / e0;
        assert!(
            (ratio / expected - 1.0).abs() < 1e-10,
            "cycle {cycle}: {ratio} vs {expected}"
        );
    }
    // Every mode against the closed-form damped solution.
    let t = s.time;
    let eta = 1e-2 * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin());
    assert!((s.eta[0] - eta).abs() < 1e-13);
}

#[test]
fn smooth_runs_agree_across_communication_steps() {
    let p = paper_plant(&PlantConfig::default());
    // A smooth move: a(t) = A t^2 (T - t)^2 on [0, T], zero afterwards is not
    // smooth, so keep to [0, T].
    let big_t = 2.0;
    let amp = 1.5;
    let mut accel = |t: f64, out: &mut [f64]| {
        let u = t * (big_t - t);
        let du = big_t - 2.0 * t;
        out[2] = amp * u * u;
        out[3] = amp * 2.0 * u * du;
        out[4] = amp * (2.0 * du * du - 4.0 * u);
        out[5] = amp * (-8.0 * du - 4.0 * du);
    };
    let tip_at = |h: f64, accel: &mut dyn FnMut(f64, &mut [f64])| -> Vec<f64> {
        let mut st = Stepper::new(&p);
        let mut s = p.rest_state(0.0);
        let mut out = Vec::new();
        let per_sample = (0.1 / h).round() as usize;
        for _ in 0..20 {
            for _ in 0..per_sample {
                p.step_smooth(&mut st, &mut s, h, accel).unwrap();
            }
            let mut d = [0.0; 6];
            accel(s.time, &mut d);
            out.push(p.tip_position(
                &s,
                &Cart {
                    acceleration: d[2],
                    ..Cart::default()
                },
            ));
        }
        out
    };
    let reference = tip_at(1e-4, &mut accel);
    for h in [1e-3, 1e-2, 0.1] {
        let other = tip_at(h, &mut accel);
        let diff = reference
            .iter()
            .zip(&other)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        println!("h = {h:5.0e}: max tip difference to h = 1e-4: {diff:.2e} m");
        assert!(diff < 1e-12, "h {h}: {diff:e}");
    }
}

#[test]
fn state_round_trips_bit_exactly_and_rejects_bad_bytes() {
    let s = ModalState {
        time: 0.1 + 0.2,
        eta: vec![1.0 / 3.0, -0.0, f64::MIN_POSITIVE],
        eta_dot: vec![1e300, -7.5, 2.0f64.sqrt()],
    };
    let bytes = s.to_bytes();
    assert_eq!(bytes.len(), ModalState::byte_len(3));
    let back = ModalState::from_bytes(&bytes).unwrap();
    assert_eq!(back, s);
    assert!(back
        .eta
        .iter()
        .chain(&back.eta_dot)
        .zip(s.eta.iter().chain(&s.eta_dot))
        .all(|(a, b)| a.to_bits() == b.to_bits()));
    assert!(ModalState::from_bytes(&bytes[..bytes.len() - 1]).is_err());
    assert!(ModalState::from_bytes(&bytes[..10]).is_err());
    let mut wrong = bytes.clone();
    wrong[0] = b'X';
    assert!(ModalState::from_bytes(&wrong).is_err());
    let mut lying = bytes.clone();
    lying[8] = 200;
    assert!(ModalState::from_bytes(&lying).is_err());
}

#[test]
fn restored_state_continues_identically() {
    let p = paper_plant(&PlantConfig::default());
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    for _ in 0..100 {
        p.step_linear(&mut st, &mut s, 1e-3, 1.0, -0.5).unwrap();
    }
    let saved = ModalState::from_bytes(&s.to_bytes()).unwrap();
    let mut a = s.clone();
    let mut b = saved;
    let mut st2 = Stepper::new(&p);
    for _ in 0..100 {
        p.step_linear(&mut st, &mut a, 1e-3, 0.2, 0.1).unwrap();
        p.step_linear(&mut st2, &mut b, 1e-3, 0.2, 0.1).unwrap();
    }
    assert_eq!(a, b);
}

#[test]
fn plant_and_stepper_can_move_between_threads() {
    fn check<T: Clone + Send + Sync + std::fmt::Debug>() {}
    check::<Plant>();
    check::<Stepper>();
    check::<ModalState>();
    let p = paper_plant(&PlantConfig::default());
    let handles: Vec<_> = (0..2)
        .map(|k| {
            let p = p.clone();
            std::thread::spawn(move || {
                let mut st = Stepper::new(&p);
                let mut s = p.rest_state(0.0);
                p.step_linear(&mut st, &mut s, 1e-3, k as f64, 0.0).unwrap();
                s
            })
        })
        .collect();
    let states: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(states[0], p.rest_state(1e-3));
    assert_ne!(states[1], states[0]);
}
