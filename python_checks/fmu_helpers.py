"""Shared helpers of the FMU checks: unzip once, look variables up, step an
FMU2Slave, read SSP parameter files, replay the spec's conformance vectors."""
import math
import pathlib
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from ctypes import byref

import numpy as np
from fmpy import calloc, free, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy

from conftest import FMU, DATA, ROOT

OUTPUTS = ["theta", "omega", "p_A", "p_B", "x_v", "tau_hyd", "tau_fric", "Q_A", "Q_B", "Q_S", "Q_T", "Q_L",
           "x_s", "dp_pilot"]
INPUTS = ["u", "tau_ext", "p_S", "p_T", "i"]
INITIALS = ["x_v_0", "p_A_0", "p_B_0", "theta_0", "omega_0"]
COMPARED = ["theta", "omega", "p_A", "p_B"]

# Spec v1 bounds at tolerance 1e-8 (per row); x10 for the vectors that reach the cavitation floor.
BOUNDS_1E8 = {"theta": 1e-6, "omega": 1e-5, "p_A": 100.0, "p_B": 100.0}

# Preset and settings of each conformance vector (spec table).
VECTORS = {
    "iha_valve_step": dict(preset="iha_tapwater", start={"theta_0": -1.5}, relax=10.0, closed_loop=False),
    "maestro_sine_gravity": dict(preset=None, start={}, relax=1.0, closed_loop=False),
    "maestro_load_steps": dict(preset=None, start={"load.M_x": 0.0, "theta_0": 0.5}, relax=10.0, closed_loop=False),
    "maestro_position_loop": dict(preset=None, start={}, relax=1.0, closed_loop=True),
}

SSV_NS = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}


LINEAR_FMU = ROOT / "fmu" / "WaterLinearJoint.fmu"
LINEAR_OUTPUTS = ["x", "v", "p_A", "p_B", "p_Sv", "x_v", "F_hyd", "F_fric", "Q_A", "Q_B", "Q_S", "Q_P", "Q_T", "Q_L", "Q_relief"]
LINEAR_INPUTS = ["u", "F_ext", "p_S", "p_T", "x_in", "v_in"]


def require_fmu():
    assert FMU.is_file(), f"{FMU} does not exist: build it with `cargo build --release && ./target/release/waterjoint package`"
    return FMU


def require_linear_fmu():
    assert LINEAR_FMU.is_file(), f"{LINEAR_FMU} does not exist: `cargo build --release && ./target/release/waterjoint package`"
    return LINEAR_FMU


def position_loop_command(t, theta, omega):
    """Controller of maestro_position_loop (spec): u_k = clamp(2.0*(ref(t_k) - theta_k) - 0.05*omega_k, -1, 1)."""
    ref = 0.0 if t < 0.2 - 1e-9 else (2.0 if t < 1.7 - 1e-9 else 1.0)
    return min(1.0, max(-1.0, 2.0 * (ref - theta) - 0.05 * omega))


class LogCapture:
    """FMI 2.0 callbacks whose logger records (status, category, message)."""

    def __init__(self):
        self.messages = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))

    def _log(self, env, instance_name, status, category, message):
        self.messages.append((status, (category or b"").decode("utf-8", "replace"),
                              (message or b"").decode("utf-8", "replace")))


class Fmu:
    """The packaged FMU, unzipped once, with its model description."""

    def __init__(self, path=None):
        self.path = pathlib.Path(path or require_fmu())
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="waterjoint-fmu-"))
        with zipfile.ZipFile(self.path) as zf:
            zf.extractall(self.dir)
        self.md = read_model_description(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def var(self, name):
        assert name in self.vars, f"variable {name} missing from modelDescription.xml"
        return self.vars[name]

    def vr(self, name):
        return self.var(name).valueReference

    def vrs(self, names):
        return [self.vr(n) for n in names]

    def slave(self, instance_name="test", guid=None, callbacks=None):
        """An instantiated FMU2Slave (raises if fmi2Instantiate returns NULL)."""
        s = FMU2Slave(guid=guid or self.md.guid, unzipDirectory=str(self.dir),
                      modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=instance_name)
        try:
            s.instantiate(callbacks=callbacks)
        except Exception:
            s.freeLibrary()
            raise
        return s

    def set_values(self, slave, values):
        """Sets name -> value (Real, Boolean or Integer) on a slave."""
        reals = {n: v for n, v in values.items() if self.var(n).type == "Real"}
        bools = {n: v for n, v in values.items() if self.var(n).type == "Boolean"}
        ints = {n: v for n, v in values.items() if self.var(n).type == "Integer"}
        assert len(reals) + len(bools) + len(ints) == len(values), f"unsupported variable types in {list(values)}"
        if ints:
            slave.setInteger(self.vrs(ints), [int(v) for v in ints.values()])
        if reals:
            slave.setReal(self.vrs(reals), [float(v) for v in reals.values()])
        if bools:
            slave.setBoolean(self.vrs(bools), [bool(v) for v in bools.values()])

    def ssv(self, preset):
        """The preset's parameter values from resources/<preset>.ssv (an SSP parameter set)."""
        path = self.dir / "resources" / f"{preset}.ssv"
        assert path.is_file(), f"resources/{preset}.ssv missing from the FMU"
        return read_ssv(path)


def read_ssv(path):
    root = ET.parse(path).getroot()
    values = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", SSV_NS):
        name = p.get("name")
        real = p.find("ssv:Real", SSV_NS)
        boolean = p.find("ssv:Boolean", SSV_NS)
        if real is not None:
            values[name] = float(real.get("value"))
        elif boolean is not None:
            values[name] = boolean.get("value") == "true"
        else:
            raise AssertionError(f"{path.name}: parameter {name} has no Real or Boolean value")
    assert values, f"{path.name} holds no parameters"
    return values


def load_vector(name):
    return np.genfromtxt(DATA / "conformance" / f"{name}.csv", delimiter=",", names=True)


def replay(fmu, name, tolerance=1e-8):
    """Replays a conformance vector through FMU2Slave at the file's 1 ms grid
    (tolerance None: not defined in fmi2SetupExperiment, the FMU's default).

    Inputs of row k are set before the step [t_k, t_k+1); outputs are compared at
    every row (row k holds the state at t_k). For the position loop, u is computed
    here from the FMU's theta/omega. Returns (max errors, simulated columns, applied u).
    """
    cfg = VECTORS[name]
    ref = load_vector(name)
    start = dict(fmu.ssv(cfg["preset"])) if cfg["preset"] else {}
    start.update(cfg["start"])
    s = fmu.slave(name)
    try:
        s.setupExperiment(tolerance=tolerance, startTime=float(ref["time"][0]))
        fmu.set_values(s, start)
        s.enterInitializationMode()
        s.exitInitializationMode()
        out_vrs = fmu.vrs(COMPARED)
        in_vrs = fmu.vrs(["u", "tau_ext"])
        n = len(ref)
        sim = np.empty((n, len(COMPARED)))
        applied = np.empty(n)
        t = ref["time"]
        for k in range(n):
            y = s.getReal(out_vrs)
            sim[k] = y
            u = position_loop_command(t[k], y[0], y[1]) if cfg["closed_loop"] else float(ref["u"][k])
            applied[k] = u
            if k == n - 1:
                break
            s.setReal(in_vrs, [u, float(ref["tau_ext"][k])])
            s.doStep(float(t[k]), float(t[k + 1] - t[k]))
        s.terminate()
    finally:
        s.freeInstance()
    errors = {c: float(np.max(np.abs(sim[:, j] - ref[c]))) for j, c in enumerate(COMPARED)}
    worst = {c: int(np.argmax(np.abs(sim[:, j] - ref[c]))) for j, c in enumerate(COMPARED)}
    assert all(math.isfinite(e) for e in errors.values()), f"{name}: non-finite outputs"
    return errors, worst, {c: sim[:, j] for j, c in enumerate(COMPARED)}, applied, ref
