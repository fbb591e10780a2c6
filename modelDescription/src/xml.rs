//! The quick-xml writer of [`ModelDescription`].

use std::io;

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::model::{ModelDescription, TypedAttributes, Unknown};

pub(crate) type W = Writer<Vec<u8>>;

pub(crate) fn b(x: bool) -> &'static str {
    if x {
        "true"
    } else {
        "false"
    }
}

/// Shortest text that parses back to the same `f64` (xs:double compatible): Rust's `Display`
/// in the range where it is short, the exponent form (`1e300`, `-2.5e-9`) outside it, where
/// `Display` would write every digit (`1e300` as 301 characters).
pub(crate) fn real(x: f64) -> String {
    if x != 0.0 && !(1e-6..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

pub(crate) fn start(w: &mut W, e: BytesStart<'_>) -> io::Result<()> {
    w.write_event(Event::Start(e))
}

pub(crate) fn end(w: &mut W, name: &str) -> io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

pub(crate) fn empty(w: &mut W, e: BytesStart<'_>) -> io::Result<()> {
    w.write_event(Event::Empty(e))
}

fn unknowns(w: &mut W, list: &str, items: &[Unknown]) -> io::Result<()> {
    if items.is_empty() {
        return Ok(());
    }
    start(w, BytesStart::new(list))?;
    for u in items {
        let mut e = BytesStart::new("Unknown");
        e.push_attribute(("index", u.index.to_string().as_str()));
        if let Some(d) = &u.dependencies {
            let s: Vec<String> = d.iter().map(ToString::to_string).collect();
            e.push_attribute(("dependencies", s.join(" ").as_str()));
        }
        empty(w, e)?;
    }
    end(w, list)
}

impl ModelDescription {
    /// The `modelDescription.xml` text (UTF-8, two-space indentation, trailing newline).
    pub fn to_xml(&self) -> io::Result<String> {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        self.write(&mut w)?;
        let mut s = String::from_utf8(w.into_inner())
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
        s.push('\n');
        Ok(s)
    }

    fn write(&self, w: &mut W) -> io::Result<()> {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        let mut root = BytesStart::new("fmiModelDescription");
        for (k, v) in [
            ("fmiVersion", "2.0"),
            ("modelName", &self.model_name),
            ("guid", &self.guid),
            ("description", &self.description),
            ("author", &self.author),
            ("version", &self.version),
            ("generationTool", &self.generation_tool),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", "0"),
        ] {
            root.push_attribute((k, v));
        }
        start(w, root)?;
        self.write_model_exchange(w)?;
        self.write_co_simulation(w)?;
        self.write_units(w)?;
        start(w, BytesStart::new("LogCategories"))?;
        for (n, d) in &self.log_categories {
            let mut e = BytesStart::new("Category");
            e.push_attribute(("name", n.as_str()));
            e.push_attribute(("description", d.as_str()));
            empty(w, e)?;
        }
        end(w, "LogCategories")?;
        let x = &self.default_experiment;
        let mut de = BytesStart::new("DefaultExperiment");
        de.push_attribute(("startTime", real(x.start_time).as_str()));
        de.push_attribute(("stopTime", real(x.stop_time).as_str()));
        de.push_attribute(("stepSize", real(x.step_size).as_str()));
        empty(w, de)?;
        start(w, BytesStart::new("ModelVariables"))?;
        for (k, v) in self.variables.iter().enumerate() {
            w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
                " index {} ",
                k + 1
            ))))?;
            write_variable(w, v)?;
        }
        end(w, "ModelVariables")?;
        start(w, BytesStart::new("ModelStructure"))?;
        unknowns(w, "Outputs", &self.model_structure.outputs)?;
        unknowns(w, "Derivatives", &self.model_structure.derivatives)?;
        unknowns(w, "InitialUnknowns", &self.model_structure.initial_unknowns)?;
        end(w, "ModelStructure")?;
        end(w, "fmiModelDescription")
    }

    /// `<ModelExchange>` (before `<CoSimulation>`, the schema's order), when declared.
    fn write_model_exchange(&self, w: &mut W) -> io::Result<()> {
        let Some(m) = &self.model_exchange else {
            return Ok(());
        };
        let mut me = BytesStart::new("ModelExchange");
        me.push_attribute(("modelIdentifier", m.model_identifier.as_str()));
        me.push_attribute((
            "completedIntegratorStepNotNeeded",
            b(m.completed_integrator_step_not_needed),
        ));
        me.push_attribute(("canGetAndSetFMUstate", b(m.can_get_and_set_fmu_state)));
        me.push_attribute(("canSerializeFMUstate", b(m.can_serialize_fmu_state)));
        me.push_attribute((
            "providesDirectionalDerivative",
            b(m.provides_directional_derivative),
        ));
        me.push_attribute((
            "canNotUseMemoryManagementFunctions",
            b(m.can_not_use_memory_management_functions),
        ));
        empty(w, me)
    }

    fn write_co_simulation(&self, w: &mut W) -> io::Result<()> {
        let c = &self.co_simulation;
        let mut cs = BytesStart::new("CoSimulation");
        cs.push_attribute(("modelIdentifier", c.model_identifier.as_str()));
        cs.push_attribute((
            "canHandleVariableCommunicationStepSize",
            b(c.can_handle_variable_communication_step_size),
        ));
        cs.push_attribute(("canInterpolateInputs", b(c.can_interpolate_inputs)));
        cs.push_attribute((
            "maxOutputDerivativeOrder",
            c.max_output_derivative_order.to_string().as_str(),
        ));
        cs.push_attribute(("canGetAndSetFMUstate", b(c.can_get_and_set_fmu_state)));
        cs.push_attribute(("canSerializeFMUstate", b(c.can_serialize_fmu_state)));
        cs.push_attribute((
            "providesDirectionalDerivative",
            b(c.provides_directional_derivative),
        ));
        cs.push_attribute((
            "canNotUseMemoryManagementFunctions",
            b(c.can_not_use_memory_management_functions),
        ));
        empty(w, cs)
    }

    pub(crate) fn write_units(&self, w: &mut W) -> io::Result<()> {
        if self.units.is_empty() {
            return Ok(());
        }
        start(w, BytesStart::new("UnitDefinitions"))?;
        for u in &self.units {
            let mut e = BytesStart::new("Unit");
            e.push_attribute(("name", u.name.as_str()));
            let exps = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
            if exps.iter().all(|(_, x)| *x == 0) {
                empty(w, e)?;
                continue;
            }
            start(w, e)?;
            let mut base = BytesStart::new("BaseUnit");
            for (k, x) in exps {
                if x != 0 {
                    base.push_attribute((k, x.to_string().as_str()));
                }
            }
            empty(w, base)?;
            end(w, "Unit")?;
        }
        end(w, "UnitDefinitions")
    }
}

/// One `<ScalarVariable>` with its type element.
fn write_variable(w: &mut W, v: &crate::ScalarVariable) -> io::Result<()> {
    let mut sv = BytesStart::new("ScalarVariable");
    sv.push_attribute(("name", v.name.as_str()));
    sv.push_attribute(("valueReference", v.value_reference.to_string().as_str()));
    if !v.description.is_empty() {
        sv.push_attribute(("description", v.description.as_str()));
    }
    sv.push_attribute(("causality", v.causality));
    sv.push_attribute(("variability", v.variability));
    if let Some(i) = v.initial {
        sv.push_attribute(("initial", i));
    }
    start(w, sv)?;
    let mut typed = type_element(&v.typed);
    if let Some(d) = v.derivative {
        typed.push_attribute(("derivative", d.to_string().as_str()));
    }
    empty(w, typed)?;
    end(w, "ScalarVariable")
}

/// The `<Real>`, `<Integer>`, `<Boolean>` or `<String>` element of a variable.
fn type_element(typed: &TypedAttributes) -> BytesStart<'static> {
    match typed {
        TypedAttributes::Real {
            start,
            unit,
            min,
            max,
        } => {
            let mut e = BytesStart::new("Real");
            if let Some(u) = unit {
                e.push_attribute(("unit", u.as_str()));
            }
            if let Some(m) = min {
                e.push_attribute(("min", real(*m).as_str()));
            }
            if let Some(m) = max {
                e.push_attribute(("max", real(*m).as_str()));
            }
            if let Some(s) = start {
                e.push_attribute(("start", real(*s).as_str()));
            }
            e
        }
        TypedAttributes::Integer { start, min, max } => {
            let mut e = BytesStart::new("Integer");
            if let Some(m) = min {
                e.push_attribute(("min", m.to_string().as_str()));
            }
            if let Some(m) = max {
                e.push_attribute(("max", m.to_string().as_str()));
            }
            if let Some(s) = start {
                e.push_attribute(("start", s.to_string().as_str()));
            }
            e
        }
        TypedAttributes::Boolean { start } => {
            let mut e = BytesStart::new("Boolean");
            if let Some(s) = start {
                e.push_attribute(("start", b(*s)));
            }
            e
        }
        TypedAttributes::String { start } => {
            let mut e = BytesStart::new("String");
            if let Some(s) = start {
                e.push_attribute(("start", s.as_str()));
            }
            e
        }
    }
}

#[cfg(test)]
mod tests {
    use super::real;

    #[test]
    fn reals_are_short_and_round_trip() {
        for x in [
            0.0,
            0.5,
            3.0,
            1.86e-4,
            -1e300,
            1e300,
            2.5e-9,
            1e16,
            9.99e15,
            f64::MAX,
            5e-324,
        ] {
            let text = real(x);
            assert!(text.len() <= 24, "{x}: {text}");
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
        }
        assert_eq!(real(-1e300), "-1e300");
        assert_eq!(real(0.000186), "0.000186");
        assert_eq!(real(3.0), "3");
    }
}
