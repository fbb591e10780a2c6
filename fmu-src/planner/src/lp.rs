//! A small dense linear-program solver for problems with few variables and many rows: the
//! bounded-variable dual simplex in its active-set form.
//!
//! ```text
//! minimize  c^T x   subject to   lo_i <= r_i^T x <= hi_i   (rows, either side may be infinite)
//!                                e_k^T x = d_k               (equalities)
//!                                l_j <= x_j <= u_j           (finite bounds on every variable)
//! ```
//!
//! A vertex is given by `n` active constraints (every equality, and rows or bounds on one of
//! their sides, written `a^T x <= b`), the matrix `A_W` of their normals regular. The method
//! keeps the vertex dual feasible (`c + A_W^T lambda = 0` with `lambda >= 0` on the inequalities)
//! and moves toward primal feasibility: the most violated constraint (distance
//! `(a^T x - b) / |a|`) enters, the ratio test `min lambda_w / u_w` over `A_W^T u = a` picks the
//! leaving one (two-pass Harris test with tolerance, the largest `u_w` among the near-ties), so the
//! objective never decreases. The start is the vertex of the bounds and the equalities (every
//! variable not needed by the equalities at the bound its reduced cost points to), which is dual
//! feasible for any `c`; the finite bounds make that possible. A vertex from an earlier problem
//! of the same shape can be given as a warm start; it is used when it is still dual feasible,
//! and repaired when it is not (rows with negative multipliers replaced by variable bounds,
//! [`Lp::solve_warm_any`]). A caller that only needs to know whether the optimum is below a
//! value sets [`Lp::objective_cutoff`]: every vertex is dual feasible, so its objective bounds
//! the optimum from below.
//!
//! The inverse of `A_W` is updated by the rank-one formula of each replaced row (`O(n^2)`, `n`
//! is a few tens) and factorized afresh every [`REFACTOR_INTERVAL`] iterations and at an
//! optimum, so round-off cannot accumulate beyond a few updates; the cost per iteration is
//! dominated by the `m n` products that find the most violated row (the activities `R x`,
//! swept by columns). When the objective stalls for `2 n` iterations (degenerate steps) the
//! entering and leaving choices switch to the lowest index (Bland's rule), which cannot cycle.

/// Relative feasibility tolerance: a constraint counts as violated when its distance exceeds
/// this times `1 + |b| / |a|`.
pub const FEASIBILITY_TOLERANCE: f64 = 1e-10;

/// Dual feasibility tolerance on the multipliers (relative to the largest of them and `|c|`).
pub const OPTIMALITY_TOLERANCE: f64 = 1e-11;

/// Entries of the ratio test below this fraction of the largest are not pivots (keeps the
/// active sets well conditioned).
pub const PIVOT_TOLERANCE: f64 = 1e-7;

/// Why the solver returned no solution.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LpError {
    /// The constraints cannot all hold (a dual ray was found at the given iteration).
    #[error("the linear program is infeasible (constraint {constraint:?} cannot be met, iteration {iteration})")]
    Infeasible {
        /// The constraint that could not enter.
        constraint: Constraint,
        /// Iteration at which it was detected.
        iteration: usize,
    },
    /// More iterations than the cap ([`Lp::max_iterations`]).
    #[error("the dual simplex did not finish within {iterations} iterations")]
    IterationLimit {
        /// The cap.
        iterations: usize,
    },
    /// The objective of a (dual feasible) vertex passed [`Lp::objective_cutoff`]: the optimum
    /// is at least `objective`.
    #[error("the objective passed the cutoff: the optimum is at least {objective} (iteration {iterations})")]
    Cutoff {
        /// The objective reached, a lower bound of the optimum.
        objective: f64,
        /// The vertex reached (a dual feasible warm start).
        active: Vec<Constraint>,
        /// Iterations taken.
        iterations: usize,
    },
    /// The problem data are inconsistent (lengths, non-finite or crossed bounds).
    #[error("bad linear program: {reason}")]
    BadProblem {
        /// What is wrong.
        reason: String,
    },
}

/// One side of one constraint, written `a^T x <= b`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Constraint {
    /// Equality `k` (always active; its multiplier is free).
    Equality(usize),
    /// `r_i^T x <= hi_i`.
    RowUpper(usize),
    /// `r_i^T x >= lo_i`.
    RowLower(usize),
    /// `x_j <= u_j`.
    VarUpper(usize),
    /// `x_j >= l_j`.
    VarLower(usize),
}

/// A linear program in the form of the module documentation (row-major dense rows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Lp {
    /// Number of variables `n`.
    pub n: usize,
    /// Objective `c` (`n`).
    pub cost: Vec<f64>,
    /// Variable bounds (`n` each, finite, `l <= u`).
    pub lower: Vec<f64>,
    /// Upper variable bounds.
    pub upper: Vec<f64>,
    /// Rows `r_i`, `m n` values row by row.
    pub rows: Vec<f64>,
    /// Row lower bounds (`-inf` for none).
    pub row_lo: Vec<f64>,
    /// Row upper bounds (`+inf` for none).
    pub row_hi: Vec<f64>,
    /// Spreads `g_i >= 0` of the rows on the last variable `x_{n-1}` (empty: none): row `i`
    /// stands for `r_i^T x - g_i x_{n-1} <= hi_i` and `r_i^T x + g_i x_{n-1} >= lo_i`, i.e.
    /// `|r_i^T x - b| <= g_i x_{n-1}` for `lo_i = hi_i = b` (a limit on both sides of a rate
    /// in one row: one activity `r_i^T x` serves both sides).
    pub spread: Vec<f64>,
    /// Equality normals, `k n` values.
    pub eq: Vec<f64>,
    /// Equality right-hand sides.
    pub eq_rhs: Vec<f64>,
    /// Iteration cap (0: `50 (n + m) + 1000`).
    pub max_iterations: usize,
    /// Stop with [`LpError::Cutoff`] once the objective passes this value (`None`: solve to
    /// the optimum). Every vertex of the dual simplex is dual feasible, so its objective is a
    /// lower bound of the optimum (to the dual slack of a warm start): a caller that only needs
    /// to know whether the optimum is below a value can stop there.
    pub objective_cutoff: Option<f64>,
}

/// An optimal vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct LpSolution {
    /// The solution `x`.
    pub x: Vec<f64>,
    /// `c^T x`.
    pub objective: f64,
    /// The active constraints of the vertex (reusable as a warm start).
    pub active: Vec<Constraint>,
    /// Multipliers of the active constraints (`>= 0` except for equalities).
    pub multipliers: Vec<f64>,
    /// Dual simplex iterations.
    pub iterations: usize,
    /// Whether the warm start was used.
    pub warm: bool,
}

/// Dense LU with partial pivoting of an `n x n` row-major matrix; `None` if a pivot is below
/// `1e-13` of the largest entry.
struct Lu {
    n: usize,
    a: Vec<f64>,
    perm: Vec<usize>,
}

impl Lu {
    fn new(n: usize, mut a: Vec<f64>) -> Option<Lu> {
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let (p, pv) = (k..n)
                .map(|i| (i, a[i * n + k].abs()))
                .fold((k, -1.0), |b, c| if c.1 > b.1 { c } else { b });
            if pv <= 1e-13 * scale {
                return None;
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                perm.swap(k, p);
            }
            let d = a[k * n + k];
            for i in k + 1..n {
                let f = a[i * n + k] / d;
                a[i * n + k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= f * a[k * n + j];
                    }
                }
            }
        }
        Some(Lu { n, a, perm })
    }

    /// Solves `A x = b`.
    fn solve(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut x: Vec<f64> = self.perm.iter().map(|&p| b[p]).collect();
        for i in 0..n {
            let mut s = x[i];
            for (aij, xj) in self.a[i * n..i * n + i].iter().zip(&x[..i]) {
                s -= aij * xj;
            }
            x[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for (aij, xj) in self.a[i * n + i + 1..(i + 1) * n].iter().zip(&x[i + 1..]) {
                s -= aij * xj;
            }
            x[i] = s / self.a[i * n + i];
        }
        x
    }

    /// Solves `A^T y = b`.
    fn solve_transposed(&self, b: &[f64]) -> Vec<f64> {
        let n = self.n;
        // A = P^T L U: A^T y = U^T L^T P y = b.
        let mut z = b.to_vec();
        for i in 0..n {
            let mut s = z[i];
            for (j, zj) in z[..i].iter().enumerate() {
                s -= self.a[j * n + i] * zj;
            }
            z[i] = s / self.a[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = z[i];
            for (j, zj) in z.iter().enumerate().skip(i + 1) {
                s -= self.a[j * n + i] * zj;
            }
            z[i] = s;
        }
        let mut y = vec![0.0; n];
        for (i, &p) in self.perm.iter().enumerate() {
            y[p] = z[i];
        }
        y
    }
}

/// What the search for the entering constraint needs of every row, computed once per solve:
/// the rows by columns (the activities `R x` as `n` sweeps over `m` contiguous values, which
/// vectorize, instead of `m` dots of length `n`), the spreads times the last variable are
/// subtracted per side; `1 / |a|` of each side's normal and the excess thresholds
/// `FEASIBILITY_TOLERANCE (|a| + |b|)` (infinite for a side without a bound).
struct Pricing {
    columns: Vec<f64>,
    inv_norm_hi: Vec<f64>,
    inv_norm_lo: Vec<f64>,
    threshold_hi: Vec<f64>,
    threshold_lo: Vec<f64>,
}

impl Pricing {
    fn new(lp: &Lp, (norm_hi, norm_lo): (Vec<f64>, Vec<f64>)) -> Pricing {
        let threshold = |b: f64, norm: f64| {
            if b.is_finite() {
                FEASIBILITY_TOLERANCE * (norm + b.abs())
            } else {
                f64::INFINITY
            }
        };
        let (m, n) = (lp.row_count(), lp.n);
        let mut columns = vec![0.0; m * n];
        for (i, row) in lp.rows.chunks_exact(n).enumerate() {
            for (j, v) in row.iter().enumerate() {
                columns[j * m + i] = *v;
            }
        }
        Pricing {
            columns,
            threshold_hi: norm_hi
                .iter()
                .zip(&lp.row_hi)
                .map(|(&n, &b)| threshold(b, n))
                .collect(),
            threshold_lo: norm_lo
                .iter()
                .zip(&lp.row_lo)
                .map(|(&n, &b)| threshold(b, n))
                .collect(),
            inv_norm_hi: norm_hi.iter().map(|v| 1.0 / v).collect(),
            inv_norm_lo: norm_lo.iter().map(|v| 1.0 / v).collect(),
        }
    }
}

/// Iterations between two factorizations of the active set: in between, its inverse is
/// updated by the rank-one formula of each replaced row.
pub const REFACTOR_INTERVAL: usize = 32;

/// The inverse `B = A_W^{-1}` of the active set's normals (each scaled to unit length, as
/// [`Lp::factor`] scales them) and the scaled right-hand sides `b_W`: the vertex is `x = B
/// b_W`, the multipliers `-B^T c`, the entering normal in the active set's coordinates `B^T
/// a`. Replacing row `w` by a normal `a` (unit length) with `u = B^T a` updates it as
/// `B' = B - B e_w (u - e_w)^T / u_w` (Sherman-Morrison: `a_w^T B = e_w^T`), `O(n^2)` instead
/// of a new factorization's `O(n^3)`; after [`REFACTOR_INTERVAL`] updates it is factorized
/// afresh, and an optimum found through updates is confirmed with a fresh factorization.
struct Inverse {
    n: usize,
    /// `B`, row-major.
    inv: Vec<f64>,
    b: Vec<f64>,
    /// Rows replaced since the factorization.
    updates: usize,
}

impl Inverse {
    fn new(lp: &Lp, active: &[Constraint]) -> Option<Inverse> {
        let (lu, b) = lp.factor(active)?;
        Some(Inverse::from_factor(lp.n, &lu, b))
    }

    /// The inverse from a factorization of [`Lp::factor`] and its scaled right-hand sides.
    fn from_factor(n: usize, lu: &Lu, b: Vec<f64>) -> Inverse {
        let mut inv = vec![0.0; n * n];
        let mut e = vec![0.0; n];
        for k in 0..n {
            e.fill(0.0);
            e[k] = 1.0;
            for (i, v) in lu.solve(&e).into_iter().enumerate() {
                inv[i * n + k] = v;
            }
        }
        Inverse {
            n,
            inv,
            b,
            updates: 0,
        }
    }

    /// `B b_W`: the vertex.
    fn solve(&self) -> Vec<f64> {
        self.inv
            .chunks_exact(self.n)
            .map(|row| row.iter().zip(&self.b).map(|(a, b)| a * b).sum())
            .collect()
    }

    /// `B^T v`.
    fn solve_transposed(&self, v: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.n];
        for (row, vi) in self.inv.chunks_exact(self.n).zip(v) {
            for (o, r) in out.iter_mut().zip(row) {
                *o += r * vi;
            }
        }
        out
    }

    /// Row `w` replaced by the normal `a` (any length) with right-hand side `rhs` and `u = B^T
    /// a`; false when the pivot is not usable (the caller factorizes afresh).
    fn replace(&mut self, w: usize, a: &[f64], rhs: f64, u: &[f64]) -> bool {
        let n = self.n;
        let norm = a.iter().map(|v| v * v).sum::<f64>().sqrt();
        let pivot = u[w] / norm;
        if !(norm > 0.0 && pivot.is_finite() && pivot != 0.0) {
            return false;
        }
        let column: Vec<f64> = (0..n).map(|i| self.inv[i * n + w]).collect();
        let scale = 1.0 / (norm * pivot);
        for (row, d) in self.inv.chunks_exact_mut(n).zip(&column) {
            let f = d * scale;
            for (k, r) in row.iter_mut().enumerate() {
                let uk = if k == w { u[k] - norm } else { u[k] };
                *r -= f * uk;
            }
        }
        self.b[w] = rhs / norm;
        self.updates += 1;
        true
    }
}

fn singular() -> LpError {
    LpError::BadProblem {
        reason: "singular active set (numerically dependent constraints)".into(),
    }
}

impl Lp {
    /// Number of rows `m`.
    pub fn row_count(&self) -> usize {
        self.row_lo.len()
    }

    /// Number of equalities.
    pub fn equality_count(&self) -> usize {
        self.eq_rhs.len()
    }

    /// The spread `g_i` of row `i` (0 without spreads).
    fn spread_of(&self, i: usize) -> f64 {
        self.spread.get(i).copied().unwrap_or(0.0)
    }

    fn row(&self, i: usize) -> &[f64] {
        &self.rows[i * self.n..(i + 1) * self.n]
    }

    fn check(&self) -> Result<(), LpError> {
        let n = self.n;
        let bad = |reason: String| Err(LpError::BadProblem { reason });
        if n == 0 {
            return bad("no variables".into());
        }
        if self.cost.len() != n || self.lower.len() != n || self.upper.len() != n {
            return bad(format!(
                "cost/bounds lengths {}/{}/{} for n = {n}",
                self.cost.len(),
                self.lower.len(),
                self.upper.len()
            ));
        }
        let m = self.row_count();
        if self.row_hi.len() != m || self.rows.len() != m * n {
            return bad(format!(
                "{} rows of data for {m} lower and {} upper bounds",
                self.rows.len() as f64 / n as f64,
                self.row_hi.len()
            ));
        }
        if !(self.spread.is_empty()
            || (self.spread.len() == m && self.spread.iter().all(|g| g.is_finite() && *g >= 0.0)))
        {
            return bad(format!(
                "{} spreads for {m} rows (finite, >= 0)",
                self.spread.len()
            ));
        }
        let k = self.equality_count();
        if self.eq.len() != k * n || k > n {
            return bad(format!("{k} equalities with {} values", self.eq.len()));
        }
        for j in 0..n {
            let (l, u) = (self.lower[j], self.upper[j]);
            if !(l.is_finite() && u.is_finite() && l <= u && self.cost[j].is_finite()) {
                return bad(format!(
                    "variable {j}: bounds [{l}, {u}], cost {}",
                    self.cost[j]
                ));
            }
        }
        for i in 0..m {
            let (l, h) = (self.row_lo[i], self.row_hi[i]);
            if l.is_nan() || h.is_nan() || l > h || l == f64::INFINITY || h == f64::NEG_INFINITY {
                return bad(format!("row {i}: bounds [{l}, {h}]"));
            }
        }
        if self
            .rows
            .iter()
            .chain(&self.eq)
            .chain(&self.eq_rhs)
            .any(|v| !v.is_finite())
        {
            return bad("non-finite row or equality data".into());
        }
        Ok(())
    }

    /// The normal `a` (into `out`) and right-hand side `b` of `a^T x <= b`.
    fn constraint(&self, c: Constraint, out: &mut [f64]) -> f64 {
        out.iter_mut().for_each(|v| *v = 0.0);
        match c {
            Constraint::Equality(k) => {
                out.copy_from_slice(&self.eq[k * self.n..(k + 1) * self.n]);
                self.eq_rhs[k]
            }
            Constraint::RowUpper(i) => {
                out.copy_from_slice(self.row(i));
                out[self.n - 1] -= self.spread_of(i);
                self.row_hi[i]
            }
            Constraint::RowLower(i) => {
                for (o, v) in out.iter_mut().zip(self.row(i)) {
                    *o = -v;
                }
                out[self.n - 1] -= self.spread_of(i);
                -self.row_lo[i]
            }
            Constraint::VarUpper(j) => {
                out[j] = 1.0;
                self.upper[j]
            }
            Constraint::VarLower(j) => {
                out[j] = -1.0;
                -self.lower[j]
            }
        }
    }

    /// Factorizes `A_W` with every row scaled to unit length (which changes neither `x` nor
    /// the signs and ratios of the multipliers), returns it with the scaled `b_W`.
    fn factor(&self, active: &[Constraint]) -> Option<(Lu, Vec<f64>)> {
        let n = self.n;
        let mut a = vec![0.0; n * n];
        let mut b = vec![0.0; n];
        for (w, &c) in active.iter().enumerate() {
            let row = &mut a[w * n..(w + 1) * n];
            b[w] = self.constraint(c, row);
            let norm = row.iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 {
                return None;
            }
            let inv = 1.0 / norm;
            row.iter_mut().for_each(|v| *v *= inv);
            b[w] *= inv;
        }
        Lu::new(n, a).map(|lu| (lu, b))
    }

    /// Multipliers `lambda` with `A_W^T lambda = -c`.
    fn multipliers(&self, lu: &Lu) -> Vec<f64> {
        let minus_c: Vec<f64> = self.cost.iter().map(|v| -v).collect();
        lu.solve_transposed(&minus_c)
    }

    fn dual_feasible(&self, active: &[Constraint], lambda: &[f64], slack: f64) -> bool {
        let scale = lambda
            .iter()
            .chain(&self.cost)
            .fold(1e-300f64, |m, v| m.max(v.abs()));
        active
            .iter()
            .zip(lambda)
            .all(|(c, l)| matches!(c, Constraint::Equality(_)) || *l >= -slack * scale)
    }

    /// The cold start: equalities plus bounds on the variables they leave free.
    fn cold_start(&self) -> Result<Vec<Constraint>, LpError> {
        let n = self.n;
        let k = self.equality_count();
        // Columns for the equalities by Gaussian elimination with full pivoting.
        let mut e = self.eq.clone();
        let mut basic = Vec::with_capacity(k);
        let mut used_rows = vec![false; k];
        for _ in 0..k {
            let mut best = (0, 0, 0.0f64);
            for (r, used) in used_rows.iter().enumerate() {
                if *used {
                    continue;
                }
                for j in 0..n {
                    if !basic.contains(&j) && e[r * n + j].abs() > best.2 {
                        best = (r, j, e[r * n + j].abs());
                    }
                }
            }
            let (r, j, v) = best;
            if v <= 1e-13 {
                return Err(LpError::BadProblem {
                    reason: "the equalities are linearly dependent".into(),
                });
            }
            used_rows[r] = true;
            basic.push(j);
            for r2 in 0..k {
                if !used_rows[r2] {
                    let f = e[r2 * n + j] / e[r * n + j];
                    for jj in 0..n {
                        e[r2 * n + jj] -= f * e[r * n + jj];
                    }
                }
            }
        }
        let mut active: Vec<Constraint> = (0..k).map(Constraint::Equality).collect();
        active.extend(
            (0..n)
                .filter(|j| !basic.contains(j))
                .map(Constraint::VarLower),
        );
        let (lu, _) = self.factor(&active).ok_or_else(|| LpError::BadProblem {
            reason: "the equalities are linearly dependent".into(),
        })?;
        let lambda = self.multipliers(&lu);
        for (c, l) in active.iter_mut().zip(&lambda) {
            if let Constraint::VarLower(j) = *c {
                if *l < 0.0 {
                    *c = Constraint::VarUpper(j);
                }
            }
        }
        Ok(active)
    }

    /// Solves the program from the cold start.
    pub fn solve(&self) -> Result<LpSolution, LpError> {
        self.solve_from(None)
    }

    /// Solves the program, starting from `warm` when it is a regular, dual feasible vertex of
    /// this program (e.g. the optimum of a neighbouring one); from the cold start otherwise.
    pub fn solve_from(&self, warm: Option<&[Constraint]>) -> Result<LpSolution, LpError> {
        self.solve_warm(warm, OPTIMALITY_TOLERANCE)
    }

    /// [`Lp::solve_from`], accepting a warm start whose multipliers are down to `-dual_slack`
    /// times the largest (they are treated as 0). With `dual_slack` above
    /// [`OPTIMALITY_TOLERANCE`] the result is primal feasible and optimal up to
    /// `dual_slack max|lambda| sum |b_w|` (for a search that needs feasibility, not the last
    /// digit of the objective).
    pub fn solve_warm(
        &self,
        warm: Option<&[Constraint]>,
        dual_slack: f64,
    ) -> Result<LpSolution, LpError> {
        self.solve_warm_any(warm.as_slice(), dual_slack)
    }

    /// [`Lp::solve_warm`] with several candidate warm starts: the first that is a regular, dual
    /// feasible vertex of this program (to `dual_slack`) is used; the cold start if none is.
    pub fn solve_warm_any(
        &self,
        candidates: &[&[Constraint]],
        dual_slack: f64,
    ) -> Result<LpSolution, LpError> {
        self.check()?;
        let n = self.n;
        let m = self.row_count();
        let (mut active, used_warm, mut inverse) = self.first_vertex(candidates, dual_slack)?;
        let cap = if self.max_iterations > 0 {
            self.max_iterations
        } else {
            50 * (n + m) + 1000
        };
        let mut a_r = vec![0.0; n];
        let mut best_objective = f64::NEG_INFINITY;
        let mut stalled = 0usize;
        let pricing = Pricing::new(self, self.row_norms());
        let mut activity = vec![0.0; m];
        let mut restarted = false;
        let minus_c: Vec<f64> = self.cost.iter().map(|v| -v).collect();
        for iteration in 0..cap {
            let fresh = match inverse.take() {
                Some(inv) if inv.updates < REFACTOR_INTERVAL => inv,
                _ => match Inverse::new(self, &active) {
                    Some(inv) => inv,
                    None if !restarted => {
                        restarted = true;
                        active = self.cold_start()?;
                        stalled = 0;
                        best_objective = f64::NEG_INFINITY;
                        Inverse::new(self, &active).ok_or_else(singular)?
                    }
                    None => return Err(singular()),
                },
            };
            let inv = inverse.insert(fresh);
            let x = inv.solve();
            let lambda = inv.solve_transposed(&minus_c);
            let objective: f64 = self.cost.iter().zip(&x).map(|(c, v)| c * v).sum();
            if self.objective_cutoff.is_some_and(|c| objective > c) {
                return Err(LpError::Cutoff {
                    objective,
                    active,
                    iterations: iteration,
                });
            }
            if objective > best_objective + 1e-14 * (1.0 + objective.abs()) {
                best_objective = objective;
                stalled = 0;
            } else {
                stalled += 1;
            }
            let bland = stalled > 2 * n;
            let enter = self.entering(&x, &pricing, &mut activity, bland);
            let Some(entering) = enter else {
                if inv.updates > 0 {
                    // An optimum seen through updates: confirmed with a fresh factorization
                    // (the returned vertex is as accurate as a factorized one).
                    inverse = None;
                    continue;
                }
                return Ok(LpSolution {
                    x,
                    objective,
                    active,
                    multipliers: lambda,
                    iterations: iteration,
                    warm: used_warm,
                });
            };
            let b_r = self.constraint(entering, &mut a_r);
            let u = inv.solve_transposed(&a_r);
            let Some(w) = self.leaving(&active, &lambda, &u, bland) else {
                return Err(LpError::Infeasible {
                    constraint: entering,
                    iteration,
                });
            };
            active[w] = entering;
            if !inv.replace(w, &a_r, b_r, &u) {
                inverse = None;
            }
        }
        Err(LpError::IterationLimit { iterations: cap })
    }

    /// The first candidate that is a regular, dual feasible vertex (to `dual_slack`), whether
    /// it was a candidate (or repaired from one), and the inverse of an accepted candidate
    /// (from the factorization its check made); the cold start if none is.
    fn first_vertex(
        &self,
        candidates: &[&[Constraint]],
        dual_slack: f64,
    ) -> Result<(Vec<Constraint>, bool, Option<Inverse>), LpError> {
        let mut regular: Option<&[Constraint]> = None;
        for w in candidates {
            if self.valid_warm(w) {
                if let Some((lu, b)) = self.factor(w) {
                    if self.dual_feasible(w, &self.multipliers(&lu), dual_slack) {
                        let inverse = Inverse::from_factor(self.n, &lu, b);
                        return Ok((w.to_vec(), true, Some(inverse)));
                    }
                    regular = regular.or(Some(w));
                }
            }
        }
        if let Some(repaired) = regular.and_then(|w| self.repair(w, dual_slack)) {
            return Ok((repaired, true, None));
        }
        Ok((self.cold_start()?, false, None))
    }

    /// A dual feasible vertex near the regular vertex `w` that is not dual feasible: bounds of
    /// the variables take the place of the rows with negative multipliers, one at a time
    /// (the most negative first; the variable whose bound keeps the active set best
    /// conditioned, the largest entry of the direction along which only that row moves), and
    /// every bound with a negative multiplier is turned to its other side, which only changes
    /// that multiplier's sign. With every row replaced this would be a cold start, which is
    /// dual feasible for any cost; it usually takes a few replacements. `None` when no
    /// variable is left to bound or the active set becomes singular.
    fn repair(&self, w: &[Constraint], dual_slack: f64) -> Option<Vec<Constraint>> {
        let n = self.n;
        let mut active = w.to_vec();
        let mut e = vec![0.0; n];
        for _ in 0..=n {
            let (lu, _) = self.factor(&active)?;
            let mut lambda = self.multipliers(&lu);
            for (c, l) in active.iter_mut().zip(lambda.iter_mut()) {
                if *l < 0.0 {
                    let flipped = match *c {
                        Constraint::VarLower(j) => Constraint::VarUpper(j),
                        Constraint::VarUpper(j) => Constraint::VarLower(j),
                        other => other,
                    };
                    if flipped != *c {
                        *c = flipped;
                        *l = -*l;
                    }
                }
            }
            if self.dual_feasible(&active, &lambda, dual_slack) {
                return Some(active);
            }
            let (p, _) = active
                .iter()
                .zip(&lambda)
                .enumerate()
                .filter(|(_, (c, _))| {
                    matches!(c, Constraint::RowUpper(_) | Constraint::RowLower(_))
                })
                .min_by(|a, b| a.1 .1.total_cmp(b.1 .1))?;
            e.fill(0.0);
            e[p] = 1.0;
            let d = lu.solve(&e);
            let bounded = |j: usize| {
                active.iter().any(
                    |c| matches!(c, Constraint::VarLower(k) | Constraint::VarUpper(k) if *k == j),
                )
            };
            let (j, dj) = d
                .iter()
                .enumerate()
                .filter(|(j, _)| !bounded(*j))
                .map(|(j, v)| (j, v.abs()))
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            let dmax = d.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if dj.is_nan() || dj <= PIVOT_TOLERANCE * dmax {
                return None;
            }
            active[p] = Constraint::VarLower(j);
        }
        None
    }

    /// Euclidean norms of every row's upper and lower side (their normals differ by the
    /// spread; 1 for a zero normal), for the scaled violations.
    fn row_norms(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let side = |i: usize, sign: f64| {
            let r = self.row(i);
            let g = self.spread_of(i);
            let head: f64 = r[..n - 1].iter().map(|v| v * v).sum();
            let last = sign * r[n - 1] - g;
            let norm = (head + last * last).sqrt();
            if norm == 0.0 {
                1.0
            } else {
                norm
            }
        };
        (0..self.row_count())
            .map(|i| (side(i, 1.0), side(i, -1.0)))
            .unzip()
    }

    /// The entering constraint at the point `x`: the most violated (scaled by the row norms of
    /// `pricing`), or under Bland's rule the violated one of lowest key; `None` if `x` is
    /// feasible.
    fn entering(
        &self,
        x: &[f64],
        pricing: &Pricing,
        activity: &mut [f64],
        bland: bool,
    ) -> Option<Constraint> {
        let (m, k_eq) = (self.row_count(), self.equality_count());
        let key = |c: Constraint| match c {
            Constraint::Equality(k) => k,
            Constraint::RowUpper(i) => k_eq + 2 * i,
            Constraint::RowLower(i) => k_eq + 2 * i + 1,
            Constraint::VarUpper(j) => k_eq + 2 * m + 2 * j,
            Constraint::VarLower(j) => k_eq + 2 * m + 2 * j + 1,
        };
        // Entering constraint: the most violated (or, under Bland, the lowest key). A
        // constraint is violated when its excess `a^T x - b` passes its threshold, the
        // feasibility tolerance times `|a| + |b|` (a distance of `FEASIBILITY_TOLERANCE (1 +
        // |b| / |a|)`); the excess is scaled to a distance only then.
        let mut enter: Option<(Constraint, f64)> = None;
        let mut consider = |c: Constraint, excess: f64, threshold: f64, inv_norm: f64| {
            if excess > threshold {
                let dist = excess * inv_norm;
                let better = match enter {
                    None => true,
                    Some((e, d)) => {
                        if bland {
                            key(c) < key(e)
                        } else {
                            dist > d
                        }
                    }
                };
                if better {
                    enter = Some((c, dist));
                }
            }
        };
        for (j, xj) in x.iter().enumerate() {
            let (u, l) = (self.upper[j], self.lower[j]);
            consider(
                Constraint::VarUpper(j),
                xj - u,
                FEASIBILITY_TOLERANCE * (1.0 + u.abs()),
                1.0,
            );
            consider(
                Constraint::VarLower(j),
                l - xj,
                FEASIBILITY_TOLERANCE * (1.0 + l.abs()),
                1.0,
            );
        }
        let activity = &mut activity[..m];
        activity.fill(0.0);
        if m > 0 {
            for (column, xj) in pricing.columns.chunks_exact(m).zip(x) {
                for (a, r) in activity.iter_mut().zip(column) {
                    *a += r * xj;
                }
            }
        }
        let x_last = x[self.n - 1];
        let sides = self.row_hi.iter().zip(&self.row_lo);
        let thresholds = pricing.threshold_hi.iter().zip(&pricing.threshold_lo);
        for (i, ((&v, (&hi, &lo)), (&t_hi, &t_lo))) in
            activity.iter().zip(sides).zip(thresholds).enumerate()
        {
            let widen = self.spread_of(i) * x_last;
            // Infinite sides have infinite thresholds: never violated.
            let (up, down) = (v - widen - hi, lo - v - widen);
            if up > t_hi {
                consider(Constraint::RowUpper(i), up, t_hi, pricing.inv_norm_hi[i]);
            }
            if down > t_lo {
                consider(Constraint::RowLower(i), down, t_lo, pricing.inv_norm_lo[i]);
            }
        }
        enter.map(|(c, _)| c)
    }

    /// The leaving position in `active` for the step along `u` (the entering constraint in
    /// the active set's coordinates) from the multipliers `lambda`: Harris' two-pass ratio test
    /// (Bland: the lowest constraint among the ties); `None` if no multiplier bounds the step
    /// (the program is infeasible).
    fn leaving(
        &self,
        active: &[Constraint],
        lambda: &[f64],
        u: &[f64],
        bland: bool,
    ) -> Option<usize> {
        let umax = u.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let pivot_tol = PIVOT_TOLERANCE * umax.max(1e-300);
        let lscale = lambda.iter().fold(1e-300f64, |s, v| s.max(v.abs()));
        // Harris slack (none under Bland's rule, whose termination needs the exact test).
        let slack = if bland {
            0.0
        } else {
            OPTIMALITY_TOLERANCE * lscale
        };
        // Harris pass 1: the largest step with every multiplier >= -slack.
        let mut theta_max = f64::INFINITY;
        for (w, c) in active.iter().enumerate() {
            if !matches!(c, Constraint::Equality(_)) && u[w] > pivot_tol {
                theta_max = theta_max.min((lambda[w].max(0.0) + slack) / u[w]);
            }
        }
        if theta_max == f64::INFINITY {
            return None;
        }
        // Pass 2: among the ratios below it, the largest pivot (Bland: the lowest index).
        let mut leave: Option<usize> = None;
        for (w, c) in active.iter().enumerate() {
            if matches!(c, Constraint::Equality(_)) || u[w] <= pivot_tol {
                continue;
            }
            if lambda[w].max(0.0) / u[w] <= theta_max {
                leave = match leave {
                    None => Some(w),
                    Some(l) => {
                        let better = if bland { *c < active[l] } else { u[w] > u[l] };
                        Some(if better { w } else { l })
                    }
                };
            }
        }
        leave
    }

    fn valid_warm(&self, w: &[Constraint]) -> bool {
        let (n, m, k) = (self.n, self.row_count(), self.equality_count());
        if w.len() != n {
            return false;
        }
        let eqs = w
            .iter()
            .filter(|c| matches!(c, Constraint::Equality(_)))
            .count();
        eqs == k
            && w.iter().all(|c| match *c {
                Constraint::Equality(e) => e < k,
                Constraint::RowUpper(i) => i < m && self.row_hi[i].is_finite(),
                Constraint::RowLower(i) => i < m && self.row_lo[i].is_finite(),
                Constraint::VarUpper(j) | Constraint::VarLower(j) => j < n,
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The minimax fit `min s: |sum_j w_j (c x_i)^j - y_i| <= s` of `y = shift + sin(3 x)` at
    /// 60 points of `[-1, 1]` by a polynomial of degree 5 in `c x` (`w`, then `s`; `c` =
    /// `stretch`), with the weights normalized `w_0 + w_1 = 1 + shift` (the shape of the
    /// minimal-time programs: many rows, one equality, one cost, rows that change with a
    /// parameter like theirs with the duration).
    fn minimax(shift: f64, stretch: f64) -> Lp {
        let (deg, points) = (5, 60);
        let n = deg + 2;
        let mut lp = Lp {
            n,
            cost: (0..n).map(|j| if j == n - 1 { 1.0 } else { 0.0 }).collect(),
            lower: (0..n)
                .map(|j| if j == n - 1 { 0.0 } else { -1e3 })
                .collect(),
            upper: vec![1e3; n],
            eq: (0..n).map(|j| if j < 2 { 1.0 } else { 0.0 }).collect(),
            eq_rhs: vec![1.0 + shift],
            ..Lp::default()
        };
        for i in 0..points {
            let x = -1.0 + 2.0 * i as f64 / (points - 1) as f64;
            let y = shift + (3.0 * x).sin();
            for sign in [1.0, -1.0] {
                lp.rows
                    .extend((0..=deg).map(|j| sign * (stretch * x).powi(j as i32)));
                lp.rows.push(-1.0);
                lp.row_lo.push(f64::NEG_INFINITY);
                lp.row_hi.push(sign * y);
            }
        }
        lp
    }

    /// The same program with each pair of rows `(r, -1) <= b`, `(-r, -1) <= -b` written as one
    /// row `r` spread by `s` ([`Lp::spread`]): the same optimum, from fewer rows.
    #[test]
    fn spread_rows_are_their_pairs() {
        for stretch in [0.7, 1.0, 1.3] {
            let paired = minimax(0.2, stretch);
            let n = paired.n;
            let mut spread = Lp {
                rows: Vec::new(),
                row_lo: Vec::new(),
                row_hi: Vec::new(),
                ..paired.clone()
            };
            for (i, row) in paired.rows.chunks_exact(n).enumerate().step_by(2) {
                spread.rows.extend_from_slice(&row[..n - 1]);
                spread.rows.push(0.0);
                spread.row_lo.push(paired.row_hi[i]);
                spread.row_hi.push(paired.row_hi[i]);
                spread.spread.push(1.0);
            }
            assert_eq!(spread.row_count() * 2, paired.row_count());
            let (a, b) = (paired.solve().unwrap(), spread.solve().unwrap());
            assert!(
                (a.objective - b.objective).abs() <= 1e-12 * a.objective,
                "stretch {stretch}: {} vs {}",
                a.objective,
                b.objective
            );
            for (x, y) in a.x.iter().zip(&b.x) {
                assert!(
                    (x - y).abs() <= 1e-8 * (1.0 + x.abs()),
                    "{:?} vs {:?}",
                    a.x,
                    b.x
                );
            }
        }
        // A spread of the wrong length or sign is refused.
        let mut bad = minimax(0.0, 1.0);
        bad.spread = vec![1.0];
        assert!(matches!(bad.solve(), Err(LpError::BadProblem { .. })));
        bad.spread = vec![-1.0; bad.row_count()];
        assert!(matches!(bad.solve(), Err(LpError::BadProblem { .. })));
    }

    #[test]
    fn a_cutoff_stops_at_a_lower_bound_of_the_optimum() {
        let lp = minimax(0.0, 1.0);
        let best = lp.solve().unwrap();
        for fraction in [0.3, 0.7, 0.99] {
            let cut = Lp {
                objective_cutoff: Some(fraction * best.objective),
                ..lp.clone()
            };
            match cut.solve() {
                Err(LpError::Cutoff {
                    objective,
                    active,
                    iterations,
                }) => {
                    assert!(objective > fraction * best.objective);
                    assert!(objective <= best.objective * (1.0 + 1e-12));
                    assert!(iterations <= best.iterations);
                    // The vertex reached is a warm start to the same optimum.
                    let again = lp.solve_from(Some(&active)).unwrap();
                    assert!(again.warm);
                    assert!((again.objective - best.objective).abs() <= 1e-12 * best.objective);
                }
                other => panic!("cutoff {fraction}: {other:?}"),
            }
        }
        // Above the optimum the cutoff is never reached.
        let above = Lp {
            objective_cutoff: Some(1.01 * best.objective),
            ..lp.clone()
        };
        assert_eq!(above.solve().unwrap().objective, best.objective);
    }

    /// Warm starts from the optimal vertices of neighbouring programs, dual feasible or not
    /// (then repaired, [`Lp::repair`]), reach the cold start's optimum.
    #[test]
    fn warm_starts_from_neighbouring_programs_reach_the_optimum() {
        let mut repaired = 0;
        for k in 0..12 {
            let shift = 0.05 * k as f64;
            let stretch = 0.6 + 0.07 * k as f64;
            let lp = minimax(shift, stretch);
            let cold = lp.solve().unwrap();
            for other in [0.5, 1.0, 1.5] {
                let vertex = minimax(0.1, other).solve().unwrap().active;
                let warm = lp.solve_from(Some(&vertex)).unwrap();
                let (lu, _) = lp.factor(&vertex).unwrap();
                if !lp.dual_feasible(&vertex, &lp.multipliers(&lu), OPTIMALITY_TOLERANCE) {
                    assert!(warm.warm);
                    repaired += 1;
                }
                assert!(
                    (warm.objective - cold.objective).abs() <= 1e-12 * cold.objective,
                    "shift {shift} from {other}: {} vs {}",
                    warm.objective,
                    cold.objective
                );
            }
        }
        println!("{repaired} of 36 warm starts repaired");
        assert!(repaired > 0, "no warm start needed the repair");
    }

    #[test]
    fn lu_solves_both_ways() {
        let a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let lu = Lu::new(3, a.clone()).unwrap();
        let x = lu.solve(&[1.0, 2.0, 3.0]);
        let y = lu.solve_transposed(&[1.0, 2.0, 3.0]);
        for i in 0..3 {
            let ax: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            let aty: f64 = (0..3).map(|j| a[j * 3 + i] * y[j]).sum();
            assert!((ax - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
            assert!((aty - [1.0, 2.0, 3.0][i]).abs() < 1e-14);
        }
    }
}
