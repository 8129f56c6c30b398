"""The coupling that motivates Model Exchange (docs/coupling.md): one Maestro joint and a
rigid link of 5 and 20 times load.J on its shaft, exchanged through the reaction torque
tau_ext = -J_link omega', integrated as one system by scipy's BDF over fmpy's FMU2Model
with the Jacobian from the FMU's directional derivatives. In co-simulation this loop is an
explicit added-mass coupling that diverges; as one ME system it is stable and equals the
Co-Simulation run with the link's inertia lumped into load.J."""
from ctypes import POINTER, c_double

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi2 import FMU2Model
from scipy.integrate import solve_ivp

from fmu_helpers import Fmu, require_fmu

STOP = 0.5
COMMAND = {"u": 0.3}
RTOL = 1e-8


class Joint:
    """WaterJoint.fmu as Model Exchange in Continuous-Time Mode, with the link's reaction
    torque solved at every evaluation: omega' is affine in tau_ext (slope 1/J), so
    tau_ext = -J_link a / (1 + J_link s) with a = omega' at tau_ext = 0."""

    def __init__(self, fmu, j_link):
        md = fmu.md
        self.m = FMU2Model(guid=md.guid, unzipDirectory=str(fmu.dir), modelIdentifier=md.modelExchange.modelIdentifier, instanceName="master")
        self.m.instantiate()
        self.m.setupExperiment(startTime=0.0)
        fmu.set_values(self.m, COMMAND)
        self.m.enterInitializationMode()
        self.m.exitInitializationMode()
        self.m.newDiscreteStates()
        self.m.enterContinuousTimeMode()
        self.nx = md.numberOfContinuousStates
        self.der = [d.variable.valueReference for d in md.derivatives]
        self.states = [d.variable.derivative.valueReference for d in md.derivatives]
        names = [d.variable.derivative.name for d in md.derivatives]
        self.omega = names.index("state.omega")
        self.theta = names.index("state.theta")
        self.tau = fmu.vr("tau_ext")
        self.j_link = j_link
        # d(omega')/d(tau_ext) = 1/J, a constant of the parameters
        (self.slope,) = self.m.getDirectionalDerivative([self.der[self.omega]], [self.tau], [1.0])
        self.x0 = self.array(self.m.getContinuousStates)
        self.nominals = self.array(self.m.getNominalsOfContinuousStates)
        self.evaluations = 0

    def array(self, getter):
        out = np.zeros(self.nx)
        getter(out.ctypes.data_as(POINTER(c_double)), self.nx)
        return out

    def at(self, t, x):
        self.m.setTime(t)
        x = np.ascontiguousarray(x, dtype=np.float64)
        self.m.setContinuousStates(x.ctypes.data_as(POINTER(c_double)), self.nx)
        self.m.setReal([self.tau], [0.0])
        free = self.array(self.m.getDerivatives)[self.omega]
        tau = -self.j_link * free / (1.0 + self.j_link * self.slope)
        self.m.setReal([self.tau], [tau])
        return tau

    def rhs(self, t, x):
        self.evaluations += 1
        self.at(t, x)
        return self.array(self.m.getDerivatives)

    def jacobian(self, t, x):
        """d f/dx at the solved torque, plus d f/dtau_ext times d tau_ext/dx."""
        self.at(t, x)
        fx = np.column_stack([self.m.getDirectionalDerivative(self.der, [vr], [1.0]) for vr in self.states])
        f_tau = np.array(self.m.getDirectionalDerivative(self.der, [self.tau], [1.0]))
        dtau = -self.j_link / (1.0 + self.j_link * self.slope) * fx[self.omega]
        return fx + np.outer(f_tau, dtau)

    def close(self):
        self.m.terminate()
        self.m.freeInstance()


@pytest.fixture(scope="module")
def fmu():
    f = Fmu(require_fmu())
    yield f
    f.close()


@pytest.mark.parametrize("ratio", [5.0, 20.0])
def test_rigid_link_as_one_me_system_equals_the_lumped_inertia(fmu, ratio):
    j = float(fmu.var("load.J").start)
    joint = Joint(fmu, ratio * j)
    try:
        grid = np.arange(0.0, STOP + 1e-9, 1e-3)
        sol = solve_ivp(joint.rhs, (0.0, STOP), joint.x0, method="BDF", t_eval=grid, rtol=RTOL, atol=RTOL * joint.nominals, jac=joint.jacobian)
        assert sol.success, sol.message
        theta = sol.y[joint.theta]
    finally:
        joint.close()
    lumped = simulate_fmu(str(fmu.path), stop_time=STOP, output_interval=1e-3, step_size=1e-3, relative_tolerance=RTOL,
                          start_values={**COMMAND, "load.J": (1.0 + ratio) * j}, output=["theta"])
    error = float(np.max(np.abs(theta - np.interp(grid, lumped["time"], lumped["theta"]))))
    print(f"\nlink {ratio:g} x load.J as one ME system (BDF, {sol.nfev} evaluations, {sol.njev} Jacobians): "
          f"theta {theta[-1]:.6f} rad at {STOP} s, max |theta - lumped CS| {error:.2e} rad")
    assert np.all(np.isfinite(sol.y))
    assert error <= 1e-4
