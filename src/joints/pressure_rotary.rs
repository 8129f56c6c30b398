//! The rotary joint driven by CEA's pressure servovalve: the valve's flapper, pilot and
//! spool (seed 000 eqs. 2-21) feeding the vane actuator's chambers, each the valve's port
//! cavity plus the actuator chamber, with the vane's load. Ten states; the FMU runs it
//! when `valve_type` = 1. The fluid is the joint's throughout, the pilot stage included.
//! [`PressureRotaryReduced`] is the same joint with the reduced pilot stage
//! (`physics::pressure_valve::reduced`, six states), run when `pvalve.pilot_model` = 1.

use super::rotary::{vane_motion, VaneMotion, RotaryInitial, RotaryInputs, RotaryOutputs, RotaryParams};
use super::continuous::{Continuous, Layout, MAX_INPUTS};
use super::rotary::{self, states};
use super::{Assembly, Joint};
use crate::physics::chamber::{self, continuity, Continuity};
use crate::physics::pressure_valve::reduced::{reduced_valve, ReducedValve};
use crate::physics::pressure_valve::{self as valve, PvConsts, PvInputs, PvParams};
use crate::physics::ParamError;

pub type PressureJointParams = RotaryParams<PvParams>;
pub type PressureJoint = Joint<PressureRotary, { PressureRotary::N }>;
pub type ReducedPressureJoint = Joint<PressureRotaryReduced, { PressureRotaryReduced::N }>;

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
/// ports loaded by the actuator instead of the bench's dead volumes, cross-vane area and
/// vents.
fn joint_valve(p: &PressureJointParams, inp: &RotaryInputs) -> PvParams {
    PvParams { p_s: inp.p_s, p_t: inp.p_t, beta: p.fluid.beta, v_dead: 0.0, a_f: 0.0, a_out: 0.0, ..p.valve.clone() }
}

/// What an evaluation needs, derived once per held interval: the joint's parameters and
/// inputs, the valve as the joint runs it with its coefficients, the limited current and
/// the valve's state scales (the full model's finite-difference steps).
pub struct JointValve<'a> {
    p: &'a PressureJointParams,
    inp: RotaryInputs,
    v: PvParams,
    c: PvConsts,
    current: PvInputs,
    scales: valve::State,
}

fn prepare<'a>(p: &'a PressureJointParams, inp: &RotaryInputs) -> JointValve<'a> {
    let v = joint_valve(p, inp);
    JointValve { p, inp: *inp, c: PvConsts::of(&v), current: valve_inputs(&v, inp), scales: valve::state_scales(&v), v }
}

struct Eval {
    dy: State,
    q_ports: [f64; 2],
    flows: valve::PvFlows,
    tau_fric: f64,
}

/// The current the amplifier passes: limited to +-i_rated.
fn valve_inputs(v: &PvParams, inp: &RotaryInputs) -> PvInputs {
    PvInputs { current: (inp.i_ma * 1e-3).clamp(-v.i_rated, v.i_rated), f_ext: 0.0 }
}

/// The actuator behind the valve's ports: the chambers' continuity and the vane's motion.
fn actuator(&JointValve { p, ref v, ref inp, .. }: &JointValve, q_ports: [f64; 2], [p_a, p_b, theta, omega]: [f64; 4]) -> ([Continuity; 2], VaneMotion) {
    let (v_a, v_b) = p.actuator.volumes(theta);
    let (net_a, net_b) = p.actuator.chamber_inflows(q_ports[0], q_ports[1], p_a, p_b, omega);
    let chambers = [continuity(&p.fluid, p_a, v.v_port + v_a, net_a), continuity(&p.fluid, p_b, v.v_port + v_b, net_b)];
    (chambers, vane_motion(p, p_a, p_b, theta, omega, inp.tau_ext))
}

fn evaluate(jv: &JointValve, y: &State) -> Eval {
    use PressureRotary as S;
    let y_valve: valve::State = y[..valve::N].try_into().expect("8 valve states");
    let (dv, q_ports, flows) = valve::valve_rhs(&jv.v, &jv.c, &jv.current, &y_valve);
    let ([a, b], vane) = actuator(jv, q_ports, [y[S::P_A], y[S::P_B], y[S::THETA], y[S::OMEGA]]);
    let [d0, d1, d2, d3, d4, d5] = dv;
    Eval { dy: [d0, d1, d2, d3, d4, d5, a.rate, b.rate, y[S::OMEGA], vane.acceleration], q_ports, flows, tau_fric: vane.tau_fric }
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

    type Prepared<'a> = JointValve<'a>;
    fn prepare<'a>(params: &'a PressureJointParams, inputs: &RotaryInputs) -> JointValve<'a> {
        prepare(params, inputs)
    }

    fn rhs_prepared(jv: &JointValve, y: &State) -> State {
        evaluate(jv, y).dy
    }

    /// Forward differences: the valve's equations have no analytic Jacobian.
    fn rhs_and_jacobian_prepared(jv: &JointValve, y: &State) -> (State, [State; PressureRotary::N]) {
        let f0 = evaluate(jv, y).dy;
        let s = &jv.scales;
        let scales = [s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], 1.0, 1.0];
        (f0, valve::fd_jacobian(|y| evaluate(jv, y).dy, y, &scales, Some(&f0)))
    }

    fn project(p: &PressureJointParams, y: &mut State) {
        for i in [Self::P_R, Self::P_L, Self::P_A, Self::P_B] {
            y[i] = chamber::floor(&p.fluid, y[i]);
        }
    }

    fn state_outputs(_: &Self::Params, _: &Self::Inputs, y: &State) -> RotaryOutputs {
        RotaryOutputs { x_s: y[Self::X_S], dp_pilot: y[Self::P_R] - y[Self::P_L], ..RotaryOutputs::of_states(y[Self::P_A], y[Self::P_B], y[Self::THETA], y[Self::OMEGA]) }
    }

    fn outputs(p: &PressureJointParams, inp: &RotaryInputs, y: &State) -> RotaryOutputs {
        let ev = evaluate(&prepare(p, inp), y);
        let [p_a, p_b, theta, omega] = [y[Self::P_A], y[Self::P_B], y[Self::THETA], y[Self::OMEGA]];
        joint_outputs(p, &ev.flows, ev.q_ports, ev.tau_fric, [p_a, p_b, theta, omega], y[Self::X_S], y[Self::P_R] - y[Self::P_L])
    }
}

fn joint_outputs(p: &PressureJointParams, f: &valve::PvFlows, q_ports: [f64; 2], tau_fric: f64, [p_a, p_b, theta, omega]: [f64; 4], x_s: f64, dp_pilot: f64) -> RotaryOutputs {
    RotaryOutputs {
        theta,
        omega,
        p_a,
        p_b,
        x_v: 0.0,
        tau_hyd: p.actuator.torque(p_a, p_b),
        tau_fric,
        q_a: q_ports[0],
        q_b: q_ports[1],
        q_s: f.supply(),
        q_t: f.q_1r + f.q_2r + f.q_noz[0] + f.q_noz[1] + f.q_sl[0] + f.q_sl[1],
        q_l: p.actuator.leakage(p_a, p_b),
        x_s,
        dp_pilot,
    }
}

/// The joint with the reduced pilot stage: the mean pilot pressure, the spool position, the
/// chambers and the vane.
#[derive(Debug, Clone, PartialEq)]
pub struct PressureRotaryReduced;

impl PressureRotaryReduced {
    pub const N: usize = 6;
    pub const P_MEAN: usize = 0;
    pub const X_S: usize = 1;
    pub const P_A: usize = 2;
    pub const P_B: usize = 3;
    pub const THETA: usize = 4;
    pub const OMEGA: usize = 5;
}

type ReducedState = [f64; PressureRotaryReduced::N];

struct ReducedEval {
    dy: ReducedState,
    valve: ReducedValve,
    flows: valve::PvFlows,
    chambers: [Continuity; 2],
    vane: VaneMotion,
}

fn evaluate_reduced<const JACOBIAN: bool>(jv: &JointValve, y: &ReducedState) -> ReducedEval {
    use PressureRotaryReduced as S;
    let mut flows = valve::PvFlows::default();
    let rv = reduced_valve::<JACOBIAN>(&jv.v, &jv.c, &jv.current, y[S::P_MEAN], y[S::X_S], y[S::P_A], y[S::P_B], &mut flows);
    let (chambers, vane) = actuator(jv, rv.q_ports, [y[S::P_A], y[S::P_B], y[S::THETA], y[S::OMEGA]]);
    let dy = [rv.dp_common, rv.v_s, chambers[0].rate, chambers[1].rate, y[S::OMEGA], vane.acceleration];
    ReducedEval { dy, valve: rv, flows, chambers, vane }
}

impl Assembly<{ PressureRotaryReduced::N }> for PressureRotaryReduced {
    type Params = PressureJointParams;
    type Inputs = RotaryInputs;
    type Initial = RotaryInitial;
    type Outputs = RotaryOutputs;
    const STATE_NAMES: [&'static str; PressureRotaryReduced::N] = ["P_mean", "x_s", "p_A", "p_B", "theta", "omega"];
    const POSITION: usize = PressureRotaryReduced::THETA;
    const VELOCITY: usize = PressureRotaryReduced::OMEGA;
    const INITIAL_STEP: f64 = 1e-6;

    fn validate(params: &PressureJointParams, inputs: &RotaryInputs) -> Result<(), ParamError> {
        PressureRotary::validate(params, inputs)
    }

    /// The full model's start (spool centred, each pilot chamber at its balance), with the
    /// pilot chambers at their mean.
    fn initial_state(params: &PressureJointParams, inputs: &RotaryInputs, init: &RotaryInitial) -> Result<ReducedState, ParamError> {
        use PressureRotary as F;
        let y = PressureRotary::initial_state(params, inputs, init)?;
        Ok([0.5 * (y[F::P_R] + y[F::P_L]), 0.0, y[F::P_A], y[F::P_B], y[F::THETA], y[F::OMEGA]])
    }

    fn scales(params: &PressureJointParams, inputs: &RotaryInputs) -> ReducedState {
        let s = valve::state_scales(&joint_valve(params, inputs));
        [s[valve::P_R], s[valve::X_S], s[valve::P_1], s[valve::P_2], 1.0, 1.0]
    }

    type Prepared<'a> = JointValve<'a>;
    fn prepare<'a>(params: &'a PressureJointParams, inputs: &RotaryInputs) -> JointValve<'a> {
        prepare(params, inputs)
    }

    fn rhs_prepared(jv: &JointValve, y: &ReducedState) -> ReducedState {
        evaluate_reduced::<false>(jv, y).dy
    }

    /// Analytic: the valve's derivatives from `reduced_valve`, the chambers' and the
    /// vane's as the flow joint has them (a test compares them with central differences).
    fn rhs_and_jacobian_prepared(jv: &JointValve, y: &ReducedState) -> (ReducedState, [ReducedState; PressureRotaryReduced::N]) {
        use PressureRotaryReduced as S;
        let ev = evaluate_reduced::<true>(jv, y);
        let (d, c_l) = (jv.p.actuator.d, jv.p.actuator.c_l);
        let [a, b] = &ev.chambers;
        let mut jac = [[0.0; S::N]; S::N];
        let valve = &ev.valve.jacobian;
        for (k, col) in [S::P_MEAN, S::X_S, S::P_A, S::P_B].into_iter().enumerate() {
            jac[S::P_MEAN][col] = valve[0][k];
            jac[S::X_S][col] = valve[1][k];
            jac[S::P_A][col] = a.d_inflow * valve[2][k];
            jac[S::P_B][col] = b.d_inflow * valve[3][k];
        }
        // the leakage C_L (p_A - p_B) leaves A for B, the bulk modulus varies with pressure
        jac[S::P_A][S::P_A] += -a.d_inflow * c_l + a.d_pressure;
        jac[S::P_A][S::P_B] += a.d_inflow * c_l;
        jac[S::P_B][S::P_A] += b.d_inflow * c_l;
        jac[S::P_B][S::P_B] += -b.d_inflow * c_l + b.d_pressure;
        // V_A grows with theta by D, V_B shrinks; the vane displaces D omega out of A into B
        jac[S::P_A][S::THETA] = a.d_volume * d;
        jac[S::P_B][S::THETA] = -b.d_volume * d;
        jac[S::P_A][S::OMEGA] = -a.d_inflow * d;
        jac[S::P_B][S::OMEGA] = b.d_inflow * d;
        jac[S::THETA][S::OMEGA] = 1.0;
        let [dp_a, dp_b, dtheta, domega] = ev.vane.d_acceleration;
        jac[S::OMEGA] = [0.0, 0.0, dp_a, dp_b, dtheta, domega];
        (ev.dy, jac)
    }

    fn project(p: &PressureJointParams, y: &mut ReducedState) {
        for i in [Self::P_MEAN, Self::P_A, Self::P_B] {
            y[i] = chamber::floor(&p.fluid, y[i]);
        }
    }

    fn state_outputs(_: &Self::Params, _: &Self::Inputs, y: &ReducedState) -> RotaryOutputs {
        RotaryOutputs { x_s: y[Self::X_S], ..RotaryOutputs::of_states(y[Self::P_A], y[Self::P_B], y[Self::THETA], y[Self::OMEGA]) }
    }

    fn outputs(p: &PressureJointParams, inp: &RotaryInputs, y: &ReducedState) -> RotaryOutputs {
        let ReducedEval { valve: rv, flows, vane, .. } = evaluate_reduced::<false>(&prepare(p, inp), y);
        let [p_a, p_b, theta, omega] = [y[Self::P_A], y[Self::P_B], y[Self::THETA], y[Self::OMEGA]];
        joint_outputs(p, &flows, rv.q_ports, vane.tau_fric, [p_a, p_b, theta, omega], y[Self::X_S], rv.p_pilot[0] - rv.p_pilot[1])
    }
}

/// The pressure joints' nominals: the valve's state scales with its pressures about p_S,
/// the vane's about the stroke and 1 rad/s (a pressure-control valve has no no-load speed
/// of its own).
fn pressure_nominals(p: &PressureJointParams, inputs: &RotaryInputs) -> (valve::State, [f64; 4]) {
    let mut s = valve::state_scales(&joint_valve(p, inputs));
    for k in [valve::P_R, valve::P_L, valve::P_1, valve::P_2] {
        s[k] = inputs.p_s;
    }
    (s, p.vane_nominals(inputs.p_s, 1.0))
}

/// What the pressure joints take of the rotary layout alike.
macro_rules! pressure_continuous {
    ($assembly:ty, $slots:expr, $floors:expr, $nominals:expr $(, $extra:item)*) => {
        impl Continuous<{ <$assembly>::N }> for $assembly {
            const LAYOUT: &'static Layout = &states::LAYOUT;
            const SLOTS: [usize; <$assembly>::N] = $slots;
            const INPUTS: &'static [&'static str] = rotary::INPUTS;
            const FLOORS: &'static [usize] = $floors;

            fn input_values(inputs: &RotaryInputs) -> [f64; MAX_INPUTS] {
                inputs.values()
            }
            fn with_input_values(_: &RotaryInputs, values: &[f64; MAX_INPUTS]) -> RotaryInputs {
                RotaryInputs::from_values(values)
            }
            fn nominals(p: &PressureJointParams, inputs: &RotaryInputs) -> [f64; <$assembly>::N] {
                let (valve, vane) = pressure_nominals(p, inputs);
                $nominals(valve, vane)
            }
            fn vapour_pressure(p: &PressureJointParams) -> f64 {
                p.fluid.p_vap
            }
            fn stops(p: &PressureJointParams) -> (f64, f64) {
                p.stops()
            }
            fn position_limits(p: &PressureJointParams) -> (f64, f64) {
                p.actuator.volume_limits()
            }
            $($extra)*
        }
    };
}

pressure_continuous!(
    PressureRotary,
    [states::X_F, states::V_F, states::P_R, states::P_L, states::X_S, states::V_S, states::P_A, states::P_B, states::THETA, states::OMEGA],
    &[PressureRotary::P_R, PressureRotary::P_L, PressureRotary::P_A, PressureRotary::P_B],
    |s: valve::State, [_, _, theta, omega]: [f64; 4]| [s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], theta, omega],
    /// Central differences: an importer's directional derivatives need more digits than the
    /// forward ones the own integrator's Newton iteration does with.
    fn state_jacobian(jv: &JointValve, y: &State) -> [State; PressureRotary::N] {
        let s = &jv.scales;
        valve::fd_jacobian(|y| evaluate(jv, y).dy, y, &[s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], 1.0, 1.0], None)
    }
);
pressure_continuous!(
    PressureRotaryReduced,
    [states::P_MEAN, states::X_S, states::P_A, states::P_B, states::THETA, states::OMEGA],
    &[PressureRotaryReduced::P_MEAN, PressureRotaryReduced::P_A, PressureRotaryReduced::P_B],
    |s: valve::State, [_, _, theta, omega]: [f64; 4]| [s[valve::P_R], s[valve::X_S], s[valve::P_1], s[valve::P_2], theta, omega]
);

#[cfg(test)]
mod continuous_tests {
    use super::*;
    use crate::joints::continuous::tests::jacobian_error;
    use crate::joints::model::ModelAssembly;
    use crate::joints::rotary_model::RotaryModel;
    use crate::joints::Motion;
    use rand::{Rng, SeedableRng};

    fn inputs(rng: &mut impl Rng) -> RotaryInputs {
        RotaryInputs { u: 0.0, i_ma: rng.random_range(-12.0..12.0), tau_ext: rng.random_range(-500.0..500.0), p_s: 211e5, p_t: 1e5 }
    }

    fn motion(rng: &mut impl Rng, on: bool) -> Option<Motion> {
        on.then(|| Motion { position: rng.random_range(-2.0..2.0), velocity: rng.random_range(-3.0..3.0) })
    }

    fn vane(rng: &mut impl Rng, x: &mut [f64]) {
        x[states::P_A] = rng.random_range(1e5..2.1e7);
        x[states::P_B] = rng.random_range(1e5..2.1e7);
        x[states::THETA] = rng.random_range(-2.5..2.5);
        x[states::OMEGA] = rng.random_range(-5.0..5.0);
    }

    /// Random states about the start (the pilot stage near its balance, the spool inside
    /// its travel), the chambers over the supply range.
    #[test]
    fn reduced_jacobian_matches_central_differences() {
        for (seed, on) in [(3, false), (4, true)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let params = PressureRotaryReduced::params_of(&RotaryModel::default());
            let mut j = ReducedPressureJoint::new(params, inputs(&mut rng), &RotaryInitial::default(), 1e-6, 0.0).unwrap();
            j.motion = motion(&mut rng, on);
            let (x_o, p_mean) = (j.params.valve.x_o, j.state.y[PressureRotaryReduced::P_MEAN]);
            let error = jacobian_error(&j, 1000, seed, |rng, x| {
                x[states::P_MEAN] = p_mean * rng.random_range(0.8..1.2);
                x[states::X_S] = x_o * rng.random_range(-3.0..3.0);
                vane(rng, x);
            });
            assert!(error < 1e-5, "motion {on}: relative error {error:e}");
        }
    }

    #[test]
    fn full_jacobian_matches_central_differences() {
        for (seed, on) in [(5, false), (6, true)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let model = RotaryModel { pilot_model: crate::joints::rotary_model::PilotModel::Full, ..RotaryModel::default() };
            let mut j = PressureJoint::new(PressureRotary::params_of(&model), inputs(&mut rng), &RotaryInitial::default(), 1e-6, 0.0).unwrap();
            j.motion = motion(&mut rng, on);
            let (x_fo, x_o, y0) = (j.params.valve.x_fo, j.params.valve.x_o, j.state.y);
            let error = jacobian_error(&j, 1000, seed, |rng, x| {
                x[states::X_F] = x_fo * rng.random_range(-0.5..0.5);
                x[states::V_F] = x_fo * rng.random_range(-100.0..100.0);
                x[states::P_R] = y0[PressureRotary::P_R] * rng.random_range(0.8..1.2);
                x[states::P_L] = y0[PressureRotary::P_L] * rng.random_range(0.8..1.2);
                x[states::X_S] = x_o * rng.random_range(-3.0..3.0);
                x[states::V_S] = x_o * rng.random_range(-100.0..100.0);
                vane(rng, x);
            });
            assert!(error < 1e-5, "motion {on}: relative error {error:e}");
        }
    }
}
