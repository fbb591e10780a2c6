"""Paper Example 1 side by side (issue 3, last bullet; issue 7, performance report).

    CARGO_TARGET_DIR=target python tests/perf/side_by_side.py [--cap 120] [--reps 21] [--json out.json]

Rows, each with wall time and the residual at t = 3 (the exact answer is zero):
  plant (native)    the Rust plant, default fem, 3 s at 1 ms steps driven by the planner
                    (fmu-src/beam/examples/example1_timing.rs; planner evaluations included)
  plant fd 1/600    the same plant on the paper's fd model with all 301 modes (exact in time)
  Newmark           average acceleration + sparse LU, dt = 1e-4, fd 1/600 (baselines.py)
  BDF               SciPy's stiff BDF, sparse Jacobian, fd 1/600, under a wall-time cap
  reference         the fd 1/600 model solved exactly in time (baselines.modal_reference)
and the FMU through fmpy: simulate_fmu of the default experiment (0..4 s, 1 ms), and
the time spent inside fmi2DoStep measured by a ctypes loop, the rest being Python.
Needs the beam-plan binary, the example binary and the packaged FMU; builds the
first two with cargo (`cargo run -p packaging --release` for the FMU).
"""

import argparse
import json
import pathlib
import statistics
import subprocess
import sys

import numpy as np
from scipy.interpolate import CubicHermiteSpline

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import baselines  # noqa: E402
import cart_input  # noqa: E402
import fmu_timing  # noqa: E402

EXAMPLE = cart_input.TARGET / "release" / "examples" / "example1_timing"


def native(*args, reps=21):
    cart_input.ensure_binary(EXAMPLE, ["-p", "beam", "--example", "example1_timing"])
    out = subprocess.run([str(EXAMPLE), "--reps", str(reps), *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cap", type=float, default=120.0, help="wall-time cap of the stiff solver, s")
    ap.add_argument("--method", default="BDF", choices=["BDF", "Radau"])
    ap.add_argument("--form", default="absolute", choices=["absolute", "relative"], help="coordinates of the stiff run")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-10)
    ap.add_argument("--reps", type=int, default=21, help="repetitions of the native run")
    ap.add_argument("--newmark-reps", type=int, default=5)
    ap.add_argument("--fmpy-reps", type=int, default=3)
    ap.add_argument("--json", type=pathlib.Path, help="also write all figures here")
    a = ap.parse_args()

    beam = baselines.paper_beam()
    csv = cart_input.plan_csv(1e-4, to=4.0)
    coarse = cart_input.plan_csv(1e-3)
    cart = cart_input.CartInput(coarse)
    y1 = CubicHermiteSpline(coarse["t"], coarse["y1"], np.gradient(coarse["y1"], coarse["t"], edge_order=2))

    plant = native(reps=a.reps)
    plant_fd = native("--fd", "300", "--modes", "301", reps=max(3, a.reps // 4))
    nm_runs = [baselines.newmark(beam, csv["t"], csv["f"], csv["y1"]) for _ in range(a.newmark_reps)]
    nm = nm_runs[0]
    nm_wall = statistics.median(r.wall for r in nm_runs)
    nm_setup = statistics.median(r.setup for r in nm_runs)
    nm_min = min(r.wall for r in nm_runs)
    ref = baselines.modal_reference(beam, csv)
    print(f"running {a.method} under a {a.cap:g} s cap ...", file=sys.stderr)
    st = baselines.stiff(beam, cart, method=a.method, rtol=a.rtol, atol=a.atol, cap=a.cap, y1=lambda t: float(y1(t)), form=a.form)
    fm = fmu_timing.measure(reps=a.fmpy_reps)

    rows = [
        ("plant, default fem (native)", plant["run_s"], plant["w_h2"], plant["wt_l2"], plant["tip_error"], 3.0),
        ("plant, fd 1/600, 301 modes (native)", plant_fd["run_s"], plant_fd["w_h2"], plant_fd["wt_l2"], plant_fd["tip_error"], 3.0),
        ("reference: fd 1/600 exact in time (Python modal, 40 modes)", float("nan"), ref["w_h2"], ref["wt_l2"], float("nan"), 3.0),
        (nm.name, nm_wall, nm.w_h2, nm.wt_l2, nm.tip_error, 3.0),
        (st.name, st.wall, st.w_h2, st.wt_l2, st.tip_error, st.t_reached),
    ]
    print("\nPaper Example 1 (f^10, T = 3 s), residual at t = 3\n")
    print("| run | wall s | reached t s | ||w||_H2 | ||w_t||_L2 | max |tip - y1| m |")
    print("|---|---|---|---|---|---|")
    for name, wall, h2, l2, tip, reached in rows:
        print(f"| {name} | {wall:.3g} | {reached:.4g} | {h2:.2e} | {l2:.2e} | {tip:.2e} |")
    ratio_time = nm_wall / plant["run_s"]
    ratio_min = nm_min / plant["run_min_s"]
    ratio_total = (nm_wall + nm_setup) / (plant["run_s"] + plant["plant_build_s"] + plant["planner_build_s"])
    ratio_h2 = nm.w_h2 / plant["w_h2"]
    ratio_l2 = nm.wt_l2 / plant["wt_l2"]
    ratio_tip = nm.tip_error / plant["tip_error"]
    print(f"\nNewmark / plant: time {ratio_time:.0f}x median/median, {ratio_min:.0f}x min/min (target >= 50x), "
          f"with set-up (Newmark LU; planner + plant build) {ratio_total:.0f}x")
    print(f"residual ratios: ||w||_H2 {ratio_h2:.1e}, ||w_t||_L2 {ratio_l2:.1e}, tip {ratio_tip:.1e} (target >= 1e5)")
    print(f"plant: planner build {plant['planner_build_s'] * 1e3:.2f} ms, plant build {plant['plant_build_s'] * 1e3:.2f} ms, "
          f"run median {plant['run_s'] * 1e3:.2f} ms (min {plant['run_min_s'] * 1e3:.2f} ms) over {plant['reps']} reps")
    print(f"Newmark: LU {nm_setup * 1e3:.2f} ms, 30000 steps median {nm_wall:.3f} s (min {nm_min:.3f} s) over {a.newmark_reps}; "
          f"tip after the move (3..4 s) max {nm.tip_after:.2e} m")
    if st.finished:
        print(f"{a.method}: finished in {st.wall:.1f} s, {st.steps} steps")
    else:
        rate = st.t_reached / st.wall
        print(f"{a.method}: stopped by the {a.cap:g} s cap at t = {st.t_reached:.4g} s after {st.steps} steps "
              f"(last step {st.extra.get('last_step', float('nan')):.2e} s; {st.extra['nfev']} f-evaluations, "
              f"{st.extra['nlu']} LU factorizations); simulated-time rate {rate:.2e} s/s")
    for label in ("fmpy_default", "step_1ms"):
        m = fm[label]
        print(f"\nFMU through fmpy, default experiment 0..4 s, communication step {m['communication_step_s'] * 1e3:g} ms "
              f"({m['steps']} doSteps, {m['outputs_recorded']} outputs recorded):")
        print(f"  simulate_fmu total {m['simulate_fmu_s'] * 1e3:.1f} ms (median of {a.fmpy_reps}), of which in fmi2DoStep "
              f"{m['in_dostep_s'] * 1e3:.1f} ms ({m['in_dostep_s'] / m['simulate_fmu_s']:.0%}); the rest, "
              f"{(m['simulate_fmu_s'] - m['in_dostep_s']) * 1e3:.1f} ms, is fmpy/Python and instantiation")
        print(f"  one fmi2DoStep through ctypes: median {m['dostep_median_us']:.2f} us (p99 {m['dostep_p99_us']:.2f} us); "
              f"bare ctypes loop {m['bare_loop_s'] * 1e3:.1f} ms")
    if a.json:
        a.json.parent.mkdir(parents=True, exist_ok=True)
        a.json.write_text(json.dumps(dict(
            plant=plant, plant_fd=plant_fd,
            newmark=dict({k: v for k, v in nm.__dict__.items() if k != "extra"}, wall=nm_wall, wall_min=nm_min, setup=nm_setup),
            stiff={k: (float(v) if isinstance(v, (np.floating, float)) else v) for k, v in st.__dict__.items()},
            fmpy=fm,
            fd_reference=dict(w_h2=ref["w_h2"], wt_l2=ref["wt_l2"]),
            ratios=dict(time=ratio_time, time_min=ratio_min, total=ratio_total, w_h2=ratio_h2, wt_l2=ratio_l2, tip=ratio_tip),
        ), indent=1, default=float))


if __name__ == "__main__":
    main()
