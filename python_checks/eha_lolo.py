"""Leave one load level out on the EHA bench's recordings (issue 28's acceptance).

For every level: calibrate `waterjoint diagnose --preset eha_bench` on the other levels'
recordings, predict each recording of the held-out level with `--calibration` (its
conditions refitted on its first move) and compare the held-out NRMSE (second move) with
the documented model's. Prints the table and the checks; `--json FILE` writes them.

    python3 python_checks/eha_lolo.py [--data DIR] [--bin BIN] [--steps S1,S2] [--json FILE]
"""

import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "..", "shared", "realdata", "eha")
ROWS = ["pump.D", "cylinder.A_B"]


def run(binary, args):
    started = time.monotonic()
    done = subprocess.run([binary, "diagnose", "--preset", "eha_bench"] + args, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"waterjoint failed ({done.returncode}): {done.stderr.strip()}")
    return time.monotonic() - started


def recordings(data, steps):
    names = sorted(f for f in os.listdir(data) if re.fullmatch(r"L\d+_S\d+\.csv", f))
    return [n for n in names if steps is None or n.split("_")[1][:-4] in steps]


def lolo(binary, data, steps=None, out_dir=None):
    out_dir = out_dir or tempfile.mkdtemp(prefix="eha_lolo_")
    names = recordings(data, steps)
    levels = sorted({n.split("_")[0] for n in names})
    splits = []
    for held in levels:
        train = [os.path.join(data, n) for n in names if not n.startswith(held + "_")]
        test = [os.path.join(data, n) for n in names if n.startswith(held + "_")]
        calibration = os.path.join(out_dir, f"calibration_without_{held}.json")
        prediction = os.path.join(out_dir, f"prediction_{held}.json")
        seconds = run(binary, train + ["--json", calibration])
        run(binary, test + ["--calibration", calibration, "--json", prediction])
        cal, pred = (json.load(open(f)) for f in (calibration, prediction))
        rows = []
        for r in pred["recordings"]:
            b, f = r["nrmse"]["baseline"], r["nrmse"]["final"]
            rows.append({"recording": r["recording"], **{s: {"baseline": b[s], "final": f[s], "ratio": f[s] / b[s]} for s in b}})
        splits.append({"held_out": held, "calibration_seconds": seconds, "final_params": cal["final_params"], "recordings": rows})
    return splits


def checks(splits):
    """The acceptance: p_A ratio <= 0.5 and x ratio <= 0.7 on each recording, x <= 0.5 on
    average over the level; the values of every split inside the others' intervals."""
    out = []
    for s in splits:
        for r in s["recordings"]:
            out.append((f"{r['recording']}: p_A ratio {r['p_A']['ratio']:.2f} <= 0.5", r["p_A"]["ratio"] <= 0.5))
            out.append((f"{r['recording']}: x ratio {r['x']['ratio']:.2f} <= 0.7", r["x"]["ratio"] <= 0.7))
        mean_x = sum(r["x"]["ratio"] for r in s["recordings"]) / len(s["recordings"])
        out.append((f"{s['held_out']} held out: mean x ratio {mean_x:.2f} <= 0.5", mean_x <= 0.5))
    names = sorted(set().union(*(s["final_params"] for s in splits)))
    for name in names:
        values = [(s["held_out"], s["final_params"][name]) for s in splits if name in s["final_params"]]
        agree = all(lo_b <= v_a <= hi_b or lo_a <= v_b <= hi_a for (_, (v_a, lo_a, hi_a)) in values for (_, (v_b, lo_b, hi_b)) in values)
        shown = ", ".join(f"without {h}: {v:.4g} [{lo:.4g}, {hi:.4g}]" for h, (v, lo, hi) in values)
        out.append((f"{name} agrees across splits ({shown})", agree))
    return out


def table(splits):
    lines = ["| held out | recording | x base | x final | x ratio | p_A base | p_A final | p_A ratio | p_B base | p_B final | p_B ratio |", "|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in splits:
        for r in s["recordings"]:
            cells = [f"{r[k]['baseline']:.3f} | {r[k]['final']:.3f} | **{r[k]['ratio']:.2f}**" for k in ("x", "p_A", "p_B")]
            lines.append(f"| {s['held_out']} | {r['recording']} | " + " | ".join(cells) + " |")
        mean = {k: sum(r[k]["ratio"] for r in s["recordings"]) / len(s["recordings"]) for k in ("x", "p_A", "p_B")}
        lines.append(f"| {s['held_out']} | **mean** | | | **{mean['x']:.2f}** | | | **{mean['p_A']:.2f}** | | | **{mean['p_B']:.2f}** |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", default=DATA)
    parser.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "waterjoint"))
    parser.add_argument("--steps", help="only these steps, e.g. S3,S4")
    parser.add_argument("--json")
    a = parser.parse_args()
    splits = lolo(a.bin, a.data, a.steps.split(",") if a.steps else None)
    print(table(splits))
    results = checks(splits)
    for text, ok in results:
        print(("PASS " if ok else "FAIL ") + text)
    if a.json:
        json.dump({"splits": splits, "checks": [{"check": t, "pass": ok} for t, ok in results]}, open(a.json, "w"), indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
