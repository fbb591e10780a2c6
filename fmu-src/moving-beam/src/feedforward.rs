//! `ff.method`: how the planned cart motion is made from the planner's flat output `y`.
//!
//! - `flatness` (the default): the paper's series `f^N = sum_l c_l y^(2l)` (eq. 4.3), which
//!   moves the planner model's beam exactly to rest.
//! - `rigid`: the cart follows `y` itself (the series cut to `c_0 = 1`): no compensation of the
//!   beam's flexibility.
//! - `zv`, `zvd`, `ei`: `y` convolved with the classic input shapers (N. C. Singer, W. P.
//!   Seering, ASME J. Dyn. Syst. Meas. Control 112(1):76-82, 1990; W. Singhose, S. Derezinski,
//!   N. Singer, J. Guidance Control Dyn. 19(2):385-391, 1996) designed on the planner model's
//!   first `ff.shapedModes` natural frequencies (several modes by convolution) with
//!   `beam.damping` as the design damping ratio; the move lasts the shaper's length longer.
//!
//! The shaped methods need a rest-to-rest move (constant `planner.y0` and `planner.yT`) and an
//! experiment that starts before it; each is refused at initialization naming `ff.method`.
//! With the rigid and shaped methods the drive limits and `planner.timing = minimal` hold for
//! the flat output's step `y` ([`planner::CartInput::FlatOutput`]: the minimal move is the
//! shortest `y` within the limits, the report's peaks are `y`'s): a shaped cart motion `sum_i
//! A_i y(t - t_i)` has positive amplitudes with sum 1, so each of its derivatives is a convex
//! combination of `y`'s and stays within every limit `y` respects (its peaks may be lower; the
//! shaped move is not the shortest shaped motion within the limits, only a bound on it). The
//! travel holds for the same reason when `y` keeps it.

use crate::variables::Params;
use fmu_core::ModelError;
use planner::shaper::{Shaper, ShaperKind};
use planner::{CartInput, PlannerConfig};

/// The parameter of the method.
pub const METHOD: &str = "ff.method";
/// The parameter of the number of shaped modes.
pub const SHAPED_MODES: &str = "ff.shapedModes";

/// A feedforward method other than the flatness-based one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Method {
    Flatness,
    Rigid,
    Shaped(ShaperKind),
}

fn method(name: &str) -> Result<Method, ModelError> {
    match name {
        "flatness" => Ok(Method::Flatness),
        "rigid" => Ok(Method::Rigid),
        other => other.parse().map(Method::Shaped).map_err(|_| {
            ModelError::parameter(
                METHOD,
                format!("must be flatness, rigid, zv, zvd or ei, got {other:?}"),
            )
        }),
    }
}

/// What the drive limits hold for with `ff.method`: the series for `flatness`, the flat output
/// for the others (see the module documentation).
pub fn cart_input(p: &Params) -> Result<CartInput, ModelError> {
    Ok(match method(&p.ff_method)? {
        Method::Flatness => CartInput::Series,
        Method::Rigid | Method::Shaped(_) => CartInput::FlatOutput,
    })
}

/// The input shaper of `ff.method` (`None` for `flatness`, [`Shaper::identity`] for `rigid`),
/// designed on the first `ff.shapedModes` of `mode_omegas` (rad/s, the planner model's natural
/// frequencies), after checking that the method fits the move.
pub fn shaper(
    p: &Params,
    config: &PlannerConfig,
    start_time: f64,
    mode_omegas: &[f64],
) -> Result<Option<Shaper>, ModelError> {
    let kind = match method(&p.ff_method)? {
        Method::Flatness => return Ok(None),
        Method::Rigid => None,
        Method::Shaped(kind) => Some(kind),
    };
    let refuse = |why: &str| {
        Err(ModelError::parameter(
            METHOD,
            format!("{:?} {why}", p.ff_method),
        ))
    };
    if config.y0.as_constant().is_none() || config.yt.as_constant().is_none() {
        return refuse("needs a rest-to-rest move: constant planner.y0 and planner.yT");
    }
    if start_time > config.t0 {
        return refuse("needs the experiment to start at or before the move (planner.t0)");
    }
    let Some(kind) = kind else {
        return Ok(Some(Shaper::identity()));
    };
    let k = usize::try_from(p.shaped_modes).unwrap_or(0);
    if k == 0 || k > mode_omegas.len() {
        return Err(ModelError::parameter(
            SHAPED_MODES,
            format!(
                "must lie in [1, {}] (the planner model's modes), got {}",
                mode_omegas.len(),
                p.shaped_modes
            ),
        ));
    }
    Shaper::for_modes(kind, &mode_omegas[..k], p.damping)
        .map(Some)
        .map_err(|e| ModelError::parameter(METHOD, e))
}
