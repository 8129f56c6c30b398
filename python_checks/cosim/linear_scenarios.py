"""Seed 000 §5's linear-joint experiments on fmu/WaterLinearJoint.fmu, stepped at 1 ms by an
fmpy master with the position controller in the master (a P loop on the measured extension):

- fig20: the position step (0.1 -> 1.1 m and back) with and without the passive jack:
  speed saturation at the valve's flow, the force from the chamber pressures (friction
  higher with the passive jack), and the asymmetry a servovalve offset (valve.u_0) gives;
- moves: 1 m displacements at 0.5 m/s (a ramped reference with velocity feed-forward) and a
  full-speed (0.8 m/s class) move;
- supply: the supply pressure after the passive jack during a fast retraction, with and
  without the compensation (accumulator and relief), for the preset's passive jack and for
  one larger than the primary jack's annulus (docs/linear-joint.md).

    .venv/bin/python python_checks/cosim/linear_scenarios.py [--out out/scenarios]

writes <out>/linear_*.csv, linear_figures.json and linear_figures.md.
"""
import argparse
import json
import pathlib
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU = ROOT / "fmu" / "WaterLinearJoint.fmu"
H = 1e-3
OUTPUTS = ["x", "v", "p_A", "p_B", "p_Sv", "F_hyd", "F_fric", "Q_S", "Q_P", "Q_relief"]


class Joint:
    """One instance of the FMU with its start values."""

    def __init__(self, unzipped, md, start):
        self.md = md
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.types = {v.name: v.type for v in md.modelVariables}
        self.s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="WaterLinearJoint", instanceName="linear")
        self.s.instantiate()
        self.s.setupExperiment(startTime=0.0)
        for name, value in start.items():
            self.set(name, value)
        self.s.enterInitializationMode()
        self.s.exitInitializationMode()
        self.t = 0.0

    def set(self, name, value):
        kind = self.types[name]
        if kind == "Integer":
            self.s.setInteger([self.vr[name]], [int(value)])
        elif kind == "Boolean":
            self.s.setBoolean([self.vr[name]], [bool(value)])
        else:
            self.s.setReal([self.vr[name]], [float(value)])

    def get(self):
        return dict(zip(OUTPUTS, self.s.getReal([self.vr[n] for n in OUTPUTS])))

    def step(self, inputs):
        for name, value in inputs.items():
            self.set(name, value)
        self.s.doStep(self.t, H)
        self.t += H

    def close(self):
        self.s.terminate()
        self.s.freeInstance()


def run(ctx, start, duration, control):
    """Steps `duration` s; control(t, outputs) -> inputs. Returns the columns."""
    j = Joint(ctx["dir"], ctx["md"], start)
    cols = {"time": []} | {n: [] for n in OUTPUTS} | {"u": []}
    y = j.get()
    for k in range(int(round(duration / H))):
        t = k * H
        inputs = control(t, y)
        for n in OUTPUTS:
            cols[n].append(y[n])
        cols["time"].append(t)
        cols["u"].append(inputs.get("u", 0.0))
        j.step(inputs)
        y = j.get()
    j.close()
    return {n: np.asarray(v) for n, v in cols.items()}


def p_loop(reference, gain=8.0, feed_forward=None):
    def control(t, y):
        u = gain * (reference(t) - y["x"]) + (feed_forward(t) if feed_forward else 0.0)
        return {"u": float(np.clip(u, -1.0, 1.0))}
    return control


def write_csv(path, cols):
    names = list(cols)
    np.savetxt(path, np.column_stack([cols[n] for n in names]), delimiter=",", header=",".join(names), comments="", fmt="%.9g")


def plateau(cols, sign):
    """Mean speed and force where the speed is within 2 % of its extreme in one direction."""
    v = cols["v"] * sign
    m = v > 0.98 * v.max()
    return float(np.mean(cols["v"][m])), float(np.mean(cols["F_hyd"][m]))


def fig20(ctx):
    step = lambda t: 0.1 if t < 0.2 else (1.1 if t < 2.2 else 0.1)
    figures = {}
    for label, preset, extra in [("with passive jack", "with", {}), ("without passive jack", "without", {}),
                                 ("with passive jack, valve offset u_0 = 0.02", "with", {"valve.u_0": 0.02})]:
        start = dict(ctx["presets"][preset]) | {"x_0": 0.1} | extra
        cols = run(ctx, start, 4.2, p_loop(step))
        v_out, f_out = plateau(cols, +1)
        v_in, f_in = plateau(cols, -1)
        t = cols["time"]
        up = (t >= 0.2) & (t < 2.2)
        reach = t[up][np.argmax(cols["x"][up] >= 1.1 - 0.05)] - 0.2
        figures[label] = {"speed out [m/s]": v_out, "speed in [m/s]": v_in, "F_hyd out [N]": f_out, "F_hyd in [N]": f_in,
                          "time to 95 % of the 1 m step [s]": float(reach),
                          "overshoot [mm]": float(1e3 * (cols["x"][up].max() - 1.1)),
                          "hold error at 1.1 m [mm]": float(1e3 * (cols["x"][np.argmax(t >= 2.19)] - 1.1)),
                          "hold error at 0.1 m [mm]": float(1e3 * (cols["x"][-1] - 0.1))}
        write_csv(ctx["out"] / f"linear_fig20_{preset}{'_offset' if extra else ''}.csv", cols)
    return figures


def moves(ctx):
    v_ref = 0.5
    ramp = lambda t, a, b, t0: a + np.clip((t - t0) * v_ref * np.sign(b - a), -abs(b - a), abs(b - a))
    ref = lambda t: ramp(t, 0.1, 1.1, 0.2) if t < 2.7 else ramp(t, 1.1, 0.1, 2.7)
    ff = lambda t: 0.0 if t < 0.2 or 2.2 <= t < 2.7 or t >= 4.7 else (v_ref if t < 2.2 else -v_ref) / 0.82
    figures = {}
    cols = run(ctx, ctx["presets"]["with"] | {"x_0": 0.1}, 5.2, p_loop(ref, 8.0, ff))
    t = cols["time"]
    moving = ((t > 0.5) & (t < 2.1)) | ((t > 3.0) & (t < 4.6))
    err = np.abs(cols["x"] - np.array([ref(tt) for tt in t]))
    figures["0.5 m/s moves over 1 m (with passive jack)"] = {
        "peak speed [m/s]": float(np.max(np.abs(cols["v"]))), "mean |v| while moving [m/s]": float(np.mean(np.abs(cols["v"][moving]))),
        "max tracking error while moving [mm]": float(1e3 * err[moving].max()), "final error [mm]": float(1e3 * err[-1])}
    write_csv(ctx["out"] / "linear_moves_0.5.csv", cols)
    fast = run(ctx, ctx["presets"]["with"] | {"x_0": 0.1}, 2.0, p_loop(lambda t: 1.1 if t >= 0.2 else 0.1))
    figures["full-speed 1 m move (with passive jack)"] = {"peak speed [m/s]": float(fast["v"].max()),
                                                          "time to 95 % [s]": float(fast["time"][np.argmax(fast["x"] >= 1.05)] - 0.2)}
    write_csv(ctx["out"] / "linear_move_fast.csv", fast)
    return figures


def supply(ctx):
    """Retraction at 0.8 m/s over 0.9 m: valve-driven (preset geometry) and with the arm moving
    the joint (motion coupling) while the valve retracts, with a passive jack twice the annulus."""
    figures = {}
    none = {"supply.V_acc": 0.0, "supply.p_relief": 1e10}
    a_b = float(next(v.start for v in ctx["md"].modelVariables if v.name == "cylinder.A_B"))
    cases = [("preset passive jack, valve-driven, compensated", {}, False),
             ("preset passive jack, valve-driven, no compensation", none, False),
             ("passive jack 2 x A_B, compensated", {"passive.A_S": 2 * a_b}, True),
             ("passive jack 2 x A_B, no compensation", {"passive.A_S": 2 * a_b} | none, True)]
    for label, extra, moved in cases:
        start = ctx["presets"]["with"] | {"x_0": 1.1} | extra | ({"coupling": 1, "x_in": 1.1, "v_in": -0.8} if moved else {})
        def control(t, y, moved=moved):
            inputs = {"u": -1.0 if t >= 0.05 else 0.0}
            if moved:
                inputs |= {"x_in": 1.1 - 0.8 * t, "v_in": -0.8}
            return inputs
        cols = run(ctx, start, 1.0, control)
        figures[label] = {"p_Sv max [bar]": float(cols["p_Sv"].max() / 1e5), "p_Sv min [bar]": float(cols["p_Sv"].min() / 1e5),
                          "relief flow max [L/min]": float(cols["Q_relief"].max() * 6e4)}
        write_csv(ctx["out"] / f"linear_supply_{len(figures)}.csv", cols)
    return figures


def presets(unzipped):
    import xml.etree.ElementTree as ET
    ns = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    out = {}
    for key, name in [("with", "cea_linear_with_passive"), ("without", "cea_linear_without_passive")]:
        root = ET.parse(pathlib.Path(unzipped) / "resources" / f"{name}.ssv").getroot()
        out[key] = {p.get("name"): float(p.find("ssv:Real", ns).get("value")) for p in root.findall(".//ssv:Parameter", ns)}
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=str(ROOT / "out" / "scenarios"))
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="wj-linear-")
    try:
        unzipped = extract(str(FMU), tmp)
        ctx = {"dir": unzipped, "md": read_model_description(str(FMU)), "out": out, "presets": presets(unzipped)}
        figures = {"fig20": fig20(ctx), "moves": moves(ctx), "supply": supply(ctx)}
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    (out / "linear_figures.json").write_text(json.dumps(figures, indent=1))
    lines = []
    for group, rows in figures.items():
        lines.append(f"## {group}\n")
        for label, values in rows.items():
            lines.append(f"- {label}: " + ", ".join(f"{k} {v:.4g}" for k, v in values.items()))
        lines.append("")
    (out / "linear_figures.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
