//! The variable table of `MovingCantileverBeam`: one declaration per variable, the one source of
//! truth for the getters and setters, the start values the instance begins with,
//! `modelDescription.xml`, the documentation page and the GUID.
//!
//! A parameter is a line of [`Params`] (its field, name, value reference, description, type
//! and start value); any other variable is one row with the function that computes it. The
//! order is the XML order: parameters, inputs, outputs, calculated parameters.

use crate::motion::UNBOUNDED_TRAVEL;
use crate::MovingBeam;
use beam::PlantConfig;
use fmu_core::{
    Access, ArrayVariable, DefaultExperiment, Kind, ModelDefinition, ModelInfo, RealAccess, Unit,
    Variable,
};
use planner::plan::MAX_TERMS;

/// Value references of the inputs (the outputs' `dependencies` name them).
pub mod vr {
    /// `cart.position`
    pub const CART_POSITION: u32 = 40;
    /// `cart.velocity`
    pub const CART_VELOCITY: u32 = 41;
    /// `cart.acceleration`
    pub const CART_ACCELERATION: u32 = 42;
    /// `cmd.position`
    pub const CMD_POSITION: u32 = 43;
    /// `modal.eta1`; `modal.etaK` is `ETA + K - 1`.
    pub const ETA: u32 = 300;
    /// `modal.etaDot1`; `modal.etaDotK` is `ETA_DOT + K - 1`.
    pub const ETA_DOT: u32 = 340;
    /// `der(modal.etaDot1)`; `der(modal.etaDotK)` is `ETA_DDOT + K - 1`.
    pub const ETA_DDOT: u32 = 380;
}

/// Most modes the Model Exchange interface integrates: the modelDescription declares
/// `2 ME_MODES` continuous states (`modal.etaK`, `modal.etaDotK`, `K = 1..=ME_MODES`), a fixed
/// count; the states of modes beyond `model.modes` are held at 0 (derivative 0, values set
/// ignored), and a Model Exchange instance with `model.modes > ME_MODES` is refused at exit of
/// initialization naming `model.modes`. Co-Simulation has no such limit.
pub const ME_MODES: usize = 32;

/// Points of the `shape.w*` and `shape.v*` outputs: `x = i L / SHAPE_INTERVALS`,
/// `i = 0 ..= SHAPE_INTERVALS`.
pub const SHAPE_INTERVALS: usize = 10;
/// Number of `beam.omegaK` calculated parameters.
pub const OMEGAS: usize = 5;
/// Default `model.elements`: 0 selects the discretization's own default (fem: one element of
/// degree `model.degree`; fd: the paper's grid step 1/600 m).
pub const AUTO_ELEMENTS: i32 = 0;
/// Largest discretization (degrees of freedom) the FMU builds: the dense eigen-solution of a
/// 1500-DOF model takes seconds and 100 MB; a larger request is refused at initialization
/// instead of exhausting the importer's memory.
pub const MAX_DOFS: usize = 1500;
/// The paper's finite-difference grid step (Sec. 6.1), m.
pub const PAPER_FD_STEP: f64 = 1.0 / 600.0;
/// Number of `plannerModel.omegaK` calculated parameters.
pub const PLANNER_OMEGAS: usize = 3;

/// The paper's beam (Sec. 6), the start values of both `beam.*` and `plannerModel.*`: length,
/// m; tip mass, kg; tip rotary inertia, kg m^2; `rho(x)`, kg/m; `EI(x)`, N m^2.
mod paper_beam {
    pub const LENGTH: f64 = 0.5;
    pub const TIP_MASS: f64 = 0.4;
    pub const TIP_INERTIA: f64 = 1.86e-4;
    pub const RHO: &str = "0.11*(1+3*x)";
    pub const EI: &str = "0.29*(1+3*x)";
}

const fn real(start: f64, unit: &'static str) -> Kind {
    Kind::real(Some(start), Some(unit))
}

/// A Real that must be `>= 0`.
const fn rate(unit: &'static str) -> Kind {
    Kind::Real {
        start: Some(0.0),
        unit: Some(unit),
        min: Some(0.0),
        max: None,
    }
}

const fn string(start: &'static str) -> Kind {
    Kind::String { start: Some(start) }
}

const fn boolean(start: bool) -> Kind {
    Kind::Boolean { start: Some(start) }
}

const fn integer(start: i32, min: i32, max: i32) -> Kind {
    Kind::Integer {
        start: Some(start),
        min: Some(min),
        max: Some(max),
    }
}

const fn param(name: &'static str, vr: u32, description: &'static str, kind: Kind) -> Variable {
    Variable::parameter(name, vr, description, kind)
}

const fn input(
    name: &'static str,
    vr: u32,
    description: &'static str,
    unit: &'static str,
) -> Variable {
    Variable::real_input(name, vr, description, 0.0, unit)
}

const fn output(
    name: &'static str,
    vr: u32,
    description: &'static str,
    unit: Option<&'static str>,
    dependencies: &'static [u32],
) -> Variable {
    Variable::real_output(name, vr, description, unit, dependencies)
}

/// A discrete Real input (a value that changes only at communication points).
const fn discrete_input(
    name: &'static str,
    vr: u32,
    description: &'static str,
    unit: &'static str,
) -> Variable {
    Variable {
        variability: fmu_core::Variability::Discrete,
        ..Variable::real_input(name, vr, description, 0.0, unit)
    }
}

/// An Integer output, `variability = discrete`, `initial = calculated`, on no input.
const fn integer_output(name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable {
        name,
        value_reference: vr,
        description,
        causality: fmu_core::Causality::Output,
        variability: fmu_core::Variability::Discrete,
        initial: Some(fmu_core::Initial::Calculated),
        kind: Kind::Integer {
            start: None,
            min: None,
            max: None,
        },
        dependencies: &[],
        derivative: None,
    }
}

/// A Boolean output, `variability = discrete`, `initial = calculated`, on no input.
const fn boolean_output(name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable {
        name,
        value_reference: vr,
        description,
        causality: fmu_core::Causality::Output,
        variability: fmu_core::Variability::Discrete,
        initial: Some(fmu_core::Initial::Calculated),
        kind: Kind::Boolean { start: None },
        dependencies: &[],
        derivative: None,
    }
}

const fn omega(name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable::calculated_parameter(name, vr, description, "rad/s")
}

/// A continuous state or state derivative of Model Exchange (a continuous Real local).
const fn state(name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable::continuous_local(name, vr, description, None)
}

/// `inputs` followed by the value references of the `ME_MODES` states from each of `bases`.
const fn with_states<const N: usize>(inputs: &[u32], bases: &[u32]) -> [u32; N] {
    let mut out = [0u32; N];
    let mut i = 0;
    while i < inputs.len() {
        out[i] = inputs[i];
        i += 1;
    }
    let mut b = 0;
    while b < bases.len() {
        let mut k = 0;
        while k < ME_MODES {
            out[i] = bases[b] + k as u32;
            i += 1;
            k += 1;
        }
        b += 1;
    }
    assert!(i == N, "with_states: N must be the number of dependencies");
    out
}

/// Inputs an output may depend on algebraically (when the cart is driven from the inputs).
const POS_ACC: &[u32] = &[vr::CART_POSITION, vr::CART_ACCELERATION];
const VEL_ACC: &[u32] = &[vr::CART_VELOCITY, vr::CART_ACCELERATION];
const ACC: &[u32] = &[vr::CART_ACCELERATION];
const POS: &[u32] = &[vr::CART_POSITION];
const VEL: &[u32] = &[vr::CART_VELOCITY];
const ALL: &[u32] = &[vr::CART_POSITION, vr::CART_VELOCITY, vr::CART_ACCELERATION];
const NONE: &[u32] = &[];
/// The same with the continuous states the output depends on (the knowns of Model Exchange in
/// Continuous-Time Mode): the modal coordinates, velocities, or both.
const POS_ACC_Q: &[u32] = &with_states::<{ 2 + ME_MODES }>(POS_ACC, &[vr::ETA]);
const VEL_ACC_QD: &[u32] = &with_states::<{ 2 + ME_MODES }>(VEL_ACC, &[vr::ETA_DOT]);
const ACC_Q: &[u32] = &with_states::<{ 1 + ME_MODES }>(ACC, &[vr::ETA]);
const ACC_BOTH: &[u32] = &with_states::<{ 1 + 2 * ME_MODES }>(ACC, &[vr::ETA, vr::ETA_DOT]);
const BOTH: &[u32] = &with_states::<{ 2 * ME_MODES }>(NONE, &[vr::ETA, vr::ETA_DOT]);
const ALL_BOTH: &[u32] = &with_states::<{ 3 + 2 * ME_MODES }>(ALL, &[vr::ETA, vr::ETA_DOT]);
const VEL_QD: &[u32] = &with_states::<{ 1 + ME_MODES }>(VEL, &[vr::ETA_DOT]);

fmu_core::variable_table! {
    model MovingBeam;
    /// Every parameter, as the importer set it (the start values until then).
    #[derive(Debug, Clone, PartialEq)]
    pub struct Params in params {
        /// `beam.L`, m.
        length: f64 = param("beam.L", 0, "Beam length L", real(paper_beam::LENGTH, "m"));
        /// `beam.tipMass`, kg.
        tip_mass: f64 = param("beam.tipMass", 1, "Tip mass m at x = 0", real(paper_beam::TIP_MASS, "kg"));
        /// `beam.tipInertia`, kg m^2.
        tip_inertia: f64 = param("beam.tipInertia", 2, "Rotary inertia J of the tip mass", real(paper_beam::TIP_INERTIA, "kg.m2"));
        /// `beam.rho`, an expression in `x` (kg/m).
        rho: String = param("beam.rho", 10, "Mass per length rho(x) in kg/m, an expression in x (m)", string(paper_beam::RHO));
        /// `beam.EI`, an expression in `x` (N m^2).
        ei: String = param("beam.EI", 11, "Flexural rigidity EI(x) in N.m2, an expression in x (m)", string(paper_beam::EI));
        /// `beam.damping`, the modal damping ratio of every mode.
        damping: f64 = param("beam.damping", 3, "Modal damping ratio of every mode, in [0, 1)", Kind::real(Some(0.0), None));
        /// `model.discretization`: `fem` or `fd`.
        discretization: String = param("model.discretization", 12, "Spatial model: fem (high-order finite elements) or fd (the paper's finite differences)", string("fem"));
        /// `model.elements` (0: the discretization's default).
        elements: i32 = param("model.elements", 20, "fem elements or fd grid intervals; 0 = default (fem: 1 element, fd: grid step 1/600 m)", integer(AUTO_ELEMENTS, 0, MAX_DOFS as i32));
        /// `model.degree`.
        degree: i32 = param("model.degree", 21, "Polynomial degree of the fem elements (3 = Hermite cubics)", integer(PlantConfig::DEFAULT_DEGREE as i32, 3, 80));
        /// `model.modes`.
        modes: i32 = param("model.modes", 22, "Retained modes", integer(PlantConfig::DEFAULT_MODES as i32, 1, MAX_DOFS as i32));
        /// `model.staticCorrection`.
        static_correction: bool = param("model.staticCorrection", 30, "Mode-acceleration correction of the truncated modes", boolean(true));
        /// `planner.drivesCart`.
        drives_cart: bool = param("planner.drivesCart", 31, "true: the cart follows the planned f exactly; false: the cart motion comes from the cart.* inputs", boolean(true));
        /// `planner.t0`, s.
        t0: f64 = param("planner.t0", 4, "Start of the move", real(0.0, "s"));
        /// `planner.T`, s.
        duration: f64 = param("planner.T", 5, "Duration of the move", real(3.0, "s"));
        /// `planner.s`.
        s: f64 = param("planner.s", 6, "Gevrey order of the bump, in [1.05, 2)", Kind::real(Some(1.5), None));
        /// `planner.N`.
        n_terms: i32 = param("planner.N", 23, "Series terms of the planned input f^N", integer(10, 0, MAX_TERMS as i32));
        /// `planner.y0`, an expression in `t`.
        y0: String = param("planner.y0", 13, "Flat output before the move, an expression in t (s), evaluated at t - t0", string("0.3"));
        /// `planner.yT`, an expression in `t`.
        yt: String = param("planner.yT", 14, "Flat output after the move, an expression in t (s), evaluated at t - t0 - T", string("0"));
        /// `planner.timing`: `fixed` or `minimal`.
        timing: String = param("planner.timing", 55, "fixed: the move lasts planner.T with the Gevrey shape; minimal: the shortest move whose planned cart motion respects every limits.* (its shape and duration are the planner's, planner.T is not used)", string("fixed"));
        /// `planner.schedule`: run-time commands given in advance, `"t1:y1; t2:y2; ..."`
        /// (time s : target m), strictly increasing times from the start time, targets inside
        /// the travel; empty: none (`crate::commands`).
        schedule: String = param("planner.schedule", 56, "Commands given in advance, \"t1:y1; t2:y2; ...\" (s : m): at each time a new move starts from the current planned motion to rest at the target, lasting planner.T (planner.timing = fixed) or the shortest within limits.* with the running moves (minimal); needs a constant planner.yT; empty = none", string(""));
        /// `limits.velocity`, m/s (0: none).
        velocity_limit: f64 = param("limits.velocity", 50, "Largest |velocity| of the planned cart motion; 0 = no limit", rate("m/s"));
        /// `limits.acceleration`, m/s^2 (0: none).
        acceleration_limit: f64 = param("limits.acceleration", 51, "Largest |acceleration| of the planned cart motion; 0 = no limit", rate("m/s2"));
        /// `limits.jerk`, m/s^3 (0: none).
        jerk_limit: f64 = param("limits.jerk", 52, "Largest |jerk| of the planned cart motion; 0 = no limit", rate("m/s3"));
        /// `limits.positionMin`, m (at or below `-UNBOUNDED_TRAVEL`: none).
        position_min: f64 = param("limits.positionMin", 53, "Smallest cart position of the planned motion (travel); -1e300 or below = unbounded", real(-UNBOUNDED_TRAVEL, "m"));
        /// `limits.positionMax`, m (at or above `UNBOUNDED_TRAVEL`: none).
        position_max: f64 = param("limits.positionMax", 54, "Largest cart position of the planned motion (travel); 1e300 or above = unbounded", real(UNBOUNDED_TRAVEL, "m"));
        /// `probe.x`, m.
        probe_x: f64 = param("probe.x", 7, "Position of the displacement probe probe.w", real(0.25, "m"));
        /// `ff.method`: `flatness`, `rigid`, `zv`, `zvd` or `ei`.
        ff_method: String = param("ff.method", 76, "Feedforward: flatness (the paper's series), rigid (the cart follows the flat output), or the flat output shaped by zv, zvd or ei designed on the planner model's first ff.shapedModes modes", string("flatness"));
        /// `ff.shapedModes`: modes the input shapers are designed on.
        shaped_modes: i32 = param("ff.shapedModes", 77, "Modes of the planner model the zv, zvd and ei shapers are designed on (convolved)", integer(1, 1, MAX_DOFS as i32));
        /// `plannerModel.sameAsBeam`: the planner plans for the plant's beam (`beam.*`) or for
        /// the `plannerModel.*` beam (a model mismatch; the plant always uses `beam.*`).
        planner_same: bool = param("plannerModel.sameAsBeam", 70, "true: the planner plans for the plant's beam.*; false: for the plannerModel.* beam (the plant always uses beam.*)", boolean(true));
        /// `plannerModel.L`, m.
        pm_length: f64 = param("plannerModel.L", 71, "Beam length L the planner assumes (plannerModel.sameAsBeam = false)", real(paper_beam::LENGTH, "m"));
        /// `plannerModel.tipMass`, kg.
        pm_tip_mass: f64 = param("plannerModel.tipMass", 72, "Tip mass m the planner assumes (plannerModel.sameAsBeam = false)", real(paper_beam::TIP_MASS, "kg"));
        /// `plannerModel.tipInertia`, kg m^2.
        pm_tip_inertia: f64 = param("plannerModel.tipInertia", 73, "Rotary inertia J of the tip mass the planner assumes (plannerModel.sameAsBeam = false)", real(paper_beam::TIP_INERTIA, "kg.m2"));
        /// `plannerModel.rho`, an expression in `x` (kg/m).
        pm_rho: String = param("plannerModel.rho", 74, "Mass per length rho(x) in kg/m the planner assumes, an expression in x (m) (plannerModel.sameAsBeam = false)", string(paper_beam::RHO));
        /// `plannerModel.EI`, an expression in `x` (N m^2).
        pm_ei: String = param("plannerModel.EI", 75, "Flexural rigidity EI(x) in N.m2 the planner assumes, an expression in x (m) (plannerModel.sameAsBeam = false)", string(paper_beam::EI));
    }
    pub static VARIABLES;
    pub static ACCESS = [
        input("cart.position", vr::CART_POSITION, "Cart position when planner.drivesCart = false", "m")
            => Access::Real(RealAccess::new(|m: &MovingBeam| Ok(m.cart.value(0)))
                .settable(|m: &mut MovingBeam, x| { m.cart.set(0, x); Ok(()) })),
        input("cart.velocity", vr::CART_VELOCITY, "Cart velocity when planner.drivesCart = false", "m/s")
            => Access::Real(RealAccess::new(|m: &MovingBeam| Ok(m.cart.value(1)))
                .settable(|m: &mut MovingBeam, x| { m.cart.set(1, x); Ok(()) })),
        input("cart.acceleration", vr::CART_ACCELERATION, "Cart acceleration when planner.drivesCart = false (drives the dynamics; its first and second time derivatives may be set as input derivatives)", "m/s2")
            => Access::Real(RealAccess::new(|m: &MovingBeam| Ok(m.cart.value(2)))
                .settable(|m: &mut MovingBeam, x| { m.cart.set(2, x); Ok(()) })
                .input_derivatives(MovingBeam::set_acceleration_derivative)),
        discrete_input("cmd.position", vr::CMD_POSITION, "Commanded position: from the first time it is set, each change of value at a communication point starts a new move from the current planned motion to rest at it, lasting planner.T (planner.timing = fixed) or the shortest within limits.* (minimal); outside limits.positionMin/Max: ignored with a warning", "m")
            => Access::Real(RealAccess::new(|m: &MovingBeam| Ok(m.command.unwrap_or(0.0)))
                .settable(MovingBeam::set_command)),
        output("drive.position", 100, "Cart position actually applied", Some("m"), POS)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|_, c| c.position))
                .derivatives(|m: &MovingBeam, k| m.drive_derivative(k as usize))),
        output("drive.velocity", 101, "Cart velocity actually applied", Some("m/s"), VEL)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|_, c| c.velocity))
                .derivatives(|m: &MovingBeam, k| m.drive_derivative(1 + k as usize))),
        output("drive.acceleration", 102, "Cart acceleration actually applied", Some("m/s2"), ACC)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|_, c| c.acceleration))
                .derivatives(|m: &MovingBeam, k| m.drive_derivative(2 + k as usize))),
        output("ff.position", 103, "Planned feedforward f^N", Some("m"), NONE)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.simulated(|s| s.ff()[0]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(k as usize))),
        output("ff.velocity", 104, "Planned feedforward velocity", Some("m/s"), NONE)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.simulated(|s| s.ff()[1]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(1 + k as usize))),
        output("ff.acceleration", 105, "Planned feedforward acceleration", Some("m/s2"), NONE)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.simulated(|s| s.ff()[2]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(2 + k as usize))),
        output("ff.jerk", 139, "Planned feedforward jerk", Some("m/s3"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.ff()[3])),
        output("ff.tipPosition", 106, "Planned tip position w(0, t)", Some("m"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.ff_tip()[0])),
        output("ff.tipRotation", 107, "Planned tip rotation w_x(0, t)", Some("rad"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.ff_tip()[1])),
        output("tip.position", 108, "Simulated tip position w(0, t)", Some("m"), POS_ACC_Q)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_position(&s.state, c))),
        output("tip.velocity", 109, "Simulated tip velocity w_t(0, t)", Some("m/s"), VEL_ACC_QD)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_velocity(&s.state, c))),
        output("tip.rotation", 110, "Simulated tip rotation w_x(0, t)", Some("rad"), ACC_Q)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_rotation(&s.state, c))),
        output("base.force", 111, "Force the cart exerts on the beam, positive along +w", Some("N"), ACC_BOTH)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.base_force(&s.state, c))),
        output("base.moment", 112, "Bending moment EI w_xx at the clamp", Some("N.m"), ACC_BOTH)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.base_moment(&s.state, c))),
        output("beam.vibrationEnergy", 113, "Energy of the motion relative to the cart", Some("J"), BOTH)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.plant.vibration_energy(&s.state))),
        output("probe.w", 114, "Displacement w(probe.x, t)", Some("m"), POS_ACC_Q)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.probe.w(&s.state, c))),
        output("beam.normH2", 115, "H2(0, L) norm of w(., t): sqrt(int w^2 + w_x^2 + w_xx^2 dx) in SI units (the paper's residual measure)", None, ALL_BOTH)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.norms(c).w_h2)),
        output("beam.velocityNormL2", 116, "L2(0, L) norm of w_t(., t): sqrt(int w_t^2 dx) in SI units (the paper's residual measure)", None, ALL_BOTH)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.norms(c).wt_l2)),
        output("shape.w0", 117, "w at x = 0 (tip)", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(0)),
        output("shape.w1", 118, "w at x = L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(1)),
        output("shape.w2", 119, "w at x = 2L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(2)),
        output("shape.w3", 120, "w at x = 3L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(3)),
        output("shape.w4", 121, "w at x = 4L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(4)),
        output("shape.w5", 122, "w at x = 5L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(5)),
        output("shape.w6", 123, "w at x = 6L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(6)),
        output("shape.w7", 124, "w at x = 7L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(7)),
        output("shape.w8", 125, "w at x = 8L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(8)),
        output("shape.w9", 126, "w at x = 9L/10", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(9)),
        output("shape.w10", 127, "w at x = L (clamp)", Some("m"), POS_ACC_Q) => Access::real(|m: &MovingBeam| m.shape_w(10)),
        output("shape.v0", 128, "w_t at x = 0 (tip)", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(0)),
        output("shape.v1", 129, "w_t at x = L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(1)),
        output("shape.v2", 130, "w_t at x = 2L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(2)),
        output("shape.v3", 131, "w_t at x = 3L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(3)),
        output("shape.v4", 132, "w_t at x = 4L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(4)),
        output("shape.v5", 133, "w_t at x = 5L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(5)),
        output("shape.v6", 134, "w_t at x = 6L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(6)),
        output("shape.v7", 135, "w_t at x = 7L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(7)),
        output("shape.v8", 136, "w_t at x = 8L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(8)),
        output("shape.v9", 137, "w_t at x = 9L/10", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(9)),
        output("shape.v10", 138, "w_t at x = L (clamp)", Some("m/s"), VEL_QD) => Access::real(|m: &MovingBeam| m.shape_v(10)),
        output("move.duration", 140, "Duration of the latest move started (the planner.* move before any command): planner.T, or that move's minimal duration (planner.timing = minimal), plus the input shaper's length (ff.method = zv, zvd, ei)", Some("s"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.move_status().duration)),
        output("move.target", 143, "Position the moves started so far come to rest at (the last command's target, or planner.yT's value)", Some("m"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.move_status().target)),
        output("move.remaining", 145, "Time until the last running move ends (0 at rest)", Some("s"), NONE)
            => Access::real(|m: &MovingBeam| m.simulated(|s| s.move_status().remaining)),
        boolean_output("limits.exceeded", 141, "The planned cart motion exceeds a limits.* (planner.timing = fixed): the planner.* move's (a warning at initialization names each), or from a command on, that command's move with the moves running then (a warning when it starts)")
            => Access::boolean(|m: &MovingBeam| Ok(m.sim.as_ref().is_some_and(|s| s.motion_limits_exceeded()))),
        boolean_output("move.active", 142, "A move is running (the planner.* move, or a command's)")
            => Access::boolean(|m: &MovingBeam| Ok(m.sim.as_ref().is_some_and(|s| s.move_status().active))),
        integer_output("move.count", 144, "Moves started so far: the planner.* move (unless planner.y0 and planner.yT are the same constant) and every command")
            => Access::integer(|m: &MovingBeam| Ok(m.sim.as_ref().map_or(0, |s| i32::try_from(s.move_status().count).unwrap_or(i32::MAX)))),
        omega("beam.omega1", 200, "First natural frequency of the clamped beam") => Access::real(|m: &MovingBeam| m.omega(0)),
        omega("beam.omega2", 201, "Second natural frequency of the clamped beam") => Access::real(|m: &MovingBeam| m.omega(1)),
        omega("beam.omega3", 202, "Third natural frequency of the clamped beam") => Access::real(|m: &MovingBeam| m.omega(2)),
        omega("beam.omega4", 203, "Fourth natural frequency of the clamped beam") => Access::real(|m: &MovingBeam| m.omega(3)),
        omega("beam.omega5", 204, "Fifth natural frequency of the clamped beam") => Access::real(|m: &MovingBeam| m.omega(4)),
        omega("plannerModel.omega1", 210, "First natural frequency of the beam the planner plans for (beam.omega1 unless plannerModel.sameAsBeam = false)") => Access::real(|m: &MovingBeam| m.planner_omega(0)),
        omega("plannerModel.omega2", 211, "Second natural frequency of the beam the planner plans for (beam.omega2 unless plannerModel.sameAsBeam = false)") => Access::real(|m: &MovingBeam| m.planner_omega(1)),
        omega("plannerModel.omega3", 212, "Third natural frequency of the beam the planner plans for (beam.omega3 unless plannerModel.sameAsBeam = false)") => Access::real(|m: &MovingBeam| m.planner_omega(2)),
        state("modal.eta1", vr::ETA, "Modal coordinate eta_1 of mode 1 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<0>),
        state("modal.eta2", vr::ETA + 1, "Modal coordinate eta_2 of mode 2 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<1>),
        state("modal.eta3", vr::ETA + 2, "Modal coordinate eta_3 of mode 3 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<2>),
        state("modal.eta4", vr::ETA + 3, "Modal coordinate eta_4 of mode 4 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<3>),
        state("modal.eta5", vr::ETA + 4, "Modal coordinate eta_5 of mode 5 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<4>),
        state("modal.eta6", vr::ETA + 5, "Modal coordinate eta_6 of mode 6 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<5>),
        state("modal.eta7", vr::ETA + 6, "Modal coordinate eta_7 of mode 7 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<6>),
        state("modal.eta8", vr::ETA + 7, "Modal coordinate eta_8 of mode 8 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<7>),
        state("modal.eta9", vr::ETA + 8, "Modal coordinate eta_9 of mode 9 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<8>),
        state("modal.eta10", vr::ETA + 9, "Modal coordinate eta_10 of mode 10 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<9>),
        state("modal.eta11", vr::ETA + 10, "Modal coordinate eta_11 of mode 11 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<10>),
        state("modal.eta12", vr::ETA + 11, "Modal coordinate eta_12 of mode 12 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<11>),
        state("modal.eta13", vr::ETA + 12, "Modal coordinate eta_13 of mode 13 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<12>),
        state("modal.eta14", vr::ETA + 13, "Modal coordinate eta_14 of mode 14 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<13>),
        state("modal.eta15", vr::ETA + 14, "Modal coordinate eta_15 of mode 15 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<14>),
        state("modal.eta16", vr::ETA + 15, "Modal coordinate eta_16 of mode 16 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<15>),
        state("modal.eta17", vr::ETA + 16, "Modal coordinate eta_17 of mode 17 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<16>),
        state("modal.eta18", vr::ETA + 17, "Modal coordinate eta_18 of mode 18 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<17>),
        state("modal.eta19", vr::ETA + 18, "Modal coordinate eta_19 of mode 19 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<18>),
        state("modal.eta20", vr::ETA + 19, "Modal coordinate eta_20 of mode 20 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<19>),
        state("modal.eta21", vr::ETA + 20, "Modal coordinate eta_21 of mode 21 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<20>),
        state("modal.eta22", vr::ETA + 21, "Modal coordinate eta_22 of mode 22 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<21>),
        state("modal.eta23", vr::ETA + 22, "Modal coordinate eta_23 of mode 23 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<22>),
        state("modal.eta24", vr::ETA + 23, "Modal coordinate eta_24 of mode 24 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<23>),
        state("modal.eta25", vr::ETA + 24, "Modal coordinate eta_25 of mode 25 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<24>),
        state("modal.eta26", vr::ETA + 25, "Modal coordinate eta_26 of mode 26 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<25>),
        state("modal.eta27", vr::ETA + 26, "Modal coordinate eta_27 of mode 27 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<26>),
        state("modal.eta28", vr::ETA + 27, "Modal coordinate eta_28 of mode 28 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<27>),
        state("modal.eta29", vr::ETA + 28, "Modal coordinate eta_29 of mode 29 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<28>),
        state("modal.eta30", vr::ETA + 29, "Modal coordinate eta_30 of mode 30 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<29>),
        state("modal.eta31", vr::ETA + 30, "Modal coordinate eta_31 of mode 31 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<30>),
        state("modal.eta32", vr::ETA + 31, "Modal coordinate eta_32 of mode 32 (mass-normalized mode, sqrt(kg).m); a Model Exchange state, 0 beyond model.modes") => Access::real(MovingBeam::modal_eta::<31>),
        state("modal.etaDot1", vr::ETA_DOT, "Modal velocity eta_1' = der(modal.eta1); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA).depending(&[340]) => Access::real(MovingBeam::modal_eta_dot::<0>),
        state("modal.etaDot2", vr::ETA_DOT + 1, "Modal velocity eta_2' = der(modal.eta2); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 1).depending(&[341]) => Access::real(MovingBeam::modal_eta_dot::<1>),
        state("modal.etaDot3", vr::ETA_DOT + 2, "Modal velocity eta_3' = der(modal.eta3); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 2).depending(&[342]) => Access::real(MovingBeam::modal_eta_dot::<2>),
        state("modal.etaDot4", vr::ETA_DOT + 3, "Modal velocity eta_4' = der(modal.eta4); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 3).depending(&[343]) => Access::real(MovingBeam::modal_eta_dot::<3>),
        state("modal.etaDot5", vr::ETA_DOT + 4, "Modal velocity eta_5' = der(modal.eta5); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 4).depending(&[344]) => Access::real(MovingBeam::modal_eta_dot::<4>),
        state("modal.etaDot6", vr::ETA_DOT + 5, "Modal velocity eta_6' = der(modal.eta6); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 5).depending(&[345]) => Access::real(MovingBeam::modal_eta_dot::<5>),
        state("modal.etaDot7", vr::ETA_DOT + 6, "Modal velocity eta_7' = der(modal.eta7); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 6).depending(&[346]) => Access::real(MovingBeam::modal_eta_dot::<6>),
        state("modal.etaDot8", vr::ETA_DOT + 7, "Modal velocity eta_8' = der(modal.eta8); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 7).depending(&[347]) => Access::real(MovingBeam::modal_eta_dot::<7>),
        state("modal.etaDot9", vr::ETA_DOT + 8, "Modal velocity eta_9' = der(modal.eta9); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 8).depending(&[348]) => Access::real(MovingBeam::modal_eta_dot::<8>),
        state("modal.etaDot10", vr::ETA_DOT + 9, "Modal velocity eta_10' = der(modal.eta10); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 9).depending(&[349]) => Access::real(MovingBeam::modal_eta_dot::<9>),
        state("modal.etaDot11", vr::ETA_DOT + 10, "Modal velocity eta_11' = der(modal.eta11); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 10).depending(&[350]) => Access::real(MovingBeam::modal_eta_dot::<10>),
        state("modal.etaDot12", vr::ETA_DOT + 11, "Modal velocity eta_12' = der(modal.eta12); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 11).depending(&[351]) => Access::real(MovingBeam::modal_eta_dot::<11>),
        state("modal.etaDot13", vr::ETA_DOT + 12, "Modal velocity eta_13' = der(modal.eta13); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 12).depending(&[352]) => Access::real(MovingBeam::modal_eta_dot::<12>),
        state("modal.etaDot14", vr::ETA_DOT + 13, "Modal velocity eta_14' = der(modal.eta14); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 13).depending(&[353]) => Access::real(MovingBeam::modal_eta_dot::<13>),
        state("modal.etaDot15", vr::ETA_DOT + 14, "Modal velocity eta_15' = der(modal.eta15); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 14).depending(&[354]) => Access::real(MovingBeam::modal_eta_dot::<14>),
        state("modal.etaDot16", vr::ETA_DOT + 15, "Modal velocity eta_16' = der(modal.eta16); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 15).depending(&[355]) => Access::real(MovingBeam::modal_eta_dot::<15>),
        state("modal.etaDot17", vr::ETA_DOT + 16, "Modal velocity eta_17' = der(modal.eta17); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 16).depending(&[356]) => Access::real(MovingBeam::modal_eta_dot::<16>),
        state("modal.etaDot18", vr::ETA_DOT + 17, "Modal velocity eta_18' = der(modal.eta18); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 17).depending(&[357]) => Access::real(MovingBeam::modal_eta_dot::<17>),
        state("modal.etaDot19", vr::ETA_DOT + 18, "Modal velocity eta_19' = der(modal.eta19); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 18).depending(&[358]) => Access::real(MovingBeam::modal_eta_dot::<18>),
        state("modal.etaDot20", vr::ETA_DOT + 19, "Modal velocity eta_20' = der(modal.eta20); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 19).depending(&[359]) => Access::real(MovingBeam::modal_eta_dot::<19>),
        state("modal.etaDot21", vr::ETA_DOT + 20, "Modal velocity eta_21' = der(modal.eta21); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 20).depending(&[360]) => Access::real(MovingBeam::modal_eta_dot::<20>),
        state("modal.etaDot22", vr::ETA_DOT + 21, "Modal velocity eta_22' = der(modal.eta22); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 21).depending(&[361]) => Access::real(MovingBeam::modal_eta_dot::<21>),
        state("modal.etaDot23", vr::ETA_DOT + 22, "Modal velocity eta_23' = der(modal.eta23); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 22).depending(&[362]) => Access::real(MovingBeam::modal_eta_dot::<22>),
        state("modal.etaDot24", vr::ETA_DOT + 23, "Modal velocity eta_24' = der(modal.eta24); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 23).depending(&[363]) => Access::real(MovingBeam::modal_eta_dot::<23>),
        state("modal.etaDot25", vr::ETA_DOT + 24, "Modal velocity eta_25' = der(modal.eta25); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 24).depending(&[364]) => Access::real(MovingBeam::modal_eta_dot::<24>),
        state("modal.etaDot26", vr::ETA_DOT + 25, "Modal velocity eta_26' = der(modal.eta26); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 25).depending(&[365]) => Access::real(MovingBeam::modal_eta_dot::<25>),
        state("modal.etaDot27", vr::ETA_DOT + 26, "Modal velocity eta_27' = der(modal.eta27); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 26).depending(&[366]) => Access::real(MovingBeam::modal_eta_dot::<26>),
        state("modal.etaDot28", vr::ETA_DOT + 27, "Modal velocity eta_28' = der(modal.eta28); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 27).depending(&[367]) => Access::real(MovingBeam::modal_eta_dot::<27>),
        state("modal.etaDot29", vr::ETA_DOT + 28, "Modal velocity eta_29' = der(modal.eta29); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 28).depending(&[368]) => Access::real(MovingBeam::modal_eta_dot::<28>),
        state("modal.etaDot30", vr::ETA_DOT + 29, "Modal velocity eta_30' = der(modal.eta30); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 29).depending(&[369]) => Access::real(MovingBeam::modal_eta_dot::<29>),
        state("modal.etaDot31", vr::ETA_DOT + 30, "Modal velocity eta_31' = der(modal.eta31); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 30).depending(&[370]) => Access::real(MovingBeam::modal_eta_dot::<30>),
        state("modal.etaDot32", vr::ETA_DOT + 31, "Modal velocity eta_32' = der(modal.eta32); a Model Exchange state, 0 beyond model.modes").derivative_of(vr::ETA + 31).depending(&[371]) => Access::real(MovingBeam::modal_eta_dot::<31>),
        state("der(modal.etaDot1)", vr::ETA_DDOT, "Modal acceleration eta_1'' = -b_1 f'' - 2 zeta omega_1 eta_1' - omega_1^2 eta_1 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT).depending(&[300, 340, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<0>),
        state("der(modal.etaDot2)", vr::ETA_DDOT + 1, "Modal acceleration eta_2'' = -b_2 f'' - 2 zeta omega_2 eta_2' - omega_2^2 eta_2 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 1).depending(&[301, 341, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<1>),
        state("der(modal.etaDot3)", vr::ETA_DDOT + 2, "Modal acceleration eta_3'' = -b_3 f'' - 2 zeta omega_3 eta_3' - omega_3^2 eta_3 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 2).depending(&[302, 342, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<2>),
        state("der(modal.etaDot4)", vr::ETA_DDOT + 3, "Modal acceleration eta_4'' = -b_4 f'' - 2 zeta omega_4 eta_4' - omega_4^2 eta_4 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 3).depending(&[303, 343, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<3>),
        state("der(modal.etaDot5)", vr::ETA_DDOT + 4, "Modal acceleration eta_5'' = -b_5 f'' - 2 zeta omega_5 eta_5' - omega_5^2 eta_5 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 4).depending(&[304, 344, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<4>),
        state("der(modal.etaDot6)", vr::ETA_DDOT + 5, "Modal acceleration eta_6'' = -b_6 f'' - 2 zeta omega_6 eta_6' - omega_6^2 eta_6 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 5).depending(&[305, 345, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<5>),
        state("der(modal.etaDot7)", vr::ETA_DDOT + 6, "Modal acceleration eta_7'' = -b_7 f'' - 2 zeta omega_7 eta_7' - omega_7^2 eta_7 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 6).depending(&[306, 346, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<6>),
        state("der(modal.etaDot8)", vr::ETA_DDOT + 7, "Modal acceleration eta_8'' = -b_8 f'' - 2 zeta omega_8 eta_8' - omega_8^2 eta_8 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 7).depending(&[307, 347, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<7>),
        state("der(modal.etaDot9)", vr::ETA_DDOT + 8, "Modal acceleration eta_9'' = -b_9 f'' - 2 zeta omega_9 eta_9' - omega_9^2 eta_9 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 8).depending(&[308, 348, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<8>),
        state("der(modal.etaDot10)", vr::ETA_DDOT + 9, "Modal acceleration eta_10'' = -b_10 f'' - 2 zeta omega_10 eta_10' - omega_10^2 eta_10 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 9).depending(&[309, 349, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<9>),
        state("der(modal.etaDot11)", vr::ETA_DDOT + 10, "Modal acceleration eta_11'' = -b_11 f'' - 2 zeta omega_11 eta_11' - omega_11^2 eta_11 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 10).depending(&[310, 350, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<10>),
        state("der(modal.etaDot12)", vr::ETA_DDOT + 11, "Modal acceleration eta_12'' = -b_12 f'' - 2 zeta omega_12 eta_12' - omega_12^2 eta_12 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 11).depending(&[311, 351, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<11>),
        state("der(modal.etaDot13)", vr::ETA_DDOT + 12, "Modal acceleration eta_13'' = -b_13 f'' - 2 zeta omega_13 eta_13' - omega_13^2 eta_13 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 12).depending(&[312, 352, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<12>),
        state("der(modal.etaDot14)", vr::ETA_DDOT + 13, "Modal acceleration eta_14'' = -b_14 f'' - 2 zeta omega_14 eta_14' - omega_14^2 eta_14 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 13).depending(&[313, 353, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<13>),
        state("der(modal.etaDot15)", vr::ETA_DDOT + 14, "Modal acceleration eta_15'' = -b_15 f'' - 2 zeta omega_15 eta_15' - omega_15^2 eta_15 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 14).depending(&[314, 354, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<14>),
        state("der(modal.etaDot16)", vr::ETA_DDOT + 15, "Modal acceleration eta_16'' = -b_16 f'' - 2 zeta omega_16 eta_16' - omega_16^2 eta_16 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 15).depending(&[315, 355, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<15>),
        state("der(modal.etaDot17)", vr::ETA_DDOT + 16, "Modal acceleration eta_17'' = -b_17 f'' - 2 zeta omega_17 eta_17' - omega_17^2 eta_17 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 16).depending(&[316, 356, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<16>),
        state("der(modal.etaDot18)", vr::ETA_DDOT + 17, "Modal acceleration eta_18'' = -b_18 f'' - 2 zeta omega_18 eta_18' - omega_18^2 eta_18 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 17).depending(&[317, 357, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<17>),
        state("der(modal.etaDot19)", vr::ETA_DDOT + 18, "Modal acceleration eta_19'' = -b_19 f'' - 2 zeta omega_19 eta_19' - omega_19^2 eta_19 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 18).depending(&[318, 358, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<18>),
        state("der(modal.etaDot20)", vr::ETA_DDOT + 19, "Modal acceleration eta_20'' = -b_20 f'' - 2 zeta omega_20 eta_20' - omega_20^2 eta_20 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 19).depending(&[319, 359, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<19>),
        state("der(modal.etaDot21)", vr::ETA_DDOT + 20, "Modal acceleration eta_21'' = -b_21 f'' - 2 zeta omega_21 eta_21' - omega_21^2 eta_21 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 20).depending(&[320, 360, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<20>),
        state("der(modal.etaDot22)", vr::ETA_DDOT + 21, "Modal acceleration eta_22'' = -b_22 f'' - 2 zeta omega_22 eta_22' - omega_22^2 eta_22 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 21).depending(&[321, 361, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<21>),
        state("der(modal.etaDot23)", vr::ETA_DDOT + 22, "Modal acceleration eta_23'' = -b_23 f'' - 2 zeta omega_23 eta_23' - omega_23^2 eta_23 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 22).depending(&[322, 362, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<22>),
        state("der(modal.etaDot24)", vr::ETA_DDOT + 23, "Modal acceleration eta_24'' = -b_24 f'' - 2 zeta omega_24 eta_24' - omega_24^2 eta_24 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 23).depending(&[323, 363, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<23>),
        state("der(modal.etaDot25)", vr::ETA_DDOT + 24, "Modal acceleration eta_25'' = -b_25 f'' - 2 zeta omega_25 eta_25' - omega_25^2 eta_25 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 24).depending(&[324, 364, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<24>),
        state("der(modal.etaDot26)", vr::ETA_DDOT + 25, "Modal acceleration eta_26'' = -b_26 f'' - 2 zeta omega_26 eta_26' - omega_26^2 eta_26 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 25).depending(&[325, 365, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<25>),
        state("der(modal.etaDot27)", vr::ETA_DDOT + 26, "Modal acceleration eta_27'' = -b_27 f'' - 2 zeta omega_27 eta_27' - omega_27^2 eta_27 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 26).depending(&[326, 366, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<26>),
        state("der(modal.etaDot28)", vr::ETA_DDOT + 27, "Modal acceleration eta_28'' = -b_28 f'' - 2 zeta omega_28 eta_28' - omega_28^2 eta_28 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 27).depending(&[327, 367, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<27>),
        state("der(modal.etaDot29)", vr::ETA_DDOT + 28, "Modal acceleration eta_29'' = -b_29 f'' - 2 zeta omega_29 eta_29' - omega_29^2 eta_29 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 28).depending(&[328, 368, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<28>),
        state("der(modal.etaDot30)", vr::ETA_DDOT + 29, "Modal acceleration eta_30'' = -b_30 f'' - 2 zeta omega_30 eta_30' - omega_30^2 eta_30 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 29).depending(&[329, 369, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<29>),
        state("der(modal.etaDot31)", vr::ETA_DDOT + 30, "Modal acceleration eta_31'' = -b_31 f'' - 2 zeta omega_31 eta_31' - omega_31^2 eta_31 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 30).depending(&[330, 370, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<30>),
        state("der(modal.etaDot32)", vr::ETA_DDOT + 31, "Modal acceleration eta_32'' = -b_32 f'' - 2 zeta omega_32 eta_32' - omega_32^2 eta_32 (f'' the applied cart acceleration)").derivative_of(vr::ETA_DOT + 31).depending(&[331, 371, vr::CART_ACCELERATION]) => Access::real(MovingBeam::modal_eta_ddot::<31>),
    ];
}

static UNITS: [Unit; 13] = [
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("kg", 1, 0, 0, 0),
    Unit::new("kg.m2", 1, 2, 0, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("m/s2", 0, 1, -2, 0),
    Unit::new("m/s3", 0, 1, -3, 0),
    Unit::new("rad", 0, 0, 0, 1),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("N", 1, 1, -2, 0),
    Unit::new("N.m", 1, 2, -2, 0),
    Unit::new("J", 1, 2, -2, 0),
    Unit::new("N.m2", 1, 3, -2, 0),
];

const DOCUMENTATION: &str = include_str!("documentation.html");

/// The FMI 3.0 arrays: the 11 `shape.w*` and the 11 `shape.v*` outputs as `shape.w[i]` and
/// `shape.v[i]`, `x = i L / SHAPE_INTERVALS` (index 0 the tip, 10 the clamp).
static ARRAYS: [ArrayVariable; 2] = [
    ArrayVariable {
        name: "shape.w",
        value_reference: 150,
        description: "Deflection w(x_i, t) at x_i = i L/10, i = 0 (tip) .. 10 (clamp)",
        elements: &[117, 118, 119, 120, 121, 122, 123, 124, 125, 126, 127],
    },
    ArrayVariable {
        name: "shape.v",
        value_reference: 151,
        description: "Velocity w_t(x_i, t) at x_i = i L/10, i = 0 (tip) .. 10 (clamp)",
        elements: &[128, 129, 130, 131, 132, 133, 134, 135, 136, 137, 138],
    },
];

/// The model's static definition.
pub static DEFINITION: ModelDefinition = ModelDefinition {
    info: ModelInfo {
        model_name: "MovingCantileverBeam",
        model_identifier: "MovingCantileverBeam",
        description: "Non-uniform Euler-Bernoulli beam with a tip mass, clamped on a moving cart, with an exact modal plant and the flatness-based feedforward planner of the generating-functions method",
        author: "MovingCantileverBeam developers",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: "moving-beam (Rust)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 4.0,
            step_size: 0.001,
        },
        can_handle_variable_communication_step_size: true,
        max_input_derivative_order: 2,
        max_output_derivative_order: 2,
        documentation_html: DOCUMENTATION,
    },
    units: &UNITS,
    variables: &VARIABLES,
    arrays: &ARRAYS,
};
