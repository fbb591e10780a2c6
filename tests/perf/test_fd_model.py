"""Checks of the Python fd model and the cart input against independent oracles
and against the Rust fd model (through the FMU's beam.omega1..5 with
model.discretization = fd). Slow-ish (builds nothing, but needs the packaged
FMU and the beam-plan binary); not part of `make test`:

    CARGO_TARGET_DIR=target python -m pytest -q tests/perf/test_fd_model.py
"""

from fractions import Fraction

import numpy as np
import pytest
import scipy.sparse.linalg as spla

import cart_input
import fd_model
from conftest import fmu_fd_omegas


def exact_rayleigh(beam, x):
    """sqrt(x^T K x / x^T M x) in exact rational arithmetic from the discrete
    energies (not from the assembled K), so it carries no round-off: for the
    lowest mode it is an upper bound of omega_1 that is quadratically close."""
    w = [Fraction(float(v)) for v in beam.full(x, 0.0)]
    h2 = Fraction(beam.h) ** 2
    U = sum(
        Fraction(float(beam.strain_weights[i])) * ((w[i + 2] - 2 * w[i + 1] + w[i]) / h2) ** 2
        for i in range(beam.intervals + 1)
    )
    Md = beam.M.toarray()
    T = sum(Fraction(float(Md[i, j])) * Fraction(float(x[i])) * Fraction(float(x[j])) for i, j in zip(*np.nonzero(Md)))
    return float(np.sqrt(float(U / T)))


def test_constants_lie_in_the_kernel_and_k_is_symmetric():
    b = fd_model.assemble()
    assert b.ndof == 301
    assert abs(b.K - b.K.T).max() == 0.0
    # A rigid translation stores no strain energy: K 1 + k = 0 up to round-off of |K| 1.
    scale = abs(b.K) @ np.ones(b.ndof)
    assert np.max(np.abs(b.K @ np.ones(b.ndof) + b.k) / scale) < 1e-14


def test_lowest_frequencies_match_the_exact_rayleigh_quotient():
    b = fd_model.assemble()
    omega = b.frequencies(3)
    _, vecs = spla.eigsh(b.K, 3, M=b.M, sigma=0, which="LM")
    order = np.argsort([exact_rayleigh(b, vecs[:, i]) for i in range(3)])
    for n in range(3):
        rq = exact_rayleigh(b, vecs[:, order[n]])
        print(f"mode {n + 1}: svd {omega[n]:.15e}, exact Rayleigh quotient {rq:.15e}, rel {omega[n] / rq - 1:.1e}")
        assert abs(omega[n] / rq - 1) < 1e-10


def test_cart_input_interpolates_the_planner_to_round_off():
    coarse = cart_input.CartInput(cart_input.plan_csv(1e-3))
    fine = cart_input.plan_csv(1e-4)
    err_f = max(abs(coarse.f(t) - f) for t, f in zip(fine["t"], fine["f"]))
    err_df = max(abs(coarse.df(t) - d) for t, d in zip(fine["t"], fine["df"]))
    print(f"quintic Hermite at dt = 1 ms vs planner samples at 0.1 ms: |f| {err_f:.1e} m, |f'| {err_df:.1e} m/s")
    assert err_f < 1e-14 and err_df < 1e-11


# Coarse grids: K is well enough conditioned (cond ~ N^4) for both solvers to
# reach round-off, so agreement here shows the matrices are the same.
@pytest.mark.parametrize("intervals", [25, 50, 100])
def test_python_and_rust_fd_models_agree_on_coarse_grids(fmu, intervals):
    rust = fmu_fd_omegas(fmu, intervals)
    py = fd_model.assemble(intervals=intervals).frequencies(5)
    rel = np.abs(rust / py - 1)
    print(f"{intervals} intervals: rel diff modes 1-5 {np.array2string(rel, precision=1)}")
    assert np.all(rel < 1e-10)


def test_python_and_rust_fd_models_at_the_paper_grid(fmu):
    """At 300 intervals cond(K) ~ 1e10: the Rust fd eigen-solve (Cholesky of K)
    carries eps * cond relative error in omega_1 (its value lies above the exact
    Rayleigh-quotient upper bound), the factored SVD here does not. The bound
    says how far the Rust value may be off; modes 2-5 agree more closely."""
    rust = fmu_fd_omegas(fmu, 0)
    b = fd_model.assemble()
    py = b.frequencies(5)
    rel = np.abs(rust / py - 1)
    print(f"paper grid 1/600: rel diff modes 1-5 {np.array2string(rel, precision=1)}")
    assert rel[0] < 2e-7 and np.all(rel[1:] < 2e-8)
