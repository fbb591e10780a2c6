//! The few facts the tests need from `modelDescription.xml`, read with quick-xml independently
//! of the `model-description` crate that wrote it: GUID, modelIdentifier, and every
//! ScalarVariable's name, value reference, type, causality and variability.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::E2eError;

/// FMI 2.0 base type of a ScalarVariable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
}

/// One ScalarVariable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub ty: VarType,
    /// `causality` attribute (`local` when absent, as the standard says).
    pub causality: String,
    /// `variability` attribute (`continuous` when absent).
    pub variability: String,
}

/// The parsed description.
#[derive(Debug, Clone)]
pub struct Description {
    pub guid: String,
    pub model_identifier: String,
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
        loop {
            let event = reader
                .read_event()
                .map_err(|e| E2eError::Xml(format!("at byte {}: {e}", reader.buffer_position())))?;
            match event {
                Event::Start(e) | Event::Empty(e) => match e.name().as_ref() {
                    b"fmiModelDescription" => guid = Some(required(&e, "guid")?),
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
