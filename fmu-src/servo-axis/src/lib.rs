//! The `ServoAxis` model: a cart on a linear axis with a force-limited motor, friction and a
//! cascaded position P / velocity PI controller ([`dynamics`]), joined to the FMU core through
//! the variable table ([`variables`]); the cdylib that exports it through FMI 2.0 is the crate
//! `servo-axis-fmu`.
//!
//! Parameters are collected while the instance is instantiated or initializing and validated at
//! exit of initialization (an error names the parameter and the value); a step integrates with
//! RK4 substeps without allocating; outputs are computed when read.
#![forbid(unsafe_code)]

pub mod dynamics;
pub mod variables;

use dynamics::{
    Axis, AxisConfig, AxisState, Friction, Gain, Gains, Inputs, ServoError, ServoInput,
};
use fmu_core::codec::{Reader, Writer};
use fmu_core::model::Notes;
use fmu_core::{Access, Experiment, Model, ModelDefinition, ModelError};
use variables::{Params, ACCESS};

pub use variables::DEFINITION;

/// One instance of the model.
#[derive(Debug, Clone)]
pub struct ServoAxis {
    params: Params,
    inputs: Inputs,
    /// Validated axis and state after initialization.
    axis: Option<Axis>,
    state: AxisState,
}

/// The parameter a [`ServoError`] is about.
fn parameter_error(e: ServoError) -> ModelError {
    let name = match e.input() {
        ServoInput::Mass => "cart.mass",
        ServoInput::Bandwidth => "servo.bandwidth",
        ServoInput::Friction(Friction::Viscous) => "friction.viscous",
        ServoInput::Friction(Friction::Coulomb) => "friction.coulomb",
        ServoInput::VelocityScale => "friction.velocityScale",
        ServoInput::ForceLimit => "motor.forceLimit",
        ServoInput::Gain(Gain::Kp) => "servo.kp",
        ServoInput::Gain(Gain::Kv) => "servo.kv",
        ServoInput::Gain(Gain::Ki) => "servo.ki",
        ServoInput::Gain(Gain::VelocityFeedforward) => "servo.velocityFeedforward",
        ServoInput::Gain(Gain::AccelerationFeedforward) => "servo.accelerationFeedforward",
        ServoInput::Substep => "model.maxSubstep",
    };
    match e {
        // The tuning rule cannot compensate the friction: a matter of three parameters.
        ServoError::NegativeVelocityGain { .. } => ModelError::parameter(
            name,
            format!("{e} (parameters servo.bandwidth, cart.mass, friction.viscous)"),
        ),
        e => ModelError::parameter(name, e),
    }
}

impl ServoAxis {
    /// The axis configuration from the parameters: negative gains select the tuning rule,
    /// `motor.forceLimit = 0` means no limit, `model.maxSubstep = 0` the automatic substep.
    pub fn config(&self) -> Result<AxisConfig, ModelError> {
        let p = &self.params;
        let overridden = |x: f64| (x >= 0.0).then_some(x);
        let (kp, kv, ki, ka) = (
            overridden(p.kp),
            overridden(p.kv),
            overridden(p.ki),
            overridden(p.ka),
        );
        let tuned = if kp.is_some() && kv.is_some() && ki.is_some() {
            None
        } else {
            Some(Gains::from_bandwidth(p.bandwidth, p.mass, p.viscous).map_err(parameter_error)?)
        };
        let rule = |x: Option<f64>, pick: fn(&Gains) -> f64| x.or(tuned.as_ref().map(pick));
        Ok(AxisConfig {
            mass: p.mass,
            force_limit: if p.force_limit == 0.0 {
                f64::INFINITY
            } else {
                p.force_limit
            },
            viscous: p.viscous,
            coulomb: p.coulomb,
            velocity_scale: p.velocity_scale,
            gains: Gains {
                kp: rule(kp, |g| g.kp).unwrap_or(0.0),
                kv: rule(kv, |g| g.kv).unwrap_or(0.0),
                ki: rule(ki, |g| g.ki).unwrap_or(0.0),
                kvff: p.kvff,
                ka: ka.unwrap_or(p.mass),
            },
            max_substep: (p.max_substep != 0.0).then_some(p.max_substep),
        })
    }

    /// The state: the cart at rest at `cart.position0` until initialization.
    fn state(&self) -> AxisState {
        match self.axis {
            Some(_) => self.state,
            None => AxisState {
                x: self.params.position0,
                v: 0.0,
                z: 0.0,
            },
        }
    }

    /// Cart acceleration, motor force, tracking error and `z'` now (acceleration, force and
    /// `z'` 0 before initialization).
    fn snapshot(&self) -> (f64, f64, f64, f64) {
        let s = self.state();
        match &self.axis {
            Some(axis) => {
                let e = axis.eval(&s, &self.inputs, 0.0);
                (e.acceleration, e.force, e.error, e.z_rate)
            }
            None => (0.0, 0.0, self.inputs.reference.value(0) - s.x, 0.0),
        }
    }

    /// The gains in use (0 where the parameters do not give them yet).
    fn gains(&self) -> Gains {
        match &self.axis {
            Some(axis) => axis.config().gains,
            None => self.config().map(|c| c.gains).unwrap_or(Gains {
                kp: 0.0,
                kv: 0.0,
                ki: 0.0,
                kvff: 0.0,
                ka: 0.0,
            }),
        }
    }
}

impl Model for ServoAxis {
    const DEFINITION: &'static ModelDefinition = &DEFINITION;
    const ACCESS: &'static [Access<Self>] = &ACCESS;

    fn new() -> Self {
        ServoAxis {
            params: Params::default(),
            inputs: Inputs::default(),
            axis: None,
            state: AxisState::default(),
        }
    }

    fn exit_initialization(&mut self, _: &Experiment, _: &mut Notes) -> Result<(), ModelError> {
        let p0 = self.params.position0;
        if !p0.is_finite() {
            return Err(ModelError::parameter(
                "cart.position0",
                format!("must be finite, got {p0}"),
            ));
        }
        self.axis = Some(Axis::new(self.config()?).map_err(parameter_error)?);
        self.state = AxisState {
            x: p0,
            v: 0.0,
            z: 0.0,
        };
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _: &mut Notes) -> Result<(), ModelError> {
        let axis = self
            .axis
            .as_ref()
            .ok_or_else(|| ModelError::not_initialized(t, h))?;
        // A step that cannot be done leaves the axis as it was: the master may retry shorter.
        let discard = |reason: String| ModelError::StepDiscarded {
            time: t,
            step: h,
            reason,
        };
        let mut next = self.state;
        axis.step(&mut next, &self.inputs, h)
            .map_err(|e| discard(e.to_string()))?;
        if ![next.x, next.v, next.z].iter().all(|x| x.is_finite()) {
            return Err(discard(format!(
                "state would not be finite after the step: {next:?}"
            )));
        }
        self.state = next;
        self.inputs = self.inputs.advanced(h);
        Ok(())
    }

    /// The dynamics are autonomous in the inputs, which the importer sets: the time is not
    /// used.
    fn set_time(&mut self, _t: f64) -> Result<(), ModelError> {
        match self.axis {
            Some(_) => Ok(()),
            None => Err(ModelError::NotProvided(
                "fmi2SetTime before initialization".into(),
            )),
        }
    }

    /// `x = [cart.position, cart.velocity, servo.integral]`.
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        if self.axis.is_none() {
            return Err(ModelError::NotProvided(
                "fmi2SetContinuousStates before initialization".into(),
            ));
        }
        self.state = AxisState {
            x: x[0],
            v: x[1],
            z: x[2],
        };
        Ok(())
    }

    fn save_state(&self, w: &mut Writer) {
        let r = self.inputs.reference.coefficients();
        w.f64s(&r[3..]);
        w.f64(self.inputs.load.value(1));
        if self.axis.is_some() {
            w.f64s(&[self.state.x, self.state.v, self.state.z]);
        }
    }

    fn restore_state(
        &mut self,
        r: &mut Reader<'_>,
        initialized: Option<(&Experiment, f64)>,
    ) -> Result<(), ModelError> {
        let jerk = r.f64("ref.acceleration derivative 1")?;
        let snap = r.f64("ref.acceleration derivative 2")?;
        let load_rate = r.f64("load.force derivative 1")?;
        self.inputs.reference.set_derivative(1, jerk);
        self.inputs.reference.set_derivative(2, snap);
        self.inputs.load.set_derivative(1, load_rate);
        if let Some((experiment, _)) = initialized {
            self.exit_initialization(experiment, &mut Notes::new())?;
            let [x, v, z] = r.f64_array::<3>("axis state")?;
            self.state = AxisState { x, v, z };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_halves_fit() {
        fmu_core::table::check::<ServoAxis>().unwrap();
    }
}
