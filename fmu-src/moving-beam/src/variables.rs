//! The variable table of `MovingCantileverBeam`: the one source of truth for the C ABI's getters
//! and setters, the start values the instance begins with, `modelDescription.xml` and the
//! documentation page (DESIGN section 4).

use beam::PlantConfig;
use fmi2::{DefaultExperiment, Kind, ModelDefinition, ModelInfo, Unit, Variable};
use planner::plan::MAX_TERMS;

/// Value references. Parameters below 100, outputs `100..`, calculated parameters `200..`.
pub mod vr {
    pub const L: u32 = 0;
    pub const TIP_MASS: u32 = 1;
    pub const TIP_INERTIA: u32 = 2;
    pub const DAMPING: u32 = 3;
    pub const T0: u32 = 4;
    pub const T: u32 = 5;
    pub const S: u32 = 6;
    pub const PROBE_X: u32 = 7;
    pub const RHO: u32 = 10;
    pub const EI: u32 = 11;
    pub const DISCRETIZATION: u32 = 12;
    pub const Y0: u32 = 13;
    pub const YT: u32 = 14;
    pub const ELEMENTS: u32 = 20;
    pub const DEGREE: u32 = 21;
    pub const MODES: u32 = 22;
    pub const N: u32 = 23;
    pub const STATIC_CORRECTION: u32 = 30;
    pub const DRIVES_CART: u32 = 31;
    pub const CART_POSITION: u32 = 40;
    pub const CART_VELOCITY: u32 = 41;
    pub const CART_ACCELERATION: u32 = 42;
    /// First output; outputs are `OUTPUT_BASE + Output as u32`.
    pub const OUTPUT_BASE: u32 = 100;
    /// First natural frequency `beam.omega1`; `beam.omegaK` is `OMEGA_BASE + K - 1`.
    pub const OMEGA_BASE: u32 = 200;
}

/// The Real outputs, in value-reference order (`vr = OUTPUT_BASE + index`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum Output {
    DrivePosition,
    DriveVelocity,
    DriveAcceleration,
    FfPosition,
    FfVelocity,
    FfAcceleration,
    FfTipPosition,
    FfTipRotation,
    TipPosition,
    TipVelocity,
    TipRotation,
    BaseForce,
    BaseMoment,
    VibrationEnergy,
    ProbeW,
    NormH2,
    VelocityNormL2,
    /// `shape.w0`; `shape.wI` is `Shape0 as usize + I`; `shape.vI` is [`SHAPE_V0`]` + I`.
    Shape0,
}

/// Points of the `shape.w*` outputs: `x = i L / SHAPE_INTERVALS`, `i = 0 ..= SHAPE_INTERVALS`.
pub const SHAPE_INTERVALS: usize = 10;
/// Output index of `shape.v0` (velocities at the shape points follow the displacements).
pub const SHAPE_V0: usize = Output::Shape0 as usize + SHAPE_INTERVALS + 1;
/// Number of Real outputs.
pub const OUTPUTS: usize = SHAPE_V0 + SHAPE_INTERVALS + 1;
/// Number of `beam.omegaK` calculated parameters.
pub const OMEGAS: usize = 5;

const fn output_vr(o: Output) -> u32 {
    vr::OUTPUT_BASE + o as u32
}

const fn param(name: &'static str, vr: u32, description: &'static str, kind: Kind) -> Variable {
    Variable::parameter(name, vr, description, kind)
}

const fn real(start: f64, unit: &'static str) -> Kind {
    Kind::real(Some(start), Some(unit))
}

const fn input(
    name: &'static str,
    vr: u32,
    description: &'static str,
    unit: &'static str,
) -> Variable {
    Variable::real_input(name, vr, description, 0.0, unit)
}

/// Inputs an output may depend on algebraically (when the cart is driven from the inputs).
const POS_ACC: &[u32] = &[vr::CART_POSITION, vr::CART_ACCELERATION];
const VEL_ACC: &[u32] = &[vr::CART_VELOCITY, vr::CART_ACCELERATION];
const ACC: &[u32] = &[vr::CART_ACCELERATION];
const POS: &[u32] = &[vr::CART_POSITION];
const VEL: &[u32] = &[vr::CART_VELOCITY];
const NONE: &[u32] = &[];

const fn output(
    name: &'static str,
    o: Output,
    description: &'static str,
    unit: &'static str,
    dependencies: &'static [u32],
) -> Variable {
    Variable::real_output(name, output_vr(o), description, Some(unit), dependencies)
}

const fn shape(name: &'static str, i: u32, description: &'static str) -> Variable {
    let vr = vr::OUTPUT_BASE + Output::Shape0 as u32 + i;
    Variable::real_output(name, vr, description, Some("m"), POS_ACC)
}

const fn shape_v(name: &'static str, i: u32, description: &'static str) -> Variable {
    let vr = vr::OUTPUT_BASE + SHAPE_V0 as u32 + i;
    Variable::real_output(name, vr, description, Some("m/s"), VEL)
}

const fn omega(name: &'static str, k: u32, description: &'static str) -> Variable {
    Variable::calculated_parameter(name, vr::OMEGA_BASE + k - 1, description, "rad/s")
}

/// Default `model.elements`: 0 selects the discretization's own default (fem: one element of
/// degree `model.degree`; fd: the paper's grid step 1/600 m).
pub const AUTO_ELEMENTS: i32 = 0;
/// Largest discretization (degrees of freedom) the FMU builds: the dense eigen-solution of a
/// 1500-DOF model takes seconds and 100 MB; a larger request is refused at initialization
/// instead of exhausting the importer's memory.
pub const MAX_DOFS: usize = 1500;
/// The paper's finite-difference grid step (Sec. 6.1), m.
pub const PAPER_FD_STEP: f64 = 1.0 / 600.0;

/// Inputs the norms depend on.
const ALL: &[u32] = &[vr::CART_POSITION, vr::CART_VELOCITY, vr::CART_ACCELERATION];

static VARIABLES: [Variable; 66] = [
    param("beam.L", vr::L, "Beam length L", real(0.5, "m")),
    param("beam.tipMass", vr::TIP_MASS, "Tip mass m at x = 0", real(0.4, "kg")),
    param("beam.tipInertia", vr::TIP_INERTIA, "Rotary inertia J of the tip mass", real(1.86e-4, "kg.m2")),
    param("beam.rho", vr::RHO, "Mass per length rho(x) in kg/m, an expression in x (m)", Kind::String { start: Some("0.11*(1+3*x)") }),
    param("beam.EI", vr::EI, "Flexural rigidity EI(x) in N.m2, an expression in x (m)", Kind::String { start: Some("0.29*(1+3*x)") }),
    param("beam.damping", vr::DAMPING, "Modal damping ratio of every mode, in [0, 1)", Kind::real(Some(0.0), None)),
    param("model.discretization", vr::DISCRETIZATION, "Spatial model: fem (high-order finite elements) or fd (the paper's finite differences)", Kind::String { start: Some("fem") }),
    param("model.elements", vr::ELEMENTS, "fem elements or fd grid intervals; 0 = default (fem: 1 element, fd: grid step 1/600 m)", Kind::Integer { start: Some(AUTO_ELEMENTS), min: Some(0), max: Some(MAX_DOFS as i32) }),
    param("model.degree", vr::DEGREE, "Polynomial degree of the fem elements (3 = Hermite cubics)", Kind::Integer { start: Some(PlantConfig::DEFAULT_DEGREE as i32), min: Some(3), max: Some(80) }),
    param("model.modes", vr::MODES, "Retained modes", Kind::Integer { start: Some(PlantConfig::DEFAULT_MODES as i32), min: Some(1), max: Some(MAX_DOFS as i32) }),
    param("model.staticCorrection", vr::STATIC_CORRECTION, "Mode-acceleration correction of the truncated modes", Kind::Boolean { start: Some(true) }),
    param("planner.drivesCart", vr::DRIVES_CART, "true: the cart follows the planned f exactly; false: the cart motion comes from the cart.* inputs", Kind::Boolean { start: Some(true) }),
    param("planner.t0", vr::T0, "Start of the move", real(0.0, "s")),
    param("planner.T", vr::T, "Duration of the move", real(3.0, "s")),
    param("planner.s", vr::S, "Gevrey order of the bump, in [1.05, 2)", Kind::real(Some(1.5), None)),
    param("planner.N", vr::N, "Series terms of the planned input f^N", Kind::Integer { start: Some(10), min: Some(0), max: Some(MAX_TERMS as i32) }),
    param("planner.y0", vr::Y0, "Flat output before the move, an expression in t (s), evaluated at t - t0", Kind::String { start: Some("0.3") }),
    param("planner.yT", vr::YT, "Flat output after the move, an expression in t (s), evaluated at t - t0 - T", Kind::String { start: Some("0") }),
    param("probe.x", vr::PROBE_X, "Position of the displacement probe probe.w", real(0.25, "m")),
    input("cart.position", vr::CART_POSITION, "Cart position when planner.drivesCart = false", "m"),
    input("cart.velocity", vr::CART_VELOCITY, "Cart velocity when planner.drivesCart = false", "m/s"),
    input("cart.acceleration", vr::CART_ACCELERATION, "Cart acceleration when planner.drivesCart = false (drives the dynamics; its first and second time derivatives may be set as input derivatives)", "m/s2"),
    output("drive.position", Output::DrivePosition, "Cart position actually applied", "m", POS),
    output("drive.velocity", Output::DriveVelocity, "Cart velocity actually applied", "m/s", VEL),
    output("drive.acceleration", Output::DriveAcceleration, "Cart acceleration actually applied", "m/s2", ACC),
    output("ff.position", Output::FfPosition, "Planned feedforward f^N", "m", NONE),
    output("ff.velocity", Output::FfVelocity, "Planned feedforward velocity", "m/s", NONE),
    output("ff.acceleration", Output::FfAcceleration, "Planned feedforward acceleration", "m/s2", NONE),
    output("ff.tipPosition", Output::FfTipPosition, "Planned tip position w(0, t)", "m", NONE),
    output("ff.tipRotation", Output::FfTipRotation, "Planned tip rotation w_x(0, t)", "rad", NONE),
    output("tip.position", Output::TipPosition, "Simulated tip position w(0, t)", "m", POS_ACC),
    output("tip.velocity", Output::TipVelocity, "Simulated tip velocity w_t(0, t)", "m/s", VEL_ACC),
    output("tip.rotation", Output::TipRotation, "Simulated tip rotation w_x(0, t)", "rad", ACC),
    output("base.force", Output::BaseForce, "Force the cart exerts on the beam, positive along +w", "N", ACC),
    output("base.moment", Output::BaseMoment, "Bending moment EI w_xx at the clamp", "N.m", ACC),
    output("beam.vibrationEnergy", Output::VibrationEnergy, "Energy of the motion relative to the cart", "J", NONE),
    output("probe.w", Output::ProbeW, "Displacement w(probe.x, t)", "m", POS_ACC),
    Variable::real_output("beam.normH2", output_vr(Output::NormH2), "H2(0, L) norm of w(., t): sqrt(int w^2 + w_x^2 + w_xx^2 dx) in SI units (the paper's residual measure)", None, ALL),
    Variable::real_output("beam.velocityNormL2", output_vr(Output::VelocityNormL2), "L2(0, L) norm of w_t(., t): sqrt(int w_t^2 dx) in SI units (the paper's residual measure)", None, ALL),
    shape("shape.w0", 0, "w at x = 0 (tip)"),
    shape("shape.w1", 1, "w at x = L/10"),
    shape("shape.w2", 2, "w at x = 2L/10"),
    shape("shape.w3", 3, "w at x = 3L/10"),
    shape("shape.w4", 4, "w at x = 4L/10"),
    shape("shape.w5", 5, "w at x = 5L/10"),
    shape("shape.w6", 6, "w at x = 6L/10"),
    shape("shape.w7", 7, "w at x = 7L/10"),
    shape("shape.w8", 8, "w at x = 8L/10"),
    shape("shape.w9", 9, "w at x = 9L/10"),
    shape("shape.w10", 10, "w at x = L (clamp)"),
    shape_v("shape.v0", 0, "w_t at x = 0 (tip)"),
    shape_v("shape.v1", 1, "w_t at x = L/10"),
    shape_v("shape.v2", 2, "w_t at x = 2L/10"),
    shape_v("shape.v3", 3, "w_t at x = 3L/10"),
    shape_v("shape.v4", 4, "w_t at x = 4L/10"),
    shape_v("shape.v5", 5, "w_t at x = 5L/10"),
    shape_v("shape.v6", 6, "w_t at x = 6L/10"),
    shape_v("shape.v7", 7, "w_t at x = 7L/10"),
    shape_v("shape.v8", 8, "w_t at x = 8L/10"),
    shape_v("shape.v9", 9, "w_t at x = 9L/10"),
    shape_v("shape.v10", 10, "w_t at x = L (clamp)"),
    omega("beam.omega1", 1, "First natural frequency of the clamped beam"),
    omega("beam.omega2", 2, "Second natural frequency of the clamped beam"),
    omega("beam.omega3", 3, "Third natural frequency of the clamped beam"),
    omega("beam.omega4", 4, "Fourth natural frequency of the clamped beam"),
    omega("beam.omega5", 5, "Fifth natural frequency of the clamped beam"),
];

static UNITS: [Unit; 12] = [
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("kg", 1, 0, 0, 0),
    Unit::new("kg.m2", 1, 2, 0, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("m/s2", 0, 1, -2, 0),
    Unit::new("rad", 0, 0, 0, 1),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("N", 1, 1, -2, 0),
    Unit::new("N.m", 1, 2, -2, 0),
    Unit::new("J", 1, 2, -2, 0),
    Unit::new("N.m2", 1, 3, -2, 0),
];

const DOCUMENTATION: &str = include_str!("documentation.html");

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
};
