"""The FMI 3.0 Co-Simulation FMUs (target/fmu/fmi3/) against the FMI 2.0 ones: validation, the
same results bit for bit through fmpy, and the FMI 3.0 glue's refusals of bad calls through
ctypes (fmi3FunctionTypes.h signatures, the log callback recording every message)."""

import ctypes
import pathlib
import shutil
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, _fmu

MODELS = ["MovingCantileverBeam", "ServoAxis"]
EXAMPLE2 = {"planner.y0": "1 + 10*t^2*exp(-2*t)"}
FMI3_OK, FMI3_WARNING, FMI3_DISCARD, FMI3_ERROR = 0, 1, 2, 3
TIME_VR = 1000000


def fmi3_fmu(model):
    _fmu(model)
    path = FMU_DIR / "fmi3" / f"{model}.fmu"
    assert path.exists(), f"packaging did not produce {path}"
    return path


@pytest.mark.parametrize("model", MODELS)
def test_fmi3_fmu_validates(model):
    path = fmi3_fmu(model)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    md2 = read_model_description(str(_fmu(model)))
    assert md.fmiVersion == "3.0"
    assert md.instantiationToken == md2.guid
    assert md.coSimulation is not None and md.modelExchange is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    independent = [v for v in md.modelVariables if v.causality == "independent"]
    assert [(v.name, v.valueReference) for v in independent] == [("time", TIME_VR)]
    # every FMI 2.0 variable, with the same value reference, type, causality and start, except
    # the shape points, which are the elements of the arrays shape.w and shape.v (11 each)
    types = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}
    three = {v.name: v for v in md.modelVariables}
    arrays = {n: v for n, v in three.items() if v.dimensions}
    declared = 1
    for v in md2.modelVariables:
        w = three.get(v.name) or arrays.get(array_name(v.name))
        assert w is not None, v.name
        assert (w.type, w.causality, w.variability, w.initial, w.unit) == (
            types[v.type], v.causality, v.variability, v.initial, v.unit), v.name
        if w.dimensions:
            assert w.name == array_name(v.name) and v.name not in three
            continue
        declared += 1
        assert w.valueReference == v.valueReference, v.name
        assert str(w.start) == str(v.start), v.name
    expected_arrays = {"shape.w": 11, "shape.v": 11} if model == "MovingCantileverBeam" else {}
    assert {n: int(v.dimensions[0].start) for n, v in arrays.items()} == expected_arrays
    assert len(three) == declared + len(arrays)


def array_name(scalar):
    """`shape.w3` -> `shape.w`: the FMI 3.0 array that holds an FMI 2.0 shape point."""
    for a in ("shape.w", "shape.v"):
        if scalar.startswith(a) and scalar[len(a):].isdigit():
            return a
    return None


def outputs_of(model):
    md = read_model_description(str(_fmu(model)))
    return [v.name for v in md.modelVariables if v.causality == "output"]


def servo_reference():
    """A ramp of the servo's position reference to 0.1 m over 0.5 s (fmpy interpolates it
    linearly and sets it at every communication point, in FMI 2.0 and 3.0 alike)."""
    return np.array([(0.0, 0.0), (0.5, 0.1), (4.0, 0.1)], dtype=[("time", float), ("ref.position", float)])


@pytest.mark.parametrize(
    "model,start_values",
    [("MovingCantileverBeam", {}), ("MovingCantileverBeam", EXAMPLE2), ("ServoAxis", {})],
    ids=["beam-default", "beam-example2", "servo-ramp"],
)
def test_fmi3_equals_fmi2_bitwise(model, start_values):
    outs = outputs_of(model)
    signal = servo_reference() if model == "ServoAxis" else None
    r2 = simulate_fmu(str(_fmu(model)), start_values=dict(start_values), input=signal, output=outs,
                      output_interval=1e-3)
    outs3 = sorted({array_name(n) or n for n in outs})
    r3 = simulate_fmu(str(fmi3_fmu(model)), start_values=dict(start_values), input=signal, output=outs3,
                      output_interval=1e-3)
    assert len(r2) == len(r3) > 1000
    assert r2["time"].tobytes() == r3["time"].tobytes()
    moving = 0
    for n in outs:
        a = np.asarray(r2[n])
        if array_name(n):
            b = np.ascontiguousarray(np.asarray(r3[array_name(n)])[:, int(n[len(array_name(n)):])])
        else:
            b = np.asarray(r3[n])
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), n
        moving += int(np.ptp(a.astype(float)) > 0)
    print(f"{model} {start_values}: {len(outs)} outputs x {len(r2)} points bitwise equal, "
          f"{moving} of them vary")
    assert moving >= min(4, len(outs) - 1)


# --- the C ABI, through ctypes -------------------------------------------------------------

LOG = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_char_p)
VR = ctypes.c_uint32
SZ = ctypes.c_size_t
B = ctypes.c_bool
P = ctypes.c_void_p


class Lib:
    """The FMI 3.0 library of one FMU with the signatures the tests call and a recording logger."""

    def __init__(self, model):
        self.dir = tempfile.mkdtemp(prefix="fmi3-")
        path = fmi3_fmu(model)
        extract(str(path), self.dir)
        self.md = read_model_description(str(path))
        self.dll = ctypes.CDLL(str(pathlib.Path(self.dir) / "binaries" / "x86_64-linux" / f"{model}.so"))
        self.messages = []

        def log(_env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.log = LOG(log)
        d = self.dll
        d.fmi3InstantiateCoSimulation.restype = P
        d.fmi3InstantiateCoSimulation.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, B, B, B, B,
                                                  ctypes.POINTER(VR), SZ, P, LOG, P]
        d.fmi3InstantiateModelExchange.restype = P
        d.fmi3InstantiateModelExchange.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, B, B, P, LOG]
        d.fmi3FreeInstance.argtypes = [P]
        d.fmi3FreeInstance.restype = None
        d.fmi3EnterInitializationMode.argtypes = [P, B, ctypes.c_double, ctypes.c_double, B, ctypes.c_double]
        for f in ("fmi3ExitInitializationMode", "fmi3EnterStepMode", "fmi3Terminate", "fmi3Reset",
                  "fmi3EnterEventMode", "fmi3EnterContinuousTimeMode"):
            getattr(d, f).argtypes = [P]
        d.fmi3DoStep.argtypes = [P, ctypes.c_double, ctypes.c_double, B, ctypes.POINTER(B), ctypes.POINTER(B),
                                 ctypes.POINTER(B), ctypes.POINTER(ctypes.c_double)]
        d.fmi3GetFloat64.argtypes = [P, ctypes.POINTER(VR), SZ, ctypes.POINTER(ctypes.c_double), SZ]
        d.fmi3SetFloat64.argtypes = [P, ctypes.POINTER(VR), SZ, ctypes.POINTER(ctypes.c_double), SZ]
        d.fmi3GetFloat32.argtypes = [P, ctypes.POINTER(VR), SZ, ctypes.POINTER(ctypes.c_float), SZ]
        d.fmi3GetFMUState.argtypes = [P, ctypes.POINTER(P)]
        d.fmi3SetFMUState.argtypes = [P, P]
        d.fmi3FreeFMUState.argtypes = [P, ctypes.POINTER(P)]
        d.fmi3SerializedFMUStateSize.argtypes = [P, P, ctypes.POINTER(SZ)]
        d.fmi3SerializeFMUState.argtypes = [P, P, ctypes.POINTER(ctypes.c_uint8), SZ]
        d.fmi3DeserializeFMUState.argtypes = [P, ctypes.POINTER(ctypes.c_uint8), SZ, ctypes.POINTER(P)]
        d.fmi3GetVersion.restype = ctypes.c_char_p

    def instantiate(self, token=None, event_mode=False):
        token = self.md.instantiationToken if token is None else token
        return self.dll.fmi3InstantiateCoSimulation(b"inst", token.encode(), None, False, False, event_mode, False,
                                                    None, 0, None, self.log, None)

    def vr(self, name):
        return next(v.valueReference for v in self.md.modelVariables if v.name == name)

    def get(self, c, names, n_values=None):
        vrs = (VR * len(names))(*[self.vr(n) if isinstance(n, str) else n for n in names])
        out = (ctypes.c_double * len(names))()
        status = self.dll.fmi3GetFloat64(c, vrs, len(names), out, len(names) if n_values is None else n_values)
        return status, list(out)

    def step(self, c, t, h):
        flags = [B(True), B(True), B(True)]
        last = ctypes.c_double(-1.0)
        status = self.dll.fmi3DoStep(c, t, h, True, *[ctypes.byref(f) for f in flags], ctypes.byref(last))
        return status, [f.value for f in flags], last.value

    def initialized(self):
        c = self.instantiate()
        assert c
        assert self.dll.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == FMI3_OK
        assert self.dll.fmi3ExitInitializationMode(c) == FMI3_OK
        return c

    def errors_since(self, k):
        return [m for m in self.messages[k:] if m[0] == FMI3_ERROR]

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture(scope="module")
def beam3():
    lib = Lib("MovingCantileverBeam")
    yield lib
    lib.close()


def test_version_and_a_normal_run(beam3):
    d = beam3.dll
    assert d.fmi3GetVersion() == b"3.0"
    c = beam3.initialized()
    st, flags, last = beam3.step(c, 0.0, 1e-3)
    assert (st, flags, last) == (FMI3_OK, [False, False, False], 1e-3)
    st, (t, tip) = beam3.get(c, [TIME_VR, "tip.position"])
    assert st == FMI3_OK and t == 1e-3 and np.isfinite(tip)
    assert d.fmi3Terminate(c) == FMI3_OK
    d.fmi3FreeInstance(c)
    assert beam3.errors_since(0) == []


def test_null_instance_returns_error(beam3):
    d = beam3.dll
    for f in ("fmi3ExitInitializationMode", "fmi3EnterStepMode", "fmi3Terminate", "fmi3Reset",
              "fmi3EnterEventMode", "fmi3EnterContinuousTimeMode"):
        assert getattr(d, f)(None) == FMI3_ERROR, f
    assert d.fmi3EnterInitializationMode(None, False, 0.0, 0.0, False, 0.0) == FMI3_ERROR
    assert beam3.step(None, 0.0, 1e-3)[0] == FMI3_ERROR
    assert beam3.get(None, ["tip.position"])[0] == FMI3_ERROR
    d.fmi3FreeInstance(None)


def test_wrong_state_and_bad_arguments_return_error_with_a_log(beam3):
    d = beam3.dll
    c = beam3.instantiate()
    assert c

    def refused(call, needle):
        k = len(beam3.messages)
        assert call() == FMI3_ERROR
        errors = beam3.errors_since(k)
        assert len(errors) == 1 and needle in errors[0][2], (needle, errors)
        assert errors[0][1] == "logStatusError"

    # Instantiated: no step, no exit of initialization, no Step Mode
    refused(lambda: beam3.step(c, 0.0, 1e-3)[0], "fmi3DoStep: Illegal call sequence")
    refused(lambda: d.fmi3ExitInitializationMode(c), "fmi3ExitInitializationMode: Illegal call sequence")
    refused(lambda: d.fmi3EnterStepMode(c), "fmi3EnterStepMode: Illegal call sequence")
    assert d.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0) == FMI3_OK
    refused(lambda: d.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0),
            "fmi3EnterInitializationMode: Illegal call sequence")
    assert d.fmi3ExitInitializationMode(c) == FMI3_OK
    # Step Mode: still no fmi3EnterStepMode (no Event Mode), no Event Mode, no ME function
    refused(lambda: d.fmi3EnterStepMode(c), "fmi3EnterStepMode: Illegal call sequence")
    refused(lambda: d.fmi3EnterEventMode(c), "fmi3EnterEventMode: Illegal call sequence")
    refused(lambda: d.fmi3EnterContinuousTimeMode(c), "fmi3EnterContinuousTimeMode: Illegal call sequence")
    one = (VR * 1)(beam3.vr("tip.position"))
    refused(lambda: d.fmi3GetFloat32(c, one, 1, (ctypes.c_float * 1)(), 1), "fmi3GetFloat32")
    # arguments: arrays counts, NULL pointers, unknown references, time, the step's flags
    refused(lambda: beam3.get(c, ["tip.position"], n_values=2)[0], "nValues = 2")
    refused(lambda: d.fmi3GetFloat64(c, one, 1, None, 1), "argument values is NULL")
    # arrays: nValues counts the elements; the elements' FMI 2.0 references are not FMI 3.0 ones
    refused(lambda: beam3.get(c, ["shape.w"], n_values=1)[0], "nValues = 1 differs from the 11 values")
    refused(lambda: beam3.get(c, [117])[0], "value reference 117 is an element of the array shape.w")
    mixed = (VR * 3)(beam3.vr("tip.position"), beam3.vr("shape.w"), beam3.vr("shape.v"))
    values = (ctypes.c_double * 23)(*([np.nan] * 23))
    assert d.fmi3GetFloat64(c, mixed, 3, values, 23) == FMI3_OK
    assert np.all(np.isfinite(list(values)))
    refused(lambda: beam3.get(c, [999999])[0], "unknown value reference 999999")
    refused(lambda: d.fmi3SetFloat64(c, (VR * 1)(TIME_VR), 1, (ctypes.c_double * 1)(1.0), 1), "time")
    last = ctypes.c_double()
    refused(lambda: d.fmi3DoStep(c, 0.0, 1e-3, True, None, None, None, ctypes.byref(last)),
            "eventHandlingNeeded is NULL")
    refused(lambda: beam3.step(c, 0.5, 1e-3)[0], "communication point 0.5")
    # none of the refusals changed the instance: it steps on from t = 0
    assert beam3.step(c, 0.0, 1e-3)[0] == FMI3_OK
    assert beam3.get(c, [TIME_VR]) == (FMI3_OK, [1e-3])
    assert d.fmi3Terminate(c) == FMI3_OK
    refused(lambda: beam3.step(c, 1e-3, 1e-3)[0], "fmi3DoStep: Illegal call sequence")
    assert d.fmi3Reset(c) == FMI3_OK
    d.fmi3FreeInstance(c)


def test_refused_instantiations_log_and_return_null(beam3):
    d = beam3.dll
    k = len(beam3.messages)
    assert not beam3.instantiate(token="{00000000-0000-0000-0000-000000000000}")
    assert not beam3.instantiate(event_mode=True)
    assert not d.fmi3InstantiateModelExchange(b"me", b"{00000000-0000-0000-0000-000000000000}", None, False,
                                              False, None, beam3.log)
    texts = [m[2] for m in beam3.errors_since(k)]
    assert len(texts) == 3
    assert "wrong instantiationToken" in texts[0]
    assert "no Event Mode" in texts[1]
    assert "fmi3InstantiateModelExchange: wrong instantiationToken" in texts[2]
    me = d.fmi3InstantiateModelExchange(b"me", beam3.md.instantiationToken.encode(), None, False, False,
                                        None, beam3.log)
    assert me
    d.fmi3FreeInstance(me)


def test_fmu_state_round_trip_through_bytes(beam3):
    d = beam3.dll
    c = beam3.initialized()
    for k in range(100):
        assert beam3.step(c, k * 1e-3, 1e-3)[0] == FMI3_OK
    state = P()
    assert d.fmi3GetFMUState(c, ctypes.byref(state)) == FMI3_OK and state
    size = SZ()
    assert d.fmi3SerializedFMUStateSize(c, state, ctypes.byref(size)) == FMI3_OK and size.value > 0
    buf = (ctypes.c_uint8 * size.value)()
    assert d.fmi3SerializeFMUState(c, state, buf, size.value) == FMI3_OK
    names = ["tip.position", "base.force"]
    saved_time = beam3.get(c, [TIME_VR])[1]
    ahead = []
    for k in range(100, 200):
        assert beam3.step(c, k * 1e-3, 1e-3)[0] == FMI3_OK
        ahead.append(beam3.get(c, names)[1])
    assert beam3.get(c, [TIME_VR])[1] != saved_time
    restored = P()
    assert d.fmi3DeserializeFMUState(c, buf, size.value, ctypes.byref(restored)) == FMI3_OK
    assert d.fmi3SetFMUState(c, restored) == FMI3_OK
    assert beam3.get(c, [TIME_VR])[1] == saved_time
    again = []
    for k in range(100, 200):
        assert beam3.step(c, k * 1e-3, 1e-3)[0] == FMI3_OK
        again.append(beam3.get(c, names)[1])
    assert np.asarray(again).tobytes() == np.asarray(ahead).tobytes()
    # a corrupted state is refused with a log, the instance unchanged
    buf[len(buf) // 2] ^= 0xFF
    bad = P()
    k = len(beam3.messages)
    assert d.fmi3DeserializeFMUState(c, buf, size.value, ctypes.byref(bad)) == FMI3_ERROR
    assert beam3.errors_since(k) and not bad
    for s in (state, restored):
        assert d.fmi3FreeFMUState(c, ctypes.byref(s)) == FMI3_OK and not s
    d.fmi3FreeInstance(c)
