//! Criterion benchmarks: building the default model, one exact step
//! with 30 modes, and a 3 s planner-like run at 1 ms steps; the residual norms.
// criterion_main! writes an undocumented `main`.
#![allow(missing_docs)]

use beam::{BeamProperties, Cart, Discretization, Plant, PlantConfig, Stepper};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn rho(x: f64) -> f64 {
    0.11 * (1.0 + 3.0 * x)
}
fn ei(x: f64) -> f64 {
    0.29 * (1.0 + 3.0 * x)
}
fn paper() -> BeamProperties<'static> {
    BeamProperties {
        length: 0.5,
        tip_mass: 0.4,
        tip_inertia: 1.86e-4,
        rho: &rho,
        ei: &ei,
    }
}

fn build(c: &mut Criterion) {
    let beam = paper();
    c.bench_function("build default fem", |b| {
        b.iter(|| Plant::build(black_box(&beam), &PlantConfig::default()).unwrap())
    });
    let fd = PlantConfig {
        discretization: Discretization::PAPER_FD,
        ..PlantConfig::default()
    };
    c.bench_function("build fd 1/600", |b| {
        b.iter(|| Plant::build(black_box(&beam), &fd).unwrap())
    });
}

fn step(c: &mut Criterion) {
    let cfg = PlantConfig {
        discretization: Discretization::Fem {
            elements: 1,
            degree: 40,
        },
        modes: 30,
        ..PlantConfig::default()
    };
    let p = Plant::build(&paper(), &cfg).unwrap();
    let mut st = Stepper::new(&p);
    let mut s = p.rest_state(0.0);
    c.bench_function("step_linear 30 modes", |b| {
        b.iter(|| {
            p.step_linear(&mut st, &mut s, black_box(1e-3), black_box(0.5), 0.1)
                .unwrap()
        })
    });
    let pd = Plant::build(
        &paper(),
        &PlantConfig {
            damping: 0.01,
            ..cfg
        },
    )
    .unwrap();
    let mut st = Stepper::new(&pd);
    let mut s = pd.rest_state(0.0);
    c.bench_function("step_linear 30 modes damped", |b| {
        b.iter(|| {
            pd.step_linear(&mut st, &mut s, black_box(1e-3), black_box(0.5), 0.1)
                .unwrap()
        })
    });
}

/// 3 s at 1 ms steps of a smooth acceleration (a trigonometric stand-in for the
/// planner: its evaluation cost is not included here), reading the tip and the
/// 11 shape points every step as the FMU does.
fn run(c: &mut Criterion) {
    let p = Plant::build(&paper(), &PlantConfig::default()).unwrap();
    let shape: Vec<_> = (0..=10)
        .map(|i| p.sensor(0.05 * i as f64).unwrap())
        .collect();
    c.bench_function("3 s at 1 ms, smooth stand-in", |b| {
        b.iter(|| {
            let mut st = Stepper::new(&p);
            let mut s = p.rest_state(0.0);
            let mut acc = |t: f64, out: &mut [f64]| {
                let (sn, cs) = (2.0 * t).sin_cos();
                out[2..6].copy_from_slice(&[sn, 2.0 * cs, -4.0 * sn, -8.0 * cs]);
            };
            let mut sum = 0.0;
            for _ in 0..3000 {
                p.step_smooth(&mut st, &mut s, 1e-3, &mut acc).unwrap();
                let cart = Cart {
                    acceleration: (2.0 * s.time).sin(),
                    ..Cart::default()
                };
                sum += p.tip_position(&s, &cart);
                for sen in &shape {
                    sum += sen.w(&s, &cart);
                }
            }
            sum
        })
    });
}

/// Paper Example 1 driven by the planner's `f^10`: 3 s at 1 ms communication
/// steps, planner evaluations included (one per step: the stepper keeps the
/// cart motion at the step end for the outputs), tip and 11 shape points read
/// every step.
fn example1(c: &mut Criterion) {
    let pl = planner::Planner::new(&planner::PlannerConfig::paper_example1()).unwrap();
    let p = Plant::build(&paper(), &PlantConfig::default()).unwrap();
    let shape: Vec<_> = (0..=10)
        .map(|i| p.sensor(0.05 * i as f64).unwrap())
        .collect();
    c.bench_function("Example 1, 3 s at 1 ms with planner", |b| {
        b.iter(|| {
            let mut st = Stepper::new(&p);
            let mut s = p.rest_state(0.0);
            let mut acc = |t: f64, out: &mut [f64]| {
                pl.input_derivatives(t, out);
            };
            let mut sum = 0.0;
            for _ in 0..3000 {
                p.step_smooth(&mut st, &mut s, 1e-3, &mut acc).unwrap();
                let cart = st.cart_at(s.time).unwrap();
                sum += p.tip_position(&s, &cart);
                for sen in &shape {
                    sum += sen.w(&s, &cart);
                }
            }
            sum
        })
    });
    let mut d = [0.0; 6];
    c.bench_function("planner input_derivatives (6)", |b| {
        b.iter(|| pl.input_derivatives(black_box(1.234), &mut d))
    });
}

/// The two residual norms of a state with every mode excited, the factored form against the
/// quadrature, for the default `fem` model (44 points) and the paper's `fd` grid (301 points).
fn norms(c: &mut Criterion) {
    for (name, discretization) in [
        ("fem", PlantConfig::default().discretization),
        ("fd 1/600", Discretization::PAPER_FD),
    ] {
        let cfg = PlantConfig {
            discretization,
            ..PlantConfig::default()
        };
        let p = Plant::build(&paper(), &cfg).unwrap();
        let mut s = p.rest_state(0.0);
        for n in 0..p.modes() {
            s.eta[n] = 1e-3 / (n + 1) as f64;
            s.eta_dot[n] = -2e-3 / (n + 1) as f64;
        }
        let cart = Cart::from([0.1, 0.2, 0.3, 0.4, 0.5]);
        c.bench_function(&format!("norms {name}, 16 modes"), |b| {
            b.iter(|| p.norms(black_box(&s), black_box(&cart)))
        });
        c.bench_function(&format!("norms_quadrature {name}, 16 modes"), |b| {
            b.iter(|| p.norms_quadrature(black_box(&s), black_box(&cart)))
        });
    }
}

criterion_group!(benches, build, step, run, example1, norms);
criterion_main!(benches);
