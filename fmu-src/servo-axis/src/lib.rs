// The library is named for the FMI modelIdentifier, which is not snake case.
#![allow(non_snake_case)]
//! The `ServoAxis` FMU: a cart on a linear axis with a force-limited motor, friction and a
//! cascaded position P / velocity PI controller ([`dynamics`]), joined to the FMI 2.0 layer
//! (`fmi2`) through the variable table ([`variables`]).
//!
//! Parameters are collected while the instance is instantiated or initializing and validated at
//! `fmi2ExitInitializationMode` (an error names the parameter and the value); `fmi2DoStep`
//! integrates the step with RK4 substeps and refreshes the outputs without allocating.

pub mod dynamics;
pub mod variables;

use dynamics::{Axis, AxisConfig, AxisState, Gains, Inputs, ServoError};
use fmi2::{Model, ModelDefinition, ModelError};
use variables::{vr, REAL_PARAMS};

pub use variables::DEFINITION;

/// Number of Real outputs (`cart.position` .. `servo.error`).
const OUTPUTS: usize = 5;
/// Format version of [`ServoAxis::serialize`]'s payload.
const PAYLOAD_VERSION: u8 = 1;

/// One instance of the FMU.
#[derive(Debug, Clone)]
pub struct ServoAxis {
    /// Real parameters by value reference.
    params: [f64; REAL_PARAMS],
    inputs: Inputs,
    /// Validated axis and state after initialization.
    axis: Option<Axis>,
    state: AxisState,
    outputs: [f64; OUTPUTS],
}

fn unknown(vr: u32) -> ModelError {
    ModelError::NotProvided(format!("value reference {vr} in ServoAxis"))
}

fn start_values() -> [f64; REAL_PARAMS] {
    let mut p = [0.0; REAL_PARAMS];
    for v in DEFINITION
        .variables
        .iter()
        .filter(|v| v.causality == fmi2::Causality::Parameter)
    {
        if let fmi2::Kind::Real { start: Some(x), .. } = v.kind {
            p[v.value_reference as usize] = x;
        }
    }
    p
}

/// The parameter a [`ServoError`] is about.
fn parameter_error(e: ServoError) -> ModelError {
    let name = match &e {
        ServoError::Mass(_) => "cart.mass",
        ServoError::Bandwidth(_) => "servo.bandwidth",
        ServoError::NegativeVelocityGain { .. } => "servo.bandwidth",
        ServoError::Friction { what, .. } if what.starts_with("viscous") => "friction.viscous",
        ServoError::Friction { .. } => "friction.coulomb",
        ServoError::VelocityScale(_) => "friction.velocityScale",
        ServoError::ForceLimit(_) => "motor.forceLimit",
        ServoError::Gain { what, .. } => match *what {
            "kp" => "servo.kp",
            "kv" => "servo.kv",
            "ki" => "servo.ki",
            "velocityFeedforward" => "servo.velocityFeedforward",
            _ => "servo.accelerationFeedforward",
        },
        ServoError::Substep(_) | ServoError::TooManySubsteps { .. } => "model.maxSubstep",
    };
    ModelError::Parameter {
        name,
        reason: e.to_string(),
    }
}

impl ServoAxis {
    fn p(&self, r: u32) -> f64 {
        self.params[r as usize]
    }

    /// The axis configuration from the parameters: negative gains select the tuning rule,
    /// `motor.forceLimit = 0` means no limit, `model.maxSubstep = 0` the automatic substep.
    pub fn config(&self) -> Result<AxisConfig, ModelError> {
        let mass = self.p(vr::MASS);
        let viscous = self.p(vr::VISCOUS);
        let overridden = |r: u32| (self.p(r) >= 0.0).then(|| self.p(r));
        let kp = overridden(vr::KP);
        let kv = overridden(vr::KV);
        let ki = overridden(vr::KI);
        let ka = overridden(vr::KA);
        let tuned = if kp.is_some() && kv.is_some() && ki.is_some() {
            None
        } else {
            Some(
                Gains::from_bandwidth(self.p(vr::BANDWIDTH), mass, viscous)
                    .map_err(parameter_error)?,
            )
        };
        let rule = |x: Option<f64>, pick: fn(&Gains) -> f64| x.or(tuned.as_ref().map(pick));
        let limit = self.p(vr::FORCE_LIMIT);
        let substep = self.p(vr::MAX_SUBSTEP);
        Ok(AxisConfig {
            mass,
            force_limit: if limit == 0.0 { f64::INFINITY } else { limit },
            viscous,
            coulomb: self.p(vr::COULOMB),
            velocity_scale: self.p(vr::VELOCITY_SCALE),
            gains: Gains {
                kp: rule(kp, |g| g.kp).unwrap_or(0.0),
                kv: rule(kv, |g| g.kv).unwrap_or(0.0),
                ki: rule(ki, |g| g.ki).unwrap_or(0.0),
                kvff: self.p(vr::KVFF),
                ka: ka.unwrap_or(mass),
            },
            max_substep: (substep != 0.0).then_some(substep),
        })
    }

    fn refresh_outputs(&mut self) {
        let s = &self.state;
        let (acc, force, err) = match &self.axis {
            Some(axis) => {
                let e = axis.eval(s, &self.inputs, 0.0);
                (e.acceleration, e.force, e.error)
            }
            None => (0.0, 0.0, self.inputs.position - s.x),
        };
        self.outputs = [s.x, s.v, acc, force, err];
    }

    /// No NaN or infinity ever leaves the FMU: a non-finite output fails the step.
    fn check_outputs(&self, t: f64, h: f64) -> Result<(), ModelError> {
        match self.outputs.iter().position(|x| !x.is_finite()) {
            None => Ok(()),
            Some(i) => {
                let name = DEFINITION
                    .variable(vr::CART_POSITION + i as u32)
                    .map_or("?", |v| v.name);
                Err(ModelError::Step {
                    time: t,
                    step: h,
                    reason: format!("output {name} is not finite ({})", self.outputs[i]),
                })
            }
        }
    }

    fn gain(&self, k: u32) -> f64 {
        let g = match &self.axis {
            Some(axis) => axis.config().gains,
            None => match self.config() {
                Ok(c) => c.gains,
                Err(_) => return 0.0,
            },
        };
        [g.kp, g.kv, g.ki, g.ka][k as usize]
    }
}

fn take<const N: usize>(bytes: &mut &[u8]) -> Result<[u8; N], ModelError> {
    if bytes.len() < N {
        return Err(ModelError::State(format!(
            "truncated: {N} more bytes expected, {} left",
            bytes.len()
        )));
    }
    let (head, rest) = bytes.split_at(N);
    *bytes = rest;
    Ok(head.try_into().expect("split at N"))
}

impl Model for ServoAxis {
    const DEFINITION: &'static ModelDefinition = &DEFINITION;

    fn new() -> Self {
        let params = start_values();
        let mut m = ServoAxis {
            params,
            inputs: Inputs::default(),
            axis: None,
            state: AxisState {
                x: params[vr::POSITION0 as usize],
                v: 0.0,
                z: 0.0,
            },
            outputs: [0.0; OUTPUTS],
        };
        m.refresh_outputs();
        m
    }

    fn set_real(&mut self, r: u32, value: f64) -> Result<(), ModelError> {
        match r {
            vr::REF_POSITION => self.inputs.position = value,
            vr::REF_VELOCITY => self.inputs.velocity = value,
            vr::REF_ACCELERATION => {
                self.inputs.acceleration = value;
                self.inputs.jerk = 0.0;
                self.inputs.snap = 0.0;
            }
            vr::LOAD_FORCE => {
                self.inputs.load = value;
                self.inputs.load_rate = 0.0;
            }
            _ if (r as usize) < REAL_PARAMS => {
                self.params[r as usize] = value;
                if r == vr::POSITION0 {
                    self.state.x = value;
                }
            }
            _ => return Err(unknown(r)),
        }
        self.refresh_outputs();
        Ok(())
    }

    fn set_integer(&mut self, r: u32, _value: i32) -> Result<(), ModelError> {
        Err(unknown(r))
    }

    fn set_boolean(&mut self, r: u32, _value: bool) -> Result<(), ModelError> {
        Err(unknown(r))
    }

    fn set_string(&mut self, r: u32, _value: &str) -> Result<(), ModelError> {
        Err(unknown(r))
    }

    fn get_real(&self, r: u32) -> Result<f64, ModelError> {
        Ok(match r {
            _ if (r as usize) < REAL_PARAMS => self.params[r as usize],
            vr::REF_POSITION => self.inputs.position,
            vr::REF_VELOCITY => self.inputs.velocity,
            vr::REF_ACCELERATION => self.inputs.acceleration,
            vr::LOAD_FORCE => self.inputs.load,
            vr::CART_POSITION..=vr::SERVO_ERROR => self.outputs[(r - vr::CART_POSITION) as usize],
            _ if (vr::GAINS_BASE..vr::GAINS_BASE + 4).contains(&r) => self.gain(r - vr::GAINS_BASE),
            _ => return Err(unknown(r)),
        })
    }

    fn get_integer(&self, r: u32) -> Result<i32, ModelError> {
        Err(unknown(r))
    }

    fn get_boolean(&self, r: u32) -> Result<bool, ModelError> {
        Err(unknown(r))
    }

    fn get_string(&self, r: u32) -> Result<&str, ModelError> {
        Err(unknown(r))
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        let p0 = self.p(vr::POSITION0);
        if !p0.is_finite() {
            return Err(ModelError::Parameter {
                name: "cart.position0",
                reason: format!("must be finite, got {p0}"),
            });
        }
        self.axis = Some(Axis::new(self.config()?).map_err(parameter_error)?);
        self.state = AxisState {
            x: p0,
            v: 0.0,
            z: 0.0,
        };
        self.refresh_outputs();
        self.check_outputs(start_time, 0.0)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let axis = self.axis.as_ref().ok_or_else(|| ModelError::Step {
            time: t,
            step: h,
            reason: "the model is not initialized".into(),
        })?;
        let mut next = self.state;
        axis.step(&mut next, &self.inputs, h)
            .map_err(|e| ModelError::Step {
                time: t,
                step: h,
                reason: e.to_string(),
            })?;
        if ![next.x, next.v, next.z].iter().all(|x| x.is_finite()) {
            return Err(ModelError::Step {
                time: t,
                step: h,
                reason: format!("state is not finite after the step: {next:?}"),
            });
        }
        self.state = next;
        self.inputs = self.inputs.advanced(h);
        self.refresh_outputs();
        self.check_outputs(t, h)
    }

    fn set_real_input_derivative(
        &mut self,
        r: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        match (r, order) {
            (vr::REF_ACCELERATION, 1) => self.inputs.jerk = value,
            (vr::REF_ACCELERATION, 2) => self.inputs.snap = value,
            (vr::LOAD_FORCE, 1) => self.inputs.load_rate = value,
            _ => {
                return Err(ModelError::NotProvided(format!(
                    "input derivative of order {order} of value reference {r} (ref.acceleration: orders 1, 2; load.force: order 1)"
                )))
            }
        }
        Ok(())
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        out.push(PAYLOAD_VERSION);
        out.push(u8::from(self.axis.is_some()));
        let i = &self.inputs;
        let s = &self.state;
        let values = self.params.iter().copied().chain([
            i.position,
            i.velocity,
            i.acceleration,
            i.jerk,
            i.snap,
            i.load,
            i.load_rate,
            s.x,
            s.v,
            s.z,
        ]);
        for x in values {
            out.extend_from_slice(&x.to_le_bytes());
        }
    }

    fn deserialize(bytes: &[u8]) -> Result<Self, ModelError> {
        let mut rest = bytes;
        let [version] = take::<1>(&mut rest)?;
        if version != PAYLOAD_VERSION {
            return Err(ModelError::State(format!(
                "payload version {version}, this model reads {PAYLOAD_VERSION}"
            )));
        }
        let [built] = take::<1>(&mut rest)?;
        if built > 1 {
            return Err(ModelError::State(format!("bad phase byte {built}")));
        }
        let mut real = || take::<8>(&mut rest).map(f64::from_le_bytes);
        let mut params = [0.0; REAL_PARAMS];
        for p in params.iter_mut() {
            *p = real()?;
        }
        let inputs = Inputs {
            position: real()?,
            velocity: real()?,
            acceleration: real()?,
            jerk: real()?,
            snap: real()?,
            load: real()?,
            load_rate: real()?,
        };
        let state = AxisState {
            x: real()?,
            v: real()?,
            z: real()?,
        };
        if !rest.is_empty() {
            return Err(ModelError::State(format!("{} trailing bytes", rest.len())));
        }
        let mut model = ServoAxis {
            params,
            inputs,
            axis: None,
            state,
            outputs: [0.0; OUTPUTS],
        };
        if built == 1 {
            model.axis = Some(Axis::new(model.config()?).map_err(parameter_error)?);
        }
        model.refresh_outputs();
        Ok(model)
    }
}

fmi2::export_fmi2!(ServoAxis);
