//! `fd`: the paper's finite-difference model (Sec. 6.1), in energy-consistent form.
//!
//! Grid `x_i = i h`, `h = L / N`, nodes `i = 0 ..= N`, with ghost nodes
//! `w_{-1}` (tip side) and `w_{N+1}` (clamp side). The clamp gives `w_N = 0`
//! and, by the central difference `w_x(L) = (w_{N+1} - w_{N-1}) / 2h = 0`,
//! `w_{N+1} = w_{N-1}`. Unknowns: `w_{-1}, w_0, ..., w_{N-1}` (`N + 1` DOFs).
//!
//! The matrices come from discrete energies, so `K` and `M` are symmetric and
//! the semi-discrete system conserves energy:
//! - strain `U = 1/2 sum_{i=0}^{N} c_i h EI(x_i) (D_i w)^2`, `D_i w = (w_{i+1} - 2 w_i + w_{i-1}) / h^2`,
//! - kinetic `T = 1/2 sum_{i=0}^{N-1} c_i h rho(x_i) w_i'^2 + 1/2 m w_0'^2 + 1/2 J theta'^2`,
//!   with the tip rotation `theta = (w_1 - w_{-1}) / 2h`,
//!
//! `c_i` the trapezoid weights (`1/2` at `i = 0, N`). Stationarity of the action
//! reproduces the paper's difference equations with the tip conditions
//! (eq. 1.2, 1.3) as natural boundary conditions. With `J = 0` the ghost node
//! carries no mass and `M` is singular (the modal solver handles that).

use crate::discrete::Discrete;
use nalgebra::{DMatrix, DVector};

/// Grid of an assembled `fd` model.
#[derive(Debug, Clone)]
pub(crate) struct Fd {
    intervals: usize,
    h: f64,
}

impl Fd {
    /// DOF index of grid node `j` (`-1 ..= N + 1`), `None` for the clamp node.
    fn dof(&self, j: isize) -> Option<usize> {
        let n = self.intervals as isize;
        match j {
            j if j == n => None,
            j if j == n + 1 => Some(n as usize), // ghost = w_{N-1}, whose DOF is N
            j => Some((j + 1) as usize),
        }
    }

    fn add(&self, row: &mut DVector<f64>, j: isize, c: f64) {
        if let Some(i) = self.dof(j) {
            row[i] += c;
        }
    }

    /// Assemble the `fd` model with `intervals` grid intervals.
    pub fn assemble(
        length: f64,
        intervals: usize,
        tip_mass: f64,
        tip_inertia: f64,
        rho: &dyn Fn(f64) -> f64,
        ei: &dyn Fn(f64) -> f64,
    ) -> (Fd, Discrete) {
        let fd = Fd {
            intervals,
            h: length / intervals as f64,
        };
        let h = fd.h;
        let n = intervals + 1;
        let nq = intervals + 1;
        let mut mass = DMatrix::zeros(n, n);
        let mut stiff = DMatrix::<f64>::zeros(n, n);
        // Rows sqrt(c h EI_i) D2_i: the strain energy is |B r|^2 / 2, K = B^T B.
        let mut factor = DMatrix::<f64>::zeros(nq, n);
        let mut load = DVector::zeros(n);
        let mut quad_x = Vec::with_capacity(nq);
        let mut quad_weight = Vec::with_capacity(nq);
        let mut quad_rho = Vec::with_capacity(nq);
        let mut qv = DMatrix::zeros(nq, n);
        let mut qd = DMatrix::zeros(nq, n);
        let mut qdd = DMatrix::zeros(nq, n);
        for i in 0..=intervals {
            let x = i as f64 * h;
            let c = if i == 0 || i == intervals { 0.5 } else { 1.0 };
            let (r, k) = (rho(x), ei(x));
            let j = i as isize;
            let mut d2 = DVector::zeros(n);
            fd.add(&mut d2, j - 1, 1.0 / (h * h));
            fd.add(&mut d2, j, -2.0 / (h * h));
            fd.add(&mut d2, j + 1, 1.0 / (h * h));
            stiff += (c * h * k) * &d2 * d2.transpose();
            factor.set_row(i, &((c * h * k).sqrt() * &d2).transpose());
            if let Some(di) = fd.dof(j) {
                mass[(di, di)] += c * h * r;
                load[di] += c * h * r;
                qv[(i, di)] = 1.0;
            }
            let mut d1 = DVector::zeros(n);
            fd.add(&mut d1, j - 1, -0.5 / h);
            fd.add(&mut d1, j + 1, 0.5 / h);
            qd.set_row(i, &d1.transpose());
            qdd.set_row(i, &d2.transpose());
            quad_x.push(x);
            quad_weight.push(c * h);
            quad_rho.push(r);
        }
        mass[(1, 1)] += tip_mass;
        load[1] += tip_mass;
        let mut g = DVector::zeros(n);
        fd.add(&mut g, 1, 0.5 / h);
        fd.add(&mut g, -1, -0.5 / h);
        mass += tip_inertia * &g * g.transpose();
        let d = Discrete {
            mass,
            stiffness: stiff,
            stiffness_factor: Some(factor),
            load,
            quad_x,
            quad_weight,
            quad_rho,
            quad_value: qv,
            quad_dx: qd,
            quad_dxx: qdd,
        };
        (fd, d)
    }

    /// DOF weights of `r(x)` and `r_x(x)`: cubic Lagrange interpolation on the
    /// four grid nodes around `x` (ghosts included). At `x = 0` the slope is the
    /// central difference `(w_1 - w_{-1}) / 2h` the model's tip rotation uses.
    pub fn weights(&self, x: f64) -> (DVector<f64>, DVector<f64>) {
        let n = self.intervals + 1;
        let mut v = DVector::zeros(n);
        let mut d = DVector::zeros(n);
        if x == 0.0 {
            self.add(&mut v, 0, 1.0);
            self.add(&mut d, 1, 0.5 / self.h);
            self.add(&mut d, -1, -0.5 / self.h);
            return (v, d);
        }
        let s = x / self.h;
        let j = (s.floor() as isize).clamp(0, self.intervals as isize - 1);
        let nodes = [j - 1, j, j + 1, j + 2];
        for (a, &ja) in nodes.iter().enumerate() {
            let (mut la, mut dla) = (1.0, 0.0);
            for (b, &jb) in nodes.iter().enumerate() {
                if a == b {
                    continue;
                }
                let den = (ja - jb) as f64;
                let num = s - jb as f64;
                // Product rule for the derivative of the Lagrange basis.
                dla = dla * num / den + la / den;
                la *= num / den;
            }
            self.add(&mut v, ja, la);
            self.add(&mut d, ja, dla / self.h);
        }
        (v, d)
    }
}
