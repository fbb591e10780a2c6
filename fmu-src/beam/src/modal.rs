//! Modal reduction: the generalized symmetric eigenproblem `K phi = omega^2 M phi`.
//!
//! Solved through the Cholesky factor of the (diagonally scaled, well
//! conditioned) stiffness `K = L L^T`: the eigenvalues of `C = L^-1 M L^-T`
//! are `1 / omega^2`, so the low modes are the largest eigenvalues and come out
//! with relative accuracy of order `eps` whatever the highest frequency of the
//! discretization, and a singular `M` (massless DOFs) only yields zero
//! eigenvalues, i.e. infinite frequencies, which are dropped. Each `omega^2`
//! is then refined by its Rayleigh quotient `phi^T K phi / phi^T M phi`.
//!
//! When the discretization gives `K = B^T B` with `B` in closed form (`fd`), the triangular
//! factor comes from a QR decomposition of `B` (`B = Q R`, `K = R^T R`) and the Rayleigh quotient
//! is `|B phi|^2 / phi^T M phi`: forming `K` costs a relative `eps cond(K)` (7.7e-8 on mode 1 of
//! the paper's fd grid), factoring `B` only `eps cond(B) = eps sqrt(cond(K))`.

use crate::error::BeamError;
use nalgebra::{Cholesky, DMatrix, DVector, Dyn, SymmetricEigen};

/// Mass-normalized modes of the discrete model.
#[derive(Debug, Clone)]
pub(crate) struct Modes {
    /// Natural frequencies, ascending, rad/s.
    pub omega: Vec<f64>,
    /// Mode shapes in DOF space, one column per mode, `phi^T M phi = 1`.
    pub shapes: DMatrix<f64>,
    /// Number of finite-frequency modes the discretization has.
    pub available: usize,
    /// Cholesky factor of `K`, for static solves.
    pub chol: Cholesky<f64, Dyn>,
}

/// Relative size below which an eigenvalue of `C` counts as zero (massless DOF).
const ZERO_MASS: f64 = 1e-13;

/// Lowest `count` modes of `(K, M)`.
pub(crate) fn solve(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
    factor: Option<&DMatrix<f64>>,
    count: usize,
) -> Result<Modes, BeamError> {
    let n = mass.nrows();
    let chol = Cholesky::new(stiffness.clone()).ok_or(BeamError::StiffnessNotDefinite)?;
    // A lower-triangular L with K = L L^T: from the QR of B when given (L = R^T, up to the
    // signs of R's rows, which do not change C's eigenvalues), else the Cholesky factor.
    let l = match factor {
        Some(b) if b.nrows() >= n && b.ncols() == n => {
            let r = b.clone().qr().r();
            if (0..n).any(|i| r[(i, i)] == 0.0) {
                return Err(BeamError::StiffnessNotDefinite);
            }
            r.transpose()
        }
        _ => chol.l(),
    };
    // Y = L^-1 M, C = L^-1 Y^T = L^-1 M L^-T.
    let y = l
        .solve_lower_triangular(mass)
        .ok_or(BeamError::StiffnessNotDefinite)?;
    let mut c = l
        .solve_lower_triangular(&y.transpose())
        .ok_or(BeamError::StiffnessNotDefinite)?;
    let ct = c.transpose();
    c += ct;
    c *= 0.5;
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let lmax = eig.eigenvalues[order[0]].max(0.0);
    let available = order
        .iter()
        .filter(|&&i| eig.eigenvalues[i] > ZERO_MASS * lmax)
        .count();
    if count > available {
        return Err(BeamError::TooManyModes {
            requested: count,
            available,
        });
    }
    let lt = l.transpose();
    let mut shapes = DMatrix::zeros(n, count);
    let mut omega = Vec::with_capacity(count);
    for (k, &i) in order.iter().take(count).enumerate() {
        let z: DVector<f64> = eig.eigenvectors.column(i).into_owned();
        let mut phi = lt
            .solve_upper_triangular(&z)
            .ok_or(BeamError::StiffnessNotDefinite)?;
        let mphi = mass * &phi;
        let mm = phi.dot(&mphi);
        phi /= mm.sqrt();
        let kk = match factor {
            Some(b) => (b * &phi).norm_squared(),
            None => phi.dot(&(stiffness * &phi)),
        };
        shapes.set_column(k, &phi);
        omega.push(kk.sqrt());
    }
    Ok(Modes {
        omega,
        shapes,
        available,
        chol,
    })
}
