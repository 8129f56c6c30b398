"""The packaged linear-joint FMU (fmu/WaterLinearJoint.fmu) against FMI 2.0, as
test_fmu_validation.py checks WaterJoint.fmu: fmpy's validation, a default simulation,
the header and capability flags, the GUID the binary accepts, the start values against the
default preset's .ssv, the archive, and the true ModelStructure dependencies by
perturbation (both directions). The same shared library serves both FMUs."""
import pathlib
import zipfile

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT
from fmu_helpers import Fmu

LINEAR_FMU = ROOT / "fmu" / "WaterLinearJoint.fmu"
OUTPUTS = ["x", "v", "p_A", "p_B", "p_Sv", "x_v", "F_hyd", "F_fric", "Q_A", "Q_B", "Q_S", "Q_P", "Q_T", "Q_L", "Q_relief"]
INPUTS = ["u", "F_ext", "p_S", "p_T", "x_in", "v_in"]


def require_linear_fmu():
    assert LINEAR_FMU.is_file(), f"{LINEAR_FMU} does not exist: `cargo build --release && ./target/release/waterjoint package`"
    return LINEAR_FMU


@pytest.fixture(scope="module")
def fmu():
    f = Fmu(require_linear_fmu())
    yield f
    f.close()


def test_fmpy_validation_reports_no_problems():
    assert validate_fmu(str(require_linear_fmu())) == []


def test_default_experiment_runs_with_finite_outputs_and_moves_on_command():
    result = simulate_fmu(str(require_linear_fmu()), stop_time=1.0, output_interval=1e-3, start_values={"u": 0.5})
    for name in OUTPUTS:
        assert all(abs(v) < float("inf") for v in result[name]), name
    # mid-stroke at rest, then extending at about half the saturated speed
    assert result["x"][0] == pytest.approx(0.6)
    assert 0.3 < result["v"][-1] < 0.6


def test_header_and_capabilities(fmu):
    md = fmu.md
    assert md.modelName == "WaterLinearJoint"
    assert md.coSimulation.modelIdentifier == "WaterLinearJoint"
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    names = {v.name for v in md.modelVariables}
    assert set(OUTPUTS + INPUTS) <= names
    assert {"cylinder.A_A", "passive.A_S", "supply.V_acc", "load.incline", "friction.b_v", "valve.Q_rated"} <= names


def test_guid_of_the_xml_is_accepted_and_differs_from_the_rotary_fmu(fmu):
    s = fmu.slave("guid")
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    assert s.getReal([fmu.var("x").valueReference])[0] == pytest.approx(0.6)
    s.freeInstance()
    rotary = read_model_description(str(ROOT / "fmu" / "WaterJoint.fmu"))
    assert rotary.guid != fmu.md.guid


def test_start_values_are_the_default_preset_file(fmu):
    import xml.etree.ElementTree as ET
    ns = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    with zipfile.ZipFile(require_linear_fmu()) as zf:
        names = zf.namelist()
        ssv = ET.fromstring(zf.read("resources/cea_linear_with_passive.ssv"))
    assert "resources/cea_linear_without_passive.ssv" in names and "documentation/index.html" in names
    assert "binaries/linux64/WaterLinearJoint.so" in names
    checked = 0
    for p in ssv.findall(".//ssv:Parameter", ns):
        value = float(p.find("ssv:Real", ns).get("value"))
        assert float(fmu.var(p.get("name")).start) == pytest.approx(value, rel=1e-12), p.get("name")
        checked += 1
    assert checked > 40


def test_packaged_library_is_the_current_build():
    built = (ROOT / "target" / "release" / "libwaterjoint.so").read_bytes()
    with zipfile.ZipFile(require_linear_fmu()) as zf:
        assert zf.read("binaries/linux64/WaterLinearJoint.so") == built, "re-run `waterjoint package`"


# ---------------------------------------------------------------- true dependencies

def _perturbed(v, base):
    if v.type == "Boolean":
        return not base
    if v.type == "Integer":
        return 1 - int(base)
    nominal = abs(float(v.nominal)) if v.nominal else 1.0
    return base + 1e-3 * max(abs(base), nominal)


# Base points where every listed dependency can show: the defaults (balance at rest),
# explicit start pressures near supply and tank (laminar orifices) with the spool open, a
# slow speed and a Stribeck peak, the balance on an inclined axis, and a supply node above
# the relief's cracking pressure.
BASE_POINTS = {
    "defaults": {},
    "generic": {"explicit_start_pressures": True, "p_A_0": 211e5 - 0.5e5, "p_B_0": 1e5 + 0.5e5, "p_Sv_0": 211e5 - 0.3e5,
                "x_v_0": 0.3, "v_0": 2e-3, "x_0": 0.4, "friction.F_s": 600.0, "load.incline": 0.3},
    "inclined": {"load.incline": 0.3, "x_v_0": 0.3, "v_0": 2e-3},
    "relief": {"explicit_start_pressures": True, "p_A_0": 150e5, "p_B_0": 60e5, "p_Sv_0": 252e5, "x_v_0": 0.3},
}


def _init_outputs(fmu, slave, values):
    slave.setupExperiment(tolerance=1e-8, startTime=0.0)
    fmu.set_values(slave, values)
    slave.enterInitializationMode()
    return slave.getReal(fmu.vrs(OUTPUTS))


def _deps(unknowns):
    return {u.variable.name: None if u.dependencies is None else {d.name for d in u.dependencies} for u in unknowns}


@pytest.fixture(scope="module")
def init_observations(fmu):
    knowns = [v for v in fmu.md.modelVariables if v.causality in ("input", "parameter")]
    observed = {}
    for label, base in BASE_POINTS.items():
        s = fmu.slave(f"deps_{label}")
        try:
            for k in knowns:
                s.reset()
                y0 = _init_outputs(fmu, s, base)
                current = base.get(k.name, (k.start == "true") if k.type == "Boolean" else float(k.start))
                fmu.set_values(s, {k.name: _perturbed(k, current)})
                y1 = s.getReal(fmu.vrs(OUTPUTS))
                observed[(label, k.name)] = {o for o, a, b in zip(OUTPUTS, y0, y1) if a != b}
        finally:
            s.freeInstance()
    return observed


def test_initial_unknowns_list_every_true_dependency(fmu, init_observations):
    listed = _deps(fmu.md.initialUnknowns)
    missing = [f"{out} changes with {known} ({label})" for (label, known), changed in init_observations.items()
               for out in changed if listed[out] is not None and known not in listed[out]]
    assert missing == [], "\n".join(missing)


def test_initial_unknowns_list_no_false_dependency(fmu, init_observations):
    listed = _deps(fmu.md.initialUnknowns)
    seen = {out: set() for out in OUTPUTS}
    for (_, known), changed in init_observations.items():
        for out in changed:
            seen[out].add(known)
    spurious = {out: sorted(listed[out] - seen[out]) for out in OUTPUTS if listed[out] is not None and listed[out] - seen[out]}
    assert spurious == {}, f"InitialUnknowns list dependencies no perturbation shows: {spurious}"


@pytest.fixture(scope="module")
def step_observations(fmu):
    s = fmu.slave("step_deps")
    observed = {}
    try:
        s.setupExperiment(tolerance=1e-8, startTime=0.0)
        fmu.set_values(s, BASE_POINTS["generic"])
        s.enterInitializationMode()
        s.exitInitializationMode()
        fmu.set_values(s, {"u": 0.3, "F_ext": 500.0})
        t = 0.0
        for _ in range(50):
            s.doStep(t, 1e-3)
            t += 1e-3
        out_vrs = fmu.vrs(OUTPUTS)
        y0 = s.getReal(out_vrs)
        for name in INPUTS:
            v = fmu.var(name)
            value = s.getReal([v.valueReference])[0]
            fmu.set_values(s, {name: _perturbed(v, value)})
            y1 = s.getReal(out_vrs)
            fmu.set_values(s, {name: value})
            assert s.getReal(out_vrs) == y0, f"restoring {name} does not restore the outputs"
            observed[name] = {o for o, a, b in zip(OUTPUTS, y0, y1) if a != b}
    finally:
        s.freeInstance()
    return observed


def test_outputs_list_every_direct_input_dependency(fmu, step_observations):
    listed = _deps(fmu.md.outputs)
    assert set(listed) == set(OUTPUTS)
    missing = [f"{out} changes at once with {inp}" for inp, changed in step_observations.items() for out in changed
               if listed[out] is not None and inp not in listed[out]]
    assert missing == [], "\n".join(missing)


def test_outputs_list_no_false_direct_dependency(fmu, step_observations):
    listed = _deps(fmu.md.outputs)
    spurious = {out: sorted(i for i in deps if out not in step_observations.get(i, set())) for out, deps in listed.items() if deps}
    spurious = {o: d for o, d in spurious.items() if d}
    assert spurious == {}, f"Outputs list direct dependencies that do not exist: {spurious}"
