//! Precomputed output points.

use crate::config::Cart;
use crate::state::ModalState;
use nalgebra::{DMatrix, DVector};

/// Mode values at a fixed point `x`: `w`, `w_x`, `w_t` there cost O(modes).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Position, m.
    pub x: f64,
    /// `phi_n(x)`.
    pub w: Vec<f64>,
    /// `phi_n'(x)`.
    pub w_x: Vec<f64>,
    /// Static-correction shape `d(x)` (0 when disabled).
    pub d_w: f64,
    /// `d'(x)`.
    pub d_wx: f64,
}

impl Sensor {
    pub(crate) fn new(
        x: f64,
        (v, dx): (DVector<f64>, DVector<f64>),
        shapes: &DMatrix<f64>,
        static_dof: &DVector<f64>,
    ) -> Self {
        Sensor {
            x,
            w: shapes.column_iter().map(|c| c.dot(&v)).collect(),
            w_x: shapes.column_iter().map(|c| c.dot(&dx)).collect(),
            d_w: v.dot(static_dof),
            d_wx: dx.dot(static_dof),
        }
    }

    /// Displacement `w(x) = f + sum phi_n eta_n - d(x) f''`, m.
    pub fn w(&self, state: &ModalState, cart: &Cart) -> f64 {
        let s: f64 = self.w.iter().zip(&state.eta).map(|(p, e)| p * e).sum();
        cart.position + s - self.d_w * cart.acceleration
    }

    /// Slope `w_x(x) = sum phi_n' eta_n - d'(x) f''`, rad.
    pub fn w_x(&self, state: &ModalState, cart: &Cart) -> f64 {
        let s: f64 = self.w_x.iter().zip(&state.eta).map(|(p, e)| p * e).sum();
        s - self.d_wx * cart.acceleration
    }

    /// Slope rate `w_xt(x) = sum phi_n' eta_n' - d'(x) f'''`, rad/s.
    pub fn w_xt(&self, state: &ModalState, cart: &Cart) -> f64 {
        let s: f64 = self
            .w_x
            .iter()
            .zip(&state.eta_dot)
            .map(|(p, e)| p * e)
            .sum();
        s - self.d_wx * cart.jerk
    }

    /// Velocity `w_t(x) = f' + sum phi_n eta_n' - d(x) f'''`, m/s.
    pub fn w_t(&self, state: &ModalState, cart: &Cart) -> f64 {
        let s: f64 = self.w.iter().zip(&state.eta_dot).map(|(p, e)| p * e).sum();
        cart.velocity + s - self.d_w * cart.jerk
    }
}
