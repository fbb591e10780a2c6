//! Uniform beam: the generating functions are polynomials with rational coefficients. The oracle
//! builds them exactly (big rationals, monomial basis) from the ODEs and initial conditions of
//! paper eq. 3.3-3.14 and compares values and the first three x-derivatives with the Chebyshev
//! construction, relative to each function's sup norm on `[0, L]` (taken over the sample
//! points), for `k <= 12`.

use num_rational::BigRational;
use planner::{BeamProfile, GeneratingFunctions};

type Q = BigRational;

fn q(v: f64) -> Q {
    Q::from_float(v).unwrap()
}

fn zero() -> Q {
    q(0.0)
}

/// Monomial coefficients `p[n]` of `x^n`.
#[derive(Clone)]
struct Poly(Vec<Q>);

impl Poly {
    /// `int_0^x p + c`.
    fn integrate(&self, c: Q) -> Poly {
        let mut out = vec![c];
        for (n, a) in self.0.iter().enumerate() {
            out.push(a / Q::from_integer((n as i64 + 1).into()));
        }
        Poly(out)
    }
    fn scale(&self, s: &Q) -> Poly {
        Poly(self.0.iter().map(|a| a * s).collect())
    }
    fn derivative(&self) -> Poly {
        Poly(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(n, a)| a * Q::from_integer((n as i64).into()))
                .collect(),
        )
    }
    fn eval(&self, x: &Q) -> f64 {
        let mut s = zero();
        for a in self.0.iter().rev() {
            s = s * x + a;
        }
        let (n, d) = (s.numer().clone(), s.denom().clone());
        // Ratio of big integers to f64 without overflow: scale by powers of two.
        let nb = n.bits() as i64;
        let db = d.bits() as i64;
        let shift = nb - db - 60;
        let (n2, d2) = if shift > 0 {
            (n, d << (shift as usize))
        } else {
            (n << ((-shift) as usize), d)
        };
        let v = num_rational::BigRational::new(n2, d2).to_integer();
        let vf: f64 = v.to_string().parse().unwrap();
        vf * 2f64.powi(shift as i32)
    }
}

/// `g_0..=g_kmax` (`rotation = false`) or `h_0..=h_kmax` exactly.
fn exact_family(rho: f64, ei: f64, m: f64, j: f64, kmax: usize, rotation: bool) -> Vec<Poly> {
    let (rho, ei, m, j) = (q(rho), q(ei), q(m), q(j));
    let mut out = vec![if rotation {
        Poly(vec![zero(), q(1.0)])
    } else {
        Poly(vec![q(1.0)])
    }];
    for k in 1..=kmax {
        // (EI g'')'' = -rho g_{k-1}; (EI g'')'(0) = -m for g_1; EI g''(0) = J for h_1.
        let rhs = out[k - 1].scale(&(-rho.clone()));
        let m1 = rhs.integrate(if k == 1 && !rotation {
            -m.clone()
        } else {
            zero()
        });
        let mm = m1.integrate(if k == 1 && rotation {
            j.clone()
        } else {
            zero()
        });
        let d2 = mm.scale(&(q(1.0) / ei.clone()));
        out.push(d2.integrate(zero()).integrate(zero()));
    }
    out
}

#[test]
fn uniform_beam_matches_exact_polynomials() {
    let (l, rho, ei, m, j) = (0.5, 0.11, 0.29, 0.4, 1.86e-4);
    let p = BeamProfile::new(l, m, j, "0.11", "0.29").unwrap();
    let kmax = 12;
    let gf = GeneratingFunctions::new(&p, kmax).unwrap();
    let xs: Vec<f64> = (0..=20).map(|i| l * i as f64 / 20.0).collect();
    let mut worst: f64 = 0.0;
    for rotation in [false, true] {
        let exact = exact_family(rho, ei, m, j, kmax, rotation);
        for (k, poly) in exact.iter().enumerate() {
            let mut derivs = vec![poly.clone()];
            for _ in 0..3 {
                let d = derivs.last().unwrap().derivative();
                derivs.push(d);
            }
            for (order, d) in derivs.iter().enumerate() {
                let ex: Vec<f64> = xs.iter().map(|&x| d.eval(&q(x))).collect();
                let sup = ex.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                if sup == 0.0 {
                    continue;
                }
                for (i, &x) in xs.iter().enumerate() {
                    let got = if rotation { gf.h(k, x) } else { gf.g(k, x) }[order];
                    let rel = (got - ex[i]).abs() / sup;
                    worst = worst.max(rel);
                    assert!(
                        rel < 1e-14,
                        "{}_{k} derivative {order} at x = {x}: {got:e} vs {:e} (rel {rel:e})",
                        if rotation { "h" } else { "g" },
                        ex[i]
                    );
                }
            }
        }
    }
    println!("uniform beam, k <= {kmax}: worst error relative to sup norm = {worst:.2e}");
}
