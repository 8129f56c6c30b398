"""Position feedback with internal velocity feedback (Conrad & Roli, seed 001), and
optional integral action on the position error:

    e = theta_ref - theta
    u = clamp(Kp*e - Kv*omega + Kff*omega_ref + Ki*integral(e), -u_max, u_max)

The integral removes the droop of the P loop under load (a flow valve must supply the
leakage flow the load pressure drives, seed 001: "the position error is approximately
proportional to the external load"). It only integrates while the command is not
saturated (conditional integration): a large step that runs at the valve's speed limit
does not wind it up.

A sampled controller: each doStep reads the inputs at its start and holds the
command over the step (the command is the output after the step). Built into an
FMU with `pythonfmu build -f PositionController.py`.
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class PositionController(Fmi2Slave):
    author = "WaterJoint python_checks"
    description = "Position feedback with internal velocity feedback (seed 001), normalised valve command out"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.theta_ref = 0.0
        self.omega_ref = 0.0
        self.theta = 0.0
        self.omega = 0.0
        self.Kp = 2.0
        self.Kv = 0.05
        self.Kff = 0.0
        self.Ki = 0.0
        self.u_max = 1.0
        self.u = 0.0
        self.integral = 0.0
        for name, d in [("theta_ref", "Reference angle (rad)"), ("omega_ref", "Reference speed (rad/s), feed-forward only"),
                        ("theta", "Measured angle (rad)"), ("omega", "Measured speed (rad/s)")]:
            self.register_variable(Real(name, causality=Fmi2Causality.input, description=d))
        for name, d in [("Kp", "Position gain (1/rad)"), ("Kv", "Velocity feedback gain (s/rad)"),
                        ("Kff", "Velocity feed-forward gain (s/rad)"),
                        ("Ki", "Integral gain on the position error (1/(rad.s))"), ("u_max", "Command saturation")]:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable, description=d))
        self.register_variable(Real("u", causality=Fmi2Causality.output, description="Valve command, held over the next step"))

    def do_step(self, current_time, step_size):
        e = self.theta_ref - self.theta
        u = self.Kp * e - self.Kv * self.omega + self.Kff * self.omega_ref + self.Ki * self.integral
        self.u = max(-self.u_max, min(self.u_max, u))
        if self.u == u:
            self.integral += e * step_size
        return True
