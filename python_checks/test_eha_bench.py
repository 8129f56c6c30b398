"""The EHA bench on its real recordings (issue 28), in a quick form: every recording read with
nothing beyond --preset eha_bench, and leave one load level out on step S3 only (calibrated on
the other two levels' S3, the third's S3 predicted on its held-out move). The full table over
the 12 recordings is `python3 python_checks/eha_lolo.py`. Skipped where
../shared/realdata/eha is absent."""

import json
import subprocess

import pytest

from conftest import BINARY, REALDATA
import eha_lolo  # noqa: E402 (beside this file)

DATA = REALDATA / "eha"
pytestmark = pytest.mark.skipif(not DATA.is_dir(), reason=f"{DATA} is absent: the EHA bench's real recordings are not on this machine")


def test_every_recording_is_read_and_predicted_by_the_documented_model(tmp_path):
    documented = tmp_path / "documented.json"
    documented.write_text(json.dumps({"final_params": {"pump.D": [1.6e-6, 1.6e-6, 1.6e-6]}}))
    out = tmp_path / "all.json"
    names = eha_lolo.recordings(DATA, None)
    assert len(names) == 12
    subprocess.run([str(BINARY), "diagnose", "--preset", "eha_bench", "--calibration", str(documented), "--json", str(out)] + [str(DATA / n) for n in names], check=True, capture_output=True)
    result = json.loads(out.read_text())
    assert [r["recording"] for r in result["recordings"]] == [n[:-4] for n in names]
    for r in result["recordings"]:
        # the baseline is the documented model at the recording's documented load level
        assert r["baseline_load"]["documented"] == {"L1": 0.0, "L3": 5890.0, "L5": 9817.0}[r["recording"][:2]]
        # it misses x badly open loop (docs/real-recordings.md)
        assert r["nrmse"]["baseline"]["x"] > 0.5


@pytest.fixture(scope="module")
def splits(tmp_path_factory):
    return eha_lolo.lolo(str(BINARY), str(DATA), steps=["S3"], out_dir=str(tmp_path_factory.mktemp("lolo")))


def test_leave_one_level_out_predicts_x_at_every_level(splits):
    for s in splits:
        for r in s["recordings"]:
            assert r["x"]["ratio"] <= 0.5, (s["held_out"], r)


@pytest.mark.parametrize("level", ["L3", "L5"])
def test_leave_one_level_out_halves_the_p_a_error_with_load(splits, level):
    (s,) = [s for s in splits if s["held_out"] == level]
    for r in s["recordings"]:
        assert r["p_A"]["ratio"] <= 0.5, r


def test_leave_one_level_out_p_a_without_load(splits):
    """At L1 the calibrated rig improves p_A but not to half (docs/real-recordings.md)."""
    (s,) = [s for s in splits if s["held_out"] == "L1"]
    for r in s["recordings"]:
        assert r["p_A"]["ratio"] < 1.0, r
        if r["p_A"]["ratio"] > 0.5:
            pytest.xfail(f"{r['recording']}: p_A ratio {r['p_A']['ratio']:.2f} > 0.5 (known shortfall at L1)")


def test_the_flow_per_revolution_and_rod_area_are_found_below_the_documented(splits):
    for s in splits:
        d, a_b = s["final_params"]["pump.D"][0], s["final_params"]["cylinder.A_B"][0]
        assert 1.2e-6 < d < 1.55e-6, s["held_out"]
        assert 12e-4 < a_b < 14.5e-4, s["held_out"]
