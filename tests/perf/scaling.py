"""How the cost of paper Example 1 grows with elements, modes and series terms.

    CARGO_TARGET_DIR=target python tests/perf/scaling.py [--reps 7] [--png docs/perf_scaling.png]

Every point is one run of fmu-src/beam/examples/example1_timing.rs (3 s at
1 ms steps, planner-driven): the planner build, the plant
build (assembly + eigen-solution) and the run (3000 steps with one planner
evaluation each and the tip output), each the minimum over `--reps` runs
(the steadiest figure on a shared machine). Three sweeps, the others at their defaults:
  elements  Hermite cubics (degree 3), 16 modes, 25 ... 400 elements (2 DOFs each)
  modes     one element of degree 72 (71 DOFs), 4 ... 64 modes
  terms     the planner's series terms N = 1 ... 40 (N = 0 is refused: not converged), default fem
Prints markdown tables and draws the three sweeps into one PNG.
"""

import argparse
import pathlib
import sys

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import side_by_side  # noqa: E402

SWEEPS = {
    "elements": [(e, ["--elements", str(e), "--degree", "3"]) for e in (25, 50, 100, 200, 400)],
    "modes": [(m, ["--degree", "72", "--modes", str(m)]) for m in (4, 8, 16, 32, 64)],
    "terms": [(n, ["--terms", str(n)]) for n in (1, 2, 5, 10, 20, 40)],
}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--png", type=pathlib.Path, default=HERE.parents[1] / "docs" / "perf_scaling.png")
    a = ap.parse_args()

    results = {}
    for sweep, points in SWEEPS.items():
        results[sweep] = [(x, side_by_side.native(*args, reps=a.reps)) for x, args in points]
        print(f"\n{sweep}\n")
        print("| " + sweep + " | DOFs | modes | N | planner build ms | plant build ms | run ms | ||w(.,3)||_H2 | max |tip - y1| m |")
        print("|---|---|---|---|---|---|---|---|---|")
        for x, r in results[sweep]:
            print(
                f"| {x} | {r['dofs']} | {r['modes']} | {r['terms']} | {r['planner_build_min_s'] * 1e3:.2f} | "
                f"{r['plant_build_min_s'] * 1e3:.2f} | {r['run_min_s'] * 1e3:.2f} | {r['w_h2']:.1e} | {r['tip_error']:.1e} |"
            )

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    e = results["elements"]
    ax[0].loglog([r["dofs"] for _, r in e], [r["plant_build_min_s"] * 1e3 for _, r in e], "o-", label="plant build")
    ax[0].loglog([r["dofs"] for _, r in e], [r["run_min_s"] * 1e3 for _, r in e], "s-", label="3 s run")
    ax[0].set_xlabel("DOFs (Hermite cubics, 2 per element)")
    ax[0].set_title("elements (16 modes)")
    m = results["modes"]
    ax[1].loglog([x for x, _ in m], [r["run_min_s"] * 1e3 for _, r in m], "s-", label="3 s run")
    ax[1].loglog([x for x, _ in m], [r["plant_build_min_s"] * 1e3 for _, r in m], "o-", label="plant build")
    ax[1].set_xlabel("retained modes (71 DOFs)")
    ax[1].set_title("modes")
    t = results["terms"]
    ax[2].plot([x for x, _ in t], [r["planner_build_min_s"] * 1e3 for _, r in t], "^-", label="planner build")
    ax[2].plot([x for x, _ in t], [r["run_min_s"] * 1e3 for _, r in t], "s-", label="3 s run")
    ax[2].set_xlabel("series terms N")
    ax[2].set_title("series terms (default fem)")
    from matplotlib.ticker import NullFormatter, ScalarFormatter

    for axis, xs in zip(ax[:2], ([r["dofs"] for _, r in e], [x for x, _ in m])):
        axis.set_xticks(xs)
        axis.xaxis.set_major_formatter(ScalarFormatter())
        axis.xaxis.set_minor_formatter(NullFormatter())
        axis.yaxis.set_minor_formatter(NullFormatter())
    for axis in ax:
        axis.set_ylabel("wall time, ms")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend()
    fig.suptitle("Paper Example 1, 3 s at 1 ms steps: cost against model size (minimum of %d runs)" % a.reps)
    fig.tight_layout()
    a.png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.png, dpi=110)
    print(f"\nwrote {a.png}")


if __name__ == "__main__":
    main()
