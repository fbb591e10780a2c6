//! The planner's typed errors; each carries the values that caused it.

use crate::expr::ExprError;

/// Everything that can go wrong building profiles, generating functions, the bump or the plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// A user expression did not parse.
    #[error("{what}: {source}")]
    Expression {
        /// Which input (e.g. `"rho"`, `"y0"`).
        what: &'static str,
        /// The parser's diagnosis.
        source: ExprError,
    },
    /// `L` must be finite and positive.
    #[error("beam length L = {length} m must be finite and > 0")]
    BadLength {
        /// The offending value.
        length: f64,
    },
    /// `m` must be finite and non-negative.
    #[error("tip mass m = {tip_mass} kg must be finite and >= 0")]
    BadTipMass {
        /// The offending value.
        tip_mass: f64,
    },
    /// `J` must be finite and non-negative.
    #[error("tip inertia J = {tip_inertia} kg m^2 must be finite and >= 0")]
    BadTipInertia {
        /// The offending value.
        tip_inertia: f64,
    },
    /// `rho` or `EI` is not strictly positive and finite at some `x` in `[0, L]`.
    #[error("{what}({x}) = {value} (source {source_text:?}): must be finite and > 0 on [0, L]")]
    BadProfile {
        /// `"rho"` or `"EI"`.
        what: &'static str,
        /// Where.
        x: f64,
        /// The value found there.
        value: f64,
        /// The expression.
        source_text: String,
    },
    /// `rho` or `1/EI` is too rough for a Chebyshev series of the supported length.
    #[error("{what} (source {source_text:?}) is not smooth enough: its Chebyshev series on [0, L] does not converge within {max_degree} terms")]
    ProfileNotSmooth {
        /// `"rho"` or `"1/EI"`.
        what: &'static str,
        /// The expression.
        source_text: String,
        /// The largest degree tried.
        max_degree: usize,
    },
    /// The Gevrey order must lie in `(1, 2)` (and, in floating point, not too close to 1).
    #[error("Gevrey order s = {s} must lie in [{min}, 2)")]
    BadGevreyOrder {
        /// The offending value.
        s: f64,
        /// The smallest supported value.
        min: f64,
    },
    /// The transfer time must be finite and positive.
    #[error("transfer time T = {duration} s must be finite and > 0")]
    BadDuration {
        /// The offending value.
        duration: f64,
    },
    /// The start time must be finite.
    #[error("start time t0 = {t0} s must be finite")]
    BadStartTime {
        /// The offending value.
        t0: f64,
    },
    /// Too many series terms.
    #[error("N = {n_terms} series terms: supported are 0 ..= {max}")]
    BadTermCount {
        /// The offending value.
        n_terms: usize,
        /// The largest supported value.
        max: usize,
    },
    /// A flat-output trajectory (or its derivatives) is not finite where the plan uses it.
    #[error("{what}({t}) (source {source_text:?}) or one of its derivatives is not finite")]
    BadTrajectory {
        /// `"y0"` or `"yT"`.
        what: &'static str,
        /// Where (in the trajectory's own time).
        t: f64,
        /// The expression.
        source_text: String,
    },
    /// The normalizing integral of the bump did not converge.
    #[error("normalizing integral of the Gevrey bump (s = {s}, T = {duration}) did not converge")]
    BumpQuadrature {
        /// Gevrey order.
        s: f64,
        /// Duration.
        duration: f64,
    },
    /// Root finding for the natural frequencies failed.
    #[error(
        "found only {found} of {requested} natural frequencies below omega = {omega_max} rad/s"
    )]
    EigenSearch {
        /// How many were asked for.
        requested: usize,
        /// How many were found.
        found: usize,
        /// Where the search stopped.
        omega_max: f64,
    },
    /// The truncated input series has not converged: its first omitted term exceeds the last
    /// kept one or a fixed fraction of the whole (`plan::SERIES_TOLERANCE`), so `f^N` would
    /// not do the transfer.
    #[error(
        "the input series f^N has not converged for T = {duration} s, s = {s}, N = {n_terms}: the acceleration term {n_terms} reaches {last_kept:.3e} m/s^2 and the first omitted one {first_omitted:.3e} m/s^2 (acceleration scale {scale:.3e} m/s^2); lengthen T, raise s or raise N"
    )]
    SeriesDiverges {
        /// `N`.
        n_terms: usize,
        /// `T`, s.
        duration: f64,
        /// Gevrey order.
        s: f64,
        /// `max_t |c_N y^(2N+2)(t)|` over the move, m/s^2.
        last_kept: f64,
        /// `max_t |c_{N+1} y^(2N+4)(t)|` over the move, m/s^2.
        first_omitted: f64,
        /// `max_t sum_l |c_l y^(2l+2)(t)|` over the move, m/s^2.
        scale: f64,
    },
}
