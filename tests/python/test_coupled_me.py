"""The beam on the servo axis as one Model Exchange system: both FMUs' continuous states
(FMI 2.0 Model Exchange) integrated together by scipy's Radau (an own small master), the
connections of examples/coupled.py evaluated at every right-hand side; the load loop (servo acceleration ->
beam base force -> servo load) is affine in the cart acceleration and solved exactly. Compared
with the ideal drive (the planner driving the cart) and with the Gauss-Seidel Co-Simulation
master of examples/coupled.py, for the stiff servo of docs/COUPLING.md (2000 rad/s, no limit).
Four modes keep the integration cheap (omega_4 = 417 rad/s); the three runs use the same."""

import ctypes
import sys
import time

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from scipy.integrate import solve_ivp

from conftest import ROOT, _fmu

sys.path.insert(0, str(ROOT / "examples"))
import coupled  # noqa: E402
import fmuslave  # noqa: E402

BEAM = {**coupled.BEAM_COUPLED, "planner.T": 1.0, "model.modes": 4}
SERVO = {"servo.bandwidth": 2000.0}
STOP = 1.5
NB, NS = 64, 3
# scipy's Radau with its finite-difference Jacobian; at rtol 1e-10, atol 1e-12 the Jacobian
# estimate overflowed into non-finite states (the FMU refuses them), so 1e-8 and 1e-11.
METHOD, RTOL, ATOL = "Radau", 1e-8, 1e-11
D = ctypes.POINTER(ctypes.c_double)


class Me:
    """One Model Exchange instance of an FMU, through fmpy's FMU2Model."""

    def __init__(self, path, params):
        self.md = read_model_description(str(path))
        self.vrs = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Model(guid=self.md.guid, unzipDirectory=extract(str(path)),
                             modelIdentifier=self.md.modelExchange.modelIdentifier,
                             instanceName=path.stem)
        # callbacks of its own: fmpy's default logger proxy may point at freed callbacks
        self.callbacks = fmuslave.callbacks()
        self.fmu.instantiate(callbacks=self.callbacks)
        self.fmu.setupExperiment(startTime=0.0, stopTime=STOP)
        for name, value in params.items():
            v = self.vrs[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type == "Integer":
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                self.fmu.setString([v.valueReference], [str(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()
        self.nx = len(self.md.derivatives)
        self.buf = np.zeros(self.nx)

    def vr(self, names):
        return [self.vrs[n].valueReference for n in names]

    def states(self):
        self.fmu.getContinuousStates(self.buf.ctypes.data_as(D), self.nx)
        return self.buf.copy()

    def set_states(self, x):
        x = np.ascontiguousarray(x)
        self.fmu.setContinuousStates(x.ctypes.data_as(D), self.nx)

    def derivatives(self):
        self.fmu.getDerivatives(self.buf.ctypes.data_as(D), self.nx)
        return self.buf.copy()

    def event(self, t):
        """Event Mode at `t`: the update, then Continuous-Time Mode; the next time event."""
        if t > 0.0:
            self.fmu.setTime(t)
            self.fmu.enterEventMode()
        *_, defined, next_time = self.fmu.newDiscreteStates()
        self.fmu.enterContinuousTimeMode()
        return next_time if defined else np.inf


def coupled_me(beam_fmu, servo_fmu):
    b, s = Me(beam_fmu, BEAM), Me(servo_fmu, SERVO)
    ff = b.vr(["ff.position", "ff.velocity", "ff.acceleration"])
    ref = s.vr(["ref.position", "ref.velocity", "ref.acceleration"])
    load, force = s.vr(["load.force"]), b.vr(["base.force"])
    xva = s.vr(["cart.position", "cart.velocity", "cart.acceleration"])
    cart = b.vr(["cart.position", "cart.velocity", "cart.acceleration"])
    tip = b.vr(["tip.position"])
    mass = s.fmu.getReal(s.vr(["cart.mass"]))[0]
    calls = {"n": 0}

    def connect(t, x):
        calls["n"] += 1
        for u in (b, s):
            u.fmu.setTime(t)
        b.set_states(x[:NB])
        s.set_states(x[NB:])
        s.fmu.setReal(ref, b.fmu.getReal(ff))
        # a = a0 - L / m and L = F0 + k (a - a0) (base.force is affine in cart.acceleration)
        s.fmu.setReal(load, [0.0])
        x0, v0, a0 = s.fmu.getReal(xva)
        b.fmu.setReal(cart, [x0, v0, a0])
        f0 = b.fmu.getReal(force)[0]
        b.fmu.setReal(cart, [x0, v0, a0 + 1.0])
        k = b.fmu.getReal(force)[0] - f0
        a = (a0 - (f0 - k * a0) / mass) / (1.0 + k / mass)
        s.fmu.setReal(load, [f0 + k * (a - a0)])
        b.fmu.setReal(cart, [x0, v0, a])

    def rhs(t, x):
        if not np.all(np.isfinite(x)):
            raise FloatingPointError(f"t = {t}: states {x}")
        connect(t, x)
        return np.concatenate([b.derivatives(), s.derivatives()])

    grid = np.linspace(0.0, STOP, int(round(STOP / 1e-3)) + 1)
    t, out = 0.0, []
    nb, ns = b.event(0.0), s.event(0.0)
    x = np.concatenate([b.states(), s.states()])
    t0 = time.perf_counter()
    while t < STOP:
        end = min(nb, ns, STOP)
        pts = grid[(grid > t) & (grid <= end)]
        sol = solve_ivp(rhs, (t, end), x, method=METHOD, rtol=RTOL, atol=ATOL,
                        t_eval=pts, dense_output=False)
        assert sol.success, sol.message
        for k in range(len(sol.t)):
            connect(sol.t[k], sol.y[:, k])
            out.append((sol.t[k], b.fmu.getReal(tip)[0]))
        x, t = sol.y[:, -1], end
        connect(t, x)
        if t < STOP:
            nb = b.event(t) if t >= nb else nb
            ns = s.event(t) if t >= ns else ns
            x = np.concatenate([b.states(), s.states()])
    wall = time.perf_counter() - t0
    for u in (b, s):
        u.fmu.terminate()
        u.fmu.freeInstance()
    a = np.asarray(out)
    return a[:, 0], a[:, 1], wall, calls["n"]


def test_coupled_model_exchange_against_ideal_and_gauss_seidel():
    beam_fmu, servo_fmu = _fmu("MovingCantileverBeam"), _fmu("ServoAxis")
    t, tip, wall, n = coupled_me(beam_fmu, servo_fmu)
    ideal = coupled.simulate_ideal(h=1e-3, stop=STOP, beam=BEAM, fmu_dir=beam_fmu.parent)
    gs = coupled.simulate(h=1e-3, stop=STOP, scheme="gauss-seidel", beam=BEAM, servo=SERVO,
                          fmu_dir=beam_fmu.parent)
    ref = np.interp(t, ideal["time"], ideal["tip.position"])
    gs_tip = np.interp(t, gs["time"], gs["beam.tip.position"])
    me_dev = np.max(np.abs(tip - ref))
    gs_dev = np.max(np.abs(gs_tip - ref))
    print(f"coupled ME ({METHOD}, rtol {RTOL}, atol {ATOL}): max |tip - tip_ideal| = {me_dev:.2e} m, "
          f"Gauss-Seidel CS (h = 1 ms): {gs_dev:.2e} m, ME vs GS {np.max(np.abs(tip - gs_tip)):.2e} m; "
          f"{n} right-hand sides, {wall:.1f} s")
    assert np.ptp(ref) > 0.2
    assert me_dev < 1e-6
