"""Declared ranges are ranges the FMU accepts, exactly: every min and max of
modelDescription.xml is accepted at that value (initialisation succeeds), and a value
just beyond it is refused, naming the variable (inputs and tunable parameters when set,
fixed parameters at fmi2ExitInitializationMode)."""
import math

import numpy as np
import pytest
from fmpy import read_model_description

from fmu_helpers import Fmu, LogCapture, require_fmu

# Values that others must take for a bound to be consistent with the rest (a supply at its
# minimum needs a lower tank pressure; a stroke end at 0 needs the other end beyond it).
COMPANIONS = {
    ("p_S", "min"): {"p_T": 10.0, "fluid.p_vap": 1.0},
    ("p_T", "min"): {"fluid.p_vap": 1.0},
    ("p_T", "max"): {"p_S": 1e9},
    ("fluid.p_vap", "max"): {"p_T": 2e6},
    ("actuator.theta_min", "max"): {"theta_0": 0.0},
    ("actuator.theta_max", "min"): {"theta_0": 0.0},
    ("theta_0", "min"): {"actuator.theta_min": -100.0},
    ("theta_0", "max"): {"actuator.theta_max": 100.0},
}

MD = read_model_description(str(require_fmu()))
BOUNDED = [(v.name, side) for v in MD.modelVariables if v.causality != "output" and v.type in ("Real", "Integer")
           for side in ("min", "max") if getattr(v, side) is not None]


@pytest.fixture(scope="module")
def fmu():
    f = Fmu()
    yield f
    f.close()


def beyond(value, side, kind):
    if kind == "Integer":
        return int(value) - 1 if side == "min" else int(value) + 1
    return float(np.nextafter(value, -math.inf if side == "min" else math.inf))


def initialise(fmu, values):
    """Sets `values` (companions first) and initialises: (status of the set, of the exit, log texts)."""
    log = LogCapture()
    s = fmu.slave("ranges", callbacks=log.callbacks)
    try:
        s.setupExperiment(startTime=0.0)
        try:
            fmu.set_values(s, values)
        except Exception as e:  # fmpy raises on fmi2Error
            return "refused at set", [m[2] for m in log.messages] + [str(e)]
        s.enterInitializationMode()
        try:
            s.exitInitializationMode()
        except Exception as e:
            return "refused at init", [m[2] for m in log.messages] + [str(e)]
        return "accepted", [m[2] for m in log.messages]
    finally:
        s.freeInstance()


def test_every_bounded_variable_is_checked():
    names = {n for n, _ in BOUNDED}
    assert {"load.J", "fluid.beta", "actuator.D", "valve.f_n", "p_S", "tau_ext", "valve_type"} <= names


@pytest.mark.parametrize("name,side", BOUNDED, ids=[f"{n}-{s}" for n, s in BOUNDED])
def test_declared_bound_is_accepted_and_just_beyond_refused(fmu, name, side):
    v = fmu.var(name)
    bound = float(getattr(v, side))
    companions = COMPANIONS.get((name, side), {})
    kind = v.type
    at = int(bound) if kind == "Integer" else bound
    outcome, log = initialise(fmu, {**companions, name: at})
    assert outcome == "accepted", f"{name} = {at} (its declared {side}) is {outcome}: {log}"
    outcome, log = initialise(fmu, {**companions, name: beyond(bound, side, kind)})
    assert outcome != "accepted", f"{name} just beyond its declared {side} {bound} is accepted"
    assert any(name in text for text in log), f"the refusal does not name {name}: {log}"
