//! Flatness-based motion planner for a moving non-uniform cantilever beam with a tip mass
//! (the generating-functions method of S. Chatterjee, A. Batra, V. Natarajan, "Motion planning
//! and approximate controllability of a moving cantilever beam with a tip-mass", manuscript for
//! *Automatica*, 2025, Sections 3, 4, 6; summarized in `docs/model.md`, section 7).
//!
//! - [`expr`]: user expressions of one variable, compiled to an instruction list and evaluated
//!   on `f64`, on jets and on intervals, within documented limits (no recursion anywhere).
//! - [`interval`]: outward-rounded interval evaluation and proofs over an interval (positivity
//!   of the profiles, well-definedness of the trajectories).
//! - [`jet`]: truncated Taylor arithmetic (exact derivatives, no finite differences).
//! - [`profile`]: the beam data and its validation.
//! - [`genfun`]: the generating functions `g_k`, `h_k` and the series coefficients.
//! - [`bump`]: the Gevrey bump `psi` and its derivatives.
//! - [`plan`]: the planned input `f^N`, tip motion and deflection `w(x, t)` at any time.
//! - [`chain`]: run-time commands, new moves appended to a running plan.
//! - [`eigen`]: natural frequencies of the clamped beam from the series characteristic equation.
//! - [`limits`]: drive limits (velocity, acceleration, jerk, travel) and peaks against them.
//! - [`shape`]: transition shapes with free weights (a Gevrey bump times Legendre polynomials).
//! - [`lp`]: a dense dual simplex for linear programs with few variables and many rows.
//! - [`mintime`]: the shortest move within the limits, exactly at rest.
//! - [`motion_table`]: a running motion interpolated until it rests (a command's search).
//! - [`timing`]: fixed or minimal timing of a planner configuration under drive limits.
//! - [`shaper`]: ZV / ZVD input shapers (the comparison the minimal-time moves are judged by).
//! - [`unit_table`]: the planned outputs of a unit step, interpolated (the fast evaluation).
#![forbid(unsafe_code)]

pub mod bump;
pub mod chain;
mod cheb;
mod compile;
pub mod eigen;
pub mod error;
pub mod expr;
pub mod genfun;
pub mod interval;
pub mod jet;
pub mod limits;
pub mod lp;
pub mod mintime;
pub mod motion_table;
pub mod plan;
pub mod profile;
mod program;
pub mod real;
pub mod shape;
pub mod shaper;
pub mod timing;
pub mod unit_table;

pub use bump::GevreyBump;
pub use chain::{
    ChainError, ChainState, Checkpoint, CombinedExceeded, MoveChain, MoveStatus, Step,
};
pub use eigen::natural_frequencies;
pub use error::{PlanError, PlanInput};
pub use expr::{Expr, ExprError};
pub use genfun::GeneratingFunctions;
pub use jet::Jet;
pub use limits::{DriveLimits, Exceeded, Limit, LimitError, LimitReport, MoveEnd, Peak, Peaks};
pub use mintime::{Base, MinimalMove, MoveRequest, OptimizerSettings, TimeOptimizer};
pub use motion_table::MotionTable;
pub use plan::{Horizon, PlanSample, PlannedState, Planner, PlannerConfig, SeriesTail};
pub use profile::BeamProfile;
pub use shape::{BasisConfig, Move, Transition, TransitionBasis};
pub use timing::{
    minimal_from_move, minimal_from_move_for, plan_with_limits, plan_with_limits_for, CartInput,
    MotionPlan, Timing,
};
pub use unit_table::UnitTable;
