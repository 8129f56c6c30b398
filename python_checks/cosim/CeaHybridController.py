"""CEA LIST's hybrid force-position joint controller (seed 000, sections 2.4 and 3.2).

An outer loop makes a torque demand: in position mode (mode = 1) a PD law on the
angle, in force mode (mode = 0) the operator's torque tau_ref. The identified torque
model of the joint (seed 000, eq. 1) is compensated on top of it,

    tau_cmd = demand + Cv*omega + Cs*tanh(omega/omega_reg) + Mx*sin(theta) + My*cos(theta) + offset + J_ff*alpha_ref,

(J_ff = 0: no inertia compensation, as on the CEA rig), and an inner force loop on
the measured torque (the chamber pressure difference times D) gives the valve command,
with the rated-flow compensation (the flow the motion needs) as feed-forward:

    u = clamp(Kt*tau_cmd + Kf*(tau_cmd - tau_meas) + Kq*omega_ff, -1, 1)

omega_ff is omega_ref in position mode and the measured omega in force mode. Kt is the
torque feed-forward of a pressure servovalve (seed 000 §4: its current sets the pressure
difference, so the demand maps straight onto a command, 1/(D*K*i_rated)); a flow
servovalve (Kt = 0) has to integrate the error into pressure through the force loop. A sampled
controller: inputs are read at the start of each doStep and the command is held over it.
"""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


class CeaHybridController(Fmi2Slave):
    author = "WaterJoint python_checks"
    description = "CEA hybrid force-position control with friction and gravity compensation (seed 000)"

    INPUTS = [("theta_ref", "Reference angle (rad)"), ("omega_ref", "Reference speed (rad/s)"),
              ("alpha_ref", "Reference acceleration (rad/s2)"), ("tau_ref", "Torque demand in force mode (N.m)"),
              ("theta", "Measured angle (rad)"), ("omega", "Measured speed (rad/s)"),
              ("tau_meas", "Measured joint torque D*(p_A - p_B) (N.m)")]
    PARAMS = [("Kp_pos", 2.0e4, "Position loop stiffness (N.m/rad)"), ("Kd_pos", 2.0e3, "Position loop damping (N.m.s/rad)"),
              ("Kf", 2.0e-3, "Force loop gain (1/N.m)"),
              ("Kt", 0.0, "Torque feed-forward (1/N.m); 1/(D*K*i_rated) for a pressure servovalve, 0 for a flow servovalve"), ("Kq", 0.42, "Rated-flow compensation (s/rad)"),
              ("Cv", 60.1, "Viscous friction compensation (N.m.s/rad)"), ("Cs", 17.3, "Dry friction compensation (N.m)"),
              ("omega_reg", 2e-3, "Regularisation of sign(omega) (rad/s)"), ("Mx", 260.0, "Gravity compensation, sin term (N.m)"),
              ("My", 0.0, "Gravity compensation, cos term (N.m)"), ("offset", 0.0, "Torque offset compensation (N.m)"),
              ("J_ff", 0.0, "Inertia compensation (kg.m2); 0 as on the CEA rig")]

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        for name, d in self.INPUTS:
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.input, description=d))
        for name, value, d in self.PARAMS:
            setattr(self, name, value)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable, description=d))
        self.mode = 1
        self.register_variable(Integer("mode", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable,
                                       description="1 = position loop, 0 = force loop"))
        self.u = 0.0
        self.tau_cmd = 0.0
        self.register_variable(Real("u", causality=Fmi2Causality.output, description="Valve command"))
        self.register_variable(Real("tau_cmd", causality=Fmi2Causality.output, description="Torque demand with compensation (N.m)"))

    def do_step(self, current_time, step_size):
        if self.mode == 1:
            demand = self.Kp_pos * (self.theta_ref - self.theta) + self.Kd_pos * (self.omega_ref - self.omega)
            omega_ff = self.omega_ref
        else:
            demand = self.tau_ref
            omega_ff = self.omega
        comp = (self.Cv * self.omega + self.Cs * math.tanh(self.omega / self.omega_reg)
                + self.Mx * math.sin(self.theta) + self.My * math.cos(self.theta) + self.offset + self.J_ff * self.alpha_ref)
        self.tau_cmd = demand + comp
        u = self.Kt * self.tau_cmd + self.Kf * (self.tau_cmd - self.tau_meas) + self.Kq * omega_ff
        self.u = max(-1.0, min(1.0, u))
        return True
