"""WaterEhaRig.fmu, the EHA bench as an FMU (issues 23, 28): fmpy validates it, Co-Simulation and
Model Exchange agree, and the calibrated twin (`waterjoint package --calibration RESULT.json`)
reproduces the diagnosis's final-model prediction of a real recording through fmpy. The last
needs ../shared/realdata/eha and is skipped, saying so, without it."""

import json
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu, extract
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from conftest import BINARY, REALDATA, ROOT

FMU = ROOT / "fmu" / "WaterEhaRig.fmu"
DATA = REALDATA / "eha"
AMBIENT = 101325.0


def test_fmpy_validates_it():
    assert validate_fmu(str(FMU)) == []


def test_co_simulation_and_model_exchange_agree():
    start = {"n": 1500.0, "u": 200.0}
    cs = simulate_fmu(str(FMU), stop_time=1.0, output_interval=1e-3, relative_tolerance=1e-8, start_values=start)
    me = simulate_fmu(str(FMU), stop_time=1.0, output_interval=1e-3, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8, start_values=start)
    # ME's result has the event points too: compare on the communication grid
    me = {name: np.interp(cs["time"], me["time"], me[name]) for name in ("x", "p_A")}
    assert cs["x"][-1] > 0.01, "the pump at 1500 rpm with the valve at P to A extends the rod"
    for name, scale in [("x", 0.075), ("p_A", 1e6)]:
        assert np.max(np.abs(cs[name] - me[name])) < 1e-4 * scale, name


def read_recording(path):
    """time, n, u and the measured x, p_A, p_B in SI, as the bench reads them (absolute pressures)."""
    header = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    col = {h.split("[")[0]: data[:, k] for k, h in enumerate(header)}
    return dict(time=col["time"], n=col["n"], u=col["u"], x=col["x"] * 1e-3, p_A=col["p_A"] * 1e5 + AMBIENT, p_B=col["p_B"] * 1e5 + AMBIENT)


def run_twin(fmu, rec, start):
    """The twin stepped at the recording's samples, its inputs held over each: x, p_A, p_B at each sample."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="twin")
    slave.instantiate()
    t = rec["time"]
    # the diagnosis simulates the rig at relative tolerance 1e-5
    slave.setupExperiment(tolerance=1e-5, startTime=t[0])
    names = list(start)
    slave.setReal([vr[n] for n in names], [start[n] for n in names])
    inputs = [vr["n"], vr["u"], vr["p_amb"]]
    slave.setReal(inputs, [rec["n"][0], rec["u"][0], AMBIENT])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    outputs = [vr["x"], vr["p_A"], vr["p_B"]]
    trace = np.empty((len(t), 3))
    for k in range(len(t)):
        trace[k] = slave.getReal(outputs)
        slave.setReal(inputs, [rec["n"][k], rec["u"][k], AMBIENT])
        if k + 1 < len(t):
            slave.doStep(t[k], t[k + 1] - t[k])
    slave.terminate()
    slave.freeInstance()
    return trace


@pytest.mark.skipif(not DATA.is_dir(), reason=f"{DATA} is absent: the EHA bench's real recordings are not on this machine")
def test_the_calibrated_twin_reproduces_the_diagnosis(tmp_path):
    recording = DATA / "L3_S2.csv"
    result = tmp_path / "L3_S2.json"
    subprocess.run([str(BINARY), "diagnose", "--preset", "eha_bench", str(recording), "--json", str(result)], check=True, capture_output=True)
    diagnosis = json.loads(result.read_text())
    twin = tmp_path / "twin.fmu"
    subprocess.run([str(BINARY), "package", "--calibration", str(result), "--out", str(twin)], check=True, capture_output=True)
    assert validate_fmu(str(twin)) == []
    md = read_model_description(str(twin))
    starts = {v.name: float(v.start) for v in md.modelVariables if v.start is not None and v.type == "Real"}
    for name, value in diagnosis["calibrated_parameters"].items():
        assert starts[name] == pytest.approx(value, rel=1e-12), f"{name}: the twin's start value is the calibrated one"

    rec = read_recording(recording)
    (run,) = diagnosis["recordings"]
    settle = int(round(0.2 / ((rec["time"][-1] - rec["time"][0]) / (len(rec["time"]) - 1))))
    start = {"p_A_0": float(np.mean(rec["p_A"][:settle])), "p_B_0": float(np.mean(rec["p_B"][:settle])), "x_0": float(rec["x"][0])}
    # the recording's own conditions, as the diagnosis fitted them on its first move
    start.update({name: value[0] for name, value in run["conditions"].items()})
    trace = run_twin(twin, rec, start)
    a = int(np.searchsorted(rec["time"], run["held_out"][0] - 1e-9))
    b = int(np.searchsorted(rec["time"], run["held_out"][1] - 1e-9)) + 1
    for k, signal in enumerate(["x", "p_A", "p_B"]):
        measured = rec[signal][a:b]
        nrmse = np.sqrt(np.mean((trace[a:b, k] - measured) ** 2)) / (measured.max() - measured.min())
        assert nrmse == pytest.approx(run["nrmse"]["final"][signal], rel=1e-6), signal
        assert nrmse < run["nrmse"]["baseline"][signal], f"{signal}: the calibrated twin predicts better than the documented model"


def test_a_calibration_for_no_joint_is_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"preset": "no_such", "calibrated_parameters": {}}))
    out = subprocess.run([str(BINARY), "package", "--calibration", str(bad), "--out", str(tmp_path / "x.fmu")], capture_output=True, text=True)
    assert out.returncode != 0 and "unknown preset 'no_such'" in out.stderr
    assert not (tmp_path / "x.fmu").exists()
    bad.write_text(json.dumps({"preset": "eha_bench", "calibrated_parameters": {"pump.D": -1.0}}))
    out = subprocess.run([str(BINARY), "package", "--calibration", str(bad), "--out", str(tmp_path / "x.fmu")], capture_output=True, text=True)
    assert out.returncode != 0 and "pump.D" in out.stderr
    assert not (tmp_path / "x.fmu").exists()
