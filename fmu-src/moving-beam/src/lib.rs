//! The `MovingCantileverBeam` model: the variable table ([`variables`]) and the adapter that
//! joins the planner and the beam plant to the FMU core (`fmu_core`); the cdylib that exports
//! it through FMI 2.0 is the crate `moving-beam-fmu`.
//!
//! Parameters are collected while the instance is instantiated or initializing; at exit of
//! initialization they are validated (an error names the parameter and why) and the planner
//! and the plant are built ([`sim::Sim::build`]). A step then advances the modal state exactly
//! without allocating; every output is computed from the state when it is read.
#![forbid(unsafe_code)]

pub mod commands;
mod errors;
pub mod feedforward;
pub mod motion;
pub mod sim;
pub mod variables;

use beam::{Cart, ModalState};
use fmu_core::codec::{Reader, Writer};
use fmu_core::model::Notes;
use fmu_core::{Access, EventUpdate, Experiment, Model, ModelDefinition, ModelError, TaylorInput};
use planner::chain::MAX_STEPS;
use planner::shape::MAX_FUNCTIONS;
use planner::{ChainState, Move, Step};
use sim::Sim;
use variables::{Params, ACCESS, MAX_DOFS, ME_MODES};

pub use variables::DEFINITION;

/// The cart inputs `cart.position`, `cart.velocity`, `cart.acceleration` and the acceleration's
/// input derivatives of orders 1 and 2 (jerk and snap), m, m/s, m/s^2, m/s^3, m/s^4.
pub type Kinematics = TaylorInput<5, 3>;

/// One instance of the model.
#[derive(Debug, Clone)]
pub struct MovingBeam {
    params: Params,
    cart: Kinematics,
    /// `cmd.position` as last set, m (`None` until the master sets it).
    command: Option<f64>,
    /// The value of `cmd.position` a move was last started (or refused) for, m: a move starts
    /// when `command` differs from it.
    command_seen: Option<f64>,
    sim: Option<Sim>,
}

impl MovingBeam {
    /// The parameters as set so far.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The simulation, once initialized.
    pub fn sim(&self) -> Option<&Sim> {
        self.sim.as_ref()
    }

    /// An output computed from the simulation and the applied cart motion (0 before
    /// initialization).
    fn computed(&self, f: impl FnOnce(&Sim, &Cart) -> f64) -> Result<f64, ModelError> {
        self.simulated(|s| f(s, &s.cart(&self.cart)))
    }

    /// An output computed from the simulation alone (0 before initialization): no cart motion
    /// formed for outputs that do not use it.
    fn simulated(&self, f: impl FnOnce(&Sim) -> f64) -> Result<f64, ModelError> {
        Ok(self.sim.as_ref().map_or(0.0, f))
    }

    /// `shape.wI`.
    fn shape_w(&self, i: usize) -> Result<f64, ModelError> {
        self.computed(|s, c| s.shape[i].w(&s.state, c))
    }

    /// `shape.vI`.
    fn shape_v(&self, i: usize) -> Result<f64, ModelError> {
        self.computed(|s, c| s.shape[i].w_t(&s.state, c))
    }

    /// `beam.omega(k+1)`.
    fn omega(&self, k: usize) -> Result<f64, ModelError> {
        self.computed(|s, _| s.omegas[k])
    }

    /// `plannerModel.omega(k+1)`.
    fn planner_omega(&self, k: usize) -> Result<f64, ModelError> {
        self.computed(|s, _| s.planner_omegas[k])
    }

    /// The `n`-th time derivative of the planned input `f` (0 above `f^(5)`).
    fn ff_derivative(&self, n: usize) -> Result<f64, ModelError> {
        let sim = self.initialized()?;
        Ok(sim.ff().get(n).copied().unwrap_or(0.0))
    }

    /// The `n`-th time derivative of the applied cart position: the plan's, or the input
    /// polynomial's (0 above its degree).
    fn drive_derivative(&self, n: usize) -> Result<f64, ModelError> {
        let sim = self.initialized()?;
        if sim.drives_cart() {
            return self.ff_derivative(n);
        }
        Ok(self.cart.coefficients().get(n).copied().unwrap_or(0.0))
    }

    fn initialized(&self) -> Result<&Sim, ModelError> {
        self.sim.as_ref().ok_or_else(|| {
            ModelError::NotProvided("output derivatives before initialization".into())
        })
    }

    /// `cmd.position`, m: once initialized, a target the plan cannot take (outside the travel,
    /// or no commands possible on this plan) is ignored with a warning; before, it is checked
    /// at exit of initialization.
    fn set_command(&mut self, x: f64) -> Result<(), ModelError> {
        if let Some(reason) = self.sim.as_ref().and_then(|s| s.command_refusal(x)) {
            return Err(ModelError::Ignored {
                name: "cmd.position",
                reason: format!("{x} m: {reason}"),
            });
        }
        self.command = Some(x);
        Ok(())
    }

    /// The new value of `cmd.position`, if it changed since the last move it started.
    fn take_command(&mut self) -> Option<f64> {
        let new = self.command?;
        if self.command_seen.map(f64::to_bits) == Some(new.to_bits()) {
            return None;
        }
        self.command_seen = Some(new);
        Some(new)
    }

    /// `modal.eta(K+1)`: the modal coordinate of mode `K` (0-based), 0 beyond `model.modes`
    /// and before initialization.
    fn modal_eta<const K: usize>(&self) -> Result<f64, ModelError> {
        Ok(self
            .sim
            .as_ref()
            .and_then(|s| s.state.eta.get(K).copied())
            .unwrap_or(0.0))
    }

    /// `modal.etaDot(K+1)` = `der(modal.eta(K+1))`.
    fn modal_eta_dot<const K: usize>(&self) -> Result<f64, ModelError> {
        Ok(self
            .sim
            .as_ref()
            .and_then(|s| s.state.eta_dot.get(K).copied())
            .unwrap_or(0.0))
    }

    /// `der(modal.etaDot(K+1))`: the modal equation's acceleration at the current time, state
    /// and applied cart acceleration (0 beyond `model.modes`).
    fn modal_eta_ddot<const K: usize>(&self) -> Result<f64, ModelError> {
        self.computed(|s, c| {
            if K < s.plant.modes() {
                s.plant.eta_ddot(K, &s.state, c.acceleration)
            } else {
                0.0
            }
        })
    }

    /// The input derivative of `cart.acceleration` of `order` (1: jerk, 2: snap).
    fn set_acceleration_derivative(&mut self, order: u32, x: f64) -> Result<(), ModelError> {
        fmu_core::input::set_derivative(&mut self.cart, "cart.acceleration", order, x)
    }
}

impl Model for MovingBeam {
    const DEFINITION: &'static ModelDefinition = &DEFINITION;
    const ACCESS: &'static [Access<Self>] = &ACCESS;

    fn new() -> Self {
        MovingBeam {
            params: Params::default(),
            cart: Kinematics::zero(),
            command: None,
            command_seen: None,
            sim: None,
        }
    }

    fn exit_initialization(
        &mut self,
        experiment: &Experiment,
        notes: &mut Notes,
    ) -> Result<(), ModelError> {
        let mut sim = Sim::build(&self.params, experiment, None)?;
        for w in sim.limit_warnings() {
            notes.warn(w);
        }
        commands::prepare_limit_checks(&sim.chain, sim.limits());
        sim.warn_combined_limits(0, notes);
        if let Some(x) = self.command {
            if let Some(reason) = sim.command_refusal(x) {
                notes.warn(format!(
                    "cmd.position = {x} m: {reason}; the value is ignored"
                ));
                self.command_seen = Some(x);
            }
        }
        self.sim = Some(sim);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, notes: &mut Notes) -> Result<(), ModelError> {
        let command = self.take_command();
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::not_initialized(t, h))?;
        let taken = commands::taken(&sim.chain);
        sim.settle_before_step(t, h, command);
        sim.commands_at(t, command, notes);
        sim.step(t, h, &self.cart, notes)?;
        sim.warn_combined_limits(taken, notes);
        if !sim.drives_cart() {
            self.cart.advance(h);
        }
        Ok(())
    }

    fn check_model_exchange(&self) -> Result<(), ModelError> {
        match &self.sim {
            Some(sim) if sim.plant.modes() > ME_MODES => Err(ModelError::parameter(
                "model.modes",
                format!(
                    "{} modes: Model Exchange integrates at most {ME_MODES} (the states the \
                     modelDescription declares); use Co-Simulation for more",
                    sim.plant.modes()
                ),
            )),
            _ => Ok(()),
        }
    }

    fn set_time(&mut self, t: f64) -> Result<(), ModelError> {
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::NotProvided("fmi2SetTime before initialization".into()))?;
        sim.set_time(t)
    }

    /// `x = [eta_1 .. eta_ME_MODES, eta'_1 .. eta'_ME_MODES]`; the values of modes beyond
    /// `model.modes` are ignored (those states are held at 0).
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        let sim = self.sim.as_mut().ok_or_else(|| {
            ModelError::NotProvided("fmi2SetContinuousStates before initialization".into())
        })?;
        let n = sim.state.modes().min(ME_MODES);
        sim.state.eta[..n].copy_from_slice(&x[..n]);
        sim.state.eta_dot[..n].copy_from_slice(&x[ME_MODES..ME_MODES + n]);
        sim.state_changed();
        Ok(())
    }

    /// The states' nominals: the quasi-static response of mode `k` to a cart acceleration of
    /// 1 m/s^2, `|b_k| / omega_k^2` (in sqrt(kg) m), and `|b_k| / omega_k` for its velocity
    /// (an integrator's absolute tolerance is commonly its relative tolerance times these, so
    /// the higher modes, whose coordinates are small, are resolved relative to their size);
    /// 1 for the states beyond `model.modes` and before initialization.
    fn nominals_of_continuous_states(&self, out: &mut [f64]) {
        out.fill(1.0);
        let Some(sim) = &self.sim else {
            return;
        };
        let (omega, b) = (sim.plant.omegas(), sim.plant.participation());
        for k in 0..sim.plant.modes().min(ME_MODES) {
            let nominal = b[k].abs() / omega[k];
            if nominal > 0.0 && nominal.is_finite() {
                out[k] = nominal / omega[k];
                out[ME_MODES + k] = nominal;
            }
        }
    }

    /// The commands due at `t` exactly as a communication point of Co-Simulation has them
    /// (moves ended folded, schedule entries up to `t`, a new `cmd.position`), then the next
    /// time event: the next start or end of a move or schedule entry.
    fn event_update(&mut self, t: f64, notes: &mut Notes) -> Result<EventUpdate, ModelError> {
        let command = self.take_command();
        let sim = self
            .sim
            .as_mut()
            .ok_or_else(|| ModelError::NotProvided("events before initialization".into()))?;
        let taken = commands::taken(&sim.chain);
        sim.commands_at(t, command, notes);
        sim.warn_combined_limits(taken, notes);
        sim.set_time(t)?;
        Ok(EventUpdate {
            next_event_time: sim.next_event_after(t),
            ..EventUpdate::default()
        })
    }

    fn save_state(&self, w: &mut Writer) {
        let c = self.cart.coefficients();
        w.f64s(&c[3..]);
        for x in [self.command, self.command_seen] {
            w.bool(x.is_some());
            w.f64(x.unwrap_or(0.0));
        }
        if let Some(sim) = &self.sim {
            w.bool(sim.minimal_move.is_some());
            if let Some(mv) = &sim.minimal_move {
                w.f64s(&[mv.start, mv.duration, mv.amplitude]);
                w.u64(mv.weights.len() as u64);
                w.f64s(&mv.weights);
            }
            w.u64(sim.state.modes() as u64);
            w.f64s(&sim.state.eta);
            w.f64s(&sim.state.eta_dot);
            let (chain, next_entry) = sim.commands_state();
            w.u64(next_entry as u64);
            w.f64s(&[chain.time, chain.folded, chain.folded_duration]);
            w.u64(chain.folded_count);
            w.u64(chain.steps.len() as u64);
            for s in &chain.steps {
                w.f64s(&[s.start, s.amplitude, s.duration]);
                w.u64(s.weights.len() as u64);
                w.f64s(&s.weights);
            }
            w.bool(sim.commands_exceeded);
        }
    }

    fn restore_state(
        &mut self,
        r: &mut Reader<'_>,
        initialized: Option<(&Experiment, f64)>,
    ) -> Result<(), ModelError> {
        let jerk = r.f64("cart.acceleration derivative 1")?;
        let snap = r.f64("cart.acceleration derivative 2")?;
        self.cart.set_derivative(1, jerk);
        self.cart.set_derivative(2, snap);
        let mut optional = |what| -> Result<Option<f64>, ModelError> {
            let set = r.bool(what)?;
            let x = r.f64(what)?;
            Ok(set.then_some(x))
        };
        self.command = optional("cmd.position")?;
        self.command_seen = optional("cmd.position seen")?;
        let Some((experiment, time)) = initialized else {
            return Ok(());
        };
        let carried = read_move(r)?;
        let mut sim = Sim::build(&self.params, experiment, carried.as_ref())?;
        let modes = r.count("mode count", MAX_DOFS)?;
        let mut read = |field| (0..modes).map(|_| r.f64(field)).collect();
        let eta: Result<Vec<f64>, _> = read("eta");
        let eta_dot: Result<Vec<f64>, _> = read("eta_dot");
        let state = ModalState {
            time,
            eta: eta?,
            eta_dot: eta_dot?,
        };
        let (chain, next_entry) = read_commands(r)?;
        sim.commands_exceeded = r.bool("limits exceeded by a command")?;
        sim.restore(state, time, chain, next_entry)?;
        self.sim = Some(sim);
        Ok(())
    }
}

/// The chain of commands of a saved state and its next schedule entry (validated by
/// [`Sim::restore`]).
fn read_commands(r: &mut Reader<'_>) -> Result<(ChainState, usize), ModelError> {
    let next_entry = r.count("next schedule entry", usize::MAX)?;
    let [time, folded, folded_duration] = r.f64_array::<3>("command chain")?;
    let folded_count = r.u64("folded moves")?;
    let n = r.count("command moves", MAX_STEPS)?;
    let steps = (0..n)
        .map(|_| {
            let [start, amplitude, duration] = r.f64_array::<3>("command move")?;
            let k = r.count("command move weights", MAX_FUNCTIONS)?;
            let weights = (0..k)
                .map(|_| r.f64("command move weight"))
                .collect::<Result<Vec<f64>, _>>()?;
            Ok(Step {
                start,
                amplitude,
                duration,
                weights,
            })
        })
        .collect::<Result<Vec<Step>, ModelError>>()?;
    Ok((
        ChainState {
            time,
            folded,
            folded_count,
            folded_duration,
            steps,
        },
        next_entry,
    ))
}

/// The minimal move of a saved state, if it carries one (start, duration, amplitude, weights;
/// [`Sim::build`] validates it).
fn read_move(r: &mut Reader<'_>) -> Result<Option<Move>, ModelError> {
    if !r.bool("minimal move flag")? {
        return Ok(None);
    }
    let [start, duration, amplitude] = r.f64_array::<3>("minimal move")?;
    let n = r.count("minimal move weights", MAX_FUNCTIONS)?;
    let weights = (0..n)
        .map(|_| r.f64("minimal move weight"))
        .collect::<Result<Vec<f64>, _>>()?;
    Ok(Some(Move {
        start,
        duration,
        amplitude,
        weights,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_halves_fit() {
        fmu_core::table::check::<MovingBeam>().unwrap();
    }
}
