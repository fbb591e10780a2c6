//! The motion planner (paper Sec. 4 and 6; `docs/model.md`, section 7, and `docs/planner.md`).
//!
//! Flat output, for every real `t` (with `tau = t - t0`):
//!
//! ```text
//! y(t) = y0(tau) psi(tau) + yT(tau - T) (1 - psi(tau))
//! ```
//!
//! so `y = y0(tau)` before `t0` and `y = yT(tau - T)` after `t0 + T`. The paper (eq. 4.8) writes
//! `yT(T - t)`, which reverses the final velocities for a non-constant `yT`; with
//! `yT(t - t0 - T)` the state at `t0 + T` is exactly the state of the trajectory `yT` at its
//! time 0. Everything else is the truncated series (`N` terms, `a_k = g_{k,x}(L)`,
//! `b_k = h_{k,x}(L)`):
//!
//! ```text
//! f^N(t)   = sum_{l<=N} c_l y^(2l)(t),  c_l = sum_{j+k=l} [g_k(L) b_j - h_k(L) a_j]
//! w^N(x,t) = sum_{l<=N} d_l(x) y^(2l)(t),  d_l = sum_{j+k=l} [g_k b_j - h_k a_j]
//! y1 = w(0,t) = sum_{l<=N} b_l y^(2l),  y2 = w_x(0,t) = -sum_{l<=N} a_l y^(2l)
//! ```
//!
//! `d_{l,x}(L) = sum_{j+k=l} [a_k b_j - b_k a_j] = 0`, so `w^N_x(L, t) = 0` (eq. 3.15) for every
//! `N`; the PDE residual of `w^N` is `rho d_N y^(2N+2)`. All time derivatives come from jets.
//!
//! # Where the inputs are checked
//!
//! The plan is used over a [`Horizon`] `[start, stop]` (the experiment's start and stop time):
//! `y0` on `[start, t0 + T]`, i.e. on `[start - t0, T]` of its own time (before and during the
//! move), `yT` on `[t0, stop]`, i.e. on `[-T, stop - t0 - T]` of its own time (during and after
//! the move). [`Planner::new`] proves by interval evaluation ([`crate::interval::prove`]) that
//! both are defined and finite on those whole intervals, and checks at sample points that their
//! jets (derivatives to order `2N + 2`) are finite. Outside the horizon the planner
//! extrapolates: the same formulas, not checked (a trajectory may be non-finite there; the
//! caller decides, e.g. refuses to step beyond [`Planner::horizon`]).

use crate::bump::GevreyBump;
use crate::error::{PlanError, PlanInput};
use crate::expr::Expr;
use crate::genfun::GeneratingFunctions;
use crate::interval::{prove, Claim};
use crate::jet::{Jet, CAPACITY, MAX_ORDER};
use crate::profile::BeamProfile;
use crate::shape::Transition;
use crate::unit_table::{UnitTable, TABLE_DERIVATIVES};
use std::sync::{Arc, OnceLock};

/// Largest supported number of series terms `N`.
pub const MAX_TERMS: usize = 40;

/// Largest accepted ratio of the first omitted acceleration term to the acceleration scale (see
/// [`Planner::series_tail`]). For the paper's move (`T = 3`, `s = 1.5`) the ratio is 1.1e-2 at
/// `N = 1`, 4e-5 at `N = 2`, 4e-33 at `N = 10`; at `N = 10` it is 1.6e-5 for `T = 0.1` s and
/// 5.2e-2 for `T = 0.05` s (refused: f^10 there misses 1e11 m/s^2).
pub const SERIES_TOLERANCE: f64 = 2e-2;

/// Points over the move, and again in the bump's transition, at which
/// [`Planner::series_tail`] samples the series terms.
pub const SERIES_CHECK_POINTS: usize = 129;

/// Number of points per trajectory over the move, and again over the stretch of the horizon
/// before (for `y0`) resp. after it (for `yT`), at which [`Planner::new`] checks that the
/// trajectory's jet (derivatives to order `2N + 2`) is finite.
pub const TRAJECTORY_CHECK_POINTS: usize = 65;

/// Largest accepted `|t0|` and `|start|`, `|stop|` of the horizon, s (116 days): the time
/// `t - t0` is then resolved to `ulp(1e7) = 1.9e-9` s, 2e-6 of the shortest move.
pub const MAX_TIME: f64 = 1e7;

/// Length checked after the move when the stop time is unknown: `max(T, DEFAULT_TAIL)`, s.
pub const DEFAULT_TAIL: f64 = 10.0;

/// The time interval the plan is used on: the experiment's start time and, if known, its stop
/// time, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Horizon {
    /// Start time of the experiment, s.
    pub start: f64,
    /// Stop time of the experiment, s; `None` when unknown (then
    /// `min(max(start, t0 + T) + max(T, DEFAULT_TAIL), MAX_TIME)`, see [`Horizon::stop_time`]).
    pub stop: Option<f64>,
}

impl Horizon {
    /// `[start, stop]`.
    pub fn new(start: f64, stop: f64) -> Horizon {
        Horizon {
            start,
            stop: Some(stop),
        }
    }

    /// From `start` with an unknown stop time.
    pub fn starting_at(start: f64) -> Horizon {
        Horizon { start, stop: None }
    }

    /// The stop time, or the default for a move at `t0` of duration `T`: the end of the move
    /// (or the start, if later) plus `max(T, DEFAULT_TAIL)`, at most [`MAX_TIME`] (but not
    /// before the start).
    pub fn stop_time(&self, t0: f64, duration: f64) -> f64 {
        self.stop.unwrap_or_else(|| {
            (self.start.max(t0 + duration) + duration.max(DEFAULT_TAIL))
                .min(MAX_TIME)
                .max(self.start)
        })
    }
}

impl Default for Horizon {
    /// From 0 (the FMI default start time), stop time unknown.
    fn default() -> Horizon {
        Horizon::starting_at(0.0)
    }
}

/// What the planner needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    /// The beam.
    pub profile: BeamProfile,
    /// Flat output before the move, a function of `t` (evaluated at `t - t0`).
    pub y0: Expr,
    /// Flat output after the move, a function of `t` (evaluated at `t - t0 - T`).
    pub yt: Expr,
    /// Start of the move, s (`|t0| <= MAX_TIME`).
    pub t0: f64,
    /// Duration `T` of the move, s, in `[bump::MIN_DURATION, bump::MAX_DURATION]` = `[1e-3, 1e5]`.
    pub duration: f64,
    /// Gevrey order `s` of the bump, in `[MIN_GEVREY_ORDER, 2)`.
    pub s: f64,
    /// Series terms `N`, `0 ..= MAX_TERMS` (default 10).
    pub n_terms: usize,
    /// Where the plan is used (see the module documentation): `y0` and `yT` are proved defined
    /// and finite on it.
    pub horizon: Horizon,
}

impl PlannerConfig {
    /// The paper's Example 1: its beam, `y0 = 0.3`, `yT = 0`, `t0 = 0`, `T = 3`, `s = 1.5`,
    /// `N = 10`, from `t = 0` with an unknown stop time.
    pub fn paper_example1() -> PlannerConfig {
        PlannerConfig {
            profile: BeamProfile::paper(),
            y0: Expr::parse("0.3", "t").expect("constant"),
            yt: Expr::parse("0", "t").expect("constant"),
            t0: 0.0,
            duration: 3.0,
            s: 1.5,
            n_terms: 10,
            horizon: Horizon::default(),
        }
    }
}

/// Convergence measures of the input series over the move, m/s^2 (see [`Planner::series_tail`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeriesTail {
    /// `max_t |c_N y^(2N+2)(t)|`.
    pub last_kept: f64,
    /// `max_t |c_{N+1} y^(2N+4)(t)|`.
    pub first_omitted: f64,
    /// `max_t sum_{l<=N} |c_l y^(2l+2)(t)|`.
    pub scale: f64,
}

/// The planned input and tip motion at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanSample {
    /// Cart position `f^N(t)`, m.
    pub f: f64,
    /// Cart velocity, m/s.
    pub df: f64,
    /// Cart acceleration, m/s^2.
    pub ddf: f64,
    /// Planned tip position `y1 = w(0, t)`, m.
    pub tip_position: f64,
    /// Planned tip rotation `y2 = w_x(0, t)`, rad.
    pub tip_rotation: f64,
}

/// The planned deflection at one point and time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlannedState {
    /// `w(x, t)`, m.
    pub w: f64,
    /// `w_x(x, t)`, rad.
    pub w_x: f64,
    /// `w_t(x, t)`, m/s.
    pub w_t: f64,
    /// `w_xt(x, t)`, rad/s.
    pub w_xt: f64,
}

/// The planner: generating functions, bump and series coefficients, ready to evaluate.
#[derive(Debug, Clone)]
pub struct Planner {
    config: PlannerConfig,
    gf: GeneratingFunctions,
    bump: GevreyBump,
    horizon: (f64, f64),
    c: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
    factorial: [f64; CAPACITY],
    /// A weighted transition used in place of the Gevrey bump (minimal timing).
    transition: Option<Transition>,
    /// The interpolated outputs of a unit step of the bump, built on first use
    /// ([`Planner::unit_table`]).
    unit_table: OnceLock<Option<Arc<UnitTable>>>,
}

/// `y0 psi + yT (1 - psi)` for constant `y0 = a` and `yT = b` (m) without the intermediate
/// jets: coefficient `k` is `(0 + a psi_k) + (0 + b (1 - psi)_k)`, what the products by the
/// constant jets and their sum form (bitwise), valid where every value is finite (`None`
/// otherwise: the jets' own arithmetic decides there).
fn constant_blend(a: f64, b: f64, psi: &Jet) -> Option<Jet> {
    let finite = a.is_finite() && b.is_finite() && psi.is_finite();
    if !finite {
        return None;
    }
    let mut y = Jet::constant(0.0, psi.order());
    for (k, &p) in psi.coeffs().iter().enumerate() {
        let one_minus = if k == 0 { -p + 1.0 } else { -p };
        y.set_coeff(k, (0.0 + a * p) + (0.0 + b * one_minus));
    }
    Some(y)
}

impl Planner {
    /// Validates the configuration and precomputes everything (`O(N)` generating functions).
    pub fn new(config: &PlannerConfig) -> Result<Planner, PlanError> {
        Self::build(config, None, None)
    }

    /// A planner whose flat output moves with `transition` (duration `transition.duration()`,
    /// which replaces `config.duration`): `y = y0 (1 - Phi) + yT Phi` in place of paper eq. 4.8's
    /// bump, with the same checks as [`Planner::new`].
    pub fn with_transition(
        config: &PlannerConfig,
        transition: Transition,
    ) -> Result<Planner, PlanError> {
        let config = PlannerConfig {
            duration: transition.duration(),
            ..config.clone()
        };
        Self::build(&config, Some(transition), None)
    }

    /// [`Planner::with_transition`] with the generating functions already built for
    /// `config.profile` and `config.n_terms + 1` terms (a re-plan of the same beam; the caller
    /// guarantees the match).
    pub(crate) fn with_transition_and_functions(
        config: &PlannerConfig,
        transition: Transition,
        gf: GeneratingFunctions,
    ) -> Result<Planner, PlanError> {
        let config = PlannerConfig {
            duration: transition.duration(),
            ..config.clone()
        };
        Self::build(&config, Some(transition), Some(gf))
    }

    fn build(
        config: &PlannerConfig,
        transition: Option<Transition>,
        gf: Option<GeneratingFunctions>,
    ) -> Result<Planner, PlanError> {
        if config.n_terms > MAX_TERMS {
            return Err(PlanError::BadTermCount {
                n_terms: config.n_terms,
                max: MAX_TERMS,
            });
        }
        if !(config.t0.is_finite() && config.t0.abs() <= MAX_TIME) {
            return Err(PlanError::BadStartTime {
                t0: config.t0,
                max: MAX_TIME,
            });
        }
        let bump = GevreyBump::new(config.s, config.duration)?;
        let start = config.horizon.start;
        let stop = config.horizon.stop_time(config.t0, config.duration);
        let within = |t: f64| t.is_finite() && t.abs() <= MAX_TIME;
        if !(within(start) && within(stop) && start <= stop) {
            return Err(PlanError::BadHorizon {
                start,
                stop,
                max: MAX_TIME,
            });
        }
        // One term more than used: the first omitted term of the series is checked.
        let gf = match gf {
            Some(gf) => gf,
            None => GeneratingFunctions::new(&config.profile, config.n_terms + 1)?,
        };
        let mut factorial = [1.0; CAPACITY];
        for k in 1..CAPACITY {
            factorial[k] = factorial[k - 1] * k as f64;
        }
        let planner = Planner {
            c: gf.input_coefficients().to_vec(),
            a: gf.l1_coefficients(),
            b: gf.l2_coefficients(),
            config: config.clone(),
            gf,
            bump,
            horizon: (start, stop),
            factorial,
            transition,
            unit_table: OnceLock::new(),
        };
        planner.check_trajectories()?;
        let tail = planner.series_tail();
        // Written so that a NaN or infinite figure (derivatives beyond the f64 range for a very
        // short move) refuses the plan too.
        let converged = tail.first_omitted <= tail.last_kept
            && tail.first_omitted <= SERIES_TOLERANCE * tail.scale
            && tail.scale.is_finite();
        if !converged {
            return Err(PlanError::SeriesDiverges {
                n_terms: config.n_terms,
                duration: config.duration,
                s: config.s,
                last_kept: tail.last_kept,
                first_omitted: tail.first_omitted,
                scale: tail.scale,
            });
        }
        Ok(planner)
    }

    /// How far the acceleration series `f^N'' = sum_{l<=N} c_l y^(2l+2)` has converged: the
    /// largest magnitudes over the move (at [`SERIES_CHECK_POINTS`] points of `[t0, t0 + T]`) of
    /// its last kept term, of the first omitted term and of the sum of all kept terms' moduli.
    /// [`Planner::new`] refuses a plan whose terms still grow at `N`, or whose first omitted term
    /// exceeds [`SERIES_TOLERANCE`] of the scale (the Gevrey series converges for every `T` and
    /// `s`, but for a short `T` or an `s` near 1 only after many more terms than `N`).
    pub fn series_tail(&self) -> SeriesTail {
        self.tail_of(|t, order| self.flat_output_jet(t, order))
    }

    /// [`Self::series_tail`] of a unit step of the flat output with this planner's bump,
    /// `y(t) = 1 - psi(t - t0)` (the shape of a run-time command with fixed timing, see
    /// [`crate::chain`]); the measure is linear in the amplitude, so the ratio holds for every
    /// step of that shape.
    pub fn unit_step_tail(&self) -> SeriesTail {
        self.tail_of(|t, order| -self.bump.jet(t - self.config.t0, order) + 1.0)
    }

    /// The measures of [`Self::series_tail`] for the flat output whose jet `y(t, order)` gives.
    fn tail_of(&self, y_of: impl Fn(f64, usize) -> Jet) -> SeriesTail {
        let n = self.config.n_terms;
        let mut tail = SeriesTail {
            last_kept: 0.0,
            first_omitted: 0.0,
            scale: 0.0,
        };
        // Uniform points over the move, and as many in the bump's transition around `T/2`,
        // whose half width is ~ `T sigma` with `sigma = 1 / sqrt(8 p 4^p)`, `p = 1/(s-1)`
        // (narrow for `s` near 1, where the move is nearly a jump at `t0 + T/2`).
        let big_t = self.config.duration;
        let p = 1.0 / (self.config.s - 1.0);
        let half_width = (12.0 / (8.0 * p * 4f64.powf(p)).sqrt()).min(0.5);
        let m = (SERIES_CHECK_POINTS - 1) as f64;
        let uniform = (0..SERIES_CHECK_POINTS).map(|i| big_t * i as f64 / m);
        let centre = (0..SERIES_CHECK_POINTS)
            .map(|i| big_t * (0.5 + half_width * (2.0 * i as f64 / m - 1.0)));
        for tau in uniform.chain(centre) {
            let y = y_of(self.config.t0 + tau, self.jet_order(4));
            let term = |l: usize| (self.c[l] * self.d(&y, 2 * l + 2)).abs();
            tail.last_kept = tail.last_kept.max(term(n));
            tail.first_omitted = tail.first_omitted.max(term(n + 1));
            tail.scale = tail.scale.max((0..=n).map(term).sum());
        }
        tail
    }

    /// The checks of the module documentation: jets finite at sample points of the move and of
    /// the stretches of the horizon before and after it, then the interval proofs.
    fn check_trajectories(&self) -> Result<(), PlanError> {
        let order = self.jet_order(2);
        let big_t = self.config.duration;
        let (y0_from, yt_to) = self.trajectory_spans();
        let m = (TRAJECTORY_CHECK_POINTS - 1) as f64;
        let on_move = (0..TRAJECTORY_CHECK_POINTS).map(|i| {
            let tau = big_t * i as f64 / m;
            (tau, tau - big_t)
        });
        let outside = (1..TRAJECTORY_CHECK_POINTS).map(|i| {
            let f = i as f64 / m;
            (y0_from * f, yt_to * f)
        });
        let trajectories = [
            (PlanInput::Y0, &self.config.y0),
            (PlanInput::YT, &self.config.yt),
        ];
        for (t_y0, t_yt) in on_move.chain(outside) {
            for ((what, e), t) in trajectories.into_iter().zip([t_y0, t_yt]) {
                if !e.eval_jet(&Jet::variable(t, order)).is_finite() {
                    return Err(PlanError::BadTrajectory {
                        what,
                        t,
                        source_text: e.source().to_string(),
                    });
                }
            }
        }
        for ((what, e), (lo, hi)) in trajectories
            .into_iter()
            .zip([(y0_from, big_t), (-big_t, yt_to)])
        {
            prove(e, Claim::DefinedAndFinite, lo, hi).map_err(|r| {
                let source_text = e.source().to_string();
                if r.counterexample {
                    PlanError::BadTrajectory {
                        what,
                        t: r.x,
                        source_text,
                    }
                } else {
                    PlanError::TrajectoryNotProved {
                        what,
                        lo: r.lo,
                        hi: r.hi,
                        t: r.x,
                        value: r.value,
                        source_text,
                    }
                }
            })?;
        }
        Ok(())
    }

    /// In the trajectories' own time: `y0` is used on `[y0_from, T]`, `yT` on `[-T, yt_to]`.
    fn trajectory_spans(&self) -> (f64, f64) {
        let (start, stop) = self.horizon;
        let (t0, big_t) = (self.config.t0, self.config.duration);
        ((start - t0).min(0.0), (stop - t0 - big_t).max(0.0))
    }

    /// The horizon `[start, stop]` the trajectories were checked on, s (the stop time resolved
    /// as in [`Horizon::stop_time`]).
    pub fn horizon(&self) -> (f64, f64) {
        self.horizon
    }

    fn jet_order(&self, extra: usize) -> usize {
        (2 * self.config.n_terms + extra).min(MAX_ORDER)
    }

    /// The configuration.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// The generating functions (`k <= N`).
    pub fn generating_functions(&self) -> &GeneratingFunctions {
        &self.gf
    }

    /// The bump `psi`.
    pub fn bump(&self) -> &GevreyBump {
        &self.bump
    }

    /// The weighted transition that replaces the bump, if any.
    pub fn transition(&self) -> Option<&Transition> {
        self.transition.as_ref()
    }

    /// `c_0 ..= c_N` of `f^N = sum c_l y^(2l)`.
    pub fn input_coefficients(&self) -> &[f64] {
        &self.c[..=self.config.n_terms]
    }

    /// `g_{k,x}(L)`, `k <= N` (operator `L1`).
    pub fn l1_coefficients(&self) -> &[f64] {
        &self.a[..=self.config.n_terms]
    }

    /// `h_{k,x}(L)`, `k <= N` (operator `L2`).
    pub fn l2_coefficients(&self) -> &[f64] {
        &self.b[..=self.config.n_terms]
    }

    /// Highest derivative of `f^N` that [`Self::input_derivatives`] provides: `MAX_ORDER - 2N`.
    pub fn max_derivative_order(&self) -> usize {
        MAX_ORDER - 2 * self.config.n_terms
    }

    /// The jet of the flat output `y` at any real `t` (see the module documentation).
    pub fn flat_output_jet(&self, t: f64, order: usize) -> Jet {
        let tau = t - self.config.t0;
        let big_t = self.config.duration;
        if tau <= 0.0 {
            return self.config.y0.eval_jet(&Jet::variable(tau, order));
        }
        if tau >= big_t {
            return self.config.yt.eval_jet(&Jet::variable(tau - big_t, order));
        }
        let psi = match &self.transition {
            Some(tr) => tr.complement_jet(tau, order),
            None => self.bump.jet(tau, order),
        };
        if let (Some(a), Some(b)) = (self.config.y0.as_constant(), self.config.yt.as_constant()) {
            if let Some(y) = constant_blend(a, b, &psi) {
                return y;
            }
        }
        let y0 = self.config.y0.eval_jet(&Jet::variable(tau, order));
        let yt = self.config.yt.eval_jet(&Jet::variable(tau - big_t, order));
        let one_minus = -psi + 1.0;
        y0 * psi + yt * one_minus
    }

    /// The flat output at `t` (m) where [`Self::flat_output_jet`] is a constant jet: `y0`'s
    /// value up to `t0` when `y0` is a constant, `yT`'s from `t0 + T` when `yT` is (`None`
    /// elsewhere).
    pub fn constant_flat_output(&self, t: f64) -> Option<f64> {
        let tau = t - self.config.t0;
        if tau <= 0.0 {
            self.config.y0.as_constant()
        } else if tau >= self.config.duration {
            self.config.yt.as_constant()
        } else {
            None
        }
    }

    #[inline]
    fn d(&self, y: &Jet, k: usize) -> f64 {
        y.coeff(k) * self.factorial[k]
    }

    /// `f, f', f''`, the planned tip position and rotation at any real `t`.
    pub fn sample(&self, t: f64) -> PlanSample {
        let y = self.flat_output_jet(t, self.jet_order(2));
        let mut s = PlanSample {
            f: 0.0,
            df: 0.0,
            ddf: 0.0,
            tip_position: 0.0,
            tip_rotation: 0.0,
        };
        for l in 0..=self.config.n_terms {
            let (y0, y1, y2) = (
                self.d(&y, 2 * l),
                self.d(&y, 2 * l + 1),
                self.d(&y, 2 * l + 2),
            );
            s.f += self.c[l] * y0;
            s.df += self.c[l] * y1;
            s.ddf += self.c[l] * y2;
            s.tip_position += self.b[l] * y0;
            s.tip_rotation -= self.a[l] * y0;
        }
        s
    }

    /// `f, f', f'', ...` into `out` (up to `out.len() - 1`); returns how many entries are valid:
    /// `min(out.len(), max_derivative_order() + 1)`; entries above are set to 0. No allocation.
    pub fn input_derivatives(&self, t: f64, out: &mut [f64]) -> usize {
        self.input_derivatives_and_tip(t, out).0
    }

    /// [`Self::input_derivatives`] and the planned tip position and rotation `[y1, y2]` at `t`.
    ///
    /// During the move of a plan with constant `y0`, `yT` and the Gevrey bump (no weighted
    /// transition), for at most [`TABLE_DERIVATIVES`] derivatives, from the interpolated unit
    /// step ([`Self::unit_table`], built on the first such call, about 0.5 ms for the paper's
    /// beam): `y0 R + (yT - y0) U(t - t0)`, within [`crate::unit_table::ACCURACY`] of each
    /// quantity's maximum over the move, or the exact jets' own rounding noise where that is
    /// larger (not bitwise the exact path's). Everywhere else, and when no table converges,
    /// [`Self::input_derivatives_and_tip_exact`].
    pub fn input_derivatives_and_tip(&self, t: f64, out: &mut [f64]) -> (usize, [f64; 2]) {
        match self.tabled_outputs(t, out) {
            Some(r) => r,
            None => self.input_derivatives_and_tip_exact(t, out),
        }
    }

    /// [`Self::input_derivatives`] and, from the same jet of `y`, the planned tip position and
    /// rotation `[y1, y2]` at `t` (one jet evaluation instead of two with [`Self::sample`]),
    /// always from the exact jets.
    pub fn input_derivatives_and_tip_exact(&self, t: f64, out: &mut [f64]) -> (usize, [f64; 2]) {
        let y = self.flat_output_jet(t, self.output_jet_order(out.len()));
        self.outputs_from_flat_jet(&y, out)
    }

    /// The interpolated outputs of a unit step `1 - psi` of this planner's bump
    /// ([`crate::unit_table`]), built on the first call (about 0.5 ms for the paper's beam);
    /// `None` for a planner with a weighted transition, or when the interpolant does not
    /// converge.
    pub fn unit_table(&self) -> Option<&UnitTable> {
        if self.transition.is_some() {
            return None;
        }
        self.unit_table
            .get_or_init(|| UnitTable::new(self).map(Arc::new))
            .as_deref()
    }

    /// The outputs from the unit table where [`Self::input_derivatives_and_tip`] uses it.
    fn tabled_outputs(&self, t: f64, out: &mut [f64]) -> Option<(usize, [f64; 2])> {
        let tau = t - self.config.t0;
        let inside = tau > 0.0 && tau < self.config.duration;
        if !inside || out.len() > TABLE_DERIVATIVES || self.transition.is_some() {
            return None;
        }
        let a = self.config.y0.as_constant()?;
        let b = self.config.yt.as_constant()?;
        if !(a.is_finite() && b.is_finite()) {
            return None;
        }
        let table = self.unit_table()?;
        let u = table.eval(tau);
        let rest = table.rest();
        let amplitude = b - a;
        for ((o, r), v) in out.iter_mut().zip(rest).zip(&u) {
            *o = a * r + amplitude * v;
        }
        let tip =
            [TABLE_DERIVATIVES, TABLE_DERIVATIVES + 1].map(|q| a * rest[q] + amplitude * u[q]);
        Some((out.len(), tip))
    }

    /// The order of the flat output's jet [`Self::outputs_from_flat_jet`] needs for `len`
    /// derivatives of `f` (`f, ..., f^(len - 1)`) and the tip values.
    pub fn output_jet_order(&self, len: usize) -> usize {
        let valid = len.min(self.max_derivative_order() + 1);
        2 * self.config.n_terms + valid.saturating_sub(1).max(2)
    }

    /// [`Self::input_derivatives_and_tip`] from a given jet of the flat output `y` at one time
    /// (of order [`Self::output_jet_order`]`(out.len())`): the series `f^(n) = sum_{l<=N} c_l
    /// y^(2l+n)` and the tip `[y1, y2]` (the planned cart motion and tip are linear in `y`).
    pub fn outputs_from_flat_jet(&self, y: &Jet, out: &mut [f64]) -> (usize, [f64; 2]) {
        let valid = out.len().min(self.max_derivative_order() + 1);
        for (n, o) in out.iter_mut().enumerate() {
            *o = if n < valid {
                (0..=self.config.n_terms)
                    .map(|l| self.c[l] * self.d(y, 2 * l + n))
                    .sum()
            } else {
                0.0
            };
        }
        let mut tip = [0.0; 2];
        for l in 0..=self.config.n_terms {
            let y2l = self.d(y, 2 * l);
            tip[0] += self.b[l] * y2l;
            tip[1] -= self.a[l] * y2l;
        }
        (valid, tip)
    }

    /// `d_l^{(nx)}(x)` for `l <= N`, `nx <= 3`.
    fn shape_coefficients(&self, x: f64, out: &mut [[f64; 4]; MAX_TERMS + 1]) {
        let n = self.config.n_terms;
        let mut g = [[0.0; 4]; MAX_TERMS + 1];
        let mut h = [[0.0; 4]; MAX_TERMS + 1];
        for k in 0..=n {
            g[k] = self.gf.g(k, x);
            h[k] = self.gf.h(k, x);
        }
        for (l, d) in out.iter_mut().enumerate().take(n + 1) {
            *d = [0.0; 4];
            for k in 0..=l {
                let j = l - k;
                for (i, di) in d.iter_mut().enumerate() {
                    *di += g[k][i] * self.b[j] - h[k][i] * self.a[j];
                }
            }
        }
    }

    /// `d^(nx + nt) w^N / dx^nx dt^nt` at `x` in `[0, L]` (clamped) and any real `t`, for
    /// `nx <= 3` and `2N + nt <= MAX_ORDER` (0 otherwise).
    pub fn field(&self, x: f64, t: f64, nx: usize, nt: usize) -> f64 {
        if nx > 3 || 2 * self.config.n_terms + nt > MAX_ORDER {
            return 0.0;
        }
        let mut d = [[0.0; 4]; MAX_TERMS + 1];
        self.shape_coefficients(x, &mut d);
        let y = self.flat_output_jet(t, 2 * self.config.n_terms + nt);
        (0..=self.config.n_terms)
            .map(|l| d[l][nx] * self.d(&y, 2 * l + nt))
            .sum()
    }

    /// The planned `w, w_x, w_t, w_xt` at `x` in `[0, L]` (clamped) and any real `t`.
    pub fn state(&self, x: f64, t: f64) -> PlannedState {
        let mut d = [[0.0; 4]; MAX_TERMS + 1];
        self.shape_coefficients(x, &mut d);
        let y = self.flat_output_jet(t, self.jet_order(1));
        let mut s = PlannedState {
            w: 0.0,
            w_x: 0.0,
            w_t: 0.0,
            w_xt: 0.0,
        };
        for (l, dl) in d.iter().enumerate().take(self.config.n_terms + 1) {
            let (y0, y1) = (self.d(&y, 2 * l), self.d(&y, 2 * l + 1));
            s.w += dl[0] * y0;
            s.w_x += dl[1] * y0;
            s.w_t += dl[0] * y1;
            s.w_xt += dl[1] * y1;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shareable<T: Clone + Send + Sync + std::fmt::Debug>() {}

    #[test]
    fn planner_and_inputs_are_shareable_across_threads() {
        shareable::<Planner>();
        shareable::<PlannerConfig>();
        shareable::<Expr>();
        shareable::<GeneratingFunctions>();
        shareable::<GevreyBump>();
    }
}
