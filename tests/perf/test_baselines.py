"""The baselines against independent results (not part of `make test`: about a minute).

    CARGO_TARGET_DIR=target python -m pytest -q -s tests/perf/test_baselines.py

Reference: `baselines.modal_reference`, the Python fd model solved exactly in
time (modes from the factored SVD eigen-solution, Duhamel integrals by Gauss
quadrature of the planner's f''), an algorithm shared with neither the Rust
plant (Cholesky-of-K eigen-solve, propagators) nor Newmark.
"""

import numpy as np
import pytest

import baselines
import cart_input
import side_by_side
from conftest import fmu_fd_omegas


@pytest.fixture(scope="module")
def beam():
    return baselines.paper_beam()


@pytest.fixture(scope="module")
def csv():
    return cart_input.plan_csv(1e-4)


def test_modal_reference_is_converged_in_modes_and_quadrature(beam, csv):
    mid40 = baselines.modal_reference(beam, csv, modes=40, T=1.0)
    mid80 = baselines.modal_reference(beam, csv, modes=80, T=1.0)
    end10 = baselines.modal_reference(beam, csv, modes=10)
    end40 = baselines.modal_reference(beam, csv, modes=40)
    end40_g16 = baselines.modal_reference(beam, cart_input.plan_csv(5e-5), modes=40, gauss=16)
    d_mid = np.max(np.abs(mid40["q"] - mid80["q"]))
    d_modes = abs(end10["w_h2"] / end40["w_h2"] - 1)
    d_quad = abs(end40_g16["w_h2"] / end40["w_h2"] - 1)
    print(f"t = 1: 40 vs 80 modes {d_mid:.1e} m; t = 3 residual ||w||_H2 = {end40['w_h2']:.6e}, "
          f"||w_t||_L2 = {end40['wt_l2']:.6e}: 10 vs 40 modes {d_modes:.1e}, quadrature 1e-4/10 pts vs 5e-5/16 pts {d_quad:.1e} rel")
    assert d_mid < 1e-10 and d_modes < 1e-6 and d_quad < 1e-4


def test_rust_fd_plant_is_the_same_model(fmu, beam, csv):
    """The Rust fd plant's Example 1 residual equals the independent exact-in-time reference.
    (Before the Rust fd eigen-solution factored B by QR it was 4.5 % low, entirely because of
    its round-off in omega_1: scaling the reference's omega_1..5 to the Rust values reproduced
    it; that check stays, with the scale now within 1e-11 of 1.)"""
    rust = side_by_side.native("--fd", "300", "--modes", "301", reps=1)
    omega_py = beam.frequencies(5)
    scale = np.ones(40)
    scale[:5] = fmu_fd_omegas(fmu, 0) / omega_py
    ref = baselines.modal_reference(beam, csv)
    shifted = baselines.modal_reference(beam, csv, omega_scale=scale)
    print(f"||w(.,3)||_H2: reference {ref['w_h2']:.6e}, with the Rust omegas {shifted['w_h2']:.6e}, "
          f"Rust fd plant {rust['w_h2']:.6e}; ||w_t||_L2: {ref['wt_l2']:.6e}, {shifted['wt_l2']:.6e}, {rust['wt_l2']:.6e}")
    assert abs(shifted["w_h2"] / rust["w_h2"] - 1) < 1e-5
    assert abs(shifted["wt_l2"] / rust["wt_l2"] - 1) < 1e-4
    assert abs(ref["w_h2"] / rust["w_h2"] - 1) < 1e-4
    assert abs(ref["wt_l2"] / rust["wt_l2"] - 1) < 1e-4


def test_newmark_matches_the_reference_mid_move(beam):
    """At t = 1 (deflection relative to the cart 5.8e-3 m) Newmark's whole state
    is within a few nm of the reference; its Example 1 residual at t = 3 is not
    converged in dt (period errors (omega dt)^2 / 12 of the low modes shift the
    residual, which is a 1e-4 cancellation), so only its size is checked."""
    ref_csv = cart_input.plan_csv(1e-4, to=1.0)
    ref = baselines.modal_reference(beam, ref_csv, modes=80, T=1.0)
    for dt in (2e-4, 1e-4):
        c = cart_input.plan_csv(dt, to=1.0)
        r = baselines.newmark(beam, c["t"], c["f"], c["y1"], T=1.0)
        err = np.max(np.abs(r.extra["q"] - ref["q"]))
        print(f"dt {dt:g}: max |q_Newmark - q_ref| at t = 1: {err:.2e} m")
        assert err < 5e-9
    full = cart_input.plan_csv(1e-4)
    r = baselines.newmark(beam, full["t"], full["f"], full["y1"])
    end = baselines.modal_reference(beam, full)
    print(f"t = 3: Newmark ||w||_H2 {r.w_h2:.3e} vs reference {end['w_h2']:.3e}; tip error {r.tip_error:.3e} m")
    assert 0.5 < r.w_h2 / end["w_h2"] < 2 and 3e-7 < r.tip_error < 8e-7


def test_stiff_route_keeps_the_beam_at_rest_before_the_move(beam):
    """Absolute coordinates started at rest at 0.3 m: over what BDF reaches in a
    5 s cap (the plan does not move before about 0.1 s) the tip stays at 0.3 m."""
    cart = cart_input.CartInput(cart_input.plan_csv(1e-3))
    st = baselines.stiff(beam, cart, cap=5.0, y1=lambda t: 0.3)
    print(f"BDF reached t = {st.t_reached:.3e} s in 5 s, max |tip - 0.3| = {st.tip_error:.1e} m")
    assert 0 < st.t_reached < 0.1 and st.tip_error < 1e-9
