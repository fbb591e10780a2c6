//! The parameter values of one instance, set through the variable table and validated when the
//! instance leaves initialization mode.

use crate::variables::{vr, DEFINITION};
use fmi2::{Causality, Kind, ModelError};

/// Every parameter of the table, as the importer set it (start values until then).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Params {
    /// `beam.L`, m.
    pub length: f64,
    /// `beam.tipMass`, kg.
    pub tip_mass: f64,
    /// `beam.tipInertia`, kg m^2.
    pub tip_inertia: f64,
    /// `beam.damping`, modal damping ratio.
    pub damping: f64,
    /// `beam.rho`, expression in `x`.
    pub rho: String,
    /// `beam.EI`, expression in `x`.
    pub ei: String,
    /// `model.discretization`: `fem` or `fd`.
    pub discretization: String,
    /// `model.elements` (0: the discretization's default).
    pub elements: i32,
    /// `model.degree`.
    pub degree: i32,
    /// `model.modes`.
    pub modes: i32,
    /// `model.staticCorrection`.
    pub static_correction: bool,
    /// `planner.drivesCart`.
    pub drives_cart: bool,
    /// `planner.t0`, s.
    pub t0: f64,
    /// `planner.T`, s.
    pub duration: f64,
    /// `planner.s`.
    pub s: f64,
    /// `planner.N`.
    pub n_terms: i32,
    /// `planner.y0`, expression in `t`.
    pub y0: String,
    /// `planner.yT`, expression in `t`.
    pub yt: String,
    /// `probe.x`, m.
    pub probe_x: f64,
}

fn not_a_parameter(vr: u32) -> ModelError {
    ModelError::NotProvided(format!(
        "value reference {vr} is not a parameter of this type"
    ))
}

/// The value reference -> field tables, written once per type: `$get(&self, vr)` and
/// `$get_mut(&mut self, vr)` give the field of a parameter of that type.
macro_rules! slots {
    ($get:ident, $get_mut:ident, $t:ty, { $($vr:path => $field:ident),* $(,)? }) => {
        fn $get(&self, r: u32) -> Option<&$t> {
            Some(match r {
                $($vr => &self.$field,)*
                _ => return None,
            })
        }

        fn $get_mut(&mut self, r: u32) -> Option<&mut $t> {
            Some(match r {
                $($vr => &mut self.$field,)*
                _ => return None,
            })
        }
    };
}

impl Params {
    slots!(real_slot, real_slot_mut, f64, {
        vr::L => length,
        vr::TIP_MASS => tip_mass,
        vr::TIP_INERTIA => tip_inertia,
        vr::DAMPING => damping,
        vr::T0 => t0,
        vr::T => duration,
        vr::S => s,
        vr::PROBE_X => probe_x,
    });
    slots!(integer_slot, integer_slot_mut, i32, {
        vr::ELEMENTS => elements,
        vr::DEGREE => degree,
        vr::MODES => modes,
        vr::N => n_terms,
    });
    slots!(boolean_slot, boolean_slot_mut, bool, {
        vr::STATIC_CORRECTION => static_correction,
        vr::DRIVES_CART => drives_cart,
    });
    slots!(string_slot, string_slot_mut, String, {
        vr::RHO => rho,
        vr::EI => ei,
        vr::DISCRETIZATION => discretization,
        vr::Y0 => y0,
        vr::YT => yt,
    });
}

impl Params {
    /// The start values of the table.
    pub fn from_table() -> Params {
        let mut p = Params::default();
        for v in DEFINITION
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let r = match v.kind {
                Kind::Real { start: Some(x), .. } => p.set_real(v.value_reference, x),
                Kind::Integer { start: Some(x), .. } => p.set_integer(v.value_reference, x),
                Kind::Boolean { start: Some(x) } => p.set_boolean(v.value_reference, x),
                Kind::String { start: Some(x) } => p.set_string(v.value_reference, x),
                _ => Ok(()),
            };
            debug_assert!(r.is_ok(), "start value of {} not accepted", v.name);
        }
        p
    }

    pub fn real(&self, r: u32) -> Option<f64> {
        self.real_slot(r).copied()
    }

    pub fn set_real(&mut self, r: u32, x: f64) -> Result<(), ModelError> {
        *self.real_slot_mut(r).ok_or_else(|| not_a_parameter(r))? = x;
        Ok(())
    }

    pub fn integer(&self, r: u32) -> Option<i32> {
        self.integer_slot(r).copied()
    }

    pub fn set_integer(&mut self, r: u32, x: i32) -> Result<(), ModelError> {
        *self.integer_slot_mut(r).ok_or_else(|| not_a_parameter(r))? = x;
        Ok(())
    }

    pub fn boolean(&self, r: u32) -> Option<bool> {
        self.boolean_slot(r).copied()
    }

    pub fn set_boolean(&mut self, r: u32, x: bool) -> Result<(), ModelError> {
        *self.boolean_slot_mut(r).ok_or_else(|| not_a_parameter(r))? = x;
        Ok(())
    }

    pub fn string(&self, r: u32) -> Option<&str> {
        self.string_slot(r).map(String::as_str)
    }

    pub fn set_string(&mut self, r: u32, x: &str) -> Result<(), ModelError> {
        x.clone_into(self.string_slot_mut(r).ok_or_else(|| not_a_parameter(r))?);
        Ok(())
    }

    /// Append every parameter in table order (little-endian; strings length-prefixed).
    pub fn write(&self, out: &mut Vec<u8>) {
        for v in DEFINITION
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let r = v.value_reference;
            match v.kind {
                Kind::Real { .. } => {
                    out.extend_from_slice(&self.real(r).unwrap_or(0.0).to_le_bytes())
                }
                Kind::Integer { .. } => {
                    out.extend_from_slice(&self.integer(r).unwrap_or(0).to_le_bytes())
                }
                Kind::Boolean { .. } => out.push(u8::from(self.boolean(r).unwrap_or(false))),
                Kind::String { .. } => {
                    let s = self.string(r).unwrap_or("");
                    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
                    out.extend_from_slice(s.as_bytes());
                }
            }
        }
    }

    /// Read what [`Params::write`] wrote; returns the parameters and the rest of the bytes.
    pub fn read(mut bytes: &[u8]) -> Result<(Params, &[u8]), ModelError> {
        let mut p = Params::from_table();
        for v in DEFINITION
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let r = v.value_reference;
            match v.kind {
                // The values pass the checks the layer applies to setters.
                Kind::Real { min, max, .. } => {
                    let x = f64::from_le_bytes(take(&mut bytes)?);
                    let in_range = x.is_finite()
                        && min.is_none_or(|lo| x >= lo)
                        && max.is_none_or(|hi| x <= hi);
                    if !in_range {
                        return Err(ModelError::State(format!("{}: bad value {x}", v.name)));
                    }
                    p.set_real(r, x)?
                }
                Kind::Integer { min, max, .. } => {
                    let x = i32::from_le_bytes(take(&mut bytes)?);
                    if min.is_some_and(|lo| x < lo) || max.is_some_and(|hi| x > hi) {
                        return Err(ModelError::State(format!("{}: bad value {x}", v.name)));
                    }
                    p.set_integer(r, x)?
                }
                Kind::Boolean { .. } => {
                    let [b] = take::<1>(&mut bytes)?;
                    if b > 1 {
                        return Err(ModelError::State(format!(
                            "{}: bad Boolean byte {b}",
                            v.name
                        )));
                    }
                    p.set_boolean(r, b == 1)?
                }
                Kind::String { .. } => {
                    let len = u32::from_le_bytes(take(&mut bytes)?) as usize;
                    if len > bytes.len() {
                        return Err(ModelError::State(format!(
                            "{}: string past the end",
                            v.name
                        )));
                    }
                    let (s, rest) = bytes.split_at(len);
                    let s = std::str::from_utf8(s)
                        .map_err(|_| ModelError::State(format!("{}: not UTF-8", v.name)))?;
                    p.set_string(r, s)?;
                    bytes = rest;
                }
            }
        }
        Ok((p, bytes))
    }
}

/// The next `N` bytes.
pub fn take<const N: usize>(bytes: &mut &[u8]) -> Result<[u8; N], ModelError> {
    if bytes.len() < N {
        return Err(ModelError::State(format!(
            "truncated: {N} more bytes expected, {} left",
            bytes.len()
        )));
    }
    let (head, rest) = bytes.split_at(N);
    *bytes = rest;
    Ok(head.try_into().expect("split at N"))
}
