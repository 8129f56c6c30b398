"""The diagnosis, end to end through the CLI: the practice recordings, the
acceptance run on generated recordings, and bad recordings."""
import json
import subprocess
import warnings

import pytest

from conftest import BINARY, DATA, ROOT

PRACTICE = DATA / "recordings" / "practice"
TRUTH = json.loads((PRACTICE / "truth.json").read_text())
PRACTICE2 = DATA / "recordings" / "practice2"
TRUTH2 = json.loads((PRACTICE2 / "truth.json").read_text())
# The keys the diagnosis issues added to the first version's.
ADDED_KEYS = {"warnings", "effects", "remaining", "remaining_bound", "closure", "alternatives", "remaining_windows", "sampling", "ignored_columns", "read_as"}


def diagnosed(recording, preset, tmp_path):
    """The JSON result of `waterjoint diagnose` on `recording` against `preset`."""
    out = tmp_path / "d.json"
    subprocess.run([BINARY, "diagnose", recording, "--preset", preset, "--json", out], check=True, capture_output=True)
    return json.loads(out.read_text())


def same_verdict(a, b):
    """Verdicts compared as sets of effect ids ("a+b" is "b+a")."""
    return set(a.split("+")) == set(b.split("+"))


@pytest.mark.parametrize("case", sorted(TRUTH))
def test_practice_recording_gets_the_right_verdict(case, tmp_path):
    truth = TRUTH[case]
    d = diagnosed(PRACTICE / f"{case}.csv", truth["preset"], tmp_path)
    assert d["verdict"] == truth["effect"], d["findings"][:2]
    # the first version's keys stay; later keys come only from the documented additions
    assert {"verdict", "findings", "mismatch_windows", "noise"} <= set(d), set(d)
    assert set(d) - {"verdict", "findings", "mismatch_windows", "noise"} <= ADDED_KEYS, set(d)
    assert all(isinstance(w, str) for w in d["warnings"])
    if truth["effect"] == "none":
        # Nothing missing: no window where an equation exceeds the sensor noise.
        assert d["mismatch_windows"] == []
    else:
        best = d["findings"][0]
        assert best["effect"] == truth["effect"]
        assert best["delta_bic"] < -10
        assert any(w["t_end"] > w["t_start"] for w in d["mismatch_windows"])


@pytest.mark.parametrize("case", sorted(TRUTH2))
def test_practice2_recording_gets_the_right_verdict(case, tmp_path):
    """Two effects at once, physics outside the library, a set-up error."""
    truth = TRUTH2[case]
    d = diagnosed(PRACTICE2 / f"{case}.csv", truth["preset"], tmp_path)
    assert same_verdict(d["verdict"], truth["effect"]), (d["verdict"], d["effects"], d["remaining"], d["warnings"])
    if truth["effect"] != "unexplained":
        assert set(d["effects"]) == set(truth["effect"].split("+"))
        named = {f["effect"]: f for f in d["findings"] if f["in_model"]}
        for name, value in truth["effect_params"].items():
            lo, hi = next(f["ci95"][name] for f in named.values() if name in f["ci95"])
            assert lo <= value <= hi, (name, value, lo, hi)
        assert all(v < 2.0 for v in d["remaining"].values()), d["remaining"]
    else:
        # Effects shown beside an unexplained verdict leave a remainder above the noise's bound.
        assert not any(f["in_model"] for f in d["findings"]) or any(v >= d["remaining_bound"][s] for s, v in d["remaining"].items()) or d["warnings"]


def test_generated_recordings_meet_the_acceptance(tmp_path):
    """42 recordings (6 per effect and 6 without) with random magnitudes and seeds (python_checks/evaluate_diagnosis.py)."""
    out = ROOT / "out" / "diagnosis_evaluation.md"
    result = subprocess.run([ROOT / ".venv" / "bin" / "python", ROOT / "python_checks" / "evaluate_diagnosis.py",
                             "--count", "42", "--seed", "7", "--out", out], capture_output=True, text=True)
    print(result.stdout)
    assert result.returncode == 0, result.stdout + result.stderr


# Families of `evaluate_diagnosis.py --family` whose acceptance fails CI in the quick form. The
# families whose target is 100 % are gated; the ratio targets (pairs >= 90 %, closure >= 75 %,
# intervals >= 90 %) cannot be judged on the quick form's 3-5 cases, so they are printed and a
# failure is a warning: the full evaluation (`--family all`) judges them.
FAMILIES_GATED = {"single", "setup", "none", "linear_single", "linear_setup", "linear_none"}


def test_recording_families_are_reported(tmp_path):
    """A few cases of every family (--quick); the gated families must meet the issue's acceptance."""
    summary_file = tmp_path / "families.json"
    result = subprocess.run([ROOT / ".venv" / "bin" / "python", ROOT / "python_checks" / "evaluate_diagnosis.py",
                             "--family", "all", "--quick", "--summary", summary_file,
                             "--out", ROOT / "out" / "diagnosis_families_quick.md"], capture_output=True, text=True)
    print(result.stdout)
    assert summary_file.exists(), result.stdout + result.stderr
    summary = json.loads(summary_file.read_text())
    assert set(summary) >= {"single", "pair", "outside", "setup", "none"}, summary
    failing = sorted(f for f, s in summary.items() if not s["pass"])
    assert (result.returncode != 0) == bool(failing), (result.returncode, failing)
    gated = [f for f in failing if f in FAMILIES_GATED]
    assert not gated, f"gated families fail their acceptance: {gated}\n{result.stdout}"
    if failing:
        warnings.warn(f"recording families below the issue's acceptance (not gated yet): {', '.join(failing)}")


def test_the_families_evaluation_judges_by_the_issue():
    """The judging of evaluate_diagnosis.py on hand-made diagnoses: "a+b" in any order, the
    final model's effects, parameters inside the interval, the closure's held-out drop."""
    import evaluate_diagnosis as e
    case = {"family": "pair", "sample_time": 1e-3}
    truth = {"effect": "valve_offset+gravity_load", "effect_params": {"u0": 0.02, "dM_x": 200.0}}
    found = [{"effect": "gravity_load", "params": {"dM_x": 201.0}, "ci95": {"dM_x": [190.0, 210.0]}},
             {"effect": "valve_offset", "params": {"u0": 0.025}, "ci95": {"u0": [0.021, 0.03]}}]
    d = {"verdict": "gravity_load+valve_offset", "effects": ["gravity_load", "valve_offset"], "findings": found}
    assert e.judge(case, truth, d, {})["right"]
    assert e.judge(case, truth, d, {})["inside"] == (1, 2)
    assert not e.judge(case, truth, dict(d, effects=["gravity_load"]), {})["right"]
    assert not e.judge(case, truth, dict(d, verdict="gravity_load"), {})["right"]
    assert not e.judge(case, truth, dict(d, verdict="unexplained"), {})["right"]
    outside = {"family": "outside", "sample_time": 1e-3}
    closure = {"heldout_nrmse_before": {"p_A": 0.4, "theta": 0.1}, "heldout_nrmse_after": {"p_A": 0.1, "theta": 0.09}}
    floor = {"p_A": 0.05, "theta": 0.05}
    judged = e.judge(outside, {"effect": "unexplained"}, {"verdict": "unexplained", "closure": closure}, floor)
    assert judged["right"] and judged["closure"]
    weak = dict(closure, heldout_nrmse_after={"p_A": 0.35, "theta": 0.1})
    assert not e.judge(outside, {"effect": "unexplained"}, {"verdict": "unexplained", "closure": weak}, floor)["closure"]
    assert not e.judge(outside, {"effect": "unexplained"}, {"verdict": "coulomb_friction", "closure": None}, floor)["right"]
    setup = {"family": "setup", "sample_time": 1e-3}
    assert e.judge(setup, {}, {"verdict": "unexplained", "warnings": ["theta sign?"]}, {})["right"]
    assert not e.judge(setup, {}, {"verdict": "unexplained", "warnings": []}, {})["right"]
    assert not e.judge(setup, {}, {"verdict": "gravity_load", "warnings": ["J at its bound"]}, {})["right"]
    assert not e.judge(setup, {}, {"error": "exit 2: refused"}, {})["right"]
    # A logger's file: the verdict of its clean twin, with the true values in their intervals.
    jitter = {"family": "jitter", "sample_time": 1e-3}
    truth = {"effect": "valve_offset", "effect_params": {"u0": 0.03}}
    d = {"verdict": "valve_offset", "clean": "valve_offset", "findings": [{"effect": "valve_offset", "ci95": {"u0": [0.029, 0.031]}}]}
    assert e.judge(jitter, truth, d, {})["right"]
    assert not e.judge(jitter, truth, dict(d, clean="unexplained"), {})["right"]
    assert not e.judge(jitter, truth, dict(d, findings=[{"effect": "valve_offset", "ci95": {"u0": [0.031, 0.032]}}]), {})["right"]
    columns = {"family": "columns", "sample_time": 1e-3}
    assert e.judge(columns, truth, dict(d, ignored_columns=[n for n, _ in e.EXTRA_COLUMNS]), {})["right"]
    assert not e.judge(columns, truth, dict(d, ignored_columns=[]), {})["right"]


@pytest.mark.parametrize("content,expected", [
    ("time,u\n" + "".join(f"{k/1000},0\n" for k in range(2000)), "missing required column 'theta'"),
    ("time,u,theta,p_A\n" + "".join(f"{k/1000},0,0,106\n" for k in range(2000)), "looks like bar"),
    ("time,u,theta\n" + "".join(f"{k/1000},0,{'x' if k == 500 else 0}\n" for k in range(2000)), ":502:3:"),
    ("time,u,theta\n" + "".join(f"{k/1000},0,0\n" for k in range(20)), "at least 1000"),
    ("time,u,theta\n" + "".join(f"{k/1000 if k != 900 else 0.8985},0,0\n" for k in range(2000)), ":902:1: time 0.8985 does not increase"),
    ("time,u,theta\n" + "".join(f"{k/1000 if k != 900 else 0.899},0,0\n" for k in range(2000)), ":902:1: time 0.899 does not increase: it repeats"),
    ("time,u,theta\n" + "".join(f"{k/1000},0,{90 if k == 7 else 0}\n" for k in range(2000)), "degrees"),
])
def test_bad_recordings_are_named_by_line_and_column(tmp_path, content, expected):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    result = subprocess.run([BINARY, "diagnose", path], capture_output=True, text=True)
    assert result.returncode == 2
    assert expected in result.stderr and "bad.csv" in result.stderr, result.stderr
