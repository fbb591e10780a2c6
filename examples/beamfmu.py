"""Drive MovingCantileverBeam.fmu through fmpy by variable name (shared by the examples).

Where the FMU is taken from, first match wins:
  1. the environment variable MCB_FMU (a path to the .fmu),
  2. $CARGO_TARGET_DIR/fmu/MovingCantileverBeam.fmu,
  3. <repository>/target/fmu/MovingCantileverBeam.fmu (what `make fmu` writes).
"""

import atexit
import math
import os
import pathlib
import shutil
import sys
import tempfile
import time as _time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "out"


def fmu_path():
    """The .fmu the examples run (see the module docstring)."""
    if os.environ.get("MCB_FMU"):
        return pathlib.Path(os.environ["MCB_FMU"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "fmu" / "MovingCantileverBeam.fmu"


class _Unpacked:
    """The FMU's model description and one extraction directory per process."""

    def __init__(self, path):
        self.path = path
        self.md = read_model_description(str(path))
        self.dir = tempfile.mkdtemp(prefix="mcb-examples-")
        atexit.register(shutil.rmtree, self.dir, ignore_errors=True)
        extract(str(path), self.dir)
        self.vars = {v.name: v for v in self.md.modelVariables}


_UNPACKED = None


def unpacked():
    global _UNPACKED
    if _UNPACKED is None:
        path = fmu_path()
        if not path.exists():
            sys.exit(f"{path} not found: build it with `make fmu` (or set MCB_FMU)")
        _UNPACKED = _Unpacked(path)
    return _UNPACKED


class Beam:
    """One co-simulation instance of the FMU, addressed by variable names.

    `Beam({"planner.N": 5, "model.discretization": "fd"})` instantiates and initializes it
    (parameters are set in initialization mode); `step(h)` advances by h seconds;
    `get(names)` reads Reals as a numpy array.
    """

    def __init__(self, params=None, start=0.0, name="beam"):
        u = unpacked()
        self._vars = u.vars
        self.slave = FMU2Slave(
            guid=u.md.guid,
            unzipDirectory=u.dir,
            modelIdentifier=u.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate(loggingOn=False)
        self.slave.setupExperiment(startTime=start)
        self.slave.enterInitializationMode()
        for key, value in (params or {}).items():
            self.set(key, value)
        self.slave.exitInitializationMode()
        self.time = start

    def vr(self, name):
        return self._vars[name].valueReference

    def set(self, name, value):
        v = self._vars[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type == "Integer":
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "String":
            self.slave.setString([v.valueReference], [str(value)])
        else:
            raise TypeError(f"{name}: unsupported type {v.type}")

    def get(self, names):
        return np.array(self.slave.getReal([self.vr(n) for n in names]))

    def get_string(self, name):
        value = self.slave.getString([self.vr(name)])[0]
        return value.decode() if isinstance(value, bytes) else value

    def step(self, h):
        self.slave.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def free(self):
        self.slave.terminate()
        self.slave.freeInstance()


class Progress:
    """A one-line progress report on stderr, at most every half second."""

    def __init__(self, label, total):
        self.label, self.total = label, total
        self.last = 0.0
        self.start = _time.monotonic()

    def __call__(self, done):
        now = _time.monotonic()
        if now - self.start < 1.0 and self.last == 0.0:
            return  # short runs stay quiet
        if now - self.last > 0.5 or done == self.total:
            self.last = now
            pct = 100.0 * done / max(self.total, 1)
            end = "\n" if done == self.total else ""
            sys.stderr.write(f"\r  {self.label}: {pct:5.1f} % ({now - self.start:5.1f} s)" + end)
            sys.stderr.flush()


def simulate(params, times, names, label="simulating"):
    """Run one instance through the increasing communication points `times` (times[0] is the
    start) and return an array (len(times), len(names)) of the named Real outputs there."""
    times = np.asarray(times, dtype=float)
    beam = Beam(params, start=times[0])
    out = np.empty((len(times), len(names)))
    vrs = [beam.vr(n) for n in names]
    out[0] = beam.slave.getReal(vrs)
    progress = Progress(label, len(times) - 1)
    for k in range(1, len(times)):
        beam.slave.doStep(currentCommunicationPoint=times[k - 1], communicationStepSize=times[k] - times[k - 1])
        out[k] = beam.slave.getReal(vrs)
        if k % 50 == 0 or k == len(times) - 1:
            progress(k)
    beam.free()
    return out


def omegas(params=None, count=5):
    """beam.omega1..count (rad/s) of an initialized instance with these parameters."""
    beam = Beam(params)
    w = beam.get([f"beam.omega{i}" for i in range(1, count + 1)])
    beam.free()
    return w


def profile_function(expression, scalar=False):
    """A function of x for one of the FMU's profile strings (beam.rho, beam.EI), in the FMU's
    expression syntax: numbers, + - * / ^, parentheses, exp ln sin cos sqrt, pi. numpy arrays in
    and out, or (scalar=True) a plain float function, faster for ODE right-hand sides."""
    code = compile(expression.replace("^", "**"), "<profile>", "eval")
    if scalar:
        env = {"__builtins__": {}, "exp": math.exp, "ln": math.log, "sin": math.sin, "cos": math.cos, "sqrt": math.sqrt, "pi": math.pi}
        return lambda x: float(eval(code, env, {"x": x}))
    env = {"__builtins__": {}, "exp": np.exp, "ln": np.log, "sin": np.sin, "cos": np.cos, "sqrt": np.sqrt, "pi": np.pi}
    return lambda x: np.broadcast_to(eval(code, env, {"x": x}), np.shape(x)).astype(float)


def savefig(fig, name):
    OUT.mkdir(exist_ok=True)
    path = OUT / name
    fig.savefig(path, dpi=90)
    return path
