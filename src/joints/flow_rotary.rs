//! The rotary joint of spec v1: the four-way flow servovalve feeding the vane actuator's
//! two chambers, with the vane's load. Six states.

use super::rotary::{apply_preset, vane_motion, RotaryInitial, RotaryInputs, RotaryOutputs, RotaryParams, Supply, DEFAULT_SUPPLY};
use super::continuous::{Continuous, Layout, MAX_INPUTS};
use super::rotary::{self, states};
use super::{Assembly, Joint};
use crate::physics::chamber::{self, continuity};
use crate::physics::flow_valve::{metered_flows, FlowValveParams};
use crate::physics::ParamError;

/// Parameters of the flow joint (`valve.*` is the flow servovalve).
pub type FlowJointParams = RotaryParams<FlowValveParams>;
pub type FlowJoint = Joint<FlowRotary, { FlowRotary::N }>;

/// The assembly: spool (x_v, v_v), chambers (p_A, p_B), vane (theta, omega).
#[derive(Debug, Clone, PartialEq)]
pub struct FlowRotary;

impl FlowRotary {
    pub const N: usize = 6;
    pub const X_V: usize = 0;
    pub const V_V: usize = 1;
    pub const P_A: usize = 2;
    pub const P_B: usize = 3;
    pub const THETA: usize = 4;
    pub const OMEGA: usize = 5;

    /// A preset's parameters and supply.
    pub fn preset(name: &str) -> Option<(FlowJointParams, Supply)> {
        let (mut params, mut supply) = (FlowJointParams::default(), DEFAULT_SUPPLY);
        if !apply_preset(name, &mut params, &mut supply) {
            return None;
        }
        if name == "iha_tapwater" {
            params.valve.q_rated = 1.6e-4;
            params.valve.f_n = 22.0;
        }
        Some((params, supply))
    }
}

type State = [f64; FlowRotary::N];

/// Shared intermediate quantities of one evaluation (right-hand side, Jacobian, outputs).
struct Eval {
    flows: crate::physics::flow_valve::MeteredFlows,
    chamber_a: chamber::Continuity,
    chamber_b: chamber::Continuity,
    vane: super::rotary::VaneMotion,
    /// d(V_A, V_B)/dtheta.
    dv: [f64; 2],
}

#[inline(always)]
fn evaluate(p: &FlowJointParams, inp: &RotaryInputs, y: &State) -> Eval {
    use FlowRotary as S;
    let (p_a, p_b, theta, omega) = (y[S::P_A], y[S::P_B], y[S::THETA], y[S::OMEGA]);
    let flows = metered_flows(&p.valve, y[S::X_V], inp.p_s, inp.p_t, p_a, p_b);
    let (q_a, q_b) = flows.net();
    let (net_a, net_b) = p.actuator.chamber_inflows(q_a, q_b, p_a, p_b, omega);
    let (v_a, v_b) = p.actuator.volumes(theta);
    Eval {
        flows,
        chamber_a: continuity(&p.fluid, p_a, v_a, net_a),
        chamber_b: continuity(&p.fluid, p_b, v_b, net_b),
        vane: vane_motion(p, p_a, p_b, theta, omega, inp.tau_ext),
        dv: [p.actuator.d, -p.actuator.d],
    }
}

impl Assembly<{ FlowRotary::N }> for FlowRotary {
    type Params = FlowJointParams;
    type Inputs = RotaryInputs;
    type Initial = RotaryInitial;
    type Outputs = RotaryOutputs;
    const STATE_NAMES: [&'static str; FlowRotary::N] = ["x_v", "v_v", "p_A", "p_B", "theta", "omega"];
    const POSITION: usize = FlowRotary::THETA;
    const VELOCITY: usize = FlowRotary::OMEGA;
    const INITIAL_STEP: f64 = 1e-5;
    /// The spool (x_v, v_v) is driven by the command alone.
    const DECOUPLED_LEAD: usize = 2;

    fn validate(params: &FlowJointParams, inputs: &RotaryInputs) -> Result<(), ParamError> {
        params.validate()?;
        inputs.supply().validate(params.fluid.p_vap)
    }

    fn initial_state(_: &FlowJointParams, inputs: &RotaryInputs, init: &RotaryInitial) -> Result<State, ParamError> {
        let (p_a, p_b) = init.pressures(inputs.supply());
        Ok([init.x_v, 0.0, p_a, p_b, init.theta, init.omega])
    }

    fn scales(params: &FlowJointParams, _: &RotaryInputs) -> State {
        [1.0, params.valve.omega_n(), 1e5, 1e5, 1.0, 1.0]
    }

    type Prepared<'a> = (&'a FlowJointParams, RotaryInputs);
    fn prepare<'a>(params: &'a FlowJointParams, inputs: &RotaryInputs) -> Self::Prepared<'a> {
        (params, *inputs)
    }

    fn rhs_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> State {
        let ev = evaluate(p, inp, y);
        let [dx, dv] = p.valve.spool_rates(inp.u, y[Self::X_V], y[Self::V_V]);
        [dx, dv, ev.chamber_a.rate, ev.chamber_b.rate, y[Self::OMEGA], ev.vane.acceleration]
    }

    fn rhs_and_jacobian_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> (State, [State; FlowRotary::N]) {
        use FlowRotary as S;
        let ev = evaluate(p, inp, y);
        let [dx, dv] = p.valve.spool_rates(inp.u, y[S::X_V], y[S::V_V]);
        let f = [dx, dv, ev.chamber_a.rate, ev.chamber_b.rate, y[S::OMEGA], ev.vane.acceleration];

        let mut jac = [[0.0; S::N]; S::N];
        let spool = p.valve.spool_jacobian();
        jac[S::X_V][S::X_V..=S::V_V].copy_from_slice(&spool[0]);
        jac[S::V_V][S::X_V..=S::V_V].copy_from_slice(&spool[1]);

        // chamber rows: d(inflow) from the valve, the leakage and the displacement; the volume through theta
        let (c_l, d) = (p.actuator.c_l, p.actuator.d);
        let (ca, cb) = (&ev.chamber_a, &ev.chamber_b);
        let row = &mut jac[S::P_A];
        row[S::X_V] = ca.d_inflow * ev.flows.dq_a[0];
        row[S::P_A] = ca.d_inflow * (ev.flows.dq_a[1] - c_l) + ca.d_pressure;
        row[S::P_B] = ca.d_inflow * c_l;
        row[S::THETA] = ca.d_volume * ev.dv[0];
        row[S::OMEGA] = -ca.d_inflow * d;
        let row = &mut jac[S::P_B];
        row[S::X_V] = cb.d_inflow * ev.flows.dq_b[0];
        row[S::P_A] = cb.d_inflow * c_l;
        row[S::P_B] = cb.d_inflow * (ev.flows.dq_b[1] - c_l) + cb.d_pressure;
        row[S::THETA] = cb.d_volume * ev.dv[1];
        row[S::OMEGA] = cb.d_inflow * d;

        jac[S::THETA][S::OMEGA] = 1.0;
        let [da_pa, da_pb, da_theta, da_omega] = ev.vane.d_acceleration;
        let row = &mut jac[S::OMEGA];
        row[S::P_A] = da_pa;
        row[S::P_B] = da_pb;
        row[S::THETA] = da_theta;
        row[S::OMEGA] = da_omega;
        (f, jac)
    }

    fn project(p: &FlowJointParams, y: &mut State) {
        y[Self::P_A] = chamber::floor(&p.fluid, y[Self::P_A]);
        y[Self::P_B] = chamber::floor(&p.fluid, y[Self::P_B]);
    }

    fn state_outputs(_: &Self::Params, _: &Self::Inputs, y: &State) -> RotaryOutputs {
        RotaryOutputs::of_states(y[Self::P_A], y[Self::P_B], y[Self::THETA], y[Self::OMEGA])
    }

    fn outputs(p: &FlowJointParams, inp: &RotaryInputs, y: &State) -> RotaryOutputs {
        // Only what the outputs show: not the chambers' rates nor the load's torques.
        let f = &metered_flows(&p.valve, y[Self::X_V], inp.p_s, inp.p_t, y[Self::P_A], y[Self::P_B]);
        let (q_a, q_b) = f.net();
        RotaryOutputs {
            x_v: f.x,
            tau_hyd: p.actuator.torque(y[Self::P_A], y[Self::P_B]),
            tau_fric: p.friction.torque(y[Self::OMEGA]).0,
            q_a,
            q_b,
            q_s: f.q_pa + f.q_pb,
            q_t: f.q_at + f.q_bt,
            q_l: p.actuator.leakage(y[Self::P_A], y[Self::P_B]),
            x_s: 0.0,
            dp_pilot: 0.0,
            ..Self::state_outputs(p, inp, y)
        }
    }
}

impl FlowValveParams {
    /// The flow at full opening with no load, supply to tank over both lands.
    pub fn no_load_flow(&self, p_s: f64, p_t: f64) -> f64 {
        self.q_rated * ((p_s - p_t).max(0.0) / self.dp_rated).sqrt()
    }
}

impl Continuous<{ FlowRotary::N }> for FlowRotary {
    const LAYOUT: &'static Layout = &states::LAYOUT;
    const SLOTS: [usize; FlowRotary::N] = [states::X_V, states::V_V, states::P_A, states::P_B, states::THETA, states::OMEGA];
    const INPUTS: &'static [&'static str] = rotary::INPUTS;
    const FLOORS: &'static [usize] = &[FlowRotary::P_A, FlowRotary::P_B];

    fn input_values(inputs: &RotaryInputs) -> [f64; MAX_INPUTS] {
        inputs.values()
    }
    fn with_input_values(_: &RotaryInputs, values: &[f64; MAX_INPUTS]) -> RotaryInputs {
        RotaryInputs::from_values(values)
    }
    fn nominals(p: &FlowJointParams, inputs: &RotaryInputs) -> State {
        let [p_a, p_b, theta, omega] = p.vane_nominals(inputs.p_s, p.valve.no_load_flow(inputs.p_s, inputs.p_t) / p.actuator.d);
        [1.0, p.valve.omega_n(), p_a, p_b, theta, omega]
    }
    fn vapour_pressure(p: &FlowJointParams) -> f64 {
        p.fluid.p_vap
    }
    fn stops(p: &FlowJointParams) -> (f64, f64) {
        p.stops()
    }
    fn position_limits(p: &FlowJointParams) -> (f64, f64) {
        p.actuator.volume_limits()
    }

    /// Analytic: the command through the spool, the supply and tank through the lands, the
    /// external torque through the vane.
    fn input_jacobian(p: &FlowJointParams, inp: &RotaryInputs, y: &State) -> [[f64; MAX_INPUTS]; FlowRotary::N] {
        use FlowRotary as S;
        // columns, in Continuous::INPUTS order
        let (u, tau_ext, p_s, p_t) = (0, 1, 2, 3);
        let ev = evaluate(p, inp, y);
        let mut jac = [[0.0; MAX_INPUTS]; S::N];
        jac[S::V_V][u] = p.valve.spool_command_gain(inp.u);
        let (ca, cb, f) = (&ev.chamber_a, &ev.chamber_b, &ev.flows);
        jac[S::P_A][p_s] = ca.d_inflow * f.dq_a_dps;
        jac[S::P_A][p_t] = ca.d_inflow * f.dq_a_dpt;
        jac[S::P_B][p_s] = cb.d_inflow * f.dq_b_dps;
        jac[S::P_B][p_t] = cb.d_inflow * f.dq_b_dpt;
        jac[S::OMEGA][tau_ext] = 1.0 / p.load.j;
        jac
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joints::continuous::tests::jacobian_error;
    use crate::joints::Motion;
    use rand::Rng;

    /// Random states across the spool's travel, both chambers' pressure range (the floor
    /// excluded) and the stroke with its stops; random inputs.
    fn joint(seed: u64, motion: bool) -> FlowJoint {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        use rand::SeedableRng;
        let (params, supply) = FlowRotary::preset("maestro_water").unwrap();
        let inputs = RotaryInputs { u: rng.random_range(-1.2..1.2), i_ma: 0.0, tau_ext: rng.random_range(-500.0..500.0), ..RotaryInputs::new(0.0, 0.0, supply) };
        let mut j = Joint::new(params, inputs, &RotaryInitial::default(), 1e-6, 0.0).unwrap();
        if motion {
            j.motion = Some(Motion { position: rng.random_range(-2.0..2.0), velocity: rng.random_range(-3.0..3.0) });
        }
        j
    }

    #[test]
    fn jacobian_matches_central_differences() {
        for (seed, motion) in [(1, false), (2, true)] {
            let j = joint(seed, motion);
            let error = jacobian_error(&j, 1000, seed, |rng, x| {
                x[states::X_V] = rng.random_range(-1.3..1.3);
                x[states::V_V] = rng.random_range(-300.0..300.0);
                x[states::P_A] = rng.random_range(1e4..3e7);
                x[states::P_B] = rng.random_range(1e4..3e7);
                x[states::THETA] = rng.random_range(-2.5..2.5);
                x[states::OMEGA] = rng.random_range(-5.0..5.0);
            });
            assert!(error < 1e-5, "motion {motion}: relative error {error:e}");
        }
    }
}
