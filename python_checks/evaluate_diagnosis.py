"""Evaluates `waterjoint diagnose` on recordings made by `waterjoint record` with
random effects, random magnitudes and distinct seeds, and prints the acceptance
table. Anyone can rerun it:

    .venv/bin/python python_checks/evaluate_diagnosis.py [--count N] [--seed S] [--out FILE]

Without --family: the first version's evaluation (one library effect or none per recording,
1 kHz, 12 s). With --family single|pair|outside|setup|none|jitter|lost|rate|columns|coarse|all (and the linear rig's
linear_single|linear_pair|linear_outside|linear_setup|linear_none, or linear for all five): the
recording families of the "diagnosis for real rigs" issue (random magnitudes, pairs of library effects, physics
outside the library, set-up errors, recordings without effect; both presets, several sample
rates and durations), judged on the diagnosis JSON keys verdict, effects, closure, warnings
and findings[].params/ci95, and those of a logger's own files (issue 24: timestamps with jitter,
lost rows, a change of rate, extra and renamed columns, each against its clean twin; a 1 kHz
loop logged at 100-500 Hz); --quick runs a few cases per family (CI), --summary FILE writes
the figures and each family's pass as JSON.

Exit code 1 if an acceptance criterion of the diagnosis issue fails.
"""
import argparse
import json
import pathlib
import random
import subprocess
import sys
import tempfile
import time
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


# ---- Recording families of the "diagnosis for real rigs" issue (--family) ----

FAMILIES = ["single", "pair", "outside", "setup", "none", "jitter", "lost", "rate", "columns", "coarse",
            "linear_single", "linear_pair", "linear_outside", "linear_setup", "linear_none"]
# The linear joint's rig (docs/linear-joint.md): its own library, physics outside it (clear, and
# weak down to about 2 sigma RMS of p_A against the clean twin), set-up errors, both presets.
LINEAR_FAMILIES = [f for f in FAMILIES if f.startswith("linear_")]
# A logger's own files (issue 24): each case is one library effect at 1 kHz, read through the
# logger's departure; it must give the verdict of its clean twin (same seed, effect and
# magnitude, logged plainly) with the true values inside their intervals.
READER_FAMILIES = ["jitter", "lost", "rate", "columns"]
LIBRARY = EFFECTS[:-1]
PRESETS = ["maestro_water", "iha_tapwater"]
# Pairs of library effects left out because no recording can tell them apart. None is: each
# of the six enters its own term (a torque against motion; a cross-vane flow driven by
# p_A - p_B; a flow at null command; a dead band of the spool opening; a compliance that
# depends on pressure; a torque in sin(theta)), so any two leave different signatures. A pair
# enters this set only with the reason written beside it.
EXCLUDED_PAIRS = set()
PAIRS = [(a, b) for i, a in enumerate(LIBRARY) for b in LIBRARY[i + 1:] if frozenset((a, b)) not in EXCLUDED_PAIRS]
OUTSIDE = ["pressure_gain", "pressure_offset", "pressure_drift", "supply_resistance", "gain_asymmetry", "dead_time",
           "position_friction", "seal_friction"]
SETUP = ["command_sign", "theta_sign", "swapped_chambers", "other_rig"]
# (sample time [s], duration [s]): 1 kHz and 12 s most often, and what a data logger also gives;
# every variant has at least 4000 samples and at most 12000 (the diagnosis time of 12 s at 1 kHz).
VARIANTS = [(1e-3, 12.0), (1e-3, 12.0), (2e-3, 12.0), (5e-4, 6.0), (5e-3, 20.0)]
# Families' acceptance figures of the issue.
TARGETS = {"single": 0.95, "pair": 0.90, "outside": 0.90, "closure": 0.75, "setup": 1.0, "none": 1.0, "coverage": 0.90,
           "jitter": 0.95, "lost": 0.95, "rate": 0.95, "columns": 0.95, "coarse": 0.90}
# A 1 kHz loop logged at 100, 200 and 500 Hz.
COARSE_SAMPLE_TIMES = [1e-2, 5e-3, 2e-3]
# Columns a logger writes besides the diagnosis's, and the one it names its own way (read with --column).
EXTRA_COLUMNS = [("T_oil[degC]", "41.5"), ("Q_pump[l/min]", "12.0"), ("status", "OK")]
MISSPELT = ("p_A", "pA")
# A closure term counts where the held-out chi-square it leaves is at most half the library's.
CLOSURE_DROP = 0.5

LINEAR_LIBRARY = ["coulomb_friction", "viscous_friction", "force_offset", "internal_leakage", "valve_offset", "valve_overlap",
                  "entrained_air", "gravity_load"]
LINEAR_PRESETS = ["cea_linear_with_passive", "cea_linear_without_passive"]
LINEAR_PAIRS = [(a, b) for i, a in enumerate(LINEAR_LIBRARY) for b in LINEAR_LIBRARY[i + 1:]]
LINEAR_OUTSIDE = ["loaded_seal_friction", "position_spring", "friction_drift", "stick_slip"]
LINEAR_SETUP = ["command_sign", "swapped_chambers", "other_rig", "x_sign", "x_zero"]
# Sample time and duration of a linear recording: the seed's 1 kHz loop, 8-12 s.
LINEAR_VARIANTS = [(1e-3, 8.0), (1e-3, 12.0), (2e-3, 12.0), (5e-4, 6.0)]
# Each physics' magnitude at `waterjoint record`'s default (clearly visible: 1-2 bar RMS of p_A)
# and where it moves p_A by about 2 sigma (0.3 bar RMS, seed 3, 12 s): the weak cases lie
# between 1 and 1.5 times that.
LINEAR_OUTSIDE_SIZES = {
    "loaded_seal_friction": ({"k_seal": 1e-4}, {"k_seal": 1.5e-5}),
    "position_spring": ({"k_spring": 2000.0}, {"k_spring": 600.0}),
    "friction_drift": ({"b_drift": 200.0}, {"b_drift": 35.0}),
    "stick_slip": ({"F_stick": 1500.0}, {"F_stick": 400.0}),
}


def linear_random_params(effect, rng):
    """Plausible magnitudes of each linear effect (names as `waterjoint record --param`; both
    presets' friction.F_c is 214 N and friction.b_v 20,600 N.s/m)."""
    sign = rng.choice([-1.0, 1.0])
    return {
        "coulomb_friction": {"F_c": 214.0 + rng.uniform(150, 700)},
        "viscous_friction": {"b_v": 20600.0 + sign * rng.uniform(1500, 6000)},
        "force_offset": {"dF": sign * rng.uniform(200, 900)},
        "internal_leakage": {"C_L": rng.uniform(1e-12, 4e-12)},
        "valve_offset": {"u0": sign * rng.uniform(0.01, 0.04)},
        "valve_overlap": {"x_d": rng.uniform(0.02, 0.06)},
        "entrained_air": {"alpha": rng.uniform(0.02, 0.08)},
        "gravity_load": {"dm": rng.uniform(15, 45)},
    }.get(effect, {})


def linear_outside_params(kind, weak, rng):
    """A physics' magnitudes: clear (0.8-1.6 times the default) or weak (1-1.5 times the 2 sigma size)."""
    clear, two_sigma = LINEAR_OUTSIDE_SIZES[kind]
    scale = rng.uniform(1.0, 1.5) if weak else rng.uniform(0.8, 1.6)
    return {k: v * scale for k, v in (two_sigma if weak else clear).items()}


def outside_params(kind, rng):
    """Magnitudes around `waterjoint record`'s defaults (clearly visible), names as --param."""
    sign = rng.choice([-1.0, 1.0])
    scale = rng.uniform(0.8, 1.6)
    return {
        "pressure_gain": {"gain_A": sign * 0.05 * scale},
        "pressure_offset": {"offset_B": sign * 3e5 * scale},
        "pressure_drift": {"drift_A": sign * 0.5e5 * scale},
        "supply_resistance": {"R_supply": 8e14 * scale},
        "gain_asymmetry": {"asym": sign * 0.3 * scale},
        "dead_time": {"delay": round(0.008 * scale, 3)},
        "position_friction": {"b_pos": 40.0 * scale, "lambda": rng.uniform(0.3, 0.6)},
        "seal_friction": {"c_seal": 4e-5 * scale},
    }[kind]


def family_cases(family, seed, quick):
    """The cases of one family, reproducible from `seed`."""
    rng = random.Random(f"{family}-{seed}")
    specs = []
    if family == "single":
        specs = [{"effects": [e]} for e in LIBRARY for _ in range(1 if quick else 3)]
        if quick:
            specs = rng.sample(specs, 3)
    elif family == "pair":
        specs = [{"effects": list(p)} for p in (rng.sample(PAIRS, 3) if quick else PAIRS)]
    elif family == "outside":
        kinds = rng.sample(OUTSIDE, 4) if quick else [k for k in OUTSIDE for _ in PRESETS]
        specs = [{"physics": [k]} for k in kinds]
    elif family == "setup":
        specs = [{"setup": [k]} for k in (SETUP if quick else [k for k in SETUP for _ in PRESETS])]
    elif family == "none":
        specs = [{} for _ in range(2 if quick else 6)]
    elif family in READER_FAMILIES or family == "coarse":
        specs = [{"effects": [e]} for e in (rng.sample(LIBRARY, 1) if quick else LIBRARY)]
    if family in LINEAR_FAMILIES:
        return linear_family_cases(family, seed, quick, rng)
    cases = []
    for i, spec in enumerate(specs):
        sample_time, duration = rng.choice(VARIANTS)
        logger = []
        if family in READER_FAMILIES or family == "coarse":
            sample_time, duration = 1e-3, 12.0
        if family == "jitter":
            logger = ["--jitter", repr(round(rng.uniform(0.05, 0.2), 3))]
        elif family == "lost":
            logger = ["--lost", repr(round(rng.uniform(0.01, 0.05), 3))]
        elif family == "rate":
            sample_time, second = rng.choice([(1e-3, 5e-4), (5e-4, 1e-3)])
            logger = ["--second-step", repr(second)]
        elif family == "coarse":
            sample_time = COARSE_SAMPLE_TIMES[i % len(COARSE_SAMPLE_TIMES)]
            logger = ["--loop-time", "0.001"]
        params = {}
        for e in spec.get("effects", []):
            params.update(random_params(e, rng))
        for k in spec.get("physics", []):
            params.update(outside_params(k, rng))
        # Alternate the presets where a kind is run once per preset, else draw one.
        preset = PRESETS[i % 2] if family in ("outside", "setup") and not quick else rng.choice(PRESETS)
        cases.append({"family": family, "effects": spec.get("effects", []), "physics": spec.get("physics", []),
                      "setup": spec.get("setup", []), "params": params, "preset": preset,
                      "seed": seed * 1000 + FAMILIES.index(family) * 100 + i,
                      "sample_time": sample_time, "duration": duration, "logger": logger})
    return cases


def linear_family_cases(family, seed, quick, rng):
    """The cases of a linear family, reproducible from `seed`: both presets alternately."""
    base = family.removeprefix("linear_")
    if base == "single":
        specs = [{"effects": [e]} for e in LINEAR_LIBRARY for _ in range(1 if quick else 2)]
        specs = rng.sample(specs, 3) if quick else specs
    elif base == "pair":
        specs = [{"effects": list(p)} for p in (rng.sample(LINEAR_PAIRS, 3) if quick else LINEAR_PAIRS)]
    elif base == "outside":
        kinds = [(k, weak) for k in LINEAR_OUTSIDE for weak in (False, True) for _ in LINEAR_PRESETS]
        specs = [{"physics": [k], "weak": weak} for k, weak in (rng.sample(kinds, 4) if quick else kinds)]
    elif base == "setup":
        specs = [{"setup": [k]} for k in (LINEAR_SETUP if quick else [k for k in LINEAR_SETUP for _ in LINEAR_PRESETS])]
    else:
        specs = [{} for _ in range(2 if quick else 6)]
    cases = []
    for i, spec in enumerate(specs):
        sample_time, duration = rng.choice(LINEAR_VARIANTS)
        params = {}
        for e in spec.get("effects", []):
            params.update(linear_random_params(e, rng))
        for k in spec.get("physics", []):
            params.update(linear_outside_params(k, spec["weak"], rng))
        cases.append({"family": family, "effects": spec.get("effects", []), "physics": spec.get("physics", []),
                      "setup": spec.get("setup", []), "params": params, "preset": LINEAR_PRESETS[i % 2],
                      "seed": seed * 1000 + FAMILIES.index(family) * 100 + i, "weak": spec.get("weak", False),
                      "sample_time": sample_time, "duration": duration, "logger": []})
    return cases


def with_logger_columns(rec, out):
    """The recording as a logger names it: the extra columns appended, MISSPELT's column renamed."""
    lines = rec.read_text().splitlines()
    header = [MISSPELT[1] if c == MISSPELT[0] else c for c in lines[0].split(",")]
    suffix = "".join(f",{v}" for _, v in EXTRA_COLUMNS)
    out.write_text("\n".join([",".join(header + [n for n, _ in EXTRA_COLUMNS])] + [line + suffix for line in lines[1:]]) + "\n")


def run_family_case(case, workdir):
    """Records and diagnoses one case; a refused or failed diagnosis is kept as its error. A
    reader family's case also diagnoses its clean twin (kept as the diagnosis's "clean")."""
    stem = f"{case['family']}_{case['seed']}"
    rec, truth_file, out = workdir / f"{stem}.csv", workdir / f"{stem}.truth.json", workdir / f"{stem}.json"

    def record(path, logger, sample_time):
        cmd = [BINARY, "record", "--preset", case["preset"], "--seed", str(case["seed"]), "--out", path, "--truth", truth_file,
               "--duration", repr(case["duration"]), "--sample-time", repr(sample_time)] + logger
        for flag, ids in (("--effect", case["effects"]), ("--physics", case["physics"]), ("--setup", case["setup"])):
            for i in ids:
                cmd += [flag, i]
        for k, v in case["params"].items():
            cmd += ["--param", f"{k}={v!r}"]
        subprocess.run(cmd, check=True, capture_output=True)

    def diagnosed(path, json_path, extra):
        result = subprocess.run([BINARY, "diagnose", path, "--preset", case["preset"], "--json", json_path] + extra, capture_output=True, text=True)
        if result.returncode != 0:
            return {"error": f"exit {result.returncode}: {result.stderr.strip()[:160]}"}
        return json.loads(json_path.read_text())

    family = case["family"]
    record(rec, case.get("logger", []), case["sample_time"])
    truth = json.loads(truth_file.read_text())
    extra = []
    if family == "columns":
        logged = workdir / f"{stem}.logger.csv"
        with_logger_columns(rec, logged)
        rec, extra = logged, ["--column", f"{MISSPELT[0]}={MISSPELT[1]}"]
    start = time.monotonic()
    diagnosis = diagnosed(rec, out, extra)
    seconds = time.monotonic() - start
    if family in READER_FAMILIES:
        twin = workdir / f"{stem}.clean.csv"
        record(twin, [], 1e-3)
        diagnosis["clean"] = diagnosed(twin, workdir / f"{stem}.clean.json", []).get("verdict", "error")
    if "error" in diagnosis:
        return case, truth, diagnosis, {}, seconds
    data = np.genfromtxt(rec, delimiter=",", names=True)
    split = data["time"][0] + (data["time"][-1] - data["time"][0]) * 2.0 / 3.0
    held = data[data["time"] >= split]
    floor = {s: diagnosis["noise"][s] / np.std(held[s]) for s in diagnosis.get("noise", {}) if s in held.dtype.names}
    return case, truth, diagnosis, floor, seconds


def named(verdict):
    """The library ids a verdict names, in any order ("a+b" and "b+a" alike)."""
    return frozenset() if verdict in ("none", "unexplained") or not verdict else frozenset(verdict.split("+"))


def finding_of(diagnosis, effect):
    """The finding that carries `effect`'s parameters (its own, or a combination's that holds it)."""
    for f in diagnosis.get("findings", []):
        if f.get("effect") == effect:
            return f
    return next((f for f in diagnosis.get("findings", []) if effect in str(f.get("effect", "")).split("+")), None)


def covered(case, truth, diagnosis):
    """True parameters of each named, true effect inside its 95 % interval: (inside, total)."""
    inside = total = 0
    for effect in named(truth["effect"]) & named(diagnosis.get("verdict", "")):
        f = finding_of(diagnosis, effect)
        names = linear_random_params(effect, random.Random(0)) if case["family"] in LINEAR_FAMILIES else random_params(effect, random.Random(0))
        for name in names:
            total += 1
            value = truth["effect_params"][name]
            lo_hi = (f or {}).get("ci95", {}).get(name)
            inside += bool(lo_hi and lo_hi[0] <= value <= lo_hi[1])
    return inside, total


def chi2_proxy(nrmse, floor):
    """Held-out chi-square per value from the NRMSE of the signals: sum of (NRMSE / noise NRMSE)^2."""
    return sum((v / floor[s]) ** 2 for s, v in nrmse.items() if s in floor and floor[s] > 0)


def judge(case, truth, d, floor):
    """What the family's acceptance asks of one case."""
    verdict = d.get("verdict", "error")
    family = case["family"].removeprefix("linear_")
    r = {"verdict": verdict, "right": False, "warned": bool(d.get("warnings")), "closure": None, "inside": (0, 0), "remaining": None}
    if "error" in d:
        r["verdict"] = "error"
        return r
    remaining = [v for v in (d.get("remaining") or {}).values() if isinstance(v, (int, float))]
    r["remaining"] = max(remaining) if remaining else None
    if family in ("single", "pair"):
        r["right"] = verdict not in ("none", "unexplained") and named(verdict) == named(truth["effect"])
        # Where the JSON lists the final model's effects, they are the verdict's.
        if "effects" in d and frozenset(d["effects"] or []) != named(verdict):
            r["right"], r["verdict"] = False, f"{verdict} (effects {'+'.join(d['effects'] or []) or '[]'})"
        r["inside"] = covered(case, truth, d)
    elif family == "outside":
        r["right"] = verdict == "unexplained"
        c = d.get("closure")
        if c:
            before, after = chi2_proxy(c["heldout_nrmse_before"], floor), chi2_proxy(c["heldout_nrmse_after"], floor)
            r["closure"] = before > 0 and after <= CLOSURE_DROP * before
        else:
            r["closure"] = False
    elif family == "setup":
        r["right"] = verdict == "unexplained" and r["warned"]
    elif family in READER_FAMILIES:
        r["inside"] = covered(case, truth, d)
        r["right"] = verdict == d.get("clean") and r["inside"][0] == r["inside"][1]
        if family == "columns":
            r["right"] = r["right"] and d.get("ignored_columns") == [n for n, _ in EXTRA_COLUMNS]
    elif family == "coarse":
        r["right"] = verdict not in ("none", "unexplained") and named(verdict) == named(truth["effect"])
        r["inside"] = covered(case, truth, d)
    else:
        r["right"] = verdict == "none"
    return r


def family_summary(results):
    """Per family: cases, right, and the family's own figures."""
    out = {}
    for family in FAMILIES:
        rs = [r for c, _, _, r, _ in results if c["family"] == family]
        if not rs:
            continue
        n = len(rs)
        s = {"cases": n, "right": sum(r["right"] for r in rs), "errors": sum(r["verdict"] == "error" for r in rs)}
        # A recorder slower than the 1 kHz controller misses commands between its samples: apart.
        slow = [r for c, _, _, r, _ in results if c["family"] == family and c["sample_time"] > 1e-3]
        joint_family, family = family, family.removeprefix("linear_")
        s["slow_cases"], s["slow_right"] = len(slow), sum(r["right"] for r in slow)
        if family in ("single", "pair", "coarse") or family in READER_FAMILIES:
            s["inside"] = sum(r["inside"][0] for r in rs)
            s["params"] = sum(r["inside"][1] for r in rs)
        if family == "outside":
            s["misattributed"] = sum(bool(named(r["verdict"])) for r in rs)
            s["closure"] = sum(bool(r["closure"]) for r in rs)
        if family == "setup":
            s["library_verdict"] = sum(bool(named(r["verdict"])) for r in rs)
            s["warned"] = sum(r["warned"] for r in rs)
        if joint_family == "linear_outside":
            weak = [r for c, _, _, r, _ in results if c["family"] == joint_family and c.get("weak")]
            s["weak_cases"], s["weak_right"] = len(weak), sum(r["right"] for r in weak)
        target = TARGETS[family]
        passes = s["right"] >= target * n
        if family == "outside":
            passes = passes and s["closure"] >= TARGETS["closure"] * n and s["misattributed"] == 0
        s["pass"] = passes
        out[joint_family] = s
    # The intervals of the single and pair families (the others judge their own).
    counted = [s for f, s in out.items() if f in ("single", "pair", "linear_single", "linear_pair")]
    named_params = sum(s.get("params", 0) for s in counted)
    if named_params:
        inside = sum(s.get("inside", 0) for s in counted)
        out["coverage"] = {"inside": inside, "params": named_params, "pass": inside >= TARGETS["coverage"] * named_params}
    return out


def family_table(results, summary):
    pct = lambda a, b: f"{100.0 * a / b:.0f} %" if b else "n/a"
    lines = ["| family | seed | preset | sample time, duration | truth | verdict | warnings | remaining chi2 (worst signal) | closure chi2 <= 50 % | params in 95 % CI | diagnose [s] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for case, truth, d, r, seconds in results:
        what = truth["effect"] + (f" ({truth['note']})" if truth["note"] else "")
        if truth.get("recorded_preset"):
            what += f" [recorded on {truth['recorded_preset']}]"
        verdict = d.get("error", r["verdict"]) + ("" if r["right"] else " (WRONG)")
        mark = lambda x: "n/a" if x is None else ("yes" if x else "NO")
        inside = f"{r['inside'][0]}/{r['inside'][1]}" if r["inside"][1] else "-"
        remaining = "-" if r["remaining"] is None else f"{r['remaining']:.3g}"
        lines.append(f"| {case['family']} | {case['seed']} | {case['preset']} | {1e3 * case['sample_time']:g} ms, {case['duration']:g} s "
                     f"| {what} | {verdict} | {len(d.get('warnings', []))} | {remaining} | {mark(r['closure'])} | {inside} | {seconds:.1f} |")
    lines.append("")
    lines.append("| family | cases | right | figures | target | pass |")
    lines.append("|---|---|---|---|---|---|")
    for family, s in summary.items():
        if family == "coverage":
            lines.append(f"| parameters (single, pair) | {s['params']} | {s['inside']} | {pct(s['inside'], s['params'])} inside the 95 % interval "
                         f"| >= {TARGETS['coverage']:.0%} | {'yes' if s['pass'] else 'NO'} |")
            continue
        n = s["cases"]
        joint_family, family = family, family.removeprefix("linear_")
        figures = {"single": f"{pct(s['right'], n)} right",
                   "pair": f"{pct(s['right'], n)} with both named (exactly)",
                   "outside": f"{pct(s['right'], n)} unexplained, {s.get('misattributed', 0)} misattributed; "
                              f"closure halves the held-out chi2 in {pct(s.get('closure', 0), n)}",
                   "setup": f"{pct(s['right'], n)} caught (warning and unexplained), {s.get('library_verdict', 0)} library verdicts, "
                            f"{s.get('warned', 0)} warned",
                   "none": f"{pct(s['right'], n)} none",
                   "coarse": f"{pct(s['right'], n)} right (1 kHz loop logged at 100, 200, 500 Hz)"}.get(
            family, f"{pct(s['right'], n)} as the clean twin, values in their intervals")
        target = f">= {TARGETS[family]:.0%}" + (f", closure >= {TARGETS['closure']:.0%}" if family == "outside" else "")
        errors = f"; {s['errors']} refused or failed" if s["errors"] else ""
        fast = n - s["slow_cases"]
        errors += f"; sampled at 0.5-1 ms {s['right'] - s['slow_right']}/{fast}, at 2-5 ms {s['slow_right']}/{s['slow_cases']}"
        if "weak_cases" in s:
            errors += f"; weak (about 2 sigma) {s['weak_right']}/{s['weak_cases']} unexplained"
        lines.append(f"| {joint_family} | {n} | {s['right']} | {figures}{errors} | {target} | {'yes' if s['pass'] else 'NO'} |")
    return "\n".join(lines)


def families_main(chosen, seed, quick, out, summary_file, jobs):
    cases = [c for f in chosen for c in family_cases(f, seed, quick)]
    results = []
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(max_workers=jobs) as pool:
        for case, truth, d, floor, seconds in pool.map(lambda c: run_family_case(c, pathlib.Path(tmp)), cases):
            results.append((case, truth, d, judge(case, truth, d, floor), seconds))
    summary = family_summary(results)
    slowest = max((r[4] for r in results), default=0.0)
    text = family_table(results, summary) + f"\n\n- slowest diagnosis: {slowest:.1f} s ({jobs} case{'s' if jobs > 1 else ''} at a time on this machine)"
    print(text)
    if out:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(text + "\n")
    if summary_file:
        summary_file.parent.mkdir(parents=True, exist_ok=True)
        summary_file.write_text(json.dumps(summary, indent=1) + "\n")
    return 0 if all(s["pass"] for s in summary.values()) else 1


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=42)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--out", type=pathlib.Path)
    parser.add_argument("--family", choices=list(FAMILIES) + ["all", "linear"], help="all: every family; linear: the linear rig's")
    parser.add_argument("--quick", action="store_true", help="a few cases per family (with --family)")
    parser.add_argument("--jobs", type=int, default=2, help="diagnoses run at once (with --family; 1 for the time of a single run)")
    parser.add_argument("--summary", type=pathlib.Path, help="figures and pass of each family as JSON (with --family)")
    args = parser.parse_args()
    if args.family:
        chosen = {"all": list(FAMILIES), "linear": LINEAR_FAMILIES}.get(args.family, [args.family])
        return families_main(chosen, args.seed, args.quick, args.out, args.summary, args.jobs)
    rows, summary = evaluate(args.count, args.seed)
    text = table(rows, summary)
    print(text)
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(text + "\n")
    return 0 if acceptance(summary) else 1


if __name__ == "__main__":
    sys.exit(main())
