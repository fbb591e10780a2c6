//! Shared test fixtures: the paper's beam and uniform beams.
#![allow(dead_code)]

use beam::{BeamProperties, Discretization, Plant, PlantConfig};

pub fn paper_rho(x: f64) -> f64 {
    0.11 * (1.0 + 3.0 * x)
}
pub fn paper_ei(x: f64) -> f64 {
    0.29 * (1.0 + 3.0 * x)
}

/// Paper Sec. 6: L = 0.5 m, m = 0.4 kg, J = 1.86e-4 kg m^2.
pub fn paper_beam() -> BeamProperties<'static> {
    BeamProperties {
        length: 0.5,
        tip_mass: 0.4,
        tip_inertia: 1.86e-4,
        rho: &paper_rho,
        ei: &paper_ei,
    }
}

pub fn uniform_rho(_: f64) -> f64 {
    0.3
}
pub fn uniform_ei(_: f64) -> f64 {
    0.8
}

pub fn uniform_beam(length: f64, tip_mass: f64, tip_inertia: f64) -> BeamProperties<'static> {
    BeamProperties {
        length,
        tip_mass,
        tip_inertia,
        rho: &uniform_rho,
        ei: &uniform_ei,
    }
}

pub fn fem(elements: usize, degree: usize, modes: usize) -> PlantConfig {
    PlantConfig {
        discretization: Discretization::Fem { elements, degree },
        modes,
        ..PlantConfig::default()
    }
}

pub fn build(beam: &BeamProperties, config: &PlantConfig) -> Plant {
    Plant::build(beam, config).expect("valid plant")
}
