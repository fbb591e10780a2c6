"""The paper's finite-difference beam model (Sec. 6.1) in SciPy sparse form.

Written independently of the Rust plant (fmu-src/beam/src/fd.rs) from the same
specification: the energy-consistent symmetric form of the paper's difference
equations, in ABSOLUTE coordinates (the paper's route: the clamp node carries
the cart position, w_N = f(t)), so the baselines integrate

    M q'' + K q = -k f(t),        q = (w_{-1}, w_0, ..., w_{N-1}),

with w_N = f(t) prescribed. Grid x_i = i h, h = L / N, ghost nodes w_{-1} (tip)
and w_{N+1} = w_{N-1} (clamp slope w_x(L) = 0 by a central difference).

Discrete energies (c_i trapezoid weights, 1/2 at i = 0 and i = N):
    U = 1/2 sum_{i=0}^{N}   c_i h EI(x_i) (D_i w)^2,   D_i w = (w_{i+1} - 2 w_i + w_{i-1}) / h^2
    T = 1/2 sum_{i=0}^{N-1} c_i h rho(x_i) w_i'^2 + 1/2 m w_0'^2 + 1/2 J theta'^2,
        theta = (w_1 - w_{-1}) / (2 h) (tip rotation).
Stationarity of the action gives the paper's difference equations for eq.
(1.1) with the tip conditions (1.2), (1.3) as natural boundary conditions.
The kinetic energy of the clamp node moves with the cart and does not enter.

Units: SI (m, kg, s, N).
"""

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse as sp

PAPER = dict(L=0.5, m=0.4, J=1.86e-4, rho=lambda x: 0.11 * (1 + 3 * x), EI=lambda x: 0.29 * (1 + 3 * x))
PAPER_INTERVALS = 300  # grid step 1/600 m for L = 0.5 m


@dataclass
class FdBeam:
    """Assembled model: `M`, `K` on the free DOFs q, `k` the column coupling q to w_N = f."""

    L: float
    intervals: int
    h: float
    M: sp.csc_matrix
    K: sp.csc_matrix
    k: np.ndarray
    # Grid operators on the full node vector (w_{-1}, ..., w_{N+1}) restricted to (q, f):
    # P maps (q, f) to the N + 3 grid nodes, D2 the second difference rows i = 0..N,
    # D1 the central first difference rows i = 0..N, weights the trapezoid c_i h.
    P: sp.csr_matrix
    D1: sp.csr_matrix
    D2: sp.csr_matrix
    weights: np.ndarray
    strain_weights: np.ndarray

    @property
    def ndof(self):
        return self.intervals + 1

    def full(self, q, f):
        """Grid values (w_{-1}, ..., w_{N+1}) from the free DOFs and the cart position."""
        return self.P @ np.append(q, f)

    def norms(self, q, v, f, df):
        """Discrete ||w||_H2(0,L) and ||w_t||_L2(0,L): trapezoid over x_0..x_N of
        w^2 + (central difference w_x)^2 + (D_i w)^2, and of w_t^2."""
        w = self.full(q, f)
        wt = self.full(v, df)
        val = w[1:-1]
        h2 = self.weights @ (val**2 + (self.D1 @ w) ** 2 + (self.D2 @ w) ** 2)
        l2 = self.weights @ wt[1:-1] ** 2
        return float(np.sqrt(h2)), float(np.sqrt(l2))

    def frequencies(self, n):
        """The `n` lowest natural frequencies of the clamped beam, rad/s.

        Computed as singular values of W^{1/2} D2 P_q R^{-1} (M = R^T R), i.e. from the
        factored stiffness K = (D2 P_q)^T W (D2 P_q): a singular value solver gets the
        small ones to about eps * sqrt(cond(K)) relative, where an eigen-solver on K
        itself would lose eps * cond(K) (about 1e-7 here)."""
        ndof = self.ndof
        Dq = (self.D2 @ self.P[:, :ndof]).toarray()
        A = np.sqrt(self.strain_weights)[:, None] * Dq
        R = scipy.linalg.cholesky(self.M.toarray(), lower=False)
        B = scipy.linalg.solve_triangular(R, A.T, trans="T", lower=False).T  # A R^{-1}
        s = scipy.linalg.svd(B, compute_uv=False)
        return np.sort(s)[:n]


def assemble(L=PAPER["L"], m=PAPER["m"], J=PAPER["J"], rho=PAPER["rho"], EI=PAPER["EI"], intervals=PAPER_INTERVALS):
    """Assemble the fd model with `intervals` grid intervals (paper: 300, h = 1/600)."""
    N = intervals
    h = L / N
    x = np.arange(N + 1) * h
    c = np.ones(N + 1)
    c[0] = c[-1] = 0.5
    # Node j in -1..N+1 sits at column j + 1 of the grid vector.
    rows = np.arange(N + 1)
    D2 = sp.csr_matrix(
        (np.tile([1.0, -2.0, 1.0], N + 1) / h**2, (np.repeat(rows, 3), (rows[:, None] + [0, 1, 2]).ravel())),
        shape=(N + 1, N + 3),
    )
    D1 = sp.csr_matrix(
        (np.tile([-0.5, 0.5], N + 1) / h, (np.repeat(rows, 2), (rows[:, None] + [0, 2]).ravel())),
        shape=(N + 1, N + 3),
    )
    # P: (q_0..q_N, f) -> grid nodes; q_j = w_{j-1} for j = 0..N, w_N = f, w_{N+1} = w_{N-1}.
    pr = list(range(N + 1)) + [N + 1, N + 2]
    pc = list(range(N + 1)) + [N + 1, N]
    P = sp.csr_matrix((np.ones(N + 3), (pr, pc)), shape=(N + 3, N + 2))
    sw = c * h * np.array([EI(xi) for xi in x])
    Kfull = (D2 @ P).T @ sp.diags(sw) @ (D2 @ P)
    Kfull = sp.csc_matrix(Kfull)
    K = Kfull[: N + 1, : N + 1].tocsc()
    k = Kfull[: N + 1, N + 1].toarray().ravel()
    mass = np.zeros(N + 1)
    mass[1:] = c[:N] * h * np.array([rho(xi) for xi in x[:N]])
    mass[1] += m  # w_0, the tip
    g = np.zeros(N + 1)
    g[0], g[2] = -0.5 / h, 0.5 / h  # theta = (w_1 - w_{-1}) / 2h
    M = sp.csc_matrix(sp.diags(mass) + J * sp.csc_matrix(np.outer(g, g)))
    return FdBeam(L, N, h, M, K, k, P, D1, D2, c * h, sw)
