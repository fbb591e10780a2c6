//! The planned motion of an instance: the drive limits (`limits.*`) and the timing of the move
//! (`planner.timing`) turned into a planner.
//!
//! - `fixed` (the default): the move lasts `planner.T` with the paper's Gevrey shape; with no
//!   limit set the planner is exactly `Planner::new`'s and nothing else is computed, so every
//!   output is bitwise what it was without limits. With limits, the peaks of the planned cart
//!   motion are measured over the move; each exceeded limit becomes a warning at exit of
//!   initialization (peak, where, and the shortest `planner.T` of the same shape that respects
//!   it) and `limits.exceeded` is true.
//! - `minimal`: the shortest move to rest at a constant `planner.yT` whose planned cart motion
//!   respects every limit (`planner::plan_with_limits`, `Timing::Minimal`: a weighted Gevrey
//!   transition from a linear program and a search on the duration), from rest at a constant
//!   `planner.y0` or from the running planned motion of a non-constant one; `planner.T` is not
//!   used, `planner.N` is raised to at least `planner::timing::MINIMAL_TERMS`.
//!
//! The travel `[limits.positionMin, limits.positionMax]` is unbounded by default: a lower bound
//! at or below `-UNBOUNDED_TRAVEL`, an upper one at or above `UNBOUNDED_TRAVEL`, is none (an
//! FMU parameter is always finite). The start and the target of the move must lie inside it,
//! with either timing.

use crate::errors::{limit_error, plan_error, BeamNames, PLANT};
use crate::variables::Params;
use fmu_core::ModelError;
use planner::shape::{BasisConfig, TransitionBasis};
use planner::{
    minimal_from_move_for, plan_with_limits_for, CartInput, DriveLimits, LimitReport, Move,
    MoveEnd, OptimizerSettings, Planner, PlannerConfig, TimeOptimizer, Timing,
};
use std::sync::Arc;

/// A lower travel bound at or below `-UNBOUNDED_TRAVEL` m, an upper one at or above it, is
/// none (the defaults of `limits.positionMin` and `limits.positionMax`).
pub const UNBOUNDED_TRAVEL: f64 = 1e300;

/// The planner of the move and what it does with the limits.
#[derive(Debug, Clone)]
pub struct Motion {
    /// The planner.
    pub planner: Planner,
    /// Peaks against the limits and the exceeded ones (`None` when no limit is set and the
    /// timing is fixed: nothing was measured).
    pub report: Option<LimitReport>,
    /// The minimal move as plain data (carried in the FMU state so that a restore continues
    /// with the same move, bitwise, without searching again).
    pub shape: Option<Move>,
    /// The optimizer the minimal move was found with (its derivative grid and generating
    /// functions built), for the commands' minimal moves; `None` when no search ran.
    pub optimizer: Option<TimeOptimizer>,
}

/// Whether the fixed-duration move of a report exceeds a limit (`limits.exceeded`).
pub fn limits_exceeded(report: Option<&LimitReport>) -> bool {
    report.is_some_and(LimitReport::limits_exceeded)
}

/// One warning per limit a report lists as exceeded, naming its parameter (none for minimal
/// timing, whose move respects every limit).
pub fn warnings(report: &LimitReport) -> Vec<String> {
    report
        .exceeded
        .iter()
        .map(|e| {
            format!(
                "{} exceeded by the move of planner.T = {} s (planner.timing = fixed): {e}",
                crate::errors::limit_parameter(e.limit),
                report.duration
            )
        })
        .collect()
}

/// The drive limits of the parameters (travel bounds beyond `+-`[`UNBOUNDED_TRAVEL`]: none).
pub fn drive_limits(p: &Params) -> Result<DriveLimits, ModelError> {
    let limits = DriveLimits {
        velocity: p.velocity_limit,
        acceleration: p.acceleration_limit,
        jerk: p.jerk_limit,
        position_min: if p.position_min <= -UNBOUNDED_TRAVEL {
            f64::NEG_INFINITY
        } else {
            p.position_min
        },
        position_max: if p.position_max >= UNBOUNDED_TRAVEL {
            f64::INFINITY
        } else {
            p.position_max
        },
    };
    limits.validate().map_err(|e| limit_error(e, PLANT))?;
    Ok(limits)
}

/// `planner.timing`.
pub fn timing(p: &Params) -> Result<Timing, ModelError> {
    match p.timing.as_str() {
        "fixed" => Ok(Timing::Fixed),
        "minimal" => Ok(Timing::Minimal),
        other => Err(ModelError::parameter(
            "planner.timing",
            format!("must be \"fixed\" or \"minimal\", got {other:?}"),
        )),
    }
}

/// Plans the move of `config` under the parameters' limits and timing. `carried` is a minimal
/// move from a saved state: validated and used instead of a new search; `beam` names the
/// parameters of the beam in `config` (for the errors); `input` is what the limits hold for
/// (the series of `ff.method = flatness`, the flat output of the rigid and shaped methods).
pub fn plan(
    p: &Params,
    config: &PlannerConfig,
    carried: Option<&Move>,
    beam: BeamNames,
    input: CartInput,
) -> Result<Motion, ModelError> {
    let limits = drive_limits(p)?;
    let timing = timing(p)?;
    let mut used = None;
    let plan = match (timing, carried) {
        (Timing::Fixed, Some(_)) => {
            return Err(ModelError::State(
                "the state carries a minimal move but planner.timing = fixed".into(),
            ))
        }
        (Timing::Fixed, None) if limits == DriveLimits::default() => {
            return Ok(Motion {
                planner: Planner::new(config).map_err(|e| plan_error(e, beam))?,
                report: None,
                shape: None,
                optimizer: None,
            });
        }
        (Timing::Minimal, Some(mv)) => {
            let basis = TransitionBasis::new(&BasisConfig::default())
                .map_err(|e| ModelError::State(format!("the carried minimal move: {e}")))?;
            minimal_from_move_for(config, &limits, &Arc::new(basis), mv, input)
                .map_err(|e| ModelError::State(format!("the carried minimal move: {e}")))?
        }
        (_, None) => {
            let mut optimizer = TimeOptimizer::new(&OptimizerSettings::default())
                .map_err(|e| ModelError::Initialization(e.to_string()))?;
            let plan = plan_with_limits_for(config, &limits, timing, &mut optimizer, input)
                .map_err(|e| limit_error(e, beam))?;
            used = Some(optimizer);
            plan
        }
    };
    check_travel(&plan.planner, &limits)?;
    Ok(Motion {
        planner: plan.planner,
        report: Some(plan.report),
        shape: plan.shape,
        optimizer: used,
    })
}

/// The planned cart position at the start and at the end of the move inside the travel.
fn check_travel(planner: &Planner, limits: &DriveLimits) -> Result<(), ModelError> {
    let cfg = planner.config();
    for (what, t) in [
        (MoveEnd::Start, cfg.t0),
        (MoveEnd::Target, cfg.t0 + cfg.duration),
    ] {
        let mut f = [0.0; 1];
        planner.input_derivatives(t, &mut f);
        limits
            .check_position(what, f[0])
            .map_err(|e| limit_error(e, PLANT))?;
    }
    Ok(())
}
