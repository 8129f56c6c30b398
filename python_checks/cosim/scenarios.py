"""The seed papers' experiments as co-simulations of WaterJoint.fmu with third-party
(pythonfmu) controller and arm FMUs, stepped by an fmpy master at 1 ms.

    .venv/bin/python python_checks/cosim/scenarios.py [--out out/scenarios] [--only N ...]

writes out/scenarios/<scenario>.csv and .png, figures.json and figures.md. Each
scenario function returns its figures (a dict) and can be called from the tests.
"""
import argparse
import json
import math
import pathlib
import sys
import tempfile

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import master  # noqa: E402
from Arm3 import arm_terms, tool_point  # noqa: E402

H = 1e-3
IHA = {"p_S": 141e5, "valve.Q_rated": 1.6e-4, "valve.f_n": 22.0, "actuator.D": 7.5e-5, "load.J": 31.2,
       "load.M_x": 0.0, "friction.b_v": 150.0, "friction.b_c": 0.0, "friction.b_s": 0.0}
OMEGA_SAT = 2.37  # rad/s, Maestro speed saturation of this model (spec, Table 2 reproduction)


class Models:
    """The FMUs, built (pythonfmu) and unzipped once."""

    def __init__(self, build_dir=None):
        self._tmp = None
        if build_dir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="cosim-fmus-")
            build_dir = self._tmp.name
        self.paths = master.build_fmus(build_dir)
        self.paths["WaterJoint"] = master.WATERJOINT
        self.fmus = {n: master.Unzipped(p) for n, p in self.paths.items()}

    def instance(self, model, name, start=None, tolerance=None):
        return master.Component(self.fmus[model], name, start, tolerance=tolerance)

    def close(self):
        for f in self.fmus.values():
            f.close()
        if self._tmp:
            self._tmp.cleanup()


def write_csv(path, columns):
    names = list(columns)
    data = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.9g")


def plot(path, panels, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), squeeze=False)
    for ax, (ylabel, curves, xlabel) in zip(axes[:, 0], panels):
        for x, y, label, style in curves:
            ax.plot(x, y, style, label=label, lw=1.2)
        ax.set_ylabel(ylabel)
        ax.set_xlabel(xlabel)
        ax.grid(True, alpha=0.3)
        if any(c[2] for c in curves):
            ax.legend(fontsize=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def step_metrics(t, y, t_step, target, start=0.0):
    """Rise time 10-90 %, time to 95 %, overshoot (% of the step), 2 % settling time, final error."""
    m = t >= t_step - 1e-12
    tt, yy = t[m] - t_step, (y[m] - start) / (target - start)
    first = lambda level: float(tt[np.argmax(yy >= level)]) if np.any(yy >= level) else math.nan
    outside = np.nonzero(np.abs(yy - 1.0) > 0.02)[0]
    settle = float(tt[outside[-1] + 1]) if len(outside) and outside[-1] + 1 < len(tt) else (0.0 if not len(outside) else math.nan)
    return {"rise_10_90_s": first(0.9) - first(0.1), "t95_s": first(0.95), "overshoot_pct": float(max(0.0, yy.max() - 1.0) * 100),
            "settling_2pct_s": settle, "ss_error": float(target - y[-1])}


# ------------------------------------------------------------------ 1. Maestro position loop

def position_loop_Ki(Kp, Kv, zeta):
    """Integral gain for a damping ratio zeta of the linearised position loop.

    With the valve as a flow source (omega = OMEGA_SAT*u, the hydraulics much faster
    than the loop) u = Kp*e - Kv*omega + Ki*int(e) closes to
    (1 + OMEGA_SAT*Kv)*theta'' + OMEGA_SAT*Kp*theta' + OMEGA_SAT*Ki*theta = ..., so
    zeta = OMEGA_SAT*Kp / (2*sqrt((1 + OMEGA_SAT*Kv)*OMEGA_SAT*Ki)).
    """
    return OMEGA_SAT * Kp ** 2 / (4 * zeta ** 2 * (1 + OMEGA_SAT * Kv))


def maestro_position_step(models, out=None, Kp=5.0, Kv=0.1, zeta=1 / math.sqrt(2), T=3.0):
    """Seed 000 §3.2: 2 rad step of the position loop, Maestro water preset (gravity 260 N.m).

    "A good tuning gives an overshoot close to 3 %": the loop is tuned to the textbook
    optimum zeta = 1/sqrt(2) (docs/scenarios.md), with Kp low enough that its bandwidth
    stays far below the 12.9 Hz hydraulic resonance and the integral taking up the
    gravity load that a lower Kp would leave as droop.
    """
    Ki = position_loop_Ki(Kp, Kv, zeta)
    j = models.instance("WaterJoint", "maestro", tolerance=1e-6)
    c = models.instance("PositionController", "pos", {"Kp": Kp, "Kv": Kv, "Ki": Ki})
    gj, sj = j.getter(["theta", "omega", "p_A", "p_B", "tau_hyd"]), j.setter(["u"])
    sc, gc = c.setter(["theta_ref", "theta", "omega"]), c.getter(["u"])
    n = int(round(T / H))
    rec = np.zeros((n + 1, 7))
    for k in range(n + 1):
        t = k * H
        y = gj()
        ref = 2.0 if t >= 0.2 - 1e-9 else 0.0
        sc([ref, y[0], y[1]])
        c.step(t, H)
        u = gc()[0]
        rec[k] = [t, ref, y[0], y[1], y[2], y[3], u]
        if k == n:
            break
        sj([u])
        j.step(t, H)
    j.free(); c.free()
    t, theta = rec[:, 0], rec[:, 2]
    fig = step_metrics(t, theta, 0.2, 2.0)
    fig.update(Kp=Kp, Kv=Kv, Ki=Ki, zeta=zeta, peak_speed_rad_s=float(np.max(np.abs(rec[:, 3]))))
    if out:
        write_csv(out / "1_maestro_position_step.csv", dict(time=t, ref=rec[:, 1], theta=theta, omega=rec[:, 3],
                                                             p_A=rec[:, 4], p_B=rec[:, 5], u=rec[:, 6]))
        plot(out / "1_maestro_position_step.png", [
            ("angle (rad)", [(t, rec[:, 1], "reference", "k--"), (t, theta, "theta", "b-")], ""),
            ("speed (rad/s)", [(t, rec[:, 3], "omega", "g-")], ""),
            ("valve command u", [(t, rec[:, 6], "", "r-")], "time (s)")],
            f"Maestro position loop, 2 rad step: t95 {fig['t95_s']:.2f} s, overshoot {fig['overshoot_pct']:.2f} %, "
            f"ss error {fig['ss_error'] * 1e3:.2f} mrad")
    return fig


# ------------------------------------------------------------------ 2. IHA open-loop valve step

def iha_valve_step(models, out=None, T=2.0):
    """Seed 001 Fig. 7-8: valve fully open 0.1-1.1 s, IHA tap-water actuator, no gravity."""
    j = models.instance("WaterJoint", "iha", dict(IHA, theta_0=-1.5), tolerance=1e-6)
    gj, sj = j.getter(["theta", "omega", "p_A", "p_B"]), j.setter(["u"])
    n = int(round(T / H))
    rec = np.zeros((n + 1, 6))
    for k in range(n + 1):
        t = k * H
        u = 1.0 if 0.1 - 1e-9 <= t < 1.1 - 1e-9 else 0.0
        rec[k] = [t, u, *gj()]
        if k < n:
            sj([u])
            j.step(t, H)
    j.free()
    t, th, om = rec[:, 0], rec[:, 2], rec[:, 3]
    plateau = (t > 0.6) & (t < 1.1)
    fig = {"plateau_speed_rad_s": float(np.mean(om[plateau])), "peak_speed_rad_s": float(om.max()),
           "stroke_rad": float(th[-1] - th[0]), "final_angle_rad": float(th[-1]),
           "t63_speed_s": float(t[np.argmax(om >= 0.63 * np.mean(om[plateau]))] - 0.1),
           "peak_pressure_bar": float(max(rec[:, 4].max(), rec[:, 5].max()) / 1e5),
           "stop_time_s": float(t[(t > 1.1) & (np.abs(om) < 0.01)][0] - 1.1)}
    if out:
        write_csv(out / "2_iha_valve_step.csv", dict(time=t, u=rec[:, 1], theta=th, omega=om, p_A=rec[:, 4], p_B=rec[:, 5]))
        plot(out / "2_iha_valve_step.png", [
            ("position (rad)", [(t, th, "theta", "b-")], ""),
            ("velocity (rad/s)", [(t, om, "omega", "g-")], ""),
            ("pressure (bar)", [(t, rec[:, 4] / 1e5, "p_A", "r-"), (t, rec[:, 5] / 1e5, "p_B", "m-")], "time (s)")],
            f"IHA open-loop valve step (valve open 1 s): plateau {fig['plateau_speed_rad_s']:.2f} rad/s, stroke {fig['stroke_rad']:.2f} rad")
    return fig


# ------------------------------------------------------------------ 3. Maestro force loop

def force_step_figures(t, tau, t0, step):
    """A torque step's figures in the units of seed 000 Table 3."""
    m = step_metrics(t, tau, t0, step)
    return {"overshoot_pct": m["overshoot_pct"], "response_time_ms": m["t95_s"] * 1e3, "rise_10_90_ms": m["rise_10_90_s"] * 1e3,
            "settling_2pct_ms": m["settling_2pct_s"] * 1e3, "ss_error_Nm": m["ss_error"]}


def flow_force_loop(models, Kf=2.25e-3, T=0.3, step=160.0, t0=0.05):
    """The CEA force loop on the blocked vane (motion coupling, theta_in = omega_in = 0), flow servovalve.

    Returns t and the columns tau_ref, tau_hyd, p_A, p_B, u.
    """
    j = models.instance("WaterJoint", "blocked", {"coupling": 1}, tolerance=1e-6)
    c = models.instance("CeaHybridController", "force", {"mode": 0, "Kf": Kf})
    gj, sj = j.getter(["tau_hyd", "p_A", "p_B"]), j.setter(["u", "theta_in", "omega_in"])
    sc, gc = c.setter(["tau_ref", "theta", "omega", "tau_meas"]), c.getter(["u"])
    n = int(round(T / H))
    rec = np.zeros((n + 1, 6))
    for k in range(n + 1):
        t = k * H
        y = gj()
        ref = step if t >= t0 - 1e-9 else 0.0
        sc([ref, 0.0, 0.0, y[0]])
        c.step(t, H)
        u = gc()[0]
        rec[k] = [t, ref, y[0], y[1], y[2], u]
        if k < n:
            sj([u, 0.0, 0.0])
            j.step(t, H)
    j.free(); c.free()
    return rec[:, 0], rec[:, 1:]


def maestro_force_step(models, out=None, Kf=2.25e-3, T=0.3, step=160.0):
    """Seed 000 Table 3: 160 N.m torque step of the CEA force loop, vane blocked (motion coupling, theta_in = omega_in = 0)."""
    t0 = 0.05
    t, rec = flow_force_loop(models, Kf, T, step, t0)
    fig = {"Kf": Kf, **force_step_figures(t, rec[:, 1], t0, step)}
    if out:
        write_csv(out / "3_maestro_force_step.csv", dict(time=t, tau_ref=rec[:, 0], tau_hyd=rec[:, 1], p_A=rec[:, 2], p_B=rec[:, 3], u=rec[:, 4]))
        plot(out / "3_maestro_force_step.png", [
            ("torque (N.m)", [(t, rec[:, 0], "tau_ref", "k--"), (t, rec[:, 1], "tau_hyd", "b-")], ""),
            ("valve command u", [(t, rec[:, 4], "", "r-")], "time (s)")],
            f"Maestro force loop, 160 N.m step, blocked vane: overshoot {fig['overshoot_pct']:.0f} %, "
            f"response (95 %) {fig['response_time_ms']:.1f} ms")
    return fig


# ------------------------------------------------------------------ 4. 3-link manipulator

ARM = dict(l=np.array([0.8, 0.7, 0.4]), m=np.array([25.0, 18.0, 8.0]), ma=np.array([22.0, 12.0]))
ARM_TORQUES = np.array([2156.0, 1056.0, 448.0])  # N.m, seed 001
PHI_TOOL = -0.6  # tool orientation q1+q2+q3 along the path (rad)


def tool_path(v=0.1):
    """Tool-point path (seed 001 Fig. 11): line, arc, line, corner, ramp, arc, line back. (t, x, y)."""
    pieces = []

    def line(p0, p1):
        L = float(np.hypot(*(np.subtract(p1, p0))))
        s = np.linspace(0, 1, max(2, int(L / (v * H))))
        pieces.append(np.outer(1 - s, p0) + np.outer(s, p1))

    def arc(c, r, a0, a1):
        L = abs(a1 - a0) * r
        a = np.linspace(a0, a1, max(2, int(L / (v * H))))
        pieces.append(np.column_stack([c[0] + r * np.cos(a), c[1] + r * np.sin(a)]))

    x0, y0 = 0.85, 0.0
    line((x0, y0), (x0 + 0.2, y0))                                   # straight line
    arc((x0 + 0.2, y0 + 0.15), 0.15, -math.pi / 2, 0.0)              # quarter circle up
    line((x0 + 0.35, y0 + 0.15), (x0 + 0.35, y0 + 0.35))             # line up, then a corner
    line((x0 + 0.35, y0 + 0.35), (x0 + 0.05, y0 + 0.45))             # ramp
    arc((x0 + 0.05, y0 + 0.3), 0.15, math.pi / 2, math.pi)           # quarter circle down
    line((x0 - 0.1, y0 + 0.3), (x0 - 0.1, y0 + 0.1))                 # line down, corner
    line((x0 - 0.1, y0 + 0.1), (x0, y0))                             # ramp back to the start
    xy = np.vstack([pieces[0]] + [p[1:] for p in pieces[1:]])
    hold = int(0.5 / H)
    xy = np.vstack([np.repeat(xy[:1], hold, 0), xy, np.repeat(xy[-1:], hold, 0)])
    return np.arange(len(xy)) * H, xy[:, 0], xy[:, 1]


def inverse_kinematics(x, y, phi=PHI_TOOL, l=ARM["l"]):
    wx, wy = x - l[2] * np.cos(phi), y - l[2] * np.sin(phi)
    c2 = (wx ** 2 + wy ** 2 - l[0] ** 2 - l[1] ** 2) / (2 * l[0] * l[1])
    q2 = np.arccos(np.clip(c2, -1, 1))  # elbow out: a shorter lever for joint 2
    q1 = np.arctan2(wy, wx) - np.arctan2(l[1] * np.sin(q2), l[0] + l[1] * np.cos(q2))
    return np.column_stack([q1, q2, phi - q1 - q2])


def manipulator_path(models, out=None, m_load=85.0, Kp=(8.0, 8.0, 8.0), Kv=(0.1, 0.1, 0.1), v=0.1):
    """Seed 001 Fig. 11-12: three WaterJoints (motion coupling) drive the Lagrange-Euler arm FMU along a tool path."""
    t_ref, x_ref, y_ref = tool_path(v)
    q_ref = inverse_kinematics(x_ref, y_ref)
    q_off = 0.5 * (q_ref.max(0) + q_ref.min(0))          # vane mid stroke at the middle of each joint's range
    th_ref = q_ref - q_off
    om_ref = np.gradient(th_ref, H, axis=0)
    p_s, p_t = IHA["p_S"], 1e5
    D = ARM_TORQUES / (p_s - p_t)                         # actuator.D for the seed's torques at 140 bar
    _, grav0, _ = arm_terms(q_ref[0], np.zeros(3), ARM["l"], ARM["m"], ARM["ma"], m_load, np.zeros(3))
    arm_start = {"m_load": m_load, "n_sub": 1, **{f"q_off{i + 1}": q_off[i] for i in range(3)}, **{f"theta{i + 1}_0": th_ref[0, i] for i in range(3)}}
    arm = models.instance("Arm3", "arm", arm_start)
    joints, ctrls = [], []
    for i in range(3):
        dp = grav0[i] / D[i]                              # start pressures that hold the arm still
        pm = (p_s + p_t) / 2
        start = dict(IHA, **{"actuator.D": D[i], "coupling": 1, "theta_0": th_ref[0, i], "explicit_start_pressures": True,
                             "p_A_0": pm + dp / 2, "p_B_0": pm - dp / 2})
        joints.append(models.instance("WaterJoint", f"joint{i + 1}", start, tolerance=1e-6))
        ctrls.append(models.instance("PositionController", f"ctrl{i + 1}", {"Kp": Kp[i], "Kv": Kv[i]}))
    g_arm = arm.getter([f"{n}{i}" for i in (1, 2, 3) for n in ("theta", "omega", "omega_mean")] + ["x_tool", "y_tool"])
    s_arm = arm.setter(["tau1", "tau2", "tau3"])
    g_j = [jt.getter(["tau_hyd", "p_A", "p_B"]) for jt in joints]
    s_j = [jt.setter(["u", "theta_in", "omega_in"]) for jt in joints]
    s_c = [c.setter(["theta_ref", "omega_ref", "theta", "omega"]) for c in ctrls]
    g_c = [c.getter(["u"]) for c in ctrls]
    n = len(t_ref) - 1
    rec = np.zeros((n + 1, 2 + 3 * 4))
    a = g_arm()
    for k in range(n + 1):
        t = k * H
        theta, omega = a[0:9:3], a[1:9:3]
        taus = [g()[0] for g in g_j]
        us = []
        for i in range(3):
            s_c[i]([th_ref[k, i], om_ref[k, i], theta[i], omega[i]])
            ctrls[i].step(t, H)
            us.append(g_c[i]()[0])
        rec[k] = [a[9], a[10], *theta, *omega, *taus, *us]
        if k == n:
            break
        s_arm(taus)
        arm.step(t, H)
        a = g_arm()
        for i in range(3):
            s_j[i]([us[i], theta[i], a[2 + 3 * i]])       # the step's mean speed from the arm
            joints[i].step(t, H)
    for comp in [arm, *joints, *ctrls]:
        comp.free()
    err = np.hypot(rec[:, 0] - x_ref, rec[:, 1] - y_ref)
    fig = {"m_load_kg": m_load, "tool_speed_m_s": v, "max_error_mm": float(err.max() * 1e3), "rms_error_mm": float(np.sqrt(np.mean(err ** 2)) * 1e3),
           "path_length_m": float(np.sum(np.hypot(np.diff(x_ref), np.diff(y_ref)))), "duration_s": float(t_ref[-1]),
           "max_torque_frac": [float(np.max(np.abs(rec[:, 8 + i])) / ARM_TORQUES[i]) for i in range(3)],
           "max_abs_u": [float(np.max(np.abs(rec[:, 11 + i]))) for i in range(3)]}
    if out:
        cols = dict(time=t_ref, x_ref=x_ref, y_ref=y_ref, x=rec[:, 0], y=rec[:, 1], error=err)
        for i in range(3):
            cols.update({f"theta{i + 1}_ref": th_ref[:, i], f"theta{i + 1}": rec[:, 2 + i], f"tau_hyd{i + 1}": rec[:, 8 + i], f"u{i + 1}": rec[:, 11 + i]})
        write_csv(out / "4_manipulator_path.csv", cols)
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        f, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        ax[0].plot(x_ref, y_ref, "k--", label="reference")
        ax[0].plot(rec[:, 0], rec[:, 1], "b-", lw=1, label=f"tool point, {m_load:.0f} kg")
        ax[0].set_aspect("equal"); ax[0].set_xlabel("x (m)"); ax[0].set_ylabel("y (m)"); ax[0].legend(fontsize=8); ax[0].grid(alpha=0.3)
        ax[0].set_title("Tool-point path (cf. seed 001 Fig. 11)", fontsize=9)
        ax[1].plot(t_ref, err * 1e3, "r-")
        ax[1].set_xlabel("time (s)"); ax[1].set_ylabel("position error (mm)"); ax[1].grid(alpha=0.3)
        ax[1].set_title(f"Position error (cf. Fig. 12): max {fig['max_error_mm']:.1f} mm, RMS {fig['rms_error_mm']:.1f} mm", fontsize=9)
        f.tight_layout(); f.savefig(out / "4_manipulator_path.png", dpi=110); plt.close(f)
    return fig


# ------------------------------------------------------------------ 5. Maestro endurance trajectory

def endurance_trajectory(T=65.0, mean_speed=0.21, max_speed=0.75):
    """A 65 s elbow trajectory of minimum-jerk moves and dwells, scaled to the seed's mean and max speed."""
    targets = [0.0, 1.0, 0.3, 1.2, -0.4, 0.6, 0.1, 1.1, -0.6, 0.4, -0.2, 0.8, 0.0]
    moves = np.abs(np.diff(targets))
    scale = mean_speed * T / moves.sum()                  # total path = mean speed x duration
    targets = np.array(targets) * scale
    moves = moves * scale
    dur = 1.875 * moves / max_speed                       # minimum-jerk peak speed = 1.875 dtheta / T
    dur[moves < moves.max()] *= 1.4                       # only the largest moves reach the max speed
    dwell = (T - dur.sum()) / len(moves)
    t = np.arange(0, T + H / 2, H)
    theta = np.full_like(t, targets[0])
    start = 0.0
    for i, d in enumerate(dur):
        start += dwell / 2
        s = np.clip((t - start) / d, 0, 1)
        theta += (targets[i + 1] - targets[i]) * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
        start += d + dwell / 2
    return t, theta


PAYLOADS = [(260.0, 0.0), (545.0, 25.0), (833.0, 50.0)]  # (max gravity torque N.m, payload kg), seed 000 §3.3


def maestro_endurance(models, out=None, Kp=20.0, Kv=0.1, Kff=1.0 / OMEGA_SAT):
    """Seed 000 §3.3, Fig. 10: the endurance trajectory at three payloads; the servovalve command (current) at each."""
    t, th_ref = endurance_trajectory()
    om_ref = np.gradient(th_ref, H)
    lever = (PAYLOADS[1][0] - PAYLOADS[0][0]) / (PAYLOADS[1][1] * 9.81)   # m, from the seed's torques
    figs, runs = {}, []
    for mx, kg in PAYLOADS:
        J = 10.0 + kg * lever ** 2
        j = models.instance("WaterJoint", f"endurance{int(mx)}", {"load.M_x": mx, "load.J": J}, tolerance=1e-6)
        c = models.instance("PositionController", f"ctrl{int(mx)}", {"Kp": Kp, "Kv": Kv, "Kff": Kff})
        gj, sj = j.getter(["theta", "omega", "tau_hyd"]), j.setter(["u"])
        sc, gc = c.setter(["theta_ref", "omega_ref", "theta", "omega"]), c.getter(["u"])
        n = len(t) - 1
        rec = np.zeros((n + 1, 4))
        for k in range(n + 1):
            y = gj()
            sc([th_ref[k], om_ref[k], y[0], y[1]])
            c.step(k * H, H)
            u = gc()[0]
            rec[k] = [y[0], y[1], y[2], u]
            if k < n:
                sj([u])
                j.step(k * H, H)
        j.free(); c.free()
        u = rec[:, 3]
        figs[f"{int(mx)}"] = {"payload_kg": kg, "J_kg_m2": J, "u_rms_pct": float(np.sqrt(np.mean(u ** 2)) * 100),
                              "u_max_pct": float(np.max(np.abs(u)) * 100), "u_mean_pct": float(np.mean(u) * 100),
                              "tau_hyd_max_Nm": float(np.max(np.abs(rec[:, 2]))),
                              "track_err_max_mrad": float(np.max(np.abs(rec[:, 0] - th_ref)) * 1e3)}
        runs.append((mx, rec))
    fig = {"mean_speed_rad_s": float(np.mean(np.abs(om_ref))), "max_speed_rad_s": float(np.max(np.abs(om_ref))),
           "duration_s": float(t[-1]), "payloads": figs}
    if out:
        cols = dict(time=t, theta_ref=th_ref, omega_ref=om_ref)
        for mx, rec in runs:
            cols.update({f"theta_{int(mx)}": rec[:, 0], f"tau_hyd_{int(mx)}": rec[:, 2], f"u_{int(mx)}": rec[:, 3]})
        write_csv(out / "5_maestro_endurance.csv", cols)
        styles = ["b-", "g-", "r-"]
        plot(out / "5_maestro_endurance.png", [
            ("angle (rad)", [(t, th_ref, "reference", "k-")], ""),
            ("servovalve command u\n(current / rated)", [(t, rec[:, 3], f"{int(mx)} N.m", s) for (mx, rec), s in zip(runs, styles)], ""),
            ("torque tau_hyd (N.m)", [(t, rec[:, 2], f"{int(mx)} N.m", s) for (mx, rec), s in zip(runs, styles)], "time (s)")],
            "Maestro endurance trajectory (65 s, mean 0.21 rad/s, max 0.75 rad/s) at three payloads (cf. seed 000 Fig. 10)")
    return fig


# ------------------------------------------------------------------ 6. Maestro force loop, pressure servovalve

I_RATED = 10.0  # mA, the pressure servovalve's rated current (210 bar at 10 mA, seed 000 §4.1): u = +-1 is +-I_RATED
PRESSURE_BLOCKED = {"coupling": 1, "valve_type": 1}  # the Maestro vane blocked (theta_in = omega_in = 0), pressure servovalve


def pressure_valve_run(models, name, t, law):
    """The blocked vane driven by current i = law(k, tau_hyd) over the steps t; columns tau_hyd, p_A, p_B, x_s, i."""
    j = models.instance("WaterJoint", name, PRESSURE_BLOCKED, tolerance=1e-6)
    gj, sj = j.getter(["tau_hyd", "p_A", "p_B", "x_s"]), j.setter(["i", "theta_in", "omega_in"])
    rec = np.zeros((len(t), 5))
    for k in range(len(t)):
        y = gj()
        i = law(k, y[0])
        rec[k] = [*y, i]
        if k < len(t) - 1:
            sj([i, 0.0, 0.0])
            j.step(t[k], H)
    j.free()
    return rec


def pressure_valve_gain(models, i_cal=1.0, T=0.1):
    """The static gain K (Pa/mA) of the pressure servovalve on the blocked Maestro vane, i_cal held until steady; and D.

    Measured on the joint rather than taken from docs/pressure-valve.md, because the
    cross-vane leakage loads the valve; i_cal is near the 160 N.m step's current (~1.2 mA),
    where the gain curve is still linear.
    """
    D = float(models.fmus["WaterJoint"].var("actuator.D").start)  # PRESSURE_BLOCKED keeps the default
    tau = pressure_valve_run(models, "calibration", np.arange(int(round(T / H)) + 1) * H, lambda k, tau: i_cal)[:, 0]
    assert abs(tau[-1] - tau[-11]) < 1e-3 * abs(tau[-1]), "calibration not settled: lengthen T"
    return float(tau[-1]) / (D * i_cal), D


def pressure_force_step(models, out=None, g=2.0, T=0.3, step=160.0):
    """Seed 000 §4's case for the pressure servovalve: scenario 3's 160 N.m step on the blocked vane with valve_type = 1.

    (a) Open loop, i = tau_ref/(D*K) with K calibrated on the FMU. (b) CeaHybridController in
    force mode: the same inverse gain as torque feed-forward (Kt) plus a proportional
    correction of static loop gain g (Kf = g*Kt), u scaled to mA by I_RATED; a P loop alone
    would leave 1/(1+g) of the step as error, the valve having no integrator. g = 2 is
    the lowest half-step gain reaching the flow loop's 6 ms (docs/scenarios.md). Scenario 3's
    flow-valve loop runs alongside for comparison.
    """
    K, D = pressure_valve_gain(models)
    Kt = 1.0 / (D * K * I_RATED)
    t0 = 0.05
    t = np.arange(int(round(T / H)) + 1) * H
    ref = np.where(t >= t0 - 1e-9, step, 0.0)
    c = models.instance("CeaHybridController", "pv_force", {"mode": 0, "Kt": Kt, "Kf": g * Kt})
    sc, gc = c.setter(["tau_ref", "theta", "omega", "tau_meas"]), c.getter(["u"])

    def closed(k, tau):
        sc([ref[k], 0.0, 0.0, tau])
        c.step(t[k], H)
        return I_RATED * gc()[0]

    runs = {"open_loop": pressure_valve_run(models, "pv_open", t, lambda k, tau: ref[k] / (D * K)),
            "closed_loop": pressure_valve_run(models, "pv_closed", t, closed)}
    c.free()
    t_flow, flow = flow_force_loop(models, T=T, step=step, t0=t0)
    fig = {"K_bar_per_mA": K / 1e5, "D_m3_rad": D, "g": g, "Kt_per_Nm": Kt,
           **{n: dict(force_step_figures(t, r[:, 0], t0, step), i_max_mA=float(np.max(np.abs(r[:, 4])))) for n, r in runs.items()},
           "flow_valve": force_step_figures(t_flow, flow[:, 1], t0, step)}
    if out:
        o, cl = runs["open_loop"], runs["closed_loop"]
        write_csv(out / "6_pressure_force_step.csv", dict(
            time=t, tau_ref=ref, tau_open=o[:, 0], i_open=o[:, 4], p_A_open=o[:, 1], p_B_open=o[:, 2],
            tau_closed=cl[:, 0], i_closed=cl[:, 4], p_A_closed=cl[:, 1], p_B_closed=cl[:, 2], x_s_closed=cl[:, 3], tau_flow_valve=flow[:, 1]))
        a, b, f = fig["open_loop"], fig["closed_loop"], fig["flow_valve"]
        plot(out / "6_pressure_force_step.png", [
            ("torque (N.m)", [(t, ref, "tau_ref", "k--"),
                              (t, flow[:, 1], f"flow valve, force loop (scenario 3): overshoot {f['overshoot_pct']:.0f} %", "c-"),
                              (t, o[:, 0], f"pressure valve, open loop: overshoot {a['overshoot_pct']:.1f} %", "b-"),
                              (t, cl[:, 0], f"pressure valve, feed-forward + P (g = {g:g}): overshoot {b['overshoot_pct']:.1f} %", "r-")], ""),
            ("current i (mA)", [(t, o[:, 4], "open loop", "b-"), (t, cl[:, 4], "feed-forward + P", "r-")], "time (s)")],
            f"Maestro 160 N.m step, blocked vane, pressure servovalve (K = {K / 1e5:.2f} bar/mA)\nresponse (95 %): "
            f"open loop {a['response_time_ms']:.0f} ms, feed-forward + P {b['response_time_ms']:.0f} ms; flow valve {f['response_time_ms']:.0f} ms")
    return fig


SCENARIOS = {1: maestro_position_step, 2: iha_valve_step, 3: maestro_force_step, 4: manipulator_path, 5: maestro_endurance, 6: pressure_force_step}


def figures_markdown(figs):
    f = figs
    rows = ["| # | scenario | seed | seed figure | ours (measured) | plot |", "|---|---|---|---|---|---|"]
    if 1 in f:
        a = f[1]
        rows.append(f"| 1 | Maestro position loop, 2 rad step | 000 §3.2 | time response ~1 s, overshoot ~3 % | "
                    f"t95 {a['t95_s']:.2f} s, rise (10-90 %) {a['rise_10_90_s']:.2f} s, overshoot {a['overshoot_pct']:.2f} %, "
                    f"ss error {a['ss_error'] * 1e3:.2f} mrad | [png](1_maestro_position_step.png) |")
    if 2 in f:
        a = f[2]
        rows.append(f"| 2 | IHA open-loop valve step (open 1 s) | 001 Fig. 7-8 | simulation fits the measured position and velocity while the valve is open; less damping at closing (no numbers in the text) | "
                    f"plateau {a['plateau_speed_rad_s']:.2f} rad/s, t63 {a['t63_speed_s'] * 1e3:.0f} ms, stroke {a['stroke_rad']:.2f} rad, "
                    f"stops {a['stop_time_s'] * 1e3:.0f} ms after closing, peak {a['peak_pressure_bar']:.0f} bar | [png](2_iha_valve_step.png) |")
    if 3 in f:
        a = f[3]
        rows.append(f"| 3 | Maestro force loop, 160 N.m step | 000 Table 3 | water: overshoot 48 %, time response 6 ms (oil: 82 %, 175 ms) | "
                    f"overshoot {a['overshoot_pct']:.0f} %, response (95 %) {a['response_time_ms']:.1f} ms, rise {a['rise_10_90_ms']:.1f} ms (Kf = {a['Kf']:g}/N.m, blocked vane) | [png](3_maestro_force_step.png) |")
    if 4 in f:
        a = f[4]
        rows.append(f"| 4 | 3-link manipulator, tool path (arcs, lines, corner, ramp) | 001 Fig. 11-12 | \"acceptable accuracy\" at slow speed, error ~ proportional to load (no numbers in the text) | "
                    f"{a['m_load_kg']:.0f} kg at {a['tool_speed_m_s']:.2f} m/s: max {a['max_error_mm']:.1f} mm, RMS {a['rms_error_mm']:.1f} mm | [png](4_manipulator_path.png) |")
    if 5 in f:
        p = f[5]["payloads"]
        cells = ", ".join(f"{k} N.m: RMS {v['u_rms_pct']:.1f} %, max {v['u_max_pct']:.0f} %" for k, v in p.items())
        rows.append(f"| 5 | Maestro endurance trajectory, 3 payloads | 000 §3.3 Fig. 10 | current differs between payloads (no inertia compensation); values only plotted | "
                    f"valve command (current/rated) {cells} | [png](5_maestro_endurance.png) |")
    if 6 in f:
        a = f[6]
        cell = lambda r: (f"overshoot {r['overshoot_pct']:.1f} %, response (95 %) {r['response_time_ms']:.0f} ms, "
                          f"steady error {r['ss_error_Nm']:.2f} N.m")
        rows.append(f"| 6 | Maestro force step, 160 N.m, blocked vane, pressure servovalve (valve_type = 1) | 000 §4 | none measured: §4 motivates "
                    f"the pressure valve for force loops (\"better stability\") | K = {a['K_bar_per_mA']:.2f} bar/mA (calibrated); "
                    f"open loop: {cell(a['open_loop'])}; feed-forward + P (g = {a['g']:g}): {cell(a['closed_loop'])}; "
                    f"flow valve (scenario 3): {cell(a['flow_valve'])} | [png](6_pressure_force_step.png) |")
    return "\n".join(rows) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(master.ROOT / "out" / "scenarios"))
    ap.add_argument("--only", type=int, nargs="*", default=None)
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    models = Models(out / "fmus")
    figs = {}
    try:
        for k, fn in SCENARIOS.items():
            if args.only and k not in args.only:
                continue
            figs[k] = fn(models, out)
            print(f"scenario {k} ({fn.__name__}): {json.dumps(figs[k])}", flush=True)
    finally:
        models.close()
    (out / "figures.json").write_text(json.dumps(figs, indent=2))
    (out / "figures.md").write_text("# Seed scenarios: measured figures\n\n" + figures_markdown(figs))
    print(f"wrote {out}/figures.md")


if __name__ == "__main__":
    main()
