"""The examples (issue 5) re-run in reduced form (--quick): their key numbers are checked
against the paper's bounds and against independent figures, so the documented results
(docs/RESULTS.md) cannot drift silently.

Independent figures used here:
* ||f^5 - f^3||, ||f^10 - f^5|| of Examples 1-2: the planner's high-precision values
  (about 1.1e-9 / 1e-16 and 8.6e-9 / 7e-16), computed in the planner's tests from the
  planner directly by 20-point Gauss-Legendre, not through the FMU.
* the paper's bounds (Figures 2-7 captions, Fig. 8's 3 mm experiment-vs-simulation error).
* eigenfrequencies: a scipy shooting oracle in examples/eigenfrequencies.py.
"""

import os
import pathlib
import sys

import numpy as np
import pytest

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"
sys.path.insert(0, str(EXAMPLES))

PAPER_FIGURE_BYTES = 300_000  # figures committed to docs/figures must stay below this


@pytest.fixture(scope="module")
def examples(beam_fmu, tmp_path_factory):
    """The example modules, pointed at the session's FMU and writing into a temporary out/."""
    os.environ["MCB_FMU"] = str(beam_fmu)
    import beamfmu

    beamfmu.OUT = tmp_path_factory.mktemp("out")
    import approximate_controllability
    import drive_table
    import eigenfrequencies
    import paper

    return {
        "paper": paper,
        "controllability": approximate_controllability,
        "drive_table": drive_table,
        "eigenfrequencies": eigenfrequencies,
    }


@pytest.fixture(scope="module")
def example1(examples):
    return examples["paper"].run(1, ["--quick"])


@pytest.fixture(scope="module")
def example2(examples):
    return examples["paper"].run(2, ["--quick"])


# (example, independent ||f^5 - f^3||, bounds of ||f^10 - f^5|| at rounding level)
INDEPENDENT = {1: (1.1e-9, (3e-17, 3e-16)), 2: (8.6e-9, (2e-16, 2e-15))}


@pytest.mark.parametrize("n", [1, 2])
def test_series_convergence_in_n(n, example1, example2):
    r = {1: example1, 2: example2}[n]
    f53, (lo, hi) = INDEPENDENT[n]
    assert r["f53"] < r["paper"]["f53"] and r["f105"] < r["paper"]["f105"]
    assert r["f53"] == pytest.approx(f53, rel=0.1)
    assert lo < r["f105"] < hi
    # The quadrature is converged: halving the panels changes ||f^5 - f^3|| by < 1e-6.
    assert r["f53_half_panels"] == pytest.approx(r["f53"], rel=1e-6)


@pytest.mark.parametrize("n", [1, 2])
def test_residual_far_below_the_papers(n, example1, example2):
    r = {1: example1, 2: example2}[n]
    p = r["paper"]
    # The paper's fd simulation reaches 4.1e-3 / 8.1e-4 (Ex. 1) and 2.3e-2 / 1.6e-2 (Ex. 2);
    # the exact modal plant with the fem modes ends at rest to rounding.
    assert r["w_h2_bound"] < 1e-8 * p["w_h2"]
    assert r["wt_l2_bound"] < 1e-8 * p["wt_l2"]
    assert r["energy_at_T"] < 1e-20
    assert r["energy_max"] > 1e-3  # it did vibrate during the move
    assert r["tip_vs_plan_max"] < 1e-12
    assert r["shape_sup_at_T"] < 1e-12 and r["cart_at_T"] == 0.0


def test_example1_moves_from_03_to_rest_at_0(example1):
    assert example1["tip_at_0"] == pytest.approx(0.3, abs=1e-12)
    assert example1["shape_sup_at_T"] < 1e-12


def test_central_difference_velocity_matches_tip_velocity(example1, example2):
    # w_t surfaces come from central differences of shape.w* (2 ms in --quick): checked at x = 0.
    for r in (example1, example2):
        assert r["wt_fd_error_at_tip"] < 1e-4 * r["tip_velocity_max"]


def test_fd_residual_below_the_papers_but_above_fem(examples, example1):
    fd = examples["paper"].run(1, ["--quick", "--fd"])
    assert fd["w_h2_bound"] < 0.1 * fd["paper"]["w_h2"]
    assert fd["wt_l2_bound"] < 0.1 * fd["paper"]["wt_l2"]
    # The planner inverts the exact model, so the fd model's 1e-6 frequency error leaves
    # a residual vibration far above the fem one.
    assert fd["energy_at_T"] > 1e6 * example1["energy_at_T"]
    assert fd["f53"] == pytest.approx(example1["f53"], rel=1e-12)


def test_figures_are_written_and_small(example1):
    assert len(example1["figures"]) == 4
    for f in example1["figures"]:
        size = pathlib.Path(f).stat().st_size
        assert 10_000 < size < PAPER_FIGURE_BYTES, (f, size)


def test_approximate_controllability(examples):
    r = examples["controllability"].run(["--quick"])
    # Before the move: free first-mode vibration with the cart at rest, energy constant.
    assert r["cart_excursion_before"] < 1e-12
    assert r["energy_before_max"] == pytest.approx(r["energy_before_min"], rel=1e-9)
    assert r["tip_amplitude_before"] > 5e-3
    # After: at rest at the new position.
    assert r["energy_after_max"] < 1e-20 * r["energy_before_max"]
    assert r["tip_after_max_dev"] < 1e-12


def test_drive_table(examples):
    r = examples["drive_table"].run(["--quick"])
    assert r["periods"] == 150
    assert r["total_pulses"] == -30000  # 0.3 m at 1e5 pulses per metre
    assert r["cart_vs_table_max"] < 1e-12
    # Staircase vs smooth input: far below the paper's 3 mm experiment-vs-simulation error,
    # but the velocity steps leave a residual vibration the smooth input does not.
    assert r["tip_vs_smooth_max"] < 0.1 * r["paper_fig8_max_error"]
    assert r["energy_after_smooth"] < 1e-20
    assert r["energy_after_pulses"] > 1e6 * r["energy_after_smooth"]
    assert r["residual_tip_pulses"] < 1e-4


def test_eigenfrequencies_against_shooting(examples):
    r = examples["eigenfrequencies"].run()
    assert np.all(r["rel"]["fem (default)"] < 1e-10)
    paper_fd = r["rel"]["fd h = 1/600"]
    assert np.all(paper_fd < 1e-3) and np.all(paper_fd > 1e-7)
    # Second-order convergence of fd from h = 1/300 to 1/600 (modes 2-5).
    ratio = r["rel"]["fd h = 1/300"][1:] / paper_fd[1:]
    assert np.all((ratio > 3.5) & (ratio < 4.5)), ratio
