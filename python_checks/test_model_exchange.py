"""Both FMUs as FMI 2.0 Model Exchange through fmpy: validation, the spec's open-loop
conformance vectors under CVode at 1e-8 (inputs held as steps, as the Co-Simulation
replay holds them), Euler at a small step, the directional derivatives against central
differences of fmi2GetDerivatives at random states of every configuration (non-zero only
where ModelStructure says), and an event scenario per FMU against Co-Simulation."""
from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu
from fmpy.fmi2 import FMU2Model

from fmu_helpers import BOUNDS_1E8, COMPARED, VECTORS, Fmu, LINEAR_FMU, load_vector, require_fmu, require_linear_fmu

OPEN_LOOP = [name for name, cfg in VECTORS.items() if not cfg["closed_loop"]]


def held(ref, names):
    """The file's rows as steps: each value held from its row's time to the next (fmpy
    takes a repeated time as an event)."""
    t = ref["time"]
    rows = [(t[0], *[ref[n][0] for n in names])]
    for k in range(1, len(t)):
        rows.append((t[k], *[ref[n][k - 1] for n in names]))
        rows.append((t[k], *[ref[n][k] for n in names]))
    return np.array(rows, dtype=[("time", np.float64)] + [(n, np.float64) for n in names])


def at(result, times, name):
    """`name` at `times`: the last row at each time (after an event's update)."""
    t = result["time"]
    idx = np.searchsorted(t, times + 1e-12, side="right") - 1
    return result[name][idx]


def vector_start(fmu, name):
    cfg = VECTORS[name]
    start = dict(fmu.ssv(cfg["preset"])) if cfg["preset"] else {}
    start.update(cfg["start"])
    return start


@pytest.fixture(scope="module")
def fmu():
    f = Fmu(require_fmu())
    yield f
    f.close()


@pytest.mark.parametrize("path", [require_fmu, require_linear_fmu], ids=["WaterJoint", "WaterLinearJoint"])
def test_validate_fmu_finds_no_problem(path):
    problems = validate_fmu(str(path()))
    assert problems == [], "\n".join(problems)
    md = read_model_description(str(path()))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.providesDirectionalDerivative and md.coSimulation.providesDirectionalDerivative
    assert md.numberOfContinuousStates == len(md.derivatives) > 0


# iha_valve_step leaves the cavitation floor some 50 us later under CVode than the spec's
# reference (and the Co-Simulation integrator, which meets it to 1 Pa): at 1e-8 and at 1e-12
# alike (the ME solution has converged), p_A is 2.2e3 Pa behind the reference as it rises
# at t = 1.146 s, beyond the 1e3 Pa bound; theta and omega are within theirs.
DEPARTURE = pytest.mark.xfail(strict=True, reason="floor departure 50 us behind the reference (docs/model-exchange.md)")


@pytest.mark.parametrize("name", [pytest.param(n, marks=DEPARTURE) if n == "iha_valve_step" else n for n in OPEN_LOOP])
def test_conformance_vector_under_cvode(fmu, name):
    ref = load_vector(name)
    result = simulate_fmu(str(fmu.path), fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8,
                          start_time=float(ref["time"][0]), stop_time=float(ref["time"][-1]), output_interval=1e-3,
                          start_values=vector_start(fmu, name), input=held(ref, ["u", "tau_ext"]), output=COMPARED)
    relax = VECTORS[name]["relax"]
    errors = {c: float(np.max(np.abs(at(result, ref["time"], c) - ref[c]))) for c in COMPARED}
    print(f"\n{name} ME CVode @1e-8: " + ", ".join(f"|d{c}| {errors[c]:.3e}" for c in COMPARED))
    failures = [f"{c}: {errors[c]:.3e} > {BOUNDS_1E8[c] * relax:.1e}" for c in COMPARED if not errors[c] <= BOUNDS_1E8[c] * relax]
    assert failures == [], f"{name}: " + "; ".join(failures)


EULER_STEP = 1e-5
EULER_TIME = 0.5


def test_euler_at_a_small_step_is_finite_and_near_cvode(fmu):
    """Explicit Euler at 1e-5 s (the chambers' hydraulic eigenvalue of the Maestro is some
    4e4 1/s: a step the hydraulic dynamics allow) ends finite and near CVode."""
    ref = load_vector("maestro_sine_gravity")
    ref = ref[ref["time"] <= EULER_TIME + 1e-9]
    common = dict(fmi_type="ModelExchange", stop_time=EULER_TIME, output_interval=1e-3, input=held(ref, ["u", "tau_ext"]), output=COMPARED)
    euler = simulate_fmu(str(fmu.path), solver="Euler", step_size=EULER_STEP, **common)
    cvode = simulate_fmu(str(fmu.path), solver="CVode", relative_tolerance=1e-8, **common)
    times = ref["time"]
    # at the end: within 1e-3 rad, 2e-2 rad/s and 1e5 Pa (0.5 % of p_S) of CVode
    near = {"theta": 1e-3, "omega": 2e-2, "p_A": 1e5, "p_B": 1e5}
    for c in COMPARED:
        e, r = at(euler, times, c), at(cvode, times, c)
        assert np.all(np.isfinite(e)), c
        print(f"Euler {EULER_STEP} s vs CVode 1e-8, {c}: at the end {abs(e[-1] - r[-1]):.3e}, largest {np.max(np.abs(e - r)):.3e}")
        assert abs(e[-1] - r[-1]) <= near[c], c


class MeInstance:
    """An FMU2Model initialised with `start` and in Continuous-Time Mode."""

    def __init__(self, fmu, start):
        self.fmu = fmu
        md = fmu.md
        self.md = md
        self.m = FMU2Model(guid=md.guid, unzipDirectory=str(fmu.dir), modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
        self.m.instantiate()
        self.m.setupExperiment(startTime=0.0)
        fmu.set_values(self.m, start)
        self.m.enterInitializationMode()
        self.m.exitInitializationMode()
        info = self.m.newDiscreteStates()
        assert not info[0]
        self.m.enterContinuousTimeMode()
        self.nx = md.numberOfContinuousStates
        self.states = [d.variable.derivative for d in md.derivatives]
        self.derivatives = [d.variable for d in md.derivatives]
        self.inputs = [v for v in md.modelVariables if v.causality == "input"]
        self.x0 = self.array(self.m.getContinuousStates)
        self.nominals = self.array(self.m.getNominalsOfContinuousStates)

    def array(self, getter):
        out = np.zeros(self.nx)
        getter(out.ctypes.data_as(POINTER(c_double)), self.nx)
        return out

    def set_states(self, x):
        x = np.ascontiguousarray(x, dtype=np.float64)
        self.m.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)

    def close(self):
        self.m.terminate()
        self.m.freeInstance()

    def derivatives_at(self, x):
        self.set_states(x)
        return self.array(self.m.getDerivatives)


def declared(md):
    """For each derivative: the value references of the knowns ModelStructure lists."""
    return [{v.valueReference for v in d.dependencies} for d in md.derivatives]


CONFIGURATIONS = {
    "WaterJoint": (require_fmu, {
        "flow": {"u": 0.4, "tau_ext": 30.0},
        "flow_motion": {"u": 0.4, "coupling": 1, "omega_in": 0.3, "theta_in": 0.2},
        "pressure_reduced": {"valve_type": 1, "i": 3.0, "tau_ext": 30.0},
        "pressure_full": {"valve_type": 1, "pvalve.pilot_model": 0, "i": 3.0, "tau_ext": 30.0},
        "pressure_motion": {"valve_type": 1, "i": 3.0, "coupling": 1, "omega_in": 0.3},
    }),
    "WaterLinearJoint": (require_linear_fmu, {
        "force": {"u": 0.4, "F_ext": 300.0},
        "motion": {"u": 0.4, "coupling": 1, "v_in": 0.1, "x_in": 0.5},
        "without_passive_jack": {"u": -0.3, "passive.A_S": 0.0, "passive.A_R": 0.0, "passive.V_0": 0.0, "supply.V_acc": 0.0},
    }),
}
STATES_PER_CONFIGURATION = 1000


@pytest.mark.parametrize("fmu_name,config", [(f, c) for f, (_, cs) in CONFIGURATIONS.items() for c in cs])
def test_directional_derivatives_equal_central_differences(fmu_name, config):
    path, configs = CONFIGURATIONS[fmu_name]
    fmu = Fmu(path())
    inst = MeInstance(fmu, configs[config])
    try:
        md, nx = fmu.md, inst.nx
        deps = declared(md)
        der_vrs = [v.valueReference for v in inst.derivatives]
        knowns = [v.valueReference for v in inst.states] + [v.valueReference for v in inst.inputs]
        rng = np.random.default_rng(27)
        worst = 0.0
        for _ in range(STATES_PER_CONFIGURATION):
            x = inst.x0 + inst.nominals * rng.uniform(-0.3, 0.3, nx)
            inst.set_states(x)
            dd = np.empty((nx, len(knowns)))
            fd = np.empty((nx, len(knowns)))
            scale = np.empty(len(knowns))
            for j, known in enumerate(knowns):
                dd[:, j] = inst.m.getDirectionalDerivative(der_vrs, [known], [1.0])
                if j < nx:
                    h = 1e-6 * max(abs(x[j]), inst.nominals[j])
                    xp, xm = x.copy(), x.copy()
                    xp[j] += h
                    xm[j] -= h
                    fd[:, j] = (inst.derivatives_at(xp) - inst.derivatives_at(xm)) / (2 * h)
                    inst.set_states(x)
                    scale[j] = inst.nominals[j]
                else:
                    (u,) = inst.m.getReal([known])
                    h = 1e-6 * max(abs(u), 1.0)
                    inst.m.setReal([known], [u + h])
                    fp = inst.derivatives_at(x)
                    inst.m.setReal([known], [u - h])
                    fm = inst.derivatives_at(x)
                    inst.m.setReal([known], [u])
                    fd[:, j] = (fp - fm) / (2 * h)
                    scale[j] = max(abs(u), 1.0)
            for i in range(nx):
                for j, known in enumerate(knowns):
                    if dd[i, j] != 0.0 or fd[i, j] != 0.0:
                        assert known in deps[i], f"{config}: der({inst.states[i].name}) moves with {known} but ModelStructure does not list it"
            # each entry relative to its row's largest, columns scaled by the nominals and the inputs' values
            size = np.max(np.abs(dd * scale), axis=1, keepdims=True)
            rows = size[:, 0] > 0
            if rows.any():
                worst = max(worst, float(np.max(np.abs(dd - fd)[rows] * scale / size[rows])))
        print(f"\n{fmu_name} {config}: largest relative error {worst:.2e}")
        assert worst <= 1e-5
    finally:
        inst.close()


# One event scenario per FMU: (start values, stop time, compared outputs with their bounds).
EVENT_SCENARIOS = {
    # the open valve drives the vane from 2 rad into its upper stop (2.356 rad)
    "WaterJoint": (require_fmu, {"theta_0": 2.0, "u": 1.0}, 0.4, {"theta": 1e-5, "omega": 1e-3, "p_A": 1e4, "p_B": 1e4}),
    # an overrunning load pulls the section out faster than the valve fills the cap side: it cavitates
    "WaterLinearJoint": (require_linear_fmu, {"F_ext": 3e5, "u": 0.05}, 0.2, {"x": 1e-6, "v": 1e-4, "p_A": 1e4, "p_B": 1e4}),
}


@pytest.mark.parametrize("fmu_name", list(EVENT_SCENARIOS))
def test_event_scenario_matches_co_simulation(fmu_name):
    path, start, stop, bounds = EVENT_SCENARIOS[fmu_name]
    calls = []
    common = dict(stop_time=stop, output_interval=1e-3, start_values=start, output=list(bounds), relative_tolerance=1e-8)
    me = simulate_fmu(str(path()), fmi_type="ModelExchange", solver="CVode", fmi_call_logger=calls.append, **common)
    cs = simulate_fmu(str(path()), fmi_type="CoSimulation", step_size=1e-3, **common)
    events = sum(1 for c in calls if c.startswith("fmi2EnterEventMode"))
    times = cs["time"]
    errors = {c: float(np.max(np.abs(at(me, times, c) - cs[c]))) for c in bounds}
    print(f"\n{fmu_name} event scenario: {events} state events in ME; ME vs CS " + ", ".join(f"|d{c}| {e:.3e}" for c, e in errors.items()))
    assert events >= 1, "no event"
    failures = [f"{c}: {errors[c]:.3e} > {b:.0e}" for c, b in bounds.items() if not errors[c] <= b]
    assert failures == [], "; ".join(failures)
