//! The variable table of `ServoAxis`: the one source of truth for the C ABI's getters and setters,
//! the start values, `modelDescription.xml` and the documentation page.

use fmi2::{DefaultExperiment, Kind, ModelDefinition, ModelInfo, Unit, Variable};

/// Value references. Real parameters `0..REAL_PARAMS`, inputs `20..`, outputs `100..`,
/// calculated parameters `200..`.
pub mod vr {
    pub const MASS: u32 = 0;
    pub const FORCE_LIMIT: u32 = 1;
    pub const VISCOUS: u32 = 2;
    pub const COULOMB: u32 = 3;
    pub const VELOCITY_SCALE: u32 = 4;
    pub const BANDWIDTH: u32 = 5;
    pub const KP: u32 = 6;
    pub const KV: u32 = 7;
    pub const KI: u32 = 8;
    pub const KVFF: u32 = 9;
    pub const KA: u32 = 10;
    pub const POSITION0: u32 = 11;
    pub const MAX_SUBSTEP: u32 = 12;
    pub const REF_POSITION: u32 = 20;
    pub const REF_VELOCITY: u32 = 21;
    pub const REF_ACCELERATION: u32 = 22;
    pub const LOAD_FORCE: u32 = 23;
    pub const CART_POSITION: u32 = 100;
    pub const CART_VELOCITY: u32 = 101;
    pub const CART_ACCELERATION: u32 = 102;
    pub const MOTOR_FORCE: u32 = 103;
    pub const SERVO_ERROR: u32 = 104;
    /// `gains.kp, gains.kv, gains.ki, gains.ka`: `GAINS_BASE + 0..4`.
    pub const GAINS_BASE: u32 = 200;
}

/// Number of Real parameters (value references `0..REAL_PARAMS`).
pub const REAL_PARAMS: usize = 13;
/// Value of `servo.kp`, `servo.kv`, `servo.ki`, `servo.accelerationFeedforward` that selects the
/// tuning rule (any negative value does).
pub const AUTO: f64 = -1.0;

const fn param(
    name: &'static str,
    vr: u32,
    description: &'static str,
    start: f64,
    unit: &'static str,
) -> Variable {
    Variable::parameter(name, vr, description, Kind::real(Some(start), Some(unit)))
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
    unit: &'static str,
    dependencies: &'static [u32],
) -> Variable {
    Variable::real_output(name, vr, description, Some(unit), dependencies)
}

const fn gain(
    name: &'static str,
    k: u32,
    description: &'static str,
    unit: &'static str,
) -> Variable {
    Variable::calculated_parameter(name, vr::GAINS_BASE + k, description, unit)
}

const REFS: &[u32] = &[vr::REF_POSITION, vr::REF_VELOCITY, vr::REF_ACCELERATION];
const ALL: &[u32] = &[
    vr::REF_POSITION,
    vr::REF_VELOCITY,
    vr::REF_ACCELERATION,
    vr::LOAD_FORCE,
];
const POS: &[u32] = &[vr::REF_POSITION];
const NONE: &[u32] = &[];

static VARIABLES: [Variable; 26] = [
    param("cart.mass", vr::MASS, "Cart mass m", 2.0, "kg"),
    param("motor.forceLimit", vr::FORCE_LIMIT, "Motor force limit F_max; 0 = no limit", 0.0, "N"),
    param("friction.viscous", vr::VISCOUS, "Viscous friction coefficient c", 1.0, "N.s/m"),
    param("friction.coulomb", vr::COULOMB, "Coulomb friction force F_c", 0.5, "N"),
    param("friction.velocityScale", vr::VELOCITY_SCALE, "Velocity scale v_s of the smoothed sign tanh(v / v_s) of the Coulomb friction", 1e-3, "m/s"),
    param("servo.bandwidth", vr::BANDWIDTH, "Dominant closed-loop pole omega of the tuning rule (poles -omega, -4 omega, -4 omega)", 50.0, "rad/s"),
    param("servo.kp", vr::KP, "Position loop gain K_p; negative = tuning rule 4 omega / (3 + q), q = sqrt(c / (m omega))", AUTO, "1/s"),
    param("servo.kv", vr::KV, "Velocity loop gain K_v; negative = tuning rule 9 m omega - c", AUTO, "N.s/m"),
    param("servo.ki", vr::KI, "Velocity loop integral gain K_i; negative = tuning rule 4 m omega^2 (3 + q)", AUTO, "N/m"),
    Variable {
        kind: Kind::real(Some(1.0), None),
        ..param("servo.velocityFeedforward", vr::KVFF, "Velocity feedforward gain k_vff (1 = full)", 1.0, "")
    },
    param("servo.accelerationFeedforward", vr::KA, "Acceleration feedforward gain k_a; negative = cart.mass (full)", AUTO, "kg"),
    param("cart.position0", vr::POSITION0, "Cart position at the start time (at rest)", 0.0, "m"),
    param("model.maxSubstep", vr::MAX_SUBSTEP, "Largest RK4 substep; 0 = automatic from the gains and the friction", 0.0, "s"),
    input("ref.position", vr::REF_POSITION, "Reference position at the communication point", "m"),
    input("ref.velocity", vr::REF_VELOCITY, "Reference velocity at the communication point", "m/s"),
    input("ref.acceleration", vr::REF_ACCELERATION, "Reference acceleration; inside a step the reference is integrated from it (input derivatives of order 1 and 2 accepted)", "m/s2"),
    input("load.force", vr::LOAD_FORCE, "Force the load takes from the cart (m a = F - friction - load; input derivative of order 1 accepted)", "N"),
    output("cart.position", vr::CART_POSITION, "Cart position x", "m", NONE),
    output("cart.velocity", vr::CART_VELOCITY, "Cart velocity v", "m/s", NONE),
    output("cart.acceleration", vr::CART_ACCELERATION, "Cart acceleration (F - friction - load) / m", "m/s2", ALL),
    output("motor.force", vr::MOTOR_FORCE, "Motor force after the limit", "N", REFS),
    output("servo.error", vr::SERVO_ERROR, "Position tracking error ref.position - cart.position", "m", POS),
    gain("gains.kp", 0, "Position loop gain in use", "1/s"),
    gain("gains.kv", 1, "Velocity loop gain in use", "N.s/m"),
    gain("gains.ki", 2, "Velocity loop integral gain in use", "N/m"),
    gain("gains.ka", 3, "Acceleration feedforward gain in use", "kg"),
];

static UNITS: [Unit; 10] = [
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("kg", 1, 0, 0, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("1/s", 0, 0, -1, 0),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("m/s2", 0, 1, -2, 0),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("N", 1, 1, -2, 0),
    Unit::new("N.s/m", 1, 0, -1, 0),
    Unit::new("N/m", 1, 0, -2, 0),
];

const DOCUMENTATION: &str = "<p>Cart of mass m on a linear axis: m x'' = F - c v - F_c tanh(v / v_s) - load, \
motor force F = clamp(F_cmd, -F_max, F_max), cascaded controller \
v_cmd = k_vff v_r + K_p (x_r - x), F_cmd = k_a a_r + K_v (v_cmd - v) + K_i z, \
z' = (v_cmd - v) + (F - F_cmd) / K_v (anti-windup). Tuning from servo.bandwidth omega: \
q = sqrt(c / (m omega)), K_p = 4 omega / (3 + q), K_v = 9 m omega - c, K_i = 4 m omega^2 (3 + q), k_a = m, k_vff = 1, which places \
the poles of the linear error dynamics at -omega, -4 omega, -4 omega. Inside a communication step \
the reference is integrated from ref.acceleration (plus its input derivatives) and the state by \
classical RK4 with substeps of at most 0.05 / lambda, lambda the fastest closed-loop rate bound.</p>";

/// The model's static definition.
pub static DEFINITION: ModelDefinition = ModelDefinition {
    info: ModelInfo {
        model_name: "ServoAxis",
        model_identifier: "ServoAxis",
        description: "Cart on a linear axis with force-limited motor, viscous and Coulomb friction and a cascaded position P / velocity PI controller with feedforward",
        author: "MovingCantileverBeam developers",
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: "servo-axis (Rust)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 4.0,
            step_size: 0.001,
        },
        can_handle_variable_communication_step_size: true,
        max_input_derivative_order: 2,
        max_output_derivative_order: 0,
        documentation_html: DOCUMENTATION,
    },
    units: &UNITS,
    variables: &VARIABLES,
};
