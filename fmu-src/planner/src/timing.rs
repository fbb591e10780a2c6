//! Fixed or minimal timing of a planner configuration under drive limits.
//!
//! - [`Timing::Fixed`]: the move lasts `config.duration` with the paper's Gevrey shape (eq.
//!   4.6-4.8); the planner is exactly [`Planner::new`]'s (bitwise the same outputs), and the
//!   report lists each limit the planned cart motion exceeds, with its peak and the shortest
//!   duration of the same shape that respects it.
//! - [`Timing::Minimal`]: the shortest move within the limits ([`crate::mintime`]), with the
//!   weighted transition in place of the bump ([`Planner::with_transition`]); `N` is raised to
//!   at least [`MINIMAL_TERMS`] so that the first omitted series term stays below
//!   [`crate::mintime::SERIES_LIMIT_RATIO`] of the limits.
//! - [`minimal_from_move`]: the plan of a minimal move found before (an FMU state restored),
//!   checked against the configuration and the limits instead of searched again.

use crate::error::{PlanError, PlanInput};
use crate::jet::Jet;
use crate::limits::{DriveLimits, Exceeded, Limit, LimitError, LimitReport, MoveEnd, Peak, Peaks};
use crate::mintime::{Base, MoveRequest, TimeOptimizer, LIMIT_TOLERANCE};
use crate::plan::{Planner, PlannerConfig, MAX_TERMS, MAX_TIME};
use crate::shape::{Move, Transition, TransitionBasis};
use std::sync::Arc;

/// Smallest `N` of a minimal move (the optimized shapes are steeper than the paper's bump; with
/// the default basis, `N = 10` leaves the first omitted jerk term at ~1e-5 of the limit for the
/// paper's beam, `N = 16` at ~3e-13).
pub const MINIMAL_TERMS: usize = 16;

/// Samples over the move at which [`fixed_peaks`] looks for the extrema (then refined).
pub const PEAK_SAMPLES: usize = 1000;

/// Tolerance of the shortest fixed-shape duration in the report, s.
pub const FIXED_DURATION_TOLERANCE: f64 = 1e-4;

/// How the duration of the move is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Timing {
    /// `config.duration`, the paper's Gevrey shape.
    #[default]
    Fixed,
    /// The shortest move within the limits.
    Minimal,
}

/// A plan and what it does with the limits.
#[derive(Debug, Clone)]
pub struct MotionPlan {
    /// The planner (evaluate it as usual).
    pub planner: Planner,
    /// Duration, peaks, exceeded limits.
    pub report: LimitReport,
    /// For minimal timing: the move as plain data (`t1 = t0`, `T1`, `A = yT - y0`, weights).
    pub shape: Option<Move>,
}

/// What the limits hold for: the cart motion the plan makes from its flat output `y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CartInput {
    /// The paper's series `f^N = sum_l c_l y^(2l)` (the flatness-based input).
    #[default]
    Series,
    /// `y` itself, the rigid move (`f = y`; with an input shaper `sum_i A_i y(t - t_i)`, whose
    /// every derivative is a convex combination of `y`'s, so a `y` within the limits keeps the
    /// shaped motion within them).
    FlatOutput,
}

/// Plans `config` under `limits` with the given timing (see the module documentation).
/// `optimizer` is used for minimal timing only (its derivative grid is reused across calls).
pub fn plan_with_limits(
    config: &PlannerConfig,
    limits: &DriveLimits,
    timing: Timing,
    optimizer: &mut TimeOptimizer,
) -> Result<MotionPlan, LimitError> {
    plan_with_limits_for(config, limits, timing, optimizer, CartInput::Series)
}

/// [`plan_with_limits`] with the limits on the cart motion `input` (for
/// [`CartInput::FlatOutput`]: the shortest `y` within the limits, and the peaks of `y`).
pub fn plan_with_limits_for(
    config: &PlannerConfig,
    limits: &DriveLimits,
    timing: Timing,
    optimizer: &mut TimeOptimizer,
    input: CartInput,
) -> Result<MotionPlan, LimitError> {
    limits.validate()?;
    match timing {
        Timing::Fixed => fixed(config, limits, input),
        Timing::Minimal => minimal(config, limits, optimizer, input),
    }
}

fn fixed(
    config: &PlannerConfig,
    limits: &DriveLimits,
    input: CartInput,
) -> Result<MotionPlan, LimitError> {
    let planner = Planner::new(config)?;
    let peaks = planner_peaks(&planner, input);
    let mut exceeded = Vec::new();
    for (limit, allowed) in peaks.exceeded(limits, LIMIT_TOLERANCE) {
        exceeded.push(Exceeded {
            limit,
            allowed,
            peak: peaks.of(limit),
            shortest_duration: shortest_fixed(config, limits, limit, input),
        });
    }
    Ok(MotionPlan {
        report: LimitReport {
            duration: config.duration,
            n_terms: config.n_terms,
            peaks,
            exceeded,
            series_ratio: 0.0,
        },
        planner,
        shape: None,
    })
}

/// Whether the fixed shape of `config` at duration `t` respects `limit` (None: no plan).
fn fixed_respects(
    config: &PlannerConfig,
    limits: &DriveLimits,
    limit: Limit,
    t: f64,
    input: CartInput,
) -> bool {
    let cfg = PlannerConfig {
        duration: t,
        ..config.clone()
    };
    let Ok(p) = Planner::new(&cfg) else {
        return false;
    };
    !planner_peaks(&p, input)
        .exceeded(limits, LIMIT_TOLERANCE)
        .iter()
        .any(|(l, _)| *l == limit)
}

/// The shortest duration of the fixed shape that respects `limit` (bisection to
/// [`FIXED_DURATION_TOLERANCE`] after doubling from `config.duration`, at most 20 doublings).
fn shortest_fixed(
    config: &PlannerConfig,
    limits: &DriveLimits,
    limit: Limit,
    input: CartInput,
) -> Option<f64> {
    let mut lo = config.duration;
    let mut hi = lo;
    let mut ok = false;
    for _ in 0..20 {
        hi *= 2.0;
        if fixed_respects(config, limits, limit, hi, input) {
            ok = true;
            break;
        }
        lo = hi;
    }
    if !ok {
        return None;
    }
    while hi - lo > FIXED_DURATION_TOLERANCE {
        let m = 0.5 * (lo + hi);
        if fixed_respects(config, limits, limit, m, input) {
            hi = m;
        } else {
            lo = m;
        }
    }
    Some(hi)
}

/// Peaks of a planner's cart motion over `[t0, t0 + T]`: [`PEAK_SAMPLES`] samples, every sign
/// change of the next derivative refined by bisection (jets, exact derivatives).
pub fn fixed_peaks(planner: &Planner) -> Peaks {
    let t0 = planner.config().t0;
    let big_t = planner.config().duration;
    let eval = |t: f64| {
        let mut d = [0.0; 6];
        planner.input_derivatives(t, &mut d);
        d
    };
    peaks_of(&eval, t0, big_t, PEAK_SAMPLES)
}

/// [`fixed_peaks`] of the cart motion `input` over the planner's move (for
/// [`CartInput::FlatOutput`]: of `y`).
pub fn planner_peaks(planner: &Planner, input: CartInput) -> Peaks {
    match input {
        CartInput::Series => fixed_peaks(planner),
        CartInput::FlatOutput => {
            let cfg = planner.config();
            peaks_of(
                &|t| flat_derivatives(planner, t),
                cfg.t0,
                cfg.duration,
                PEAK_SAMPLES,
            )
        }
    }
}

/// `y, y', .., y^(5)` of a planner's flat output at `t`.
fn flat_derivatives(planner: &Planner, t: f64) -> [f64; 6] {
    let mut d = [0.0; 6];
    planner.flat_output_jet(t, 5).derivatives_into(&mut d);
    d
}

/// Peaks of any cart motion `eval(t) = [f, .., f^(5)]` over `[t0, t0 + T]` from `samples`
/// uniform samples and bisection on the sign of `f^(k+1)` between them.
pub fn peaks_of(eval: &dyn Fn(f64) -> [f64; 6], t0: f64, big_t: f64, samples: usize) -> Peaks {
    let pts: Vec<(f64, [f64; 6])> = (0..=samples)
        .map(|i| {
            let t = t0 + big_t * i as f64 / samples as f64;
            (t, eval(t))
        })
        .collect();
    let mut all = pts.clone();
    for k in 0..=3 {
        for w in pts.windows(2) {
            let ((ta, fa), (tb, fb)) = (w[0], w[1]);
            let (da, db) = (fa[k + 1], fb[k + 1]);
            if da == 0.0 || db == 0.0 || (da > 0.0) == (db > 0.0) {
                continue;
            }
            let (mut a, mut b) = (ta, tb);
            let mut fm = fa;
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if m <= a || m >= b || b - a < 1e-13 {
                    break;
                }
                fm = eval(m);
                if (fm[k + 1] > 0.0) == (da > 0.0) {
                    a = m;
                } else {
                    b = m;
                }
            }
            all.push((0.5 * (a + b), fm));
        }
    }
    let z = Peak {
        value: 0.0,
        time: t0,
    };
    let mut p = Peaks {
        velocity: z,
        acceleration: z,
        jerk: z,
        position_min: Peak {
            value: f64::INFINITY,
            time: t0,
        },
        position_max: Peak {
            value: f64::NEG_INFINITY,
            time: t0,
        },
    };
    for (t, f) in all {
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

fn minimal(
    config: &PlannerConfig,
    limits: &DriveLimits,
    optimizer: &mut TimeOptimizer,
    input: CartInput,
) -> Result<MotionPlan, LimitError> {
    if !limits.any_rate() {
        return Err(LimitError::Unbounded);
    }
    let (start, target, amplitude) = blend(config)?;
    if let Some(start) = start {
        limits.check_position(MoveEnd::Start, start)?;
    }
    limits.check_position(MoveEnd::Target, target)?;
    if !(config.t0.is_finite() && config.t0.abs() <= MAX_TIME) {
        return Err(LimitError::Plan(PlanError::BadStartTime {
            t0: config.t0,
            max: MAX_TIME,
        }));
    }
    if amplitude == 0.0 && start.is_some() {
        // Nothing moves: the fixed plan is the rest state, whatever its duration.
        return fixed(config, limits, input);
    }
    let n_terms = config.n_terms.clamp(MINIMAL_TERMS, MAX_TERMS);
    let gf = optimizer.generating_functions(&config.profile, n_terms + 1)?;
    let c = gf.input_coefficients().to_vec();
    let (y0, t0) = (&config.y0, config.t0);
    let flat = move |t: f64, order: usize| y0.eval_jet(&Jet::variable(t - t0, order));
    let (coefficients, omitted) = match input {
        CartInput::Series => (&c[..=n_terms], Some(c[n_terms + 1])),
        // f = y: the series is exact.
        CartInput::FlatOutput => (&[1.0][..], None),
    };
    let req = MoveRequest {
        start: config.t0,
        amplitude,
        coefficients,
        omitted,
        limits: *limits,
        base: match start {
            Some(start) => Base::Rest(start),
            None => Base::Blend {
                flat: &flat,
                target,
            },
        },
    };
    let mv = optimizer.minimal_move(&req)?;
    let transition = Transition::new(
        Arc::clone(optimizer.basis()),
        mv.shape.weights.clone(),
        mv.shape.duration,
    );
    let planner = Planner::with_transition_and_functions(
        &PlannerConfig {
            n_terms,
            ..config.clone()
        },
        transition,
        gf,
    )?;
    Ok(MotionPlan {
        planner,
        report: LimitReport {
            duration: mv.shape.duration,
            n_terms,
            peaks: mv.peaks,
            exceeded: Vec::new(),
            series_ratio: mv.series_ratio,
        },
        shape: Some(mv.shape),
    })
}

/// The start of a minimal move (`None` for a non-constant `y0`: the move blends from its
/// running planned motion, [`Base::Blend`]), the target (a constant `yT`: the move ends at
/// rest) and the amplitude `target - y0(t0)` its plain data records.
fn blend(config: &PlannerConfig) -> Result<(Option<f64>, f64, f64), LimitError> {
    let Some(target) = config.yt.as_constant() else {
        return Err(LimitError::NonConstantTrajectories {
            input: PlanInput::YT,
            y0: config.y0.source().to_string(),
            yt: config.yt.source().to_string(),
        });
    };
    Ok(match config.y0.as_constant() {
        Some(start) => (Some(start), target, target - start),
        None => {
            let y0 = config.y0.eval_jet(&Jet::variable(0.0, 0)).value();
            if !y0.is_finite() {
                return Err(LimitError::Plan(PlanError::BadTrajectory {
                    what: PlanInput::Y0,
                    t: 0.0,
                    source_text: config.y0.source().to_string(),
                }));
            }
            (None, target, target - y0)
        }
    })
}

/// Largest `|sum_j a_j Phi_j(1) - 1|` a carried move may have (the optimizer meets the
/// normalization to rounding).
pub const NORMALIZATION_TOLERANCE: f64 = 1e-9;

/// Relative excess over a limit a carried move may have when its peaks are measured again with
/// [`peaks_of`] (the optimizer meets the limits to [`LIMIT_TOLERANCE`]).
pub const CARRIED_LIMIT_TOLERANCE: f64 = 1e-6;

/// Largest first omitted series term of a carried move relative to the limit it concerns, on
/// [`PEAK_SAMPLES`] points (the optimizer keeps it below `SERIES_LIMIT_RATIO` = 1e-12 on its
/// own grid; other points may show a little more).
pub const CARRIED_SERIES_RATIO: f64 = 1e-10;

/// `max_t |c_{N+1} y^(2N+2+k)(t)| / L_k` for `k` = 1, 2, 3 (velocity, acceleration, jerk; 0
/// where `L_k = 0`) over `[t0, t0 + T]` at [`PEAK_SAMPLES`] + 1 points of a planner's move.
pub fn series_ratios(planner: &Planner, limits: &DriveLimits) -> [f64; 3] {
    let cfg = planner.config();
    let n = cfg.n_terms;
    let c = planner.generating_functions().input_coefficients()[n + 1];
    let mut ratio = [0.0f64; 3];
    for i in 0..=PEAK_SAMPLES {
        let t = cfg.t0 + cfg.duration * i as f64 / PEAK_SAMPLES as f64;
        let y = planner.flat_output_jet(t, (2 * n + 5).min(crate::jet::MAX_ORDER));
        for (k, r) in ratio.iter_mut().enumerate() {
            let lk = limits.rate(k + 1);
            if lk > 0.0 {
                *r = r.max((c * y.derivative(2 * n + 3 + k)).abs() / lk);
            }
        }
    }
    ratio
}

/// The plan of a minimal move `mv` found before (e.g. by [`plan_with_limits`] for the same
/// `config` and `limits`, then carried in a saved state), on the basis it was found with. The
/// move is validated, not trusted: its start, amplitude and duration must fit `config`
/// (constant `y0`, `yT`), its weights the basis and the normalization; the planner's series
/// check applies ([`Planner::with_transition`]) and its first omitted term must stay below
/// [`CARRIED_SERIES_RATIO`] of the limits ([`series_ratios`]); its peaks, measured again with
/// [`peaks_of`], must respect `limits` to [`CARRIED_LIMIT_TOLERANCE`]. The planner is then
/// bitwise the one [`plan_with_limits`] built.
///
/// (About 90 lines: one flat sequence of the carried move's checks, each with its own error,
/// in the order the state was decoded; splitting it would only pass the same five values on.)
pub fn minimal_from_move(
    config: &PlannerConfig,
    limits: &DriveLimits,
    basis: &Arc<TransitionBasis>,
    mv: &Move,
) -> Result<MotionPlan, LimitError> {
    minimal_from_move_for(config, limits, basis, mv, CartInput::Series)
}

/// [`minimal_from_move`] for a move planned with [`plan_with_limits_for`] and `input` (for
/// [`CartInput::FlatOutput`] the peaks are `y`'s and there is no series to check beyond the
/// planner's own).
pub fn minimal_from_move_for(
    config: &PlannerConfig,
    limits: &DriveLimits,
    basis: &Arc<TransitionBasis>,
    mv: &Move,
    input: CartInput,
) -> Result<MotionPlan, LimitError> {
    limits.validate()?;
    let bad = |what: &'static str, value: f64| LimitError::CarriedMove { what, value };
    let (_, _, amplitude) = blend(config)?;
    if mv.start.to_bits() != config.t0.to_bits() {
        return Err(bad("start", mv.start));
    }
    if mv.amplitude.to_bits() != amplitude.to_bits() {
        return Err(bad("amplitude", mv.amplitude));
    }
    if !(mv.duration.is_finite() && mv.duration > 0.0) {
        return Err(bad("duration", mv.duration));
    }
    if mv.weights.len() != basis.len() || mv.weights.iter().any(|w| !w.is_finite()) {
        return Err(bad("weights", mv.weights.len() as f64));
    }
    let norm: f64 = mv
        .weights
        .iter()
        .zip(basis.normalization())
        .map(|(a, p)| a * p)
        .sum();
    if (norm - 1.0).abs().is_nan() || (norm - 1.0).abs() > NORMALIZATION_TOLERANCE {
        return Err(bad("normalization sum a_j Phi_j(1)", norm));
    }
    let n_terms = config.n_terms.clamp(MINIMAL_TERMS, MAX_TERMS);
    let transition = Transition::new(Arc::clone(basis), mv.weights.clone(), mv.duration);
    let planner = Planner::with_transition(
        &PlannerConfig {
            n_terms,
            ..config.clone()
        },
        transition,
    )?;
    let eval = |t: f64| match input {
        CartInput::Series => {
            let mut d = [0.0; 6];
            planner.input_derivatives(t, &mut d);
            d
        }
        CartInput::FlatOutput => flat_derivatives(&planner, t),
    };
    let peaks = peaks_of(&eval, mv.start, mv.duration, PEAK_SAMPLES);
    let ratios = match input {
        CartInput::Series => series_ratios(&planner, limits),
        CartInput::FlatOutput => [0.0; 3],
    };
    let worst = (0..3).fold(0, |b, k| if ratios[k] > ratios[b] { k } else { b });
    let ratio = ratios[worst];
    if ratio.is_nan() || ratio > CARRIED_SERIES_RATIO {
        return Err(LimitError::SeriesNotConverged {
            n_terms,
            limit: Limit::RATES[worst],
            ratio,
            duration: mv.duration,
        });
    }
    if let Some((limit, allowed)) = peaks
        .exceeded(limits, CARRIED_LIMIT_TOLERANCE)
        .first()
        .copied()
    {
        return Err(LimitError::Infeasible {
            longest: mv.duration,
            limit,
            peak: peaks.of(limit).value,
            allowed,
        });
    }
    Ok(MotionPlan {
        planner,
        report: LimitReport {
            duration: mv.duration,
            n_terms,
            peaks,
            exceeded: Vec::new(),
            series_ratio: ratio,
        },
        shape: Some(mv.clone()),
    })
}
