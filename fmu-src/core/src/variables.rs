//! The variable table: static data, one source of truth for the C ABI's getters and setters, the
//! modelDescription.xml and the documentation page.
//!
//! A model declares `static DEFINITION: ModelDefinition = ModelDefinition { .. }` with a
//! `&'static [Variable]` table. Value references are unique across the whole table (not only per
//! type), so the layer can look a reference up once and check its type.

/// Value reference of the independent variable `time` in FMI 3.0 model descriptions, which
/// require exactly one independent variable (FMI 3.0 standard, section 2.4.7.4); the tables
/// and the FMI 2.0 descriptions declare none. No table row may use it (checked by the
/// model-description crate's validation); the FMI 3.0 glue answers it with the instance's time.
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

/// FMI 2.0 `causality` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Set by the importer before the end of initialization (or during a run when tunable).
    Parameter,
    /// Computed by the model from parameters at exit of initialization.
    CalculatedParameter,
    /// Set by the importer at any time after instantiation.
    Input,
    /// Computed by the model, read by the importer.
    Output,
    /// Internal value the model exposes for inspection.
    Local,
    /// The independent variable (time); not used by co-simulation tables here.
    Independent,
}

impl Causality {
    /// The attribute value of the XML.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 `variability` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May change at communication points (parameters set by the importer between steps).
    Tunable,
    /// Changes only at communication points or events.
    Discrete,
    /// Changes continuously in time (Real only).
    Continuous,
}

impl Variability {
    /// The attribute value of the XML.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess the model may change during initialization.
    Approx,
    /// Computed by the model during initialization; no start value.
    Calculated,
}

impl Initial {
    /// The attribute value of the XML.
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The four FMI 2.0 scalar types, without data.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (i32).
    Integer,
    /// `fmi2Boolean` (C int, 0 or 1).
    Boolean,
    /// `fmi2String` (NUL-terminated UTF-8).
    String,
}

impl VarType {
    /// The element name of the XML (`Real`, `Integer`, `Boolean`, `String`).
    pub fn as_str(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
        }
    }
}

/// The type of a variable with its type-specific attributes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Kind {
    /// A Real variable.
    Real {
        /// Start value (required for parameters and inputs; `None` for `initial = calculated`).
        start: Option<f64>,
        /// Unit name, declared in [`ModelDefinition::units`].
        unit: Option<&'static str>,
        /// Lower bound the layer enforces on set, when given.
        min: Option<f64>,
        /// Upper bound the layer enforces on set, when given.
        max: Option<f64>,
    },
    /// An Integer variable.
    Integer {
        /// Start value.
        start: Option<i32>,
        /// Lower bound the layer enforces on set, when given.
        min: Option<i32>,
        /// Upper bound the layer enforces on set, when given.
        max: Option<i32>,
    },
    /// A Boolean variable.
    Boolean {
        /// Start value.
        start: Option<bool>,
    },
    /// A String variable.
    String {
        /// Start value.
        start: Option<&'static str>,
    },
}

impl Kind {
    /// The scalar type of this kind.
    pub fn var_type(&self) -> VarType {
        match self {
            Kind::Real { .. } => VarType::Real,
            Kind::Integer { .. } => VarType::Integer,
            Kind::Boolean { .. } => VarType::Boolean,
            Kind::String { .. } => VarType::String,
        }
    }

    /// True when a start value is declared.
    pub fn has_start(&self) -> bool {
        match self {
            Kind::Real { start, .. } => start.is_some(),
            Kind::Integer { start, .. } => start.is_some(),
            Kind::Boolean { start } => start.is_some(),
            Kind::String { start } => start.is_some(),
        }
    }

    /// A Real without bounds: `Kind::real(start, unit)`.
    pub const fn real(start: Option<f64>, unit: Option<&'static str>) -> Kind {
        Kind::Real {
            start,
            unit,
            min: None,
            max: None,
        }
    }

    /// An Integer without bounds.
    pub const fn integer(start: Option<i32>) -> Kind {
        Kind::Integer {
            start,
            min: None,
            max: None,
        }
    }
}

/// One scalar variable of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// Structured name, e.g. `beam.tipMass`.
    pub name: &'static str,
    /// Value reference; unique in the table.
    pub value_reference: u32,
    /// What the variable means (goes into the XML `description` and the documentation page).
    pub description: &'static str,
    /// FMI causality.
    pub causality: Causality,
    /// FMI variability.
    pub variability: Variability,
    /// FMI initial; `None` leaves the attribute out (the standard's default applies; inputs and
    /// independent variables must have `None`).
    pub initial: Option<Initial>,
    /// Type, start value, unit, bounds.
    pub kind: Kind,
    /// For outputs and calculated parameters: the value references of the inputs this variable
    /// depends on algebraically (written as `dependencies="i j .."` with the 1-based indices of the
    /// XML). Empty means "depends on no input" and is written as `dependencies=""`. In a
    /// model with continuous states (Model Exchange) it also names the states the output
    /// depends on (they are knowns in Continuous-Time Mode).
    pub dependencies: &'static [u32],
    /// For a state derivative: the value reference of the continuous state it is the time
    /// derivative of (the XML `derivative` attribute; the rows with one, in table order, are
    /// `<Derivatives>` and the order of the continuous-state vector of Model Exchange).
    pub derivative: Option<u32>,
}

impl Variable {
    /// The scalar type.
    pub fn var_type(&self) -> VarType {
        self.kind.var_type()
    }

    /// A parameter, `variability = fixed`, `initial = exact`.
    pub const fn parameter(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        kind: Kind,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            kind,
            dependencies: &[],
            derivative: None,
        }
    }

    /// A continuous Real input starting at `start` in `unit`.
    pub const fn real_input(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        start: f64,
        unit: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::Input,
            variability: Variability::Continuous,
            initial: None,
            kind: Kind::real(Some(start), Some(unit)),
            dependencies: &[],
            derivative: None,
        }
    }

    /// A continuous Real output, `initial = calculated`, that depends algebraically on the inputs
    /// with the value references `dependencies` (none: `&[]`).
    pub const fn real_output(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        unit: Option<&'static str>,
        dependencies: &'static [u32],
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::Output,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            kind: Kind::real(None, unit),
            dependencies,
            derivative: None,
        }
    }

    /// A Real calculated parameter (`variability = fixed`, `initial = calculated`).
    pub const fn calculated_parameter(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        unit: &'static str,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Calculated),
            kind: Kind::real(None, Some(unit)),
            dependencies: &[],
            derivative: None,
        }
    }

    /// A continuous Real local computed by the model (`initial = calculated`): a continuous
    /// state of Model Exchange, or with [`Variable::derivative_of`] a state derivative.
    pub const fn continuous_local(
        name: &'static str,
        value_reference: u32,
        description: &'static str,
        unit: Option<&'static str>,
    ) -> Variable {
        Variable {
            name,
            value_reference,
            description,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: Some(Initial::Calculated),
            kind: Kind::real(None, unit),
            dependencies: &[],
            derivative: None,
        }
    }

    /// This variable with the dependencies `dependencies` (value references of inputs and
    /// continuous states).
    pub const fn depending(self, dependencies: &'static [u32]) -> Variable {
        Variable {
            dependencies,
            ..self
        }
    }

    /// This variable as the time derivative of the continuous state with value reference
    /// `state`.
    pub const fn derivative_of(self, state: u32) -> Variable {
        Variable {
            derivative: Some(state),
            ..self
        }
    }
}

/// A unit of `UnitDefinitions`: name and SI base-unit exponents (`kg m s A K mol cd rad`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit name as referenced by [`Kind::Real::unit`], e.g. `"kg.m2"`.
    pub name: &'static str,
    /// Exponent of kilogram.
    pub kg: i32,
    /// Exponent of metre.
    pub m: i32,
    /// Exponent of second.
    pub s: i32,
    /// Exponent of radian.
    pub rad: i32,
}

impl Unit {
    /// A unit from its exponents of kg, m, s, rad.
    pub const fn new(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
        Unit {
            name,
            kg,
            m,
            s,
            rad,
        }
    }
}

/// `DefaultExperiment` of the modelDescription.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time in s.
    pub start_time: f64,
    /// Stop time in s.
    pub stop_time: f64,
    /// Communication step size in s.
    pub step_size: f64,
}

/// Everything about a model that is not a variable: names, authorship, capabilities, the default
/// experiment and the model-provided HTML fragment of the documentation page.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier`: the shared library's file stem.
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `version`.
    pub version: &'static str,
    /// `generationTool`.
    pub generation_tool: &'static str,
    /// `DefaultExperiment`.
    pub default_experiment: DefaultExperiment,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// Highest input derivative order `fmi2SetRealInputDerivatives` accepts (on Real inputs);
    /// 0 means the model does not interpolate inputs (`canInterpolateInputs="false"`).
    pub max_input_derivative_order: u32,
    /// `maxOutputDerivativeOrder`; 0 means `fmi2GetRealOutputDerivatives` always fails.
    pub max_output_derivative_order: u32,
    /// HTML fragment (e.g. the model equations) inserted into `documentation/index.html`.
    pub documentation_html: &'static str,
}

/// An FMI 3.0 array variable: rows of the table (scalars with the same type, causality,
/// variability, initial, unit and dependencies) that the FMI 3.0 description declares as one
/// one-dimensional array with `<Dimension start="n"/>` instead of `n` scalars. The FMI 2.0
/// description keeps the scalars; the FMI 3.0 glue reads and writes the array's value
/// reference as its elements in order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrayVariable {
    /// Name of the array (the elements' common prefix, e.g. `shape.w`).
    pub name: &'static str,
    /// Value reference of the array, unique across the table and the other arrays.
    pub value_reference: u32,
    /// Description.
    pub description: &'static str,
    /// Value references of the elements, in array order.
    pub elements: &'static [u32],
}

/// A model's full static definition: info, units, variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelDefinition {
    /// Names, capabilities, default experiment.
    pub info: ModelInfo,
    /// Units referenced by the Real variables.
    pub units: &'static [Unit],
    /// The variable table; order is the XML order (index `i` is XML index `i + 1`).
    pub variables: &'static [Variable],
    /// The FMI 3.0 arrays made of table rows (empty: FMI 3.0 declares scalars only).
    pub arrays: &'static [ArrayVariable],
}

impl ModelDefinition {
    /// The array whose value reference is `vr`, if any.
    pub fn array(&self, vr: u32) -> Option<&'static ArrayVariable> {
        self.arrays.iter().find(|a| a.value_reference == vr)
    }

    /// The array that has the row with value reference `vr` as an element, if any.
    pub fn array_of_element(&self, vr: u32) -> Option<&'static ArrayVariable> {
        self.arrays.iter().find(|a| a.elements.contains(&vr))
    }

    /// The variable with value reference `vr`, if any (linear scan: tables are small).
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }

    /// The variable named `name`, if any.
    pub fn variable_by_name(&self, name: &str) -> Option<&'static Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The 1-based XML index of the variable with value reference `vr`.
    pub fn xml_index(&self, vr: u32) -> Option<usize> {
        self.variables
            .iter()
            .position(|v| v.value_reference == vr)
            .map(|i| i + 1)
    }

    /// The GUID: a hash of every field of the table and info; see [`crate::guid`].
    pub fn guid(&self) -> String {
        crate::guid::guid(self)
    }
}
