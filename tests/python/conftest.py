"""Shared fixtures: locate (or build) the packaged FMU once per session.

The Makefile builds the FMU before pytest runs; the fixture builds it too when
it is missing, so `pytest tests/python` also works on its own.
"""

import os
import pathlib
import shutil
import subprocess
import tempfile

import pytest
from fmpy import extract, read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The packaging tool writes into <cargo target dir>/fmu.
FMU_DIR = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "fmu"


def _fmu(identifier: str) -> pathlib.Path:
    path = FMU_DIR / f"{identifier}.fmu"
    if not path.exists():
        subprocess.run(["cargo", "run", "-q", "-p", "packaging", "--release"], cwd=ROOT, check=True)
    assert path.exists(), f"packaging did not produce {path}"
    return path


@pytest.fixture(scope="session")
def beam_fmu() -> pathlib.Path:
    return _fmu("MovingCantileverBeam")


@pytest.fixture(scope="session")
def beam_md(beam_fmu):
    return read_model_description(str(beam_fmu))


@pytest.fixture(scope="session")
def beam_dir(beam_fmu):
    d = tempfile.mkdtemp(prefix="mcb-")
    extract(str(beam_fmu), d)
    yield d
    shutil.rmtree(d, ignore_errors=True)
