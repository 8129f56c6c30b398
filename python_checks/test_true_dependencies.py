"""Both packaged FMUs' ModelStructure against their true dependencies, by perturbation
and in both directions: every output that changes with a known (at initialisation) or an
input (at a communication point) lists it, and every listed dependency shows at one of
the FMU's base points. One set of checks, parametrised over WaterJoint.fmu and
WaterLinearJoint.fmu; each FMU gives only its outputs, inputs and base points."""
from dataclasses import dataclass

import pytest

from fmu_helpers import INPUTS, LINEAR_INPUTS, LINEAR_OUTPUTS, OUTPUTS, Fmu, require_fmu, require_linear_fmu


@dataclass
class Case:
    path: object
    outputs: list
    inputs: list
    # name -> start values of a base point; "generic" is also where the step checks run
    base_points: dict
    # inputs set for the steps before the communication-point perturbations
    drive: dict


CASES = {
    "WaterJoint": lambda: Case(
        path=require_fmu(), outputs=OUTPUTS, inputs=INPUTS,
        # The defaults, and a generic point where every listed dependency can show: explicit
        # start pressures near supply/tank (laminar orifice region, so valve.p_tr matters), the
        # spool open, a slow velocity (friction's regularised/Stribeck region) and b_s != b_c.
        base_points={
            "defaults": {},
            "generic": {"explicit_start_pressures": True, "p_A_0": 211e5 - 0.5e5, "p_B_0": 1e5 + 0.5e5,
                        "x_v_0": 0.3, "omega_0": 2e-3, "theta_0": 0.4, "friction.b_s": 30.0},
            # the pressure servovalve, with unequal start pressures so its pilot stage shows, and a
            # current, which the reduced pilot stage's flapper (the default) follows at once
            "pressure": {"valve_type": 1, "explicit_start_pressures": True, "p_A_0": 150e5, "p_B_0": 60e5,
                         "x_v_0": 0.3, "omega_0": 2e-3, "theta_0": 0.4, "friction.b_s": 30.0, "i": 2.0},
            # its full pilot stage: each pilot chamber starts at its own flow balance
            "pressure_full": {"valve_type": 1, "pvalve.pilot_model": 0, "explicit_start_pressures": True, "p_A_0": 150e5,
                              "p_B_0": 60e5, "x_v_0": 0.3, "omega_0": 2e-3, "theta_0": 0.4, "friction.b_s": 30.0},
        },
        drive={"u": 0.3, "tau_ext": 50.0}),
    "WaterLinearJoint": lambda: Case(
        path=require_linear_fmu(), outputs=LINEAR_OUTPUTS, inputs=LINEAR_INPUTS,
        # The defaults (balance at rest), explicit start pressures near supply and tank (laminar
        # orifices) with the spool open, a slow speed and a Stribeck peak, the balance on an
        # inclined axis, and a supply node above the relief's cracking pressure.
        base_points={
            "defaults": {},
            "generic": {"explicit_start_pressures": True, "p_A_0": 211e5 - 0.5e5, "p_B_0": 1e5 + 0.5e5, "p_Sv_0": 211e5 - 0.3e5,
                        "x_v_0": 0.3, "v_0": 2e-3, "x_0": 0.4, "friction.F_s": 600.0, "load.incline": 0.3},
            "inclined": {"load.incline": 0.3, "x_v_0": 0.3, "v_0": 2e-3},
            "relief": {"explicit_start_pressures": True, "p_A_0": 150e5, "p_B_0": 60e5, "p_Sv_0": 252e5, "x_v_0": 0.3},
        },
        drive={"u": 0.3, "F_ext": 500.0}),
}


@pytest.fixture(scope="module", params=list(CASES))
def case(request):
    c = CASES[request.param]()
    fmu = Fmu(c.path)
    yield c, fmu
    fmu.close()


def _perturbed(v, base):
    if v.type == "Boolean":
        return not base
    if v.type == "Integer":  # a switch: the other of 0 and 1
        return 1 - int(base)
    nominal = abs(float(v.nominal)) if v.nominal else 1.0
    return base + 1e-3 * max(abs(base), nominal)


def _init_outputs(fmu, slave, values, outputs):
    """Outputs in initialization mode, with `values` set before entering it."""
    slave.setupExperiment(tolerance=1e-8, startTime=0.0)
    fmu.set_values(slave, values)
    slave.enterInitializationMode()
    return slave.getReal(fmu.vrs(outputs))


def _deps(unknowns):
    """output name -> set of dependency names (None: depends on everything)."""
    return {u.variable.name: None if u.dependencies is None else {d.name for d in u.dependencies} for u in unknowns}


@pytest.fixture(scope="module")
def init_observations(case):
    """For each base point and known (input or parameter): which outputs change in
    initialization mode when that known alone is perturbed. Uses one instance and fmi2Reset
    between runs, checking that a reset instance gives exactly the fresh instance's outputs."""
    c, fmu = case
    knowns = [v for v in fmu.md.modelVariables if v.causality in ("input", "parameter")]
    observed = {}  # (base point, known) -> set of changed outputs
    for label, base in c.base_points.items():
        fresh = fmu.slave(f"fresh_{label}")
        reference = _init_outputs(fmu, fresh, base, c.outputs)
        fresh.freeInstance()
        s = fmu.slave(f"deps_{label}")
        try:
            for k in knowns:
                s.reset()
                y0 = _init_outputs(fmu, s, base, c.outputs)
                assert y0 == reference, f"after fmi2Reset ({label}) the outputs differ from a fresh instance's"
                current = base.get(k.name, (k.start == "true") if k.type == "Boolean" else float(k.start))
                fmu.set_values(s, {k.name: _perturbed(k, current)})
                y1 = s.getReal(fmu.vrs(c.outputs))
                observed[(label, k.name)] = {o for o, a, b in zip(c.outputs, y0, y1) if a != b}
        finally:
            s.freeInstance()
    return observed


def test_initial_unknowns_list_every_true_dependency(case, init_observations):
    c, fmu = case
    listed = _deps(fmu.md.initialUnknowns)
    assert set(listed) >= set(c.outputs), f"InitialUnknowns miss outputs: {set(c.outputs) - set(listed)}"
    missing = [f"{out} changes with {known} ({label} point) but InitialUnknowns does not list it"
               for (label, known), changed in init_observations.items() for out in changed
               if listed[out] is not None and known not in listed[out]]
    assert missing == [], "\n".join(missing)


def test_initial_unknowns_list_no_false_dependency(case, init_observations):
    """The listed dependencies are the true ones: each shows at one of the base points."""
    c, fmu = case
    listed = _deps(fmu.md.initialUnknowns)
    seen = {out: set() for out in c.outputs}
    for (_, known), changed in init_observations.items():
        for out in changed:
            seen[out].add(known)
    spurious = {out: sorted(listed[out] - seen[out]) for out in c.outputs if listed[out] is not None and listed[out] - seen[out]}
    assert spurious == {}, f"InitialUnknowns list dependencies no perturbation shows: {spurious}"


@pytest.fixture(scope="module")
def step_observations(case):
    """input -> outputs that change at a communication point when only that input changes,
    50 steps after the generic point with the FMU's drive applied."""
    c, fmu = case
    s = fmu.slave("step_deps")
    observed = {}
    try:
        s.setupExperiment(tolerance=1e-8, startTime=0.0)
        fmu.set_values(s, c.base_points["generic"])
        s.enterInitializationMode()
        s.exitInitializationMode()
        fmu.set_values(s, c.drive)
        t = 0.0
        for _ in range(50):
            s.doStep(t, 1e-3)
            t += 1e-3
        out_vrs = fmu.vrs(c.outputs)
        y0 = s.getReal(out_vrs)
        for name in c.inputs:
            v = fmu.var(name)
            value = s.getReal([v.valueReference])[0]
            fmu.set_values(s, {name: _perturbed(v, value)})
            y1 = s.getReal(out_vrs)
            fmu.set_values(s, {name: value})
            assert s.getReal(out_vrs) == y0, f"restoring {name} does not restore the outputs"
            observed[name] = {o for o, a, b in zip(c.outputs, y0, y1) if a != b}
    finally:
        s.freeInstance()
    return observed


def test_outputs_list_every_direct_input_dependency(case, step_observations):
    c, fmu = case
    listed = _deps(fmu.md.outputs)
    assert set(listed) == set(c.outputs), f"ModelStructure/Outputs: {sorted(listed)}"
    missing = [f"{out} changes at once with {inp} but Outputs does not list it"
               for inp, changed in step_observations.items() for out in changed
               if listed[out] is not None and inp not in listed[out]]
    assert missing == [], "\n".join(missing)


def test_outputs_list_no_false_direct_dependency(case, step_observations):
    _, fmu = case
    listed = _deps(fmu.md.outputs)
    spurious = {out: sorted(inp for inp in deps if out not in step_observations.get(inp, set()))
                for out, deps in listed.items() if deps}
    spurious = {o: d for o, d in spurious.items() if d}
    assert spurious == {}, f"Outputs list direct dependencies that do not exist: {spurious}"
