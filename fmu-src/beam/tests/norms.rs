//! `Plant::norms` (the triangular factors of the quadrature's Gram matrices) against
//! `Plant::norms_quadrature` (the sums over the quadrature points), both discretizations,
//! 1, 4, 16 and 31 modes, with and without the static correction, over random states of
//! amplitudes 1e-170 to 1e170 (the oracle on the state scaled by a power of two where its
//! squares would underflow or overflow), states at rest, states whose parts cancel over the
//! beam and the states of paper Example 1's move.
//!
//! Both forms round differently; each is within a relative `O(eps kappa)` of the exact value of
//! the quadrature, `kappa = sum_j |z_j| |A_j| / |A z|` (the column norms `|A_j|` are the norms of
//! the single parts, computed here with the oracle), so the check is
//! `|norms - norms_quadrature| <= C eps kappa norms_quadrature` with `C` linear in the lengths
//! of the sums (`N + 2` terms per entry, `nq` points). The worst relative differences, the
//! `kappa`s they came with and the largest `rel / (eps kappa)` are printed
//! (`cargo test --release -p beam --test norms -- --nocapture`).

// Index loops mirror the formulas (mode j).
#![allow(clippy::needless_range_loop)]

mod common;
use beam::{Cart, Discretization, ModalState, Norms, Plant, PlantConfig, Stepper};
use common::*;
use planner::{Planner, PlannerConfig};

/// SplitMix64: reproducible pseudo-random numbers without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[-1, 1)`.
    fn sym(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The columns' norms `|A_j|`, `|B_j|` of the two quadratic forms (order: modes, `f''`, `f` for
/// `||w||_H2`; modes, `f'''`, `f'` for `||w_t||_L2`), from the oracle on unit states.
struct Scales {
    h2: Vec<f64>,
    l2: Vec<f64>,
}

impl Scales {
    fn new(p: &Plant) -> Self {
        let n = p.modes();
        let (mut h2, mut l2) = (Vec::new(), Vec::new());
        for j in 0..n {
            let mut s = p.rest_state(0.0);
            s.eta[j] = 1.0;
            s.eta_dot[j] = 1.0;
            let q = p.norms_quadrature(&s, &Cart::default());
            h2.push(q.w_h2);
            l2.push(q.wt_l2);
        }
        let rest = p.rest_state(0.0);
        let unit = |c: Cart| p.norms_quadrature(&rest, &c);
        let a = unit(Cart {
            acceleration: 1.0,
            jerk: 1.0,
            ..Cart::default()
        });
        let f = unit(Cart {
            position: 1.0,
            velocity: 1.0,
            ..Cart::default()
        });
        h2.extend([a.w_h2, f.w_h2]);
        l2.extend([a.wt_l2, f.wt_l2]);
        Scales { h2, l2 }
    }

    /// `(sum_j |z_j| |A_j|, sum_j |z_t,j| |B_j|)`: the sizes of the parts of the two fields,
    /// each at least the norm.
    fn parts(&self, s: &ModalState, c: &Cart) -> (f64, f64) {
        let parts = |modal: &[f64], cart: [f64; 2], col: &[f64]| {
            let z = modal.iter().chain(&cart);
            z.zip(col).map(|(z, a)| z.abs() * a).sum::<f64>()
        };
        (
            parts(&s.eta, [c.acceleration, c.position], &self.h2),
            parts(&s.eta_dot, [c.jerk, c.velocity], &self.l2),
        )
    }
}

/// Worst relative difference of one category of states, with the `kappa` it came with.
#[derive(Default)]
struct Worst {
    rel: f64,
    kappa: f64,
    max_kappa: f64,
    ratio: f64,
    count: usize,
}

impl Worst {
    fn add(&mut self, rel: f64, kappa: f64) {
        self.count += 1;
        self.max_kappa = self.max_kappa.max(kappa);
        self.ratio = self.ratio.max(rel / (f64::EPSILON * kappa));
        if rel >= self.rel {
            (self.rel, self.kappa) = (rel, kappa);
        }
    }
}

/// Compares one state; returns nothing, fails on a difference beyond the bound.
struct Check<'a> {
    plant: &'a Plant,
    scales: Scales,
    label: String,
    h2: Worst,
    l2: Worst,
}

impl<'a> Check<'a> {
    fn new(plant: &'a Plant, label: String) -> Self {
        Check {
            plant,
            scales: Scales::new(plant),
            label,
            h2: Worst::default(),
            l2: Worst::default(),
        }
    }

    /// The oracle's norms of `s` under `c`, each from the state scaled by a power of two that
    /// brings the size of its parts near 1 (exact, unless a scaled entry leaves the normal
    /// range): the quadrature's squares lose bits below about `1e-154` and overflow above
    /// `1e154`.
    fn oracle(&self, s: &ModalState, c: &Cart) -> Norms {
        let scaled = |k: i32| {
            let f = 2f64.powi(k);
            let mut t = s.clone();
            t.eta.iter_mut().chain(&mut t.eta_dot).for_each(|v| *v *= f);
            let d = [c.position, c.velocity, c.acceleration, c.jerk, c.snap];
            (
                self.plant
                    .norms_quadrature(&t, &Cart::from(d.map(|v| v * f))),
                f,
            )
        };
        let (ph, pt) = self.scales.parts(s, c);
        let exponent = |n: f64| {
            if n > 0.0 {
                (-n.log2().round() as i32).clamp(-1000, 1000)
            } else {
                0
            }
        };
        let (h, fh) = scaled(exponent(ph));
        let (t, ft) = scaled(exponent(pt));
        Norms {
            w_h2: h.w_h2 / fh,
            wt_l2: t.wt_l2 / ft,
        }
    }

    fn state(&mut self, what: &str, s: &ModalState, c: &Cart) {
        let fast = self.plant.norms(s, c);
        let oracle = self.oracle(s, c);
        let (ph, pt) = self.scales.parts(s, c);
        let (kh, kt) = (ph / oracle.w_h2, pt / oracle.wt_l2);
        // The bound: C eps kappa with C = 4 (N + 2) + nq, linear in the lengths of the sums:
        // both forms sum N + 2 terms per entry, the oracle adds the nq points' squares and the
        // Householder reflections run over 3 nq rows (their errors grow like sqrt(nq) eps in
        // practice, nq eps at worst); the halving of the relative error by the square root is
        // not counted.
        let terms = 4 * (self.plant.modes() + 2) + self.plant.quadrature_points();
        let bound = terms as f64 * f64::EPSILON;
        for (name, f, o, k, worst) in [
            ("H2", fast.w_h2, oracle.w_h2, kh, &mut self.h2),
            ("L2", fast.wt_l2, oracle.wt_l2, kt, &mut self.l2),
        ] {
            assert!(
                f.is_finite() && o.is_finite(),
                "{} {what}: {f} {o}",
                self.label
            );
            if o == 0.0 {
                assert_eq!(f, 0.0, "{} {what} {name}: 0 by the quadrature", self.label);
                continue;
            }
            let rel = (f - o).abs() / o;
            assert!(
                rel <= bound * k,
                "{} {what} {name}: {f:e} vs {o:e}, rel {rel:.2e}, kappa {k:.2e}",
                self.label
            );
            worst.add(rel, k);
        }
    }

    fn report(&self, what: &str) {
        for (name, w) in [("H2", &self.h2), ("L2", &self.l2)] {
            println!(
                "{:34} {what:12} {name}: {:5} states, worst rel {:.2e} (kappa {:.1e}), \
                 max kappa {:.1e}, max rel/(eps kappa) {:.2}",
                self.label, w.count, w.rel, w.kappa, w.max_kappa, w.ratio
            );
        }
    }

    fn reset(&mut self) {
        self.h2 = Worst::default();
        self.l2 = Worst::default();
    }
}

fn configs() -> Vec<(String, PlantConfig)> {
    let mut out = Vec::new();
    for (name, discretization) in [
        ("fem", PlantConfig::default().discretization),
        ("fd", Discretization::PAPER_FD),
    ] {
        for modes in [1, 4, 16, 31] {
            for static_correction in [true, false] {
                out.push((
                    format!("{name} {modes:2} modes, static {static_correction:5}"),
                    PlantConfig {
                        discretization,
                        modes,
                        static_correction,
                        ..PlantConfig::default()
                    },
                ));
            }
        }
    }
    out
}

fn random_cart(rng: &mut Rng, amplitude: f64) -> Cart {
    Cart::from([(); 5].map(|_| amplitude * rng.sym()))
}

#[test]
fn factored_norms_match_the_quadrature_on_random_and_cancelling_states() {
    let beam = paper_beam();
    let mut rng = Rng(0x5eed);
    for (label, cfg) in configs() {
        let p = build(&beam, &cfg);
        let n = p.modes();
        let mut check = Check::new(&p, label);
        // Random states: every mode of amplitude `a`, and every mode scaled to an equal
        // contribution `a` (eta_n = a g / |A_n|), with a random cart motion of amplitude a.
        for exponent in [-170, -100, -12, 0, 12, 100, 170] {
            let amp = 10f64.powi(exponent);
            for k in 0..200 {
                let mut s = p.rest_state(0.0);
                for j in 0..n {
                    let (sh, st) = if k % 2 == 0 {
                        (1.0, 1.0)
                    } else {
                        (1.0 / check.scales.h2[j], 1.0 / check.scales.l2[j])
                    };
                    s.eta[j] = amp * sh * rng.sym();
                    s.eta_dot[j] = amp * st * rng.sym();
                }
                let c = random_cart(&mut rng, amp);
                check.state("random", &s, &c);
            }
        }
        check.report("random");
        check.reset();
        // At rest relative to the cart: w = f, w_t = f' (and the static deflection with f'').
        let rest = p.rest_state(0.0);
        check.state("zero", &rest, &Cart::default());
        for _ in 0..50 {
            let c = Cart {
                position: rng.sym(),
                velocity: rng.sym(),
                ..Cart::default()
            };
            check.state("rest", &rest, &c);
            let c = Cart {
                acceleration: rng.sym(),
                jerk: rng.sym(),
                ..c
            };
            check.state("rest, accelerating", &rest, &c);
        }
        check.report("at rest");
        // At rest without acceleration w = f, w_t = f' exactly: both norms are |f| sqrt(L)
        // (the weights sum to L; both rules integrate constants exactly): which form is
        // nearer. The quadrature adds nq squares in order, the factored form one.
        let (mut fast_err, mut quad_err): (f64, f64) = (0.0, 0.0);
        for _ in 0..200 {
            let f = rng.sym();
            let c = Cart {
                position: f,
                velocity: f,
                ..Cart::default()
            };
            let exact = f.abs() * p.length().sqrt();
            let (a, b) = (p.norms(&rest, &c), p.norms_quadrature(&rest, &c));
            for (err, v) in [(&mut fast_err, a), (&mut quad_err, b)] {
                *err = err.max((v.w_h2 / exact - 1.0).abs());
                *err = err.max((v.wt_l2 / exact - 1.0).abs());
            }
        }
        println!(
            "{:34} w = f exactly: |rel error| factored {fast_err:.2e}, quadrature {quad_err:.2e}",
            check.label
        );
        let bound = (4 * (n + 2) + p.quadrature_points()) as f64 * f64::EPSILON;
        assert!(fast_err <= bound && quad_err <= bound);
        check.reset();
        // Cancellations: (1) the beam at rest at 0 while the cart is at f (and moves at f'):
        // the modes carry r = -f (and r_t = -f'), w = f + r is what the modes cannot represent
        // of a constant; (2) the modes' combination concentrated at the tip mass,
        // eta_n = m phi_n(0): its field over (0, L) is what the tip's share leaves (the modes'
        // mass norm is mostly the tip's), the L2 norm cancels between the modes;
        // (3) quasi-static, eta_n = -Gamma_n f'' / omega_n^2, the static correction's
        // counterpart; each with small random perturbations of relative size 10^-k.
        let at_zero = |_: f64| [0.0; 4];
        let tip = p.tip().w.clone();
        for _ in 0..50 {
            let f = rng.sym();
            let fv = rng.sym();
            let s = p.initial_state(0.0, &at_zero, f, fv);
            let c = Cart {
                position: f,
                velocity: fv,
                ..Cart::default()
            };
            check.state("cart moved, beam at 0", &s, &c);
            for k in [4, 8, 12] {
                let mut s = p.rest_state(0.0);
                let e = 10f64.powi(-k);
                for j in 0..n {
                    s.eta[j] = beam.tip_mass * tip[j] * (1.0 + e * rng.sym());
                    s.eta_dot[j] = beam.tip_mass * tip[j] * (1.0 + e * rng.sym());
                }
                check.state("tip-concentrated", &s, &Cart::default());
                let a = rng.sym();
                for j in 0..n {
                    let qs = -p.participation()[j] * a / p.omegas()[j].powi(2);
                    s.eta[j] = qs * (1.0 + e * rng.sym());
                    s.eta_dot[j] = qs * (1.0 + e * rng.sym());
                }
                let c = Cart {
                    acceleration: a,
                    jerk: a,
                    ..Cart::default()
                };
                check.state("quasi-static", &s, &c);
            }
        }
        check.report("cancelling");
    }
}

#[test]
fn factored_norms_match_the_quadrature_during_the_default_move() {
    let beam = paper_beam();
    let pl = Planner::new(&PlannerConfig::paper_example1()).unwrap();
    let cart = |t: f64| {
        let mut d = [0.0; 5];
        pl.input_derivatives(t, &mut d);
        Cart::from(d)
    };
    for cfg in [
        PlantConfig::default(),
        PlantConfig {
            discretization: Discretization::PAPER_FD,
            ..PlantConfig::default()
        },
    ] {
        let p = build(&beam, &cfg);
        let label = format!("{:?}", cfg.discretization);
        let mut check = Check::new(&p, label);
        let planned = |x: f64| {
            let s = pl.state(x, 0.0);
            [s.w, s.w_x, s.w_t, s.w_xt]
        };
        let c0 = cart(0.0);
        let mut s = p.initial_state(0.0, &planned, c0.position, c0.velocity);
        let mut st = Stepper::new(&p);
        let mut accel = |t: f64, out: &mut [f64]| {
            pl.input_derivatives(t, out);
        };
        check.state("t = 0", &s, &c0);
        let h = 1e-3;
        for _ in 0..3000 {
            p.step_smooth(&mut st, &mut s, h, &mut accel).unwrap();
            check.state("move", &s, &cart(s.time));
        }
        check.report("Example 1");
        let end = p.norms(&s, &cart(s.time));
        println!(
            "   at t = 3: ||w||_H2 = {:.3e}, ||w_t||_L2 = {:.3e}",
            end.w_h2, end.wt_l2
        );
    }
}
