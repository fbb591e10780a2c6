//! The GUID as a SHA-256 hash of the whole model definition.
//!
//! Every field of [`ModelDefinition`] (info, units, variables, in order) is fed to the hash in a
//! length-prefixed, tagged encoding, so any change of the interface changes the GUID. The
//! binary checks it at `fmi2Instantiate` and the modelDescription writer prints it: both call
//! [`guid`].

use sha2::{Digest, Sha256};

use crate::variables::{Kind, ModelDefinition};

/// Feeds tagged, length-prefixed fields into a hasher (no ambiguity between adjacent strings).
struct Encoder(Sha256);

impl Encoder {
    fn str(&mut self, s: &str) {
        self.0.update(b"s");
        self.0.update((s.len() as u64).to_le_bytes());
        self.0.update(s.as_bytes());
    }
    fn opt_str(&mut self, s: Option<&str>) {
        match s {
            Some(s) => self.str(s),
            None => self.0.update(b"n"),
        }
    }
    fn f64(&mut self, x: f64) {
        self.0.update(b"f");
        self.0.update(x.to_bits().to_le_bytes());
    }
    fn opt_f64(&mut self, x: Option<f64>) {
        match x {
            Some(x) => self.f64(x),
            None => self.0.update(b"n"),
        }
    }
    fn i64(&mut self, x: i64) {
        self.0.update(b"i");
        self.0.update(x.to_le_bytes());
    }
    fn opt_i32(&mut self, x: Option<i32>) {
        match x {
            Some(x) => self.i64(x.into()),
            None => self.0.update(b"n"),
        }
    }
}

/// The SHA-256 digest of the definition.
pub fn digest(def: &ModelDefinition) -> [u8; 32] {
    let mut e = Encoder(Sha256::new());
    e.str("fmi2-guid-v1");
    let i = &def.info;
    for s in [
        i.model_name,
        i.model_identifier,
        i.description,
        i.author,
        i.version,
        i.generation_tool,
        i.documentation_html,
    ] {
        e.str(s);
    }
    let x = &i.default_experiment;
    e.f64(x.start_time);
    e.f64(x.stop_time);
    e.f64(x.step_size);
    e.i64(i.can_handle_variable_communication_step_size.into());
    e.i64(i.max_input_derivative_order.into());
    e.i64(i.max_output_derivative_order.into());
    e.i64(def.units.len() as i64);
    for u in def.units {
        e.str(u.name);
        for k in [u.kg, u.m, u.s, u.rad] {
            e.i64(k.into());
        }
    }
    e.i64(def.variables.len() as i64);
    for v in def.variables {
        e.str(v.name);
        e.i64(v.value_reference.into());
        e.str(v.description);
        e.str(v.causality.as_str());
        e.str(v.variability.as_str());
        e.opt_str(v.initial.map(|i| i.as_str()));
        e.str(v.var_type().as_str());
        match v.kind {
            Kind::Real {
                start,
                unit,
                min,
                max,
            } => {
                e.opt_f64(start);
                e.opt_str(unit);
                e.opt_f64(min);
                e.opt_f64(max);
            }
            Kind::Integer { start, min, max } => {
                e.opt_i32(start);
                e.opt_i32(min);
                e.opt_i32(max);
            }
            Kind::Boolean { start } => e.opt_i32(start.map(i32::from)),
            Kind::String { start } => e.opt_str(start),
        }
        e.i64(v.dependencies.len() as i64);
        for d in v.dependencies {
            e.i64((*d).into());
        }
        // Hashed only when set, so the GUID of a table without states is what it was before
        // Model Exchange existed.
        if let Some(state) = v.derivative {
            e.str("derivative");
            e.i64(state.into());
        }
    }
    // Arrays are hashed only when there are any, so the GUID of a table without arrays is what
    // it was before arrays existed.
    if !def.arrays.is_empty() {
        e.str("arrays");
        e.i64(def.arrays.len() as i64);
        for a in def.arrays {
            e.str(a.name);
            e.i64(a.value_reference.into());
            e.str(a.description);
            e.i64(a.elements.len() as i64);
            for x in a.elements {
                e.i64((*x).into());
            }
        }
    }
    e.0.finalize().into()
}

/// The GUID string `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the first 16 bytes of
/// [`digest`].
pub fn guid(def: &ModelDefinition) -> String {
    let d = digest(def);
    let hex: String = d[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::*;

    static VARS: [Variable; 2] = [
        Variable::parameter("k", 0, "Rate", Kind::real(Some(1.0), Some("1/s"))),
        Variable::real_output("x", 1, "State", Some("m"), &[]),
    ];
    static UNITS: [Unit; 2] = [Unit::new("m", 0, 1, 0, 0), Unit::new("1/s", 0, 0, -1, 0)];
    static DEF: ModelDefinition = ModelDefinition {
        info: ModelInfo {
            model_name: "G",
            model_identifier: "G",
            description: "guid test",
            author: "a",
            version: "1",
            generation_tool: "t",
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.1,
            },
            can_handle_variable_communication_step_size: true,
            max_input_derivative_order: 0,
            max_output_derivative_order: 0,
            documentation_html: "",
        },
        units: &UNITS,
        variables: &VARS,
        arrays: &[],
    };

    #[test]
    fn guid_has_uuid_shape_and_is_stable() {
        let g = guid(&DEF);
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        let dashes: Vec<usize> = g.match_indices('-').map(|(i, _)| i).collect();
        assert_eq!(dashes, vec![9, 14, 19, 24]);
        assert_eq!(g, guid(&DEF));
    }

    #[test]
    fn every_field_change_changes_the_guid() {
        let base = DEF;
        let g0 = guid(&base);
        let v0 = base.variables[0];
        let variants: Vec<Variable> = vec![
            Variable { name: "kk", ..v0 },
            Variable {
                value_reference: 99,
                ..v0
            },
            Variable {
                description: "other",
                ..v0
            },
            Variable {
                causality: crate::Causality::Input,
                ..v0
            },
            Variable {
                variability: crate::Variability::Tunable,
                ..v0
            },
            Variable {
                initial: None,
                ..v0
            },
            Variable {
                kind: Kind::real(Some(2.0), Some("1/s")),
                ..v0
            },
            Variable {
                kind: Kind::real(Some(1.0), None),
                ..v0
            },
            Variable {
                kind: Kind::Real {
                    start: Some(1.0),
                    unit: Some("1/s"),
                    min: Some(0.0),
                    max: None,
                },
                ..v0
            },
            Variable {
                dependencies: &[2],
                ..v0
            },
        ];
        for v in variants {
            let mut vars = base.variables.to_vec();
            vars[0] = v;
            let leaked: &'static [Variable] = Box::leak(vars.into_boxed_slice());
            let def = ModelDefinition {
                variables: leaked,
                ..base
            };
            assert_ne!(guid(&def), g0, "{v:?}");
        }
        let mut info = base.info;
        info.model_identifier = "Other";
        assert_ne!(guid(&ModelDefinition { info, ..base }), g0);
        assert_ne!(guid(&ModelDefinition { units: &[], ..base }), g0);
    }
}
