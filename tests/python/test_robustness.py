"""examples/robustness.py, quick grid: every ff.method on plants around the planner's model
(tip mass 0.36, 0.4, 0.44 kg against 0.4 kg), serially."""

import math
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "examples"))
import robustness  # noqa: E402


@pytest.fixture(scope="module")
def results(beam_fmu, tmp_path_factory):
    runs = robustness.grid(quick=True)
    out, failures = robustness.run_sweep(
        runs, tmp_path_factory.mktemp("rob") / "robustness.csv", beam_fmu, 1e-2, 1.0, 1e-3,
        serial=True, progress=False)
    assert not failures
    return {(r["ff.method"], r["beam.tipMass"]): res for r, res in zip(runs, out)}


def test_each_method_against_the_mismatch(results):
    for (method, mass), res in sorted(results.items()):
        print(f"{method:>8} {mass:.2f} kg: {res['residualEnergy']:.3e} J, move {res['moveDuration']:.4f} s")
    # Matched: the flatness move ends at rest; the shapers leave what their design misses.
    assert results[("flatness", 0.4)]["residualEnergy"] <= 1e-20
    for m in (0.36, 0.44):
        flat, rigid = results[("flatness", m)], results[("rigid", m)]
        zv, zvd = results[("zv", m)], results[("zvd", m)]
        assert flat["residualEnergy"] > 1e-8  # the mismatch reaches the plant
        assert zvd["residualEnergy"] <= 1e-2 * rigid["residualEnergy"]
        assert zv["residualEnergy"] < rigid["residualEnergy"]
    # ZV's length is half the damped period of the planner model's mode 1 (undamped here).
    res = results[("zv", 0.44)]
    assert abs(res["moveDuration"] - 3.0 - math.pi / res["plannerOmega1"]) <= 1e-9
    assert results[("zv", 0.44)]["omega1"] < results[("zv", 0.44)]["plannerOmega1"]


# Residual amplitude of the classic undamped shapers relative to the unshaped input, against the
# frequency ratio r = plant / design (closed forms of the shapers' impulse sequences): ZV's
# V-shaped notch |cos(pi r / 2)|, ZVD's flat-bottomed cos^2(pi r / 2) (zero slope at r = 1),
# EI's |(1 - V) / 2 + (1 + V) / 2 cos(pi r)| with V = 5 %: at 5 % at r = 1, below it over a band
# with zeros on both sides.
def shaper_sensitivity(method, r, v_tol=0.05):
    if method == "zv":
        return abs(math.cos(math.pi * r / 2))
    if method == "zvd":
        return math.cos(math.pi * r / 2) ** 2
    return abs((1 - v_tol) / 2 + (1 + v_tol) / 2 * math.cos(math.pi * r))


def test_sensitivity_curves_have_their_textbook_shapes(beam_fmu):
    """The plant's EI scaled against a fixed planner model (mode 1 off by -23 % .. +20 %), no
    damping: each shaper's residual amplitude relative to the rigid move's at the same plant
    (sqrt of the energy ratio: the slow rigid step excites only mode 1) equals its closed form;
    the flatness curve beside them."""
    scales = [0.6, 0.8, 0.9, 0.97, 1.0, 1.03, 1.1, 1.25, 1.44]
    res = {}
    for method in ("rigid", "zv", "zvd", "ei", "flatness"):
        for s in scales:
            run = {"ff.method": method, "beam.tipMass": 0.4, "beam.EI": f"{s!r}*{robustness.EI}",
                   "beam.damping": 0.0, "plannerModel.sameAsBeam": False}
            res[(method, s)] = robustness.run_robust(run, beam_fmu, 1e-2, 1.0, 1e-3)
    worst = {m: 0.0 for m in ("zv", "zvd", "ei")}
    for s in scales:
        r = res[("zv", s)]["omega1"] / res[("zv", s)]["plannerOmega1"]
        rigid = res[("rigid", s)]["residualEnergy"]
        line = f"EI x {s:4.2f}, omega1 ratio {r:.4f}:"
        for method in ("zv", "zvd", "ei", "flatness"):
            v = math.sqrt(res[(method, s)]["residualEnergy"] / rigid)
            line += f" {method} {v:.4e}"
            if method in worst:
                th = shaper_sensitivity(method, r)
                line += f" (closed form {th:.4e})"
                worst[method] = max(worst[method], abs(v - th))
                assert abs(v - th) <= 1e-6 + 1e-3 * th, (method, s, v, th)
        print(line)
    print("largest |measured - closed form|:", worst)
    ratio = {s: res[("zv", s)]["omega1"] / res[("zv", s)]["plannerOmega1"] for s in scales}
    amp = {(m, s): math.sqrt(res[(m, s)]["residualEnergy"] / res[("rigid", s)]["residualEnergy"])
           for m in ("zv", "zvd", "ei") for s in scales}
    # ZV's notch is a V: linear in |r - 1| on both sides; ZVD's has zero slope (quadratic).
    for s in (0.97, 1.03):
        assert amp[("zv", s)] / abs(ratio[s] - 1) == pytest.approx(math.pi / 2, rel=1e-2)
        assert amp[("zvd", s)] / (ratio[s] - 1) ** 2 == pytest.approx((math.pi / 2) ** 2, rel=1e-2)
    # EI: at its 5 % design level at r = 1 and at or below it over -15 % .. +15 %, where ZV is
    # already above it.
    assert amp[("ei", 1.0)] == pytest.approx(0.05, rel=1e-6)
    assert all(amp[("ei", s)] <= 0.05 * (1 + 1e-3) for s in scales if 0.85 <= ratio[s] <= 1.15)
    assert amp[("ei", 1.1)] < 0.05 and amp[("zv", 1.1)] > 0.05  # the band EI widens
