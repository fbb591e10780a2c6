"""The FMU through fmpy: a full default simulation and how much of it is Python.

    CARGO_TARGET_DIR=target python tests/perf/fmu_timing.py

- `simulate_fmu` of the default experiment (0..4 s, every output recorded) at
  fmpy's own communication step (it doubles the experiment's 1 ms step until
  there are at most 1000 steps: 4 ms) and at output_interval = 1 ms (4000 steps);
  wall time (instantiation, initialization and termination included), median
  over `reps` runs;
- the same steps as a ctypes loop calling the FMU's `fmi2DoStep` symbol
  directly (no fmpy wrapper, no output reads), each call timed with
  `perf_counter_ns`: the sum is the time spent inside the FMU, the rest of
  simulate_fmu's time is fmpy/Python (value reads, recording, call wrappers)
  plus instantiation and initialization (about 4 ms: planner and plant build).
"""

import ctypes
import pathlib
import statistics
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent / "python")]

import cart_input  # noqa: E402

FMU = cart_input.TARGET / "fmu" / "MovingCantileverBeam.fmu"


def _ctypes_loop(md, d, start, stop, h, reps):
    """`fmi2DoStep` alone through ctypes: per-call times (ns) of the median run, loop wall time."""
    import fmuutil

    steps = int(round((stop - start) / h))
    runs, bare = [], []
    for _ in range(reps):
        inst = fmuutil.Instance(md, d)
        inst.initialize(start, stop)
        do_step = inst.slave.dll.fmi2DoStep
        do_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
        do_step.restype = ctypes.c_int
        comp = inst.slave.component
        ns = time.perf_counter_ns
        calls = []
        t0 = time.perf_counter()
        for k in range(steps):
            a = ns()
            status = do_step(comp, start + k * h, h, 1)
            calls.append(ns() - a)
            if status != 0:
                raise RuntimeError(f"fmi2DoStep returned {status} at step {k}")
        bare.append(time.perf_counter() - t0)
        runs.append(calls)
        inst.free()
    runs.sort(key=sum)
    calls = sorted(runs[len(runs) // 2])
    return dict(
        steps=steps,
        in_dostep_s=sum(calls) * 1e-9,
        bare_loop_s=statistics.median(bare),
        dostep_median_us=calls[len(calls) // 2] * 1e-3,
        dostep_p99_us=calls[int(len(calls) * 0.99)] * 1e-3,
    )


def measure(reps=3):
    """Two runs of the default experiment through simulate_fmu: fmpy's own choice of
    communication step (it doubles the experiment's 1 ms until at most 1000 steps:
    4 ms) and output_interval = 1 ms (4000 steps), each against the ctypes loop at
    the same step."""
    from fmpy import extract, read_model_description, simulate_fmu

    if not FMU.exists():
        raise SystemExit(f"{FMU} missing: run `cargo run -p packaging --release` with the same CARGO_TARGET_DIR")
    md = read_model_description(str(FMU))
    d = extract(str(FMU))
    ex = md.defaultExperiment
    start, stop, h = float(ex.startTime), float(ex.stopTime), float(ex.stepSize)
    out = {}
    for label, interval in (("fmpy_default", None), ("step_1ms", h)):
        totals = []
        for _ in range(reps):
            t0 = time.perf_counter()
            res = simulate_fmu(d, model_description=md, output_interval=interval)
            totals.append(time.perf_counter() - t0)
        used = float(res["time"][1] - res["time"][0])
        loop = _ctypes_loop(md, d, start, stop, used, reps)
        out[label] = dict(
            communication_step_s=used,
            rows_recorded=len(res),
            outputs_recorded=len(res.dtype.names) - 1,
            simulate_fmu_s=statistics.median(totals),
            simulate_fmu_runs_s=totals,
            **loop,
        )
    ns = time.perf_counter_ns
    timer = []
    for _ in range(10000):
        a = ns()
        timer.append(ns() - a)
    out["timer_pair_us"] = statistics.median(timer) * 1e-3
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(measure(), indent=1))
