"""The cart input f^10(t) of paper Example 1 from the `beam-plan` CLI.

The CLI prints t, f, f', f'', y1 (planned tip position), y2 (planned tip
rotation) on a uniform grid; between samples f is the quintic Hermite
interpolant of (f, f', f'') (scipy BPoly.from_derivatives), whose error is
O(dt^6 max|f^(6)|), about 1e-15 m at dt = 1 ms (checked in test_fd_model.py).
"""

import io
import os
import pathlib
import subprocess
import sys

import numpy as np
from scipy.interpolate import BPoly

ROOT = pathlib.Path(__file__).resolve().parents[2]
TARGET = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))


def cargo_env():
    return dict(os.environ, CARGO_TARGET_DIR=str(TARGET))


_built = set()


def ensure_binary(path, cargo_args):
    """Build `path` with `cargo build --release -q <cargo_args>` once per process (a no-op
    when it is up to date); if cargo fails but an older binary exists, use that one
    with a warning (another edit in the workspace may be half done)."""
    if path in _built:
        return path
    done = subprocess.run(["cargo", "build", "-q", "--release", *cargo_args], cwd=ROOT, env=cargo_env())
    if done.returncode != 0:
        if not path.exists():
            raise RuntimeError(f"cargo build {' '.join(cargo_args)} failed and {path} does not exist")
        print(f"warning: cargo build failed, using the existing {path}", file=sys.stderr)
    _built.add(path)
    return path


def plan_csv(dt, to=None, extra=()):
    """Run `beam-plan` (paper Example 1 by default) and return its columns as a dict of arrays."""
    exe = ensure_binary(TARGET / "release" / "beam-plan", ["-p", "planner", "--bin", "beam-plan"])
    cmd = [str(exe), "--dt", repr(dt)]
    if to is not None:
        cmd += ["--to", repr(to)]
    cmd += list(extra)
    out = subprocess.run(cmd, cwd=ROOT, env=cargo_env(), check=True, capture_output=True, text=True).stdout
    data = np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1)
    return {name: data[:, i] for i, name in enumerate(["t", "f", "df", "ddf", "y1", "y2"])}


class CartInput:
    """f(t), f'(t), f''(t) of the plan, quintic Hermite between CLI samples; constant
    continuation (the plan is at rest) outside the sampled interval."""

    def __init__(self, csv):
        self.t = csv["t"]
        self.poly = BPoly.from_derivatives(self.t, np.column_stack([csv["f"], csv["df"], csv["ddf"]]))
        self.dpoly = self.poly.derivative()
        self.ddpoly = self.poly.derivative(2)
        self.f_end = (csv["f"][0], csv["f"][-1])

    def f(self, t):
        if t <= self.t[0]:
            return self.f_end[0]
        if t >= self.t[-1]:
            return self.f_end[1]
        return float(self.poly(t))

    def df(self, t):
        if t <= self.t[0] or t >= self.t[-1]:
            return 0.0
        return float(self.dpoly(t))

    def ddf(self, t):
        if t <= self.t[0] or t >= self.t[-1]:
            return 0.0
        return float(self.ddpoly(t))
