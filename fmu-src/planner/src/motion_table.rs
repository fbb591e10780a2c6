//! A piecewise Chebyshev interpolant of a running cart motion `f, f', ..., f^(5)` over the time
//! until it rests, for the minimal-time search of a run-time command ([`crate::chain`]).
//!
//! The search of a command's move on a running plan ([`crate::mintime`], [`crate::Base::Motion`])
//! evaluates the running motion at every grid point of every trial duration: about 12,000 to
//! 14,000 evaluations per command, each an exact jet of order `2N + 5` of every running move
//! (about 4 us for the paper's beam). The motion is smooth on `[t1, t_rest]` and constant
//! after `t_rest`, so the search gets it from this table instead: `[t1, t_rest]` cut at the
//! ends of the running moves, each segment in pieces of at most `1 / MIN_PIECES` of the
//! interval ([`MIN_PIECES`]), on each the Chebyshev interpolant of degree [`DEGREE`] of every
//! derivative at the Chebyshev points of the first kind (the construction of
//! [`crate::unit_table`]); a piece whose last two coefficients of some derivative exceed
//! [`TAIL_TOLERANCES`] times that derivative's largest magnitude at the nodes is bisected, at
//! most [`MAX_BISECTIONS`] times (the last tenths of a second of each running move, where its
//! transition flattens out, are where pieces are halved). A table that does not converge is
//! not used (the search takes the exact motion).
//!
//! The table's errors are far below what the search resolves: the limits hold to
//! [`crate::mintime::LIMIT_TOLERANCE`] (`1e-9`) of each limit, the table of `f .. f'''` is
//! within about [`TAIL_TOLERANCE`] (`1e-12`) of each derivative's peak, and the running motion
//! meets the limits itself, so its peaks are at most the limits (`f^(4)`, `f^(5)` only bound
//! the curvature in the check between grid points). `tests/chain_minimal.rs` measures it
//! against the exact motion: with two minimal moves running, 1.9e-15 (`f`) to 1.2e-13
//! (`f'''`) of each derivative's peak at 20,000 times, 1.2e-12 and 9.0e-12 for `f^(4)` and
//! `f^(5)` (held to [`TAIL_TOLERANCES`]), from 23 leaves and 889 exact evaluations.

use crate::unit_table::{clenshaw, ChebyshevPoints};

/// The derivatives held: `f, f', ..., f^(5)`.
pub const DERIVATIVES: usize = 6;

/// Degree of every piece's interpolant.
pub const DEGREE: usize = 23;

/// Pieces of equal width before bisection (a segment between two breaks has as many as the
/// cells of this width it spans, at least one).
pub const MIN_PIECES: usize = 8;

/// Most breaks of one table.
pub const MAX_BREAKS: usize = 64;

/// Most bisections of a piece (down to `1 / (MIN_PIECES 2^MAX_BISECTIONS)` of the interval).
pub const MAX_BISECTIONS: usize = 8;

/// The tail test of each derivative: [`TAIL_TOLERANCE`] for `f` to `f'''`; `f^(4)` and `f^(5)`
/// only bound the curvature in the search's check between grid points, where 1e-9 of their
/// peaks is plenty.
pub const TAIL_TOLERANCES: [f64; DERIVATIVES] = [
    TAIL_TOLERANCE,
    TAIL_TOLERANCE,
    TAIL_TOLERANCE,
    TAIL_TOLERANCE,
    1e-9,
    1e-9,
];

/// Most exact evaluations of one table (a motion that needs more is not tabled: about a third
/// of what the search's evaluations would cost).
pub const MAX_EVALUATIONS: usize = 4000;

/// Largest accepted magnitude of a piece's last two coefficients, relative to the
/// derivative's largest magnitude at the nodes.
pub const TAIL_TOLERANCE: f64 = 1e-12;

/// The running motion on `[start, rest_from]`, constant after (see the module documentation).
#[derive(Debug, Clone)]
pub struct MotionTable {
    start: f64,
    rest_from: f64,
    /// `MIN_PIECES / (rest_from - start)`, 1/s.
    scale: f64,
    /// For each of the [`MIN_PIECES`] cells of equal width, the leaf that holds its left end
    /// (the lookup starts there).
    first_leaf: Vec<usize>,
    /// Each leaf's left end and `2 / width`, in units of a cell, in order.
    leaves: Vec<(f64, f64)>,
    /// `DEGREE + 1` coefficient rows per leaf.
    coeffs: Vec<[f64; DERIVATIVES]>,
    /// The motion at `rest_from` (and after).
    rest: [f64; DERIVATIVES],
    /// Exact evaluations the table took.
    evaluations: usize,
}

impl MotionTable {
    /// The table of `exact` (which fills `f .. f^(5)` at a time) on `[start, rest_from]`, s,
    /// with the motion `exact(rest_from)` from `rest_from` on, and no piece across a time of
    /// `breaks` (the ends of running moves, where the motion is smooth but not analytic; times
    /// outside `(start, rest_from)` are ignored, at most [`MAX_BREAKS`] are used); `None` when
    /// the interval is empty or not finite, a value is not finite, or a piece does not converge
    /// within [`MAX_BISECTIONS`] and [`MAX_EVALUATIONS`].
    pub fn new(
        exact: impl Fn(f64, &mut [f64; DERIVATIVES]),
        start: f64,
        rest_from: f64,
        breaks: &[f64],
    ) -> Option<MotionTable> {
        let length = rest_from - start;
        if !(start.is_finite() && length.is_finite() && length > 0.0) {
            return None;
        }
        let m = DEGREE + 1;
        // Positions in units of a cell of the lookup grid: x = (t - start) MIN_PIECES / length.
        let width = length / MIN_PIECES as f64;
        let mut ends: Vec<f64> = breaks
            .iter()
            .filter(|t| **t > start + 1e-9 * length && **t < rest_from - 1e-9 * length)
            .take(MAX_BREAKS)
            .map(|t| (t - start) / width)
            .collect();
        ends.sort_by(f64::total_cmp);
        ends.dedup();
        ends.push(MIN_PIECES as f64);
        // The pieces: each segment between breaks in pieces of at most one cell.
        let mut pieces: Vec<(f64, f64)> = Vec::with_capacity(MIN_PIECES + 2 * ends.len());
        let mut from = 0.0f64;
        for &to in &ends {
            let count = (to - from).ceil().max(1.0) as usize;
            let w = (to - from) / count as f64;
            pieces.extend((0..count).map(|i| (from + i as f64 * w, w)));
            from = to;
        }
        let points = ChebyshevPoints::new(m);
        let values_on = |a: f64, w: f64, out: &mut [[f64; DERIVATIVES]]| -> bool {
            for (o, x) in out.iter_mut().zip(&points.nodes) {
                exact(start + (a + 0.5 * (1.0 + x) * w) * width, o);
            }
            out.iter().flatten().all(|v| v.is_finite())
        };
        // The nodes of the pieces first: the peaks the tails are measured against.
        let mut values = vec![[0.0; DERIVATIVES]; pieces.len() * m];
        for (&(a, w), piece) in pieces.iter().zip(values.chunks_exact_mut(m)) {
            if !values_on(a, w, piece) {
                return None;
            }
        }
        let mut evaluations = pieces.len() * m;
        let mut peak = [0.0f64; DERIVATIVES];
        for v in &values {
            for (p, q) in peak.iter_mut().zip(v) {
                *p = p.max(q.abs());
            }
        }
        let tail = |rows: &[[f64; DERIVATIVES]]| -> bool {
            rows[m - 2..].iter().all(|row| {
                row.iter()
                    .zip(&peak)
                    .zip(&TAIL_TOLERANCES)
                    .all(|((c, p), tol)| c.abs() <= tol * p)
            })
        };
        let mut leaves = Vec::with_capacity(2 * pieces.len());
        let mut coeffs = Vec::with_capacity(2 * pieces.len() * m);
        let mut rows = vec![[0.0; DERIVATIVES]; m];
        let mut half = vec![[0.0; DERIVATIVES]; m];
        for (i, &(a0, w0)) in pieces.iter().enumerate() {
            // Depth first, left half first, so the leaves come out in order; at most
            // MAX_BISECTIONS + 1 intervals wait.
            let mut stack = vec![(a0, w0, 0usize)];
            while let Some((a, w, depth)) = stack.pop() {
                let piece: &[[f64; DERIVATIVES]] = if depth == 0 {
                    &values[i * m..(i + 1) * m]
                } else {
                    if !values_on(a, w, &mut half) {
                        return None;
                    }
                    evaluations += m;
                    &half
                };
                points.coefficients(piece, &mut rows);
                if !tail(&rows) {
                    if depth == MAX_BISECTIONS || evaluations + 2 * m > MAX_EVALUATIONS {
                        return None;
                    }
                    stack.push((a + 0.5 * w, 0.5 * w, depth + 1));
                    stack.push((a, 0.5 * w, depth + 1));
                    continue;
                }
                leaves.push((a, 2.0 / w));
                coeffs.extend_from_slice(&rows);
            }
        }
        // For each cell of the lookup grid, the leaf that holds its left end.
        let mut first_leaf = Vec::with_capacity(MIN_PIECES);
        let mut l = 0;
        for c in 0..MIN_PIECES {
            while l + 1 < leaves.len() && leaves[l + 1].0 <= c as f64 {
                l += 1;
            }
            first_leaf.push(l);
        }
        let mut rest = [0.0; DERIVATIVES];
        exact(rest_from, &mut rest);
        evaluations += 1;
        if !rest.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(MotionTable {
            start,
            rest_from,
            scale: MIN_PIECES as f64 / length,
            first_leaf,
            leaves,
            coeffs,
            rest,
            evaluations,
        })
    }

    /// Number of leaves (pieces after bisection).
    pub fn leaves(&self) -> usize {
        self.leaves.len()
    }

    /// Exact evaluations the table took.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// `f .. f^(5)` at `t` (s): interpolated on `[start, rest_from)`, the motion at `rest_from`
    /// from there on; `t` before `start` is clamped to it.
    pub fn eval(&self, t: f64, out: &mut [f64; DERIVATIVES]) {
        if t >= self.rest_from {
            *out = self.rest;
            return;
        }
        let x = ((t - self.start) * self.scale).clamp(0.0, MIN_PIECES as f64);
        let i = (x as usize).min(MIN_PIECES - 1);
        let mut l = self.first_leaf[i];
        while l + 1 < self.leaves.len() && self.leaves[l + 1].0 <= x {
            l += 1;
        }
        let (left, two_over_width) = self.leaves[l];
        let xi = (x - left) * two_over_width - 1.0;
        let m = DEGREE + 1;
        *out = clenshaw(&self.coeffs[l * m..(l + 1) * m], xi);
    }
}
