//! Consistency checks of a variable table before it is written.

use std::collections::HashSet;

use fmu_core::{Causality, Initial, Kind, ModelDefinition, Variability};

/// A table that cannot be rendered as a valid modelDescription.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TableError {
    /// Two variables share a value reference.
    #[error("value reference {vr} used by {first} and {second}")]
    DuplicateValueReference {
        /// The reference.
        vr: u32,
        /// First variable.
        first: &'static str,
        /// Second variable.
        second: &'static str,
    },
    /// Two variables share a name.
    #[error("variable name {0} used twice")]
    DuplicateName(&'static str),
    /// A Real uses a unit that `units` does not declare.
    #[error("variable {name} uses undeclared unit {unit}")]
    UndeclaredUnit {
        /// Variable.
        name: &'static str,
        /// Unit.
        unit: &'static str,
    },
    /// A start value is required (inputs, parameters, `initial` exact/approx) but missing.
    #[error("variable {0} needs a start value")]
    MissingStart(&'static str),
    /// A start value is forbidden (`initial="calculated"`, calculated parameters).
    #[error("variable {0} must not have a start value")]
    UnexpectedStart(&'static str),
    /// `initial` is given where the standard forbids it (inputs, independent).
    #[error("variable {0} must not have an initial attribute")]
    UnexpectedInitial(&'static str),
    /// A dependency that is neither an input nor a continuous state of the table.
    #[error("dependency on value reference {vr}, which is not an input or a continuous state")]
    UnknownDependency {
        /// The reference.
        vr: u32,
    },
    /// A row uses the name or value reference of FMI 3.0's independent variable `time`
    /// ([`fmu_core::variables::TIME_VALUE_REFERENCE`]).
    #[error("variable {0} uses the name or value reference of the independent variable time")]
    ReservedForTime(&'static str),
    /// An FMI 3.0 array ([`fmu_core::ArrayVariable`]) that cannot be declared.
    #[error("array {name}: {reason}")]
    InvalidArray {
        /// The array's name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// Continuous variability on a non-Real variable.
    #[error("variable {0}: only Real variables can be continuous")]
    ContinuousNonReal(&'static str),
    /// A state derivative that is not a continuous Real, or whose state is not one.
    #[error("variable {0}: a derivative and its state must be continuous Reals of the table")]
    InvalidDerivative(&'static str),
}

/// Check `def`: unique value references and names, declared units, start values where required
/// and only there, `initial` only where allowed, dependencies on inputs and continuous states
/// only, state derivatives of continuous Real states.
pub fn validate(def: &ModelDefinition) -> Result<(), TableError> {
    let mut names = HashSet::new();
    for (k, v) in def.variables.iter().enumerate() {
        if v.name == "time" || v.value_reference == fmu_core::variables::TIME_VALUE_REFERENCE {
            return Err(TableError::ReservedForTime(v.name));
        }
        if let Some(first) = def.variables[..k]
            .iter()
            .find(|w| w.value_reference == v.value_reference)
        {
            return Err(TableError::DuplicateValueReference {
                vr: v.value_reference,
                first: first.name,
                second: v.name,
            });
        }
        if !names.insert(v.name) {
            return Err(TableError::DuplicateName(v.name));
        }
        if let Kind::Real {
            unit: Some(unit), ..
        } = v.kind
        {
            if !def.units.iter().any(|u| u.name == unit) {
                return Err(TableError::UndeclaredUnit { name: v.name, unit });
            }
        }
        if v.variability == Variability::Continuous && !matches!(v.kind, Kind::Real { .. }) {
            return Err(TableError::ContinuousNonReal(v.name));
        }
        if matches!(v.causality, Causality::Input | Causality::Independent) && v.initial.is_some() {
            return Err(TableError::UnexpectedInitial(v.name));
        }
        let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter)
            || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
        let forbids_start =
            v.causality == Causality::CalculatedParameter || v.initial == Some(Initial::Calculated);
        if needs_start && !v.kind.has_start() {
            return Err(TableError::MissingStart(v.name));
        }
        if forbids_start && v.kind.has_start() {
            return Err(TableError::UnexpectedStart(v.name));
        }
        for d in v.dependencies {
            let is_state = def.variables.iter().any(|w| w.derivative == Some(*d));
            let ok = def
                .variable(*d)
                .is_some_and(|w| w.causality == Causality::Input || is_state);
            if !ok {
                return Err(TableError::UnknownDependency { vr: *d });
            }
        }
        if let Some(state) = v.derivative {
            let continuous_real = |w: &fmu_core::Variable| {
                w.variability == Variability::Continuous && matches!(w.kind, Kind::Real { .. })
            };
            let ok = continuous_real(v) && def.variable(state).is_some_and(continuous_real);
            if !ok {
                return Err(TableError::InvalidDerivative(v.name));
            }
        }
    }
    validate_arrays(def)
}

/// The arrays: value references and names unique across the table, the arrays and `time`;
/// elements that exist, belong to one array, are named `<array><i>` in order and are outputs
/// alike in type, variability, initial, unit and dependencies.
fn validate_arrays(def: &ModelDefinition) -> Result<(), TableError> {
    let time = fmu_core::variables::TIME_VALUE_REFERENCE;
    for (k, a) in def.arrays.iter().enumerate() {
        let bad = |reason: String| TableError::InvalidArray {
            name: a.name,
            reason,
        };
        let others = &def.arrays[..k];
        if a.value_reference == time
            || def.variable(a.value_reference).is_some()
            || others
                .iter()
                .any(|b| b.value_reference == a.value_reference)
        {
            return Err(bad(format!(
                "value reference {} is already used",
                a.value_reference
            )));
        }
        if a.name == "time"
            || def.variable_by_name(a.name).is_some()
            || others.iter().any(|b| b.name == a.name)
        {
            return Err(bad("the name is already used".into()));
        }
        let Some(first) = a.elements.first().and_then(|vr| def.variable(*vr)) else {
            return Err(bad("no elements, or an element not in the table".into()));
        };
        for (i, vr) in a.elements.iter().enumerate() {
            let Some(v) = def.variable(*vr) else {
                return Err(bad(format!(
                    "element {i}: value reference {vr} not in the table"
                )));
            };
            if others.iter().any(|b| b.elements.contains(vr)) || a.elements[..i].contains(vr) {
                return Err(bad(format!("element {} is in more than one array", v.name)));
            }
            if v.name != format!("{}{i}", a.name) {
                return Err(bad(format!("element {i} is {}, not {}{i}", v.name, a.name)));
            }
            let unit = |v: &fmu_core::Variable| match v.kind {
                Kind::Real { unit, .. } => unit,
                _ => None,
            };
            let alike = v.causality == Causality::Output
                && v.causality == first.causality
                && v.variability == first.variability
                && v.initial == first.initial
                && v.var_type() == first.var_type()
                && unit(v) == unit(first)
                && v.dependencies == first.dependencies;
            if !alike {
                return Err(bad(format!(
                    "element {} is not an output like {} (type, variability, initial, unit, \
                     dependencies)",
                    v.name, first.name
                )));
            }
        }
    }
    Ok(())
}
