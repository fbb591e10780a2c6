// The library is named for the FMI modelIdentifier, which is not snake case.
#![allow(non_snake_case)]
//! The `MovingCantileverBeam` FMU: the variable table ([`variables`]) and the adapter that joins
//! the planner and the beam plant to the model-agnostic FMI 2.0 layer (`fmi2`).
//!
//! Parameters are collected while the instance is instantiated or initializing; at
//! `fmi2ExitInitializationMode` they are validated (an error names the parameter and why) and
//! the planner and the plant are built ([`sim::Sim::build`]). `fmi2DoStep` then advances the
//! modal state exactly and refreshes the outputs without allocating.

mod params;
mod sim;
pub mod variables;

use fmi2::{Model, ModelDefinition, ModelError};
use params::{take, Params};
use sim::{CartInputs, Sim};
use variables::{vr, Output, OMEGAS, OUTPUTS};

pub use variables::DEFINITION;

/// One instance of the FMU.
#[derive(Debug, Clone)]
pub struct MovingBeam {
    params: Params,
    inputs: CartInputs,
    sim: Option<Sim>,
    outputs: [f64; OUTPUTS],
}

/// Format version of [`MovingBeam::serialize`]'s payload.
const PAYLOAD_VERSION: u8 = 1;

fn unknown(vr: u32) -> ModelError {
    ModelError::NotProvided(format!("value reference {vr}"))
}

impl MovingBeam {
    fn refresh_outputs(&mut self) {
        if let Some(sim) = &self.sim {
            sim.outputs(&self.inputs, &mut self.outputs);
        }
    }

    fn output_index(vr: u32) -> Option<usize> {
        let i = vr.checked_sub(vr::OUTPUT_BASE)? as usize;
        (i < OUTPUTS).then_some(i)
    }
}

impl Model for MovingBeam {
    const DEFINITION: &'static ModelDefinition = &DEFINITION;

    fn new() -> Self {
        MovingBeam {
            params: Params::from_table(),
            inputs: CartInputs::default(),
            sim: None,
            outputs: [0.0; OUTPUTS],
        }
    }

    fn set_real(&mut self, r: u32, value: f64) -> Result<(), ModelError> {
        match r {
            vr::CART_POSITION => self.inputs.position = value,
            vr::CART_VELOCITY => self.inputs.velocity = value,
            vr::CART_ACCELERATION => {
                self.inputs.acceleration = value;
                self.inputs.jerk = 0.0;
                self.inputs.snap = 0.0;
            }
            _ => return self.params.set_real(r, value),
        }
        self.refresh_outputs();
        Ok(())
    }

    fn set_integer(&mut self, r: u32, value: i32) -> Result<(), ModelError> {
        self.params.set_integer(r, value)
    }

    fn set_boolean(&mut self, r: u32, value: bool) -> Result<(), ModelError> {
        self.params.set_boolean(r, value)
    }

    fn set_string(&mut self, r: u32, value: &str) -> Result<(), ModelError> {
        self.params.set_string(r, value)
    }

    fn get_real(&self, r: u32) -> Result<f64, ModelError> {
        if let Some(x) = self.params.real(r) {
            return Ok(x);
        }
        match r {
            vr::CART_POSITION => return Ok(self.inputs.position),
            vr::CART_VELOCITY => return Ok(self.inputs.velocity),
            vr::CART_ACCELERATION => return Ok(self.inputs.acceleration),
            _ => {}
        }
        if let Some(i) = Self::output_index(r) {
            return Ok(self.outputs[i]);
        }
        let k = r.checked_sub(vr::OMEGA_BASE).map(|k| k as usize);
        match (k, &self.sim) {
            (Some(k), Some(sim)) if k < OMEGAS => Ok(sim.omegas[k]),
            (Some(k), None) if k < OMEGAS => Ok(0.0),
            _ => Err(unknown(r)),
        }
    }

    fn get_integer(&self, r: u32) -> Result<i32, ModelError> {
        self.params.integer(r).ok_or_else(|| unknown(r))
    }

    fn get_boolean(&self, r: u32) -> Result<bool, ModelError> {
        self.params.boolean(r).ok_or_else(|| unknown(r))
    }

    fn get_string(&self, r: u32) -> Result<&str, ModelError> {
        self.params.string(r).ok_or_else(|| unknown(r))
    }

    fn exit_initialization(&mut self, start_time: f64) -> Result<(), ModelError> {
        self.sim = Some(Sim::build(&self.params, start_time)?);
        self.refresh_outputs();
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        let sim = self.sim.as_mut().ok_or_else(|| ModelError::Step {
            time: t,
            step: h,
            reason: "the model is not initialized".into(),
        })?;
        sim.step(t, h, &self.inputs)?;
        if !sim.drives_cart() {
            self.inputs = self.inputs.advanced(h);
        }
        self.refresh_outputs();
        Ok(())
    }

    fn set_real_input_derivative(
        &mut self,
        r: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        match (r, order) {
            (vr::CART_ACCELERATION, 1) => self.inputs.jerk = value,
            (vr::CART_ACCELERATION, 2) => self.inputs.snap = value,
            _ => {
                return Err(ModelError::NotProvided(format!(
                    "input derivative of order {order} of value reference {r} (only cart.acceleration's are used)"
                )))
            }
        }
        self.refresh_outputs();
        Ok(())
    }

    fn get_real_output_derivative(&self, r: u32, order: u32) -> Result<f64, ModelError> {
        let sim = self.sim.as_ref().ok_or_else(|| {
            ModelError::NotProvided("output derivatives before initialization".into())
        })?;
        let order = order as usize;
        let base = match Self::output_index(r) {
            Some(i) if i == Output::FfPosition as usize => 0,
            Some(i) if i == Output::FfVelocity as usize => 1,
            Some(i) if i == Output::FfAcceleration as usize => 2,
            Some(i) if i == Output::DrivePosition as usize => 0,
            Some(i) if i == Output::DriveVelocity as usize => 1,
            Some(i) if i == Output::DriveAcceleration as usize => 2,
            _ => {
                return Err(ModelError::NotProvided(format!(
                    "derivatives of value reference {r} (provided for ff.* and drive.*)"
                )))
            }
        };
        let is_drive =
            Self::output_index(r).is_some_and(|i| i <= Output::DriveAcceleration as usize);
        if is_drive && !sim.drives_cart() {
            let i = &self.inputs;
            let d = [i.position, i.velocity, i.acceleration, i.jerk, i.snap];
            return Ok(d.get(base + order).copied().unwrap_or(0.0));
        }
        Ok(sim.ff.get(base + order).copied().unwrap_or(0.0))
    }

    fn serialize(&self, out: &mut Vec<u8>) {
        out.push(PAYLOAD_VERSION);
        self.params.write(out);
        for x in [
            self.inputs.position,
            self.inputs.velocity,
            self.inputs.acceleration,
            self.inputs.jerk,
            self.inputs.snap,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        match &self.sim {
            None => out.push(0),
            Some(sim) => {
                out.push(1);
                let state = sim.state.to_bytes();
                out.extend_from_slice(&(state.len() as u32).to_le_bytes());
                out.extend_from_slice(&state);
            }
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
        let (params, mut rest) = Params::read(rest)?;
        let mut real = || {
            let x = take::<8>(&mut rest).map(f64::from_le_bytes)?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(ModelError::State(format!("cart input {x} is not finite")))
            }
        };
        let inputs = CartInputs {
            position: real()?,
            velocity: real()?,
            acceleration: real()?,
            jerk: real()?,
            snap: real()?,
        };
        let mut model = MovingBeam {
            params,
            inputs,
            sim: None,
            outputs: [0.0; OUTPUTS],
        };
        let [built] = take::<1>(&mut rest)?;
        match built {
            0 => {}
            1 => {
                let len = u32::from_le_bytes(take(&mut rest)?) as usize;
                if rest.len() != len {
                    return Err(ModelError::State(format!(
                        "modal state of {len} bytes announced, {} present",
                        rest.len()
                    )));
                }
                let state = beam::ModalState::from_bytes(rest)
                    .map_err(|e| ModelError::State(e.to_string()))?;
                let mut sim = Sim::build(&model.params, state.time)?;
                sim.restore(state)?;
                model.sim = Some(sim);
                model.refresh_outputs();
                return Ok(model);
            }
            b => return Err(ModelError::State(format!("bad phase byte {b}"))),
        }
        if !rest.is_empty() {
            return Err(ModelError::State(format!("{} trailing bytes", rest.len())));
        }
        Ok(model)
    }
}

fmi2::export_fmi2!(MovingBeam);
