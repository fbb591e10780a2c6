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
}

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
    }
}

const fn omega(name: &'static str, vr: u32, description: &'static str) -> Variable {
    Variable::calculated_parameter(name, vr, description, "rad/s")
}

/// Inputs an output may depend on algebraically (when the cart is driven from the inputs).
const POS_ACC: &[u32] = &[vr::CART_POSITION, vr::CART_ACCELERATION];
const VEL_ACC: &[u32] = &[vr::CART_VELOCITY, vr::CART_ACCELERATION];
const ACC: &[u32] = &[vr::CART_ACCELERATION];
const POS: &[u32] = &[vr::CART_POSITION];
const VEL: &[u32] = &[vr::CART_VELOCITY];
const ALL: &[u32] = &[vr::CART_POSITION, vr::CART_VELOCITY, vr::CART_ACCELERATION];
const NONE: &[u32] = &[];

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
        schedule: String = param("planner.schedule", 56, "Commands given in advance, \"t1:y1; t2:y2; ...\" (s : m): at each time a new move of planner.T starts from the current planned motion to rest at the target (planner.timing = fixed, constant planner.yT); empty = none", string(""));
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
        discrete_input("cmd.position", vr::CMD_POSITION, "Commanded position: from the first time it is set, each change of value at a communication point starts a new move of planner.T from the current planned motion to rest at it (outside limits.positionMin/Max: ignored with a warning)", "m")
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
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|s, _| s.ff()[0]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(k as usize))),
        output("ff.velocity", 104, "Planned feedforward velocity", Some("m/s"), NONE)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|s, _| s.ff()[1]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(1 + k as usize))),
        output("ff.acceleration", 105, "Planned feedforward acceleration", Some("m/s2"), NONE)
            => Access::Real(RealAccess::new(|m: &MovingBeam| m.computed(|s, _| s.ff()[2]))
                .derivatives(|m: &MovingBeam, k| m.ff_derivative(2 + k as usize))),
        output("ff.jerk", 139, "Planned feedforward jerk", Some("m/s3"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.ff()[3])),
        output("ff.tipPosition", 106, "Planned tip position w(0, t)", Some("m"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.ff_tip()[0])),
        output("ff.tipRotation", 107, "Planned tip rotation w_x(0, t)", Some("rad"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.ff_tip()[1])),
        output("tip.position", 108, "Simulated tip position w(0, t)", Some("m"), POS_ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_position(&s.state, c))),
        output("tip.velocity", 109, "Simulated tip velocity w_t(0, t)", Some("m/s"), VEL_ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_velocity(&s.state, c))),
        output("tip.rotation", 110, "Simulated tip rotation w_x(0, t)", Some("rad"), ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.tip_rotation(&s.state, c))),
        output("base.force", 111, "Force the cart exerts on the beam, positive along +w", Some("N"), ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.base_force(&s.state, c))),
        output("base.moment", 112, "Bending moment EI w_xx at the clamp", Some("N.m"), ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.plant.base_moment(&s.state, c))),
        output("beam.vibrationEnergy", 113, "Energy of the motion relative to the cart", Some("J"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.plant.vibration_energy(&s.state))),
        output("probe.w", 114, "Displacement w(probe.x, t)", Some("m"), POS_ACC)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.probe.w(&s.state, c))),
        output("beam.normH2", 115, "H2(0, L) norm of w(., t): sqrt(int w^2 + w_x^2 + w_xx^2 dx) in SI units (the paper's residual measure)", None, ALL)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.norms(c).w_h2)),
        output("beam.velocityNormL2", 116, "L2(0, L) norm of w_t(., t): sqrt(int w_t^2 dx) in SI units (the paper's residual measure)", None, ALL)
            => Access::real(|m: &MovingBeam| m.computed(|s, c| s.norms(c).wt_l2)),
        output("shape.w0", 117, "w at x = 0 (tip)", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(0)),
        output("shape.w1", 118, "w at x = L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(1)),
        output("shape.w2", 119, "w at x = 2L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(2)),
        output("shape.w3", 120, "w at x = 3L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(3)),
        output("shape.w4", 121, "w at x = 4L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(4)),
        output("shape.w5", 122, "w at x = 5L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(5)),
        output("shape.w6", 123, "w at x = 6L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(6)),
        output("shape.w7", 124, "w at x = 7L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(7)),
        output("shape.w8", 125, "w at x = 8L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(8)),
        output("shape.w9", 126, "w at x = 9L/10", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(9)),
        output("shape.w10", 127, "w at x = L (clamp)", Some("m"), POS_ACC) => Access::real(|m: &MovingBeam| m.shape_w(10)),
        output("shape.v0", 128, "w_t at x = 0 (tip)", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(0)),
        output("shape.v1", 129, "w_t at x = L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(1)),
        output("shape.v2", 130, "w_t at x = 2L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(2)),
        output("shape.v3", 131, "w_t at x = 3L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(3)),
        output("shape.v4", 132, "w_t at x = 4L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(4)),
        output("shape.v5", 133, "w_t at x = 5L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(5)),
        output("shape.v6", 134, "w_t at x = 6L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(6)),
        output("shape.v7", 135, "w_t at x = 7L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(7)),
        output("shape.v8", 136, "w_t at x = 8L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(8)),
        output("shape.v9", 137, "w_t at x = 9L/10", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(9)),
        output("shape.v10", 138, "w_t at x = L (clamp)", Some("m/s"), VEL) => Access::real(|m: &MovingBeam| m.shape_v(10)),
        output("move.duration", 140, "Duration of the current move: planner.T, or the minimal move's (planner.timing = minimal), plus the input shaper's length (ff.method = zv, zvd, ei)", Some("s"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.chain.move_duration())),
        output("move.target", 143, "Position the moves started so far come to rest at (the last command's target, or planner.yT's value)", Some("m"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.move_status().target)),
        output("move.remaining", 145, "Time until the last running move ends (0 at rest)", Some("s"), NONE)
            => Access::real(|m: &MovingBeam| m.computed(|s, _| s.move_status().remaining)),
        boolean_output("limits.exceeded", 141, "The planned cart motion of the fixed-duration move exceeds a limits.* (a warning at initialization names each)")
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
