//! Minimum-time moves within a drive's limits, exactly at rest.
//!
//! A move adds `A Phi((t - t1) / T)` to the flat output ([`crate::shape`]); the cart motion
//! `f = f_base + A sum_{l<=N} c_l Phi^(2l)(xi) / T^(2l)` (paper Sec. 6, `f^N = sum c_l y^(2l)`)
//! is linear in the weights `a` of `Phi`. For a duration `T` the limits at the points `xi_i` of
//! a grid on `[0, 1]` give the linear program
//!
//! ```text
//! minimize s   subject to  |f_base^(k)(t_i) + sum_j a_j F_jk(xi_i; T)| <= s L_k,  k = 1, 2, 3,
//!                          position_min <= f(t_i) <= position_max,  sum_j a_j Phi_j(1) = 1
//! ```
//!
//! (`F_jk` the `k`-th derivative of basis function `j`'s cart motion, `L_k` the velocity,
//! acceleration, jerk limits; rows with `L_k = 0` dropped), solved by [`crate::lp`]. The move is
//! feasible when `s <= 1`; the shortest `T` is found by a bracketing search (Illinois
//! regula falsi on `s(T) - 1`, each estimate moved 0.4 tolerance toward the end that did not
//! move last, with bisection steps whenever the bracket does not halve in two steps) to
//! [`OptimizerSettings::tolerance`], each linear program warm-started from the feasible end's
//! vertex or, when that is not dual feasible at the new `T`, from one of the
//! [`RECENT_VERTICES`] latest optimal vertices (else the first of them that is regular,
//! repaired to dual feasibility by the solver; cold otherwise). The search runs first on a
//! coarse subset of the grid ([`OptimizerSettings::coarse_points`]): fewer rows give a lower
//! bound on the duration and a dual feasible start for the full grid, whose points then enter
//! like the refinement's below.
//! The xi-derivatives of the basis on the grid do not depend on `T` or the beam, so they are
//! computed once (per `N`) and only scaled by `T^(-m)` per duration.
//!
//! A move from a running flat output `y0` to rest at `y_T` ([`Base::Blend`], the planner's
//! product form `y = y0 psi + y_T (1 - psi)`, `psi = 1 - Phi`) is still linear in the
//! weights: the move's flat output is `Phi(xi) g(t)` with `g = y_T - y0`, whose derivatives
//! come from Leibniz' rule on the same derivative grid. Two rewritings
//! keep that program as well conditioned as a move's from rest: on the feasible set `sum_j a_j
//! Phi_j(1) = 1`, a part `theta` (the plain transition at the point) of the base's rates is
//! written through the normalization, so that every row vanishes toward both ends; and the
//! rates the weights cannot move (within [`NEGLIGIBLE_REACH`] of the limit, near the start)
//! are a floor under `s` outside the program.
//!
//! A rest-to-rest move without travel limits is symmetric in time: the program then has only
//! the even Legendre weights and the grid points `xi <= 1/2` (the same optimal `s`, see
//! [`TimeOptimizer::minimal_move`]), a quarter of the rows' work.
//!
//! After the search the motion is checked between the grid points: where a derivative of the
//! next order changes sign in an interval and the quadratic bound `max(node) + h^2 / 8
//! max|f^(k+2)|` does not clear the limit, the local extremum is located (Newton steps on
//! `f^(k+1)` inside its sign-change bracket, with exact jet evaluations) and, if it exceeds the
//! limit by more than [`LIMIT_TOLERANCE`], added to the grid; the search resumes from there,
//! first at the duration extrapolated from the new peak ratio (`s ~ T^-p`, `p` from the last
//! bracket). Finally the first omitted series term `c_{N+1} y^(2N+2+k)` must stay below
//! [`SERIES_LIMIT_RATIO`] of `L_k` (k = 1, 2, 3) on the grid, else `N` is raised (up to
//! [`MAX_TERMS`]) or the move lengthened.
//!
//! A move on a running plan ([`Base::Motion`], a run-time command) is found to
//! [`RUNNING_PLAN_TOLERANCE`], stops every program whose
//! dual simplex objective, a lower bound of its optimum, passes [`RUNNING_PLAN_CUTOFF`] (an
//! infeasible trial), caps its iterations at [`RUNNING_PLAN_ITERATIONS`], and lengthens a move
//! for the series by stretching its weights (the omitted term then scales exactly like
//! `T^-(2N+2+k)`) before it tries programs at longer durations.

use crate::bump::MAX_DURATION;
use crate::error::PlanError;
use crate::genfun::GeneratingFunctions;
use crate::jet::{Jet, MAX_ORDER};
use crate::limits::{DriveLimits, Limit, LimitError, MoveEnd, Peak, Peaks};
use crate::lp::{Constraint, Lp, LpError};
use crate::plan::MAX_TERMS;
use crate::profile::BeamProfile;
use crate::shape::{cart_from_flat, BasisConfig, Move, TransitionBasis, MAX_FUNCTIONS};
use std::sync::Arc;

/// Limits are met to this relative tolerance between the grid points.
pub const LIMIT_TOLERANCE: f64 = 1e-9;

/// Largest ratio of the first omitted series term to the limit it concerns.
pub const SERIES_LIMIT_RATIO: f64 = 1e-12;

/// Cap on the durations tried while bracketing (doublings from the rigid lower bound).
pub const MAX_DOUBLINGS: usize = 40;

/// Multipliers down to this fraction of the largest are accepted in a warm start (the search
/// needs feasibility; the objective `s` is then optimal to about this relative amount).
pub const WARM_SLACK: f64 = 1e-6;

/// Cap on the rounds of search and refinement between grid points.
pub const MAX_ROUNDS: usize = 20;

/// Iteration cap of one linear program.
pub const LP_ITERATIONS: usize = 5000;

/// Optimal vertices of the latest programs tried as warm starts (besides the given one).
pub const RECENT_VERTICES: usize = 4;

/// Bound on every weight `|a_j|` in the linear program (the box of the dual simplex start).
pub const WEIGHT_BOUND: f64 = 1e4;

/// A rate whose rows the weights (within the box) can move by at most this fraction
/// of its limit is a bound on `s` instead (a program with a running base motion).
pub const NEGLIGIBLE_REACH: f64 = 1e-3;

/// Relative width to which the coarse grid's bracket is narrowed for a move on a running plan
/// ([`Base::Motion`]; the fine grid then narrows to [`OptimizerSettings::tolerance`]).
pub const COARSE_TOLERANCE: f64 = 1e-2;

/// Settings of the minimal-time search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizerSettings {
    /// The transition basis.
    pub basis: BasisConfig,
    /// Uniform grid points on `[0, 1]` (cell centres) at which the limits enter the program.
    pub grid_points: usize,
    /// Tolerance of the duration, s.
    pub tolerance: f64,
    /// Points of a coarse grid (a subset of the uniform grid; 0 or `>= grid_points`: none) on
    /// which the duration is bracketed first. The coarse program has a subset of the rows, so
    /// its shortest duration is a lower bound of the fine grid's, and its optimal vertex is a
    /// dual feasible warm start of the fine program at that duration: most cold solves run on
    /// fewer rows.
    pub coarse_points: usize,
}

impl Default for OptimizerSettings {
    /// The default basis, 400 points (200 of them coarse), 1e-4 s.
    fn default() -> Self {
        OptimizerSettings {
            basis: BasisConfig::default(),
            grid_points: 400,
            tolerance: 1e-4,
            coarse_points: 200,
        }
    }
}

/// The motion the move is added to.
#[derive(Clone, Copy)]
pub enum Base<'a> {
    /// At rest at this cart position (= flat output), m.
    Rest(f64),
    /// A running plan: fills `[f, f', f'', f''', f'''', f^(5)]` of its cart motion at `t`.
    Motion(&'a dyn Fn(f64, &mut [f64; 6])),
    /// A running flat output `y0` that the move blends into rest at `target` (m): the flat
    /// output is `y = y0 + Phi(xi) (target - y0)`, i.e. `y0 psi + target (1 - psi)` with
    /// `psi = 1 - Phi`, the planner's product form (paper eq. 4.8 with a constant `yT`).
    /// `flat(t, order)` is the jet in `t` of `y0` (Taylor coefficients to `order`); the cart
    /// motion of `y0` comes from the request's series. The move's flat output `Phi (target -
    /// y0)` is no longer `A Phi` with a constant `A`: the request's `amplitude` is `target -
    /// y0(t1)` (what the plain-data [`Move`] records).
    Blend {
        /// The jet of the running flat output at `t`.
        flat: &'a dyn Fn(f64, usize) -> Jet,
        /// The flat output (= cart position) at rest after the move, m.
        target: f64,
    },
}

impl std::fmt::Debug for Base<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Base::Rest(p) => write!(f, "Rest({p})"),
            Base::Motion(_) => f.write_str("Motion(..)"),
            Base::Blend { target, .. } => write!(f, "Blend {{ target: {target}, .. }}"),
        }
    }
}

impl Base<'_> {
    /// `f .. f^(5)` of the base's cart motion at `t` (`coefficients`: the series, for a blend).
    fn eval(&self, t: f64, coefficients: &[f64], out: &mut [f64; 6]) {
        match self {
            Base::Rest(p) => {
                *out = [0.0; 6];
                out[0] = *p;
            }
            Base::Motion(f) => f(t, out),
            Base::Blend { flat, .. } => {
                let order = (2 * coefficients.len() + 4).min(MAX_ORDER);
                cart_from_flat(&flat(t, order), coefficients, out);
            }
        }
    }

    /// For a blend, the derivatives `g, g', ..` of the move's amplitude `g = target - y0` at
    /// `t` into `out`; false (and `out` untouched) for the other bases, whose amplitude is
    /// the request's constant.
    fn amplitude_derivatives(&self, t: f64, out: &mut [f64]) -> bool {
        let Base::Blend { flat, target } = self else {
            return false;
        };
        let y = flat(t, out.len().saturating_sub(1).min(MAX_ORDER));
        y.derivatives_into(out);
        for v in out.iter_mut() {
            *v = -*v;
        }
        out[0] += target;
        true
    }
}

/// What to plan: `A Phi((t - t1) / T)` on top of `base`, with the cart series coefficients
/// `c_0 ..= c_N` (`[1.0]` for a rigid move `f = y`).
#[derive(Debug, Clone, Copy)]
pub struct MoveRequest<'a> {
    /// Start `t1`, s.
    pub start: f64,
    /// Amplitude `A` of the flat output, m (target minus the base's final flat output).
    pub amplitude: f64,
    /// `c_0 ..= c_N` (`N <= MAX_TERMS`).
    pub coefficients: &'a [f64],
    /// `c_{N+1}` for the convergence check; `None` when the series is exact (rigid move).
    pub omitted: Option<f64>,
    /// The limits (for the sum of base and move).
    pub limits: DriveLimits,
    /// The motion the move is added to.
    pub base: Base<'a>,
}

/// The result of [`TimeOptimizer::minimal_move`].
#[derive(Debug, Clone, PartialEq)]
pub struct MinimalMove {
    /// The move as plain data.
    pub shape: Move,
    /// Peaks of the summed cart motion over `[t1, t1 + T]` (nodes and located extrema).
    pub peaks: Peaks,
    /// `max_k max_t |c_{N+1} y^(2N+2+k)| / L_k` (0 for an exact series).
    pub series_ratio: f64,
    /// Linear programs solved.
    pub lp_solves: usize,
    /// Dual simplex iterations in total.
    pub lp_iterations: usize,
    /// Points added by the check between grid points.
    pub added_points: usize,
}

/// `Phi_j^(m)(xi_i)` for the grid points, `m = 0 ..= orders - 1`.
#[derive(Debug, Clone)]
struct Grid {
    orders: usize,
    functions: usize,
    xi: Vec<f64>,
    /// `e[(i * functions + j) * orders + slot(m)]`.
    e: Vec<f64>,
    /// `C(n, m)` at `n * orders + m` (Leibniz' rule for a trajectory amplitude).
    binomial: Vec<f64>,
}

impl Grid {
    /// The cell centres `(i + 1/2) / points`; with `0 < coarse < points`, the `coarse` cells
    /// `floor((c + 1/2) points / coarse)` come first (the coarse grid), then the others.
    fn new(basis: &TransitionBasis, points: usize, coarse: usize, orders: usize) -> Grid {
        let mut g = Grid {
            orders,
            functions: basis.len(),
            xi: Vec::with_capacity(points + 16),
            e: Vec::with_capacity((points + 16) * basis.len() * orders),
            binomial: binomials(orders),
        };
        let mut first = vec![false; points];
        if coarse > 0 && coarse < points {
            for c in 0..coarse {
                first[((c as f64 + 0.5) * points as f64 / coarse as f64) as usize] = true;
            }
        }
        let order = (0..points)
            .filter(|i| first[*i])
            .chain((0..points).filter(|i| !first[*i]));
        for i in order {
            g.push(basis, (i as f64 + 0.5) / points as f64);
        }
        g
    }

    fn push(&mut self, basis: &TransitionBasis, xi: f64) {
        let mut jets = [Jet::constant(0.0, 0); MAX_FUNCTIONS];
        basis.jets(xi, self.orders - 1, &mut jets);
        self.xi.push(xi);
        let mut d = [0.0; MAX_ORDER + 1];
        for jet in jets.iter().take(self.functions) {
            let mut f = 1.0;
            for (m, dm) in d.iter_mut().enumerate().take(self.orders) {
                if m > 1 {
                    f *= m as f64;
                }
                *dm = jet.coeff(m) * f;
            }
            // Even orders first, then odd: the orders k, k + 2, ... of one series are adjacent.
            self.e.extend(d[..self.orders].iter().step_by(2));
            self.e.extend(d[1..self.orders].iter().step_by(2));
        }
    }

    /// Position of order `m` within one function's block of `e`.
    fn slot(&self, m: usize) -> usize {
        if m.is_multiple_of(2) {
            m / 2
        } else {
            self.orders.div_ceil(2) + m / 2
        }
    }

    fn len(&self) -> usize {
        self.xi.len()
    }

    /// Drops the points added after the first `points`.
    fn truncate(&mut self, points: usize) {
        self.xi.truncate(points);
        self.e.truncate(points * self.functions * self.orders);
    }

    /// Cart-motion derivatives `k` in `ks` (within `0..=5`) of the basis functions `vars` at
    /// point `i` for duration `T`: `out[k * vars.len() + v] = A sum_l c_l Phi_j^(2l+k) /
    /// T^(2l+k)`, `j = vars[v]`; with an amplitude trajectory `g` (its derivatives `g, g', ..`
    /// at the point's time, at least [`Grid::orders`] of them) the derivatives of `Phi_j g`
    /// instead ([`Grid::product_contributions`]).
    #[allow(clippy::too_many_arguments)]
    fn contributions(
        &self,
        i: usize,
        big_t: f64,
        amplitude: f64,
        g: Option<&[f64]>,
        c: &[f64],
        vars: &[usize],
        ks: std::ops::Range<usize>,
        out: &mut [f64],
    ) {
        if let Some(g) = g {
            return self.product_contributions(i, big_t, g, c, vars, ks, out);
        }
        let nj = self.functions;
        let nv = vars.len();
        let inv = 1.0 / big_t;
        let mut pw = [0.0; MAX_ORDER + 1];
        pw[0] = amplitude;
        for m in 1..self.orders {
            pw[m] = pw[m - 1] * inv;
        }
        let mut w = [0.0; MAX_TERMS + 1];
        for k in ks {
            // w_l = A c_l / T^(2l+k) for the orders held, then one dot per function.
            let mut nl = 0;
            for (l, cl) in c.iter().enumerate() {
                let m = 2 * l + k;
                if m >= self.orders {
                    break;
                }
                w[l] = cl * pw[m];
                nl = l + 1;
            }
            let slot = self.slot(k);
            for (v, &j) in vars.iter().enumerate() {
                let base = (i * nj + j) * self.orders + slot;
                out[k * nv + v] = dot(&self.e[base..base + nl], &w[..nl]);
            }
        }
    }

    /// [`Grid::contributions`] of `Phi_j(xi) g(t)` by Leibniz' rule: `sum_l c_l (Phi_j
    /// g)^(2l+k) = sum_m Phi_j^(m) T^-m W_km` with `W_km = sum_l c_l C(2l+k, m) g^(2l+k-m)`,
    /// one weight vector per `k` (in the grid's slot order), then one dot per function over
    /// all its orders.
    #[allow(clippy::too_many_arguments)]
    fn product_contributions(
        &self,
        i: usize,
        big_t: f64,
        g: &[f64],
        c: &[f64],
        vars: &[usize],
        ks: std::ops::Range<usize>,
        out: &mut [f64],
    ) {
        let nj = self.functions;
        let nv = vars.len();
        let orders = self.orders;
        let binomial = &self.binomial;
        let inv = 1.0 / big_t;
        let mut pw = [0.0; MAX_ORDER + 1];
        pw[0] = 1.0;
        for m in 1..orders {
            pw[m] = pw[m - 1] * inv;
        }
        let mut w = [0.0; MAX_ORDER + 1];
        for k in ks {
            w[..orders].fill(0.0);
            for (l, cl) in c.iter().enumerate() {
                let n = 2 * l + k;
                if n >= orders {
                    break;
                }
                for m in 0..=n {
                    w[self.slot(m)] += cl * binomial[n * orders + m] * g[n - m] * pw[m];
                }
            }
            for (v, &j) in vars.iter().enumerate() {
                let base = (i * nj + j) * orders;
                out[k * nv + v] = dot(&self.e[base..base + orders], &w[..orders]);
            }
        }
    }

    /// `(Phi g)^(m)` at point `i` for weights `a` (all functions): the series check's value
    /// for a trajectory amplitude.
    fn product_derivative(&self, i: usize, a: &[f64], big_t: f64, g: &[f64], m: usize) -> f64 {
        let binomial = &self.binomial;
        let nj = self.functions;
        let mut sum = 0.0;
        let mut pw = 1.0;
        for p in 0..=m.min(self.orders - 1) {
            let slot = self.slot(p);
            let phi: f64 = (0..nj)
                .map(|j| a[j] * self.e[(i * nj + j) * self.orders + slot])
                .sum();
            sum += binomial[m * self.orders + p] * phi * pw * g[m - p];
            pw /= big_t;
        }
        sum
    }
}

/// Pascal's triangle `C(n, m)` at `n * orders + m` for `n, m < orders` (sums of exact
/// integers, correctly rounded where they pass `2^53`).
fn binomials(orders: usize) -> Vec<f64> {
    let mut b = vec![0.0; orders * orders];
    for n in 0..orders {
        b[n * orders] = 1.0;
        for m in 1..=n {
            b[n * orders + m] = b[(n - 1) * orders + m - 1] + b[(n - 1) * orders + m];
        }
    }
    b
}

/// `sum_i a_i b_i` over the shorter of the two, in four interleaved partial sums (which the
/// compiler can keep in vector registers).
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for q in 0..4 {
            acc[q] += x[q] * y[q];
        }
    }
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    (acc[0] + acc[2]) + (acc[1] + acc[3]) + tail
}

/// The minimal-time planner: a basis and its derivative grid, reusable for many moves.
#[derive(Debug, Clone)]
pub struct TimeOptimizer {
    settings: OptimizerSettings,
    basis: Arc<TransitionBasis>,
    grid: Option<Grid>,
    /// The generating functions of the latest beam profile and term count planned for (they
    /// depend on neither the move nor its duration: a re-plan of the same beam reuses them).
    functions: Option<(BeamProfile, usize, GeneratingFunctions)>,
}

/// The assembled program and what the search needs from one duration.
struct Trial {
    big_t: f64,
    s: f64,
    weights: Vec<f64>,
    active: Vec<Constraint>,
}

impl TimeOptimizer {
    /// Builds the basis (the derivative grid is built on first use, for the `N` of the move).
    pub fn new(settings: &OptimizerSettings) -> Result<TimeOptimizer, LimitError> {
        if settings.grid_points < 8 {
            return Err(LimitError::BadRequest {
                what: "grid_points",
                value: settings.grid_points as f64,
                positive: true,
            });
        }
        if !(settings.tolerance.is_finite() && settings.tolerance > 0.0) {
            return Err(LimitError::BadRequest {
                what: "tolerance",
                value: settings.tolerance,
                positive: true,
            });
        }
        Ok(TimeOptimizer {
            settings: *settings,
            basis: Arc::new(TransitionBasis::new(&settings.basis)?),
            grid: None,
            functions: None,
        })
    }

    /// The generating functions `g_0..=g_kmax`, `h_0..=h_kmax` of `profile`
    /// ([`GeneratingFunctions::new`]), built on the first request for this profile and `kmax`
    /// and kept for the next.
    pub fn generating_functions(
        &mut self,
        profile: &BeamProfile,
        kmax: usize,
    ) -> Result<GeneratingFunctions, PlanError> {
        match &self.functions {
            Some((p, k, gf)) if *k == kmax && p == profile => Ok(gf.clone()),
            _ => {
                let gf = GeneratingFunctions::new(profile, kmax)?;
                self.functions = Some((profile.clone(), kmax, gf.clone()));
                Ok(gf)
            }
        }
    }

    /// The basis (shared with the plans built from it).
    pub fn basis(&self) -> &Arc<TransitionBasis> {
        &self.basis
    }

    /// The settings.
    pub fn settings(&self) -> &OptimizerSettings {
        &self.settings
    }

    fn grid_for(&mut self, n_terms: usize) -> &mut Grid {
        let orders = 2 * n_terms + 6;
        let rebuild = self.grid.as_ref().is_none_or(|g| g.orders != orders);
        if rebuild {
            self.grid = Some(Grid::new(
                &self.basis,
                self.settings.grid_points,
                self.settings.coarse_points,
                orders,
            ));
        }
        self.grid.as_mut().expect("grid built")
    }

    /// The shortest move of the request within its limits (see the module documentation).
    pub fn minimal_move(&mut self, req: &MoveRequest) -> Result<MinimalMove, LimitError> {
        validate_request(req)?;
        let n_terms = req.coefficients.len() - 1;
        let mut base0 = [0.0; 6];
        req.base.eval(req.start, req.coefficients, &mut base0);
        if !base0.iter().all(|v| v.is_finite()) {
            return Err(LimitError::BadRequest {
                what: "base motion at the start",
                value: base0[0],
                positive: false,
            });
        }
        req.limits.check_position(MoveEnd::Start, base0[0])?;
        match req.base {
            Base::Rest(p) => req
                .limits
                .check_position(MoveEnd::Target, p + req.amplitude)?,
            Base::Blend { target, .. } => req.limits.check_position(MoveEnd::Target, target)?,
            Base::Motion(_) => {}
        }
        // On a running plan the duration to a millisecond (see RUNNING_PLAN_TOLERANCE).
        let tol = match req.base {
            Base::Motion(_) => self.settings.tolerance.max(RUNNING_PLAN_TOLERANCE),
            _ => self.settings.tolerance,
        };
        let basis = Arc::clone(&self.basis);
        self.grid_for(n_terms);
        let points = self.settings.grid_points;
        let grid = self.grid.as_mut().expect("grid built");
        grid.truncate(points);
        let coarse = self.settings.coarse_points;
        let nj = grid.functions;
        // A rest-to-rest move without travel limits is symmetric: with `a` optimal, so are
        // its mirror `Phi(xi) -> 1 - Phi(1 - xi)` (the odd Legendre weights negated: the
        // velocity and jerk are mirrored, the acceleration negated, the limits symmetric) and,
        // the program being convex, their mean, which has no odd weights. The grid is
        // symmetric, so the program on the even functions and the points `xi <= 1/2` has the
        // same optimal `s` (on the coarse grid: that of its points and their mirrors, still a
        // subset of the fine grid, so still a lower bound).
        let symmetric = matches!(req.base, Base::Rest(_)) && !req.limits.has_travel();
        let mut st = Search {
            req,
            basis: &basis,
            grid,
            coarse: (coarse > 0 && coarse < points).then_some(coarse),
            recent: Vec::new(),
            vars: (0..nj).step_by(if symmetric { 2 } else { 1 }).collect(),
            symmetric,
            lp_solves: 0,
            lp_iterations: 0,
            added: 0,
        };
        let lo = lower_bound(req);
        let (lo_trial, mut hi) = st.first_feasible(lo)?;
        let mut lo_t = lo_trial.as_ref().map_or(0.0, |x| x.big_t);
        let mut lo_s = lo_trial.as_ref().map_or(f64::INFINITY, |x| x.s);
        let mut rounds = 0;
        loop {
            rounds += 1;
            if rounds > MAX_ROUNDS {
                return Err(st.infeasible(hi.big_t, Some(hi)));
            }
            // On a running plan the coarse grid's bracket is narrowed only to
            // COARSE_TOLERANCE of the duration: the fine grid's points move the optimum by more
            // than that (its programs start warm from the coarse vertex), and the coarse
            // programs of a running base are the expensive ones (hundreds of iterations).
            let now = if st.on_running_plan() && st.coarse.is_some() {
                tol.max(COARSE_TOLERANCE * hi.big_t)
            } else {
                tol
            };
            (lo_t, lo_s, hi) = st.narrow(lo_t, lo_s, hi, now)?;
            // After the coarse grid, the fine one (its other points added at once); then the
            // check between the grid points: add the violating extrema and search again.
            let added = if st.coarse.take().is_some() {
                points
            } else {
                st.refine(&hi)?
            };
            if added == 0 {
                break;
            }
            // The local exponent p of s ~ T^-p from the bracket's ends (1 for a velocity
            // limit, 3 for jerk; 1, the longest step, when unknown).
            let p = if lo_t > 0.0 && lo_s.is_finite() && lo_s > hi.s && hi.s > 0.0 {
                ((lo_s / hi.s).ln() / (hi.big_t / lo_t).ln()).clamp(1.0, 3.0)
            } else {
                1.0
            };
            let again = st.solve(hi.big_t, Some(&hi.active))?;
            if again.s <= 1.0 {
                hi = again;
                continue;
            }
            (lo_t, lo_s, hi) = st.step_forward(hi.big_t, &again, p, tol)?;
        }
        let (hi, ratio) = st.converge_series(hi, n_terms)?;
        let peaks = st.peaks(&hi);
        Ok(MinimalMove {
            shape: Move {
                start: req.start,
                duration: hi.big_t,
                amplitude: req.amplitude,
                weights: hi.weights.clone(),
            },
            peaks,
            series_ratio: ratio,
            lp_solves: st.lp_solves,
            lp_iterations: st.lp_iterations,
            added_points: st.added,
        })
    }
}

/// The request's own checks: limits valid and at least one rate limited, finite start and
/// amplitude, a series of 1 to `MAX_TERMS + 1` coefficients.
fn validate_request(req: &MoveRequest) -> Result<(), LimitError> {
    req.limits.validate()?;
    if !req.limits.any_rate() {
        return Err(LimitError::Unbounded);
    }
    for (what, v, positive) in [
        ("start", req.start, false),
        ("amplitude", req.amplitude, false),
    ] {
        if !v.is_finite() {
            return Err(LimitError::BadRequest {
                what,
                value: v,
                positive,
            });
        }
    }
    if req.coefficients.is_empty() || req.coefficients.len() > MAX_TERMS + 1 {
        return Err(LimitError::BadRequest {
            what: "series terms",
            value: req.coefficients.len() as f64,
            positive: true,
        });
    }
    Ok(())
}

/// Lower bound of the duration of any rest-to-rest motion over `|A|` within the rate limits
/// (bang-bang in velocity, acceleration or jerk alone), s; with a running base motion only the
/// start of the bracketing (a quarter of it for a blend).
fn lower_bound(req: &MoveRequest) -> f64 {
    // Lower bound of any rest-to-rest motion over |A| (valid without a base motion).
    let d = req.amplitude.abs().max(1e-12);
    let l = &req.limits;
    let mut lo: f64 = 0.0;
    if l.velocity > 0.0 {
        lo = lo.max(d / l.velocity);
    }
    if l.acceleration > 0.0 {
        lo = lo.max(2.0 * (d / l.acceleration).sqrt());
    }
    if l.jerk > 0.0 {
        lo = lo.max((32.0 * d / l.jerk).cbrt());
    }
    match req.base {
        Base::Rest(_) => {}
        // Not a bound with a running motion: only the start of the bracketing. A running
        // plan's command starts at the bound itself: its shorter trials are the programs that
        // stall (thousands of iterations for an infeasible answer).
        Base::Motion(_) => {}
        Base::Blend { .. } => lo *= 0.25,
    }
    lo
}

/// The state of one search.
struct Search<'a, 'r> {
    req: &'a MoveRequest<'r>,
    basis: &'a TransitionBasis,
    grid: &'a mut Grid,
    /// While bracketing on the coarse grid: its points (the first of the grid).
    coarse: Option<usize>,
    /// Optimal vertices of the latest programs, oldest first (warm-start candidates).
    recent: Vec<Vec<Constraint>>,
    /// The basis functions that are variables of the program (all, or the even ones for a
    /// symmetric move).
    vars: Vec<usize>,
    /// Whether the move is symmetric (see [`TimeOptimizer::minimal_move`]): only the even
    /// functions and the points `xi <= 1/2` enter the program.
    symmetric: bool,
    lp_solves: usize,
    lp_iterations: usize,
    added: usize,
}

/// Iteration cap of a program of a move on a running plan ([`Base::Motion`]). Its programs
/// take a few hundred iterations from a cold start; the dual simplex's degenerate stretches
/// (Bland's rule) can take thousands more for an answer that is usually "infeasible" (a short
/// trial). A stalled program counts as infeasible: the move can come out longer than the
/// optimum, never beyond a limit (the accepted duration is always a solved program's).
pub const RUNNING_PLAN_ITERATIONS: usize = 1000;

/// Objective cutoff of a program of a move on a running plan: a dual simplex vertex whose
/// objective passes it proves the trial infeasible (its `s` is at least that), so the program
/// stops there. Well above 1, so that the trials near the shortest duration, whose peak ratios
/// steer the search's interpolation, are solved to the optimum (with 1.02-1.25 the cut
/// trials' bounds steered it worse and the search took longer; 1.5-3 were alike).
pub const RUNNING_PLAN_CUTOFF: f64 = 2.0;

/// Tolerance of the duration of a move on a running plan (a run-time command), s: the larger
/// of this and [`OptimizerSettings::tolerance`]. Each round of the check between grid points
/// narrows the bracket again, and on a running plan there are several rounds of programs
/// with every weight and every point; a millisecond (0.08 % of the paper's move) halves the
/// programs of those rounds.
pub const RUNNING_PLAN_TOLERANCE: f64 = 1e-3;

impl Search<'_, '_> {
    /// A move on a running plan ([`Base::Motion`], a run-time command): its programs stop at
    /// [`RUNNING_PLAN_ITERATIONS`] and a stalled one counts as infeasible, without a cold
    /// retry; its coarse bracket is narrowed to [`COARSE_TOLERANCE`].
    fn on_running_plan(&self) -> bool {
        matches!(self.req.base, Base::Motion(_))
    }

    /// From `lo` (s), doubling the duration until a program is feasible: the last infeasible
    /// trial (if any) and the first feasible one.
    fn first_feasible(&mut self, lo: f64) -> Result<(Option<Trial>, Trial), LimitError> {
        let mut lo_trial: Option<Trial> = None;
        let mut t = lo.max(1e-6);
        let mut warm: Option<Vec<Constraint>> = None;
        for _ in 0..MAX_DOUBLINGS {
            let trial = self.solve(t, warm.as_deref())?;
            warm = Some(trial.active.clone());
            if trial.s <= 1.0 {
                return Ok((lo_trial, trial));
            }
            lo_trial = Some(trial);
            t *= 2.0;
        }
        Err(self.infeasible(t / 2.0, lo_trial))
    }

    /// From the duration `from` (s), infeasible again after new grid points with the trial
    /// `again`, forward in steps that double until feasible, the first 1.25 times the
    /// extrapolation `T s^(1/p)` of the new peak ratio (at least `tol`): the new bracket's
    /// infeasible end (duration, peak ratio) and its feasible trial.
    fn step_forward(
        &mut self,
        from: f64,
        again: &Trial,
        p: f64,
        tol: f64,
    ) -> Result<(f64, f64, Trial), LimitError> {
        let (mut lo_t, mut lo_s) = (again.big_t, again.s);
        let mut t = from;
        let mut step = (1.25 * t * (again.s.powf(1.0 / p) - 1.0)).max(tol);
        for _ in 0..MAX_DOUBLINGS {
            t += step;
            step *= 2.0;
            let trial = self.solve(t, Some(&again.active))?;
            if trial.s <= 1.0 {
                return Ok((lo_t, lo_s, trial));
            }
            lo_t = t;
            lo_s = trial.s;
        }
        Err(self.infeasible(t, None))
    }

    /// Narrows the bracket between `lo_t` (infeasible, peak ratio `lo_s`) and `hi` (feasible)
    /// to `tol` (s): regula falsi in log-log, Illinois-weighted, bisection where it stalls;
    /// returns the new ends.
    fn narrow(
        &mut self,
        lo_t: f64,
        lo_s: f64,
        hi: Trial,
        tol: f64,
    ) -> Result<(f64, f64, Trial), LimitError> {
        let (mut lo_t, mut lo_s, mut hi) = (lo_t, lo_s, hi);
        // Bracket search on ln s(ln T) = 0 between lo_t (infeasible) and hi (feasible):
        // regula falsi in log-log (s ~ T^-p), Illinois-weighted, bisection when the
        // bracket does not halve in two steps.
        let mut side = 0i32;
        let mut stale = 0;
        let g = |s: f64| if s.is_finite() { s.ln() } else { f64::INFINITY };
        let (mut fa, mut fb) = (g(lo_s), g(hi.s));
        // The tolerance, or a few ulps of the duration where those are wider (durations of
        // 1e12 s and beyond, which only hopeless requests reach): the loop always ends.
        while hi.big_t - lo_t > tol.max(8.0 * f64::EPSILON * hi.big_t) {
            let width = hi.big_t - lo_t;
            let m = if lo_t > 0.0 && fa.is_finite() && fa > fb {
                let (la, lb) = (lo_t.ln(), hi.big_t.ln());
                (lb - fb * (lb - la) / (fb - fa)).exp()
            } else {
                0.5 * (lo_t + hi.big_t)
            };
            // Regula falsi approaches the root from the side that last moved; a step of
            // 0.4 tol past its estimate lands on the other side, closing the bracket.
            let m = m + 0.4 * tol * f64::from(-side);
            let m = m.clamp(
                lo_t + 0.25 * tol.min(width),
                hi.big_t - 0.25 * tol.min(width),
            );
            let trial = self.solve(m, Some(&hi.active))?;
            if trial.s <= 1.0 {
                fb = g(trial.s);
                hi = trial;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            } else {
                lo_t = trial.big_t;
                lo_s = trial.s;
                fa = g(trial.s);
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            }
            // Bisection when the bracket has not halved in two steps running.
            stale = if hi.big_t - lo_t > 0.5 * width {
                stale + 1
            } else {
                0
            };
            if stale >= 2 {
                stale = 0;
                let m = 0.5 * (lo_t + hi.big_t);
                let trial = self.solve(m, Some(&hi.active))?;
                if trial.s <= 1.0 {
                    fb = g(trial.s);
                    hi = trial;
                } else {
                    lo_t = m;
                    lo_s = trial.s;
                    fa = g(trial.s);
                }
                side = 0;
            }
        }
        Ok((lo_t, lo_s, hi))
    }

    /// The accepted move lengthened by 5 % steps until its series has converged (the first
    /// omitted term below `SERIES_LIMIT_RATIO` of the limits): the move and the ratio.
    fn converge_series(
        &mut self,
        mut hi: Trial,
        n_terms: usize,
    ) -> Result<(Trial, f64), LimitError> {
        // Series convergence at the accepted duration; lengthen if needed.
        let mut ratio = self.series_ratio(&hi);
        if ratio > SERIES_LIMIT_RATIO && self.on_running_plan() {
            if let Some(stretched) = self.stretched(&hi, n_terms)? {
                return Ok(stretched);
            }
        }
        let mut tries = 0;
        while ratio > SERIES_LIMIT_RATIO {
            tries += 1;
            if tries > MAX_DOUBLINGS {
                return Err(LimitError::SeriesNotConverged {
                    n_terms,
                    limit: self.worst_series_limit(&hi),
                    ratio,
                    duration: hi.big_t,
                });
            }
            // The omitted term scales like T^-(2N + 2 + k): on a running plan the first step is
            // the duration that scaling gives (with 1 % to spare), not many 5 % steps, each a
            // search of the points between the grid's.
            let t = if self.on_running_plan() && tries == 1 {
                let p = (2 * n_terms + 3) as f64;
                hi.big_t * (ratio / SERIES_LIMIT_RATIO).powf(1.0 / p).max(1.0) * 1.01
            } else {
                hi.big_t * 1.05
            };
            hi = self.solve(t, Some(&hi.active))?;
            self.refine(&hi)?;
            hi = self.solve(t, Some(&hi.active))?;
            if hi.s > 1.0 {
                // Longer is not always feasible with a running base motion.
                return Err(self.infeasible(t, Some(hi)));
            }
            ratio = self.series_ratio(&hi);
        }
        Ok((hi, ratio))
    }

    /// On a running plan, the accepted move `hi` stretched with its weights to the duration at
    /// which its first omitted series term meets [`SERIES_LIMIT_RATIO`]: with fixed weights
    /// the term `A c_{N+1} Phi^(m)(xi) / T^m` (`m = 2N + 2 + k`) scales exactly like `T^-m`,
    /// so that duration is `T max_k (ratio_k / SERIES_LIMIT_RATIO)^(1/m_k)` (0.1 % more). The
    /// stretched move is a candidate, not a program's optimum: it is taken if its peak ratio,
    /// on the grid and the extrema between its points ([`Self::refine`]), is within 1 (the
    /// limits hold; the duration is the series', no longer the limits') and its series ratio,
    /// at the points the check added too, meets [`SERIES_LIMIT_RATIO`]: the move and that
    /// ratio; `None` otherwise, and the move is lengthened by programs. The limits are rarely binding there (the stretched
    /// move is slower), and a program at the new duration costs hundreds of iterations from a
    /// distant vertex.
    fn stretched(
        &mut self,
        hi: &Trial,
        n_terms: usize,
    ) -> Result<Option<(Trial, f64)>, LimitError> {
        let ratios = self.series_ratios(hi);
        let mut factor = 1.0f64;
        for (k, r) in ratios.iter().enumerate() {
            let m = (2 * n_terms + 3 + k) as f64;
            if *r > SERIES_LIMIT_RATIO {
                factor = factor.max((r / SERIES_LIMIT_RATIO).powf(1.0 / m));
            }
        }
        let big_t = hi.big_t * factor * 1.001;
        if !(big_t.is_finite() && big_t <= MAX_DURATION) {
            return Ok(None);
        }
        let mut trial = Trial {
            big_t,
            s: f64::INFINITY,
            weights: hi.weights.clone(),
            active: hi.active.clone(),
        };
        trial.s = self.peak_ratio(&trial);
        if trial.s > 1.0 {
            return Ok(None);
        }
        if self.refine(&trial)? > 0 {
            trial.s = self.peak_ratio(&trial);
            if trial.s > 1.0 {
                return Ok(None);
            }
        }
        // The points the refinement added may show a larger series term than the grid's.
        let ratio = self.series_ratio(&trial);
        if ratio > SERIES_LIMIT_RATIO {
            return Ok(None);
        }
        Ok(Some((trial, ratio)))
    }

    /// The peak ratio `s` of a trial's own weights at its duration: the largest of the rate
    /// rows of the program ([`Self::assemble`]) and its floor; infinite if a travel row or the
    /// program's data are violated or not finite.
    fn peak_ratio(&self, trial: &Trial) -> f64 {
        let (lp, floor) = self.assemble(trial.big_t);
        let n = lp.n;
        let x: Vec<f64> = self
            .vars
            .iter()
            .map(|&j| trial.weights[j])
            .chain([0.0])
            .collect();
        let mut s = floor;
        for (i, row) in lp.rows.chunks_exact(n).enumerate() {
            let v = dot(row, &x);
            let (lo, hi) = (lp.row_lo[i], lp.row_hi[i]);
            if lp.spread[i] == 0.0 {
                // A travel row (no `s`): within its bounds or infeasible.
                if !(v >= lo - 1e-12 * lo.abs().max(1.0) && v <= hi + 1e-12 * hi.abs().max(1.0)) {
                    return f64::INFINITY;
                }
                continue;
            }
            // A rate row `|r^T a - b| <= g s`.
            s = s.max((v - hi).max(lo - v) / lp.spread[i]);
        }
        if s.is_finite() {
            s
        } else {
            f64::INFINITY
        }
    }

    fn time(&self, xi: f64, big_t: f64) -> f64 {
        self.req.start + xi * big_t
    }

    /// Assembles and solves the program for duration `T` (a program with a non-finite entry,
    /// from a running trajectory that is not finite at some point of this duration, and a
    /// duration beyond [`MAX_DURATION`] are infeasible trials).
    fn solve(&mut self, big_t: f64, warm: Option<&[Constraint]>) -> Result<Trial, LimitError> {
        if !(big_t.is_finite() && big_t <= MAX_DURATION) {
            // Beyond the planner's longest move (an extrapolation from a huge peak ratio, or
            // doublings of a hopeless request): infeasible, the search ends in an error.
            return Ok(self.failed(big_t));
        }
        let (lp, floor) = self.assemble(big_t);
        if !(lp.rows.iter().all(|v| v.is_finite())
            && lp.row_hi.iter().all(|v| !v.is_nan())
            && lp.row_lo.iter().all(|v| !v.is_nan())
            && floor.is_finite())
        {
            return Ok(self.failed(big_t));
        }
        self.solve_program(&lp, big_t, warm).map(|mut trial| {
            trial.s = trial.s.max(floor);
            trial
        })
    }

    /// The derivatives of a blend's amplitude at grid point `i` for duration `T` into `g`
    /// (the grid's orders of them); `None` for a constant amplitude.
    fn amplitude_at<'g>(&self, xi: f64, big_t: f64, g: &'g mut [f64]) -> Option<&'g [f64]> {
        let g = &mut g[..self.grid.orders];
        if self.req.base.amplitude_derivatives(self.time(xi, big_t), g) {
            Some(g)
        } else {
            None
        }
    }

    /// At grid point `xi` for duration `T`: a blend's amplitude derivatives (into `g`, as
    /// [`Self::amplitude_at`]) and the base's cart motion `f .. f^(5)`; for a blend the latter
    /// from the same derivatives (`y0 = target - g`, one jet of `y0` per point).
    fn base_at<'g>(&self, xi: f64, big_t: f64, g: &'g mut [f64]) -> (Option<&'g [f64]>, [f64; 6]) {
        let mut off = [0.0; 6];
        let Base::Blend { target, .. } = self.req.base else {
            let t = self.time(xi, big_t);
            self.req.base.eval(t, self.req.coefficients, &mut off);
            return (None, off);
        };
        let g = self.amplitude_at(xi, big_t, g);
        if let Some(g) = g {
            for (k, o) in off.iter_mut().enumerate() {
                *o = self
                    .req
                    .coefficients
                    .iter()
                    .enumerate()
                    .map(|(l, c)| {
                        let m = 2 * l + k;
                        match m {
                            0 => c * (target - g[0]),
                            _ if m < g.len() => -c * g[m],
                            _ => 0.0,
                        }
                    })
                    .sum();
            }
        }
        (g, off)
    }

    /// The program for duration `T`: minimize `s` over the weights and `s`, every limited
    /// rate at every grid point (or the coarse ones) within `s` times its limit, the travel
    /// within its bounds, the weights normalized; and the floor under `s` of the rates the
    /// weights cannot move (0 for a move from rest).
    fn assemble(&self, big_t: f64) -> (Lp, f64) {
        let nv = self.vars.len();
        let n = nv + 1;
        let l = self.req.limits;
        // With a running base motion the presolve below (a move from rest keeps its program);
        // with a blend also the rewriting of the base's rates.
        let running = !matches!(self.req.base, Base::Rest(_));
        let plain = matches!(self.req.base, Base::Blend { .. }).then(|| self.basis.plain_weights());
        let norm = self.basis.normalization();
        let mut lp = Lp {
            n,
            cost: {
                let mut c = vec![0.0; n];
                c[nv] = 1.0;
                c
            },
            lower: {
                let mut v = vec![-WEIGHT_BOUND; n];
                v[nv] = 0.0;
                v
            },
            upper: {
                let mut v = vec![WEIGHT_BOUND; n];
                v[nv] = 1e12;
                v
            },
            eq: {
                let norm = self.basis.normalization();
                let mut e: Vec<f64> = self.vars.iter().map(|&j| norm[j]).collect();
                e.push(0.0);
                e
            },
            eq_rhs: vec![1.0],
            max_iterations: if self.on_running_plan() {
                RUNNING_PLAN_ITERATIONS
            } else {
                LP_ITERATIONS
            },
            objective_cutoff: self.on_running_plan().then_some(RUNNING_PLAN_CUTOFF),
            ..Lp::default()
        };
        let travel = l.has_travel();
        let points = self.coarse.unwrap_or(self.grid.len());
        let per_point = (1..=3).filter(|k| l.rate(*k) > 0.0).count() + usize::from(travel);
        lp.rows.reserve(points * per_point * n);
        lp.row_lo.reserve(points * per_point);
        lp.row_hi.reserve(points * per_point);
        lp.spread.reserve(points * per_point);
        let mut cont = vec![0.0; 6 * nv];
        let mut g = [0.0; MAX_ORDER + 1];
        let mut floor = 0.0f64;
        for i in 0..self.coarse.unwrap_or(self.grid.len()) {
            let xi = self.grid.xi[i];
            if self.symmetric && xi > 0.5 {
                continue;
            }
            let (amplitude, mut off) = self.base_at(xi, big_t, &mut g);
            self.grid.contributions(
                i,
                big_t,
                self.req.amplitude,
                amplitude,
                self.req.coefficients,
                &self.vars,
                if travel { 0..4 } else { 1..4 },
                &mut cont,
            );
            if let Some(plain) = &plain {
                // On the program's feasible set `sum_j a_j Phi_j(1) = 1`, so a part `theta` of
                // the base's rate may be written `theta off sum_j a_j Phi_j(1)`: with `theta`
                // the plain transition at `xi` (0 near the start, 1 near the end) every row
                // tends to zero at both ends like a move's from rest, instead of becoming
                // parallel to the normalization near the end (where `Phi_j g -> Phi_j(1) g`
                // cancels the base).
                let theta = self.basis.value(plain, xi);
                for k in 0..4 {
                    for (v, &j) in self.vars.iter().enumerate() {
                        cont[k * nv + v] += theta * off[k] * norm[j];
                    }
                    off[k] *= 1.0 - theta;
                }
            }
            for k in 1..=3 {
                let lk = l.rate(k);
                if lk <= 0.0 {
                    continue;
                }
                if running {
                    // Where the weights (within the box) can move this rate by less than
                    // `NEGLIGIBLE_REACH` of its limit (near the start the basis is flat to all
                    // orders), the rows only bound `s` from below by the running motion's own
                    // rate: a floor under `s`, raised by that reach so it stays conservative,
                    // kept out of the program (the trial's `s` is the larger of the two; as
                    // rows of tiny coefficients, or as a bound on `s`, they make vertices at
                    // which the dual simplex stalls).
                    let reach = cont[k * nv..(k + 1) * nv]
                        .iter()
                        .fold(0.0f64, |m, v| m.max(v.abs()))
                        * WEIGHT_BOUND
                        * nv as f64
                        / lk;
                    if reach <= NEGLIGIBLE_REACH {
                        floor = floor.max(off[k].abs() / lk + reach);
                        continue;
                    }
                }
                // `|off + cont a| / L_k <= s`: one row spread by `s` on both sides.
                lp.rows
                    .extend(cont[k * nv..(k + 1) * nv].iter().map(|v| v / lk));
                lp.rows.push(0.0);
                lp.row_lo.push(-off[k] / lk);
                lp.row_hi.push(-off[k] / lk);
                lp.spread.push(1.0);
            }
            if travel {
                lp.rows.extend_from_slice(&cont[..nv]);
                lp.rows.push(0.0);
                lp.row_lo.push(l.position_min - off[0]);
                lp.row_hi.push(l.position_max - off[0]);
                lp.spread.push(0.0);
            }
        }
        (lp, floor)
    }

    /// Solves `lp` (duration `big_t`): the warm starts first, a cold start if they stall; a
    /// program infeasible or failing numerically is an infeasible trial.
    fn solve_program(
        &mut self,
        lp: &Lp,
        big_t: f64,
        warm: Option<&[Constraint]>,
    ) -> Result<Trial, LimitError> {
        self.lp_solves += 1;
        // The given warm start, then the vertices of the latest programs (the active set is
        // piecewise constant in T: a trial between two earlier ones often shares one's vertex).
        let mut candidates: Vec<&[Constraint]> = warm.into_iter().collect();
        candidates.extend(self.recent.iter().rev().map(|v| v.as_slice()));
        let mut res = lp.solve_warm_any(&candidates, WARM_SLACK);
        if !self.on_running_plan()
            && !candidates.is_empty()
            && matches!(res, Err(LpError::IterationLimit { .. }))
        {
            // A warm start that stalls: once more from the cold start.
            if let Err(LpError::IterationLimit { iterations }) = res {
                self.lp_iterations += iterations;
            }
            res = lp.solve();
        }
        match res {
            Ok(sol) => {
                self.lp_iterations += sol.iterations;
                if self.recent.len() == RECENT_VERTICES {
                    self.recent.remove(0);
                }
                self.recent.push(sol.active.clone());
                let mut weights = vec![0.0; self.grid.functions];
                for (v, &j) in self.vars.iter().enumerate() {
                    weights[j] = sol.x[v];
                }
                Ok(Trial {
                    big_t,
                    s: sol.objective,
                    weights,
                    active: sol.active,
                })
            }
            // A lower bound of `s` above the cutoff: an infeasible trial, with the bound as its
            // peak ratio and the vertex reached as a warm start.
            Err(LpError::Cutoff {
                objective,
                active,
                iterations,
            }) => {
                self.lp_iterations += iterations;
                Ok(Trial {
                    s: objective,
                    active,
                    ..self.failed(big_t)
                })
            }
            Err(LpError::Infeasible { iteration, .. }) => {
                self.lp_iterations += iteration;
                Ok(self.failed(big_t))
            }
            // A program that fails numerically (very short trials, where the series terms
            // scale like T^-(2N+3)) counts as infeasible at this duration; the accepted
            // duration always comes from a solved program.
            Err(LpError::IterationLimit { iterations }) => {
                self.lp_iterations += iterations;
                Ok(self.failed(big_t))
            }
            Err(LpError::BadProblem { .. }) if self.lp_solves > 0 => Ok(self.failed(big_t)),
            Err(e) => Err(e.into()),
        }
    }

    fn failed(&self, big_t: f64) -> Trial {
        {
            {
                Trial {
                    big_t,
                    s: f64::INFINITY,
                    weights: self.basis.plain_weights(),
                    active: Vec::new(),
                }
            }
        }
    }

    /// The summed cart motion `f .. f^(5)` at `xi` for a trial.
    fn motion(&self, trial: &Trial, xi: f64) -> [f64; 6] {
        let mv = Move {
            start: self.req.start,
            duration: trial.big_t,
            amplitude: self.req.amplitude,
            weights: trial.weights.clone(),
        };
        let t = self.time(xi, trial.big_t);
        let mut f = [0.0; 6];
        if let Base::Blend { flat, target } = self.req.base {
            // The whole flat output `y0 + Phi (target - y0)` in exact jets.
            let order = (2 * self.req.coefficients.len() + 4).min(MAX_ORDER);
            let y0 = flat(t, order);
            let y = y0 + mv.transition_jet(self.basis, t, order) * (-y0 + target);
            cart_from_flat(&y, self.req.coefficients, &mut f);
            return f;
        }
        mv.cart_derivatives(self.basis, self.req.coefficients, t, &mut f);
        let mut b = [0.0; 6];
        self.req.base.eval(t, self.req.coefficients, &mut b);
        for k in 0..6 {
            f[k] += b[k];
        }
        f
    }

    /// Summed motion at every grid point, sorted by `xi`: `(xi, f..f^(5))`.
    fn nodes(&self, trial: &Trial) -> Vec<(f64, [f64; 6])> {
        // The program's functions: the others have zero weights.
        let nv = self.vars.len();
        let weights: Vec<f64> = self.vars.iter().map(|&j| trial.weights[j]).collect();
        let mut cont = vec![0.0; 6 * nv];
        let mut g = [0.0; MAX_ORDER + 1];
        let mut out = Vec::with_capacity(self.grid.len() + 2);
        out.push((0.0, self.motion(trial, 0.0)));
        out.push((1.0, self.motion(trial, 1.0)));
        for i in 0..self.grid.len() {
            let xi = self.grid.xi[i];
            let (amplitude, mut f) = self.base_at(xi, trial.big_t, &mut g);
            self.grid.contributions(
                i,
                trial.big_t,
                self.req.amplitude,
                amplitude,
                self.req.coefficients,
                &self.vars,
                0..6,
                &mut cont,
            );
            for (k, fk) in f.iter_mut().enumerate() {
                *fk += cont[k * nv..(k + 1) * nv]
                    .iter()
                    .zip(&weights)
                    .map(|(c, a)| c * a)
                    .sum::<f64>();
            }
            out.push((self.grid.xi[i], f));
        }
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        out
    }

    /// Local extrema of `f^(k)` between nodes that may exceed `bound` (`|f^(k)|` for rates,
    /// signed for travel): located by bisection on the sign of `f^(k+1)`.
    fn extrema(&self, trial: &Trial, nodes: &[(f64, [f64; 6])], k: usize) -> Vec<(f64, [f64; 6])> {
        let mut out = Vec::new();
        let big_t = trial.big_t;
        let h_of = |a: f64, b: f64| (b - a) * big_t;
        for w in nodes.windows(2) {
            let ((xa, fa), (xb, fb)) = (w[0], w[1]);
            let (da, db) = (fa[k + 1], fb[k + 1]);
            if da == 0.0 || db == 0.0 || (da > 0.0) == (db > 0.0) {
                continue;
            }
            let h = h_of(xa, xb);
            let curv = 2.0 * fa[k + 2].abs().max(fb[k + 2].abs());
            let reach = h * h / 8.0 * curv;
            let top = if k == 0 {
                fa[0].max(fb[0]) + reach
            } else {
                fa[k].abs().max(fb[k].abs()) + reach
            };
            if !self.may_exceed(k, top, fa[k].min(fb[k]) - reach) {
                continue;
            }
            out.push(self.locate(trial, k, (xa, da), (xb, db)));
        }
        out
    }

    /// The zero of `f^(k+1)` between `xa` and `xb` (values `da`, `db` of opposite signs) and
    /// the motion there: Newton steps on `f^(k+1)` (its derivative `f^(k+2)` is in the same
    /// exact jet evaluation), kept inside the sign-change bracket and replaced by bisection
    /// when they leave it, until a step is below 1e-12 s.
    fn locate(&self, trial: &Trial, k: usize, xa: (f64, f64), xb: (f64, f64)) -> (f64, [f64; 6]) {
        let big_t = trial.big_t;
        let ((mut a, da), (mut b, db)) = (xa, xb);
        let sa = da > 0.0;
        let mut x = a + (b - a) * da / (da - db);
        if !(x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let mut fm = self.motion(trial, x);
        for _ in 0..60 {
            let g = fm[k + 1];
            if g == 0.0 {
                break;
            }
            if (g > 0.0) == sa {
                a = x;
            } else {
                b = x;
            }
            let d = fm[k + 2] * big_t;
            let newton = x - g / d;
            let next = if newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            if (next - x).abs() * big_t < 1e-12 || next <= a || next >= b {
                break;
            }
            x = next;
            fm = self.motion(trial, x);
        }
        (x, fm)
    }

    /// Whether an extremum up to `top` (or down to `bottom` for travel) could break a limit.
    fn may_exceed(&self, k: usize, top: f64, bottom: f64) -> bool {
        let l = &self.req.limits;
        if k == 0 {
            return top > l.position_max - LIMIT_TOLERANCE * (1.0 + l.position_max.abs())
                || bottom < l.position_min + LIMIT_TOLERANCE * (1.0 + l.position_min.abs());
        }
        let lk = l.rate(k);
        lk > 0.0 && top > lk * (1.0 - 1e-6)
    }

    fn violates(&self, k: usize, v: f64) -> bool {
        let l = &self.req.limits;
        if k == 0 {
            return v > l.position_max + LIMIT_TOLERANCE * (1.0 + l.position_max.abs())
                || v < l.position_min - LIMIT_TOLERANCE * (1.0 + l.position_min.abs());
        }
        let lk = l.rate(k);
        lk > 0.0 && v.abs() > lk * (1.0 + LIMIT_TOLERANCE)
    }

    /// Adds the violating extrema between grid points; returns how many.
    fn refine(&mut self, trial: &Trial) -> Result<usize, LimitError> {
        let nodes = self.nodes(trial);
        let mut new_points = Vec::new();
        let travel = self.req.limits.has_travel();
        for k in 0..=3 {
            if (k == 0 && !travel) || (k > 0 && self.req.limits.rate(k) <= 0.0) {
                continue;
            }
            for (xi, f) in self.extrema(trial, &nodes, k) {
                if self.violates(k, f[k]) {
                    // A symmetric move's extrema come in mirrored pairs; the program has the
                    // points `xi <= 1/2`.
                    let xi = if self.symmetric { xi.min(1.0 - xi) } else { xi };
                    if !(self.symmetric && new_points.iter().any(|p: &f64| (p - xi).abs() < 1e-9)) {
                        new_points.push(xi);
                    }
                }
            }
        }
        for xi in &new_points {
            self.grid.push(self.basis, *xi);
        }
        self.added += new_points.len();
        Ok(new_points.len())
    }

    /// Peaks over the nodes and the located extrema.
    fn peaks(&self, trial: &Trial) -> Peaks {
        let nodes = self.nodes(trial);
        let z = Peak {
            value: 0.0,
            time: self.req.start,
        };
        let mut p = Peaks {
            velocity: z,
            acceleration: z,
            jerk: z,
            position_min: Peak {
                value: f64::INFINITY,
                time: self.req.start,
            },
            position_max: Peak {
                value: f64::NEG_INFINITY,
                time: self.req.start,
            },
        };
        let mut all = nodes.clone();
        for k in 0..=3 {
            all.extend(self.extrema_all(trial, &nodes, k));
        }
        for (xi, f) in all {
            let t = self.time(xi, trial.big_t);
            for (k, peak) in [
                (1, &mut p.velocity),
                (2, &mut p.acceleration),
                (3, &mut p.jerk),
            ] {
                if f[k].abs() > peak.value {
                    *peak = Peak {
                        value: f[k].abs(),
                        time: t,
                    };
                }
            }
            if f[0] < p.position_min.value {
                p.position_min = Peak {
                    value: f[0],
                    time: t,
                };
            }
            if f[0] > p.position_max.value {
                p.position_max = Peak {
                    value: f[0],
                    time: t,
                };
            }
        }
        p
    }

    /// Every local extremum of `f^(k)` between nodes whose node value is within 1% of the
    /// largest node value (for the reported peaks).
    fn extrema_all(
        &self,
        trial: &Trial,
        nodes: &[(f64, [f64; 6])],
        k: usize,
    ) -> Vec<(f64, [f64; 6])> {
        let top = nodes.iter().fold(0.0f64, |m, n| m.max(n.1[k].abs()));
        let mut out = Vec::new();
        for w in nodes.windows(2) {
            let ((xa, fa), (xb, fb)) = (w[0], w[1]);
            let (da, db) = (fa[k + 1], fb[k + 1]);
            if da == 0.0 || db == 0.0 || (da > 0.0) == (db > 0.0) {
                continue;
            }
            if k > 0 && fa[k].abs().max(fb[k].abs()) < 0.99 * top {
                continue;
            }
            out.push(self.locate(trial, k, (xa, da), (xb, db)));
        }
        out
    }

    /// `max_k max_i |A c_{N+1} Phi^(2N+2+k)(xi_i)| / T^(2N+2+k) / L_k` over the grid.
    fn series_ratio(&self, trial: &Trial) -> f64 {
        self.series_ratios(trial)
            .iter()
            .fold(0.0f64, |m, v| m.max(*v))
    }

    fn worst_series_limit(&self, trial: &Trial) -> Limit {
        let r = self.series_ratios(trial);
        let k = (0..3).fold(0, |b, k| if r[k] > r[b] { k } else { b });
        Limit::RATES[k]
    }

    fn series_ratios(&self, trial: &Trial) -> [f64; 3] {
        let Some(c) = self.req.omitted else {
            return [0.0; 3];
        };
        let n = self.req.coefficients.len() - 1;
        let nj = self.grid.functions;
        let orders = self.grid.orders;
        let mut out = [0.0f64; 3];
        if matches!(self.req.base, Base::Blend { .. }) {
            // The omitted term of the whole flat output `y = target - g + Phi g`: `y^(m) =
            // (Phi g)^(m) - g^(m)` (m >= 1).
            let mut g = [0.0; MAX_ORDER + 1];
            for i in 0..self.grid.len() {
                let xi = self.grid.xi[i];
                let Some(g) = self.amplitude_at(xi, trial.big_t, &mut g) else {
                    break;
                };
                for (k, o) in out.iter_mut().enumerate() {
                    let lk = self.req.limits.rate(k + 1);
                    let m = 2 * (n + 1) + k + 1;
                    if lk <= 0.0 || m >= orders {
                        continue;
                    }
                    let y = self
                        .grid
                        .product_derivative(i, &trial.weights, trial.big_t, g, m)
                        - g[m];
                    *o = (*o).max((c * y).abs() / lk);
                }
            }
            return out;
        }
        for (k, o) in out.iter_mut().enumerate() {
            let lk = self.req.limits.rate(k + 1);
            let m = 2 * (n + 1) + k + 1;
            if lk <= 0.0 || m >= orders {
                continue;
            }
            let scale = (self.req.amplitude * c).abs() / trial.big_t.powi(m as i32) / lk;
            let slot = self.grid.slot(m);
            for i in 0..self.grid.len() {
                let v: f64 = (0..nj)
                    .map(|j| trial.weights[j] * self.grid.e[(i * nj + j) * orders + slot])
                    .sum();
                *o = (*o).max(v.abs() * scale);
            }
        }
        out
    }

    fn infeasible(&self, t: f64, trial: Option<Trial>) -> LimitError {
        let l = self.req.limits;
        let (limit, peak, allowed) = match trial {
            Some(tr) if tr.s.is_finite() => {
                let p = self.peaks(&tr);
                let worst = Limit::RATES
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| l.rate(k + 1) > 0.0)
                    .map(|(k, lim)| (*lim, p.of(*lim).value, l.rate(k + 1)))
                    .fold((Limit::Velocity, 0.0, 1.0), |b, c| {
                        if c.1 / c.2 > b.1 / b.2 {
                            c
                        } else {
                            b
                        }
                    });
                worst
            }
            // No program solved at any duration tried: the first limited rate, unmet at any.
            _ => Limit::RATES
                .iter()
                .enumerate()
                .find(|(k, _)| l.rate(k + 1) > 0.0)
                .map_or(
                    (Limit::PositionMax, f64::NAN, l.position_max),
                    |(k, lim)| (*lim, f64::INFINITY, l.rate(k + 1)),
                ),
        };
        LimitError::Infeasible {
            longest: t.min(MAX_DURATION),
            limit,
            peak,
            allowed,
        }
    }
}
