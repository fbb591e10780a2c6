//! The variable table of `ServoAxis`: one declaration per variable, the one source of truth for
//! the getters and setters, the start values, `modelDescription.xml`, the documentation page
//! and the GUID.

use crate::ServoAxis;
use fmu_core::{
    Access, DefaultExperiment, Kind, ModelDefinition, ModelInfo, RealAccess, Unit, Variable,
};

/// Value references of the inputs (the outputs' `dependencies` name them).
pub mod vr {
    /// `ref.position`
    pub const REF_POSITION: u32 = 20;
    /// `ref.velocity`
    pub const REF_VELOCITY: u32 = 21;
    /// `ref.acceleration`
    pub const REF_ACCELERATION: u32 = 22;
    /// `load.force`
    pub const LOAD_FORCE: u32 = 23;
    /// `cart.position` (a Model Exchange state)
    pub const POSITION: u32 = 100;
    /// `cart.velocity` (a Model Exchange state, `der(cart.position)`)
    pub const VELOCITY: u32 = 101;
    /// `servo.integral` (a Model Exchange state)
    pub const INTEGRAL: u32 = 105;
}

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
    vr: u32,
    description: &'static str,
    unit: &'static str,
) -> Variable {
    Variable::calculated_parameter(name, vr, description, unit)
}

/// The dependencies with the continuous states (Model Exchange's knowns in Continuous-Time
/// Mode): `cart.position` x, `cart.velocity` v, `servo.integral` z.
const ALL_STATES: &[u32] = &[
    vr::REF_POSITION,
    vr::REF_VELOCITY,
    vr::REF_ACCELERATION,
    vr::LOAD_FORCE,
    vr::POSITION,
    vr::VELOCITY,
    vr::INTEGRAL,
];
const REFS_STATES: &[u32] = &[
    vr::REF_POSITION,
    vr::REF_VELOCITY,
    vr::REF_ACCELERATION,
    vr::POSITION,
    vr::VELOCITY,
    vr::INTEGRAL,
];
const POS_X: &[u32] = &[vr::REF_POSITION, vr::POSITION];
const X: &[u32] = &[vr::POSITION];
const V: &[u32] = &[vr::VELOCITY];

fmu_core::variable_table! {
    model ServoAxis;
    /// Every parameter, as the importer set it (the start values until then).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Params in params {
        /// `cart.mass`, kg.
        mass: f64 = param("cart.mass", 0, "Cart mass m", 2.0, "kg");
        /// `motor.forceLimit`, N (0: no limit).
        force_limit: f64 = param("motor.forceLimit", 1, "Motor force limit F_max; 0 = no limit", 0.0, "N");
        /// `friction.viscous`, N s/m.
        viscous: f64 = param("friction.viscous", 2, "Viscous friction coefficient c", 1.0, "N.s/m");
        /// `friction.coulomb`, N.
        coulomb: f64 = param("friction.coulomb", 3, "Coulomb friction force F_c", 0.5, "N");
        /// `friction.velocityScale`, m/s.
        velocity_scale: f64 = param("friction.velocityScale", 4, "Velocity scale v_s of the smoothed sign tanh(v / v_s) of the Coulomb friction", 1e-3, "m/s");
        /// `servo.bandwidth`, rad/s.
        bandwidth: f64 = param("servo.bandwidth", 5, "Dominant closed-loop pole omega of the tuning rule (poles -omega, -4 omega, -4 omega)", 50.0, "rad/s");
        /// `servo.kp`, 1/s (negative: the tuning rule).
        kp: f64 = param("servo.kp", 6, "Position loop gain K_p; negative = tuning rule 4 omega / (3 + q), q = sqrt(c / (m omega))", AUTO, "1/s");
        /// `servo.kv`, N s/m (negative: the tuning rule).
        kv: f64 = param("servo.kv", 7, "Velocity loop gain K_v; negative = tuning rule 9 m omega - c", AUTO, "N.s/m");
        /// `servo.ki`, N/m (negative: the tuning rule).
        ki: f64 = param("servo.ki", 8, "Velocity loop integral gain K_i; negative = tuning rule 4 m omega^2 (3 + q)", AUTO, "N/m");
        /// `servo.velocityFeedforward` (1 = full).
        kvff: f64 = Variable { kind: Kind::real(Some(1.0), None), ..param("servo.velocityFeedforward", 9, "Velocity feedforward gain k_vff (1 = full)", 1.0, "") };
        /// `servo.accelerationFeedforward`, kg (negative: the cart mass).
        ka: f64 = param("servo.accelerationFeedforward", 10, "Acceleration feedforward gain k_a; negative = cart.mass (full)", AUTO, "kg");
        /// `cart.position0`, m.
        position0: f64 = param("cart.position0", 11, "Cart position at the start time (at rest)", 0.0, "m");
        /// `model.maxSubstep`, s (0: automatic).
        max_substep: f64 = param("model.maxSubstep", 12, "Largest RK4 substep; 0 = automatic from the gains and the friction", 0.0, "s");
    }
    pub static VARIABLES;
    pub static ACCESS = [
        input("ref.position", vr::REF_POSITION, "Reference position at the communication point", "m")
            => Access::Real(RealAccess::new(|m: &ServoAxis| Ok(m.inputs.reference.value(0)))
                .settable(|m: &mut ServoAxis, x| { m.inputs.reference.set(0, x); Ok(()) })),
        input("ref.velocity", vr::REF_VELOCITY, "Reference velocity at the communication point", "m/s")
            => Access::Real(RealAccess::new(|m: &ServoAxis| Ok(m.inputs.reference.value(1)))
                .settable(|m: &mut ServoAxis, x| { m.inputs.reference.set(1, x); Ok(()) })),
        input("ref.acceleration", vr::REF_ACCELERATION, "Reference acceleration; inside a step the reference is integrated from it (input derivatives of order 1 and 2 accepted)", "m/s2")
            => Access::Real(RealAccess::new(|m: &ServoAxis| Ok(m.inputs.reference.value(2)))
                .settable(|m: &mut ServoAxis, x| { m.inputs.reference.set(2, x); Ok(()) })
                .input_derivatives(|m: &mut ServoAxis, k, x| {
                    fmu_core::input::set_derivative(&mut m.inputs.reference, "ref.acceleration", k, x)
                })),
        input("load.force", vr::LOAD_FORCE, "Force the load takes from the cart (m a = F - friction - load; input derivative of order 1 accepted)", "N")
            => Access::Real(RealAccess::new(|m: &ServoAxis| Ok(m.inputs.load.value(0)))
                .settable(|m: &mut ServoAxis, x| { m.inputs.load.set(0, x); Ok(()) })
                .input_derivatives(|m: &mut ServoAxis, k, x| {
                    fmu_core::input::set_derivative(&mut m.inputs.load, "load.force", k, x)
                })),
        output("cart.position", vr::POSITION, "Cart position x", "m", X) => Access::real(|m: &ServoAxis| Ok(m.state().x)),
        output("cart.velocity", vr::VELOCITY, "Cart velocity v", "m/s", V).derivative_of(vr::POSITION) => Access::real(|m: &ServoAxis| Ok(m.state().v)),
        output("cart.acceleration", 102, "Cart acceleration (F - friction - load) / m", "m/s2", ALL_STATES).derivative_of(vr::VELOCITY) => Access::real(|m: &ServoAxis| Ok(m.snapshot().0)),
        output("motor.force", 103, "Motor force after the limit", "N", REFS_STATES) => Access::real(|m: &ServoAxis| Ok(m.snapshot().1)),
        output("servo.error", 104, "Position tracking error ref.position - cart.position", "m", POS_X) => Access::real(|m: &ServoAxis| Ok(m.snapshot().2)),
        gain("gains.kp", 200, "Position loop gain in use", "1/s") => Access::real(|m: &ServoAxis| Ok(m.gains().kp)),
        gain("gains.kv", 201, "Velocity loop gain in use", "N.s/m") => Access::real(|m: &ServoAxis| Ok(m.gains().kv)),
        gain("gains.ki", 202, "Velocity loop integral gain in use", "N/m") => Access::real(|m: &ServoAxis| Ok(m.gains().ki)),
        gain("gains.ka", 203, "Acceleration feedforward gain in use", "kg") => Access::real(|m: &ServoAxis| Ok(m.gains().ka)),
        Variable::continuous_local("servo.integral", vr::INTEGRAL, "Integral z of the velocity error (with anti-windup), a Model Exchange state", Some("m")) => Access::real(|m: &ServoAxis| Ok(m.state().z)),
        Variable::continuous_local("der(servo.integral)", 106, "z' = (v_cmd - v) + (F - F_cmd) / K_v", Some("m/s")).derivative_of(vr::INTEGRAL).depending(REFS_STATES) => Access::real(|m: &ServoAxis| Ok(m.snapshot().3)),
    ];
}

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
classical RK4 with substeps of at most 0.05 / lambda, lambda the fastest closed-loop rate bound. \
As a Model Exchange FMU (FMI 2.0 and 3.0) its continuous states are cart.position, cart.velocity \
and servo.integral z, integrated by the importer.</p>";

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
    arrays: &[],
};
