"""The packaged FMU (fmu/WaterJoint.fmu) against FMI 2.0 and the issue's
requirements: fmpy's validation, a default simulation, the modelDescription
(descriptions, units, display units, capability flags, GUID, spec names and
defaults) and the start-pressure switch; the true ModelStructure dependencies of
both FMUs are in test_true_dependencies.py."""
import math
import re
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT
from fmu_helpers import INITIALS, INPUTS, OUTPUTS, Fmu, LogCapture, require_fmu

DEG = 180.0 / math.pi


@pytest.fixture(scope="module")
def fmu():
    f = Fmu(require_fmu())
    yield f
    f.close()


# ---------------------------------------------------------------- validation and simulation

def test_fmpy_validation_reports_no_problems():
    problems = validate_fmu(str(require_fmu()))
    assert problems == [], "fmpy.validation.validate_fmu:\n" + "\n".join(problems)


def test_simulate_fmu_default_experiment_runs_to_10_s_with_finite_outputs(fmu):
    result = simulate_fmu(str(fmu.path))  # DefaultExperiment: 0..10 s, step 1e-3, tolerance 1e-6
    assert result["time"][0] == pytest.approx(0.0)
    assert result["time"][-1] == pytest.approx(10.0, abs=1e-9)
    names = result.dtype.names
    for out in OUTPUTS:
        assert out in names, f"output {out} not recorded by simulate_fmu"
        assert np.all(np.isfinite(result[out])), f"{out} is not finite"
    # At rest with the valve closed, gravity at theta = 0 exerts no torque: the joint stays near 0.
    assert np.max(np.abs(result["theta"])) < 1e-2


# ---------------------------------------------------------------- modelDescription

def test_model_description_header_and_default_experiment(fmu):
    md = fmu.md
    assert md.fmiVersion == "2.0"
    assert md.variableNamingConvention == "structured"
    assert md.coSimulation is not None and md.coSimulation.modelIdentifier == "WaterJoint"
    assert md.modelExchange is not None and md.modelExchange.modelIdentifier == "WaterJoint"
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize), float(de.tolerance)) == (0.0, 10.0, 1e-3, 1e-6)
    categories = {c.name for c in md.logCategories}
    for needed in ["logStatusError", "logStatusWarning", "logAll"]:
        assert needed in categories, f"log category {needed} missing: {sorted(categories)}"


def test_capability_flags(fmu):
    cs = fmu.md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize is True
    assert cs.canGetAndSetFMUstate is True
    assert cs.canSerializeFMUstate is True
    # Not implemented (fmi2SetRealInputDerivatives returns fmi2Error): must be false.
    assert not cs.canInterpolateInputs
    assert not cs.maxOutputDerivativeOrder
    # fmi2GetDirectionalDerivative, in both interfaces (python_checks/test_model_exchange.py)
    assert cs.providesDirectionalDerivative and fmu.md.modelExchange.providesDirectionalDerivative


def test_every_variable_has_a_description(fmu):
    missing = [v.name for v in fmu.md.modelVariables if not (v.description and v.description.strip())]
    assert missing == [], f"variables without description: {missing}"


def test_every_real_unit_is_defined_with_consistent_display_units(fmu):
    units = {u.name: u for u in fmu.md.unitDefinitions}
    undefined, bad_display = [], []
    for v in fmu.md.modelVariables:
        if v.type != "Real" or v.unit is None:
            continue
        if v.unit not in units:
            undefined.append((v.name, v.unit))
        elif v.displayUnit is not None and v.displayUnit not in {d.name for d in units[v.unit].displayUnits}:
            bad_display.append((v.name, v.unit, v.displayUnit))
    assert undefined == [], f"units not in UnitDefinitions: {undefined}"
    assert bad_display == [], f"displayUnit not defined for its unit: {bad_display}"


def _display(units, unit, name):
    assert unit in units, f"unit {unit} missing from UnitDefinitions"
    d = {x.name: x for x in units[unit].displayUnits}
    assert name in d, f"{unit} has no display unit {name}: {sorted(d)}"
    return d[name]


def test_display_units(fmu):
    units = {u.name: u for u in fmu.md.unitDefinitions}
    checks = [("Pa", "bar", 1e-5), ("m3/s", "L/min", 6e4), ("rad", "deg", DEG)]
    for unit, name, factor in checks:
        d = _display(units, unit, name)
        assert d.factor == pytest.approx(factor, rel=1e-12), f"{unit} -> {name} factor {d.factor}"
        assert d.offset == 0.0
    rads = {x.name: x for x in units["rad/s"].displayUnits} if "rad/s" in units else {}
    assert {"rpm", "deg/s"} & set(rads), f"rad/s needs rpm or deg/s, has {sorted(rads)}"
    if "rpm" in rads:
        assert rads["rpm"].factor == pytest.approx(30.0 / math.pi, rel=1e-12)
    if "deg/s" in rads:
        assert rads["deg/s"].factor == pytest.approx(DEG, rel=1e-12)
    # The base units say what the unit is.
    pa = units["Pa"].baseUnit
    assert (pa.kg, pa.m, pa.s) == (1, -1, -2)
    q = units["m3/s"].baseUnit
    assert (q.m, q.s) == (3, -1)


def test_guid_in_xml_is_the_one_the_binary_accepts(fmu):
    guid = fmu.md.guid
    assert re.fullmatch(r"\{[0-9a-f]{8}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{4}-[0-9a-f]{12}\}", guid), guid
    good = fmu.slave("right_guid")
    good.freeInstance()
    # One hex digit changed: fmi2Instantiate must return NULL and say why.
    digit = guid[1]
    wrong = guid[0] + ("0" if digit != "0" else "1") + guid[2:]
    log = LogCapture()
    with pytest.raises(Exception, match="Failed to instantiate"):
        fmu.slave("wrong_guid", guid=wrong, callbacks=log.callbacks)
    assert any("GUID" in m for _, _, m in log.messages), f"no GUID message logged: {log.messages}"


def _spec_parameters():
    """(name, default, unit) rows of the spec's parameter table."""
    text = (ROOT / "docs" / "spec.md").read_text()
    section = text.split("## Parameters and their defaults", 1)[1].split("\n## ", 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) < 3 or "`" not in cells[0]:
            continue
        names = re.findall(r"`([^`]+)`", cells[0])
        numbers = re.findall(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?", cells[1].split("(")[0])
        assert len(numbers) == len(names), f"cannot read defaults of {names}: {cells[1]!r}"
        for n, x in zip(names, numbers):
            rows.append((n, float(x), cells[2]))
    assert len(rows) >= 25, f"spec table parsed to only {len(rows)} rows"
    return rows


def test_variables_are_named_as_the_spec_with_its_defaults_and_units(fmu):
    for name in INPUTS:
        assert fmu.var(name).causality == "input" and fmu.var(name).type == "Real"
    for name in OUTPUTS:
        assert fmu.var(name).causality == "output" and fmu.var(name).type == "Real"
    for name in INITIALS:
        v = fmu.var(name)
        assert v.causality == "parameter"
    assert fmu.var("explicit_start_pressures").type == "Boolean"
    assert fmu.var("explicit_start_pressures").causality == "parameter"
    mismatches = []
    for name, default, unit in _spec_parameters():
        v = fmu.var(name)
        if not (name in INPUTS or v.causality == "parameter"):
            mismatches.append(f"{name}: causality {v.causality}")
        if v.start is None or float(v.start) != pytest.approx(default, rel=1e-4):
            mismatches.append(f"{name}: start {v.start}, spec {default}")
        spec_unit = None if unit == "1" else unit.replace("·", ".")
        if v.unit != spec_unit:
            mismatches.append(f"{name}: unit {v.unit!r}, spec {unit!r}")
    assert mismatches == [], "\n".join(mismatches)
    # Initial state defaults (spec): x_v = theta = omega = 0.
    for name in ["x_v_0", "theta_0", "omega_0"]:
        assert float(fmu.var(name).start) == 0.0


def test_start_values_are_the_maestro_water_preset_file(fmu):
    preset = fmu.ssv("maestro_water")
    diffs = {n: (x, fmu.var(n).start) for n, x in preset.items() if float(fmu.var(n).start) != pytest.approx(x, rel=1e-12)}
    assert diffs == {}, f"resources/maestro_water.ssv differs from the start values: {diffs}"
    iha = fmu.ssv("iha_tapwater")
    assert iha["p_S"] == 141e5 and iha["load.J"] == 31.2  # spec's iha_tapwater preset


def test_archive_has_documentation_and_presets(fmu):
    with zipfile.ZipFile(fmu.path) as zf:
        names = zf.namelist()
        doc = zf.read("documentation/index.html").decode()
    assert "binaries/linux64/WaterJoint.so" in names
    for s in ["explicit_start_pressures", "iha_tapwater", "fmpy", "p_A_0"]:
        assert s in doc, f"documentation/index.html does not mention {s}"


def test_packaged_fmu_is_the_current_build(fmu):
    """fmu/WaterJoint.fmu must hold what `cargo build --release` just built, or every check
    here tests a stale FMU: run `./target/release/waterjoint package` after the build."""
    library = ROOT / "target" / "release" / "libwaterjoint.so"
    description = ROOT / "model_description" / "modelDescription.xml"
    assert library.is_file(), f"{library} missing: run cargo build --release"
    with zipfile.ZipFile(fmu.path) as zf:
        packaged_so = zf.read("binaries/linux64/WaterJoint.so")
        packaged_md = zf.read("modelDescription.xml")
    same_md = packaged_md == description.read_bytes()
    assert same_md, "fmu/WaterJoint.fmu has an old modelDescription.xml: re-run `waterjoint package`"
    built = library.read_bytes()
    same_so = packaged_so == built
    assert same_so, (f"fmu/WaterJoint.fmu holds a WaterJoint.so ({len(packaged_so)} bytes) that is not "
                     f"target/release/libwaterjoint.so ({len(built)} bytes): re-run `waterjoint package`")


# ---------------------------------------------------------------- start pressures

def _start_pressures(fmu, values):
    """p_A, p_B in initialization mode and right after fmi2ExitInitializationMode."""
    s = fmu.slave("start_pressures")
    try:
        s.setupExperiment(tolerance=1e-8, startTime=0.0)
        fmu.set_values(s, values)
        s.enterInitializationMode()
        during = s.getReal(fmu.vrs(["p_A", "p_B"]))
        s.exitInitializationMode()
        after = s.getReal(fmu.vrs(["p_A", "p_B"]))
    finally:
        s.freeInstance()
    return during, after


def test_balanced_start_pressures_follow_the_supply(fmu):
    p_s, p_t = 150e5, 2e5
    assert float(fmu.var("p_S").start) != p_s
    assert fmu.var("explicit_start_pressures").start == "false"
    # explicit false (default): p_A_0/p_B_0 are ignored, both start at (p_S + p_T)/2.
    during, after = _start_pressures(fmu, {"p_S": p_s, "p_T": p_t, "p_A_0": 120e5, "p_B_0": 40e5})
    balance = (p_s + p_t) / 2
    assert during == pytest.approx([balance, balance], rel=1e-15)
    assert after == pytest.approx([balance, balance], rel=1e-15)
    during, after = _start_pressures(fmu, {"p_S": p_s, "explicit_start_pressures": False})
    assert during == pytest.approx([(p_s + 1e5) / 2] * 2, rel=1e-15) and after == during
    # explicit true: p_A_0 and p_B_0, whatever the supply.
    during, after = _start_pressures(fmu, {"p_S": p_s, "p_T": p_t, "explicit_start_pressures": True,
                                           "p_A_0": 120e5, "p_B_0": 40e5})
    assert during == pytest.approx([120e5, 40e5], rel=1e-15)
    assert after == pytest.approx([120e5, 40e5], rel=1e-15)
