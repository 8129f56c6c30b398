"""One rigid arm link on a joint, J*theta'' = T - M_x*sin(theta) - b*theta', the
coupling partner of one WaterJoint in either coupling (docs/coupling.md):

- mode 0, the arm integrates (partner of WaterJoint's motion coupling): input the
  hydraulic torque tau (held over the step), RK4 with n_sub sub-steps; outputs the
  angle and speed at the end of the step and the step's mean speed.
- mode 1, the arm as a reaction torque (partner of WaterJoint's torque coupling,
  the link's inertia NOT lumped into load.J): inputs the joint's theta and omega,
  output tau_reaction = -(J*alpha + M_x*sin(theta) + b*omega), with alpha the
  backward difference of omega over the last step. This is the explicit inertial
  (added-mass) coupling that docs/coupling.md warns against.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


class Link(Fmi2Slave):
    author = "WaterJoint python_checks"
    description = "One rigid arm link, J theta'' = T - M_x sin(theta) - b theta'; integrating or reaction-torque partner of WaterJoint"

    PARAMS = [("J", 10.0, "Link inertia about the joint (kg.m2)"), ("M_x", 260.0, "Gravity torque amplitude (N.m)"),
              ("b", 60.1, "Viscous friction (N.m.s/rad)"), ("theta_0", 0.0, "Initial angle (rad)"),
              ("n_sub", 4.0, "RK4 sub-steps per communication step (mode 0)")]

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, value, d in self.PARAMS:
            setattr(self, name, value)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed, description=d))
        self.mode = 0
        self.register_variable(Integer("mode", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                       description="0 = integrate the torque tau, 1 = give the reaction torque of the motion theta, omega"))
        for name, d in [("tau", "Joint torque (N.m), mode 0"), ("theta_j", "Joint angle (rad), mode 1"), ("omega_j", "Joint speed (rad/s), mode 1")]:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.input, description=d))
        for name, d in [("theta", "Angle at the end of the step (rad)"), ("omega", "Speed at the end of the step (rad/s)"),
                        ("omega_mean", "Mean speed over the last step (rad/s)"), ("tau_reaction", "Reaction torque on the joint (N.m), mode 1")]:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output, description=d))
        self._omega_prev = None

    def exit_initialization_mode(self):
        self.theta = self.theta_0

    def _accel(self, th, om):
        return (self.tau - self.M_x * math.sin(th) - self.b * om) / self.J

    def do_step(self, current_time, step_size):
        if self.mode == 1:
            alpha = 0.0 if self._omega_prev is None else (self.omega_j - self._omega_prev) / step_size
            self._omega_prev = self.omega_j
            self.tau_reaction = -(self.J * alpha + self.M_x * math.sin(self.theta_j) + self.b * self.omega_j)
            return True
        n = max(1, int(round(self.n_sub)))
        dt = step_size / n
        th, om = self.theta, self.omega
        start = th
        for _ in range(n):
            a1 = self._accel(th, om)
            a2 = self._accel(th + 0.5 * dt * om, om + 0.5 * dt * a1)
            a3 = self._accel(th + 0.5 * dt * (om + 0.5 * dt * a1), om + 0.5 * dt * a2)
            a4 = self._accel(th + dt * (om + 0.5 * dt * a2), om + dt * a3)
            th = th + dt * om + dt * dt / 6.0 * (a1 + a2 + a3)
            om = om + dt / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4)
        self.theta, self.omega, self.omega_mean = th, om, (th - start) / step_size
        return True
