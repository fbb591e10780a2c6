//! The running simulation of one instance: the planner and the plant built at exit of
//! initialization, the modal state, and the outputs computed from them.

use crate::params::Params;
use crate::variables::{
    Output, MAX_DOFS, OMEGAS, OUTPUTS, PAPER_FD_STEP, SHAPE_INTERVALS, SHAPE_V0,
};
use beam::{
    BeamError, BeamProperties, Cart, Discretization, ModalState, Plant, PlantConfig, Sensor,
    Stepper, CART_DERIVATIVES,
};
use fmi2::ModelError;
use planner::{BeamProfile, Expr, PlanError, Planner, PlannerConfig};

/// Derivatives of the planned input kept per time: `f, f', ..., f^(5)` (what the plant's smooth
/// step takes).
pub const FF_DERIVATIVES: usize = CART_DERIVATIVES;

/// The cart motion from the inputs (`planner.drivesCart = false`): the values the master set at
/// the current communication point and the slope of the acceleration over the next step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CartInputs {
    /// `cart.position`, m.
    pub position: f64,
    /// `cart.velocity`, m/s.
    pub velocity: f64,
    /// `cart.acceleration`, m/s^2.
    pub acceleration: f64,
    /// Input derivative of `cart.acceleration` of order 1, m/s^3; 0 unless the master sets it.
    pub jerk: f64,
    /// Input derivative of `cart.acceleration` of order 2, m/s^4; 0 unless the master sets it.
    pub snap: f64,
}

impl CartInputs {
    /// The cart kinematics `h` seconds later for the acceleration
    /// `a + jerk (t - t_k) + snap (t - t_k)^2 / 2` (the input polynomial of FMI 2.0's input
    /// derivatives).
    pub fn advanced(&self, h: f64) -> CartInputs {
        let (a, j, s) = (self.acceleration, self.jerk, self.snap);
        CartInputs {
            position: self.position
                + h * (self.velocity + h * (a / 2.0 + h * (j / 6.0 + h * s / 24.0))),
            velocity: self.velocity + h * (a + h * (j / 2.0 + h * s / 6.0)),
            acceleration: a + h * (j + h * s / 2.0),
            jerk: j + h * s,
            snap: s,
        }
    }

    /// `[f, f', ..., f^(5)]` at `tau` seconds into the step of the input polynomial.
    fn derivatives_at(&self, tau: f64, out: &mut [f64]) {
        let c = self.advanced(tau);
        let d = [c.position, c.velocity, c.acceleration, c.jerk, c.snap, 0.0];
        for (o, x) in out.iter_mut().zip(d) {
            *o = x;
        }
    }
}

/// Planner, plant and state of an initialized instance.
#[derive(Debug, Clone)]
pub struct Sim {
    pub planner: Planner,
    pub plant: Plant,
    stepper: Stepper,
    pub state: ModalState,
    probe: Sensor,
    shape: Vec<Sensor>,
    drives_cart: bool,
    /// Start and end of the move, s: the steps are split there.
    events: [f64; 2],
    /// `f, f', ...` of the planned input at the current time.
    pub ff: [f64; FF_DERIVATIVES],
    /// Planned tip position and rotation at the current time.
    ff_tip: [f64; 2],
    /// Natural frequencies `beam.omega1..`, rad/s.
    pub omegas: [f64; OMEGAS],
}

fn parameter(name: &'static str, reason: impl std::fmt::Display) -> ModelError {
    ModelError::Parameter {
        name,
        reason: reason.to_string(),
    }
}

/// The parameter a planner error is about.
fn plan_error(e: PlanError) -> ModelError {
    let name = match &e {
        PlanError::Expression { what, .. }
        | PlanError::BadProfile { what, .. }
        | PlanError::ProfileNotSmooth { what, .. } => {
            if what.contains("rho") {
                "beam.rho"
            } else {
                "beam.EI"
            }
        }
        PlanError::BadLength { .. } => "beam.L",
        PlanError::BadTipMass { .. } => "beam.tipMass",
        PlanError::BadTipInertia { .. } => "beam.tipInertia",
        PlanError::BadGevreyOrder { .. } | PlanError::BumpQuadrature { .. } => "planner.s",
        PlanError::BadDuration { .. } => "planner.T",
        PlanError::BadStartTime { .. } => "planner.t0",
        PlanError::BadTermCount { .. } => "planner.N",
        PlanError::BadTrajectory { what, .. } => {
            if *what == "y0" {
                "planner.y0"
            } else {
                "planner.yT"
            }
        }
        PlanError::EigenSearch { .. } => "beam.EI",
        PlanError::SeriesDiverges { .. } => {
            return parameter(
                "planner.T",
                format!("{e} (parameters planner.T, planner.s, planner.N)"),
            )
        }
    };
    parameter(name, e)
}

/// The parameter a plant error is about.
fn beam_error(e: BeamError) -> ModelError {
    let name = match &e {
        BeamError::Length(_) => "beam.L",
        BeamError::TipMass(_) => "beam.tipMass",
        BeamError::TipInertia(_) => "beam.tipInertia",
        BeamError::Rho { .. } => "beam.rho",
        BeamError::Ei { .. } | BeamError::StiffnessNotDefinite => "beam.EI",
        BeamError::Elements(_) | BeamError::Intervals(_) => "model.elements",
        BeamError::Degree(_) => "model.degree",
        BeamError::Modes(_) | BeamError::TooManyModes { .. } => "model.modes",
        BeamError::Damping(_) => "beam.damping",
        BeamError::SensorPosition { .. } => "probe.x",
        BeamError::MaxSubstep(_)
        | BeamError::StepLength(_)
        | BeamError::StateModes { .. }
        | BeamError::StateBytes { .. } => "model.discretization",
    };
    parameter(name, e)
}

fn count(name: &'static str, v: i32) -> Result<usize, ModelError> {
    usize::try_from(v).map_err(|_| parameter(name, format!("must be >= 0, got {v}")))
}

fn trajectory(name: &'static str, src: &str) -> Result<Expr, ModelError> {
    Expr::parse(src, "t").map_err(|e| parameter(name, e))
}

impl Sim {
    /// Validate the parameters and build everything the steps need, with the beam in the planned
    /// state at `start_time` (paper Example 2 for a non-constant `y0`).
    pub fn build(p: &Params, start_time: f64) -> Result<Sim, ModelError> {
        let profile = BeamProfile::new(p.length, p.tip_mass, p.tip_inertia, &p.rho, &p.ei)
            .map_err(plan_error)?;
        let config = PlannerConfig {
            profile: profile.clone(),
            y0: trajectory("planner.y0", &p.y0)?,
            yt: trajectory("planner.yT", &p.yt)?,
            t0: p.t0,
            duration: p.duration,
            s: p.s,
            n_terms: count("planner.N", p.n_terms)?,
        };
        let planner = Planner::new(&config).map_err(plan_error)?;

        let elements = count("model.elements", p.elements)?;
        let discretization = match p.discretization.as_str() {
            "fem" => Discretization::Fem {
                elements: if elements == 0 {
                    PlantConfig::DEFAULT_ELEMENTS
                } else {
                    elements
                },
                degree: count("model.degree", p.degree)?,
            },
            "fd" => Discretization::Fd {
                intervals: if elements == 0 {
                    (p.length / PAPER_FD_STEP).round().max(4.0) as usize
                } else {
                    elements
                },
            },
            other => {
                return Err(parameter(
                    "model.discretization",
                    format!("must be \"fem\" or \"fd\", got {other:?}"),
                ))
            }
        };
        let (dofs, size_parameter) = match discretization {
            Discretization::Fem { elements, degree } => (
                elements.saturating_mul(degree.saturating_sub(1)),
                "model.elements",
            ),
            Discretization::Fd { intervals } if elements == 0 => {
                (intervals.saturating_add(2), "beam.L")
            }
            Discretization::Fd { intervals } => (intervals.saturating_add(2), "model.elements"),
        };
        if dofs > MAX_DOFS {
            return Err(parameter(
                size_parameter,
                format!(
                    "the {} model would have {dofs} degrees of freedom, at most {MAX_DOFS} are supported",
                    p.discretization
                ),
            ));
        }
        let plant_config = PlantConfig {
            discretization,
            modes: count("model.modes", p.modes)?,
            static_correction: p.static_correction,
            damping: p.damping,
            ..PlantConfig::default()
        };
        let rho = |x: f64| profile.rho.eval(x);
        let ei = |x: f64| profile.ei.eval(x);
        let props = BeamProperties {
            length: p.length,
            tip_mass: p.tip_mass,
            tip_inertia: p.tip_inertia,
            rho: &rho,
            ei: &ei,
        };
        let plant = Plant::build(&props, &plant_config).map_err(beam_error)?;
        let probe = plant.sensor(p.probe_x).map_err(beam_error)?;
        let shape = (0..=SHAPE_INTERVALS)
            .map(|i| plant.sensor(p.length * i as f64 / SHAPE_INTERVALS as f64))
            .collect::<Result<Vec<_>, _>>()
            .map_err(beam_error)?;

        let mut omegas = [0.0; OMEGAS];
        let retained = plant.omegas().len().min(OMEGAS);
        omegas[..retained].copy_from_slice(&plant.omegas()[..retained]);
        if retained < OMEGAS {
            let exact = planner::natural_frequencies(&profile, OMEGAS).map_err(plan_error)?;
            omegas[retained..].copy_from_slice(&exact[retained..]);
        }

        let mut ff = [0.0; FF_DERIVATIVES];
        let ff_tip = planner.input_derivatives_and_tip(start_time, &mut ff).1;
        let state = plant.initial_state(
            start_time,
            &|x| {
                let s = planner.state(x, start_time);
                [s.w, s.w_x, s.w_t, s.w_xt]
            },
            ff[0],
            ff[1],
        );
        let stepper = Stepper::new(&plant);
        Ok(Sim {
            events: [p.t0, p.t0 + p.duration],
            planner,
            plant,
            stepper,
            state,
            probe,
            shape,
            drives_cart: p.drives_cart,
            ff,
            ff_tip,
            omegas,
        })
    }

    /// The planned input's derivatives and tip values at `t`.
    fn update_plan(&mut self, t: f64) {
        self.ff_tip = self.planner.input_derivatives_and_tip(t, &mut self.ff).1;
    }

    /// Replace the modal state (FMU state restore); the planned input follows its time.
    pub fn restore(&mut self, state: ModalState) -> Result<(), ModelError> {
        if state.modes() != self.plant.modes() {
            return Err(ModelError::State(format!(
                "state has {} modes, the model {}",
                state.modes(),
                self.plant.modes()
            )));
        }
        let finite = state.time.is_finite()
            && state
                .eta
                .iter()
                .chain(&state.eta_dot)
                .all(|x| x.is_finite());
        if !finite {
            return Err(ModelError::State("modal state is not finite".into()));
        }
        let t = state.time;
        self.state = state;
        self.update_plan(t);
        Ok(())
    }

    /// Advance from `t` by `h`. With the planner driving the cart, the step is split at the start
    /// and end of the move and the smooth acceleration is integrated exactly; otherwise the
    /// acceleration `inputs.acceleration + inputs.jerk (t - t_k)` drives the beam.
    pub fn step(&mut self, t: f64, h: f64, inputs: &CartInputs) -> Result<(), ModelError> {
        let end = t + h;
        let fail = |e: BeamError| ModelError::Step {
            time: t,
            step: h,
            reason: e.to_string(),
        };
        self.state.time = t;
        if self.drives_cart {
            let planner = &self.planner;
            let mut tip = self.ff_tip;
            let mut accel = |tau: f64, out: &mut [f64]| {
                // The last call is at the step end: its tip values are the outputs'.
                tip = planner.input_derivatives_and_tip(tau, out).1;
            };
            let mut from = t;
            for cut in self.events.into_iter().chain([end]) {
                if cut > from && cut <= end {
                    self.plant
                        .step_smooth(&mut self.stepper, &mut self.state, cut - from, &mut accel)
                        .map_err(fail)?;
                    from = cut;
                }
            }
            self.ff_tip = tip;
        } else if inputs.snap == 0.0 {
            self.plant
                .step_linear(
                    &mut self.stepper,
                    &mut self.state,
                    h,
                    inputs.acceleration,
                    inputs.jerk,
                )
                .map_err(fail)?;
        } else {
            // A quadratic acceleration: its degree-7 Hermite interpolant in the smooth step is
            // exact. The inputs start afresh at every communication point.
            self.stepper.forget_acceleration();
            let mut accel = |tau: f64, out: &mut [f64]| inputs.derivatives_at(tau - t, out);
            self.plant
                .step_smooth(&mut self.stepper, &mut self.state, h, &mut accel)
                .map_err(fail)?;
        }
        self.state.time = end;
        match self.stepper.cart_at(end) {
            // The smooth step's last callback was at `end` (bitwise): reuse its cart motion and
            // tip values (f^(5) is not an output).
            Some(c) if self.drives_cart => {
                self.ff = [c.position, c.velocity, c.acceleration, c.jerk, c.snap, 0.0];
            }
            _ => self.update_plan(end),
        }
        Ok(())
    }

    /// The cart motion applied to the beam at the current time.
    pub fn cart(&self, inputs: &CartInputs) -> Cart {
        if self.drives_cart {
            Cart {
                position: self.ff[0],
                velocity: self.ff[1],
                acceleration: self.ff[2],
                jerk: self.ff[3],
                snap: self.ff[4],
            }
        } else {
            Cart {
                position: inputs.position,
                velocity: inputs.velocity,
                acceleration: inputs.acceleration,
                jerk: inputs.jerk,
                snap: inputs.snap,
            }
        }
    }

    /// Every Real output at the current time.
    pub fn outputs(&self, inputs: &CartInputs, out: &mut [f64; OUTPUTS]) {
        let cart = self.cart(inputs);
        let (plant, st) = (&self.plant, &self.state);
        out[Output::DrivePosition as usize] = cart.position;
        out[Output::DriveVelocity as usize] = cart.velocity;
        out[Output::DriveAcceleration as usize] = cart.acceleration;
        out[Output::FfPosition as usize] = self.ff[0];
        out[Output::FfVelocity as usize] = self.ff[1];
        out[Output::FfAcceleration as usize] = self.ff[2];
        out[Output::FfTipPosition as usize] = self.ff_tip[0];
        out[Output::FfTipRotation as usize] = self.ff_tip[1];
        out[Output::TipPosition as usize] = plant.tip_position(st, &cart);
        out[Output::TipVelocity as usize] = plant.tip_velocity(st, &cart);
        out[Output::TipRotation as usize] = plant.tip_rotation(st, &cart);
        out[Output::BaseForce as usize] = plant.base_force(st, &cart);
        out[Output::BaseMoment as usize] = plant.base_moment(st, &cart);
        out[Output::VibrationEnergy as usize] = plant.vibration_energy(st);
        out[Output::ProbeW as usize] = self.probe.w(st, &cart);
        let norms = plant.norms(st, &cart);
        out[Output::NormH2 as usize] = norms.w_h2;
        out[Output::VelocityNormL2 as usize] = norms.wt_l2;
        for (i, s) in self.shape.iter().enumerate() {
            out[Output::Shape0 as usize + i] = s.w(st, &cart);
            out[SHAPE_V0 + i] = s.w_t(st, &cart);
        }
    }

    /// Whether the cart follows the planner.
    pub fn drives_cart(&self) -> bool {
        self.drives_cart
    }
}
