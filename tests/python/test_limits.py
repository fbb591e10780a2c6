"""Drive limits and minimal-time moves through fmpy (issue 12): `planner.timing = minimal` gives
the shortest move whose planned cart motion respects `limits.*`, at rest after it; a fixed move
over the limits warns, naming each limit, and sets `limits.exceeded`."""

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from fmuutil import Instance

# The two limit sets (v m/s, a m/s^2, jerk m/s^3) on the paper's beam, 0.3 m -> 0, with
# the goal on the duration (within 15 % of the LP lower bound, examples/lower_bound.py) and the
# floor (Ruckig + ZVD).
LIMIT_SETS = [((0.5, 2.0, 20.0), 1.37, 2.02), ((0.3, 1.0, 5.0), 1.76, 2.57)]


def limits(v, a, j):
    return {"limits.velocity": v, "limits.acceleration": a, "limits.jerk": j}


@pytest.mark.parametrize("lims,goal,floor", LIMIT_SETS)
def test_minimal_move_is_short_within_the_limits_and_at_rest(beam_md, beam_dir, lims, goal, floor):
    inst = Instance(beam_md, beam_dir)
    inst.initialize(**{"planner__timing": "minimal"}, **{k.replace(".", "__"): x for k, x in limits(*lims).items()})
    duration = inst.get("move.duration")
    h = 1e-3
    names = ["ff.velocity", "ff.acceleration", "ff.jerk", "tip.position", "ff.tipPosition"]
    rows = [inst.get_reals(names)]
    for _ in range(int(np.ceil((duration + 0.5) / h))):
        inst.step(h)
        rows.append(inst.get_reals(names))
    energy = inst.get("beam.vibrationEnergy")
    exceeded = inst.get("limits.exceeded")
    inst.free()
    data = np.array(rows)
    ratios = np.max(np.abs(data[:, :3]), axis=0) / np.array(lims)
    tip = np.max(np.abs(data[:, 3] - data[:, 4]))
    print(f"limits {lims}: move.duration {duration:.4f} s (goal {goal}, floor {floor}), "
          f"peak/limit {ratios}, energy after {energy:.3e} J, max |tip - ff.tip| {tip:.2e} m")
    assert duration < floor
    assert duration <= goal
    assert np.all(ratios <= 1.0 + 1e-6)
    assert energy <= 1e-20
    assert tip <= 1e-10
    assert not exceeded


def test_fixed_move_over_the_limits_warns_and_flags(beam_md, beam_dir):
    inst = Instance(beam_md, beam_dir)
    inst.slave.setDebugLogging(True, [])
    inst.initialize(**{k.replace(".", "__"): x for k, x in limits(0.3, 1.0, 5.0).items()})
    warnings = [m for status, _, m in inst.messages if status == 1]
    assert inst.get("limits.exceeded")
    assert inst.get("move.duration") == 3.0
    inst.free()
    for w in warnings:
        print(w)
    named = {n for n in ("limits.velocity", "limits.acceleration", "limits.jerk") if any(n in w for w in warnings)}
    # planner.T = 3 s exceeds all three of (0.3, 1, 5): the shortest T of the Gevrey shape is 3.87 s
    assert named == {"limits.velocity", "limits.acceleration", "limits.jerk"}


def test_minimal_timing_without_a_limit_is_refused(beam_md, beam_dir):
    inst = Instance(beam_md, beam_dir)
    inst.slave.setupExperiment(startTime=0.0)
    inst.slave.enterInitializationMode()
    inst.set_values({"planner.timing": "minimal"})
    with pytest.raises(FMICallException):
        inst.slave.exitInitializationMode()
    errors = [m for status, _, m in inst.messages if status == 3]
    inst.slave.freeInstance()
    assert any("planner.timing" in m for m in errors), errors


@pytest.mark.parametrize("modes", [0, 30])
@pytest.mark.parametrize("lims", [s[0] for s in LIMIT_SETS])
def test_minimal_move_from_a_running_y0(beam_md, beam_dir, lims, modes):
    """A minimal move that starts from a running, non-constant planner.y0 (the beam vibrating
    with it): the planned motion is continuous at the start of the move, respects the limits
    from there on (at 1 ms), and the beam is at rest after it, tip on the planned tip."""
    params = {"planner__timing": "minimal", "planner__y0": "0.3 + 0.1*sin(2*t)", "planner__t0": 0.5}
    if modes:
        params["model__modes"] = modes
    inst = Instance(beam_md, beam_dir)
    inst.initialize(**params, **{k.replace(".", "__"): x for k, x in limits(*lims).items()})
    duration = inst.get("move.duration")
    h = 1e-3
    names = ["ff.position", "ff.velocity", "ff.acceleration", "ff.jerk", "tip.position",
             "ff.tipPosition", "beam.vibrationEnergy"]
    rows, times = [inst.get_reals(names)], [0.0]
    for _ in range(int(np.ceil((0.5 + duration + 0.5) / h))):
        inst.step(h)
        rows.append(inst.get_reals(names))
        times.append(inst.time)
    exceeded = inst.get("limits.exceeded")
    inst.free()
    data, t = np.array(rows), np.array(times)
    during = t >= 0.5 - 1e-12
    ratios = np.max(np.abs(data[during, 1:4]), axis=0) / np.array(lims)
    jumps = np.max(np.abs(np.diff(data[:, :3], axis=0)), axis=0)
    tip = np.max(np.abs(data[:, 4] - data[:, 5]))
    before, after = data[t < 0.5, 6], data[t >= 0.5 + duration, 6]
    print(f"limits {lims}, modes {modes or 'default'}: move.duration {duration:.4f} s, "
          f"peak/limit {ratios}, largest 1 ms change of f, f', f'' {jumps}, energy before the "
          f"move up to {before.max():.2e} J, after {after.max():.2e} J, max |tip - ff.tip| {tip:.2e} m")
    assert before.max() > 1e-6  # the beam vibrates with y0 before the move
    assert np.all(ratios <= 1.0 + 1e-6)
    assert np.max(ratios) > 1.0 - 1e-2  # a limit is reached: the move is not merely slow
    # Continuity at the start of the move: no 1 ms change of f, f', f'' beyond what the next
    # derivative's limit allows (y0's own rates are below the limits before the move).
    assert np.all(jumps <= np.array(lims) * h * (1.0 + 1e-6))
    assert after.max() <= 1e-20
    assert tip <= 1e-10
    assert not exceeded


@pytest.mark.parametrize("method", ["rigid", "zv", "zvd", "ei"])
def test_shaped_methods_with_minimal_timing_keep_the_limits(beam_md, beam_dir, method):
    """ff.method other than flatness with planner.timing = minimal: the flat output's step is
    the shortest within the limits, the shaper lengthens it by its own length, and the shaped
    cart motion (ff.* at 1 ms) stays within every limit."""
    lims = (0.5, 2.0, 20.0)
    inst = Instance(beam_md, beam_dir)
    inst.initialize(**{"planner__timing": "minimal", "ff__method": method},
                    **{k.replace(".", "__"): x for k, x in limits(*lims).items()})
    duration = inst.get("move.duration")
    omega1 = inst.get("plannerModel.omega1")
    h = 1e-3
    names = ["ff.velocity", "ff.acceleration", "ff.jerk", "ff.position"]
    rows = [inst.get_reals(names)]
    for _ in range(int(np.ceil((duration + 0.2) / h))):
        inst.step(h)
        rows.append(inst.get_reals(names))
    exceeded = inst.get("limits.exceeded")
    inst.free()
    data = np.array(rows)
    ratios = np.max(np.abs(data[:, :3]), axis=0) / np.array(lims)
    print(f"{method}: move.duration {duration:.4f} s (pi/omega1 {np.pi / omega1:.4f} s), "
          f"peak/limit {ratios}, final ff.position {data[-1, 3]:.3e} m")
    assert np.all(ratios <= 1.0 + 1e-6)
    assert not exceeded
    assert abs(data[-1, 3]) <= 1e-15 and np.all(np.abs(data[-1, :3]) <= 1e-12)
    if method == "rigid":
        # The rigid step itself uses the limits.
        assert np.max(ratios) > 1.0 - 1e-3
