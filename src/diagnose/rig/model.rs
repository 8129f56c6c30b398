//! The rig bench's one door to the joint model: parameter fields, state indices, the joint
//! being simulated and the model's right-hand side. Everything else in the rig bench goes
//! through these functions (and the candidate effects' `apply`), so a change of the model
//! layer is met here.

use crate::joints::flow_rotary::{FlowJoint, FlowJointParams as Params, FlowRotary};
use crate::joints::rotary::{RotaryInitial, RotaryInputs, Supply};
use crate::joints::Assembly;
use crate::physics::chamber;
use crate::physics::flow_valve::metered_flows;

/// Names of the nuisance parameters: load inertia J and bulk modulus beta.
pub const NUISANCE: &[&str] = &["J", "beta"];

pub fn nuisance(p: &Params) -> [f64; 2] {
    [p.load.j, p.fluid.beta]
}

pub fn set_nuisance(p: &mut Params, values: &[f64]) {
    p.load.j = values[0];
    p.fluid.beta = values[1];
}

/// Index into the state vector of a measured signal.
pub fn state_index(signal: &str) -> usize {
    match signal {
        "theta" => FlowRotary::THETA,
        "omega" => FlowRotary::OMEGA,
        "p_A" => FlowRotary::P_A,
        "p_B" => FlowRotary::P_B,
        other => unreachable!("no state for signal {other}"),
    }
}

/// The spool's dynamics: natural frequency [Hz], damping ratio and null bias of the command.
pub fn spool_dynamics(p: &Params) -> [f64; 3] {
    [p.valve.f_n, p.valve.zeta, p.valve.u_0]
}

/// The joint simulated from a given state, with the recorded command held between samples.
pub struct Simulation(FlowJoint);

impl Simulation {
    /// From spool position and velocity `spool` and `[theta, omega, p_A, p_B]`.
    pub fn from_state(params: &Params, supply: Supply, spool: [f64; 2], local: &[f64], rtol: f64, t0: f64) -> Option<Simulation> {
        let init = RotaryInitial { x_v: spool[0], p_a: Some(local[2]), p_b: Some(local[3]), theta: local[0], omega: local[1] };
        let mut joint = FlowJoint::new(params.clone(), RotaryInputs::new(0.0, 0.0, supply), &init, rtol, t0).ok()?;
        joint.state.y[FlowRotary::V_V] = spool[1];
        Some(Simulation(joint))
    }

    /// At rest at `theta`, the spool centred and the chambers balanced.
    pub fn at_rest(params: Params, supply: Supply, theta: f64, rtol: f64) -> Result<Simulation, String> {
        let init = RotaryInitial { theta, ..Default::default() };
        FlowJoint::new(params, RotaryInputs::new(0.0, 0.0, supply), &init, rtol, 0.0).map(Simulation).map_err(|e| e.to_string())
    }

    pub fn advance_to(&mut self, t: f64) -> Result<(), String> {
        self.0.advance_to(t).map_err(|e| e.to_string())
    }

    /// The signal `index` (from `state_index`) of the current state.
    pub fn signal(&self, index: usize) -> f64 {
        self.0.state.y[index]
    }

    pub fn hold(&mut self, u: f64, tau_ext: f64) {
        self.0.inputs.u = u;
        self.0.inputs.tau_ext = tau_ext;
    }

    /// Flow the valve would draw from its P port at pressure `p_s` in the current state [m3/s].
    pub fn supply_flow(&self, p_s: f64) -> f64 {
        let y = &self.0.state.y;
        let f = metered_flows(&self.0.params.valve, y[FlowRotary::X_V], p_s, self.0.inputs.p_t, y[FlowRotary::P_A], y[FlowRotary::P_B]);
        f.q_pa + f.q_pb
    }

    /// Holds the pressure at the valve's P port (a generated rig's supply line).
    pub fn set_supply_pressure(&mut self, p_s: f64) {
        self.0.inputs.p_s = p_s;
    }
}

/// Right-hand side of the mechanics and both chambers, (omega', p_A', p_B'), at measured
/// (smoothed) `[theta, omega, p_A, p_B]` and the simulated spool.
pub fn rates(p: &Params, supply: Supply, u: f64, tau_ext: f64, spool: [f64; 2], measured: [f64; 4]) -> [f64; 3] {
    let inputs = RotaryInputs::new(u, tau_ext, supply);
    let [theta, omega, p_a, p_b] = measured;
    let f = FlowRotary::rhs(p, &inputs, &[spool[0], spool[1], p_a, p_b, theta, omega]);
    [f[FlowRotary::OMEGA], f[FlowRotary::P_A], f[FlowRotary::P_B]]
}

/// What the equation residuals use besides the rates: J (torque balance), the vapour
/// pressure (cavitation floor) and the friction's regularising speed (hint features).
pub struct Scales {
    pub j: f64,
    pub p_vap: f64,
    pub omega_reg: f64,
}

pub fn scales(p: &Params) -> Scales {
    Scales { j: p.load.j, p_vap: p.fluid.p_vap, omega_reg: p.friction.omega_reg }
}

/// Continuity of chambers A and B as residuals [m3/s] from measured pressures and their
/// rates at `theta`, against the model's rates: `chamber::flow_residual`.
pub fn continuity_residuals(p: &Params, theta: f64, pressures: [f64; 2], measured_rates: [f64; 2], model_rates: [f64; 2]) -> [f64; 2] {
    let (v_a, v_b) = p.actuator.volumes(theta);
    [
        chamber::flow_residual(&p.fluid, pressures[0], v_a, measured_rates[0], model_rates[0]),
        chamber::flow_residual(&p.fluid, pressures[1], v_b, measured_rates[1], model_rates[1]),
    ]
}
