"""Co-simulation of WaterJoint.fmu with third-party FMUs built by pythonfmu at test time
(python_checks/cosim/), stepped by an fmpy master at 1 ms: each seed scenario's key
figure, with a tolerance justified by the seed, and the independence of instances."""
import sys

import numpy as np
import pytest

from conftest import ROOT
from fmu_helpers import load_vector, require_fmu

sys.path.insert(0, str(ROOT / "python_checks" / "cosim"))
import container  # noqa: E402
import coupling_sweep as W  # noqa: E402
import scenarios as S  # noqa: E402


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    require_fmu()
    m = S.Models(tmp_path_factory.mktemp("pythonfmu"))  # pythonfmu build -f <model>.py -d <tmp>
    yield m
    m.close()


def test_pythonfmu_models_are_fmi2_co_simulation(models):
    for name in S.master.SOURCES:
        md = models.fmus[name].md
        assert md.fmiVersion == "2.0" and md.coSimulation is not None
        assert "PythonFMU" in md.generationTool


def test_1_maestro_position_step(models):
    f = S.maestro_position_step(models)
    # Seed 000 §3.2: "time response for a 2 rad step close to 1 s", set by the 2.4 rad/s speed limit.
    assert 0.8 <= f["t95_s"] <= 1.2, f
    # "A good tuning gives an overshoot close to 3 %": 3 % +- 1.5 % (half of it; a second-order
    # loop's 1.5 % and 4.5 % are zeta 0.80 and 0.70, the span of a "good tuning").
    assert f["overshoot_pct"] == pytest.approx(3.0, abs=1.5), f
    # The integral leaves no load droop: within the seed's 0.65 mrad position resolution.
    assert abs(f["ss_error"]) < 0.65e-3, f


def test_2_iha_valve_step_matches_the_spec_vector(models):
    f = S.iha_valve_step(models)
    ref = load_vector("iha_valve_step")
    plateau = (ref["time"] > 0.6) & (ref["time"] < 1.1)
    # Seed 001 Fig. 7-8 give no numbers in the text; the spec's vector of the same test does.
    assert f["plateau_speed_rad_s"] == pytest.approx(float(np.mean(ref["omega"][plateau])), rel=1e-3)
    assert f["final_angle_rad"] == pytest.approx(float(ref["theta"][-1]), abs=1e-3)
    assert f["peak_pressure_bar"] == pytest.approx(305.0, abs=5.0)  # spec: "pressure peak of about 305 bar"


def test_3_maestro_force_step(models):
    f = S.maestro_force_step(models)
    # Seed 000 Table 3 (water): overshoot 48 %, time response 6 ms. The gain is tuned to the
    # overshoot; the response time then follows from the model. 1 ms sampling: +-2 ms.
    assert f["overshoot_pct"] == pytest.approx(48.0, abs=10.0), f
    assert f["response_time_ms"] == pytest.approx(6.0, abs=2.0), f


def test_4_manipulator_path(models):
    f = S.manipulator_path(models)
    # Seed 001 Fig. 12 gives no numbers in the text ("acceptable accuracy" at slow speed):
    # bound the error at 3 % of the 1.9 m reach (max) and half that (RMS).
    assert f["max_error_mm"] < 57.0, f
    assert f["rms_error_mm"] < 28.0, f
    assert f["duration_s"] > 10.0 and f["path_length_m"] > 1.0


def test_5_maestro_endurance(models):
    f = S.maestro_endurance(models)
    # Seed 000 §3.3: 65 s, mean 0.21 rad/s, max 0.75 rad/s.
    assert f["duration_s"] == pytest.approx(65.0)
    assert f["mean_speed_rad_s"] == pytest.approx(0.21, rel=0.01)
    assert f["max_speed_rad_s"] == pytest.approx(0.75, rel=0.01)
    # Fig. 10: the current differs with the payload although the trajectory is the same.
    rms = [f["payloads"][k]["u_rms_pct"] for k in ("260", "545", "833")]
    assert rms[0] < rms[1] < rms[2], rms
    assert all(f["payloads"][k]["u_max_pct"] <= 100.0 for k in f["payloads"])


def test_6_pressure_valve_force_step(models):
    f = S.pressure_force_step(models)
    a, b, flow = f["open_loop"], f["closed_loop"], f["flow_valve"]
    # The gain is read off the FMU: seed 000 §4.1's 210 bar at 10 mA is 21 bar/mA; the vane's
    # cross-vane leakage may take a few % off it.
    assert f["K_bar_per_mA"] == pytest.approx(21.0, rel=0.05), f
    # Seed 000 §4: the current sets a pressure difference. So the calibrated current alone lands
    # on the torque (2 %: the gain curve barely bends between 1 and 1.24 mA), and the valve's
    # internal pressure feedback damps the step, where the flow valve's loop overshoots ~47 %.
    assert abs(a["ss_error_Nm"]) < 0.02 * 160.0, f
    assert a["overshoot_pct"] < min(5.0, flow["overshoot_pct"] / 5), f
    # Closed loop, tuned to the flow loop's speed (1 ms sampling: +1 ms): less than half its overshoot.
    assert b["response_time_ms"] <= flow["response_time_ms"] + 1.0 + 1e-9, f
    assert b["overshoot_pct"] < flow["overshoot_pct"] / 2, f
    # A static loop gain g divides the feed-forward's residual error by 1 + g.
    assert b["ss_error_Nm"] == pytest.approx(a["ss_error_Nm"] / (1 + f["g"]), rel=0.1), f


def test_coupling_step_sweep(models):
    """docs/coupling.md, measured: a joint lifting a link, each coupling against torque coupling at 0.1 ms."""
    ref = W.run(models, "torque", 1e-4)
    f = {(c, h): W.compare(W.run(models, c, h * 1e-3), ref, h * 1e-3)
         for c, h in [("torque", 1), ("torque", 10), ("motion", 2), ("motion", 5), ("reaction 9", 1), ("reaction 4", 1)]}
    # Torque coupling keeps the hydraulics inside the FMU: at 1 ms within the seed's 0.65 mrad
    # position resolution, and still stable at 10 ms.
    assert f["torque", 1]["verdict"] == "stable" and f["torque", 1]["theta_err_mrad"] < 0.65, f
    assert f["torque", 10]["verdict"] == "stable", f
    # Motion coupling holds the hydraulic torque over the step: stable at 2 ms, rings at 5 ms once
    # the valve has closed (omega_h*h = 0.16 and 0.41, omega_h = 81 rad/s).
    assert f["motion", 2]["verdict"] == "stable", f
    assert f["motion", 5]["verdict"] == "limit cycle", f
    # Added mass: a reaction-torque link with more inertia than the joint keeps diverges even at
    # 1 ms; with less it is stable.
    assert f["reaction 9", 1]["verdict"] == "diverges", f
    assert f["reaction 4", 1]["verdict"] == "stable", f


def test_container_fmu_matches_the_master_loop(models, tmp_path):
    """Scenario 1 as one fmpy container FMU (WaterJoint + pythonfmu controller), run by simulate_fmu."""
    Kp, Kv = 5.0, 0.1
    gains = {"Kp": Kp, "Kv": Kv, "Ki": S.position_loop_Ki(Kp, Kv, 2 ** -0.5)}
    fmu = container.build(S.master.WATERJOINT, models.paths["PositionController"], tmp_path / "PositionLoop.fmu", S.H, gains)
    t, theta, _ = container.position_step(fmu, S.H)
    got, want = S.step_metrics(t, theta, 0.2, 2.0), S.maestro_position_step(models)
    # Same models and step; the container may order the exchange differently: one step (1 ms).
    for k in ("t95_s", "rise_10_90_s", "settling_2pct_s"):
        assert got[k] == pytest.approx(want[k], abs=S.H + 1e-9), (k, got, want)
    assert got["overshoot_pct"] == pytest.approx(want["overshoot_pct"], abs=0.05), (got, want)
    assert got["ss_error"] == pytest.approx(want["ss_error"], abs=1e-4), (got, want)


def _run(components, steps=300):
    out = {name: [] for name, _, _ in components}
    for k in range(steps):
        for name, comp, gains in components:
            t = k * S.H
            comp.set({"u": 0.4 * np.sin(2 * np.pi * gains * t)})
            comp.step(t, S.H)
            out[name].append(comp.getter(["theta", "p_A", "tau_hyd"])())
    return {n: np.array(v) for n, v in out.items()}


def test_three_waterjoint_instances_with_different_parameters_stay_independent(models):
    settings = [("a", {"actuator.D": 1.54e-4, "valve.f_n": 22.0}, 1.0),
                ("b", {"actuator.D": 7.5e-5, "load.M_x": 0.0}, 2.0),
                ("c", dict(S.IHA, coupling=1), 3.0)]
    together = [(n, models.instance("WaterJoint", n, s, tolerance=1e-7), g) for n, s, g in settings]
    interleaved = _run(together)
    for _, c, _ in together:
        c.free()
    for n, s, g in settings:
        alone = models.instance("WaterJoint", n, s, tolerance=1e-7)
        ref = _run([(n, alone, g)])[n]
        alone.free()
        assert np.array_equal(ref, interleaved[n]), f"instance {n} differs when run next to the others"
    assert not np.array_equal(interleaved["a"], interleaved["b"])


def test_motion_inputs_have_no_direct_feedthrough(models):
    """ModelStructure lists no output depending on theta_in/omega_in: true also in motion coupling."""
    j = models.instance("WaterJoint", "feedthrough", {"coupling": 1})
    j.set({"u": 0.3, "theta_in": 0.2, "omega_in": 0.4})
    j.step(0.0, S.H)
    names = ["theta", "omega", "p_A", "p_B", "tau_hyd", "tau_fric", "Q_A", "Q_L"]
    before = j.getter(names)()
    j.set({"theta_in": 0.5, "omega_in": -1.0})
    assert j.getter(names)() == before
    j.free()
