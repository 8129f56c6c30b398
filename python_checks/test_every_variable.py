"""Every variable of the FMU, row by row: settable through fmpy and through the CLI's
--set, read back through fmpy, and acting: a short simulation where it acts responds to
it, through both (so a row bound to the wrong field fails)."""
import csv
import math
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import BINARY
from fmu_helpers import OUTPUTS, Fmu, require_fmu

STOP_TIME = 0.2
# The excitation every run starts from: the flow valve opened, a load torque on the vane.
BASE = {"u": 0.3, "tau_ext": 20.0}
PRESSURE_VALVE = {"valve_type": 1, "i": 3.0}
# Where a variable acts only under some conditions, the conditions it needs.
CONTEXT = {
    "i": {"valve_type": 1},
    "theta_in": {"coupling": 1, "omega_in": 0.2},
    "omega_in": {"coupling": 1},
    "coupling": {"omega_in": 0.5},
    "p_A_0": {"explicit_start_pressures": True},
    "p_B_0": {"explicit_start_pressures": True},
    "explicit_start_pressures": {"p_A_0": 150e5, "p_B_0": 50e5},
    "stop.k": {"theta_0": 2.3, "u": 1.0},
    "stop.d": {"theta_0": 2.3, "u": 1.0},
    "stop.cushion": {"theta_0": 2.3, "u": 1.0},
    "friction.omega_s": {"friction.b_s": 40.0},
    # an overrunning load pulls the vane faster than the valve fills chamber A: it cavitates
    "fluid.p_vap": {"tau_ext": 5000.0, "u": 0.05},
}
# Test values where the generic rule (half again the start) would not act.
VALUE = {"valve.p_tr": 1.5e7, "fluid.p_vap": 5e4, "fluid.alpha_air": 0.05, "load.M_y": 50.0, "valve.x_d": 0.1,
         "theta_in": 0.3, "omega_in": 0.5, "x_v_0": 0.5, "theta_0": 0.5, "omega_0": 0.5, "valve_type": 1, "coupling": 1,
         "explicit_start_pressures": True, "pvalve.i_0": 0.5, "pvalve.c_fb": 6.5e-6, "pvalve.i_rated": 2.0, "stop.cushion": 0.1,
         "pvalve.pilot_model": 0}


def context_of(name):
    ctx = dict(BASE)
    if name.startswith("pvalve."):
        ctx.update(PRESSURE_VALVE)
    ctx.update(CONTEXT.get(name, {}))
    ctx.pop(name, None)
    return ctx


def value_for(v):
    if v.name in VALUE:
        return VALUE[v.name]
    start = float(v.start)
    value = 1.5 * start if start != 0.0 else 0.1 * float(v.nominal or 1.0)
    lo = float(v.min) if v.min is not None else -math.inf
    hi = float(v.max) if v.max is not None else math.inf
    return min(max(value, lo), hi)


MD = read_model_description(str(require_fmu()))
# the ME states and their derivatives (causality local) are not settable
SETTABLE = [v for v in MD.modelVariables if v.causality not in ("output", "local")]


def simulate(start_values):
    result = simulate_fmu(str(require_fmu()), stop_time=STOP_TIME, output_interval=1e-3, start_values=start_values,
                          output=OUTPUTS, validate=False)
    return np.stack([result[name] for name in OUTPUTS])


@pytest.fixture(scope="module")
def fmu():
    f = Fmu()
    yield f
    f.close()


def test_every_settable_variable_is_in_the_table():
    names = {v.name for v in SETTABLE}
    assert {"u", "i", "valve_type", "coupling", "explicit_start_pressures", "friction.b_c", "pvalve.c_fb", "theta_0"} <= names
    assert len(SETTABLE) >= 49, len(SETTABLE)  # the 49 of this release


@pytest.mark.parametrize("name", [v.name for v in SETTABLE])
def test_fmpy_sets_reads_back_and_the_variable_acts(fmu, name):
    v = fmu.var(name)
    value = value_for(v)
    assert value != (v.start if v.type == "Real" else type(value)(v.start in ("true", "1", 1, True) if v.type == "Boolean" else int(v.start)))
    s = fmu.slave(f"row_{name}")
    try:
        s.setupExperiment(startTime=0.0)
        fmu.set_values(s, {name: value})
        s.enterInitializationMode()
        got = {"Real": s.getReal, "Integer": s.getInteger, "Boolean": s.getBoolean}[v.type]([v.valueReference])[0]
        assert got == value, f"{name}: set {value}, read back {got}"
    finally:
        s.freeInstance()
    ctx = context_of(name)
    base, changed = simulate(ctx), simulate({**ctx, name: value})
    assert not np.array_equal(base, changed), f"{name} = {value} changes no output in {ctx}: bound to the wrong field?"


def run_cli(tmp_path, settings, tag):
    inputs = tmp_path / "in.csv"
    ctx = dict(settings)
    with open(inputs, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time", "u", "i"])
        for t in (0.0, STOP_TIME):
            w.writerow([t, ctx.get("u", 0.0), ctx.get("i", 0.0)])
    out = tmp_path / f"{tag}.csv"
    args = [str(BINARY), "simulate", "--input", str(inputs), "--out", str(out)]
    for key, value in ctx.items():
        if key not in ("u", "i"):
            args += ["--set", f"{key}={float(value)!r}" if not isinstance(value, bool) else f"{key}={int(value)}"]
    proc = subprocess.run(args, capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, f"{' '.join(args)}: {proc.stderr}"
    return np.genfromtxt(out, delimiter=",", skip_header=1)


# u and i are the CSV's command columns in `simulate`; --set gives only their start value.
CLI_ROWS = [v.name for v in SETTABLE if v.name not in ("u", "i")]


@pytest.mark.parametrize("name", CLI_ROWS)
def test_cli_set_acts_row_by_row(tmp_path, name):
    v = next(x for x in SETTABLE if x.name == name)
    ctx = context_of(name)
    base = run_cli(tmp_path, ctx, "base")
    changed = run_cli(tmp_path, {**ctx, name: value_for(v)}, "changed")
    assert base.shape == changed.shape
    assert not np.array_equal(base, changed), f"--set {name} changes no output in {ctx}"


def test_cli_set_refuses_outside_the_declared_range(tmp_path):
    for v in SETTABLE:
        if v.type != "Real" or v.max is None:
            continue
        inputs = tmp_path / "in.csv"
        inputs.write_text("time,u\n0,0\n0.01,0\n")
        beyond = float(v.max) * (1 + 1e-9) + 1e-300 if float(v.max) > 0 else float(v.max) + 1e-9
        proc = subprocess.run([str(BINARY), "simulate", "--input", str(inputs), "--out", str(tmp_path / "o.csv"),
                               "--set", f"{v.name}={beyond!r}"], capture_output=True, text=True, timeout=60)
        assert proc.returncode == 2 and v.name in proc.stderr and "out of range" in proc.stderr, (v.name, proc.stderr)
