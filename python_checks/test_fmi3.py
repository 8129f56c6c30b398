"""Both joints' FMI 3.0 FMUs (fmu/WaterJoint3.fmu, fmu/WaterLinearJoint3.fmu) through fmpy:
validation, Co-Simulation equal to the FMI 2.0 FMU's (the same arithmetic), Co-Simulation
with Event Mode and early return (a stop impact ends a step at its event time, and the
master sees it), Model Exchange under CVode on the spec's open-loop conformance vectors,
the adjoint derivatives against the directional ones, and FMU states: a round trip, and a
state of the FMI 2.0 FMU refused by the FMI 3.0 one with a clear message."""
import pathlib
import shutil
import tempfile
import zipfile
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu

from conftest import ROOT
from fmu_helpers import BOUNDS_1E8, COMPARED, VECTORS, Fmu, LINEAR_FMU, load_vector, require_fmu, require_linear_fmu
from test_model_exchange import DEPARTURE, EVENT_SCENARIOS, at, held, vector_start

FMU3 = ROOT / "fmu" / "WaterJoint3.fmu"
LINEAR_FMU3 = ROOT / "fmu" / "WaterLinearJoint3.fmu"
PAIRS = {"WaterJoint": (require_fmu, FMU3), "WaterLinearJoint": (require_linear_fmu, LINEAR_FMU3)}
OPEN_LOOP = [name for name, cfg in VECTORS.items() if not cfg["closed_loop"]]


def fmi3_path(name):
    path = PAIRS[name][1]
    assert path.is_file(), f"{path} does not exist: `cargo build --release && ./target/release/waterjoint package`"
    return path


class Unzipped:
    """An FMI 3.0 FMU unzipped, with its model description and variables by name."""

    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.dir = pathlib.Path(tempfile.mkdtemp(prefix="waterjoint-fmu3-"))
        with zipfile.ZipFile(self.path) as zf:
            zf.extractall(self.dir)
        self.md = read_model_description(str(self.path))
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, name):
        return self.vars[name].valueReference

    def slave(self, **options):
        s = FMU3Slave(guid=self.md.guid, unzipDirectory=str(self.dir), modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName="test")
        s.instantiate(**options)
        return s

    def model(self):
        m = FMU3Model(guid=self.md.guid, unzipDirectory=str(self.dir), modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName="test")
        m.instantiate()
        return m

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.mark.parametrize("name", list(PAIRS))
def test_validate_fmu_finds_no_problem(name):
    path = fmi3_path(name)
    problems = validate_fmu(str(path))
    assert problems == [], "\n".join(problems)
    md = read_model_description(str(path))
    assert md.fmiVersion == "3.0"
    assert md.coSimulation.hasEventMode and md.coSimulation.mightReturnEarlyFromDoStep
    # (fmpy does not read providesDirectionalDerivatives of FMI 3.0: from the XML)
    with zipfile.ZipFile(path) as zf:
        root = ET.fromstring(zf.read("modelDescription.xml"))
    for interface in ("ModelExchange", "CoSimulation"):
        element = root.find(interface)
        assert element.get("providesDirectionalDerivatives") == element.get("providesAdjointDerivatives") == "true"
    variables = md.modelVariables
    vrs = [v.valueReference for v in variables]
    assert len(set(vrs)) == len(vrs), "value references repeat"
    (independent,) = [v for v in variables if v.causality == "independent"]
    assert independent.name == "time"
    coupling = next(v for v in variables if v.name == "coupling")
    assert coupling.type == "Enumeration"
    assert [i.name for i in coupling.declaredType.items] == (["Torque", "Motion"] if name == "WaterJoint" else ["Force", "Motion"])
    # the same rows as the FMI 2.0 FMU's, with the same units and display units
    fmi2 = {v.name: v for v in read_model_description(str(PAIRS[name][0]())).modelVariables}
    for v in variables:
        if v.name in fmi2 and v.type == "Float64":
            assert (v.unit, v.displayUnit) == (fmi2[v.name].unit, fmi2[v.name].displayUnit), v.name
    assert {n for n in fmi2} <= {v.name for v in variables}
    assert md.numberOfEventIndicators == len(md.eventIndicators) >= 4


def relative_difference(a, b):
    scale = np.maximum(np.abs(a), np.abs(b))
    diff = np.abs(a - b)
    return float(np.max(np.where(scale > 0, diff / np.where(scale > 0, scale, 1), 0)))


# The open-loop conformance vectors and each FMU's event scenario (the rotary joint into its
# stop, the linear joint cavitating), every output compared
CS_CASES = [("WaterJoint", n) for n in OPEN_LOOP] + [(n, "event") for n in EVENT_SCENARIOS]


@pytest.mark.parametrize("name,case", CS_CASES)
def test_co_simulation_equals_the_fmi2_fmu(name, case):
    if case == "event":
        _, start, stop, _ = EVENT_SCENARIOS[name]
        common = dict(stop_time=stop, output_interval=1e-3, start_values=start)
    else:
        ref = load_vector(case)
        fmu = Fmu(require_fmu())
        start = vector_start(fmu, case)
        fmu.close()
        common = dict(start_time=float(ref["time"][0]), stop_time=float(ref["time"][-1]), output_interval=1e-3,
                      start_values=start, input=held(ref, ["u", "tau_ext"]))
    fmi2 = simulate_fmu(str(PAIRS[name][0]()), step_size=1e-3, **common)
    fmi3 = simulate_fmu(str(fmi3_path(name)), step_size=1e-3, **common)
    assert len(fmi2) == len(fmi3) > 100
    worst = max(relative_difference(fmi2[c], fmi3[c]) for c in fmi2.dtype.names)
    print(f"\n{name} {case}: FMI 3.0 vs FMI 2.0 Co-Simulation, largest relative difference {worst:.1e}")
    assert worst <= 1e-12


@pytest.mark.parametrize("name", [pytest.param(n, marks=DEPARTURE) if n == "iha_valve_step" else n for n in OPEN_LOOP])
def test_conformance_vector_under_cvode(name):
    ref = load_vector(name)
    fmu = Fmu(require_fmu())
    start = vector_start(fmu, name)
    fmu.close()
    result = simulate_fmu(str(fmi3_path("WaterJoint")), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8,
                          start_time=float(ref["time"][0]), stop_time=float(ref["time"][-1]), output_interval=1e-3,
                          start_values=start, input=held(ref, ["u", "tau_ext"]), output=COMPARED)
    relax = VECTORS[name]["relax"]
    errors = {c: float(np.max(np.abs(at(result, ref["time"], c) - ref[c]))) for c in COMPARED}
    print(f"\n{name} FMI 3.0 ME CVode @1e-8: " + ", ".join(f"|d{c}| {errors[c]:.3e}" for c in COMPARED))
    failures = [f"{c}: {errors[c]:.3e} > {BOUNDS_1E8[c] * relax:.1e}" for c in COMPARED if not errors[c] <= BOUNDS_1E8[c] * relax]
    assert failures == [], f"{name}: " + "; ".join(failures)


@pytest.mark.parametrize("name", list(EVENT_SCENARIOS))
def test_model_exchange_event_scenario_matches_co_simulation(name):
    _, start, stop, bounds = EVENT_SCENARIOS[name]
    calls = []
    common = dict(stop_time=stop, output_interval=1e-3, start_values=start, output=list(bounds), relative_tolerance=1e-8)
    me = simulate_fmu(str(fmi3_path(name)), fmi_type="ModelExchange", solver="CVode", fmi_call_logger=calls.append, **common)
    cs = simulate_fmu(str(fmi3_path(name)), fmi_type="CoSimulation", step_size=1e-3, **common)
    events = sum(1 for c in calls if c.startswith("fmi3EnterEventMode"))
    errors = {c: float(np.max(np.abs(at(me, cs["time"], c) - cs[c]))) for c in bounds}
    print(f"\n{name}: {events} state events in FMI 3.0 ME; ME vs CS " + ", ".join(f"|d{c}| {e:.3e}" for c, e in errors.items()))
    assert events >= 1
    failures = [f"{c}: {errors[c]:.3e} > {b:.0e}" for c, b in bounds.items() if not errors[c] <= b]
    assert failures == [], "; ".join(failures)


@pytest.mark.parametrize("name", list(EVENT_SCENARIOS))
def test_early_return_at_an_event_and_the_master_sees_it(name):
    """simulate_fmu with Event Mode and early return: rows at the event times between the
    communication points, Event Mode entered there, and the trajectory that of plain
    Co-Simulation within the ME-vs-CS bounds."""
    _, start, stop, bounds = EVENT_SCENARIOS[name]
    calls = []
    common = dict(stop_time=stop, output_interval=1e-3, step_size=1e-3, start_values=start, output=list(bounds), relative_tolerance=1e-8)
    plain = simulate_fmu(str(fmi3_path(name)), **common)
    early = simulate_fmu(str(fmi3_path(name)), use_event_mode=True, early_return_allowed=True, fmi_call_logger=calls.append, **common)
    off_grid = early["time"][np.abs(early["time"] / 1e-3 - np.round(early["time"] / 1e-3)) > 1e-6]
    entered = sum(1 for c in calls if c.startswith("fmi3EnterEventMode"))
    errors = {c: float(np.max(np.abs(at(early, plain["time"], c) - plain[c]))) for c in bounds}
    print(f"\n{name}: early returns at t = {np.unique(off_grid)}, {entered} Event Modes; vs plain CS " + ", ".join(f"|d{c}| {e:.3e}" for c, e in errors.items()))
    assert len(off_grid) >= 1, "no step returned early"
    assert entered >= 1
    failures = [f"{c}: {errors[c]:.3e} > {b:.0e}" for c, b in bounds.items() if not errors[c] <= b]
    assert failures == [], "; ".join(failures)


def test_a_stop_impact_ends_the_step_at_its_event_time():
    """The rotary joint driven into its upper stop, 1 ms steps with early return: the step
    that meets the stop's cushion ends where the indicator reaches zero, to the event
    resolution (step x tolerance) times the indicator's rate."""
    fmu = Unzipped(fmi3_path("WaterJoint"))
    s = fmu.slave(eventModeUsed=True, earlyReturnAllowed=True)
    try:
        tolerance, h = 1e-8, 1e-3
        s.enterInitializationMode(tolerance=tolerance, startTime=0.0)
        s.setFloat64([fmu.vr("theta_0"), fmu.vr("u")], [2.0, 1.0])
        s.exitInitializationMode()
        s.updateDiscreteStates()
        s.enterStepMode()
        stop, omega = fmu.vr("indicator.upper_stop"), fmu.vr("omega")
        t, early = 0.0, None
        while t < 0.4 and early is None:
            (z_before,) = s.getFloat64([stop])
            event, _, returned_early, last = s.doStep(t, h)
            if returned_early:
                early = (t, last, z_before)
            t = last
        assert early is not None, "the vane never reached its stop"
        start, t_event, z_before = early
        z, w = s.getFloat64([stop, omega])
        assert event, "eventHandlingNeeded not set at the early return"
        assert start < t_event < start + h and z_before > 0
        resolution = h * tolerance
        print(f"\nstop reached at t = {t_event:.9f} s (step from {start:.3f} s): indicator {z:.3e} at omega {w:.3f} rad/s")
        assert -abs(w) * resolution * 1.01 <= z <= 0.0
        # the master handles the event and finishes the communication step
        s.enterEventMode()
        s.updateDiscreteStates()
        s.enterStepMode()
        _, _, returned_early, last = s.doStep(t_event, start + h - t_event)
        assert not returned_early and last == pytest.approx(start + h, abs=1e-15)
    finally:
        s.terminate()
        s.freeInstance()
        fmu.close()


def test_adjoint_derivatives_are_the_transposed_directional_ones():
    fmu = Unzipped(fmi3_path("WaterJoint"))
    m = fmu.model()
    try:
        m.enterInitializationMode(startTime=0.0)
        m.setFloat64([fmu.vr("u"), fmu.vr("tau_ext")], [0.4, 30.0])
        m.exitInitializationMode()
        m.updateDiscreteStates()
        m.enterContinuousTimeMode()
        md = fmu.md
        unknowns = [d.variable.valueReference for d in md.derivatives]
        knowns = [d.variable.derivative.valueReference for d in md.derivatives] + [fmu.vr("u"), fmu.vr("tau_ext")]
        jac = np.array([m.getDirectionalDerivative(unknowns, [k], [1.0]) for k in knowns]).T
        rng = np.random.default_rng(5)
        seed = rng.normal(size=len(unknowns))
        adjoint = np.array(m.getAdjointDerivative(unknowns, knowns, list(seed), nSensitivity=len(knowns)))
        expected = seed @ jac
        assert np.any(expected != 0)
        assert np.allclose(adjoint, expected, rtol=1e-12, atol=0)
    finally:
        m.terminate()
        m.freeInstance()
        fmu.close()


def test_fmu_state_round_trip_and_the_fmi2_state_refused():
    fmu = Unzipped(fmi3_path("WaterJoint"))
    messages = []
    s = fmu.slave(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    fmi2 = Fmu(require_fmu())
    s2 = fmi2.slave()
    try:
        s.enterInitializationMode(startTime=0.0)
        s.setFloat64([fmu.vr("u")], [0.3])
        s.exitInitializationMode()
        theta = fmu.vr("theta")
        for k in range(20):
            s.doStep(k * 1e-3, 1e-3)
        state = s.serializeFMUState(s.getFMUState())
        assert state[:8] == b"WJFMU3S\0"
        for k in range(20, 40):
            s.doStep(k * 1e-3, 1e-3)
        (ahead,) = s.getFloat64([theta])
        s.setFMUState(s.deserializeFMUState(state))
        for k in range(20, 40):
            s.doStep(k * 1e-3, 1e-3)
        assert s.getFloat64([theta]) == [ahead]
        s2.setupExperiment(startTime=0.0)
        s2.enterInitializationMode()
        s2.exitInitializationMode()
        fmi2_state = s2.serializeFMUstate(s2.getFMUstate())
        with pytest.raises(Exception):
            s.deserializeFMUState(fmi2_state)
        assert any("state of the FMI 2.0 FMU" in m and "FMI 3.0" in m for m in messages), messages
    finally:
        s.freeInstance()
        s2.freeInstance()
        fmi2.close()
        fmu.close()
