//! The joint driven by the pressure servovalve: the valve's flapper, pilot and spool
//! (seed 000 eqs. 2-21) feeding the vane actuator's chambers and mechanics (spec v1, eqs.
//! 22-24 and 28). Ten states; the FMU runs it when `valve_type` = 1. The fluid (bulk
//! modulus, vapour pressure) is the joint's throughout, the valve's pilot stage included.

use super::model::{self, PvInputs, P_1, P_2, P_L, P_R, X_S};
use super::params::PvParams;
use crate::integrator::{self, IntegrationError, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::joint::Motion;
use crate::physics::{self, InitialState, Inputs, Outputs, ParamError, Params, Supply};
use serde::{Deserialize, Serialize};

pub const N: usize = 10;
/// The first eight states are the valve model's (ports 1 and 2 are chambers A and B).
pub const P_A: usize = P_1;
pub const P_B: usize = P_2;
pub const THETA: usize = 8;
pub const OMEGA: usize = 9;

const INITIAL_STEP: f64 = 1e-6;

/// The coupled valve and actuator with inputs held over an interval.
struct System<'a> {
    actuator: &'a Params,
    valve: &'a PvParams,
    current: f64,
    tau_ext: f64,
    /// Motion coupling: the held speed; the angle advances with it and the mechanics are not integrated.
    imposed_omega: Option<f64>,
}

/// What one evaluation gives besides the derivatives (for the outputs).
struct Eval {
    dy: [f64; N],
    q_ports: [f64; 2],
    flows: model::PvFlows,
    q_l: f64,
    tau_f: f64,
}

impl<'a> System<'a> {
    /// The equations with the inputs held: the amplifier limits the current to +-i_rated.
    fn new(actuator: &'a Params, valve: &'a PvParams, current_ma: f64, tau_ext: f64, motion: Option<Motion>) -> Self {
        System {
            actuator,
            valve,
            current: (current_ma * 1e-3).clamp(-valve.i_rated, valve.i_rated),
            tau_ext,
            imposed_omega: motion.map(|m| m.omega),
        }
    }

    fn evaluate(&self, y: &[f64; N]) -> Eval {
        let (act, valve) = (self.actuator, self.valve);
        let y_valve: model::State = y[..model::N].try_into().expect("8 valve states");
        let (dv, q_ports, flows) = model::valve_rhs(valve, &PvInputs { current: self.current, f_ext: 0.0 }, &y_valve);
        let (p_a, p_b, theta, omega) = (y[P_A], y[P_B], y[THETA], y[OMEGA]);
        let (v_a, v_b) = physics::chamber_volumes(act, theta);
        let q_l = act.c_l * (p_a - p_b);
        let mut dp_a = physics::bulk_modulus(act, p_a).0 / (valve.v_port + v_a) * (q_ports[0] - act.d * omega - q_l);
        let mut dp_b = physics::bulk_modulus(act, p_b).0 / (valve.v_port + v_b) * (q_ports[1] + act.d * omega + q_l);
        if physics::floored(p_a, dp_a, act.p_vap) {
            dp_a = 0.0;
        }
        if physics::floored(p_b, dp_b, act.p_vap) {
            dp_b = 0.0;
        }
        let load = physics::load_torques(act, theta, omega);
        let (d_theta, d_omega) = match self.imposed_omega {
            Some(w) => (w, 0.0),
            None => (omega, load.net(act, act.d * (p_a - p_b), self.tau_ext) / act.j),
        };
        let [d0, d1, d2, d3, d4, d5] = dv;
        Eval { dy: [d0, d1, d2, d3, d4, d5, dp_a, dp_b, d_theta, d_omega], q_ports, flows, q_l, tau_f: load.tau_f }
    }
}

fn scales(valve: &PvParams) -> [f64; N] {
    let s = model::state_scales(valve);
    [s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], 1.0, 1.0]
}

impl OdeSystem<N> for System<'_> {
    fn rhs(&self, y: &[f64; N]) -> [f64; N] {
        self.evaluate(y).dy
    }
    fn jacobian(&self, y: &[f64; N]) -> [[f64; N]; N] {
        self.rhs_and_jacobian(y).1
    }
    fn rhs_and_jacobian(&self, y: &[f64; N]) -> ([f64; N], [[f64; N]; N]) {
        let f0 = self.evaluate(y).dy;
        (f0, model::fd_jacobian(|y| self.evaluate(y).dy, y, &scales(self.valve), Some(&f0)))
    }
    fn project(&self, y: &mut [f64; N]) {
        y[P_R] = y[P_R].max(self.actuator.p_vap);
        y[P_L] = y[P_L].max(self.actuator.p_vap);
        y[P_A] = y[P_A].max(self.actuator.p_vap);
        y[P_B] = y[P_B].max(self.actuator.p_vap);
    }
}

/// Pressure of a pilot chamber with flapper and spool centred: where the supply orifice's
/// inflow balances the nozzle, the annular leak and the outlet-to-pilot leakage from
/// `p_outlet` (bisection on a monotone balance).
fn pilot_balance(valve: &PvParams, p_outlet: f64) -> f64 {
    let (mut lo, mut hi) = (valve.p_t, valve.p_s);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let y = [0.0, 0.0, mid, mid, 0.0, 0.0, p_outlet, p_outlet];
        let f = model::flows(valve, &y);
        let net = f.q_or[0] - f.q_noz[0] - f.q_sl[0] + f.q_op[0];
        if net > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// A joint driven by the pressure servovalve, being simulated.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PressureJoint {
    /// The actuator and load (the flow servovalve's parameters are unused).
    pub params: Params,
    pub valve: PvParams,
    /// tau_ext, p_S and p_T are used; `u` belongs to the flow servovalve.
    pub inputs: Inputs,
    /// Torque-motor command [mA].
    pub current_ma: f64,
    pub state: IntegratorState<N>,
    pub rtol: f64,
    pub stats: Stats,
    pub motion: Option<Motion>,
}

impl PressureJoint {
    /// A joint at rest: flapper and spool centred, each pilot chamber at its flow balance,
    /// the chambers and the vane as `init` says (x_v_0 belongs to the flow servovalve).
    pub fn new(params: Params, valve: PvParams, supply: Supply, init: &InitialState, rtol: f64, t0: f64) -> Result<Self, ParamError> {
        params.validate()?;
        supply.validate(params.p_vap)?;
        // The actuator replaces the bench's dead volumes, cross-vane area and vents.
        let valve = PvParams { p_s: supply.p_s, p_t: supply.p_t, beta: params.beta, v_dead: 0.0, a_f: 0.0, a_out: 0.0, ..valve };
        valve.validate().map_err(ParamError::Invalid)?;
        if !(rtol.is_finite() && rtol > 0.0 && rtol < 1.0) {
            return Err(ParamError::OutOfRange { name: "tolerance".into(), value: rtol, allowed: "in (0, 1)".into() });
        }
        let joint_start = init.state(supply);
        let (p_a, p_b) = (joint_start[physics::P_A], joint_start[physics::P_B]);
        // chamber '' is next to port 1's feedback piston, ' next to port 2's
        let y = [0.0, 0.0, pilot_balance(&valve, p_b), pilot_balance(&valve, p_a), 0.0, 0.0, p_a, p_b, init.theta, init.omega];
        if let Some(i) = y.iter().position(|v| !v.is_finite()) {
            return Err(ParamError::OutOfRange { name: format!("initial state {i}"), value: y[i], allowed: "finite".into() });
        }
        Ok(PressureJoint {
            params,
            valve,
            inputs: Inputs::new(0.0, 0.0, supply),
            current_ma: 0.0,
            state: IntegratorState { t: t0, y, h: INITIAL_STEP },
            rtol,
            stats: Stats::default(),
            motion: None,
        })
    }

    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// The valve with the supply now at the inputs.
    fn supplied_valve(&self) -> PvParams {
        PvParams { p_s: self.inputs.p_s, p_t: self.inputs.p_t, ..self.valve.clone() }
    }

    /// Integrates with the current inputs held, to exactly `t_end`.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        self.valve = self.supplied_valve();
        if let Some(m) = self.motion {
            self.state.y[THETA] = m.theta;
            self.state.y[OMEGA] = m.omega;
        }
        let s = scales(&self.valve);
        let tol = Tolerances { rtol: self.rtol, atol: s.map(|v| v * self.rtol) };
        let system = System::new(&self.params, &self.valve, self.current_ma, self.inputs.tau_ext, self.motion);
        integrator::integrate_to(&system, &mut self.state, t_end, &tol, &mut self.stats)
    }

    /// The joint's outputs (x_v, a flow-servovalve output, is 0), and the spool
    /// displacement [m] and pilot pressure difference P' - P'' [Pa].
    pub fn outputs(&self) -> (Outputs, [f64; 2]) {
        let valve = self.supplied_valve();
        let sys = System::new(&self.params, &valve, self.current_ma, self.inputs.tau_ext, self.motion);
        let y = &self.state.y;
        let ev = sys.evaluate(y);
        let f = &ev.flows;
        let outputs = Outputs {
            theta: y[THETA],
            omega: y[OMEGA],
            p_a: y[P_A],
            p_b: y[P_B],
            x_v: 0.0,
            tau_hyd: self.params.d * (y[P_A] - y[P_B]),
            tau_fric: ev.tau_f,
            q_a: ev.q_ports[0],
            q_b: ev.q_ports[1],
            q_s: f.supply(),
            q_t: f.q_1r + f.q_2r + f.q_noz[0] + f.q_noz[1] + f.q_sl[0] + f.q_sl[1],
            q_l: ev.q_l,
        };
        (outputs, [y[X_S], y[P_R] - y[P_L]])
    }
}
