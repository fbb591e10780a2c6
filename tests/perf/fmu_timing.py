"""The FMU through fmpy: a full default simulation and how much of it is Python.

    CARGO_TARGET_DIR=target python tests/perf/fmu_timing.py

- `simulate_fmu` of the default experiment (0..4 s, 1 ms communication steps,
  every output recorded), wall time median over `reps` runs;
- the same 4000 steps as a ctypes loop calling the FMU's `fmi2DoStep` symbol
  directly (no fmpy wrapper, no output reads), each call timed with
  `perf_counter_ns`: the sum is the time spent inside the FMU, the rest of
  simulate_fmu's time is fmpy/Python (value reads, recording, call wrappers).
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


def measure(reps=3):
    from fmpy import extract, read_model_description, simulate_fmu

    import fmuutil

    if not FMU.exists():
        raise SystemExit(f"{FMU} missing: run `cargo run -p packaging --release` with the same CARGO_TARGET_DIR")
    md = read_model_description(str(FMU))
    d = extract(str(FMU))
    ex = md.defaultExperiment
    start, stop, h = float(ex.startTime), float(ex.stopTime), float(ex.stepSize)
    steps = int(round((stop - start) / h))

    totals = []
    for _ in range(reps):
        t0 = time.perf_counter()
        res = simulate_fmu(d, model_description=md)
        totals.append(time.perf_counter() - t0)
    n_outputs = len(res.dtype.names) - 1
    rows = len(res)

    per_call, bare = [], []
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
        per_call.append(calls)
        inst.free()
    in_dostep = statistics.median(sum(c) for c in per_call) * 1e-9
    all_calls = sorted(x for c in per_call for x in c)
    # The timer pair alone (included in every per-call figure), for scale.
    timer = []
    for _ in range(10000):
        a = ns()
        timer.append(ns() - a)
    return dict(
        steps=steps,
        outputs_recorded=n_outputs,
        rows_recorded=rows,
        simulate_fmu_s=statistics.median(totals),
        simulate_fmu_runs_s=totals,
        in_dostep_s=in_dostep,
        bare_loop_s=statistics.median(bare),
        dostep_median_us=all_calls[len(all_calls) // 2] * 1e-3,
        dostep_p99_us=all_calls[int(len(all_calls) * 0.99)] * 1e-3,
        timer_pair_us=statistics.median(timer) * 1e-3,
    )


if __name__ == "__main__":
    m = measure()
    for k, v in m.items():
        print(f"{k}: {v}")
