"""Evaluates `waterjoint diagnose` on recordings made by `waterjoint record` with
random effects, random magnitudes and distinct seeds, and prints the acceptance
table. Anyone can rerun it:

    .venv/bin/python python_checks/evaluate_diagnosis.py [--count N] [--seed S] [--out FILE]

Exit code 1 if an acceptance criterion of the diagnosis issue fails.
"""
import argparse
import json
import pathlib
import random
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "waterjoint"

EFFECTS = ["coulomb_friction", "internal_leakage", "valve_offset", "valve_overlap", "entrained_air", "gravity_load", "none"]


def random_params(effect, rng):
    """Plausible magnitudes of each effect (names as `waterjoint record --param`)."""
    sign = rng.choice([-1.0, 1.0])
    if effect == "coulomb_friction":
        b_c = rng.uniform(15, 60)
        return {"b_c": b_c, "b_s": b_c * rng.uniform(1.2, 2.5), "omega_s": rng.uniform(0.02, 0.08)}
    if effect == "internal_leakage":
        return {"C_L": rng.uniform(1e-12, 5e-12)}
    if effect == "valve_offset":
        return {"u0": sign * rng.uniform(0.01, 0.05)}
    if effect == "valve_overlap":
        return {"x_d": rng.uniform(0.02, 0.08)}
    if effect == "entrained_air":
        return {"alpha": rng.uniform(0.02, 0.1)}
    if effect == "gravity_load":
        return {"dM_x": sign * rng.uniform(100, 400)}
    return {}


def run_case(case, workdir):
    rec = workdir / f"rec_{case['seed']}.csv"
    out = workdir / f"diag_{case['seed']}.json"
    cmd = [BINARY, "record", "--preset", case["preset"], "--effect", case["effect"], "--seed", str(case["seed"]), "--out", rec]
    for k, v in case["params"].items():
        cmd += ["--param", f"{k}={v!r}"]
    subprocess.run(cmd, check=True, capture_output=True)
    subprocess.run([BINARY, "diagnose", rec, "--preset", case["preset"], "--json", out], check=True, capture_output=True)
    diagnosis = json.loads(out.read_text())
    data = np.genfromtxt(rec, delimiter=",", names=True)
    split = data["time"][0] + (data["time"][-1] - data["time"][0]) * 2.0 / 3.0
    held = data[data["time"] >= split]
    noise_floor = {s: diagnosis["noise"][s] / np.std(held[s]) for s in diagnosis["noise"]}
    return case, diagnosis, noise_floor


def evaluate(count, seed):
    rng = random.Random(seed)
    cases = []
    for i in range(count):
        effect = EFFECTS[i % len(EFFECTS)]
        cases.append({"effect": effect, "preset": rng.choice(["maestro_water", "iha_tapwater"]),
                      "params": random_params(effect, rng), "seed": seed * 1000 + i})
    rows, summary = [], {"right": 0, "total": 0, "none_total": 0, "false_positives": 0,
                         "detected": 0, "covered": 0, "improved": 0, "subtle": 0}
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=1) as pool:
        for case, d, floor in pool.map(lambda c: run_case(c, pathlib.Path(tmp)), cases):
            right = d["verdict"] == case["effect"]
            summary["total"] += 1
            summary["right"] += right
            covered = improved = None
            if case["effect"] == "none":
                summary["none_total"] += 1
                summary["false_positives"] += d["verdict"] != "none"
            elif right:
                summary["detected"] += 1
                finding = d["findings"][0]
                covered = all(finding["ci95"][k][0] <= v <= finding["ci95"][k][1] for k, v in case["params"].items())
                # A signal is affected where the baseline's held-out error is at least 3x the sensor
                # noise: only there can a perfect fit halve it. Effects below that are counted apart.
                affected = [s for s, b in finding["heldout_nrmse_before"].items() if b > 3.0 * floor[s]]
                improved = all(finding["heldout_nrmse_after"][s] <= 0.5 * finding["heldout_nrmse_before"][s]
                               for s in affected) if affected else None
                summary["covered"] += covered
                if improved is None:
                    summary["subtle"] += 1
                else:
                    summary["improved"] += improved
            rows.append((case, d, right, covered, improved))
    return rows, summary


def table(rows, summary):
    lines = ["| seed | preset | true effect | true parameters | verdict | fitted (95 % CI) | truth in CI | held-out NRMSE drop >= 50 % |",
             "|---|---|---|---|---|---|---|---|"]
    for case, d, right, covered, improved in rows:
        truth = ", ".join(f"{k}={v:.4g}" for k, v in case["params"].items()) or "-"
        fitted = "-"
        if d["verdict"] != "none":
            f = d["findings"][0]
            fitted = ", ".join(f"{k}={v:.4g} [{f['ci95'][k][0]:.4g}, {f['ci95'][k][1]:.4g}]" for k, v in f["params"].items())
        mark = lambda x: "n/a" if x is None else ("yes" if x else "NO")
        lines.append(f"| {case['seed']} | {case['preset']} | {case['effect']} | {truth} | {d['verdict']}{'' if right else ' (WRONG)'} | {fitted} | {mark(covered)} | {mark(improved)} |")
    s = summary
    effect_cases = s["total"] - s["none_total"]
    lines += ["", f"- right verdicts: {s['right']}/{s['total']} ({100.0 * s['right'] / s['total']:.0f} %; target >= 90 %)",
              f"- false positives on no-effect recordings: {s['false_positives']}/{s['none_total']} (target 0)",
              f"- detected effects: {s['detected']}/{effect_cases}",
              f"- true parameters inside the 95 % interval: {s['covered']}/{s['detected']} (target >= 90 %)",
              f"- held-out NRMSE of the affected signals down >= 50 %: {s['improved']}/{s['detected'] - s['subtle']} (target all;"
              f" {s['subtle']} detected effect(s) moved no held-out signal beyond 3x its noise, n/a)"]
    return "\n".join(lines)


def acceptance(summary):
    s = summary
    return (s["right"] >= 0.9 * s["total"] and s["false_positives"] == 0
            and s["covered"] >= 0.9 * s["detected"] and s["improved"] == s["detected"] - s["subtle"])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=42)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--out", type=pathlib.Path)
    args = parser.parse_args()
    rows, summary = evaluate(args.count, args.seed)
    text = table(rows, summary)
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    return 0 if acceptance(summary) else 1


if __name__ == "__main__":
    sys.exit(main())
