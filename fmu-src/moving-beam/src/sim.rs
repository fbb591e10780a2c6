//! The running simulation of one instance: the planner and the plant built at exit of
//! initialization, the modal state, the planned motion at the current time, and the run-time
//! commands (`planner.schedule`, `cmd.position`) as a chain of moves on the plan.

use crate::commands::{self, Entry};
use crate::errors::{beam_error, limit_error, plan_error, BeamNames, PLANNER_MODEL, PLANT};
use crate::feedforward;
use crate::motion::{self, Motion};
use crate::variables::{Params, MAX_DOFS, OMEGAS, PAPER_FD_STEP, PLANNER_OMEGAS, SHAPE_INTERVALS};
use crate::Kinematics;
use beam::{
    BeamError, BeamProperties, Cart, Discretization, ModalState, Norms, Plant, PlantConfig, Sensor,
    Stepper, CART_DERIVATIVES,
};
use fmu_core::instance::TIME_TOL;
use fmu_core::model::Notes;
use fmu_core::{Experiment, ModelError};
use planner::{
    BeamProfile, ChainState, DriveLimits, Expr, Horizon, LimitReport, Move, MoveChain, MoveStatus,
    OptimizerSettings, PlannerConfig, TimeOptimizer, Timing,
};
use std::cell::Cell;
use std::sync::Arc;

/// Work one step may do over a moving plan, in units of [`substep_work`]: 3 to 5 ms on the
/// machines this is measured on (0.06 to 0.09 us per unit over modes 4..31 and `planner.N`
/// 1..40), so a doStep returns within 10 ms however long `h` is, with room for a loaded
/// machine. A longer step is discarded
/// with a reason; at the defaults (16 modes, N = 10) the bound is 0.83 s of moving plan.
pub const STEP_WORK_BUDGET: usize = 50_000;

/// The cost of one smooth sub-step in work units: a planner evaluation (growing as `N^2`) and
/// one exact Hermite step per mode, plus a fixed part; fitted to measured sub-step times.
pub fn substep_work(modes: usize, n_terms: usize) -> usize {
    24 + modes + n_terms * n_terms / 5
}

/// The extra work of one sub-step per move of a command held by the chain (one jet of the
/// bump each, of the order of the planner evaluation's: an estimate, not fitted).
fn step_work(n_terms: usize) -> usize {
    8 + n_terms * n_terms / 5
}

/// Derivatives of the planned input kept per time: `f, f', ..., f^(5)` (what the plant's smooth
/// step takes).
pub const FF_DERIVATIVES: usize = CART_DERIVATIVES;

/// The planned motion at one time: `f, f', ..., f^(5)` (m, m/s, ...; `f^(5)` is 0 where it
/// came from the smooth step's callback, it is not an output) and the planned tip position (m)
/// and rotation (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Planned {
    /// `f, f', ..., f^(5)`.
    pub ff: [f64; FF_DERIVATIVES],
    /// Planned tip position and rotation.
    pub tip: [f64; 2],
}

/// Values computed from the state when first read and kept until the state changes. A getter
/// takes `&self`, hence the cells; a clone (an FMU state) carries them with the state they
/// belong to.
#[derive(Debug, Clone, Default)]
struct Lazy {
    /// The planned motion at the current time (`None`: not evaluated since the step).
    plan: Cell<Option<Planned>>,
    /// [`Planned`] of the last constant flat output evaluated, by the bits of its value: at
    /// rest every step's plan is this one.
    quiet: Cell<Option<(u64, Planned)>>,
    /// The residual norms with the state generation and the bits of the cart motion they were
    /// computed for.
    norms: Cell<Option<(u64, [u64; 5], Norms)>>,
}

/// Planner, plant and state of an initialized instance.
#[derive(Debug, Clone)]
pub struct Sim {
    /// The planner of the move with the moves of the commands on top.
    pub chain: MoveChain,
    /// The entries of `planner.schedule`, validated.
    schedule: Arc<[Entry]>,
    /// The first schedule entry not yet given to the chain (those up to the current time are).
    next_entry: usize,
    /// The drive limits (the travel is checked for every command target).
    limits: DriveLimits,
    /// Peaks against the limits (`None`: fixed timing, no limit set).
    pub report: Option<LimitReport>,
    /// A command's move exceeded a limit together with the moves running with it (fixed
    /// timing; warned about when it was given: [`Self::warn_combined_limits`]).
    pub commands_exceeded: bool,
    /// The minimal move as plain data (`planner.timing = minimal`), for the FMU state.
    pub minimal_move: Option<Move>,
    /// The modal plant.
    pub plant: Plant,
    stepper: Stepper,
    /// The modal state at the current time.
    pub state: ModalState,
    /// Where a step is computed before it is accepted (no allocation per step).
    next: ModalState,
    /// The `probe.w` sensor.
    pub probe: Sensor,
    /// The `shape.*` sensors at `x = i L / 10`.
    pub shape: Vec<Sensor>,
    drives_cart: bool,
    /// Counts the changes of `state` (a key of the cached norms).
    generation: u64,
    lazy: Lazy,
    /// Natural frequencies `beam.omega1..`, rad/s.
    pub omegas: [f64; OMEGAS],
    /// The first natural frequencies of the beam the planner plans for, rad/s: `omegas` unless
    /// `plannerModel.sameAsBeam = false`, else the planner model's through the same
    /// discretization.
    pub planner_omegas: [f64; PLANNER_OMEGAS],
}

/// The interval the trajectories are checked on: the experiment's, up to the stop time the
/// layer lets a step reach (its tolerance included); without a stop time the planner's default
/// (`max(T, 10 s)` after the move).
fn horizon(experiment: &Experiment) -> Horizon {
    Horizon {
        start: experiment.start_time,
        stop: experiment
            .stop_time
            .map(|stop| stop + TIME_TOL * (1.0 + stop.abs())),
    }
}

/// The beam the planner plans for and the names of its parameters: the plant's `profile`, or
/// with `plannerModel.sameAsBeam = false` the `plannerModel.*` beam. The `plannerModel.*`
/// values are validated like `beam.*` in either case, so a bad value is refused whether or not
/// it is used yet.
fn planner_beam(p: &Params, profile: &BeamProfile) -> Result<(BeamProfile, BeamNames), ModelError> {
    let model = BeamProfile::new(
        p.pm_length,
        p.pm_tip_mass,
        p.pm_tip_inertia,
        &p.pm_rho,
        &p.pm_ei,
    )
    .map_err(|e| plan_error(e, PLANNER_MODEL))?;
    Ok(if p.planner_same {
        (profile.clone(), PLANT)
    } else {
        (model, PLANNER_MODEL)
    })
}

/// The modal plant of a beam.
fn build_plant(profile: &BeamProfile, config: &PlantConfig) -> Result<Plant, BeamError> {
    let rho = |x: f64| profile.rho.eval(x);
    let ei = |x: f64| profile.ei.eval(x);
    let props = BeamProperties {
        length: profile.length,
        tip_mass: profile.tip_mass,
        tip_inertia: profile.tip_inertia,
        rho: &rho,
        ei: &ei,
    };
    Plant::build(&props, config)
}

/// The first [`OMEGAS`] natural frequencies of `plant`'s beam, rad/s: the plant's modes, and
/// beyond the retained ones the exact frequencies of the series (`planner::natural_frequencies`).
fn first_frequencies(
    plant: &Plant,
    profile: &BeamProfile,
    names: BeamNames,
) -> Result<[f64; OMEGAS], ModelError> {
    let mut omegas = [0.0; OMEGAS];
    let retained = plant.omegas().len().min(OMEGAS);
    omegas[..retained].copy_from_slice(&plant.omegas()[..retained]);
    if retained < OMEGAS {
        let exact =
            planner::natural_frequencies(profile, OMEGAS).map_err(|e| plan_error(e, names))?;
        omegas[retained..].copy_from_slice(&exact[retained..]);
    }
    Ok(omegas)
}

fn count(name: &'static str, v: i32) -> Result<usize, ModelError> {
    usize::try_from(v).map_err(|_| ModelError::parameter(name, format!("must be >= 0, got {v}")))
}

fn trajectory(name: &'static str, src: &str) -> Result<Expr, ModelError> {
    Expr::parse(src, "t").map_err(|e| ModelError::parameter(name, e))
}

/// The discretization the parameters select, and the parameter that sets its size.
fn discretization(p: &Params) -> Result<(Discretization, &'static str), ModelError> {
    let elements = count("model.elements", p.elements)?;
    let (d, size_parameter) = match p.discretization.as_str() {
        "fem" => (
            Discretization::Fem {
                elements: if elements == 0 {
                    PlantConfig::DEFAULT_ELEMENTS
                } else {
                    elements
                },
                degree: count("model.degree", p.degree)?,
            },
            "model.elements",
        ),
        "fd" if elements == 0 => (
            Discretization::Fd {
                intervals: (p.length / PAPER_FD_STEP).round().max(4.0) as usize,
            },
            "beam.L",
        ),
        "fd" => (
            Discretization::Fd {
                intervals: elements,
            },
            "model.elements",
        ),
        other => {
            return Err(ModelError::parameter(
                "model.discretization",
                format!("must be \"fem\" or \"fd\", got {other:?}"),
            ))
        }
    };
    let dofs = match d {
        Discretization::Fem { elements, degree } => {
            elements.saturating_mul(degree.saturating_sub(1))
        }
        Discretization::Fd { intervals } => intervals.saturating_add(2),
    };
    if dofs > MAX_DOFS {
        return Err(ModelError::parameter(
            size_parameter,
            format!(
                "the {} model would have {dofs} degrees of freedom, at most {MAX_DOFS} are supported",
                p.discretization
            ),
        ));
    }
    Ok((d, size_parameter))
}

/// The planned motion of the parameters: the planner (with its limits and timing) in a chain
/// for the commands, and the validated schedule.
struct Plan {
    config: PlannerConfig,
    names: BeamNames,
    limits: DriveLimits,
    report: Option<LimitReport>,
    minimal_move: Option<Move>,
    chain: MoveChain,
    schedule: Vec<Entry>,
}

impl Plan {
    fn new(
        p: &Params,
        experiment: &Experiment,
        profile: &BeamProfile,
        carried: Option<&Move>,
    ) -> Result<Plan, ModelError> {
        let (planned_beam, names) = planner_beam(p, profile)?;
        let config = PlannerConfig {
            profile: planned_beam,
            y0: trajectory("planner.y0", &p.y0)?,
            yt: trajectory("planner.yT", &p.yt)?,
            t0: p.t0,
            duration: p.duration,
            s: p.s,
            n_terms: count("planner.N", p.n_terms)?,
            horizon: horizon(experiment),
        };
        let input = feedforward::cart_input(p)?;
        let motion = motion::plan(p, &config, carried, names, input)?;
        let limits = motion::drive_limits(p)?;
        let timing = motion::timing(p)?;
        let Motion {
            planner,
            report,
            shape: minimal_move,
            optimizer,
        } = motion;
        let mut chain = MoveChain::new(planner);
        if timing == Timing::Minimal {
            // The commands' moves are minimal too, planned on the same optimizer.
            let optimizer = match optimizer {
                Some(o) => o,
                None => TimeOptimizer::new(&OptimizerSettings::default())
                    .map_err(|e| ModelError::Initialization(e.to_string()))?,
            };
            chain = chain
                .with_minimal_commands(limits, input, optimizer)
                .map_err(|e| limit_error(e, names))?;
        }
        let schedule = commands::parse(&p.schedule)?;
        commands::validate(&schedule, experiment.start_time, &limits, timing, &chain)?;
        Ok(Plan {
            config,
            names,
            limits,
            report,
            minimal_move,
            chain,
            schedule,
        })
    }
}

/// `beam.omegaK`, `plannerModel.omegaK` and the planner model's retained modes, rad/s.
type Frequencies = ([f64; OMEGAS], [f64; PLANNER_OMEGAS], Vec<f64>);

/// The plant of the parameters with its sensors and the configuration it was built with.
struct PlantParts {
    plant: Plant,
    probe: Sensor,
    shape: Vec<Sensor>,
    config: PlantConfig,
    size_parameter: &'static str,
}

impl PlantParts {
    fn new(p: &Params, profile: &BeamProfile) -> Result<PlantParts, ModelError> {
        let (discretization, size_parameter) = discretization(p)?;
        let config = PlantConfig {
            discretization,
            modes: count("model.modes", p.modes)?,
            static_correction: p.static_correction,
            damping: p.damping,
            ..PlantConfig::default()
        };
        let beam_err = |e: BeamError| beam_error(e, size_parameter);
        let plant = build_plant(profile, &config).map_err(beam_err)?;
        let probe = plant.sensor(p.probe_x).map_err(beam_err)?;
        let shape = (0..=SHAPE_INTERVALS)
            .map(|i| plant.sensor(p.length * i as f64 / SHAPE_INTERVALS as f64))
            .collect::<Result<Vec<_>, _>>()
            .map_err(beam_err)?;
        Ok(PlantParts {
            plant,
            probe,
            shape,
            config,
            size_parameter,
        })
    }

    /// `beam.omegaK`, `plannerModel.omegaK`, and every retained mode's frequency of the planner
    /// model (rad/s; the shapers' design frequencies).
    fn frequencies(
        &self,
        p: &Params,
        profile: &BeamProfile,
        plan: &Plan,
    ) -> Result<Frequencies, ModelError> {
        let omegas = first_frequencies(&self.plant, profile, PLANT)?;
        let (model_omegas, modes) = if p.planner_same {
            (omegas, self.plant.omegas().to_vec())
        } else {
            // The planner model's beam through the plant's discretization: its frequencies
            // computed as beam.omegaK are.
            let model = build_plant(&plan.config.profile, &self.config)
                .map_err(|e| beam_error(e, self.size_parameter))?;
            let model_omegas = first_frequencies(&model, &plan.config.profile, plan.names)?;
            (model_omegas, model.omegas().to_vec())
        };
        let planner_omegas = std::array::from_fn(|k| model_omegas[k]);
        Ok((omegas, planner_omegas, modes))
    }
}

/// The two ways a step from `t` by `h` (s) can fail: the plant's error (fmi2Error), and a step
/// that cannot be done and leaves the simulation unchanged (fmi2Discard).
fn step_errors(
    t: f64,
    h: f64,
) -> (
    impl Fn(BeamError) -> ModelError + Copy,
    impl Fn(String) -> ModelError + Copy,
) {
    let fail = move |e: BeamError| ModelError::Step {
        time: t,
        step: h,
        reason: e.to_string(),
    };
    let discard = move |reason: String| ModelError::StepDiscarded {
        time: t,
        step: h,
        reason,
    };
    (fail, discard)
}

/// `[a, b]` (s) cut at the multiples `k dt` of the plant's longest smooth sub-step that lie
/// inside it (more than `1e-9 dt` from either end): the sub-steps' nodes are then the same
/// whatever the communication steps (1 ms and 10 ms steps meet the same nodes, also after a
/// move that ends between two points), and a step that is already one grid interval is one
/// piece. Each piece is at most `dt` long, so [`Plant::step_smooth`] takes it in one sub-step.
fn aligned_pieces(a: f64, b: f64, dt: f64) -> impl Iterator<Item = (f64, f64)> {
    let tol = 1e-9 * dt;
    let first = (a / dt).floor() + 1.0;
    let mut x = a;
    let mut k = first;
    std::iter::from_fn(move || {
        if x >= b {
            return None;
        }
        let mut y = b;
        // At most a few nodes within the tolerance of `x` are skipped.
        while k * dt < b - tol {
            let node = k * dt;
            k += 1.0;
            if node > x + tol {
                y = node;
                break;
            }
        }
        let piece = (x, y);
        x = y;
        Some(piece)
    })
}

impl Sim {
    /// Validate the parameters and build everything the steps need, with the beam in the planned
    /// state at the start time (paper Example 2 for a non-constant `y0`). `carried`: the minimal
    /// move of a restored FMU state, used (after its checks) instead of a new search.
    pub fn build(
        p: &Params,
        experiment: &Experiment,
        carried: Option<&Move>,
    ) -> Result<Sim, ModelError> {
        let start_time = experiment.start_time;
        let profile = BeamProfile::new(p.length, p.tip_mass, p.tip_inertia, &p.rho, &p.ei)
            .map_err(|e| plan_error(e, PLANT))?;
        let plan = Plan::new(p, experiment, &profile, carried)?;
        let plant = PlantParts::new(p, &profile)?;
        let (omegas, planner_omegas, mode_omegas) = plant.frequencies(p, &profile, &plan)?;
        let shaper = feedforward::shaper(p, &plan.config, start_time, &mode_omegas)?;
        let chain = match shaper {
            Some(s) => plan.chain.with_shaper(s),
            None => plan.chain,
        };
        if chain.shaper().is_none() {
            // The planner's interpolated unit step, which the planned motion of the move and of
            // every command comes from (`planner::unit_table`; about 0.5 ms for the paper's
            // beam): built here, so that no step allocates or pays for it.
            let _ = chain.planner().unit_table();
        }
        let PlantParts {
            plant,
            probe,
            shape,
            ..
        } = plant;

        let mut ff = [0.0; FF_DERIVATIVES];
        let ff_tip = chain.input_derivatives_and_tip(start_time, &mut ff).1;
        let state = plant.initial_state(
            start_time,
            &|x| {
                let s = chain.planner().state(x, start_time);
                [s.w, s.w_x, s.w_t, s.w_xt]
            },
            ff[0],
            ff[1],
        );
        let stepper = Stepper::new(&plant);
        let planned = Planned { ff, tip: ff_tip };
        let next = state.clone();
        let mut sim = Sim {
            next,
            chain,
            schedule: plan.schedule.into(),
            next_entry: 0,
            limits: plan.limits,
            report: plan.report,
            commands_exceeded: false,
            minimal_move: plan.minimal_move,
            plant,
            stepper,
            state,
            probe,
            shape,
            drives_cart: p.drives_cart,
            generation: 0,
            lazy: Lazy::default(),
            omegas,
            planner_omegas,
        };
        // Entries at the start time start there (the chain adds nothing at its own start:
        // the initial state is the planner's).
        sim.lazy.plan.set(Some(planned));
        sim.schedule_until(start_time)
            .map_err(|e| ModelError::parameter(commands::SCHEDULE, e))?;
        Ok(sim)
    }

    /// Give the chain the schedule entries up to `t` (s) that it has not had yet.
    fn schedule_until(&mut self, t: f64) -> Result<(), String> {
        while let Some(e) = self.schedule.get(self.next_entry).copied() {
            if e.time > t {
                break;
            }
            self.chain.command(e.time, e.target).map_err(|err| {
                format!(
                    "entry {} ({} s : {} m): {err}",
                    self.next_entry + 1,
                    e.time,
                    e.target
                )
            })?;
            self.next_entry += 1;
        }
        Ok(())
    }

    /// [`Self::schedule_until`], an entry the chain cannot take (more moves at once than it
    /// holds, with the commands of `cmd.position`) skipped with a warning.
    fn schedule_with_warnings(&mut self, t: f64, notes: &mut Notes) {
        while let Err(e) = self.schedule_until(t) {
            notes.warn(format!("{}: {e}; the entry is ignored", commands::SCHEDULE));
            self.next_entry += 1;
        }
    }

    /// Why `target` (m) cannot be commanded, if it cannot: outside the travel, or the plan
    /// takes no commands.
    pub fn command_refusal(&self, target: f64) -> Option<String> {
        if let Err(e) = self.chain.commands_allowed() {
            return Some(e.to_string());
        }
        commands::check_target(&self.limits, target).err()
    }

    /// The commands due at the communication point `t` (s): the moves ended by `t` folded,
    /// the schedule entries up to `t`, then `command` (a new value of `cmd.position`, m). A
    /// command the chain cannot take is a warning in `notes` and is ignored.
    pub fn commands_at(&mut self, t: f64, command: Option<f64>, notes: &mut Notes) {
        self.chain.fold(t);
        self.schedule_with_warnings(t, notes);
        if let Some(target) = command {
            let refused = match self.command_refusal(target) {
                Some(reason) => Err(reason),
                None => self.chain.command(t, target).map_err(|e| e.to_string()),
            };
            if let Err(reason) = refused {
                notes.warn(format!(
                    "cmd.position = {target} m at t = {t} s: {reason}; the value is ignored"
                ));
            }
        }
    }

    /// Where the moves stand at the current time.
    pub fn move_status(&self) -> MoveStatus {
        self.chain.status(self.state.time)
    }

    /// The chain of commands and the next schedule entry, for the FMU state.
    pub fn commands_state(&self) -> (&ChainState, usize) {
        (self.chain.state(), self.next_entry)
    }

    /// The planned motion at the current time, evaluated when first asked for after a step
    /// (at rest, from the cached evaluation of the same constant flat output).
    pub fn planned(&self) -> Planned {
        if let Some(p) = self.lazy.plan.get() {
            return p;
        }
        let t = self.state.time;
        let mut ff = [0.0; FF_DERIVATIVES];
        let p = match self.chain.constant_flat_output(t) {
            Some(y) => match self.lazy.quiet.get() {
                Some((bits, p)) if bits == y.to_bits() => p,
                _ => {
                    let tip = self.chain.outputs_of_constant(y, &mut ff).1;
                    let p = Planned { ff, tip };
                    self.lazy.quiet.set(Some((y.to_bits(), p)));
                    p
                }
            },
            None => {
                let tip = self.chain.input_derivatives_and_tip(t, &mut ff).1;
                Planned { ff, tip }
            }
        };
        self.lazy.plan.set(Some(p));
        p
    }

    /// `f, f', ..., f^(5)` of the planned input at the current time.
    pub fn ff(&self) -> [f64; FF_DERIVATIVES] {
        self.planned().ff
    }

    /// Planned tip position (m) and rotation (rad) at the current time.
    pub fn ff_tip(&self) -> [f64; 2] {
        self.planned().tip
    }

    /// `||w||_H2` and `||w_t||_L2` of the current state under the cart motion `cart`
    /// ([`Plant::norms`], computed once per state and cart motion).
    pub fn norms(&self, cart: &Cart) -> Norms {
        let key = [
            cart.position,
            cart.velocity,
            cart.acceleration,
            cart.jerk,
            cart.snap,
        ]
        .map(f64::to_bits);
        if let Some((generation, k, n)) = self.lazy.norms.get() {
            if generation == self.generation && k == key {
                return n;
            }
        }
        let n = self.plant.norms(&self.state, cart);
        self.lazy.norms.set(Some((self.generation, key, n)));
        n
    }

    /// The state changed (a step, or Model Exchange setting the time or the modal state): the
    /// values computed from the old one are dropped (the plan is evaluated anew when read).
    pub fn state_changed(&mut self) {
        self.generation = self.generation.wrapping_add(1);
        self.lazy.plan.set(None);
    }

    /// Evaluate the plan at the current time now if the commands at `t` (s; `command` a new
    /// `cmd.position`) or the schedule entries up to `t + h` would change the chain before the
    /// step: the outputs at `t` belong to the chain as it was at the end of the last step (a
    /// fold, for one, regroups the same sum), and a discarded step leaves them readable.
    pub fn settle_before_step(&self, t: f64, h: f64, command: Option<f64>) {
        if self.lazy.plan.get().is_some() {
            return;
        }
        let entry_due = self
            .schedule
            .get(self.next_entry)
            .is_some_and(|e| e.time <= t + h);
        if command.is_some() || entry_due || self.chain.would_fold(t) {
            self.planned();
        }
    }

    /// Replace the modal state and the commands (FMU state restore) after checking they fit:
    /// the plant's mode count, finite values, the state's time equal to the layer's clock
    /// `time` (bitwise), a chain this plan could have produced, and the next schedule entry
    /// the first after `time`; the planned input follows them.
    pub fn restore(
        &mut self,
        state: ModalState,
        time: f64,
        chain: ChainState,
        next_entry: usize,
    ) -> Result<(), ModelError> {
        let entries_ok = next_entry <= self.schedule.len()
            && self.schedule[..next_entry].iter().all(|e| e.time <= time)
            && self.schedule[next_entry..].iter().all(|e| e.time > time);
        if !entries_ok {
            return Err(ModelError::State(format!(
                "next schedule entry {next_entry} does not fit t = {time} s"
            )));
        }
        if state.modes() != self.plant.modes() {
            return Err(ModelError::State(format!(
                "state has {} modes, the model {}",
                state.modes(),
                self.plant.modes()
            )));
        }
        let finite = state
            .eta
            .iter()
            .chain(&state.eta_dot)
            .all(|x| x.is_finite());
        if !finite {
            return Err(ModelError::State("modal state is not finite".into()));
        }
        self.chain
            .restore(chain)
            .map_err(|e| ModelError::State(e.to_string()))?;
        self.next_entry = next_entry;
        if state.time.to_bits() != time.to_bits() {
            return Err(ModelError::State(format!(
                "modal state at t = {} s, the instance at t = {time} s",
                state.time
            )));
        }
        let checked_until = self.chain.planner().horizon().1;
        if time > checked_until && self.chain.planner().config().yt.as_constant().is_none() {
            return Err(ModelError::State(format!(
                "t = {time} s is after t = {checked_until} s, the end of the horizon planner.yT \
                 is checked on: no step of this instance can have reached it"
            )));
        }
        self.state = state;
        self.state_changed();
        Ok(())
    }

    /// Advance from `t` by `h`. With the planner driving the cart, the step is split at the start
    /// and end of every move (the planner's and the commands'): where the planned acceleration is identically zero the modes are
    /// propagated in closed form in one piece of any length, elsewhere the smooth acceleration
    /// is integrated exactly in sub-steps of at most 1 ms (at most [`STEP_WORK_BUDGET`] of
    /// work per call); otherwise the input polynomial of the cart acceleration drives the beam, exactly
    /// in one piece. A step that would exceed the sub-step bound, give a non-finite state, or
    /// (with a non-constant `planner.yT`) end after the horizon the trajectories were checked on
    /// ([`planner::Planner::horizon`]: the stop time, or `max(T, 10 s)` after the move without one) is
    /// discarded and leaves the simulation unchanged (the commands given at `t` by
    /// [`Self::commands_at`] stay: they belong to `t`). Schedule entries inside the step start
    /// at their own times (an entry the chain cannot take is a warning in `notes`).
    pub fn step(
        &mut self,
        t: f64,
        h: f64,
        inputs: &Kinematics,
        notes: &mut Notes,
    ) -> Result<(), ModelError> {
        let (entry, checkpoint) = (self.next_entry, self.chain.checkpoint());
        self.schedule_with_warnings(t + h, notes);
        let done = self.advance(t, h, inputs);
        if done.is_err() {
            self.chain.rollback(checkpoint);
            self.next_entry = entry;
        }
        done
    }

    /// [`Self::step`] with the chain as it is.
    fn advance(&mut self, t: f64, h: f64, inputs: &Kinematics) -> Result<(), ModelError> {
        let end = t + h;
        let (fail, discard) = step_errors(t, h);
        let planner = self.chain.planner();
        let checked_until = planner.horizon().1;
        if end > checked_until && planner.config().yt.as_constant().is_none() {
            return Err(discard(format!(
                "planner.yT is checked to be finite up to t = {checked_until} s only (the \
                 stop time, or max(planner.T, 10 s) after the move when none is set): a step \
                 may not end beyond it"
            )));
        }
        self.next.copy_from(&self.state);
        self.next.time = t;
        let tip = if self.drives_cart {
            self.step_planned(t, h)?
        } else {
            self.step_inputs(t, h, inputs).map_err(fail)?;
            None
        };
        if !self.next.is_finite() {
            self.stepper.forget_acceleration();
            return Err(discard(
                "the modal state would not be finite after the step (the cart motion over it \
                 is too large)"
                    .into(),
            ));
        }
        std::mem::swap(&mut self.state, &mut self.next);
        self.state.time = end;
        self.state_changed();
        match (self.stepper.cart_at(end), tip) {
            // The smooth step's last callback was at `end` (bitwise): its cart motion and tip
            // values are the plan's there (f^(5) is not an output).
            (Some(c), Some(tip)) if self.drives_cart => {
                let ff = [c.position, c.velocity, c.acceleration, c.jerk, c.snap, 0.0];
                self.lazy.plan.set(Some(Planned { ff, tip }));
            }
            _ => {}
        }
        Ok(())
    }

    /// The step of `h` from `t` with the cart following the planned motion: closed form where
    /// it is at rest, exact smooth sub-steps elsewhere, within the work bound. The planned tip
    /// values of the last callback of the smooth steps, if there was one.
    fn step_planned(&mut self, t: f64, h: f64) -> Result<Option<[f64; 2]>, ModelError> {
        let end = t + h;
        let (fail, discard) = step_errors(t, h);
        let chain = &self.chain;
        let mut pieces = chain.segments(t, end);
        if let (Some((a, b, true)), None) = (pieces.next(), pieces.next()) {
            // At rest over the whole step: the closed form, no work bound to check.
            return self
                .plant
                .step_linear(&mut self.stepper, &mut self.next, b - a, 0.0, 0.0)
                .map(|()| None)
                .map_err(fail);
        }
        let substeps: usize = chain
            .segments(t, end)
            .filter(|s| !s.2)
            .map(|(a, b, _)| self.plant.smooth_substeps(b - a))
            .fold(0, usize::saturating_add);
        let n_terms = chain.planner().config().n_terms;
        // A shaped input evaluates the flat output (with every step) once per impulse.
        // A minimal step's weighted transition costs about three bump jets (its quadrature
        // and Legendre jets besides the bump's).
        let held = chain.state().steps.len() * if chain.minimal_commands() { 3 } else { 1 };
        let impulses = chain.shaper().map_or(0, |s| s.len());
        let per = substep_work(self.plant.modes(), n_terms)
            + held * step_work(n_terms)
            + impulses * (1 + held) * step_work(n_terms);
        let most = STEP_WORK_BUDGET / per;
        if substeps > most {
            return Err(discard(format!(
                "the planned motion is not at rest over this step: it needs {substeps} \
                 sub-steps of at most 1 ms, more than the {most} one step may take with \
                 these modes, planner.N and moves; take shorter communication steps"
            )));
        }
        let mut tip = None;
        let mut accel = |tau: f64, out: &mut [f64]| {
            // When the last call is at the step end its tip values are the outputs'.
            tip = Some(chain.input_derivatives_and_tip(tau, out).1);
        };
        let grid = self.plant.config().max_substep;
        for (a, b, quiet) in chain.segments(t, end) {
            let (stepper, state) = (&mut self.stepper, &mut self.next);
            if quiet {
                self.plant.step_linear(stepper, state, b - a, 0.0, 0.0)
            } else {
                aligned_pieces(a, b, grid).try_for_each(|(x, y)| {
                    // A whole grid interval is taken as the grid's length: one set of
                    // propagators serves every such piece (their lengths differ in the last
                    // bits only).
                    let h = if ((y - x) - grid).abs() <= 1e-9 * grid {
                        grid
                    } else {
                        y - x
                    };
                    self.plant.step_smooth(stepper, state, h, &mut accel)
                })
            }
            .map_err(fail)?;
        }
        Ok(tip)
    }

    /// The step of `h` from `t` with the cart following the inputs' polynomial.
    fn step_inputs(&mut self, t: f64, h: f64, inputs: &Kinematics) -> Result<(), BeamError> {
        let [_, _, acceleration, jerk, snap] = *inputs.coefficients();
        if snap == 0.0 {
            return self.plant.step_linear(
                &mut self.stepper,
                &mut self.next,
                h,
                acceleration,
                jerk,
            );
        }
        // A quadratic acceleration: its degree-7 Hermite interpolant is exact, so one piece of
        // any length is. The inputs start afresh at every communication point.
        self.stepper.forget_acceleration();
        let mut accel = |tau: f64, out: &mut [f64]| {
            let d = inputs.at(tau - t);
            out[..5].copy_from_slice(&d);
            out[5] = 0.0;
        };
        self.plant
            .step_polynomial(&mut self.stepper, &mut self.next, h, &mut accel)
    }

    /// Model Exchange: evaluate at `t` (s) from now on: the modal state's time and the planned
    /// input there. With a non-constant `planner.yT`, a time after the horizon the trajectories
    /// were checked on is refused (as a Co-Simulation step to it would be).
    pub fn set_time(&mut self, t: f64) -> Result<(), ModelError> {
        let planner = self.chain.planner();
        let checked_until = planner.horizon().1;
        if t > checked_until && planner.config().yt.as_constant().is_none() {
            return Err(ModelError::Value {
                name: "planner.yT",
                reason: format!(
                    "checked to be finite up to t = {checked_until} s only: t = {t} s is beyond"
                ),
            });
        }
        self.state.time = t;
        self.state_changed();
        Ok(())
    }

    /// The first time event after `t` (s): the next start or end of a move (the planner's own,
    /// a command's, each impulse of a shaper) or the next schedule entry; `None` when none
    /// follows.
    pub fn next_event_after(&self, t: f64) -> Option<f64> {
        let entry = self
            .schedule
            .get(self.next_entry)
            .map_or(f64::INFINITY, |e| e.time);
        let next = self.chain.next_event_after(t).min(entry);
        next.is_finite().then_some(next)
    }

    /// The cart motion applied to the beam at the current time.
    pub fn cart(&self, inputs: &Kinematics) -> Cart {
        if self.drives_cart {
            let ff = self.ff();
            Cart::from([ff[0], ff[1], ff[2], ff[3], ff[4]])
        } else {
            Cart::from(*inputs.coefficients())
        }
    }

    /// [`commands::warn_combined_limits`] for the commands taken after the first `before`; a
    /// limit exceeded sets `limits.exceeded` from then on.
    pub fn warn_combined_limits(&mut self, before: u64, notes: &mut Notes) {
        self.commands_exceeded |=
            commands::warn_combined_limits(&self.chain, &self.limits, before, notes);
    }

    /// Whether the fixed-duration move, or a command's move together with the moves running
    /// with it, exceeds a limit (`limits.exceeded`).
    pub fn motion_limits_exceeded(&self) -> bool {
        motion::limits_exceeded(self.report.as_ref()) || self.commands_exceeded
    }

    /// One warning per limit the fixed-duration move exceeds, naming its parameter.
    pub fn limit_warnings(&self) -> Vec<String> {
        self.report
            .as_ref()
            .map(motion::warnings)
            .unwrap_or_default()
    }

    /// The drive limits of the parameters (`limits.*`).
    pub fn limits(&self) -> &DriveLimits {
        &self.limits
    }

    /// Whether the cart follows the planner.
    pub fn drives_cart(&self) -> bool {
        self.drives_cart
    }
}
