"""Run-time motion commands through fmpy: the same four targets (two of them while a move is
running) through `planner.schedule` and through `cmd.position` from the master give the same
route, at rest on each target between the moves and after the last; a `cmd.position` outside
the travel is a warning and is ignored."""

import numpy as np

from fmuutil import Instance

COMMANDS = [(1.0, 0.2), (2.0, -0.1), (6.0, 0.15), (10.0, 0.05)]
SCHEDULE = "; ".join(f"{t}:{y}" for t, y in COMMANDS)
AT_REST = [(5.0, 6.0), (9.0, 10.0), (13.0, 15.0)]
STOP = 15.0
H = 1e-3
NAMES = ["tip.position", "ff.tipPosition", "ff.position", "beam.vibrationEnergy"]


def run(md, unzip_dir, by_input):
    inst = Instance(md, unzip_dir)
    inst.initialize(stop=STOP, **({} if by_input else {"planner__schedule": SCHEDULE}))
    steps = int(round(STOP / H))
    due = {int(round(t / H)): y for t, y in COMMANDS}
    rows = []
    for k in range(steps + 1):
        if by_input and k in due:
            inst.set(cmd__position=due[k])
        rows.append([k * H] + inst.get_reals(NAMES))
        if k < steps:
            inst.step(H)
    count = inst.get("move.count")
    active = inst.get("move.active")
    inst.free()
    return np.array(rows), count, active


def test_schedule_and_cmd_position_give_the_same_route_at_rest_on_each_target(beam_md, beam_dir):
    by_schedule, count, active = run(beam_md, beam_dir, False)
    by_input, count_input, _ = run(beam_md, beam_dir, True)
    t = by_schedule[:, 0]
    rest = np.zeros_like(t, dtype=bool)
    for a, b in AT_REST:
        rest |= (t >= a) & (t < b)
    energy_at_rest = by_schedule[rest, 4].max()
    final_error = abs(by_schedule[-1, 1] - COMMANDS[-1][1])
    tip_vs_plan = np.abs(by_schedule[:, 1] - by_schedule[:, 2]).max()
    routes = np.abs(by_schedule[:, 1:4] - by_input[:, 1:4]).max()
    print(f"energy at rest <= {energy_at_rest:.2e} J, final tip error {final_error:.2e} m, "
          f"max |tip - ff.tipPosition| {tip_vs_plan:.2e} m, cmd.position vs schedule {routes:.2e} m")
    assert energy_at_rest <= 1e-20
    assert final_error <= 1e-12
    assert tip_vs_plan <= 1e-10
    assert routes <= 1e-12
    # The planner's own move and the four commands; at rest at the end.
    assert count == count_input == 5
    assert not active
    assert by_schedule[:, 4].max() > 1e-6


def test_cmd_position_outside_the_travel_is_a_warning_and_ignored(beam_md, beam_dir):
    inst = Instance(beam_md, beam_dir)
    inst.slave.setDebugLogging(True, [])
    inst.initialize(limits__positionMin=-0.5, limits__positionMax=0.5)
    inst.step(0.5)
    inst.set(cmd__position=0.8)
    warnings = [m for status, _, m in inst.messages if status == 1]
    inst.step(0.5)
    assert inst.get("move.count") == 1
    inst.set(cmd__position=0.4)
    for _ in range(8):
        inst.step(0.5)
    tip = inst.get("tip.position")
    count = inst.get("move.count")
    inst.free()
    assert any("cmd.position" in w and "travel" in w for w in warnings), warnings
    assert count == 2
    assert abs(tip - 0.4) <= 1e-12


MINIMAL = dict(planner__timing="minimal", limits__velocity=0.5, limits__acceleration=2.0,
               limits__jerk=20.0)
MINIMAL_COMMANDS = [(0.6, 0.2), (1.2, -0.1), (4.0, 0.15), (6.0, 0.05)]


def test_minimal_commands_respect_the_limits_together_through_fmpy(beam_md, beam_dir):
    """planner.timing = minimal: every command's move is the shortest with the running moves
    summed; the limits hold at every 1 ms, the beam rests exactly between the moves and on the
    last target, and cmd.position gives the schedule's route."""
    # The schedule at the master's own clock (fmuslave adds H per step): a minimal move's
    # duration is found to the search's tolerance (1e-4 s), so a start a few ulps away can give
    # another duration within it and a route that differs by about 1e-9 m; at the same times
    # the two routes are the same.
    clock, times = 0.0, {}
    for k in range(int(round(MINIMAL_COMMANDS[-1][0] / H)) + 1):
        times[k] = clock
        clock += H
    schedule = "; ".join(f"{times[int(round(t / H))]!r}:{y}" for t, y in MINIMAL_COMMANDS)
    stop = 9.0
    names = ["tip.position", "ff.tipPosition", "ff.velocity", "ff.acceleration", "ff.jerk",
             "beam.vibrationEnergy"]
    runs = []
    for by_input in (False, True):
        inst = Instance(beam_md, beam_dir)
        inst.initialize(stop=stop, **MINIMAL, **({} if by_input else {"planner__schedule": schedule}))
        due = {int(round(t / H)): y for t, y in MINIMAL_COMMANDS}
        rows, active = [], []
        for k in range(int(round(stop / H)) + 1):
            if by_input and k in due:
                inst.set(cmd__position=due[k])
            rows.append(inst.get_reals(names))
            active.append(inst.get("move.active"))
            if k < int(round(stop / H)):
                inst.step(H)
        assert inst.get("move.count") == 5
        inst.free()
        runs.append((np.array(rows), np.array(active, dtype=bool)))
    (rows, active), (by_input, _) = runs
    peaks = np.abs(rows[:, 2:5]).max(axis=0)
    rest = ~active
    rest[:100] = False
    print(f"peaks {peaks} of (0.5, 2, 20); energy at rest <= {rows[rest, 5].max():.2e} J; "
          f"max |tip - ff.tipPosition| {np.abs(rows[:, 0] - rows[:, 1]).max():.2e} m")
    assert np.all(peaks <= np.array([0.5, 2.0, 20.0]) * (1 + 1e-6))
    assert rest.sum() > 3000
    assert rows[rest, 5].max() <= 1e-20
    assert abs(rows[-1, 0] - 0.05) <= 1e-12
    assert np.abs(rows[:, 0] - rows[:, 1]).max() <= 1e-10
    assert np.abs(rows[:, :2] - by_input[:, :2]).max() <= 1e-12
