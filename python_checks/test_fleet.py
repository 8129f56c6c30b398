"""The Python package (binding and waterjoint-fleet) on a reduced endurance campaign:
3 joints x 12 recordings over 500 h plus the four bad META rows, on a LocalCluster and on
a real scheduler with two worker processes over loopback (one killed mid-run), a resumed
run, and the FMU study. Needs the package installed (scripts/test does `pip install .`)."""
import json
import math
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from conftest import BINARY, FMU

waterjoint = pytest.importorskip("waterjoint")
from waterjoint.fleet import campaign, trends  # noqa: E402
from waterjoint.fleet.run import named_effects  # noqa: E402

BIN = pathlib.Path(sys.executable).parent
FLEET = [str(BIN / "waterjoint-fleet")]
# What identical results compare: everything but the wall time.
VOLATILE = {"wall_s"}
# The reduced campaign: its good rows come first in META, the bad ones after them.
JOINTS, PER_JOINT = 3, 12
GOOD_ROWS = JOINTS * PER_JOINT


def fleet(*args, check=True, **kw):
    return subprocess.run(FLEET + [str(a) for a in args], capture_output=True, text=True, check=check, timeout=600, **kw)


@pytest.fixture(scope="module")
def camp(tmp_path_factory):
    root = tmp_path_factory.mktemp("campaign")
    meta = campaign.generate(root, joints=JOINTS, recordings=PER_JOINT, duration=6.0, bad_rows=True)
    return root, meta


@pytest.fixture(scope="module")
def local(camp):
    root, meta = camp
    out = root / "local.parquet"
    run = fleet("diagnose", root / "recordings", "--meta", meta, "--out", out, "--workers", "2", "--report", root / "report",
                "--truth", root / "truth.csv")
    return pd.read_parquet(out), run


def comparable(table):
    return table.drop(columns=[c for c in table.columns if c in VOLATILE]).reset_index(drop=True)


def test_onsets_within_one_interval_and_nothing_on_the_healthy_joint(camp, local):
    root, _ = camp
    results, run = local
    assert "dashboard: http" in run.stdout
    found = {(o.joint, o.effect): o for o in trends.onsets(results)}
    hours = campaign.hours_of(PER_JOINT, 500.0)
    interval = hours[1] - hours[0]
    for joint in (2, 3):
        truth = campaign.truth_of(joint)
        onset = found[(str(joint), truth.effect)].onset_hours
        assert abs(onset - truth.onset) <= interval, (joint, onset, truth.onset)
        # and no other effect is named persistently on it
        assert all(math.isnan(o.onset_hours) for (j, e), o in found.items() if j == str(joint) and e != truth.effect)
    healthy = trends.usable(results)
    healthy = healthy[healthy["joint"] == "1"]
    assert len(healthy) == PER_JOINT
    assert not any(named_effects(v) for v in healthy["verdict"]), healthy["verdict"].tolist()
    assert abs(found[("2", "internal_leakage")].growth_per_hour / campaign.truth_of(2).rate - 1) < 0.05
    page = (root / "report" / "index.html").read_text()
    assert "trends.png" in page and (root / "report" / "trends.png").stat().st_size > 10_000


def test_bad_rows_get_a_clear_line_and_the_run_completes(camp, local):
    root, meta = camp
    results, run = local
    assert len(results) == len(pd.read_csv(meta, keep_default_na=False))
    assert results["file"].tolist() == pd.read_csv(meta, dtype=str, keep_default_na=False)["file"].tolist()
    by_file = results.set_index("file")
    assert "missing file" in by_file.loc["recordings/never_written.csv", "error"]
    assert "'zero' in column 'u' is not a number" in by_file.loc["recordings/malformed.csv", "error"]
    assert "without a file" in by_file.loc["", "error"]
    other = by_file.loc["recordings/other_rig.csv"]
    assert other["error"] == "" and "is this the right preset?" in other["warnings"]
    page = (root / "report" / "index.html").read_text()
    for line in ["never_written.csv", "malformed.csv", "without a file", "other_rig.csv"]:
        assert line in page.split("Bad recordings")[1], line
    assert "missing file" in run.stderr and "without a file" in run.stderr
    good = trends.usable(results)
    assert len(good) == 36 and (good["verdict"] != "").all()


def test_binding_gives_the_cli_json_and_errors(camp, tmp_path):
    root, _ = camp
    recording = root / "recordings" / "j3_011.csv"
    cli_json = tmp_path / "cli.json"
    subprocess.run([BINARY, "diagnose", recording, "--json", cli_json], check=True, capture_output=True)
    from_cli = json.loads(cli_json.read_text())
    assert waterjoint.diagnose(recording) == from_cli
    assert waterjoint.diagnose(pd.read_csv(recording)) == from_cli
    assert from_cli["verdict"] == "valve_offset"
    bad = subprocess.run([BINARY, "diagnose", root / "recordings" / "malformed.csv"], capture_output=True, text=True)
    with pytest.raises(waterjoint.InputError) as raised:
        waterjoint.diagnose(root / "recordings" / "malformed.csv")
    assert bad.returncode == 2 and bad.stderr.strip() == f"error: {raised.value}"
    with pytest.raises(waterjoint.InputError, match="unknown preset 'nope'"):
        waterjoint.diagnose(recording, preset="nope")
    with pytest.raises(waterjoint.InputError, match="unknown effect"):
        waterjoint.record(effect="nope")
    # record through the binding writes the file `waterjoint record` writes
    frame, truth = waterjoint.record(effect="valve_offset", params={"u0": 0.02}, seed=7, duration=2.0, out=tmp_path / "b.csv")
    subprocess.run([BINARY, "record", "--effect", "valve_offset", "--param", "u0=0.02", "--seed", "7", "--duration", "2",
                    "--out", tmp_path / "c.csv"], check=True, capture_output=True)
    assert (tmp_path / "b.csv").read_bytes() == (tmp_path / "c.csv").read_bytes()
    assert truth["effect_params"] == {"u0": 0.02} and list(frame.columns) == ["time", "u", "theta", "p_A", "p_B", "p_S", "p_T"]
    out = waterjoint.simulate(frame[["time", "u"]], step=1e-2)
    frame[["time", "u"]].to_csv(tmp_path / "in.csv", index=False, float_format="%.17g")
    subprocess.run([BINARY, "simulate", "--input", tmp_path / "in.csv", "--out", tmp_path / "sim.csv", "--step", "0.01"],
                   check=True, capture_output=True)
    assert len(out) == 201 and {"theta", "p_A"} <= set(out.columns)
    pd.testing.assert_frame_equal(out, pd.read_csv(tmp_path / "sim.csv"))
    with pytest.raises(waterjoint.InputError, match="--step -1: must be between"):
        waterjoint.simulate(frame[["time", "u"]], step=-1)


def _default_sigint():
    # A shell that runs the suite in the background leaves SIGINT ignored, and a child
    # inherits that: restore the default so the interrupt test sends what Ctrl-C sends.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(cmd, **kw):
    return subprocess.Popen([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, preexec_fn=_default_sigint, **kw)


def _wait_for_parts(parts, n, proc, timeout=300):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if parts.exists() and len(list(parts.glob("*.parquet"))) >= n:
            return
        assert proc.poll() is None, proc.stdout.read()
        time.sleep(0.2)
    raise AssertionError(f"fewer than {n} part files after {timeout} s")


def test_real_cluster_over_loopback_survives_a_killed_worker(camp, local, tmp_path):
    root, meta = camp
    sched_file = tmp_path / "scheduler.json"
    scheduler = _start([BIN / "dask", "scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address", ":0",
                        "--scheduler-file", sched_file])
    workers = []
    try:
        deadline = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        workers = [_start([BIN / "dask", "worker", address, "--nthreads", "1", "--no-nanny", "--host", "127.0.0.1",
                           "--dashboard-address", ":0"]) for _ in range(2)]
        out = tmp_path / "cluster.parquet"
        run = _start(FLEET + ["diagnose", root / "recordings", "--meta", meta, "--out", out, "--scheduler", address, "--no-progress"])
        _wait_for_parts(pathlib.Path(f"{out}.parts"), 12, run)
        os.kill(workers[0].pid, signal.SIGKILL)
        output, _ = run.communicate(timeout=600)
        assert run.returncode == 0, output
        assert workers[0].wait(timeout=10) == -signal.SIGKILL
        cluster = pd.read_parquet(out)
    finally:
        for p in workers + [scheduler]:
            if p.poll() is None:
                p.terminate()
                p.wait(timeout=30)
    assert cluster["meta_row"].tolist() == list(range(len(pd.read_csv(meta, keep_default_na=False))))
    pd.testing.assert_frame_equal(comparable(cluster), comparable(local[0]))


def test_interrupted_run_resumes_without_redoing_finished_recordings(camp, local, tmp_path):
    root, meta = camp
    # every good row: the run must still have many to do when it is interrupted after 3
    small = pd.read_csv(meta, dtype=str, keep_default_na=False).iloc[:GOOD_ROWS]
    # META's folder is where files resolve from: keep it beside the recordings
    small_meta = root / "META_small.csv"
    small.to_csv(small_meta, index=False)
    out = tmp_path / "resumed.parquet"
    parts = pathlib.Path(f"{out}.parts")
    run = _start(FLEET + ["diagnose", root / "recordings", "--meta", small_meta, "--out", out, "--workers", "1", "--no-progress"])
    _wait_for_parts(parts, 3, run)
    run.send_signal(signal.SIGINT)
    run.communicate(timeout=120)
    assert not out.exists()
    kept = {p.name: p.stat().st_mtime_ns for p in parts.glob("*.parquet")}
    assert 3 <= len(kept) < len(small)
    again = fleet("diagnose", root / "recordings", "--meta", small_meta, "--out", out, "--workers", "1", "--no-progress")
    assert f"{len(kept)} already done or refused, {len(small) - len(kept)} to diagnose" in again.stdout
    assert {p.name: p.stat().st_mtime_ns for p in parts.glob("*.parquet") if p.name in kept} == kept
    resumed = pd.read_parquet(out)
    expected = local[0].iloc[:GOOD_ROWS]
    assert resumed["file"].tolist() == expected["file"].tolist()
    # values equal; a column's dtype may differ (int here, float where the error rows add NaN)
    pd.testing.assert_frame_equal(comparable(resumed).drop(columns="meta_row"), comparable(expected).drop(columns="meta_row"),
                                  check_dtype=False)


def test_meta_errors_stop_before_any_work(tmp_path):
    (tmp_path / "META.csv").write_text("file,joint\nx.csv,1\n")
    run = fleet("diagnose", tmp_path, "--meta", tmp_path / "META.csv", "--out", tmp_path / "r.parquet", check=False)
    assert run.returncode == 2 and "missing column(s) hours, preset" in run.stderr


def test_study_spreads_the_figures_and_fixed_parameters_reproduce_the_scenario(tmp_path):
    assert FMU.is_file(), "build the FMU first (waterjoint package)"
    fixed = fleet("study", "--out", tmp_path / "fixed", "--runs", "4", "--workers", "1", "--fmu", FMU,
                  "--param", "load.J=rel:0", "--param", "p_S=rel:0")
    runs = pd.read_parquet(tmp_path / "fixed" / "runs.parquet")
    # docs/scenarios.md, scenario 1: overshoot 2.5 %, t95 0.91 s
    assert (runs["error"] == "").all()
    assert runs["overshoot_pct"].between(2.0, 3.0).all() and runs["t95_s"].between(0.85, 1.0).all()
    assert runs["overshoot_pct"].nunique() == 1, "the same parameters gave different figures"
    spread = fleet("study", "--out", tmp_path / "spread", "--runs", "40", "--workers", "2", "--fmu", FMU, "--compare-loop", "4")
    runs = pd.read_parquet(tmp_path / "spread" / "runs.parquet")
    summary = json.loads((tmp_path / "spread" / "summary.json").read_text())
    assert summary["failed"] == 0 and summary["loop_s_per_run"] > 0
    assert runs["p_S"].between(180e5, 210e5).all()
    # the peak pressure follows the supply
    assert runs["p_S"].corr(runs["peak_pressure_bar"]) > 0.8
    assert runs["t95_s"].std() > 0
    assert (tmp_path / "spread" / "distributions.png").stat().st_size > 10_000
    bad = fleet("study", "--out", tmp_path / "bad", "--runs", "2", "--fmu", FMU, "--param", "no.such=rel:0.1", check=False)
    assert bad.returncode == 2 and "no variable no.such" in bad.stderr
