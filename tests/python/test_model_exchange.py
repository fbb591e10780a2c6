"""FMI 2.0 Model Exchange of both FMUs through fmpy's CVode, against their own Co-Simulation:
the same .fmu, one modelDescription with both interfaces; the tip of the beam within 1e-8 m of
the exact Co-Simulation steps on the default experiment and on the paper's Example 2, the time
events at the starts and ends of the moves, the servo's states against its RK4 steps.

Figures (printed with -s): the largest tip difference, the CVode wall time and the number of
derivative evaluations (fmi2GetDerivatives calls, counted through fmpy's call logger; CVode's
own step count is not reachable through simulate_fmu)."""

import time

import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from conftest import ROOT, _fmu

sys.path.insert(0, str(ROOT / "examples"))
import fmuslave  # noqa: E402

RTOL = 1e-10
# The paper's Example 2 (Sec. 6.1): a non-constant flat output before the move.
EXAMPLE2 = {"planner.y0": "1 + 10*t^2*exp(-2*t)"}


@pytest.fixture(scope="session")
def servo_fmu():
    return _fmu("ServoAxis")


def run_me(fmu, names, count=False, **kw):
    """simulate_fmu as Model Exchange with CVode; with `count`, also the number of
    fmi2GetDerivatives calls."""
    calls = {"n": 0}

    def logger(message):
        if message.startswith("fmi2GetDerivatives"):
            calls["n"] += 1

    t0 = time.perf_counter()
    res = simulate_fmu(
        str(fmu), fmi_type="ModelExchange", solver="CVode", relative_tolerance=RTOL,
        output=list(names), fmi_call_logger=logger if count else None, **kw,
    )
    return res, time.perf_counter() - t0, calls["n"]


def run_cs(fmu, names, **kw):
    return simulate_fmu(str(fmu), fmi_type="CoSimulation", output=list(names), **kw)


def at(res, name, times):
    """`name` of an ME result at `times`: the value recorded last at each time (after the
    event update where a time holds two rows)."""
    t = res["time"]
    idx = np.searchsorted(t, times, side="right") - 1
    assert np.allclose(t[idx], times, rtol=0, atol=1e-12)
    return res[name][idx]


def test_one_description_with_both_interfaces(beam_fmu, servo_fmu):
    for fmu, states in ((beam_fmu, 64), (servo_fmu, 3)):
        md = read_model_description(str(fmu))
        assert md.modelExchange is not None and md.coSimulation is not None
        assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
        assert md.numberOfContinuousStates == states
        assert len(md.derivatives) == states
        assert validate_fmu(str(fmu)) == []


@pytest.mark.parametrize("case", ["default", "example2"])
def test_beam_tip_matches_co_simulation(beam_fmu, case):
    start = EXAMPLE2 if case == "example2" else {}
    names = ("tip.position", "tip.velocity", "base.force")
    me, wall, _ = run_me(beam_fmu, names, start_values=start, output_interval=1e-3)
    cs = run_cs(beam_fmu, names, start_values=start, output_interval=1e-3)
    tip = at(me, "tip.position", cs["time"])
    diff = np.max(np.abs(tip - cs["tip.position"]))
    vel = np.max(np.abs(at(me, "tip.velocity", cs["time"]) - cs["tip.velocity"]))
    print(f"{case}: max |tip ME - CS| = {diff:.2e} m, max |tip velocity| difference "
          f"{vel:.2e} m/s, CVode wall time {wall:.2f} s")
    assert diff < 1e-8
    # the outputs are those of a moving tip, not both zero
    assert np.ptp(cs["tip.position"]) > 0.1


def test_beam_derivative_evaluations(beam_fmu):
    me, _, n = run_me(beam_fmu, ("tip.position",), count=True, output_interval=1e-3)
    print(f"default experiment: {n} fmi2GetDerivatives calls (rtol {RTOL})")
    assert n > 0


def test_time_events_at_move_start_and_end(beam_fmu):
    """Move of planner.T = 3 s from planner.t0 = 0.5 s, a schedule entry at 3.7 s: fmpy
    records the outputs twice at each time event after the start (before and after the event
    update); those times are exactly the start and end of the planner's move and the entry's
    start. Four modes keep CVode's work small (the stiffness grows with the highest mode's
    frequency)."""
    start = {"planner.t0": 0.5, "planner.schedule": "3.7:0.1", "model.modes": 4}
    names = ("tip.position", "move.active", "move.count")
    me, _, _ = run_me(beam_fmu, names, start_values=start, output_interval=0.01)
    t = me["time"]
    events = sorted(set(t[1:][np.diff(t) == 0]))
    print(f"event times: {events}")
    assert events == [0.5, 3.5, 3.7]
    after = lambda s: me[s][np.searchsorted(t, 3.7, side="right") - 1]
    assert after("move.count") == 2 and after("move.active")
    cs = run_cs(beam_fmu, names, start_values=start, output_interval=0.01)
    diff = np.max(np.abs(at(me, "tip.position", cs["time"]) - cs["tip.position"]))
    print(f"with the schedule: max |tip ME - CS| = {diff:.2e} m")
    assert diff < 1e-8


def test_beam_refuses_more_modes_than_declared(beam_fmu):
    """model.modes = 33 > 32: exit of initialization of a Model Exchange instance fails naming
    model.modes; Co-Simulation takes them. The instances get callbacks of their own
    (examples/fmuslave.py): fmpy's default logger proxy may point at the freed callbacks of an
    earlier test's instances, and this call logs an error."""
    messages = []
    md = read_model_description(str(beam_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    me = FMU2Model(guid=md.guid, unzipDirectory=extract(str(beam_fmu)),
                   modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
    me.instantiate(callbacks=fmuslave.callbacks(messages))
    me.setupExperiment(startTime=0.0)
    me.setInteger([vr["model.modes"], vr["model.elements"]], [33, 10])
    me.enterInitializationMode()
    with pytest.raises(FMICallException):
        me.exitInitializationMode()
    assert any("model.modes" in m[2] and "at most 32" in m[2] for m in messages), messages
    me.freeInstance()
    unit = fmuslave.Unit(beam_fmu)
    cs = unit.instance("cs", {"model.modes": 33, "model.elements": 10}, stop=0.01)
    cs.step(1e-3)
    assert np.isfinite(cs.reals(["tip.position"])[0])
    cs.free()
    unit.close()


def test_servo_states_match_co_simulation(servo_fmu):
    names = ("cart.position", "cart.velocity", "motor.force")
    start = {"ref.position": 0.1}
    me, wall, _ = run_me(servo_fmu, names, start_values=start, output_interval=1e-3)
    cs = run_cs(servo_fmu, names, start_values=start, output_interval=1e-3)
    x = at(me, "cart.position", cs["time"])
    diff = np.max(np.abs(x - cs["cart.position"]))
    print(f"servo: max |x ME - CS| = {diff:.2e} m, CVode wall time {wall:.2f} s")
    assert abs(cs["cart.position"][-1] - 0.1) < 1e-3
    assert diff < 1e-7


def fmi3(fmu):
    return fmu.parent / "fmi3" / fmu.name


def test_fmi3_model_exchange_matches_fmi3_co_simulation(beam_fmu, servo_fmu):
    """The FMI 3.0 files are Model Exchange FMUs as well, from the same core: the beam's tip
    on the default experiment and the servo's step response against their FMI 3.0
    Co-Simulation; the move's end (3 s) is a time event (two rows)."""
    for fmu, name, start, bound in (
        (fmi3(beam_fmu), "tip.position", {}, 1e-8),
        (fmi3(servo_fmu), "cart.position", {"ref.position": 0.1}, 1e-7),
    ):
        assert validate_fmu(str(fmu)) == []
        me, wall, _ = run_me(fmu, (name,), start_values=start, output_interval=1e-3)
        cs = run_cs(fmu, (name,), start_values=start, output_interval=1e-3)
        diff = np.max(np.abs(at(me, name, cs["time"]) - cs[name]))
        print(f"FMI 3.0 {fmu.stem}: max |{name} ME - CS| = {diff:.2e}, CVode wall time {wall:.2f} s")
        assert diff < bound
        if name == "tip.position":
            t = me["time"]
            assert 3.0 in set(t[1:][np.diff(t) == 0])
