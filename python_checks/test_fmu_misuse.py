"""The misuse table of tests/fmi_misuse.rs, driven through fmpy's low-level API
(fmpy.fmi2.FMU2Slave and its fmi2* function attributes) on the packaged FMU.

Every case runs in a subprocess of its own (forked from pytest, which has not
loaded the FMU's library itself), so a crash of the FMU shows as a crashed case
(a signal) and not as a crashed test run. Rows that need an injected panic
(the Fatal state) exist only on the Rust side: there is no legal way to make the
FMU panic from outside.
"""

import ctypes
import json
import os
import re
import shutil
import signal
import tempfile
from ctypes import POINTER, byref, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p, create_string_buffer

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE

from conftest import FMU

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
NULL = "NULL"  # fmi2Instantiate returned NULL
INSTANCE = "instance"  # fmi2Instantiate returned an instance
T1 = 1e-3
# A step long enough for tau_ext at the end of its range to drive the vane through its stop.
SLAM = 0.2
U0 = 0.2
LAST_SUCCESSFUL_TIME = 2
NAN, INF = float("nan"), float("inf")


# Both FMUs (one library): the table runs on each; the linear joint's names follow ALIAS.
FMUS = [FMU, FMU.with_name("WaterLinearJoint.fmu")]

# Rotary names and their linear-joint counterparts where the physics is the same.
ALIAS = {"theta": "x", "omega": "v", "theta_0": "x_0", "omega_0": "v_0", "tau_ext": "F_ext", "load.M_x": "load.F_offset", "load.J": "load.m"}
# Rows about the rotary joint's own geometry (the linear joint's are in tests/fmi_misuse.rs).
ROTARY_ONLY = {"theta_min >= theta_max", "theta_0 = 10 rad, beyond the end stops", "admissible values"}


def localize(text, linear):
    """A message part with the rotary names replaced by the linear joint's (whole names only)."""
    if not linear:
        return text
    return re.sub(r"[A-Za-z0-9_.]+", lambda m: ALIAS.get(m.group(0), m.group(0)), text)


@pytest.fixture(scope="module", params=FMUS, ids=lambda p: p.stem)
def unpacked(request):
    path = request.param
    if not path.exists():
        pytest.fail(f"{path} missing: run cargo build --release && ./target/release/waterjoint package")
    tmp = tempfile.mkdtemp(prefix="wj-misuse-")
    unzipdir = extract(str(path), tmp)
    md = read_model_description(str(path))
    yield unzipdir, md
    shutil.rmtree(tmp, ignore_errors=True)


# ---------------------------------------------------------------------------
# The child side: one case, in a fresh process.


MESSAGES = []


def _log(env, name, status, category, message):
    MESSAGES.append({"status": status, "category": category.decode(), "text": message.decode("utf-8", "replace")})


_PY_LOGGER = fmi2CallbackLoggerTYPE(_log)


class Ctx:
    """An FMU2Slave with a collecting logger, and helpers for the raw fmi2* calls."""

    def __init__(self, unzipdir, md):
        self.md = md
        self.linear = md.coSimulation.modelIdentifier == "WaterLinearJoint"
        # the end of the external load's range: drives the joint through its stop
        self.slam = 1e7 if self.linear else 1e6
        self.vrs = {v.name: v.valueReference for v in md.modelVariables}
        self.starts = {v.name: v.start for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="misuse")
        # One logger per process: fmpy's native proxy (which formats the variadic message
        # before it reaches Python) keeps the Python logger in a global.
        self.messages = MESSAGES
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _PY_LOGGER
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(self.callbacks))
        self.c = None
        self.resources = (f"file://{unzipdir}/resources").encode()

    def call(self, name, *args):
        """The status of fmi2<name>(*args), also when fmpy raises for it."""
        try:
            return getattr(self.fmu, name)(*args)
        except FMICallException as e:
            return e.status

    def instantiate(self, name=b"misuse", kind=1, guid=None, resources=None, callbacks=True, logger=True):
        guid = self.md.guid.encode() if guid is None else guid
        cb = None
        if callbacks:
            cb = fmi2CallbackFunctions()
            cb.logger = self.callbacks.logger if logger else fmi2CallbackLoggerTYPE()
            cb = byref(cb)
        return self.fmu.fmi2Instantiate(name, kind, guid, resources, cb, 0, 0)

    # helpers
    def name(self, rotary):
        return ALIAS.get(rotary, rotary) if self.linear else rotary

    def vr(self, name):
        return self.vrs[self.name(name)]

    def start(self, name):
        return float(self.starts[self.name(name)])

    def set(self, name, value):
        return self.call("fmi2SetReal", self.c, (c_uint * 1)(self.vr(name)), 1, (c_double * 1)(value))

    def set_vr(self, vr, value):
        return self.call("fmi2SetReal", self.c, (c_uint * 1)(vr), 1, (c_double * 1)(value))

    def get_vr(self, vr):
        out = (c_double * 1)()
        status = self.call("fmi2GetReal", self.c, (c_uint * 1)(vr), 1, out)
        return status, out[0]

    def get(self, name):
        status, value = self.get_vr(self.vr(name))
        assert status == OK, (name, status, self.messages)
        return value

    def set_bool(self, vr, value):
        return self.call("fmi2SetBoolean", self.c, (c_uint * 1)(vr), 1, (c_int * 1)(value))

    def get_bool(self, vr):
        return self.call("fmi2GetBoolean", self.c, (c_uint * 1)(vr), 1, (c_int * 1)())

    def setup(self, tol=None, start=0.0, stop=None):
        return self.call("fmi2SetupExperiment", self.c, tol is not None, tol or 0.0, start, stop is not None, stop or 0.0)

    def enter(self):
        return self.call("fmi2EnterInitializationMode", self.c)

    def exit(self):
        return self.call("fmi2ExitInitializationMode", self.c)

    def step(self, t, h, no_set_prior=0):
        return self.call("fmi2DoStep", self.c, t, h, no_set_prior)

    def lst(self):
        t = c_double(NAN)
        status = self.call("fmi2GetRealStatus", self.c, LAST_SUCCESSFUL_TIME, byref(t))
        return status, t.value

    def outputs(self):
        names = [v.name for v in self.md.modelVariables if v.causality == "output"]
        vrs = (c_uint * len(names))(*[self.vr(n) for n in names])
        out = (c_double * len(names))()
        status = self.call("fmi2GetReal", self.c, vrs, len(names), out)
        assert status == OK, self.messages
        return list(out)

    def get_state(self):
        s = c_void_p()
        assert self.call("fmi2GetFMUstate", self.c, byref(s)) == OK
        return s

    def free_state(self, s):
        return self.call("fmi2FreeFMUstate", self.c, byref(s))

    def serialize(self, s):
        n = c_size_t()
        assert self.call("fmi2SerializedFMUstateSize", self.c, s, byref(n)) == OK
        buf = create_string_buffer(n.value)
        assert self.call("fmi2SerializeFMUstate", self.c, s, buf, n) == OK
        return buf.raw

    def deserialize(self, data):
        s = c_void_p()
        buf = create_string_buffer(data, len(data)) if data else None
        status = self.call("fmi2DeSerializeFMUstate", self.c, buf, len(data), byref(s))
        if s.value:
            self.free_state(s)
        return status


def fixture(ctx, state):
    if state == "NoInstance":
        return
    ctx.c = ctx.instantiate(resources=ctx.resources)
    assert ctx.c, ctx.messages
    assert ctx.set("u", U0) == OK
    if state == "Instantiated":
        return
    assert ctx.setup() == OK and ctx.enter() == OK
    if state == "Init":
        return
    assert ctx.exit() == OK and ctx.step(0.0, T1) == OK
    if state == "StepFailed":
        assert ctx.set("tau_ext", ctx.slam) == OK  # the end of its range: the joint goes through its stop
        assert ctx.step(T1, SLAM) == DISCARD
    elif state == "Terminated":
        assert ctx.call("fmi2Terminate", ctx.c) == OK
    elif state == "Error":
        assert ctx.step(T1, -1.0) == ERROR
    ctx.messages.clear()


def valid_state_bytes(ctx):
    s = ctx.get_state()
    data = ctx.serialize(s)
    ctx.free_state(s)
    return data


def exit_with(ctx, settings):
    for name, value in settings:
        assert ctx.set(name, value) == OK, name
    return ctx.exit()


def restore_saved(ctx, data):
    s = c_void_p()
    buf = create_string_buffer(data, len(data))
    assert ctx.call("fmi2DeSerializeFMUstate", ctx.c, buf, len(data), byref(s)) == OK
    status = ctx.call("fmi2SetFMUstate", ctx.c, s)
    ctx.free_state(s)
    return status


def illegal(state, call, run):
    return (state, call, "illegal call sequence", ERROR, ["illegal call sequence", call, f"state {PHASE[state]}"], run, None)


PHASE = {"Instantiated": "Instantiated", "Init": "InitializationMode", "StepComplete": "StepComplete", "StepFailed": "StepFailed", "Terminated": "Terminated", "Error": "Error"}

NP = None  # a NULL pointer argument


def u1(vr):
    return (c_uint * 1)(vr)


def d1(x=0.0):
    return (c_double * 1)(x)


def check_u(ctx):
    assert ctx.get("u") == U0


def check_finite(ctx):
    assert all(x == x and abs(x) != INF for x in ctx.outputs())


# (state, call, what, expected, log substrings, run(ctx) -> status, check(ctx) or None)
CASES = [
    # ---- illegal call sequences
    illegal("Init", "fmi2SetupExperiment", lambda x: x.setup()),
    illegal("StepComplete", "fmi2SetupExperiment", lambda x: x.setup()),
    illegal("Terminated", "fmi2SetupExperiment", lambda x: x.setup()),
    illegal("Init", "fmi2EnterInitializationMode", lambda x: x.enter()),
    illegal("StepComplete", "fmi2EnterInitializationMode", lambda x: x.enter()),
    illegal("Error", "fmi2EnterInitializationMode", lambda x: x.enter()),
    illegal("Instantiated", "fmi2ExitInitializationMode", lambda x: x.exit()),
    illegal("StepComplete", "fmi2ExitInitializationMode", lambda x: x.exit()),
    illegal("Instantiated", "fmi2DoStep", lambda x: x.step(0.0, 1e-3)),
    illegal("Init", "fmi2DoStep", lambda x: x.step(0.0, 1e-3)),
    illegal("StepFailed", "fmi2DoStep", lambda x: x.step(T1, 1e-3)),
    illegal("Terminated", "fmi2DoStep", lambda x: x.step(T1, 1e-3)),
    illegal("Error", "fmi2DoStep", lambda x: x.step(T1, 1e-3)),
    illegal("Instantiated", "fmi2Terminate", lambda x: x.call("fmi2Terminate", x.c)),
    illegal("Init", "fmi2Terminate", lambda x: x.call("fmi2Terminate", x.c)),
    illegal("Terminated", "fmi2Terminate", lambda x: x.call("fmi2Terminate", x.c)),
    illegal("Error", "fmi2Terminate", lambda x: x.call("fmi2Terminate", x.c)),
    illegal("Instantiated", "fmi2GetReal", lambda x: x.get_vr(10)[0]),
    illegal("Instantiated", "fmi2GetBoolean", lambda x: x.get_bool(0)),
    illegal("StepFailed", "fmi2SetReal", lambda x: x.set("u", 0.5)),
    illegal("Terminated", "fmi2SetReal", lambda x: x.set("u", 0.5)),
    illegal("Error", "fmi2SetReal", lambda x: x.set("u", 0.5)),
    illegal("Terminated", "fmi2SetBoolean", lambda x: x.set_bool(0, 1)),
    illegal("Error", "fmi2GetFMUstate", lambda x: x.call("fmi2GetFMUstate", x.c, byref(c_void_p()))),
    illegal("Instantiated", "fmi2GetRealStatus", lambda x: x.lst()[0]),
    illegal("Init", "fmi2GetRealStatus", lambda x: x.lst()[0]),
    illegal("Error", "fmi2GetStatus", lambda x: x.call("fmi2GetStatus", x.c, 0, byref(c_int()))),
    illegal("StepComplete", "fmi2CancelStep", lambda x: x.call("fmi2CancelStep", x.c)),
    illegal("Instantiated", "fmi2GetDirectionalDerivative", lambda x: x.call("fmi2GetDirectionalDerivative", x.c, NP, 0, NP, 0, NP, NP)),
    illegal("StepFailed", "fmi2SetRealInputDerivatives", lambda x: x.call("fmi2SetRealInputDerivatives", x.c, NP, 0, NP, NP)),
    illegal("Instantiated", "fmi2GetRealOutputDerivatives", lambda x: x.call("fmi2GetRealOutputDerivatives", x.c, NP, 0, NP, NP)),
    # ---- NULL instance
    ("NoInstance", "fmi2GetReal", "NULL instance", ERROR, [], lambda x: x.call("fmi2GetReal", None, u1(10), 1, d1()), None),
    ("NoInstance", "fmi2SetReal", "NULL instance", ERROR, [], lambda x: x.call("fmi2SetReal", None, u1(0), 1, d1(0.5)), None),
    ("NoInstance", "fmi2DoStep", "NULL instance", ERROR, [], lambda x: x.call("fmi2DoStep", None, 0.0, 1e-3, 0), None),
    ("NoInstance", "fmi2SetupExperiment", "NULL instance", ERROR, [], lambda x: x.call("fmi2SetupExperiment", None, 0, 0.0, 0.0, 0, 0.0), None),
    ("NoInstance", "fmi2Reset", "NULL instance", ERROR, [], lambda x: x.call("fmi2Reset", None), None),
    ("NoInstance", "fmi2GetFMUstate", "NULL instance", ERROR, [], lambda x: x.call("fmi2GetFMUstate", None, byref(c_void_p())), None),
    ("NoInstance", "fmi2GetRealStatus", "NULL instance", ERROR, [], lambda x: x.call("fmi2GetRealStatus", None, 2, byref(c_double())), None),
    ("NoInstance", "fmi2FreeInstance", "NULL instance is ignored", OK, [], lambda x: x.fmu.fmi2FreeInstance(None) or OK, None),
    ("NoInstance", "fmi2GetVersion", "needs no instance", OK, [], lambda x: OK if (x.fmu.fmi2GetVersion(), x.fmu.fmi2GetTypesPlatform()) == (b"2.0", b"default") else ERROR, None),
    # ---- NULL arrays with nvr > 0
    ("StepComplete", "fmi2GetReal", "vr NULL, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2GetReal", x.c, NP, 1, d1()), None),
    ("StepComplete", "fmi2GetReal", "value NULL, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2GetReal", x.c, u1(10), 1, NP), None),
    ("StepComplete", "fmi2SetReal", "vr NULL, nvr = 2", ERROR, ["NULL"], lambda x: x.call("fmi2SetReal", x.c, NP, 2, (c_double * 2)(0.1, 0.2)), None),
    ("StepComplete", "fmi2SetReal", "value NULL, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2SetReal", x.c, u1(0), 1, NP), None),
    ("StepComplete", "fmi2GetBoolean", "NULL arrays, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2GetBoolean", x.c, NP, 1, NP), None),
    ("Instantiated", "fmi2SetBoolean", "value NULL, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2SetBoolean", x.c, u1(0), 1, NP), None),
    ("StepComplete", "fmi2GetInteger", "NULL arrays, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2GetInteger", x.c, NP, 1, NP), None),
    ("StepComplete", "fmi2SetInteger", "NULL arrays, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2SetInteger", x.c, NP, 1, NP), None),
    ("StepComplete", "fmi2GetString", "NULL arrays, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2GetString", x.c, NP, 1, NP), None),
    ("StepComplete", "fmi2SetString", "NULL arrays, nvr = 1", ERROR, ["NULL"], lambda x: x.call("fmi2SetString", x.c, NP, 1, NP), None),
    ("StepComplete", "fmi2SetDebugLogging", "categories NULL, n = 1", ERROR, ["NULL"], lambda x: x.call("fmi2SetDebugLogging", x.c, 1, 1, NP), None),
    ("StepComplete", "fmi2SetDebugLogging", "a category name NULL", ERROR, ["NULL"], lambda x: x.call("fmi2SetDebugLogging", x.c, 1, 1, (c_char_p * 1)(None)), None),
    # ---- nvr = 0
    ("StepComplete", "fmi2GetReal", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2GetReal", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2SetReal", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2SetReal", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2GetBoolean", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2GetBoolean", x.c, NP, 0, NP), None),
    ("Instantiated", "fmi2SetBoolean", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2SetBoolean", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2GetInteger", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2GetInteger", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2SetInteger", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2SetInteger", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2GetString", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2GetString", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2SetString", "nvr = 0, NULL arrays", OK, [], lambda x: x.call("fmi2SetString", x.c, NP, 0, NP), None),
    ("StepComplete", "fmi2SetDebugLogging", "n = 0, NULL categories: all", OK, [], lambda x: x.call("fmi2SetDebugLogging", x.c, 1, 0, NP), None),
    # ---- unknown value references and wrong types
    ("StepComplete", "fmi2GetReal", "unknown vr 9999", ERROR, ["unknown Real value reference 9999"], lambda x: x.get_vr(9999)[0], None),
    ("StepComplete", "fmi2SetReal", "unknown vr 5 (gap)", ERROR, ["unknown Real value reference 5"], lambda x: x.set_vr(5, 1.0), None),
    ("StepComplete", "fmi2GetReal", "valid then unknown vr", ERROR, ["value reference 4242"], lambda x: x.call("fmi2GetReal", x.c, (c_uint * 2)(10, 4242), 2, (c_double * 2)()), None),
    ("StepComplete", "fmi2GetBoolean", "vr 10 is Real theta", ERROR, ["10", "'theta'", "wrong type"], lambda x: x.get_bool(10), None),
    ("Instantiated", "fmi2SetBoolean", "vr 102 is Real valve.f_n", ERROR, ["'valve.f_n'", "wrong type"], lambda x: x.set_bool(102, 1), None),
    ("StepComplete", "fmi2GetInteger", "vr 10 is Real theta", ERROR, ["not an Integer variable", "'theta'", "wrong type"], lambda x: x.call("fmi2GetInteger", x.c, u1(10), 1, (c_int * 1)()), None),
    ("Instantiated", "fmi2SetInteger", "coupling = 2 out of range", ERROR, ["coupling = 2", "out of range"], lambda x: x.call("fmi2SetInteger", x.c, u1(0), 1, (c_int * 1)(2)), None),
    ("StepComplete", "fmi2SetString", "no String variables", ERROR, ["not a String variable", "'omega'"], lambda x: x.call("fmi2SetString", x.c, u1(11), 1, (c_char_p * 1)(b"x")), None),
    ("StepComplete", "fmi2SetDebugLogging", "unknown category", ERROR, ["logBogus", "logEvents"], lambda x: x.call("fmi2SetDebugLogging", x.c, 1, 1, (c_char_p * 1)(b"logBogus")), None),
    ("StepComplete", "fmi2SetDebugLogging", "known category", OK, [], lambda x: x.call("fmi2SetDebugLogging", x.c, 1, 2, (c_char_p * 2)(b"logEvents", b"logAll")), None),
    # ---- what may be set when
    ("StepComplete", "fmi2SetReal", "an output", ERROR, ["theta", "output"], lambda x: x.set("theta", 0.0), None),
    ("StepComplete", "fmi2SetReal", "fixed parameter after init", ERROR, ["valve.f_n", "fixed parameter"], lambda x: x.set("valve.f_n", 60.0), lambda x: x.get("valve.f_n") == x.start("valve.f_n") or pytest.fail("changed")),
    ("StepComplete", "fmi2SetReal", "fixed start value after init", ERROR, ["theta_0", "fixed parameter"], lambda x: x.set("theta_0", 0.5), None),
    ("StepComplete", "fmi2SetBoolean", "fixed Boolean after init", ERROR, ["explicit_start_pressures", "fixed parameter"], lambda x: x.set_bool(0, 1), None),
    ("StepComplete", "fmi2SetReal", "tunable parameter after init", OK, [], lambda x: x.set("load.M_x", 100.0), lambda x: x.get("load.M_x") == 100.0 or pytest.fail("not set")),
    ("StepComplete", "fmi2SetReal", "input after init", OK, [], lambda x: x.set("u", -0.4), lambda x: x.get("u") == -0.4 or pytest.fail("not set")),
    ("Instantiated", "fmi2SetReal", "fixed parameter before init", OK, [], lambda x: x.set("valve.f_n", 60.0), None),
    ("Init", "fmi2SetReal", "start value in init mode", OK, [], lambda x: x.set("theta_0", 0.5), lambda x: x.get("theta") == 0.5 or pytest.fail("outputs do not follow")),
    ("Init", "fmi2SetBoolean", "fixed Boolean in init mode", OK, [], lambda x: x.set_bool(0, 1), None),
    ("StepComplete", "fmi2SetInteger", "fixed Integer after init", ERROR, ["coupling", "fixed parameter"], lambda x: x.call("fmi2SetInteger", x.c, u1(0), 1, (c_int * 1)(1)), None),
    ("Init", "fmi2SetInteger", "fixed Integer in init mode", OK, [], lambda x: x.call("fmi2SetInteger", x.c, u1(0), 1, (c_int * 1)(1)), None),
    # ---- NaN / Inf
    ("StepComplete", "fmi2SetReal", "input u = NaN", ERROR, ["u = NaN", "not finite"], lambda x: x.set("u", NAN), check_u),
    ("StepComplete", "fmi2SetReal", "input u = +Inf", ERROR, ["u = inf", "not finite"], lambda x: x.set("u", INF), check_u),
    ("StepComplete", "fmi2SetReal", "input tau_ext = -Inf", ERROR, ["tau_ext", "not finite"], lambda x: x.set("tau_ext", -INF), lambda x: x.get("tau_ext") == 0.0 or pytest.fail("changed")),
    ("StepComplete", "fmi2SetReal", "tunable load.M_x = NaN", ERROR, ["load.M_x", "not finite"], lambda x: x.set("load.M_x", NAN), lambda x: x.get("load.M_x") == x.start("load.M_x") or pytest.fail("changed")),
    ("Instantiated", "fmi2SetReal", "parameter valve.f_n = NaN", ERROR, ["valve.f_n", "not finite"], lambda x: x.set("valve.f_n", NAN), lambda x: x.get("valve.f_n") == x.start("valve.f_n") or pytest.fail("changed")),
    ("Init", "fmi2SetReal", "input p_S = +Inf", ERROR, ["p_S", "not finite"], lambda x: x.set("p_S", INF), lambda x: x.get("p_S") == 211e5 or pytest.fail("changed")),
    ("StepComplete", "fmi2SetReal", "u = 0.5 with tau_ext = NaN: all or nothing", ERROR, ["tau_ext"], lambda x: x.call("fmi2SetReal", x.c, (c_uint * 2)(x.vr("u"), x.vr("tau_ext")), 2, (c_double * 2)(0.5, NAN)), check_u),
    ("StepComplete", "fmi2SetReal", "input p_S = -1 below its min 0", ERROR, ["p_S = -1", "in [1000, 1000000000] Pa"], lambda x: x.set("p_S", -1.0), lambda x: x.get("p_S") == 211e5 or pytest.fail("changed")),
    # ---- out-of-range parameters at fmi2ExitInitializationMode
    ("Init", "fmi2ExitInitializationMode", "valve.f_n = -1", ERROR, ["valve.f_n = -1", "out of range", "in [0.01, 100000] Hz"], lambda x: exit_with(x, [("valve.f_n", -1.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "fluid.beta = 0", ERROR, ["fluid.beta = 0", "in [100000, "], lambda x: exit_with(x, [("fluid.beta", 0.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "friction.b_v = -5", ERROR, ["friction.b_v = -5", "in [0, "], lambda x: exit_with(x, [("friction.b_v", -5.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "theta_min >= theta_max", ERROR, ["actuator.theta_min", "< actuator.theta_max"], lambda x: exit_with(x, [("actuator.theta_min", 0.0), ("actuator.theta_max", 0.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "p_T below fluid.p_vap", ERROR, ["p_T = 1000", "fluid.p_vap"], lambda x: exit_with(x, [("p_T", 1000.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "theta_0 = 10 rad, beyond the end stops", ERROR, ["theta_0 = 10", "end stops [-2.35619449, 2.35619449]"], lambda x: exit_with(x, [("theta_0", 10.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "p_S not above p_T", ERROR, ["p_S", "> p_T"], lambda x: exit_with(x, [("p_S", 1e5)]), None),
    ("Init", "fmi2ExitInitializationMode", "p_A_0 below fluid.p_vap (explicit)", ERROR, ["p_A_0 = 100", "fluid.p_vap"], lambda x: x.set_bool(0, 1) or exit_with(x, [("p_A_0", 100.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "p_B_0 below its min 0", ERROR, ["p_B_0 = -1", "in [0, "], lambda x: exit_with(x, [("p_B_0", -1.0)]), None),
    ("Init", "fmi2ExitInitializationMode", "admissible values", OK, [], lambda x: exit_with(x, [("valve.f_n", 60.0), ("theta_0", -0.3), ("load.J", 2.0)]), lambda x: x.get("theta") == -0.3 or pytest.fail("theta")),
    # ---- fmi2SetupExperiment
    ("Instantiated", "fmi2SetupExperiment", "tolerance 0", ERROR, ["tolerance 0"], lambda x: x.call("fmi2SetupExperiment", x.c, 1, 0.0, 0.0, 0, 0.0), None),
    ("Instantiated", "fmi2SetupExperiment", "tolerance 1.5", ERROR, ["tolerance 1.5"], lambda x: x.setup(1.5), None),
    ("Instantiated", "fmi2SetupExperiment", "tolerance NaN", ERROR, ["tolerance NaN"], lambda x: x.setup(NAN), None),
    ("Instantiated", "fmi2SetupExperiment", "tolerance NaN but undefined", OK, [], lambda x: x.call("fmi2SetupExperiment", x.c, 0, NAN, 0.0, 0, NAN), None),
    ("Instantiated", "fmi2SetupExperiment", "startTime NaN", ERROR, ["startTime NaN"], lambda x: x.setup(None, NAN), None),
    ("Instantiated", "fmi2SetupExperiment", "stopTime < startTime", ERROR, ["stopTime 1"], lambda x: x.setup(None, 2.0, 1.0), None),
    ("Instantiated", "fmi2SetupExperiment", "tolerance 1e-8, start 2 s", OK, [], lambda x: x.setup(1e-8, 2.0), None),
    # ---- fmi2DoStep
    ("StepComplete", "fmi2DoStep", "h = 0", ERROR, ["communicationStepSize 0"], lambda x: x.step(T1, 0.0), None),
    ("StepComplete", "fmi2DoStep", "h < 0", ERROR, ["communicationStepSize -0.001"], lambda x: x.step(T1, -1e-3), None),
    ("StepComplete", "fmi2DoStep", "h = NaN", ERROR, ["communicationStepSize NaN"], lambda x: x.step(T1, NAN), None),
    ("StepComplete", "fmi2DoStep", "h = +Inf", ERROR, ["communicationStepSize inf"], lambda x: x.step(T1, INF), None),
    ("StepComplete", "fmi2DoStep", "current 0, FMU at T1", ERROR, ["currentCommunicationPoint 0", "0.001"], lambda x: x.step(0.0, 1e-3), None),
    ("StepComplete", "fmi2DoStep", "current ahead of the FMU", ERROR, ["currentCommunicationPoint 0.002"], lambda x: x.step(2e-3, 1e-3), None),
    ("StepComplete", "fmi2DoStep", "current NaN", ERROR, ["currentCommunicationPoint NaN"], lambda x: x.step(NAN, 1e-3), None),
    ("StepComplete", "fmi2DoStep", "p_T set below fluid.p_vap", ERROR, ["p_T", "fluid.p_vap"], lambda x: x.set("p_T", 1000.0) or x.step(T1, 1e-3), None),
    ("StepComplete", "fmi2DoStep", "a regular step", OK, [], lambda x: x.step(T1, 1e-3), lambda x: x.lst() == (OK, 2e-3) or pytest.fail(str(x.lst()))),
    ("StepComplete", "fmi2DoStep", "integrator failure: discard", DISCARD, ["cannot reach t = 0.201", "last good point"], lambda x: x.set("tau_ext", x.slam) or x.step(T1, SLAM), lambda x: (x.lst()[0] == OK and T1 <= x.lst()[1] < T1 + SLAM or pytest.fail(str(x.lst()))) and check_finite(x)),
    # ---- status inquiries
    ("StepComplete", "fmi2GetRealStatus", "fmi2LastSuccessfulTime", OK, [], lambda x: x.lst()[0], lambda x: x.lst() == (OK, T1) or pytest.fail("lst")),
    ("StepFailed", "fmi2GetRealStatus", "fmi2LastSuccessfulTime after discard", OK, [], lambda x: x.lst()[0], lambda x: T1 <= x.lst()[1] < T1 + SLAM or pytest.fail("lst")),
    ("StepComplete", "fmi2GetRealStatus", "value NULL", ERROR, ["NULL"], lambda x: x.call("fmi2GetRealStatus", x.c, 2, NP), None),
    ("StepComplete", "fmi2GetRealStatus", "kind not available", DISCARD, ["status kind 0"], lambda x: x.call("fmi2GetRealStatus", x.c, 0, byref(c_double())), None),
    ("StepComplete", "fmi2GetStatus", "fmi2DoStepStatus not available", DISCARD, ["not available"], lambda x: x.call("fmi2GetStatus", x.c, 0, byref(c_int())), None),
    ("StepFailed", "fmi2GetIntegerStatus", "not available", DISCARD, ["not available"], lambda x: x.call("fmi2GetIntegerStatus", x.c, 2, byref(c_int())), None),
    ("Terminated", "fmi2GetStringStatus", "not available", DISCARD, ["not available"], lambda x: x.call("fmi2GetStringStatus", x.c, 1, byref(c_char_p())), None),
    ("StepComplete", "fmi2GetBooleanStatus", "fmi2Terminated", OK, [], lambda x: x.call("fmi2GetBooleanStatus", x.c, 3, byref(c_int())), None),
    # ---- FMU states
    ("StepComplete", "fmi2GetFMUstate", "FMUstate pointer NULL", ERROR, ["NULL"], lambda x: x.call("fmi2GetFMUstate", x.c, NP), None),
    ("StepComplete", "fmi2SetFMUstate", "FMUstate NULL", ERROR, ["NULL or not a state"], lambda x: x.call("fmi2SetFMUstate", x.c, NP), None),
    ("StepComplete", "fmi2SetFMUstate", "not a state of this FMU", ERROR, ["not a state"], lambda x: x.call("fmi2SetFMUstate", x.c, ctypes.cast(create_string_buffer(4096), c_void_p)), None),
    ("StepComplete", "fmi2FreeFMUstate", "pointer NULL", OK, [], lambda x: x.call("fmi2FreeFMUstate", x.c, NP), None),
    ("StepComplete", "fmi2FreeFMUstate", "*FMUstate NULL", OK, [], lambda x: x.call("fmi2FreeFMUstate", x.c, byref(c_void_p())), None),
    ("StepComplete", "fmi2SerializedFMUstateSize", "size NULL", ERROR, ["size pointer is NULL"], lambda x: x.call("fmi2SerializedFMUstateSize", x.c, x.get_state(), NP), None),
    ("StepComplete", "fmi2SerializedFMUstateSize", "FMUstate NULL", ERROR, ["NULL or not a state"], lambda x: x.call("fmi2SerializedFMUstateSize", x.c, NP, byref(c_size_t())), None),
    ("StepComplete", "fmi2SerializeFMUstate", "buffer too small", ERROR, ["smaller than"], lambda x: x.call("fmi2SerializeFMUstate", x.c, x.get_state(), create_string_buffer(16), 16), None),
    ("StepComplete", "fmi2SerializeFMUstate", "buffer NULL", ERROR, ["NULL"], lambda x: x.call("fmi2SerializeFMUstate", x.c, x.get_state(), NP, 1 << 20), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "bytes NULL, size 100", ERROR, ["NULL"], lambda x: x.call("fmi2DeSerializeFMUstate", x.c, NP, 100, byref(c_void_p())), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "size 0", ERROR, ["too short"], lambda x: x.deserialize(b""), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "truncated", ERROR, ["truncated"], lambda x: x.deserialize(valid_state_bytes(x)[:-9]), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "one payload byte flipped", ERROR, ["corrupted"], lambda x: x.deserialize(flip(valid_state_bytes(x), 40)), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "other format version", ERROR, ["format version 5", "reads version 4"], lambda x: x.deserialize(with_version(valid_state_bytes(x), 5)), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "bad magic", ERROR, ["bad magic"], lambda x: x.deserialize(b"X" + valid_state_bytes(x)[1:]), None),
    ("StepComplete", "fmi2DeSerializeFMUstate", "valid bytes", OK, [], lambda x: x.deserialize(valid_state_bytes(x)), None),
    ("Instantiated", "fmi2GetFMUstate", "of an instantiated FMU", OK, [], lambda x: x.free_state(x.get_state()), None),
    ("Terminated", "fmi2GetFMUstate", "of a terminated FMU", OK, [], lambda x: x.free_state(x.get_state()), None),
    ("Error", "fmi2SetFMUstate", "restore a state saved before the error", OK, [], lambda x: restore_saved(x, SAVED[0]), lambda x: x.step(T1, 1e-3) == OK or pytest.fail("cannot step")),
    ("StepFailed", "fmi2SetFMUstate", "restore after a discard", OK, [], lambda x: restore_saved(x, SAVED[0]), lambda x: x.step(T1, 1e-3) == OK or pytest.fail("cannot step")),
    ("Terminated", "fmi2SetFMUstate", "restore after terminate", OK, [], lambda x: restore_saved(x, SAVED[0]), None),
    ("Error", "fmi2DeSerializeFMUstate", "allowed in Error", OK, [], lambda x: x.deserialize(SAVED[0]), None),
    # ---- calls that are legal in the later states
    ("Error", "fmi2Reset", "reset after an error", OK, [], lambda x: x.call("fmi2Reset", x.c), lambda x: x.setup() == OK or pytest.fail("not Instantiated")),
    ("StepFailed", "fmi2Reset", "reset after a discard", OK, [], lambda x: x.call("fmi2Reset", x.c), None),
    ("Terminated", "fmi2Reset", "reset after terminate", OK, [], lambda x: x.call("fmi2Reset", x.c), None),
    ("StepComplete", "fmi2Reset", "reset mid-run", OK, [], lambda x: x.call("fmi2Reset", x.c), None),
    ("Init", "fmi2Reset", "reset in init mode", OK, [], lambda x: x.call("fmi2Reset", x.c), None),
    ("StepFailed", "fmi2Terminate", "terminate after a discard", OK, [], lambda x: x.call("fmi2Terminate", x.c), None),
    ("StepComplete", "fmi2Terminate", "terminate", OK, [], lambda x: x.call("fmi2Terminate", x.c), None),
    ("Error", "fmi2GetReal", "inquire values in Error", OK, [], lambda x: x.get_vr(10)[0], None),
    ("StepFailed", "fmi2GetReal", "outputs after a discard", OK, [], lambda x: x.get_vr(12)[0], check_finite),
    ("Terminated", "fmi2GetReal", "outputs after terminate", OK, [], lambda x: x.get_vr(11)[0], None),
    ("Init", "fmi2GetReal", "outputs in init mode", OK, [], lambda x: x.get_vr(19)[0], check_finite),
    ("Error", "fmi2SetDebugLogging", "allowed in Error", OK, [], lambda x: x.call("fmi2SetDebugLogging", x.c, 0, 0, NP), None),
    # ---- capabilities the FMU does not have
    ("StepComplete", "fmi2GetDirectionalDerivative", "NULL arrays with counts > 0", ERROR, ["is NULL"], lambda x: x.call("fmi2GetDirectionalDerivative", x.c, NP, 1, NP, 1, NP, NP), None),
    ("StepComplete", "fmi2SetRealInputDerivatives", "canInterpolateInputs=false", ERROR, ["not supported"], lambda x: x.call("fmi2SetRealInputDerivatives", x.c, NP, 0, NP, NP), None),
    ("StepComplete", "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=0", ERROR, ["not supported"], lambda x: x.call("fmi2GetRealOutputDerivatives", x.c, NP, 0, NP, NP), None),
    # ---- fmi2Instantiate
    ("NoInstance", "fmi2Instantiate", "wrong GUID", NULL, ["GUID", "{00000000"], lambda x: x.instantiate(guid=b"{00000000-0000-0000-0000-000000000000}"), None),
    ("NoInstance", "fmi2Instantiate", "GUID NULL", NULL, ["GUID is NULL"], lambda x: x.fmu.fmi2Instantiate(b"x", 1, None, None, byref(x.callbacks), 0, 0), None),
    ("NoInstance", "fmi2Instantiate", "ModelExchange", INSTANCE, [], lambda x: x.instantiate(kind=0), None),
    ("NoInstance", "fmi2Instantiate", "fmuType 7", NULL, ["fmuType 7"], lambda x: x.instantiate(kind=7), None),
    ("NoInstance", "fmi2Instantiate", "empty instance name", NULL, ["instanceName"], lambda x: x.instantiate(name=b""), None),
    ("NoInstance", "fmi2Instantiate", "instance name NULL", NULL, ["instanceName"], lambda x: x.instantiate(name=None), None),
    ("NoInstance", "fmi2Instantiate", "callbacks NULL", NULL, [], lambda x: x.instantiate(callbacks=False), None),
    ("NoInstance", "fmi2Instantiate", "logger NULL", NULL, [], lambda x: x.instantiate(logger=False), None),
    ("NoInstance", "fmi2Instantiate", "resources file:///", INSTANCE, [], lambda x: x.instantiate(resources=b"file:///tmp/wj/resources"), None),
    ("NoInstance", "fmi2Instantiate", "resources file:/", INSTANCE, [], lambda x: x.instantiate(resources=b"file:/tmp/wj/resources"), None),
    ("NoInstance", "fmi2Instantiate", "resources percent-encoded", INSTANCE, [], lambda x: x.instantiate(resources=b"file:///tmp/my%20fmus/Water%4AJoint/resources"), None),
    ("NoInstance", "fmi2Instantiate", "resources not a file URI: not needed, accepted", INSTANCE, [], lambda x: x.instantiate(resources=b"http://example.com/resources"), None),
    ("NoInstance", "fmi2Instantiate", "resources NULL", INSTANCE, [], lambda x: x.instantiate(resources=None), None),
    ("NoInstance", "fmi2Instantiate", "resources as fmpy passes them", INSTANCE, [], lambda x: x.instantiate(resources=x.resources), None),
]

SAVED = []  # serialized state of a StepComplete fixture, made in the child before the case


def flip(data, i):
    return data[:i] + bytes([data[i] ^ 0x20]) + data[i + 1 :]


def with_version(data, version):
    return data[:8] + version.to_bytes(4, "little") + data[12:]


def run_case_in_child(unzipdir, md, case):
    """Runs one case; returns a dict (in the forked child)."""
    state, call, what, expect, log, run, check = case
    ctx = Ctx(unzipdir, md)
    # A state saved at T1 by another instance, for the restore cases.
    helper = Ctx(unzipdir, md)
    fixture(helper, "StepComplete")
    SAVED.append(valid_state_bytes(helper))
    fixture(ctx, state)
    MESSAGES.clear()
    result = run(ctx)
    if expect in (NULL, INSTANCE):
        got = INSTANCE if result else NULL
        if result:
            ctx.fmu.fmi2FreeInstance(result)
    else:
        got = result
    problem = None
    if got == expect and check is not None:
        try:
            check(ctx)
        except BaseException as e:  # noqa: BLE001 - reported to the parent
            problem = f"follow-up check failed: {e!r}"
    return {"got": got, "messages": ctx.messages, "problem": problem}


def in_subprocess(fn, *args):
    """Runs fn(*args) in a forked child; returns (result dict or None, how the child ended)."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        try:
            out = json.dumps(fn(*args))
            code = 0
        except BaseException as e:  # noqa: BLE001
            out = json.dumps({"exception": repr(e)})
            code = 3
        with os.fdopen(w, "w") as f:
            f.write(out)
        os._exit(code)
    os.close(w)
    with os.fdopen(r) as f:
        text = f.read()
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return None, f"crashed with signal {signal.Signals(os.WTERMSIG(status)).name}"
    return (json.loads(text) if text else None), f"exit {os.WEXITSTATUS(status)}"


def case_id(case):
    state, call, what = case[:3]
    return f"{call}[{state}]-{what}".replace(" ", "_")


def test_table_has_the_rust_rows():
    """At least 60 rows, as the Rust table; every row in Python is one there too."""
    assert len(CASES) >= 60
    rust = (FMU.parent.parent / "tests" / "fmi_misuse.rs").read_text()
    for state, call, what, *_ in CASES:
        assert f'"{call}"' in rust, call
        if what != "illegal call sequence" and what != "resources as fmpy passes them":
            assert f'"{what}"' in rust, f"{what!r} is not a row of tests/fmi_misuse.rs"


@pytest.mark.parametrize("case", CASES, ids=[case_id(c) for c in CASES])
def test_misuse(unpacked, case):
    unzipdir, md = unpacked
    state, call, what, expect, log, run, check = case
    linear = md.coSimulation.modelIdentifier == "WaterLinearJoint"
    if linear and what in ROTARY_ONLY:
        pytest.skip("a row of the rotary joint's geometry")
    log = [localize(p, linear) for p in log]
    result, ended = in_subprocess(run_case_in_child, unzipdir, md, case)
    assert result is not None and "exception" not in (result or {}), f"{call} in {state} ({what}): child {ended}: {result}"
    assert ended == "exit 0", ended
    assert result["got"] == expect, f"{call} in {state} ({what}): got {result['got']}, expected {expect}; log {result['messages']}"
    texts = [m["text"] for m in result["messages"]]
    if log:
        assert any(all(p in t for p in log) for t in texts), f"no message contains all of {log}: {texts}"
    if isinstance(expect, int) and expect != OK and state != "NoInstance":
        assert any(m["status"] == expect for m in result["messages"]), f"no message with status {expect}: {result['messages']}"
    assert result["problem"] is None, result["problem"]


def _serialize_in_child(unzipdir, md):
    ctx = Ctx(unzipdir, md)
    fixture(ctx, "StepComplete")
    for k in range(100):
        assert ctx.set("u", 0.5 if k % 30 < 15 else -0.2) == OK
        assert ctx.step(T1 + k * 1e-3, 1e-3) == OK
    data = valid_state_bytes(ctx)
    trace = []
    for k in range(100, 300):
        assert ctx.set("u", 0.3) == OK
        assert ctx.step(ctx.lst()[1], 1e-3) == OK
        trace.append([x.hex() for x in ctx.outputs()])
    return {"state": data.hex(), "trace": trace}


def _restore_in_child(unzipdir, md, state_hex):
    ctx = Ctx(unzipdir, md)
    ctx.c = ctx.instantiate(resources=ctx.resources)
    data = bytes.fromhex(state_hex)
    assert restore_saved(ctx, data) == OK, ctx.messages
    trace = []
    for k in range(100, 300):
        assert ctx.set("u", 0.3) == OK
        assert ctx.step(ctx.lst()[1], 1e-3) == OK
        trace.append([x.hex() for x in ctx.outputs()])
    return {"trace": trace}


def test_state_serialized_in_one_process_restores_in_another(unpacked):
    unzipdir, md = unpacked
    first, ended = in_subprocess(_serialize_in_child, unzipdir, md)
    assert first and "exception" not in first, (ended, first)
    second, ended = in_subprocess(_restore_in_child, unzipdir, md, first["state"])
    assert second and "exception" not in second, (ended, second)
    assert second["trace"] == first["trace"], "the other process continues bit-identically"
