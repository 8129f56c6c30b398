"""The packaged linear-joint FMU (fmu/WaterLinearJoint.fmu) against FMI 2.0, as
test_fmu_validation.py checks WaterJoint.fmu: fmpy's validation, a default simulation,
the header and capability flags, the GUID the binary accepts, the start values against the
default preset's .ssv and the archive; its true ModelStructure dependencies are checked
with the rotary FMU's in test_true_dependencies.py. The same shared library serves both FMUs."""
import zipfile

import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT
from fmu_helpers import LINEAR_INPUTS as INPUTS, LINEAR_OUTPUTS as OUTPUTS, Fmu, require_linear_fmu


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
