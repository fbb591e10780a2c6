//! The FMI 3.0 writer of [`ModelDescription`], beside the FMI 2.0 one (`xml.rs`), from the
//! same typed document and therefore the same variable table.
//!
//! Differences from the FMI 2.0 document (FMI 3.0 standard, chapter 2.4 and section 4.3):
//! `fmiVersion="3.0"` and `instantiationToken` (the same GUID the FMI 2.0 FMU has, which the
//! FMI 3.0 binary checks at `fmi3InstantiateCoSimulation`); the `<CoSimulation>` capabilities
//! of FMI 3.0 (no Event Mode, no intermediate update, no early return, no input
//! interpolation: FMI 3.0 Co-Simulation has no input derivatives); variables as `<Float64>`,
//! `<Int32>`, `<Boolean>`, `<String>` elements (a String's start value is a `<Start value>`
//! child); the independent variable `time`
//! ([`fmu_core::variables::TIME_VALUE_REFERENCE`]), which FMI 3.0 requires; `<ModelStructure>`
//! entries and dependencies by value reference instead of index; `<ModelExchange>` with
//! `<ContinuousStateDerivative>` entries when the table has continuous states.

use std::io;

use quick_xml::events::{BytesDecl, BytesStart, Event};
use quick_xml::Writer;

use crate::model::{ModelDescription, TypedAttributes, Unknown};
use crate::xml::{b, empty, end, real, start, W};

impl ModelDescription {
    /// The FMI 3.0 `modelDescription.xml` text (UTF-8, two-space indentation, trailing
    /// newline).
    pub fn to_xml_fmi3(&self) -> io::Result<String> {
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
        self.write_fmi3(&mut w)?;
        let mut s = String::from_utf8(w.into_inner())
            .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))?;
        s.push('\n');
        Ok(s)
    }

    fn write_fmi3(&self, w: &mut W) -> io::Result<()> {
        w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        let mut root = BytesStart::new("fmiModelDescription");
        for (k, v) in [
            ("fmiVersion", "3.0"),
            ("modelName", &self.model_name),
            ("instantiationToken", &self.guid),
            ("description", &self.description),
            ("author", &self.author),
            ("version", &self.version),
            ("generationTool", &self.generation_tool),
            ("variableNamingConvention", "structured"),
        ] {
            root.push_attribute((k, v));
        }
        start(w, root)?;
        self.write_model_exchange_fmi3(w)?;
        self.write_co_simulation_fmi3(w)?;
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
        let mut time = BytesStart::new("Float64");
        time.push_attribute(("name", "time"));
        time.push_attribute((
            "valueReference",
            fmu_core::variables::TIME_VALUE_REFERENCE
                .to_string()
                .as_str(),
        ));
        time.push_attribute(("description", "Simulation time"));
        time.push_attribute(("causality", "independent"));
        time.push_attribute(("variability", "continuous"));
        if self.units.iter().any(|u| u.name == "s") {
            time.push_attribute(("unit", "s"));
        }
        empty(w, time)?;
        for v in &self.variables {
            match self.array_of(v.value_reference) {
                None => write_variable(w, v, None, self.derivative_vr(v))?,
                Some(a) if a.elements[0] == v.value_reference => {
                    let elements: Vec<&crate::ScalarVariable> = a
                        .elements
                        .iter()
                        .filter_map(|vr| self.variables.iter().find(|x| x.value_reference == *vr))
                        .collect();
                    write_variable(w, v, Some((a, &elements)), None)?;
                }
                Some(_) => {}
            }
        }
        end(w, "ModelVariables")?;
        start(w, BytesStart::new("ModelStructure"))?;
        self.unknowns_fmi3(w, "Output", &self.model_structure.outputs)?;
        self.unknowns_fmi3(
            w,
            "ContinuousStateDerivative",
            &self.model_structure.derivatives,
        )?;
        self.unknowns_fmi3(w, "InitialUnknown", &self.model_structure.initial_unknowns)?;
        end(w, "ModelStructure")?;
        end(w, "fmiModelDescription")
    }

    /// `<ModelExchange>` (before `<CoSimulation>`, the schema's order), when declared.
    fn write_model_exchange_fmi3(&self, w: &mut W) -> io::Result<()> {
        let Some(m) = &self.model_exchange else {
            return Ok(());
        };
        let mut me = BytesStart::new("ModelExchange");
        me.push_attribute(("modelIdentifier", m.model_identifier.as_str()));
        me.push_attribute(("canGetAndSetFMUState", b(m.can_get_and_set_fmu_state)));
        me.push_attribute(("canSerializeFMUState", b(m.can_serialize_fmu_state)));
        me.push_attribute((
            "providesDirectionalDerivatives",
            b(m.provides_directional_derivative),
        ));
        me.push_attribute(("providesAdjointDerivatives", "false"));
        me.push_attribute((
            "needsCompletedIntegratorStep",
            b(!m.completed_integrator_step_not_needed),
        ));
        empty(w, me)
    }

    fn write_co_simulation_fmi3(&self, w: &mut W) -> io::Result<()> {
        let c = &self.co_simulation;
        let mut cs = BytesStart::new("CoSimulation");
        cs.push_attribute(("modelIdentifier", c.model_identifier.as_str()));
        cs.push_attribute(("canGetAndSetFMUState", b(c.can_get_and_set_fmu_state)));
        cs.push_attribute(("canSerializeFMUState", b(c.can_serialize_fmu_state)));
        cs.push_attribute((
            "providesDirectionalDerivatives",
            b(c.provides_directional_derivative),
        ));
        cs.push_attribute(("providesAdjointDerivatives", "false"));
        cs.push_attribute((
            "canHandleVariableCommunicationStepSize",
            b(c.can_handle_variable_communication_step_size),
        ));
        cs.push_attribute((
            "maxOutputDerivativeOrder",
            c.max_output_derivative_order.to_string().as_str(),
        ));
        cs.push_attribute(("hasEventMode", "false"));
        cs.push_attribute(("providesIntermediateUpdate", "false"));
        cs.push_attribute(("mightReturnEarlyFromDoStep", "false"));
        cs.push_attribute(("canReturnEarlyAfterIntermediateUpdate", "false"));
        empty(w, cs)
    }

    /// The value reference of the state `v` is the derivative of (FMI 3.0's `derivative`
    /// attribute names it by value reference).
    fn derivative_vr(&self, v: &crate::ScalarVariable) -> Option<u32> {
        v.derivative.map(|i| self.variables[i - 1].value_reference)
    }

    /// The array that has the row `vr` as an element.
    fn array_of(&self, vr: u32) -> Option<&fmu_core::ArrayVariable> {
        self.arrays.iter().find(|a| a.elements.contains(&vr))
    }

    /// `<Output>` / `<InitialUnknown>` elements: value references, dependencies as value
    /// references (the document's 1-based indices mapped back); the elements of an array are
    /// one entry, the array's.
    fn unknowns_fmi3(&self, w: &mut W, element: &str, items: &[Unknown]) -> io::Result<()> {
        let mut written = Vec::new();
        for u in items {
            let vr = |index: usize| {
                let own = self.variables[index - 1].value_reference;
                self.array_of(own).map_or(own, |a| a.value_reference)
            };
            let unknown = vr(u.index);
            if written.contains(&unknown) {
                continue;
            }
            written.push(unknown);
            let mut e = BytesStart::new(element);
            e.push_attribute(("valueReference", unknown.to_string().as_str()));
            if let Some(d) = &u.dependencies {
                let s: Vec<String> = d.iter().map(|i| vr(*i).to_string()).collect();
                e.push_attribute(("dependencies", s.join(" ").as_str()));
            }
            empty(w, e)?;
        }
        Ok(())
    }
}

/// One array's elements: their start values joined by spaces, when every element has one.
fn joined_starts(elements: &[&crate::ScalarVariable]) -> Option<String> {
    let starts: Option<Vec<String>> = elements
        .iter()
        .map(|e| match &e.typed {
            TypedAttributes::Real { start, .. } => start.map(real),
            TypedAttributes::Integer { start, .. } => start.map(|s| s.to_string()),
            TypedAttributes::Boolean { start } => start.map(|s| b(s).to_owned()),
            TypedAttributes::String { .. } => None,
        })
        .collect();
    starts.map(|s| s.join(" "))
}

/// One `<Float64>`, `<Int32>`, `<Boolean>` or `<String>` variable: the row `v`, or with
/// `array` the array whose first element `v` is (its name, value reference, description and
/// `<Dimension>`, the attributes its elements share).
fn write_variable(
    w: &mut W,
    v: &crate::ScalarVariable,
    array: Option<(&fmu_core::ArrayVariable, &[&crate::ScalarVariable])>,
    derivative: Option<u32>,
) -> io::Result<()> {
    let element = match v.typed {
        TypedAttributes::Real { .. } => "Float64",
        TypedAttributes::Integer { .. } => "Int32",
        TypedAttributes::Boolean { .. } => "Boolean",
        TypedAttributes::String { .. } => "String",
    };
    let mut e = BytesStart::new(element);
    let (name, value_reference, description) = match array {
        Some((a, _)) => (a.name, a.value_reference, a.description),
        None => (v.name.as_str(), v.value_reference, v.description.as_str()),
    };
    e.push_attribute(("name", name));
    e.push_attribute(("valueReference", value_reference.to_string().as_str()));
    if !description.is_empty() {
        e.push_attribute(("description", description));
    }
    e.push_attribute(("causality", v.causality));
    e.push_attribute(("variability", v.variability));
    if let Some(i) = v.initial {
        e.push_attribute(("initial", i));
    }
    if let Some((a, elements)) = array {
        if let TypedAttributes::Real { unit: Some(u), .. } = &v.typed {
            e.push_attribute(("unit", u.as_str()));
        }
        if let Some(s) = joined_starts(elements) {
            e.push_attribute(("start", s.as_str()));
        }
        start(w, e)?;
        let mut dim = BytesStart::new("Dimension");
        dim.push_attribute(("start", a.elements.len().to_string().as_str()));
        empty(w, dim)?;
        return end(w, element);
    }
    match &v.typed {
        TypedAttributes::Real {
            start,
            unit,
            min,
            max,
        } => {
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
            if let Some(d) = derivative {
                e.push_attribute(("derivative", d.to_string().as_str()));
            }
            empty(w, e)
        }
        TypedAttributes::Integer { start, min, max } => {
            if let Some(m) = min {
                e.push_attribute(("min", m.to_string().as_str()));
            }
            if let Some(m) = max {
                e.push_attribute(("max", m.to_string().as_str()));
            }
            if let Some(s) = start {
                e.push_attribute(("start", s.to_string().as_str()));
            }
            empty(w, e)
        }
        TypedAttributes::Boolean { start } => {
            if let Some(s) = start {
                e.push_attribute(("start", b(*s)));
            }
            empty(w, e)
        }
        TypedAttributes::String { start: None } => empty(w, e),
        TypedAttributes::String { start: Some(s) } => {
            start(w, e)?;
            let mut st = BytesStart::new("Start");
            st.push_attribute(("value", s.as_str()));
            empty(w, st)?;
            end(w, "String")
        }
    }
}
