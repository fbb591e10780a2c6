"""The paper's experiment (Sec. 6.2) in simulation: the pulse table of `beam-plan --pulses` for a
20 ms drive period, fed to MovingCantileverBeam.fmu as an external cart drive
(planner.drivesCart = false), compared with the smooth planned input f^10 (paper Example 1).

What the staircase of pulses means for the cart (our interpretation): over each period
[t_k, t_k + P] the servo receives n_k pulses and moves the cart by n_k / resolution at a
uniform pulse rate, so the cart velocity is constant within a period, v_k = n_k / (resolution P),
and the position is piecewise linear through the table's commanded positions. The velocity
steps v_k - v_(k-1) at the period boundaries are acceleration impulses; a drive cannot change
its velocity instantly, so each step is spread over a short ramp of constant acceleration,
centred on the boundary (--ramp, 1 ms by default), so that the cart is back on the
piecewise-linear path through the commanded positions at the end of every ramp (at the boundary
itself it is ramp * (v_k - v_(k-1)) / 8 off it). The FMU is stepped on a grid of half the
ramp width, with cart.position, cart.velocity and cart.acceleration set at every
communication point (piecewise-constant acceleration: exact within each step).

    python examples/drive_table.py [--period 0.02] [--resolution 100000] [--ramp 1] [--quick]
"""

import argparse
import csv
import io
import os
import pathlib
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import beamfmu  # noqa: E402

OUTPUTS = ["tip.position", "beam.vibrationEnergy", "drive.position", "drive.velocity", "ff.position"]
T_MOVE = 3.0
T_STOP = 4.0


def beam_plan(args):
    """stdout of the `beam-plan` CLI (the built binary if present, else through cargo)."""
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", beamfmu.ROOT / "target"))
    candidates = [os.environ.get("BEAM_PLAN"), target / "release" / "beam-plan", beamfmu.ROOT / "target" / "release" / "beam-plan"]
    for c in candidates:
        if c and pathlib.Path(c).exists():
            cmd = [str(c)]
            break
    else:
        cmd = ["cargo", "run", "-q", "-p", "planner", "--release", "--bin", "beam-plan", "--"]
    done = subprocess.run(cmd + args, cwd=beamfmu.ROOT, check=True, capture_output=True, text=True)
    return done.stdout, done.stderr.strip(), " ".join(["beam-plan"] + args)


def pulse_table(period, resolution):
    out, err, cmd = beam_plan(["--pulses", "--period", repr(period), "--resolution", repr(resolution)])
    rows = list(csv.DictReader(io.StringIO(out)))
    table = {k: np.array([float(r[k]) for r in rows]) for k in ("t_start", "t_end", "pulses", "commanded", "planned")}
    return table, err, cmd


def staircase_acceleration(table, resolution, ramp, h, n):
    """Piecewise-constant cart acceleration on the steps [j h, (j+1) h], j < n."""
    period = table["t_end"][0] - table["t_start"][0]
    v = table["pulses"] / resolution / period
    dv = np.diff(np.concatenate([[0.0], v, [0.0]]))  # velocity steps at t_start[0], ..., t_end[-1]
    edges = np.concatenate([table["t_start"], table["t_end"][-1:]])
    mid = (np.arange(n) + 0.5) * h
    a = np.zeros(n)
    for t_k, d in zip(edges, dv):
        if d != 0.0:
            a[np.abs(mid - t_k) < ramp / 2] += d / ramp
    return a


def run_drive(accel, h, start_position, label):
    """The FMU driven through its cart.* inputs by the piecewise-constant acceleration."""
    beam = beamfmu.Beam({"planner.drivesCart": False, "cart.position": start_position})
    vrs = [beam.vr(n) for n in OUTPUTS]
    inputs = [beam.vr(n) for n in ("cart.position", "cart.velocity", "cart.acceleration")]
    out = np.empty((len(accel) + 1, len(OUTPUTS)))
    out[0] = beam.slave.getReal(vrs)
    x, v = start_position, 0.0
    progress = beamfmu.Progress(label, len(accel))
    for j, a in enumerate(accel):
        beam.slave.setReal(inputs, [x, v, a])
        beam.step(h)
        x, v = x + h * (v + 0.5 * h * a), v + h * a
        out[j + 1] = beam.slave.getReal(vrs)
        if j % 200 == 0 or j == len(accel) - 1:
            progress(j + 1)
    beam.free()
    return out


def run(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--period", type=float, default=0.02, help="drive period, s [0.02]")
    p.add_argument("--resolution", type=float, default=1e5, help="pulses per metre [100000]")
    p.add_argument("--ramp", type=float, default=1.0, help="duration of each velocity step, ms [1]")
    p.add_argument("--quick", action="store_true", help="2 ms ramps on a 1 ms grid (for the tests)")
    a = p.parse_args(argv)
    ramp = (2.0 if a.quick else a.ramp) * 1e-3
    h = ramp / 2

    table, summary, cmd = pulse_table(a.period, a.resolution)
    print(f"{cmd}: {len(table['pulses'])} periods; {summary}")
    n = int(round(T_STOP / h))
    t = np.arange(n + 1) * h
    accel = staircase_acceleration(table, a.resolution, ramp, h, n)
    start = table["commanded"][0] - table["pulses"][0] / a.resolution
    stair = run_drive(accel, h, start, f"pulse-driven run, {n} steps of {h * 1e3:g} ms")
    smooth = beamfmu.simulate({}, t, OUTPUTS, label=f"smooth run, {n} steps")
    col_s = {k: stair[:, i] for i, k in enumerate(OUTPUTS)}
    col_p = {k: smooth[:, i] for i, k in enumerate(OUTPUTS)}

    # After each ramp the pulse-driven cart is on the line through the commanded positions.
    period = table["t_end"][0] - table["t_start"][0]
    v_next = np.concatenate([table["pulses"][1:], [0.0]]) / a.resolution / period
    idx = np.rint((table["t_end"] + ramp / 2) / h).astype(int)
    cart_vs_table = float(np.max(np.abs(col_s["drive.position"][idx] - (table["commanded"] + v_next * ramp / 2))))
    after = t >= T_MOVE - 1e-12
    final = table["commanded"][-1]
    r = {
        "periods": int(len(table["pulses"])),
        "total_pulses": int(table["pulses"].sum()),
        "cart_vs_table_max": cart_vs_table,
        "cart_vs_smooth_max": float(np.max(np.abs(col_s["drive.position"] - col_p["drive.position"]))),
        "tip_vs_smooth_max": float(np.max(np.abs(col_s["tip.position"] - col_p["tip.position"]))),
        "residual_tip_pulses": float(np.max(np.abs(col_s["tip.position"][after] - final))),
        "residual_tip_smooth": float(np.max(np.abs(col_p["tip.position"][after]))),
        "energy_after_pulses": float(np.max(col_s["beam.vibrationEnergy"][after])),
        "energy_after_smooth": float(np.max(col_p["beam.vibrationEnergy"][after])),
        "paper_fig8_max_error": 3e-3,
    }

    fig, ax = plt.subplots(4, 1, figsize=(7, 10), sharex=True)
    ax[0].plot(t, col_p["drive.position"], color="C0", lw=2.5, label="smooth $f^{10}$ (planner drives the cart)")
    ax[0].plot(t, col_s["drive.position"], color="C3", lw=1, label="pulse-driven cart (drive.position)")
    ax[0].plot(table["t_end"], table["commanded"], "k.", ms=2.5, label=f"commanded positions, {a.period * 1e3:g} ms periods")
    ax[0].set_ylabel("cart position (m)")
    ax[0].set_title(f"Drive table (paper Sec. 6.2): {cmd}\nconstant velocity per period, {ramp * 1e3:g} ms velocity ramps", fontsize=9)
    ax[0].legend(fontsize=8)
    ax[1].plot(t, col_p["tip.position"], color="C0", lw=2.5, label="tip, smooth input")
    ax[1].plot(t, col_s["tip.position"], color="C3", lw=1, ls="--", label="tip, pulse-driven cart")
    ax[1].set_ylabel("tip position (m)")
    ax[1].legend(fontsize=8)
    ax[2].plot(t, 1e3 * (col_s["tip.position"] - col_p["tip.position"]), color="k", lw=0.8)
    ax[2].set_ylabel("tip: pulses - smooth (mm)")
    ax[2].set_title(f"max {r['tip_vs_smooth_max'] * 1e3:.3f} mm (paper Fig. 8, experiment vs simulation: about 3 mm)", fontsize=9)
    ax[3].semilogy(t, np.maximum(col_p["beam.vibrationEnergy"], 1e-40), color="C0", lw=2, label="smooth input")
    ax[3].semilogy(t, np.maximum(col_s["beam.vibrationEnergy"], 1e-40), color="C3", lw=1, label="pulse-driven cart")
    ax[3].set_ylim(1e-34, 1.0)
    ax[3].set_ylabel("vibration energy (J)")
    ax[3].set_xlabel("t (s)")
    ax[3].set_title(f"residual after 3 s: {r['energy_after_pulses']:.1e} J (pulses) vs {r['energy_after_smooth']:.1e} J (smooth)", fontsize=9)
    ax[3].legend(fontsize=8)
    for x in ax:
        x.grid(alpha=0.3)
    fig.tight_layout()
    path = beamfmu.savefig(fig, "drive_table.png")
    plt.close(fig)
    r["figure"] = str(path)

    print(f"pulse-driven cart vs the line through the commanded positions (after each ramp): max {cart_vs_table:.2e} m")
    print(f"pulse-driven cart vs smooth f^10: max {r['cart_vs_smooth_max']:.3e} m; tip: max {r['tip_vs_smooth_max']:.3e} m (paper Fig. 8: about 3e-3 m, experiment vs simulation)")
    print(f"residual vibration after {T_MOVE:g} s (t in [{T_MOVE:g}, {T_STOP:g}] s):")
    print(f"  {'input':12s} {'max |tip - rest| (m)':>22s} {'max energy (J)':>16s}")
    print(f"  {'pulses':12s} {r['residual_tip_pulses']:22.3e} {r['energy_after_pulses']:16.3e}")
    print(f"  {'smooth f^10':12s} {r['residual_tip_smooth']:22.3e} {r['energy_after_smooth']:16.3e}")
    print(f"figure: {path}")
    return r


if __name__ == "__main__":
    run()
