"""Conrad & Roli's 3-link manipulator (seed 001) as a Lagrange-Euler model,

    T = D(q) q'' + h(q, q') + c(q) + b(q'),

a planar serial arm in a vertical plane: links of lengths l1..l3 with their mass at
mid-link (slender rods), the actuators of joints 2 and 3 as point masses at those
joints, and the load as a point mass at the tool point. T are the joints' hydraulic
torques (inputs tau1..tau3, from three WaterJoint FMUs in motion coupling), b viscous
joint friction. Integrated with RK4 (n_sub sub-steps per communication step, the
torques held). Joint angle q_i = theta_i + q_off_i, where theta_i is the vane angle
(0 at mid stroke) exchanged with WaterJoint. Outputs the angles and speeds at the end
of the step and the step's mean speed (theta_end - theta_start)/h, which is what a
motion-coupled WaterJoint should be given for the step just taken.
"""
import math

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

G = 9.81


def arm_terms(q, qd, l, m, ma, m_load, b):
    """D(q), h(q, q'), c(q), b(q') of the planar 3R arm."""
    phi = np.cumsum(q)
    c, s = np.cos(phi), np.sin(phi)

    def point(j, r):
        """Position Jacobian (2x3) and height of a point at distance r along link j."""
        jac = np.zeros((2, 3))
        y = 0.0
        for i in range(j + 1):
            li = l[i] if i < j else r
            y += li * s[i]
            # d p / d phi_i, and phi_i depends on q_k for k <= i
            jac[0, : i + 1] += -li * s[i]
            jac[1, : i + 1] += li * c[i]
        return jac, y

    D = np.zeros((3, 3))
    grav = np.zeros(3)
    masses = [(j, l[j] / 2.0, m[j]) for j in range(3)] + [(1, 0.0, ma[0]), (2, 0.0, ma[1]), (2, l[2], m_load)]
    for j, r, mass in masses:
        if mass == 0.0:
            continue
        jac, _ = point(j, r)
        D += mass * jac.T @ jac
        grav += mass * G * jac[1]
    for j in range(3):
        jw = np.array([1.0 if k <= j else 0.0 for k in range(3)])
        D += m[j] * l[j] ** 2 / 12.0 * np.outer(jw, jw)
    return D, grav, b * qd


def arm_mass_matrix(q, l, m, ma, m_load):
    return arm_terms(q, np.zeros(3), l, m, ma, m_load, np.zeros(3))[0]


def arm_accel(q, qd, tau, l, m, ma, m_load, b):
    D, grav, fric = arm_terms(q, qd, l, m, ma, m_load, b)
    # h = D' q' - 1/2 [q'^T dD/dq_k q'], D' = sum_k dD/dq_k q'_k (central differences)
    eps = 1e-6
    dD = []
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = eps
        dD.append((arm_mass_matrix(q + dq, l, m, ma, m_load) - arm_mass_matrix(q - dq, l, m, ma, m_load)) / (2 * eps))
    Ddot = sum(dD[k] * qd[k] for k in range(3))
    h = Ddot @ qd - 0.5 * np.array([qd @ dD[k] @ qd for k in range(3)])
    return np.linalg.solve(D, tau - h - grav - fric)


def tool_point(q, l):
    phi = np.cumsum(q)
    return float(np.sum(l * np.cos(phi))), float(np.sum(l * np.sin(phi)))


class Arm3(Fmi2Slave):
    author = "WaterJoint python_checks"
    description = "3-link water-hydraulic manipulator mechanics, Lagrange-Euler (seed 001): T = D q'' + h + c + b"

    PARAMS = [("l1", 0.8, "Link 1 length (m)"), ("l2", 0.7, "Link 2 length (m)"), ("l3", 0.4, "Link 3 length (m)"),
              ("m1", 25.0, "Link 1 mass (kg)"), ("m2", 18.0, "Link 2 mass (kg)"), ("m3", 8.0, "Link 3 mass (kg)"),
              ("ma2", 22.0, "Actuator 2 mass at joint 2 (kg)"), ("ma3", 12.0, "Actuator 3 mass at joint 3 (kg)"),
              ("m_load", 85.0, "Load at the tool point (kg)"),
              ("b1", 300.0, "Viscous friction, joint 1 (N.m.s/rad)"), ("b2", 150.0, "Viscous friction, joint 2 (N.m.s/rad)"),
              ("b3", 60.0, "Viscous friction, joint 3 (N.m.s/rad)"),
              ("q_off1", 0.0, "Joint 1 angle at vane mid stroke (rad)"), ("q_off2", 0.0, "Joint 2 angle at vane mid stroke (rad)"),
              ("q_off3", 0.0, "Joint 3 angle at vane mid stroke (rad)"),
              ("theta1_0", 0.0, "Initial vane angle 1 (rad)"), ("theta2_0", 0.0, "Initial vane angle 2 (rad)"),
              ("theta3_0", 0.0, "Initial vane angle 3 (rad)"), ("n_sub", 2.0, "RK4 sub-steps per communication step")]

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, value, d in self.PARAMS:
            setattr(self, name, value)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description=d))
        for i in (1, 2, 3):
            setattr(self, f"tau{i}", 0.0)
            self.register_variable(Real(f"tau{i}", causality=Fmi2Causality.input, description=f"Hydraulic torque of joint {i} (N.m)"))
        outs = []
        for i in (1, 2, 3):
            outs += [(f"theta{i}", f"Vane angle {i} (rad)"), (f"omega{i}", f"Joint speed {i} at the end of the step (rad/s)"),
                     (f"omega_mean{i}", f"Joint {i}: mean speed over the last step (rad/s)")]
        outs += [("x_tool", "Tool point x (m)"), ("y_tool", "Tool point y (m)")]
        for name, d in outs:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output, description=d))
        self._q = None
        self._qd = np.zeros(3)

    def _geometry(self):
        return (np.array([self.l1, self.l2, self.l3]), np.array([self.m1, self.m2, self.m3]),
                np.array([self.ma2, self.ma3]), float(self.m_load), np.array([self.b1, self.b2, self.b3]),
                np.array([self.q_off1, self.q_off2, self.q_off3]))

    def _publish(self, mean=None):
        l, *_, q_off = self._geometry()
        theta = self._q - q_off
        for i in range(3):
            setattr(self, f"theta{i + 1}", float(theta[i]))
            setattr(self, f"omega{i + 1}", float(self._qd[i]))
            setattr(self, f"omega_mean{i + 1}", float(self._qd[i] if mean is None else mean[i]))
        self.x_tool, self.y_tool = tool_point(self._q, l)

    def exit_initialization_mode(self):
        *_, q_off = self._geometry()
        self._q = np.array([self.theta1_0, self.theta2_0, self.theta3_0]) + q_off
        self._qd = np.zeros(3)
        self._publish()

    def do_step(self, current_time, step_size):
        l, m, ma, m_load, b, _ = self._geometry()
        tau = np.array([self.tau1, self.tau2, self.tau3])
        n = max(1, int(round(self.n_sub)))
        dt = step_size / n
        q, qd = self._q.copy(), self._qd.copy()
        q_start = q.copy()
        f = lambda q, qd: arm_accel(q, qd, tau, l, m, ma, m_load, b)
        for _ in range(n):
            a1 = f(q, qd)
            a2 = f(q + 0.5 * dt * qd, qd + 0.5 * dt * a1)
            a3 = f(q + 0.5 * dt * (qd + 0.5 * dt * a1), qd + 0.5 * dt * a2)
            a4 = f(q + dt * (qd + 0.5 * dt * a2), qd + dt * a3)
            q = q + dt * qd + dt * dt / 6.0 * (a1 + a2 + a3)
            qd = qd + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
        self._q, self._qd = q, qd
        self._publish((q - q_start) / step_size)
        return True
