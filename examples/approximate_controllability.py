"""Approximate controllability (paper Sec. 5) through MovingCantileverBeam.fmu.

The beam starts vibrating in its first mode: the flat output before the move is
y0(t) = A cos(omega1 t), with omega1 = beam.omega1 read from a first instance. For this y0 the
planned cart input sum_l c_l y0^(2l) = A D(omega1) cos(omega1 t) vanishes (omega1 is a root
of the characteristic function D), so before the move the cart stands still and the beam swings
freely in mode 1. At t0 the planner brings it to rest at the new position yT in T seconds.
The script plots the vibration energy, the tip and the cart against time and prints the
energy before, during and after the move.

    python examples/approximate_controllability.py [--amplitude A] [--target yT] [--t0 s] [--T s] [--fd] [--quick]
"""

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import beamfmu  # noqa: E402

OUTPUTS = ["beam.vibrationEnergy", "tip.position", "ff.tipPosition", "drive.position"]


def run(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--amplitude", type=float, default=0.01, help="A in y0 = A cos(omega1 t), m [0.01]")
    p.add_argument("--target", type=float, default=0.1, help="rest position yT after the move, m [0.1]")
    p.add_argument("--t0", type=float, default=1.0, help="start of the move, s [1]")
    p.add_argument("--T", type=float, default=2.0, help="duration of the move, s [2]")
    p.add_argument("--fd", action="store_true", help="model.discretization = fd")
    p.add_argument("--quick", action="store_true", help="coarser sampling (for the tests)")
    a = p.parse_args(argv)
    disc = "fd" if a.fd else "fem"

    omega1 = float(beamfmu.omegas({"model.discretization": disc}, 1)[0])
    params = {
        "model.discretization": disc,
        "planner.y0": f"{a.amplitude!r}*cos({omega1!r}*t)",
        "planner.yT": repr(a.target),
        "planner.t0": a.t0,
        "planner.T": a.T,
    }
    dt = 5e-3 if a.quick else 1e-3
    stop = a.t0 + a.T + 1.0
    t = np.arange(int(round(stop / dt)) + 1) * dt
    print(f"beam.omega1 = {omega1:.12g} rad/s; planner.y0 = {params['planner.y0']}, planner.yT = {params['planner.yT']}")
    data = beamfmu.simulate(params, t, OUTPUTS, label="simulating")
    e, tip, ff_tip, cart = data.T

    before = t < a.t0 - 1e-12
    after = t >= a.t0 + a.T - 1e-12
    r = {
        "omega1": float(omega1),
        "energy_before_min": float(e[before].min()),
        "energy_before_max": float(e[before].max()),
        "energy_max": float(e.max()),
        "energy_after_max": float(e[after].max()),
        "cart_excursion_before": float(np.max(np.abs(cart[before] - cart[0]))),
        "tip_amplitude_before": float(np.max(np.abs(tip[before] - cart[before]))),
        "tip_after_max_dev": float(np.max(np.abs(tip[after] - a.target))),
        "tip_vs_plan_max": float(np.max(np.abs(tip - ff_tip))),
    }

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    a1.semilogy(t, np.maximum(e, 1e-40), color="k")
    for edge in (a.t0, a.t0 + a.T):
        a1.axvline(edge, color="0.6", ls="--", lw=1)
    a1.set_ylabel("vibration energy (J)")
    a1.set_ylim(1e-36, 10.0 * e.max())
    a1.set_title(
        f"Approximate controllability (paper Sec. 5, {disc}): first-mode vibration brought to rest\n"
        f"y0 = {a.amplitude:g} cos({omega1:.4f} t), move t0 = {a.t0:g} s, T = {a.T:g} s to yT = {a.target:g} m; "
        f"energy after: {r['energy_after_max']:.1e} J",
        fontsize=9,
    )
    a1.grid(alpha=0.3, which="both")
    a2.plot(t, cart, color="0.5", lw=1.5, label="cart (drive.position)")
    a2.plot(t, ff_tip, color="C0", lw=2.5, label="planned tip (ff.tipPosition)")
    a2.plot(t, tip, color="C3", ls="--", lw=1.2, label="simulated tip (tip.position)")
    a2.set_xlabel("t (s)")
    a2.set_ylabel("position (m)")
    a2.legend(fontsize=8)
    a2.grid(alpha=0.3)
    fig.tight_layout()
    path = beamfmu.savefig(fig, f"controllability_{disc}.png")
    plt.close(fig)

    print(f"free first-mode vibration before the move: energy {r['energy_before_min']:.6e} .. {r['energy_before_max']:.6e} J, "
          f"tip amplitude relative to the cart {r['tip_amplitude_before']:.3e} m, cart moved {r['cart_excursion_before']:.1e} m")
    print(f"during the move: max energy {r['energy_max']:.3e} J")
    print(f"after the move (t >= {a.t0 + a.T:g} s): max energy {r['energy_after_max']:.3e} J, "
          f"max |tip - yT| {r['tip_after_max_dev']:.3e} m; max |tip - planned tip| {r['tip_vs_plan_max']:.3e} m")
    print(f"figure: {path}")
    r["figure"] = str(path)
    return r


if __name__ == "__main__":
    run()
