//! The rotary joint driven by CEA's pressure servovalve: the valve's flapper, pilot and
//! spool (seed 000 eqs. 2-21) feeding the vane actuator's chambers, each the valve's port
//! cavity plus the actuator chamber, with the vane's load. Ten states; the FMU runs it
//! when `valve_type` = 1. The fluid is the joint's throughout, the pilot stage included.

use super::rotary::{vane_motion, RotaryInitial, RotaryInputs, RotaryOutputs, RotaryParams};
use super::{Assembly, Joint};
use crate::physics::chamber::{self, continuity};
use crate::physics::pressure_valve::{self as valve, PvInputs, PvParams};
use crate::physics::ParamError;

pub type PressureJointParams = RotaryParams<PvParams>;
pub type PressureJoint = Joint<PressureRotary, { PressureRotary::N }>;

/// The assembly: the valve's eight states (its ports 1 and 2 are chambers A and B), then the vane.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureRotary;

impl PressureRotary {
    pub const N: usize = 10;
    pub const X_S: usize = valve::X_S;
    pub const P_R: usize = valve::P_R;
    pub const P_L: usize = valve::P_L;
    pub const P_A: usize = valve::P_1;
    pub const P_B: usize = valve::P_2;
    pub const THETA: usize = 8;
    pub const OMEGA: usize = 9;
}

type State = [f64; PressureRotary::N];

/// The valve as the joint runs it: supplied from the inputs, on the joint's fluid, its
/// ports loaded by the actuator instead of the bench's dead volumes, cross-vane area and vents.
fn joint_valve(p: &PressureJointParams, inp: &RotaryInputs) -> PvParams {
    PvParams { p_s: inp.p_s, p_t: inp.p_t, beta: p.fluid.beta, v_dead: 0.0, a_f: 0.0, a_out: 0.0, ..p.valve.clone() }
}

struct Eval {
    dy: State,
    q_ports: [f64; 2],
    flows: valve::PvFlows,
    tau_fric: f64,
}

fn evaluate(p: &PressureJointParams, v: &PvParams, inp: &RotaryInputs, y: &State) -> Eval {
    use PressureRotary as S;
    // the amplifier limits the current to +-i_rated
    let current = (inp.i_ma * 1e-3).clamp(-v.i_rated, v.i_rated);
    let y_valve: valve::State = y[..valve::N].try_into().expect("8 valve states");
    let (dv, q_ports, flows) = valve::valve_rhs(v, &PvInputs { current, f_ext: 0.0 }, &y_valve);
    let (p_a, p_b, theta, omega) = (y[S::P_A], y[S::P_B], y[S::THETA], y[S::OMEGA]);
    let (v_a, v_b) = p.actuator.volumes(theta);
    let (net_a, net_b) = p.actuator.chamber_inflows(q_ports[0], q_ports[1], p_a, p_b, omega);
    let dp_a = continuity(&p.fluid, p_a, v.v_port + v_a, net_a).rate;
    let dp_b = continuity(&p.fluid, p_b, v.v_port + v_b, net_b).rate;
    let vane = vane_motion(p, p_a, p_b, theta, omega, inp.tau_ext);
    let [d0, d1, d2, d3, d4, d5] = dv;
    Eval { dy: [d0, d1, d2, d3, d4, d5, dp_a, dp_b, omega, vane.acceleration], q_ports, flows, tau_fric: vane.tau_fric }
}

/// Pressure of a pilot chamber with flapper and spool centred: where the supply orifice's
/// inflow balances the nozzle, the annular leak and the outlet-to-pilot leakage from
/// `p_outlet` (bisection on a monotone balance).
fn pilot_balance(v: &PvParams, p_outlet: f64) -> f64 {
    let (mut lo, mut hi) = (v.p_t, v.p_s);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        let y = [0.0, 0.0, mid, mid, 0.0, 0.0, p_outlet, p_outlet];
        let f = valve::flows(v, &y);
        let net = f.q_or[0] - f.q_noz[0] - f.q_sl[0] + f.q_op[0];
        if net > 0.0 { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

impl Assembly<{ PressureRotary::N }> for PressureRotary {
    type Params = PressureJointParams;
    type Inputs = RotaryInputs;
    type Initial = RotaryInitial;
    type Outputs = RotaryOutputs;
    const STATE_NAMES: [&'static str; PressureRotary::N] = ["x_f", "v_f", "P'", "P''", "x_s", "v_s", "p_A", "p_B", "theta", "omega"];
    const POSITION: usize = PressureRotary::THETA;
    const VELOCITY: usize = PressureRotary::OMEGA;
    const INITIAL_STEP: f64 = 1e-6;

    fn validate(params: &PressureJointParams, inputs: &RotaryInputs) -> Result<(), ParamError> {
        params.validate()?;
        inputs.supply().validate(params.fluid.p_vap)?;
        joint_valve(params, inputs).validate().map_err(ParamError::Invalid)
    }

    /// Flapper and spool centred, each pilot chamber at its flow balance, the chambers and
    /// the vane as `init` says (x_v belongs to the flow servovalve).
    fn initial_state(params: &PressureJointParams, inputs: &RotaryInputs, init: &RotaryInitial) -> Result<State, ParamError> {
        let v = joint_valve(params, inputs);
        let (p_a, p_b) = init.pressures(inputs.supply());
        // chamber '' is next to port 1's feedback piston, ' next to port 2's
        Ok([0.0, 0.0, pilot_balance(&v, p_b), pilot_balance(&v, p_a), 0.0, 0.0, p_a, p_b, init.theta, init.omega])
    }

    fn scales(params: &PressureJointParams, inputs: &RotaryInputs) -> State {
        let s = valve::state_scales(&joint_valve(params, inputs));
        [s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], 1.0, 1.0]
    }

    fn rhs(p: &PressureJointParams, inp: &RotaryInputs, y: &State) -> State {
        evaluate(p, &joint_valve(p, inp), inp, y).dy
    }

    /// Forward differences: the valve's equations have no analytic Jacobian.
    fn rhs_and_jacobian(p: &PressureJointParams, inp: &RotaryInputs, y: &State) -> (State, [State; PressureRotary::N]) {
        let v = joint_valve(p, inp);
        let f0 = evaluate(p, &v, inp, y).dy;
        (f0, valve::fd_jacobian(|y| evaluate(p, &v, inp, y).dy, y, &Self::scales(p, inp), Some(&f0)))
    }

    fn project(p: &PressureJointParams, y: &mut State) {
        for i in [Self::P_R, Self::P_L, Self::P_A, Self::P_B] {
            y[i] = chamber::floor(&p.fluid, y[i]);
        }
    }

    fn outputs(p: &PressureJointParams, inp: &RotaryInputs, y: &State) -> RotaryOutputs {
        let ev = evaluate(p, &joint_valve(p, inp), inp, y);
        let f = &ev.flows;
        RotaryOutputs {
            theta: y[Self::THETA],
            omega: y[Self::OMEGA],
            p_a: y[Self::P_A],
            p_b: y[Self::P_B],
            x_v: 0.0,
            tau_hyd: p.actuator.torque(y[Self::P_A], y[Self::P_B]),
            tau_fric: ev.tau_fric,
            q_a: ev.q_ports[0],
            q_b: ev.q_ports[1],
            q_s: f.supply(),
            q_t: f.q_1r + f.q_2r + f.q_noz[0] + f.q_noz[1] + f.q_sl[0] + f.q_sl[1],
            q_l: p.actuator.leakage(y[Self::P_A], y[Self::P_B]),
            x_s: y[Self::X_S],
            dp_pilot: y[Self::P_R] - y[Self::P_L],
        }
    }
}
