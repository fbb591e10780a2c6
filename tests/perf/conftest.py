"""Fixtures of the performance checks: the packaged FMU (extracted once)."""

import os
import pathlib
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent
sys.path[:0] = [str(HERE), str(HERE.parent / "python")]


@pytest.fixture(scope="session")
def fmu():
    from fmpy import extract, read_model_description

    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", HERE.parents[1] / "target"))
    path = target / "fmu" / "MovingCantileverBeam.fmu"
    if not path.exists():
        pytest.skip(f"{path} not built (cargo run -p packaging --release)")
    return extract(str(path)), read_model_description(str(path))


def fmu_fd_omegas(fmu, intervals):
    """beam.omega1..5 of the FMU with model.discretization = fd and `intervals` (0 = 1/600 m)."""
    import fmuutil

    d, md = fmu
    inst = fmuutil.Instance(md, d)
    try:
        inst.set_values({"model.discretization": "fd", "model.elements": intervals})
        inst.initialize(0.0, 4.0)
        return np.array([inst.get(f"beam.omega{k}") for k in range(1, 6)])
    finally:
        inst.free()
