//! Run-time commands: a chain of moves on top of the planned move of a [`Planner`].
//!
//! The planned cart motion `f^N = sum_{l<=N} c_l y^(2l)` (paper eq. 4.3 with the coefficients
//! of Sec. 4) and the planned tip motion are linear in the flat output `y`. A new move to
//! `target` that starts at `t1` from the running plan `y_old` is therefore
//!
//! ```text
//! y_new(t) = y_old(t) + (target - y_old(end)) Phi(t - t1),   Phi = 1 - psi
//! ```
//!
//! with `psi` the Gevrey bump of the planner (paper eq. 4.6-4.7, order `s`, duration `T`) and
//! `y_old(end)` the value the old plan comes to rest at. Every derivative of `Phi` vanishes at
//! `0` and at `T`, so the planned motion and all its derivatives stay continuous at `t1`, and
//! once every move has ended the flat output is the constant `target`: the beam is at rest
//! there (the planned deflection `w^N = sum d_l(x) y^(2l)` is the rigid `target`). The
//! generating functions and series coefficients are the planner's, computed once; a command
//! only appends a step `(t1, A)`, `A = target - y_old(end)`.
//!
//! A step that has ended (`t >= t1 + T`) contributes the constant `A` from then on: it is
//! folded into a sum, so the memory holds only the steps still running (at most
//! [`MAX_STEPS`]) however many commands arrive. Evaluations are valid at times not before the
//! chain's clock ([`ChainState::time`], the latest command or fold).
//!
//! Requirements: a constant `planner.yT` (a plan that never comes to rest has no
//! `y_old(end)`), and either fixed timing (every step the planner's Gevrey bump, whose series
//! must converge for the step's shape: [`Planner::unit_step_tail`], the same test as
//! [`Planner::new`]'s) or minimal timing ([`MoveChain::with_minimal_commands`]).
//!
//! With minimal timing each command's step is the shortest within the drive limits with the
//! running motion taken into account: `A Phi((t - t1) / T1)` with its own duration `T1` and
//! weighted transition `Phi` ([`crate::shape`]), found by [`TimeOptimizer::minimal_move`] with
//! the chain's motion as it stands at `t1` as the base ([`Base::Motion`]: every earlier step
//! and the planner's own move). The limits then hold for the sum of every move that overlaps:
//! the base is fixed when a command arrives (the commands come in order of time, and a later
//! command only adds to the motion after its own start, where its program includes the sum).
//! The weights and duration are the step's plain data (an FMU state carries them; a restore
//! continues bitwise without a new search).

use crate::bump::MAX_DURATION;
use crate::error::PlanError;
use crate::jet::Jet;
use crate::limits::{DriveLimits, Limit, LimitError, Peak, Peaks};
use crate::mintime::{Base, MoveRequest, TimeOptimizer, LIMIT_TOLERANCE};
use crate::motion_table::MotionTable;
use crate::plan::{PlanSample, Planner, MAX_TIME, SERIES_TOLERANCE};
use crate::shape::{transition_jet_in_time, TransitionBasis};
use crate::shaper::{Shaper, MAX_DERIVATIVES};
use crate::timing::{peaks_of, CartInput, NORMALIZATION_TOLERANCE, PEAK_SAMPLES};
use std::sync::{Arc, Mutex, OnceLock};

/// Most steps a chain holds at once (running or appended ahead of time): commands faster than
/// `T / MAX_STEPS` apart are refused beyond it. Each running step costs one jet of the bump
/// per evaluation.
pub const MAX_STEPS: usize = 256;

/// One appended move: the flat output gains `amplitude * Phi((t - start) / duration)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// Start `t1`, s.
    pub start: f64,
    /// Amplitude `A` of the flat output: the commanded target minus the rest value of the plan
    /// before the command, m.
    pub amplitude: f64,
    /// Duration `T1` of the step, s: the planner's `T` for the Gevrey bump; with minimal
    /// timing the optimizer's (0 for a command to the target the plan already rests at).
    pub duration: f64,
    /// The weights `a_j` of the step's transition on the chain's basis (minimal timing, `J`
    /// values); empty for the planner's Gevrey bump `Phi = 1 - psi`.
    pub weights: Vec<f64>,
}

impl Step {
    /// A step of the planner's Gevrey bump (fixed timing).
    pub fn bump(start: f64, amplitude: f64, duration: f64) -> Step {
        Step {
            start,
            amplitude,
            duration,
            weights: Vec::new(),
        }
    }

    /// When the step ends, s.
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }
}

/// The chain as plain data (what an FMU state carries).
#[derive(Debug, Clone, PartialEq)]
pub struct ChainState {
    /// The chain's clock: the latest time a step was appended or the chain folded at, s.
    pub time: f64,
    /// Sum of the amplitudes of the folded (ended) steps, m.
    pub folded: f64,
    /// Number of folded steps.
    pub folded_count: u64,
    /// Duration of the latest folded step, s (0 before any was folded).
    pub folded_duration: f64,
    /// Steps not folded yet, by nondecreasing start (at most [`MAX_STEPS`]).
    pub steps: Vec<Step>,
}

impl ChainState {
    /// No command yet, clock at `time` (s).
    pub fn new(time: f64) -> ChainState {
        ChainState {
            time,
            folded: 0.0,
            folded_count: 0,
            folded_duration: 0.0,
            steps: Vec::with_capacity(MAX_STEPS),
        }
    }
}

/// Where the moves stand at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoveStatus {
    /// A move is running (the planner's own move or a command's).
    pub active: bool,
    /// The rest value the moves started so far lead to, m.
    pub target: f64,
    /// Moves started so far: the planner's own move (unless it is a null move, constant `y0`
    /// equal to constant `yT`) once `t >= t0`, and every command with `t1 <= t`.
    pub count: u64,
    /// Time until the last running move ends, s (0 when none runs).
    pub remaining: f64,
    /// Duration of the latest move started (the planner's own before any command), s: with
    /// fixed timing `planner.T` (plus an input shaper's length) for every move.
    pub duration: f64,
}

/// Why a command or a chain state is refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChainError {
    /// A command's target or time is not finite, or the time is beyond `MAX_TIME`.
    #[error("{what} must be finite (time at most {MAX_TIME} s in magnitude), got {value}")]
    NotFinite {
        /// `target` or `time`.
        what: &'static str,
        /// The value.
        value: f64,
    },
    /// A command before an earlier one or before the chain's clock.
    #[error("a command at t = {time} s comes before the chain's time {last} s")]
    OutOfOrder {
        /// The command's time, s.
        time: f64,
        /// The latest command or fold, s.
        last: f64,
    },
    /// The planner's `yT` is not constant: its plan never comes to rest.
    #[error("planner.yT = {source_text:?} is not constant: the plan never comes to rest, so a new move cannot end at rest")]
    NotAtRest {
        /// The expression.
        source_text: String,
    },
    /// The planner moves with a weighted transition (minimal timing) but the chain was not
    /// given the limits its commands' moves are planned for
    /// ([`MoveChain::with_minimal_commands`]).
    #[error("the planner uses a minimal-time transition but the chain has no limits to plan the commands' minimal moves for")]
    MinimalTiming,
    /// The minimal move of a command could not be planned.
    #[error("the minimal move of the command at t = {time} s could not be planned: {error}")]
    Minimal {
        /// The command's time, s.
        time: f64,
        /// Why.
        error: LimitError,
    },
    /// The series does not converge for a step of the planner's shape.
    #[error("{0}")]
    SeriesDiverges(PlanError),
    /// More than [`MAX_STEPS`] steps would be held.
    #[error("at t = {time} s already {held} moves are running or scheduled, at most {max} are supported (commands closer than planner.T / {max})")]
    TooManySteps {
        /// The command's time, s.
        time: f64,
        /// Steps held.
        held: usize,
        /// [`MAX_STEPS`].
        max: usize,
    },
    /// A chain state that this chain would not have produced.
    #[error("chain state: {0}")]
    BadState(String),
}

/// A limit that the combined planned motion of a command and the moves running with it
/// exceeds ([`MoveChain::command_exceeds`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CombinedExceeded {
    /// Which limit.
    pub limit: Limit,
    /// Its value, in the limit's unit.
    pub allowed: f64,
    /// The planned peak (`|f^(k)|` for a rate, the position for the travel) and where.
    pub peak: Peak,
}

impl std::fmt::Display for CombinedExceeded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let what = match self.limit {
            Limit::PositionMin => "below the travel minimum",
            Limit::PositionMax => "above the travel maximum",
            _ => "above the limit",
        };
        write!(
            f,
            "planned {} peak {:.6e} {} at t = {:.6} s is {what} {:.6e} {}",
            self.limit,
            self.peak.value,
            self.limit.unit(),
            self.peak.time,
            self.allowed,
            self.limit.unit()
        )
    }
}

/// The position of a chain to undo commands to (see [`MoveChain::checkpoint`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checkpoint {
    steps: usize,
    time: f64,
    folded_count: u64,
}

/// What the minimal moves of commands are planned with.
#[derive(Debug, Clone)]
struct MinimalCommands {
    /// The optimizer: its derivative grid and generating functions are built on the first
    /// command and reused. Shared by the chain's clones (an FMU state): it holds only caches,
    /// its results do not depend on them.
    optimizer: Arc<Mutex<TimeOptimizer>>,
    /// The optimizer's basis (the steps' weights are on it).
    basis: Arc<TransitionBasis>,
    /// The limits every command's move respects, together with the moves overlapping it.
    limits: DriveLimits,
    /// What the limits hold for: the planner's series, or the flat output itself.
    input: CartInput,
}

/// A planner with the steps of run-time commands (see the module documentation).
#[derive(Debug, Clone)]
pub struct MoveChain {
    planner: Planner,
    /// The value `planner.yT` comes to rest at, m (`None`: not constant).
    rest: Option<f64>,
    /// The planner's own move is constant-to-constant with equal values (not a move).
    null_base: bool,
    /// The series test of a step of the planner's shape, once run.
    series: OnceLock<Result<(), ChainError>>,
    /// An input shaper: the cart follows the shaped flat output `sum_i A_i y(t - t_i)` instead
    /// of the planner's series (`None`: the flatness-based input `f^N`).
    shaper: Option<Shaper>,
    /// Peaks of `|f'|, |f''|, |f'''|` of a unit step (amplitude 1 m), once measured.
    unit_rates: OnceLock<[f64; 3]>,
    /// With minimal timing: the optimizer and limits each command's move is planned with.
    minimal: Option<MinimalCommands>,
    state: ChainState,
}

impl MoveChain {
    /// A chain with no command on top of `planner`, clock at the start of its horizon.
    pub fn new(planner: Planner) -> MoveChain {
        let cfg = planner.config();
        let rest = cfg.yt.as_constant();
        let null_base = matches!((cfg.y0.as_constant(), rest), (Some(a), Some(b)) if a == b);
        let state = ChainState::new(planner.horizon().0);
        MoveChain {
            planner,
            rest,
            null_base,
            series: OnceLock::new(),
            shaper: None,
            unit_rates: OnceLock::new(),
            minimal: None,
            state,
        }
    }

    /// The chain whose commands move in minimal time within `limits` (for `input`: the
    /// planner's series, or the flat output for rigid and shaped inputs), each step found by
    /// `optimizer`'s [`TimeOptimizer::minimal_move`] on the chain's running motion (see the
    /// module documentation). The planner may be a minimal move itself or any plan at rest at
    /// a constant `yT`.
    pub fn with_minimal_commands(
        mut self,
        limits: DriveLimits,
        input: CartInput,
        optimizer: TimeOptimizer,
    ) -> Result<MoveChain, LimitError> {
        limits.validate()?;
        if !limits.any_rate() {
            return Err(LimitError::Unbounded);
        }
        let basis = Arc::clone(optimizer.basis());
        self.minimal = Some(MinimalCommands {
            optimizer: Arc::new(Mutex::new(optimizer)),
            basis,
            limits,
            input,
        });
        Ok(self)
    }

    /// Whether the commands move in minimal time ([`Self::with_minimal_commands`]).
    pub fn minimal_commands(&self) -> bool {
        self.minimal.is_some()
    }

    /// The chain whose cart motion is the flat output shaped by `shaper`,
    /// `f(t) = sum_i A_i y(t - t_i)` (the rigid move for [`Shaper::identity`]), instead of the
    /// planner's series. The planned tip is then the rigid beam's: position `f`, rotation 0.
    /// Each move lasts the shaper's length longer ([`Self::move_duration`]).
    pub fn with_shaper(mut self, shaper: Shaper) -> MoveChain {
        self.shaper = Some(shaper);
        self
    }

    /// The input shaper, if the cart follows a shaped flat output.
    pub fn shaper(&self) -> Option<&Shaper> {
        self.shaper.as_ref()
    }

    /// How much later than its flat output step a move ends, s: the shaper's length (0 for
    /// the flatness-based input).
    fn lag(&self) -> f64 {
        self.shaper.as_ref().map_or(0.0, Shaper::duration)
    }

    /// Duration of the planner's own move of the cart, s: its `T` plus the shaper's length
    /// (with fixed timing, every move's).
    pub fn move_duration(&self) -> f64 {
        self.step_duration() + self.lag()
    }

    /// When the cart motion of `step` has ended, s: its end plus the shaper's length.
    fn ends_by(&self, s: &Step, t: f64) -> bool {
        t - s.start >= s.duration + self.lag()
    }

    /// The series test of a step of the planner's shape ([`Planner::unit_step_tail`], about
    /// 0.5 ms: run once, when first needed).
    fn series_check(&self) -> Result<(), ChainError> {
        let cfg = self.planner.config();
        let tail = self.planner.unit_step_tail();
        let converged = tail.first_omitted <= tail.last_kept
            && tail.first_omitted <= SERIES_TOLERANCE * tail.scale
            && tail.scale.is_finite();
        if converged {
            return Ok(());
        }
        Err(ChainError::SeriesDiverges(PlanError::SeriesDiverges {
            n_terms: cfg.n_terms,
            duration: cfg.duration,
            s: cfg.s,
            last_kept: tail.last_kept,
            first_omitted: tail.first_omitted,
            scale: tail.scale,
        }))
    }

    /// The planner underneath.
    pub fn planner(&self) -> &Planner {
        &self.planner
    }

    /// The chain as plain data.
    pub fn state(&self) -> &ChainState {
        &self.state
    }

    /// Whether commands are possible on this planner (and why not).
    pub fn commands_allowed(&self) -> Result<(), ChainError> {
        if self.minimal.is_none() && self.planner.transition().is_some() {
            return Err(ChainError::MinimalTiming);
        }
        if self.rest.is_none() {
            return Err(ChainError::NotAtRest {
                source_text: self.planner.config().yt.source().to_string(),
            });
        }
        if self.minimal.is_some() {
            // Each minimal move is checked by its search (the first omitted term against the
            // limits, the move lengthened until it is small).
            return Ok(());
        }
        self.series.get_or_init(|| self.series_check()).clone()
    }

    /// Duration of the planner's move and of every step with fixed timing, s (the planner's
    /// `T`).
    pub fn step_duration(&self) -> f64 {
        self.planner.config().duration
    }

    /// Whether no command was ever given: every evaluation is then exactly the planner's.
    pub fn is_plain(&self) -> bool {
        self.state.folded_count == 0 && self.state.steps.is_empty()
    }

    /// Replace the state by `state` (an FMU state restore) after checking that this chain
    /// could have produced it: finite values, steps sorted, not more than [`MAX_STEPS`], steps
    /// only where commands are allowed.
    pub fn restore(&mut self, state: ChainState) -> Result<(), ChainError> {
        let bad = |m: String| Err(ChainError::BadState(m));
        if !(state.time.is_finite()
            && state.folded.is_finite()
            && state.folded_duration.is_finite()
            && state.folded_duration >= 0.0)
        {
            return bad(format!(
                "time {} s, folded amplitude {} m, duration of the latest folded move {} s",
                state.time, state.folded, state.folded_duration
            ));
        }
        if state.steps.len() > MAX_STEPS {
            return bad(format!("{} steps, at most {MAX_STEPS}", state.steps.len()));
        }
        if state.folded_count > 0 || !state.steps.is_empty() {
            self.commands_allowed()?;
        }
        if state.folded_count == 0 && (state.folded != 0.0 || state.folded_duration != 0.0) {
            return bad("a folded amplitude or duration without folded steps".into());
        }
        // The latest folded move's duration (0 only for a minimal chain's null step).
        if state.folded_count > 0 && (self.minimal.is_none() || state.folded_duration != 0.0) {
            self.check_duration(state.time, state.folded_duration)
                .map_err(ChainError::BadState)?;
        }
        let mut last = f64::NEG_INFINITY;
        for s in &state.steps {
            if !(s.start.is_finite() && s.amplitude.is_finite() && s.start >= last) {
                return bad(format!(
                    "step at {} s, amplitude {} m (after one at {last} s)",
                    s.start, s.amplitude
                ));
            }
            self.check_shape(s).map_err(ChainError::BadState)?;
            last = s.start;
        }
        let mut steps = Vec::with_capacity(MAX_STEPS);
        steps.extend_from_slice(&state.steps);
        self.state = ChainState { steps, ..state };
        Ok(())
    }

    /// Whether a restored move's duration (s; the move at `start`, s) is one of this chain's:
    /// the planner's `T` (bitwise) with fixed timing, finite in `(0, MAX_DURATION]` with
    /// minimal timing.
    fn check_duration(&self, start: f64, duration: f64) -> Result<(), String> {
        let ok = match self.minimal {
            None => duration.to_bits() == self.step_duration().to_bits(),
            Some(_) => duration.is_finite() && duration > 0.0 && duration <= MAX_DURATION,
        };
        if ok {
            return Ok(());
        }
        Err(format!(
            "move at {start} s: duration {duration} s (planner.T = {} s)",
            self.step_duration()
        ))
    }

    /// Whether a restored step's shape is one this chain gives its commands: the planner's
    /// `T` (bitwise) and no weights with fixed timing; with minimal timing a finite duration in
    /// `(0, MAX_DURATION]` (0 only for a null step of amplitude 0) and `J` finite weights that
    /// meet the normalization `sum_j a_j Phi_j(1) = 1` to [`NORMALIZATION_TOLERANCE`]. (The
    /// limits are not measured again: that would take [`PEAK_SAMPLES`] evaluations of the
    /// chain per step.)
    fn check_shape(&self, s: &Step) -> Result<(), String> {
        let at = format!("step at {} s", s.start);
        let Some(m) = &self.minimal else {
            self.check_duration(s.start, s.duration)?;
            if s.weights.is_empty() {
                return Ok(());
            }
            return Err(format!(
                "{at}: {} weights, fixed timing has the Gevrey bump",
                s.weights.len()
            ));
        };
        if s.duration == 0.0 && s.amplitude == 0.0 && s.weights.is_empty() {
            return Ok(());
        }
        self.check_duration(s.start, s.duration)?;
        if s.weights.len() != m.basis.len() || s.weights.iter().any(|w| !w.is_finite()) {
            return Err(format!(
                "{at}: {} weights, the basis has {} (finite)",
                s.weights.len(),
                m.basis.len()
            ));
        }
        let norm: f64 = s
            .weights
            .iter()
            .zip(m.basis.normalization())
            .map(|(a, p)| a * p)
            .sum();
        if (norm - 1.0).abs().is_nan() || (norm - 1.0).abs() > NORMALIZATION_TOLERANCE {
            return Err(format!("{at}: normalization sum a_j Phi_j(1) = {norm}"));
        }
        Ok(())
    }

    /// The value the plan comes to rest at once every step has ended, m (`planner.yT`'s value
    /// at the end of the planner's move when it is not constant).
    pub fn final_target(&self) -> f64 {
        self.target_of(self.state.steps.len())
    }

    /// Rest value with the first `n` held steps, summed in the order of the jets.
    fn target_of(&self, n: usize) -> f64 {
        let base = self
            .rest
            .unwrap_or_else(|| self.planner.config().yt.eval(0.0));
        if self.is_plain() {
            return base;
        }
        self.state.steps[..n]
            .iter()
            .fold(base + self.state.folded, |y, s| y + s.amplitude)
    }

    /// A new move at `t` (s) from the running plan to rest at `target` (m), lasting
    /// [`Self::step_duration`] (fixed timing) or the shortest within the limits (minimal
    /// timing: [`TimeOptimizer::minimal_move`] on the chain as it stands). `t` may lie ahead
    /// of the evaluations still to come (a command known in advance: the step adds nothing
    /// before `t`); it does not fold (see [`Self::fold`]). No allocation with fixed timing.
    pub fn command(&mut self, t: f64, target: f64) -> Result<(), ChainError> {
        if !(t.is_finite() && t.abs() <= MAX_TIME) {
            return Err(ChainError::NotFinite {
                what: "time",
                value: t,
            });
        }
        if !target.is_finite() {
            return Err(ChainError::NotFinite {
                what: "target",
                value: target,
            });
        }
        self.commands_allowed()?;
        let last = self
            .state
            .steps
            .last()
            .map_or(self.state.time, |s| s.start.max(self.state.time));
        if t < last {
            return Err(ChainError::OutOfOrder { time: t, last });
        }
        if self.state.steps.len() >= MAX_STEPS {
            return Err(ChainError::TooManySteps {
                time: t,
                held: self.state.steps.len(),
                max: MAX_STEPS,
            });
        }
        let from = self.final_target();
        let amplitude = target - from;
        let step = match &self.minimal {
            None => Step::bump(t, amplitude, self.step_duration()),
            Some(m) => self.minimal_step(m, t, from, amplitude)?,
        };
        self.state.steps.push(step);
        self.state.time = t;
        Ok(())
    }

    /// The shortest step at `t` (s) of amplitude `A` (m) from the rest value `from` (m) of the
    /// chain as it stands, whose cart motion added to the chain's respects the limits
    /// ([`TimeOptimizer::minimal_move`] with the chain as [`Base::Motion`]); a null step
    /// (duration 0) for `A = 0`.
    fn minimal_step(
        &self,
        m: &MinimalCommands,
        t: f64,
        from: f64,
        amplitude: f64,
    ) -> Result<Step, ChainError> {
        if amplitude == 0.0 {
            return Ok(Step::bump(t, 0.0, 0.0));
        }
        let gf = self.planner.generating_functions().input_coefficients();
        let n = self.planner.config().n_terms;
        let (coefficients, omitted) = match m.input {
            CartInput::Series => (&gf[..=n], gf.get(n + 1).copied()),
            CartInput::FlatOutput => (&[1.0][..], None),
        };
        let exact = |tau: f64, out: &mut [f64; 6]| match m.input {
            CartInput::Series => {
                self.input_derivatives(tau, out);
            }
            CartInput::FlatOutput => self.flat_output_jet(tau, 5).derivatives_into(out),
        };
        // At rest from `t` on: the move from rest (the optimizer's symmetric program when no
        // travel is limited, about a tenth of the work of a running base's).
        let rest = self.rests_from(t).then_some(from);
        // Otherwise the running motion until it rests, interpolated: the search evaluates it
        // at every grid point of every trial ([`crate::motion_table`]).
        let table = match rest {
            Some(_) => None,
            None => self.rest_time(t).and_then(|end| {
                let breaks: Vec<f64> = self.move_ends().collect();
                MotionTable::new(exact, t, end, &breaks)
            }),
        };
        let base = |tau: f64, out: &mut [f64; 6]| match &table {
            Some(table) => table.eval(tau, out),
            None => exact(tau, out),
        };
        let req = MoveRequest {
            start: t,
            amplitude,
            coefficients,
            omitted,
            limits: m.limits,
            base: match rest {
                Some(p) => Base::Rest(p),
                None => Base::Motion(&base),
            },
        };
        let mut optimizer = m.optimizer.lock().unwrap_or_else(|e| e.into_inner());
        let mv = optimizer
            .minimal_move(&req)
            .map_err(|error| ChainError::Minimal { time: t, error })?;
        Ok(Step {
            start: t,
            amplitude,
            duration: mv.shape.duration,
            weights: mv.shape.weights,
        })
    }

    /// When the planner's move and each held step's cart motion end, s.
    fn move_ends(&self) -> impl Iterator<Item = f64> + '_ {
        let cfg = self.planner.config();
        let lag = self.lag();
        std::iter::once(cfg.t0 + cfg.duration)
            .chain(self.state.steps.iter().map(move |s| s.end() + lag))
    }

    /// The first time from which the chain rests ([`Self::rests_from`]), after `t` (s): the
    /// latest end of the planner's move and the held steps, raised by the few ulps that the
    /// ends' rounding may need; `None` if it does not rest (a `yT` that is not constant).
    fn rest_time(&self, t: f64) -> Option<f64> {
        let mut end = self.move_ends().fold(t, f64::max);
        for _ in 0..8 {
            if self.rests_from(end) {
                return Some(end);
            }
            end = end.next_up();
        }
        None
    }

    /// Whether the flat output is the constant [`Self::final_target`] from `t` (s) on: the
    /// planner's move has ended (or is none) and every held step has ended by `t`.
    fn rests_from(&self, t: f64) -> bool {
        let cfg = self.planner.config();
        let base_ended = self.null_base || t - cfg.t0 >= cfg.duration;
        base_ended
            && self.rest.is_some()
            && self.state.steps.iter().all(|s| t - s.start >= s.duration)
    }

    /// Where the chain stands, to undo the commands given after it ([`Self::rollback`]).
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            steps: self.state.steps.len(),
            time: self.state.time,
            folded_count: self.state.folded_count,
        }
    }

    /// Undo the commands given since `checkpoint` (a step that was not done). Nothing is
    /// undone if the chain was folded since (the checkpoint is then stale).
    pub fn rollback(&mut self, checkpoint: Checkpoint) {
        if checkpoint.folded_count == self.state.folded_count
            && checkpoint.steps <= self.state.steps.len()
        {
            self.state.steps.truncate(checkpoint.steps);
            self.state.time = checkpoint.time;
        }
    }

    /// Fold the steps that have ended by `t` (s) into the constant sum; moves the clock to `t`
    /// (never back). Evaluations before the clock are no longer exact afterwards.
    pub fn fold(&mut self, t: f64) {
        let ended = self
            .state
            .steps
            .iter()
            .take_while(|s| self.ends_by(s, t))
            .count();
        if ended > 0 {
            let sum = self.state.steps[..ended]
                .iter()
                .fold(self.state.folded, |y, s| y + s.amplitude);
            self.state.folded = sum;
            self.state.folded_count += ended as u64;
            self.state.folded_duration = self.state.steps[ended - 1].duration;
            self.state.steps.drain(..ended);
        }
        if t > self.state.time {
            self.state.time = t;
        }
    }

    /// Whether [`Self::fold`] at `t` (s) would fold a step.
    pub fn would_fold(&self, t: f64) -> bool {
        self.state.steps.first().is_some_and(|s| self.ends_by(s, t))
    }

    /// The jet of the flat output at `t` (the planner's plus every step's).
    pub fn flat_output_jet(&self, t: f64, order: usize) -> Jet {
        let mut y = self.planner.flat_output_jet(t, order);
        if self.is_plain() {
            return y;
        }
        y = y + self.state.folded;
        let bump = self.planner.bump();
        for s in &self.state.steps {
            let tau = t - s.start;
            if tau <= 0.0 {
                break;
            }
            y = if tau >= s.duration {
                y + s.amplitude
            } else if s.weights.is_empty() {
                y + (-bump.jet(tau, order) + 1.0) * s.amplitude
            } else {
                let basis = &self
                    .minimal
                    .as_ref()
                    .expect("weights only with minimal timing")
                    .basis;
                y + transition_jet_in_time(basis, &s.weights, s.duration, tau, order) * s.amplitude
            };
        }
        y
    }

    /// [`Planner::input_derivatives_and_tip`] of the chain: `f, f', ...` into `out` and the
    /// planned tip position (m) and rotation (rad). No allocation.
    ///
    /// With fixed timing and no shaper, for at most
    /// [`crate::unit_table::TABLE_DERIVATIVES`] derivatives, every running step comes from the
    /// planner's interpolated unit step ([`Planner::unit_table`], within
    /// [`crate::unit_table::ACCURACY`] of each quantity's maximum or the jets' own rounding
    /// noise, not bitwise the jets), the
    /// planner's own move from [`Planner::input_derivatives_and_tip`]; where the flat output is
    /// constant the exact rest values ([`Self::outputs_of_constant`]).
    pub fn input_derivatives_and_tip(&self, t: f64, out: &mut [f64]) -> (usize, [f64; 2]) {
        if let Some(r) = self.tabled_outputs(t, out) {
            return r;
        }
        if let Some(shaper) = &self.shaper {
            return self.shaped_derivatives(shaper, t, out);
        }
        if self.is_plain() {
            return self.planner.input_derivatives_and_tip(t, out);
        }
        let y = self.flat_output_jet(t, self.planner.output_jet_order(out.len()));
        self.planner.outputs_from_flat_jet(&y, out)
    }

    /// The flat output at `t` (m) when its jet there is a constant, every derivative exactly
    /// zero: before the planner's move with a constant `y0`, after it with a constant `yT`, and
    /// within no step of a command (`None` otherwise, and for a shaped input). The value is
    /// computed by the same additions, in the same order, as [`Self::flat_output_jet`]'s
    /// value, so [`Self::outputs_of_constant`] of it is bitwise
    /// [`Self::input_derivatives_and_tip`] at `t`.
    pub fn constant_flat_output(&self, t: f64) -> Option<f64> {
        if self.shaper.is_some() {
            return None;
        }
        let mut y = self.planner.constant_flat_output(t)?;
        if self.is_plain() {
            return Some(y);
        }
        y += self.state.folded;
        for s in &self.state.steps {
            let tau = t - s.start;
            if tau <= 0.0 {
                break;
            }
            if tau < s.duration {
                return None;
            }
            y += s.amplitude;
        }
        Some(y)
    }

    /// [`Self::input_derivatives_and_tip`] where the flat output is the constant `y` (m; see
    /// [`Self::constant_flat_output`]). No allocation.
    pub fn outputs_of_constant(&self, y: f64, out: &mut [f64]) -> (usize, [f64; 2]) {
        let jet = Jet::constant(y, self.planner.output_jet_order(out.len()));
        self.planner.outputs_from_flat_jet(&jet, out)
    }

    /// `sum_i A_i y^(k)(t - t_i)` into `out` (`k < out.len() <= MAX_DERIVATIVES`), and the rigid
    /// beam's tip (position `f`, rotation 0). No allocation.
    fn shaped_derivatives(&self, shaper: &Shaper, t: f64, out: &mut [f64]) -> (usize, [f64; 2]) {
        let n = out.len().min(MAX_DERIVATIVES);
        let order = n.saturating_sub(1);
        let mut d = [0.0; MAX_DERIVATIVES];
        out[..n].fill(0.0);
        for (a, ti) in shaper.amplitudes().iter().zip(shaper.times()) {
            self.flat_output_jet(t - ti, order)
                .derivatives_into(&mut d[..n]);
            for (o, x) in out[..n].iter_mut().zip(&d[..n]) {
                *o += a * x;
            }
        }
        (n, [out.first().copied().unwrap_or(0.0), 0.0])
    }

    /// [`Planner::input_derivatives`] of the chain.
    pub fn input_derivatives(&self, t: f64, out: &mut [f64]) -> usize {
        self.input_derivatives_and_tip(t, out).0
    }

    /// [`Planner::sample`] of the chain: `f` (m), `f'` (m/s), `f''` (m/s^2), tip position (m)
    /// and rotation (rad).
    pub fn sample(&self, t: f64) -> PlanSample {
        let mut f = [0.0; 3];
        let (_, tip) = self.input_derivatives_and_tip(t, &mut f);
        PlanSample {
            f: f[0],
            df: f[1],
            ddf: f[2],
            tip_position: tip[0],
            tip_rotation: tip[1],
        }
    }

    /// The first start or end of a move (the planner's own or a step's) after `t`, s
    /// (infinite when none follows).
    pub fn next_event_after(&self, t: f64) -> f64 {
        match &self.shaper {
            None => self.flat_event_after(t),
            Some(sh) => sh
                .times()
                .iter()
                .map(|&ti| self.shifted_event_after(t, ti))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The first event of the flat output delayed by `ti` (s) that lies after `t` (s), in
    /// rounded arithmetic: `e + ti > t` for the returned `e + ti`, even where `e > t - ti`
    /// rounds to `e + ti <= t` (at most one extra event per rounding, bounded by the events).
    fn shifted_event_after(&self, t: f64, ti: f64) -> f64 {
        let mut x = t - ti;
        for _ in 0..2 * (MAX_STEPS + 2) {
            let e = self.flat_event_after(x);
            if !e.is_finite() || e + ti > t {
                return e + ti;
            }
            x = e;
        }
        f64::INFINITY
    }

    /// The first start or end of a flat output step after `t`, s.
    fn flat_event_after(&self, t: f64) -> f64 {
        let cfg = self.planner.config();
        let base = [cfg.t0, cfg.t0 + cfg.duration];
        let steps = self.state.steps.iter().flat_map(|s| [s.start, s.end()]);
        base.into_iter()
            .chain(steps)
            .filter(|&e| e > t)
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the flat output is constant around `t` (s), a time strictly between two events
    /// of [`Self::next_event_after`]: before the planner's move with a constant `y0`, after it
    /// with a constant `yT`, and within no step.
    pub fn is_quiet_at(&self, t: f64) -> bool {
        match &self.shaper {
            None => self.flat_quiet_at(t),
            Some(sh) => sh.times().iter().all(|ti| self.flat_quiet_at(t - ti)),
        }
    }

    /// Whether the flat output is constant around `t` (s).
    fn flat_quiet_at(&self, t: f64) -> bool {
        let cfg = self.planner.config();
        let base = if t < cfg.t0 {
            cfg.y0.as_constant().is_some()
        } else if t > cfg.t0 + cfg.duration {
            self.rest.is_some()
        } else {
            false
        };
        base && !self.state.steps.iter().any(|s| s.start < t && t < s.end())
    }

    /// The pieces of `[t, end]` between consecutive events, each with whether the flat output
    /// is constant on it ([`Self::is_quiet_at`] at its midpoint).
    pub fn segments(&self, t: f64, end: f64) -> impl Iterator<Item = (f64, f64, bool)> + '_ {
        let mut a = t;
        std::iter::from_fn(move || {
            if a >= end {
                return None;
            }
            // Events lie after `a`; `end` bounds the piece even if rounding said otherwise, so
            // the pieces always advance.
            let next = self.next_event_after(a);
            let b = if next > a { next.min(end) } else { end };
            let piece = (a, b, self.is_quiet_at(0.5 * (a + b)));
            a = b;
            Some(piece)
        })
    }

    /// Peaks of the planned cart motion `f^N` (paper eq. 4.3) over `[t, t + T]`: the move of a
    /// command at `t` (s) together with every move still running then and every step held
    /// that starts inside the window. [`PEAK_SAMPLES`] samples with the sign changes of the
    /// next derivative refined by bisection ([`peaks_of`], exact jets); valid for `t` not before
    /// the chain's clock. About `PEAK_SAMPLES` evaluations of the chain: run only where limits
    /// are set.
    pub fn peaks_over_move(&self, t: f64) -> Peaks {
        let eval = |tau: f64| {
            let mut d = [0.0; 6];
            self.input_derivatives(tau, &mut d);
            d
        };
        peaks_of(&eval, t, self.step_duration(), PEAK_SAMPLES)
    }

    /// The peaks of `|f'|`, `|f''|`, `|f'''|` (m/s, m/s^2, m/s^3) of the planned cart motion
    /// of one step of amplitude 1 m alone ([`peaks_of`] over `[0, T]`, measured once). The
    /// motion is linear in the step amplitudes, so these times `|A|` bound one step's rates.
    pub fn unit_step_rates(&self) -> [f64; 3] {
        *self.unit_rates.get_or_init(|| {
            let order = self.planner.output_jet_order(6);
            let bump = self.planner.bump();
            let eval = |tau: f64| {
                let y = -bump.jet(tau, order) + 1.0;
                let mut d = [0.0; 6];
                self.planner.outputs_from_flat_jet(&y, &mut d);
                d
            };
            let p = peaks_of(&eval, 0.0, self.step_duration(), PEAK_SAMPLES);
            [p.velocity.value, p.acceleration.value, p.jerk.value]
        })
    }

    /// Whether the rate limits hold over `[t, t + T]` by the triangle inequality alone: the
    /// planner's own move does not run there and, for each limited rate `k`,
    /// `sum |A_i| max|u^(k)| <= limit` over the steps overlapping the window (`u` the unit
    /// step, [`Self::unit_step_rates`]; with a relative margin of 1e-6 for the measured
    /// unit peaks). `false` means only that the bound does not decide.
    pub fn rates_hold_by_bound(&self, t: f64, limits: &DriveLimits) -> bool {
        let cfg = self.planner.config();
        let big_t = self.step_duration();
        if !self.null_base && cfg.t0 < t + big_t && t < cfg.t0 + cfg.duration {
            return false;
        }
        let sum: f64 = self
            .state
            .steps
            .iter()
            .filter(|s| s.start < t + big_t && t < s.start + big_t)
            .map(|s| s.amplitude.abs())
            .sum();
        let unit = self.unit_step_rates();
        (1..=3).all(|k| {
            let l = limits.rate(k);
            l == 0.0 || sum * unit[k - 1] * (1.0 + 1e-6) <= l
        })
    }

    /// The limits that the combined planned motion of a command at `t` (s) exceeds over its
    /// move `[t, t + T]` ([`Self::peaks_over_move`]; beyond the relative tolerance of the
    /// minimal-time search, `LIMIT_TOLERANCE`), with the peaks. Before `t` the motion is the one
    /// the earlier commands were checked for; after `t + T` the moves running at `t` have
    /// ended. Empty when no limit is set (nothing is evaluated), or when only rates are limited
    /// and the sum of the overlapping steps' amplitudes times the unit step's peaks respects
    /// them (about a microsecond once the unit peaks are measured); otherwise the peaks are
    /// searched (about [`PEAK_SAMPLES`] evaluations of the chain).
    pub fn command_exceeds(&self, t: f64, limits: &DriveLimits) -> Vec<CombinedExceeded> {
        if !(limits.any_rate() || limits.has_travel()) {
            return Vec::new();
        }
        if !limits.has_travel() && self.rates_hold_by_bound(t, limits) {
            return Vec::new();
        }
        let peaks = self.peaks_over_move(t);
        peaks
            .exceeded(limits, LIMIT_TOLERANCE)
            .into_iter()
            .map(|(limit, allowed)| CombinedExceeded {
                limit,
                allowed,
                peak: peaks.of(limit),
            })
            .collect()
    }

    /// Number of steps running at `t` (started, not ended), s.
    pub fn running(&self, t: f64) -> usize {
        self.state
            .steps
            .iter()
            .filter(|s| s.start <= t && t < s.start + (s.duration + self.lag()))
            .count()
    }

    /// Where the moves stand at `t` (s, not before the clock).
    pub fn status(&self, t: f64) -> MoveStatus {
        let cfg = self.planner.config();
        let lag = self.lag();
        let started = self.state.steps.iter().take_while(|s| s.start <= t).count();
        let base_started = !self.null_base && t >= cfg.t0;
        let mut end = f64::NEG_INFINITY;
        let base_end = cfg.t0 + cfg.duration + lag;
        if base_started && t < base_end {
            end = base_end;
        }
        for s in &self.state.steps[..started] {
            if t < s.start + (s.duration + lag) {
                end = end.max(s.start + (s.duration + lag));
            }
        }
        let active = end > t;
        let duration = match started.checked_sub(1) {
            Some(i) => self.state.steps[i].duration + lag,
            None if self.state.folded_count > 0 => self.state.folded_duration + lag,
            None => self.move_duration(),
        };
        MoveStatus {
            active,
            target: self.target_of(started),
            count: u64::from(base_started) + self.state.folded_count + started as u64,
            remaining: if active { end - t } else { 0.0 },
            duration,
        }
    }

    /// [`Self::input_derivatives_and_tip`] from the unit table where it applies (see there):
    /// `None` for a shaped input, a plain chain (the planner decides), minimal timing (the
    /// planner's or the commands'), more derivatives than the table holds, or no table (the
    /// exact path then writes all of `out`).
    fn tabled_outputs(&self, t: f64, out: &mut [f64]) -> Option<(usize, [f64; 2])> {
        use crate::unit_table::TABLE_DERIVATIVES;
        let eligible = self.shaper.is_none()
            && !self.is_plain()
            && self.minimal.is_none()
            && self.planner.transition().is_none()
            && out.len() <= TABLE_DERIVATIVES;
        if !eligible {
            return None;
        }
        if let Some(y) = self.constant_flat_output(t) {
            return Some(self.outputs_of_constant(y, out));
        }
        let table = self.planner.unit_table()?;
        let (valid, mut tip) = self.planner.input_derivatives_and_tip(t, out);
        if valid < out.len() {
            return None;
        }
        // Ended steps and the folded sum add their amplitude times the rest values.
        let mut resting = self.state.folded;
        let n = out.len();
        for s in &self.state.steps {
            let tau = t - s.start;
            if tau <= 0.0 {
                break;
            }
            if tau >= s.duration {
                resting += s.amplitude;
                continue;
            }
            // Without minimal timing every step is the planner's bump (`command`, `restore`).
            debug_assert!(s.weights.is_empty() && s.duration == table.duration());
            let u = table.eval(tau);
            for (o, v) in out.iter_mut().zip(&u[..n]) {
                *o += s.amplitude * v;
            }
            tip[0] += s.amplitude * u[TABLE_DERIVATIVES];
            tip[1] += s.amplitude * u[TABLE_DERIVATIVES + 1];
        }
        let rest = table.rest();
        for (o, r) in out.iter_mut().zip(&rest[..n]) {
            *o += resting * r;
        }
        tip[0] += resting * rest[TABLE_DERIVATIVES];
        tip[1] += resting * rest[TABLE_DERIVATIVES + 1];
        Some((valid, tip))
    }
}
