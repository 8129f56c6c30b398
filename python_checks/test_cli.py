"""The CLI, checked from outside Rust: it replays a conformance vector's inputs."""
import subprocess

import numpy as np

from conftest import BINARY, DATA


def test_simulate_reproduces_iha_valve_step(tmp_path):
    ref = np.genfromtxt(DATA / "conformance" / "iha_valve_step.csv", delimiter=",", names=True)
    inp = tmp_path / "in.csv"
    np.savetxt(inp, np.column_stack([ref["time"], ref["u"], ref["tau_ext"]]), delimiter=",",
               header="time,u,tau_ext", comments="", fmt="%.17g")
    out = tmp_path / "out.csv"
    subprocess.run([BINARY, "simulate", "--preset", "iha_tapwater", "--input", inp, "--out", out,
                    "--set", "theta_0=-1.5", "--tolerance", "1e-8"], check=True)
    sim = np.genfromtxt(out, delimiter=",", names=True)
    assert len(sim) == len(ref)
    # Spec bounds at 1e-8, x10 for a vector that reaches the cavitation floor.
    assert np.max(np.abs(sim["theta"] - ref["theta"])) <= 1e-5
    assert np.max(np.abs(sim["omega"] - ref["omega"])) <= 1e-4
    assert np.max(np.abs(sim["p_A"] - ref["p_A"])) <= 1e3
    assert np.max(np.abs(sim["p_B"] - ref["p_B"])) <= 1e3
    # The valve step reaches the floor, and no pressure is below it.
    assert sim["p_A"].min() >= 2.3e3 and sim["p_B"].min() >= 2.3e3
    assert min(sim["p_A"].min(), sim["p_B"].min()) <= 2.3e3 * 1.01
