//! The few facts the tests need from `modelDescription.xml`, read with quick-xml independently
//! of the `model-description` crate that wrote it: GUID, modelIdentifier, and every
//! ScalarVariable's name, value reference, type, causality and variability.
//!
//! FMI 3.0 descriptions are read too: the `instantiationToken` stands for the GUID, the
//! variable elements `<Float64>`, `<Int32>`, `<Boolean>`, `<String>` map onto the FMI 2.0 types
//! Real, Integer, Boolean, String, and a `<Dimension start="n"/>` makes the variable an array
//! of `n` elements ([`Variable::array_len`]).

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::E2eError;

/// FMI 2.0 base type of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// `<Real>`.
    Real,
    /// `<Integer>`.
    Integer,
    /// `<Boolean>`.
    Boolean,
    /// `<String>`.
    String,
}

/// One ScalarVariable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub value_reference: u32,
    /// Its type.
    pub ty: VarType,
    /// `causality` attribute (`local` when absent, as the standard says).
    pub causality: String,
    /// `variability` attribute (`continuous` when absent).
    pub variability: String,
    /// FMI 3.0 arrays: the number of elements (the product of the `<Dimension start>`s);
    /// `None` for a scalar.
    pub array_len: Option<usize>,
}

/// The parsed description.
#[derive(Debug, Clone)]
pub struct Description {
    /// `fmiVersion` (`2.0` or `3.0`).
    pub fmi_version: String,
    /// `guid` (FMI 3.0: `instantiationToken`).
    pub guid: String,
    /// `modelIdentifier` of `<CoSimulation>`.
    pub model_identifier: String,
    /// Every `<ScalarVariable>`, in XML order.
    pub variables: Vec<Variable>,
}

fn attr(e: &BytesStart<'_>, name: &str) -> Result<Option<String>, E2eError> {
    for a in e.attributes() {
        let a = a.map_err(|err| E2eError::Xml(err.to_string()))?;
        if a.key.as_ref() == name.as_bytes() {
            let v = a
                .unescape_value()
                .map_err(|err| E2eError::Xml(err.to_string()))?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

fn required(e: &BytesStart<'_>, name: &str) -> Result<String, E2eError> {
    attr(e, name)?.ok_or_else(|| {
        E2eError::Xml(format!(
            "<{}> without {name}",
            String::from_utf8_lossy(e.name().as_ref())
        ))
    })
}

impl Description {
    /// Parses the XML text of a modelDescription.
    pub fn parse(xml: &str) -> Result<Description, E2eError> {
        let mut reader = Reader::from_str(xml);
        let mut guid = None;
        let mut model_identifier = None;
        let mut variables = Vec::new();
        let mut current: Option<(String, u32, String, String)> = None;
        let mut fmi_version = String::new();
        loop {
            let event = reader
                .read_event()
                .map_err(|e| E2eError::Xml(format!("at byte {}: {e}", reader.buffer_position())))?;
            match event {
                Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                    b"fmiModelDescription" => {
                        fmi_version = required(&e, "fmiVersion")?;
                        guid = Some(if fmi_version.starts_with('3') {
                            required(&e, "instantiationToken")?
                        } else {
                            required(&e, "guid")?
                        });
                    }
                    tag @ (b"Float64" | b"Int32" | b"Boolean" | b"String")
                        if fmi_version.starts_with('3') =>
                    {
                        let name = required(&e, "name")?;
                        let vr = required(&e, "valueReference")?;
                        let value_reference = vr.parse().map_err(|_| {
                            E2eError::Xml(format!("{name}: valueReference {vr:?} is not a u32"))
                        })?;
                        let ty = match tag {
                            b"Float64" => VarType::Real,
                            b"Int32" => VarType::Integer,
                            b"Boolean" => VarType::Boolean,
                            _ => VarType::String,
                        };
                        variables.push(Variable {
                            name,
                            value_reference,
                            ty,
                            causality: attr(&e, "causality")?.unwrap_or_else(|| "local".into()),
                            variability: attr(&e, "variability")?
                                .unwrap_or_else(|| "continuous".into()),
                            array_len: None,
                        });
                    }
                    b"Dimension" if fmi_version.starts_with('3') => {
                        let n = required(&e, "start")?;
                        let n: usize = n.parse().map_err(|_| {
                            E2eError::Xml(format!("<Dimension start={n:?}> is not a count"))
                        })?;
                        let last = variables.last_mut().ok_or_else(|| {
                            E2eError::Xml("<Dimension> outside a variable".into())
                        })?;
                        last.array_len = Some(last.array_len.unwrap_or(1) * n);
                    }
                    b"CoSimulation" => model_identifier = Some(required(&e, "modelIdentifier")?),
                    b"ScalarVariable" => {
                        let name = required(&e, "name")?;
                        let vr = required(&e, "valueReference")?;
                        let vr = vr.parse().map_err(|_| {
                            E2eError::Xml(format!("{name}: valueReference {vr:?} is not a u32"))
                        })?;
                        let causality = attr(&e, "causality")?.unwrap_or_else(|| "local".into());
                        let variability =
                            attr(&e, "variability")?.unwrap_or_else(|| "continuous".into());
                        current = Some((name, vr, causality, variability));
                    }
                    tag @ (b"Real" | b"Integer" | b"Boolean" | b"String") => {
                        if let Some((name, value_reference, causality, variability)) =
                            current.take()
                        {
                            let ty = match tag {
                                b"Real" => VarType::Real,
                                b"Integer" => VarType::Integer,
                                b"Boolean" => VarType::Boolean,
                                _ => VarType::String,
                            };
                            variables.push(Variable {
                                name,
                                value_reference,
                                ty,
                                causality,
                                variability,
                                array_len: None,
                            });
                        }
                    }
                    _ => {}
                },
                Event::Eof => break,
                _ => {}
            }
        }
        Ok(Description {
            fmi_version,
            guid: guid.ok_or_else(|| E2eError::Xml("no guid".into()))?,
            model_identifier: model_identifier
                .ok_or_else(|| E2eError::Xml("no CoSimulation modelIdentifier".into()))?,
            variables,
        })
    }

    /// The variable of that name.
    pub fn var(&self, name: &str) -> Result<&Variable, E2eError> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| E2eError::UnknownVariable(name.into()))
    }

    /// Value reference of the variable of that name (panics naming it if absent).
    pub fn vr(&self, name: &str) -> u32 {
        self.var(name)
            .unwrap_or_else(|e| panic!("{e}"))
            .value_reference
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g-1}">
  <CoSimulation modelIdentifier="M_id"/>
  <ModelVariables>
    <ScalarVariable name="a.b" valueReference="7" causality="parameter" variability="fixed">
      <Real start="1" unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="s" valueReference="8" causality="parameter" variability="fixed"><String start="x &amp; y"/></ScalarVariable>
    <ScalarVariable name="out" valueReference="100" causality="output"><Integer/></ScalarVariable>
    <ScalarVariable name="loc" valueReference="3"><Boolean/></ScalarVariable>
  </ModelVariables>
  <ModelStructure><Outputs><Unknown index="3" dependencies=""/></Outputs></ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn parses_guid_identifier_and_variables() {
        let d = Description::parse(XML).unwrap();
        assert_eq!(d.guid, "{g-1}");
        assert_eq!(d.model_identifier, "M_id");
        let names: Vec<(&str, u32, VarType)> = d
            .variables
            .iter()
            .map(|v| (v.name.as_str(), v.value_reference, v.ty))
            .collect();
        assert_eq!(
            names,
            [
                ("a.b", 7, VarType::Real),
                ("s", 8, VarType::String),
                ("out", 100, VarType::Integer),
                ("loc", 3, VarType::Boolean)
            ]
        );
        assert_eq!(d.var("out").unwrap().causality, "output");
        assert_eq!(d.var("out").unwrap().variability, "continuous");
        assert_eq!(d.var("loc").unwrap().causality, "local");
        assert!(matches!(d.var("nope"), Err(E2eError::UnknownVariable(n)) if n == "nope"));
    }

    const XML3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t-3}">
  <CoSimulation modelIdentifier="M3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="9" causality="independent"/>
    <String name="s" valueReference="8" causality="parameter" variability="fixed"><Start value="x"/></String>
    <Float64 name="arr" valueReference="150" causality="output"><Dimension start="11"/></Float64>
    <Int32 name="n" valueReference="20"/>
    <Boolean name="b" valueReference="30" causality="output" variability="discrete"/>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn parses_fmi3_token_types_and_arrays() {
        let d = Description::parse(XML3).unwrap();
        assert_eq!((d.fmi_version.as_str(), d.guid.as_str()), ("3.0", "{t-3}"));
        let got: Vec<(&str, u32, VarType, Option<usize>)> = d
            .variables
            .iter()
            .map(|v| (v.name.as_str(), v.value_reference, v.ty, v.array_len))
            .collect();
        assert_eq!(
            got,
            [
                ("time", 9, VarType::Real, None),
                ("s", 8, VarType::String, None),
                ("arr", 150, VarType::Real, Some(11)),
                ("n", 20, VarType::Integer, None),
                ("b", 30, VarType::Boolean, None)
            ]
        );
        assert_eq!(d.var("n").unwrap().causality, "local");
        assert_eq!(d.var("b").unwrap().variability, "discrete");
    }

    #[test]
    fn refuses_a_description_without_guid_or_with_a_bad_value_reference() {
        assert!(Description::parse("<fmiModelDescription/>").is_err());
        let bad = XML.replace("valueReference=\"7\"", "valueReference=\"-7\"");
        let e = Description::parse(&bad).unwrap_err().to_string();
        assert!(e.contains("a.b") && e.contains("-7"), "{e}");
    }
}
