//! `Decay`: the layer's small reference model, exported as the `decay` example cdylib and used by
//! the C-ABI tests and the packaging tool's self-test. It has variables of all four types.
//!
//! Equation: `x' = -k (x - u)` with `x(t_start) = x0`, input `u` linear over a step when its first
//! derivative `du` is set (`fmi2SetRealInputDerivatives`, order 1): `u(t + s) = u + du s`.
//! Exact step (no discretization error), with `e = exp(-k h)`:
//! `x(t + h) = u + du h - du / k + (x(t) - u + du / k) e`.
//! Outputs: `x`, `rate = x' = -k (x - u)` (depends on `u` algebraically), `steps` (Integer),
//! `positive = x > 0` (Boolean); calculated parameter `tau = 1 / k`. Output derivatives:
//! `d x / dt = -k (x - u)`, `d2 x / dt2 = -k (x' - du)`.
//! Parameters: `k` (1/s, must be > 0), `x0`, `maxSteps` (a step beyond it fails, to test model
//! errors), `frozen` (tunable Boolean: while true the state does not move), `label` (String),
//! `panicAt` (tunable Integer: the step with this index panics, to test the panic boundary).

use crate::model::{Model, ModelError};
use crate::variables::*;

/// Value references of [`Decay`].
pub mod vr {
    /// `k`
    pub const K: u32 = 0;
    /// `x0`
    pub const X0: u32 = 1;
    /// `u`
    pub const U: u32 = 2;
    /// `x`
    pub const X: u32 = 3;
    /// `rate`
    pub const RATE: u32 = 4;
    /// `steps`
    pub const STEPS: u32 = 5;
    /// `maxSteps`
    pub const MAX_STEPS: u32 = 6;
    /// `positive`
    pub const POSITIVE: u32 = 7;
    /// `frozen`
    pub const FROZEN: u32 = 8;
    /// `label`
    pub const LABEL: u32 = 9;
    /// `tau`
    pub const TAU: u32 = 10;
    /// `panicAt`
    pub const PANIC_AT: u32 = 11;
}

const fn var(
    name: &'static str,
    value_reference: u32,
    description: &'static str,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    kind: Kind,
) -> Variable {
    Variable {
        name,
        value_reference,
        description,
        causality,
        variability,
        initial,
        kind,
        dependencies: &[],
    }
}

use Causality as C;
use Variability as V;

static VARIABLES: [Variable; 12] = [
    var(
        "k",
        vr::K,
        "Decay rate",
        C::Parameter,
        V::Fixed,
        Some(Initial::Exact),
        Kind::real(Some(1.0), Some("1/s")),
    ),
    var(
        "x0",
        vr::X0,
        "Initial value of x",
        C::Parameter,
        V::Fixed,
        Some(Initial::Exact),
        Kind::real(Some(1.0), Some("m")),
    ),
    var(
        "u",
        vr::U,
        "Input the state relaxes to",
        C::Input,
        V::Continuous,
        None,
        Kind::real(Some(0.0), Some("m")),
    ),
    var(
        "x",
        vr::X,
        "State",
        C::Output,
        V::Continuous,
        Some(Initial::Calculated),
        Kind::real(None, Some("m")),
    ),
    Variable {
        dependencies: &[vr::U],
        ..var(
            "rate",
            vr::RATE,
            "dx/dt = -k (x - u)",
            C::Output,
            V::Continuous,
            Some(Initial::Calculated),
            Kind::real(None, Some("m/s")),
        )
    },
    var(
        "steps",
        vr::STEPS,
        "Steps taken since initialization",
        C::Output,
        V::Discrete,
        Some(Initial::Calculated),
        Kind::integer(None),
    ),
    var(
        "maxSteps",
        vr::MAX_STEPS,
        "Steps after which doStep fails",
        C::Parameter,
        V::Fixed,
        Some(Initial::Exact),
        Kind::Integer {
            start: Some(1_000_000),
            min: Some(0),
            max: None,
        },
    ),
    var(
        "positive",
        vr::POSITIVE,
        "x > 0",
        C::Output,
        V::Discrete,
        Some(Initial::Calculated),
        Kind::Boolean { start: None },
    ),
    var(
        "frozen",
        vr::FROZEN,
        "While true the state does not move",
        C::Parameter,
        V::Tunable,
        Some(Initial::Exact),
        Kind::Boolean { start: Some(false) },
    ),
    var(
        "label",
        vr::LABEL,
        "Free text",
        C::Parameter,
        V::Fixed,
        Some(Initial::Exact),
        Kind::String {
            start: Some("decay"),
        },
    ),
    var(
        "tau",
        vr::TAU,
        "Time constant 1/k",
        C::CalculatedParameter,
        V::Fixed,
        Some(Initial::Calculated),
        Kind::real(None, Some("s")),
    ),
    var(
        "panicAt",
        vr::PANIC_AT,
        "Index of the step that panics (-1: none)",
        C::Parameter,
        V::Tunable,
        Some(Initial::Exact),
        Kind::integer(Some(-1)),
    ),
];

static UNITS: [Unit; 4] = [
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("1/s", 0, 0, -1, 0),
];

/// The definition of [`Decay`].
pub static DEFINITION: ModelDefinition = ModelDefinition {
    info: ModelInfo {
        model_name: "Decay",
        model_identifier: "Decay",
        description: "First-order relaxation x' = -k (x - u), stepped exactly",
        author: "moving-cantilever-beam project",
        version: "0.1.0",
        generation_tool: "fmi2 (Rust)",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 2.0,
            step_size: 0.01,
        },
        can_handle_variable_communication_step_size: true,
        max_input_derivative_order: 1,
        max_output_derivative_order: 2,
        documentation_html:
            "<p>x' = -k (x - u), x(0) = x0; exact step with u linear over the step.</p>",
    },
    units: &UNITS,
    variables: &VARIABLES,
};

/// The `Decay` model state.
#[derive(Debug, Clone, PartialEq)]
pub struct Decay {
    k: f64,
    x0: f64,
    u: f64,
    du: f64,
    x: f64,
    steps: i32,
    max_steps: i32,
    frozen: bool,
    label: String,
    panic_at: i32,
}

fn unknown(vr: u32) -> ModelError {
    ModelError::NotProvided(format!("value reference {vr} in Decay"))
}

impl Model for Decay {
    const DEFINITION: &'static ModelDefinition = &DEFINITION;

    fn new() -> Self {
        Decay {
            k: 1.0,
            x0: 1.0,
            u: 0.0,
            du: 0.0,
            x: 1.0,
            steps: 0,
            max_steps: 1_000_000,
            frozen: false,
            label: "decay".into(),
            panic_at: -1,
        }
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        match vr {
            vr::K => self.k = value,
            vr::X0 => {
                self.x0 = value;
                self.x = value;
            }
            vr::U => {
                self.u = value;
                self.du = 0.0;
            }
            _ => return Err(unknown(vr)),
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        match vr {
            vr::MAX_STEPS => self.max_steps = value,
            vr::PANIC_AT => self.panic_at = value,
            _ => return Err(unknown(vr)),
        }
        Ok(())
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> Result<(), ModelError> {
        match vr {
            vr::FROZEN => self.frozen = value,
            _ => return Err(unknown(vr)),
        }
        Ok(())
    }

    fn set_string(&mut self, vr: u32, value: &str) -> Result<(), ModelError> {
        match vr {
            vr::LABEL => value.clone_into(&mut self.label),
            _ => return Err(unknown(vr)),
        }
        Ok(())
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        Ok(match vr {
            vr::K => self.k,
            vr::X0 => self.x0,
            vr::U => self.u,
            vr::X => self.x,
            vr::RATE => -self.k * (self.x - self.u),
            vr::TAU => 1.0 / self.k,
            _ => return Err(unknown(vr)),
        })
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Ok(match vr {
            vr::STEPS => self.steps,
            vr::MAX_STEPS => self.max_steps,
            vr::PANIC_AT => self.panic_at,
            _ => return Err(unknown(vr)),
        })
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Ok(match vr {
            vr::POSITIVE => self.x > 0.0,
            vr::FROZEN => self.frozen,
            _ => return Err(unknown(vr)),
        })
    }

    fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        match vr {
            vr::LABEL => Ok(&self.label),
            _ => Err(unknown(vr)),
        }
    }

    fn exit_initialization(&mut self, _start_time: f64) -> Result<(), ModelError> {
        if !(self.k > 0.0 && self.k.is_finite()) {
            return Err(ModelError::Parameter {
                name: "k",
                reason: format!("must be finite and > 0, got {}", self.k),
            });
        }
        self.x = self.x0;
        self.steps = 0;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        if self.steps == self.panic_at {
            panic!("Decay: panicAt reached at step {}", self.steps);
        }
        if self.steps >= self.max_steps {
            return Err(ModelError::Step {
                time: t,
                step: h,
                reason: format!("maxSteps = {} reached", self.max_steps),
            });
        }
        if !self.frozen {
            let (k, u, du) = (self.k, self.u, self.du);
            let e = (-k * h).exp();
            self.x = u + du * h - du / k + (self.x - u + du / k) * e;
            self.u = u + du * h;
        }
        self.steps += 1;
        Ok(())
    }

    fn set_real_input_derivative(
        &mut self,
        vr: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        match (vr, order) {
            (vr::U, 1) => {
                self.du = value;
                Ok(())
            }
            _ => Err(unknown(vr)),
        }
    }

    fn get_real_output_derivative(&self, vr: u32, order: u32) -> Result<f64, ModelError> {
        let rate = -self.k * (self.x - self.u);
        match (vr, order) {
            (vr::X, 1) => Ok(rate),
            (vr::X, 2) => Ok(-self.k * (rate - self.du)),
            _ => Err(ModelError::NotProvided(format!(
                "derivative of order {order} of vr {vr}"
            ))),
        }
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        for x in [self.k, self.x0, self.u, self.du, self.x] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        for i in [self.steps, self.max_steps, self.panic_at] {
            out.extend_from_slice(&i.to_le_bytes());
        }
        out.push(u8::from(self.frozen));
        out.extend_from_slice(&(self.label.len() as u64).to_le_bytes());
        out.extend_from_slice(self.label.as_bytes());
    }

    fn deserialize(b: &[u8]) -> Result<Self, ModelError> {
        const FIXED: usize = 5 * 8 + 3 * 4 + 1 + 8;
        if b.len() < FIXED {
            return Err(ModelError::State(format!(
                "Decay payload has {} bytes, needs at least {FIXED}",
                b.len()
            )));
        }
        let f = |i: usize| f64::from_le_bytes(b[8 * i..8 * i + 8].try_into().unwrap_or([0; 8]));
        let n = |at: usize| i32::from_le_bytes(b[at..at + 4].try_into().unwrap_or([0; 4]));
        let frozen = match b[52] {
            0 => false,
            1 => true,
            x => return Err(ModelError::State(format!("bad Boolean byte {x}"))),
        };
        let len = u64::from_le_bytes(b[53..61].try_into().unwrap_or([0; 8]));
        if len != (b.len() - FIXED) as u64 {
            return Err(ModelError::State(format!(
                "label length {len} does not match the {} bytes left",
                b.len() - FIXED
            )));
        }
        let label = std::str::from_utf8(&b[FIXED..])
            .map_err(|e| ModelError::State(format!("label not UTF-8: {e}")))?
            .to_owned();
        Ok(Decay {
            k: f(0),
            x0: f(1),
            u: f(2),
            du: f(3),
            x: f(4),
            steps: n(40),
            max_steps: n(44),
            panic_at: n(48),
            frozen,
            label,
        })
    }
}
