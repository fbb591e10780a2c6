//! A piecewise Chebyshev interpolant of the planned outputs of a unit step of the flat output.
//!
//! The planned cart motion `f^N = sum_{l<=N} c_l y^(2l)` (paper eq. 4.3 with the coefficients
//! of Sec. 4) and the planned tip position `y1 = sum_l b_l y^(2l)` and rotation
//! `y2 = -sum_l a_l y^(2l)` are linear in the flat output `y`. For constant `y0`, `yT` the
//! planner's move is `y = y0 + (yT - y0) Phi(t - t0)` with `Phi = 1 - psi` (the Gevrey bump of
//! paper eq. 4.6-4.7, order `s`, duration `T`), and every run-time command of a chain with
//! fixed timing adds `A_i Phi(t - t_i)` with the same `Phi` ([`crate::chain`]). So every planned
//! output is `y0 R + sum (amplitude) U(tau)`, with `R` the outputs of the constant flat output
//! 1 (`f = c_0`, derivatives 0, tip `b_0`, `-a_0`) and `U(tau)` the outputs of the unit step
//! `Phi(tau)`: `f, f', ..., f^(5)` (m, m/s, ..., m/s^5 per m of amplitude), tip position (m/m)
//! and rotation (rad/m).
//!
//! [`UnitTable`] holds `U` on `[0, T]` as [`UnitTable::pieces`] pieces of equal width, on each
//! a Chebyshev interpolant of degree [`DEGREE`] in every quantity: the exact values (the
//! bump's jet of order `2N + 5`, [`Planner::outputs_from_flat_jet`]) at the `DEGREE + 1`
//! Chebyshev points of the first kind `x_j = cos(pi (j + 1/2) / (DEGREE + 1))` of each piece,
//! the coefficients by the discrete cosine sums
//! `a_k = 2/(DEGREE+1) sum_j U(x_j) cos(pi k (j + 1/2) / (DEGREE + 1))` (`a_0` halved), the
//! value by Clenshaw's recurrence. An evaluation is one piece index and `DEGREE` steps of the
//! recurrence over the 8 quantities at once instead of the bump's order-25 jet (the planner's
//! evaluation of `f, ..., f^(5)` for the paper's move: 0.11 us instead of about 2 us).
//!
//! The piece count is chosen per planner: from [`MIN_PIECES`] it is doubled until in every
//! piece the last two coefficients of every quantity are at most [`TAIL_TOLERANCE`] times
//! that quantity's largest magnitude at the nodes (the coefficients of these functions decay
//! geometrically, so the interpolation error is of the order of the last ones); at most
//! [`MAX_PIECES`], beyond which no table is built and the exact jets are used. `U` is Gevrey
//! of order `s` but not analytic at `0` and `T`; the end pieces are held to the same tail test
//! (all of `U`'s derivatives vanish there, so the values on them are small against the
//! maximum), and the tests sample a tenth of their times within `1e-3 T` of the ends.
//!
//! Convergence study (`cargo test --release -p planner --test unit_table -- --ignored
//! --nocapture`: the largest error over 20,000 random times of each quantity relative to its
//! largest magnitude over the move, against the exact jets; the worst of the 8 quantities):
//!
//! | case | degree 15 | degree 19 | degree 23 |
//! |---|---|---|---|
//! | paper beam, `N = 10`, `s = 1.5`, `T = 3` s | 16 pieces: 8.5e-13, 32: 5.8e-15 | 8: 2.4e-10, 16: 6.5e-15 | 8: 9.7e-13, 16: 7.0e-15 |
//! | uniform beam, `N = 4`, `s = 1.3`, `T = 2` s | 32: 1.7e-10, 64: 1.1e-14 | 32: 3.6e-14, 64: 1.0e-14 | 16: 2.7e-11, 32: 1.3e-14 |
//! | tapered beam, `N = 16`, `s = 1.8`, `T = 0.7` s | 32: 2.2e-10, 64: 1.6e-14 | 32: 1.4e-12, 64: 1.6e-14 | 16: 2.0e-9, 32: 1.7e-14 |
//!
//! More pieces or a higher degree do not lower the last figures (128 pieces give the same):
//! they are the rounding noise of the exact jets themselves, which differ by as much between
//! a time and the next `f64` (1e-14 to 3e-14 of the maximum for the second and third case,
//! 1e-14 for the paper's). Degree 23 converges with the fewest pieces (16 for the paper's
//! beam, 24 KiB of coefficients) at an evaluation cost of about 0.1 us; the tail test above
//! picks 16, 32 and 64 pieces for the three cases (64 for the third, where 32 would do, as its
//! last coefficients are 6e-14). The node values of the second half of the pieces follow from
//! the first half by the bump's symmetry (see [`UnitTable::with_layout`]), so the paper's table
//! costs 192 exact evaluations, about 0.5 ms. `tests/unit_table.rs` checks the planner's move
//! and a chain of commands on all three cases at 20,000 random times: within [`ACCURACY`] for
//! the paper's beam, within the larger of it and 4 times the measured noise of the exact path
//! for the other two.
//!
//! Outside `(0, T)` the table is not used: the planner's exact path gives the rest values there
//! (bitwise what it always gave).

use crate::plan::Planner;
use std::f64::consts::PI;

/// Cart derivatives the table holds: `f, f', ..., f^(5)`.
pub const TABLE_DERIVATIVES: usize = 6;

/// Quantities per point: the [`TABLE_DERIVATIVES`] cart derivatives, the tip position and the
/// tip rotation.
pub const QUANTITIES: usize = TABLE_DERIVATIVES + 2;

/// Degree of the Chebyshev interpolant on each piece (see the module documentation).
pub const DEGREE: usize = 23;

/// Fewest pieces tried.
pub const MIN_PIECES: usize = 16;

/// Most pieces: a planner whose unit step needs more (an `s` near 1, whose bump is nearly a
/// jump at `T/2`) gets no table.
pub const MAX_PIECES: usize = 256;

/// Largest accepted magnitude of the last two Chebyshev coefficients of a piece, relative to
/// the quantity's largest magnitude.
pub const TAIL_TOLERANCE: f64 = 5e-15;

/// The accuracy the table is tested to: the largest difference from the exact jets of every
/// quantity, relative to its largest magnitude over the move.
pub const ACCURACY: f64 = 1e-14;

/// The outputs of a unit step of the flat output on `[0, T]` (see the module documentation).
#[derive(Clone)]
pub struct UnitTable {
    duration: f64,
    pieces: usize,
    degree: usize,
    /// `pieces / T`, 1/s.
    scale: f64,
    /// `degree + 1` coefficient rows per piece, each row the quantities' coefficients of one
    /// Chebyshev polynomial.
    coeffs: Vec<[f64; QUANTITIES]>,
    /// The outputs of the constant flat output 1 (exact).
    rest: [f64; QUANTITIES],
    /// Largest magnitude of each quantity at the nodes.
    peak: [f64; QUANTITIES],
}

impl std::fmt::Debug for UnitTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UnitTable")
            .field("duration", &self.duration)
            .field("pieces", &self.pieces)
            .field("degree", &self.degree)
            .field("rest", &self.rest)
            .field("peak", &self.peak)
            .finish_non_exhaustive()
    }
}

/// The [`QUANTITIES`] outputs of the flat output's jet `y` (the cart derivatives, then the
/// tip position and rotation).
fn outputs_of(planner: &Planner, y: &crate::jet::Jet) -> [f64; QUANTITIES] {
    let mut out = [0.0; QUANTITIES];
    let (_, tip) = planner.outputs_from_flat_jet(y, &mut out[..TABLE_DERIVATIVES]);
    out[TABLE_DERIVATIVES] = tip[0];
    out[TABLE_DERIVATIVES + 1] = tip[1];
    out
}

/// The exact outputs of the unit step `Phi = 1 - psi` at `tau` (s).
fn exact_unit(planner: &Planner, tau: f64) -> [f64; QUANTITIES] {
    let order = planner.output_jet_order(TABLE_DERIVATIVES);
    outputs_of(planner, &(-planner.bump().jet(tau, order) + 1.0))
}

/// The `m` Chebyshev points of the first kind `x_j = cos(pi (j + 1/2) / m)` and the cosines
/// of the discrete cosine sums that give an interpolant's coefficients from its values there
/// (the construction of a piece of this table and of [`crate::motion_table`]'s).
pub(crate) struct ChebyshevPoints {
    /// `x_j`, `j < m`.
    pub nodes: Vec<f64>,
    /// `cos(pi i / (2m))`, `i < 4m`: `cos(pi k (j + 1/2) / m) = cos(pi (2j + 1) k / (2m))`.
    cosines: Vec<f64>,
}

impl ChebyshevPoints {
    pub fn new(m: usize) -> ChebyshevPoints {
        ChebyshevPoints {
            nodes: (0..m)
                .map(|j| (PI * (j as f64 + 0.5) / m as f64).cos())
                .collect(),
            cosines: (0..4 * m)
                .map(|i| (PI * i as f64 / (2 * m) as f64).cos())
                .collect(),
        }
    }

    /// The coefficients `a_k = 2/m sum_j v(x_j) cos(pi k (j + 1/2) / m)` (`a_0` halved) of
    /// every quantity into `rows` (`m` of them) from the values `v` at the nodes.
    pub fn coefficients<const Q: usize>(&self, values: &[[f64; Q]], rows: &mut [[f64; Q]]) {
        let m = self.nodes.len();
        for (k, row) in rows.iter_mut().enumerate() {
            *row = [0.0; Q];
            let w = if k == 0 { 1.0 } else { 2.0 } / m as f64;
            for (j, v) in values.iter().enumerate() {
                let c = self.cosines[((2 * j + 1) * k) % (4 * m)];
                for (r, q) in row.iter_mut().zip(v) {
                    *r += w * c * q;
                }
            }
        }
    }
}

/// `sum_k rows[k] T_k(xi)` for every quantity at once (Clenshaw's recurrence; `rows` not
/// empty): the value of one piece of a piecewise Chebyshev table (also
/// [`crate::motion_table`]'s).
#[inline]
pub(crate) fn clenshaw<const Q: usize>(rows: &[[f64; Q]], xi: f64) -> [f64; Q] {
    let two_xi = xi + xi;
    let mut b1 = [0.0; Q];
    let mut b2 = [0.0; Q];
    for row in rows[1..].iter().rev() {
        for q in 0..Q {
            let b0 = row[q] + two_xi * b1[q] - b2[q];
            b2[q] = b1[q];
            b1[q] = b0;
        }
    }
    std::array::from_fn(|q| rows[0][q] + xi * b1[q] - b2[q])
}

impl UnitTable {
    /// The table of `planner`'s unit step with the piece count chosen as in the module
    /// documentation; `None` when [`MAX_PIECES`] pieces do not converge, a value is not finite,
    /// or the planner has fewer than [`TABLE_DERIVATIVES`] valid derivatives.
    pub fn new(planner: &Planner) -> Option<UnitTable> {
        // The bump's transition around `T/2` has the half width `T sigma`,
        // `sigma = 1 / sqrt(8 p 4^p)`, `p = 1/(s-1)`: start where a piece is about `4 T sigma`
        // wide (`1/(4 sigma)` pieces), and give up at once when that is beyond MAX_PIECES.
        let p = 1.0 / (planner.config().s - 1.0);
        let estimate = (8.0 * p * 4f64.powf(p)).sqrt() / 4.0;
        if estimate.is_nan() || estimate > MAX_PIECES as f64 {
            return None;
        }
        let mut pieces = (estimate.ceil() as usize)
            .next_power_of_two()
            .max(MIN_PIECES);
        while pieces <= MAX_PIECES {
            let table = UnitTable::with_layout(planner, pieces, DEGREE)?;
            if table.converged() {
                return Some(table);
            }
            pieces *= 2;
        }
        None
    }

    /// The table with `pieces` pieces of degree `degree` (at least 1), without the convergence
    /// test (the study of the module documentation); `None` when a value is not finite. With
    /// `psi(T - t) = 1 - psi(t)` (the bump of paper eq. 4.6-4.7) the values at the nodes of the
    /// second half of the pieces are the first half's reflected, `U_q(T - tau) = R_q -+
    /// U_q(tau)`, not new jets.
    pub fn with_layout(planner: &Planner, pieces: usize, degree: usize) -> Option<UnitTable> {
        if planner.max_derivative_order() + 1 < TABLE_DERIVATIVES || pieces == 0 || degree == 0 {
            return None;
        }
        let duration = planner.config().duration;
        let width = duration / pieces as f64;
        let m = degree + 1;
        let points = ChebyshevPoints::new(m);
        let order = planner.output_jet_order(TABLE_DERIVATIVES);
        let rest = outputs_of(planner, &crate::jet::Jet::constant(1.0, order));
        // psi(T - t) = 1 - psi(t), so Phi^(k)(T - tau) = (-1)^(k+1) Phi^(k)(tau) for k >= 1 and
        // U_q(T - tau) = R_q + sign_q U_q(tau): sign -1 for f^(n) with n even and for the tip
        // values (sums of even derivatives), +1 for n odd. The nodes of piece `pieces - 1 - i`
        // are those of piece `i` reflected, so the second half needs no jets.
        let sign: [f64; QUANTITIES] = std::array::from_fn(|q| {
            if q < TABLE_DERIVATIVES && q % 2 == 1 {
                1.0
            } else {
                -1.0
            }
        });
        let mut values = vec![[0.0; QUANTITIES]; pieces * m];
        let mut peak = [0.0f64; QUANTITIES];
        for i in 0..pieces {
            for (j, x) in points.nodes.iter().enumerate() {
                let v = if 2 * i >= pieces {
                    let mirror = values[(pieces - 1 - i) * m + (m - 1 - j)];
                    std::array::from_fn(|q| rest[q] + sign[q] * mirror[q])
                } else {
                    exact_unit(planner, (i as f64 + 0.5 * (1.0 + x)) * width)
                };
                for (p, q) in peak.iter_mut().zip(v.iter()) {
                    if !q.is_finite() {
                        return None;
                    }
                    *p = p.max(q.abs());
                }
                values[i * m + j] = v;
            }
        }
        let mut coeffs = vec![[0.0; QUANTITIES]; pieces * m];
        for (rows, piece) in coeffs.chunks_exact_mut(m).zip(values.chunks_exact(m)) {
            points.coefficients(piece, rows);
        }
        Some(UnitTable {
            duration,
            pieces,
            degree,
            scale: pieces as f64 / duration,
            coeffs,
            rest,
            peak,
        })
    }

    /// Largest magnitude of the last two Chebyshev coefficients over the pieces, of each
    /// quantity, relative to the quantity's peak (the convergence measure).
    pub fn tail(&self) -> [f64; QUANTITIES] {
        let m = self.degree + 1;
        let mut tail = [0.0f64; QUANTITIES];
        for rows in self.coeffs.chunks_exact(m) {
            for row in &rows[m.saturating_sub(2)..] {
                for (t, c) in tail.iter_mut().zip(row) {
                    *t = t.max(c.abs());
                }
            }
        }
        std::array::from_fn(|q| tail[q] / self.peak[q])
    }

    /// Whether [`Self::tail`] is within [`TAIL_TOLERANCE`] for every quantity.
    fn converged(&self) -> bool {
        self.tail().iter().all(|&t| t <= TAIL_TOLERANCE)
    }

    /// Duration `T` of the step, s.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Number of pieces of `[0, T]`.
    pub fn pieces(&self) -> usize {
        self.pieces
    }

    /// Degree of the interpolant on each piece.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The outputs of the constant flat output 1: `f = c_0`, derivatives 0, tip position `b_0`,
    /// rotation `-a_0` (exactly what the planner's exact path gives at rest, per m).
    pub fn rest(&self) -> &[f64; QUANTITIES] {
        &self.rest
    }

    /// Largest magnitude of each quantity of the unit step at the table's nodes.
    pub fn peak(&self) -> &[f64; QUANTITIES] {
        &self.peak
    }

    /// The interpolated unit-step outputs at `tau` (s), meant for `tau` in `(0, T)`; `tau` is
    /// clamped to `[0, T]`.
    #[inline]
    pub fn eval(&self, tau: f64) -> [f64; QUANTITIES] {
        let x = (tau * self.scale).clamp(0.0, self.pieces as f64);
        let i = (x as usize).min(self.pieces - 1);
        let xi = 2.0 * (x - i as f64) - 1.0;
        let m = self.degree + 1;
        clenshaw(&self.coeffs[i * m..(i + 1) * m], xi)
    }
}
