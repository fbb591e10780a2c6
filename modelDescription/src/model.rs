//! The typed document.

use fmu_core::{Causality, Initial, Kind, ModelDefinition};

use crate::validate::{validate, TableError};

/// `<fmiModelDescription>` and everything in it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `modelName`.
    pub model_name: String,
    /// `guid`.
    pub guid: String,
    /// `description`.
    pub description: String,
    /// `author`.
    pub author: String,
    /// `version`.
    pub version: String,
    /// `generationTool`.
    pub generation_tool: String,
    /// `<CoSimulation>`.
    pub co_simulation: CoSimulation,
    /// `<ModelExchange>`, declared when the table has continuous states (rows with a
    /// `derivative`); same `modelIdentifier` and capabilities as `<CoSimulation>`.
    pub model_exchange: Option<ModelExchange>,
    /// `<UnitDefinitions>`.
    pub units: Vec<UnitDefinition>,
    /// `<LogCategories>`: name, description.
    pub log_categories: Vec<(String, String)>,
    /// `<DefaultExperiment>`.
    pub default_experiment: DefaultExperiment,
    /// `<ModelVariables>`.
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure>`.
    pub model_structure: ModelStructure,
    /// The FMI 3.0 arrays made of rows of `variables` (the FMI 2.0 writer ignores them).
    pub arrays: Vec<fmu_core::ArrayVariable>,
}

/// `<CoSimulation>` capabilities.
#[derive(Debug, Clone, PartialEq)]
pub struct CoSimulation {
    /// `modelIdentifier`.
    pub model_identifier: String,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canInterpolateInputs`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`.
    pub max_output_derivative_order: u32,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
}

/// `<ModelExchange>` capabilities (FMI 2.0 standard, section 3.3.1).
#[derive(Debug, Clone, PartialEq)]
pub struct ModelExchange {
    /// `modelIdentifier` (the same as the `<CoSimulation>` one: one binary serves both).
    pub model_identifier: String,
    /// `completedIntegratorStepNotNeeded`.
    pub completed_integrator_step_not_needed: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `canSerializeFMUstate`.
    pub can_serialize_fmu_state: bool,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// `canNotUseMemoryManagementFunctions`.
    pub can_not_use_memory_management_functions: bool,
}

/// `<Unit>` with its `<BaseUnit>` exponents.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitDefinition {
    /// `name`.
    pub name: String,
    /// Exponents `kg, m, s, rad`.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`, s.
    pub start_time: f64,
    /// `stopTime`, s.
    pub stop_time: f64,
    /// `stepSize`, s.
    pub step_size: f64,
}

/// A start value with its type.
#[derive(Debug, Clone, PartialEq)]
pub enum TypedAttributes {
    /// `<Real>`.
    Real {
        /// `start`.
        start: Option<f64>,
        /// `unit`.
        unit: Option<String>,
        /// `min`.
        min: Option<f64>,
        /// `max`.
        max: Option<f64>,
    },
    /// `<Integer>`.
    Integer {
        /// `start`.
        start: Option<i32>,
        /// `min`.
        min: Option<i32>,
        /// `max`.
        max: Option<i32>,
    },
    /// `<Boolean>`.
    Boolean {
        /// `start`.
        start: Option<bool>,
    },
    /// `<String>`.
    String {
        /// `start`.
        start: Option<String>,
    },
}

/// `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// `description` (left out when empty).
    pub description: String,
    /// `causality`.
    pub causality: &'static str,
    /// `variability`.
    pub variability: &'static str,
    /// `initial` (left out when `None`).
    pub initial: Option<&'static str>,
    /// `derivative`: the 1-based index of the state this variable is the derivative of.
    pub derivative: Option<usize>,
    /// The type element.
    pub typed: TypedAttributes,
}

/// `<Unknown index=".." dependencies="..">`.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// 1-based index into `<ModelVariables>`.
    pub index: usize,
    /// 1-based indices of the knowns it depends on; `None` leaves the attribute out ("depends
    /// on all knowns"), `Some(vec![])` writes `dependencies=""`.
    pub dependencies: Option<Vec<usize>>,
}

/// `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelStructure {
    /// `<Outputs>`.
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>`: the state derivatives in table order (the order of the continuous
    /// state vector), with their dependencies on states and inputs.
    pub derivatives: Vec<Unknown>,
    /// `<InitialUnknowns>`.
    pub initial_unknowns: Vec<Unknown>,
}

/// The `<ScalarVariable>` of a table row.
fn scalar_variable(def: &ModelDefinition, v: &fmu_core::Variable) -> ScalarVariable {
    ScalarVariable {
        derivative: v.derivative.and_then(|s| def.xml_index(s)),
        name: v.name.into(),
        value_reference: v.value_reference,
        description: v.description.into(),
        causality: v.causality.as_str(),
        variability: v.variability.as_str(),
        initial: v.initial.map(Initial::as_str),
        typed: match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => TypedAttributes::Real {
                start,
                unit: unit.map(Into::into),
                min,
                max,
            },
            Kind::Integer { start, min, max } => TypedAttributes::Integer { start, min, max },
            Kind::Boolean { start } => TypedAttributes::Boolean { start },
            Kind::String { start } => TypedAttributes::String {
                start: start.map(Into::into),
            },
        },
    }
}

/// Sorted 1-based indices of `vrs`.
fn indices(def: &ModelDefinition, vrs: &[u32]) -> Result<Vec<usize>, TableError> {
    let mut deps = vrs
        .iter()
        .map(|d| {
            def.xml_index(*d)
                .ok_or(TableError::UnknownDependency { vr: *d })
        })
        .collect::<Result<Vec<_>, _>>()?;
    deps.sort_unstable();
    Ok(deps)
}

/// `<ModelStructure>`: every output with its dependencies (inputs, and states when there are
/// any) as sorted 1-based indices, the state derivatives likewise, and the initial unknowns
/// (outputs with `initial` approx or calculated, calculated parameters, states and state
/// derivatives with `initial` approx or calculated) without a `dependencies` attribute.
fn model_structure(def: &ModelDefinition) -> Result<ModelStructure, TableError> {
    let mut outputs = Vec::new();
    let mut derivatives = Vec::new();
    let mut initial_unknowns = Vec::new();
    let states: Vec<u32> = def.variables.iter().filter_map(|v| v.derivative).collect();
    for (k, v) in def.variables.iter().enumerate() {
        let idx = k + 1;
        if v.causality == Causality::Output {
            outputs.push(Unknown {
                index: idx,
                dependencies: Some(indices(def, v.dependencies)?),
            });
        }
        if v.derivative.is_some() {
            derivatives.push(Unknown {
                index: idx,
                dependencies: Some(indices(def, v.dependencies)?),
            });
        }
        let is_continuous = v.derivative.is_some() || states.contains(&v.value_reference);
        let calculated = matches!(v.initial, Some(Initial::Approx | Initial::Calculated));
        let initial_unknown = match v.causality {
            Causality::Output => calculated,
            Causality::CalculatedParameter => true,
            _ => is_continuous && calculated,
        };
        if initial_unknown {
            initial_unknowns.push(Unknown {
                index: idx,
                dependencies: None,
            });
        }
    }
    Ok(ModelStructure {
        outputs,
        derivatives,
        initial_unknowns,
    })
}

impl ModelDescription {
    /// The document of `def`, after [`validate`].
    pub fn from_definition(def: &ModelDefinition) -> Result<ModelDescription, TableError> {
        validate(def)?;
        let i = &def.info;
        Ok(ModelDescription {
            model_name: i.model_name.into(),
            guid: def.guid(),
            description: i.description.into(),
            author: i.author.into(),
            version: i.version.into(),
            generation_tool: i.generation_tool.into(),
            co_simulation: CoSimulation {
                model_identifier: i.model_identifier.into(),
                can_handle_variable_communication_step_size: i
                    .can_handle_variable_communication_step_size,
                can_interpolate_inputs: i.max_input_derivative_order > 0,
                max_output_derivative_order: i.max_output_derivative_order,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivative: false,
                can_not_use_memory_management_functions: true,
            },
            model_exchange: def
                .variables
                .iter()
                .any(|v| v.derivative.is_some())
                .then(|| ModelExchange {
                    model_identifier: i.model_identifier.into(),
                    completed_integrator_step_not_needed: true,
                    can_get_and_set_fmu_state: true,
                    can_serialize_fmu_state: true,
                    provides_directional_derivative: false,
                    can_not_use_memory_management_functions: true,
                }),
            units: def
                .units
                .iter()
                .map(|u| UnitDefinition {
                    name: u.name.into(),
                    kg: u.kg,
                    m: u.m,
                    s: u.s,
                    rad: u.rad,
                })
                .collect(),
            log_categories: fmu_core::logger::LOG_CATEGORIES
                .iter()
                .map(|(n, d)| ((*n).into(), (*d).into()))
                .collect(),
            default_experiment: DefaultExperiment {
                start_time: i.default_experiment.start_time,
                stop_time: i.default_experiment.stop_time,
                step_size: i.default_experiment.step_size,
            },
            variables: def
                .variables
                .iter()
                .map(|v| scalar_variable(def, v))
                .collect(),
            model_structure: model_structure(def)?,
            arrays: def.arrays.to_vec(),
        })
    }
}
