"""Communication-step sweep of the couplings (docs/coupling.md): one Maestro joint lifting
a link (J 10 kg.m2, gravity 260 N.m, viscous friction 60.1 N.m.s/rad) through scenario 1's
position loop (2 rad step), co-simulated three ways at each master step h:

- torque: the link lumped into the FMU (load.J, load.M_x), the controller FMU across the interface;
- reaction J: torque coupling with J of the link's 10 kg.m2 in a separate FMU (Link mode 1)
  that returns its reaction torque as tau_ext, the joint keeping 10 - J in load.J
  (added-mass coupling; J = 9 and J = 4);
- motion: the link FMU integrates (Link mode 0), the joint in motion coupling gets theta_k
  and the step's mean speed.

Each run is compared with the torque coupling at 0.1 ms (the FMU integrates all the
mechanics implicitly; the finest controller sampling).

    .venv/bin/python python_checks/cosim/coupling_sweep.py [--out out/scenarios]

prints the table and writes coupling_sweep.json and coupling_sweep.md.
"""
import argparse
import json
import math
import pathlib
import sys

import numpy as np
from fmpy.fmi1 import FMICallException  # fmpy raises it for every FMI version

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import scenarios as S  # noqa: E402

COUPLINGS = ["torque", "reaction 9", "reaction 4", "motion"]
STEPS_MS = [0.1, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0]
LINK = {"J": 10.0, "M_x": 260.0, "b": 60.1}
T_END, T_STEP, TARGET = 3.0, 0.06, 2.0  # the step on every h grid (30 ms); 2 s at rest after the move, where a closed valve damps least
DIVERGED = 0.5       # rad off the reference: the run has left the motion altogether
RINGING = 50.0       # N.m swing of tau_hyd over the last 0.5 s (the reference: < 1 N.m): a limit cycle
NO_COULOMB = {"friction.b_c": 0.0, "friction.b_s": 0.0}  # the link has viscous friction only


def run(models, coupling, h, T=T_END):
    """Time, theta and tau_hyd at every communication point; stops early when the FMU refuses a step."""
    Kp, Kv = 5.0, 0.1
    ctrl = models.instance("PositionController", f"c_{coupling}", {"Kp": Kp, "Kv": Kv, "Ki": S.position_loop_Ki(Kp, Kv, 1 / math.sqrt(2))})
    if coupling == "torque":
        joint = models.instance("WaterJoint", "j_torque", dict(NO_COULOMB, **{"load.J": LINK["J"], "load.M_x": LINK["M_x"],
                                                                          "friction.b_v": LINK["b"]}), tolerance=1e-6)
        link = None
    elif coupling.startswith("reaction"):
        j_out = float(coupling.split()[1])
        joint = models.instance("WaterJoint", "j_reaction", dict(NO_COULOMB, **{"load.J": LINK["J"] - j_out, "load.M_x": 0.0,
                                                                            "friction.b_v": 0.0}), tolerance=1e-6)
        link = models.instance("Link", "l_reaction", dict(LINK, J=j_out, mode=1))
    else:
        joint = models.instance("WaterJoint", "j_motion", {"coupling": 1}, tolerance=1e-6)
        link = models.instance("Link", "l_motion", dict(LINK, mode=0))
    g_j = joint.getter(["theta", "omega", "tau_hyd"])
    n = int(round(T / h))
    rec = []
    try:
        for k in range(n + 1):
            t = k * h
            th, om, tau = g_j()
            if coupling == "motion":
                th, om = link.get("theta"), link.get("omega")
            rec.append((t, th, tau))
            if k == n or not abs(th) < 10.0:
                break
            ctrl.set({"theta_ref": TARGET if t >= T_STEP - 1e-9 else 0.0, "theta": th, "omega": om})
            ctrl.step(t, h)
            u = ctrl.get("u")
            if coupling == "torque":
                joint.set({"u": u})
            elif coupling != "motion":
                link.set({"theta_j": th, "omega_j": om})
                link.step(t, h)
                joint.set({"u": u, "tau_ext": link.get("tau_reaction")})
            else:
                link.set({"tau": tau})
                link.step(t, h)
                joint.set({"u": u, "theta_in": th, "omega_in": link.get("omega_mean")})
            joint.step(t, h)
    except FMICallException:
        pass  # a refused step (e.g. a chamber emptied): the run ends here and counts as diverged
    finally:
        for c in (ctrl, joint, link):
            if c is not None:
                c.free()
    return np.array(rec)


def compare(rec, ref, h):
    """Max |theta - theta_ref| (mrad), max |tau_hyd - ref| (N.m), the tau_hyd swing over the last
    0.5 s (N.m) and a verdict: stable, limit cycle (RINGING) or diverges (DIVERGED, or the FMU refused a step)."""
    stride = int(round(h / 1e-4))
    r = ref[::stride]
    fig = {"h_ms": h * 1e3, "steps_done": len(rec) - 1, "steps": len(r) - 1}
    if len(rec) < len(r) or not np.all(np.isfinite(rec)) or np.max(np.abs(rec[:, 1] - r[:, 1])) > DIVERGED:
        return dict(fig, verdict="diverges", stopped_at_s=float(rec[-1, 0]))
    late = rec[:, 0] >= rec[-1, 0] - 0.5
    fig.update(theta_err_mrad=float(np.max(np.abs(rec[:, 1] - r[:, 1])) * 1e3), tau_err_Nm=float(np.max(np.abs(rec[:, 2] - r[:, 2]))),
               tau_swing_end_Nm=float(np.ptp(rec[late, 2])))
    fig["verdict"] = "limit cycle" if fig["tau_swing_end_Nm"] > RINGING else "stable"
    return fig


def sweep(models, couplings=COUPLINGS, steps_ms=STEPS_MS):
    ref = run(models, "torque", 1e-4)
    out = {}
    for c in couplings:
        for h_ms in steps_ms:
            rec = ref if (c == "torque" and h_ms == 0.1) else run(models, c, h_ms * 1e-3)
            out[f"{c} {h_ms:g}"] = f = dict(compare(rec, ref, h_ms * 1e-3), coupling=c)
            print(f"{c:11s} h = {h_ms:5g} ms: {json.dumps(f)}", flush=True)
    return out


def markdown(res, couplings=COUPLINGS, steps_ms=STEPS_MS):
    def cell(r):
        if r["verdict"] == "diverges":
            return f"diverges (t = {r['stopped_at_s']:.2f} s)"
        text = f"{r['theta_err_mrad']:.2f} / {r['tau_err_Nm']:.0f}"
        return text if r["verdict"] == "stable" else f"limit cycle, {r['tau_swing_end_Nm']:.0f} N·m swing ({text})"
    rows = ["| coupling | " + " | ".join(f"h = {h:g} ms" for h in steps_ms) + " |", "|---|" + "---|" * len(steps_ms)]
    rows += [f"| {c} | " + " | ".join(cell(res[f"{c} {h:g}"]) for h in steps_ms) + " |" for c in couplings]
    return "\n".join(rows) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(S.master.ROOT / "out" / "scenarios"))
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    models = S.Models(out / "fmus")
    try:
        res = sweep(models)
    finally:
        models.close()
    (out / "coupling_sweep.json").write_text(json.dumps(res, indent=2))
    (out / "coupling_sweep.md").write_text("Max \\|theta - theta_ref\\| (mrad) / max \\|tau_hyd - ref\\| (N.m) against torque coupling at 0.1 ms\n\n"
                                           + markdown(res))
    print(f"wrote {out}/coupling_sweep.md")


if __name__ == "__main__":
    main()
