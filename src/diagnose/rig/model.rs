//! The rig bench's one door to the joint model: parameter fields, state indices, the joint
//! being simulated and the model's right-hand side. Everything else in the rig bench goes
//! through these functions (and the candidate effects' `apply`), so a change of the model
//! layer is met here.

use super::closure::{self, Equation, Held, Term};
use super::effects::RotaryEffect;
use super::equations::{sparse_hint, EquationResiduals};
use super::setup::Wiring;
use super::{Nuisance, Rig, RigJoint, WindowSimulation, Stopped};
use crate::diagnose::pipeline::Fitted;
use crate::diagnose::recording_reader::Rotary;
use crate::joints::flow_rotary::{FlowJointParams as Params, FlowRotary};
use crate::joints::rotary::{RotaryInitial, RotaryInputs, RotaryOutputs, Supply};
use crate::joints::{Assembly, Joint};
use crate::physics::{chamber, ParamError};
use serde::{Deserialize, Serialize};
use crate::physics::flow_valve::metered_flows;

impl RigJoint for Rotary {
    type Params = Params;
    type Effect = RotaryEffect;
    type Model = ClosedParams;
    type Closure = Option<Term>;
    /// Load inertia J (within 10 %) and bulk modulus beta (within 15 %).
    const NUISANCE: &'static [Nuisance] = &[Nuisance { name: "J", unit: "kg.m2", band: 0.10, scale: 1e-3 }, Nuisance { name: "beta", unit: "Pa", band: 0.15, scale: 1e6 }];

    fn nuisance(p: &Params) -> Vec<f64> {
        vec![p.load.j, p.fluid.beta]
    }

    fn set_nuisance(p: &mut Params, values: &[f64]) {
        p.load.j = values[0];
        p.fluid.beta = values[1];
    }

    fn spool_dynamics(p: &Params) -> [f64; 3] {
        [p.valve.f_n, p.valve.zeta, p.valve.u_0]
    }

    fn state_index(signal: &str) -> usize {
        match signal {
            "theta" => FlowRotary::THETA,
            "omega" => FlowRotary::OMEGA,
            "p_A" => FlowRotary::P_A,
            "p_B" => FlowRotary::P_B,
            other => unreachable!("no state for signal {other}"),
        }
    }

    fn closure_steps(closure: &Option<Term>) -> Vec<f64> {
        closure.iter().flat_map(|t| t.coefs.iter().map(|_| t.step)).collect()
    }

    fn model(params: Params, closure: &Option<Term>, g: &[f64]) -> ClosedParams {
        let term = closure.as_ref().map(|t| Term { coefs: g[g.len() - t.coefs.len()..].to_vec(), ..t.clone() });
        ClosedParams { joint: params, term }
    }

    fn params(model: &ClosedParams) -> &Params {
        &model.joint
    }

    fn closure_name(closure: &Option<Term>) -> Option<String> {
        closure.as_ref().map(|t| t.equation.name())
    }

    const MECHANICS: &'static str = "mechanics";
    const MOTION: [&'static str; 3] = ["moving in + direction", "moving in - direction", "near-zero velocity"];
    const POSITION_SENSOR: [&'static str; 2] = ["angle sensor", "the resolver's direction"];

    fn rates(p: &Params, supply: Supply, u: f64, tau_ext: f64, spool: [f64; 2], measured: [f64; 4]) -> [f64; 3] {
        rates(p, supply, u, tau_ext, spool, measured)
    }

    fn inertia(p: &Params) -> f64 {
        p.load.j
    }

    fn vapour_pressure(p: &Params) -> f64 {
        p.fluid.p_vap
    }

    fn continuity_residuals(p: &Params, theta: f64, pressures: [f64; 2], measured_rates: [f64; 2], model_rates: [f64; 2]) -> [f64; 2] {
        continuity_residuals(p, theta, pressures, measured_rates, model_rates)
    }

    fn regime_words(_: &Params, _: &EquationResiduals, _: std::ops::Range<usize>) -> Vec<&'static str> {
        vec![]
    }

    fn position_wirings(_: &Params) -> Vec<Wiring<Rotary>> {
        vec![Wiring {
            what: "the angle sensor counts the other way (theta reversed)".into(),
            check: "the resolver's direction and the sign of theta (and omega) in the logger",
            apply: Box::new(|r| {
                r.position.iter_mut().for_each(|t| *t = -*t);
                if let Some(omega) = &mut r.velocity {
                    omega.iter_mut().for_each(|w| *w = -*w);
                }
            }),
            continuity_only: false,
            better_by: super::setup::BETTER_BY,
            confirmed_by_fit: false,
        }]
    }

    /// The rotary rig's other presets are told apart by the search (a nuisance at its bound,
    /// the step budget).
    fn preset_warnings(_: &Rig<'_>) -> Vec<String> {
        vec![]
    }

    fn close(rig: &Rig<'_>, final_model: &Fitted<RotaryEffect>) -> Option<closure::Closure> {
        closure::close(rig, final_model)
    }

    fn hint(eq: &EquationResiduals, sigmas: &[f64; 3], p: &Params) -> Option<String> {
        Some(sparse_hint(eq, sigmas, p))
    }

    fn simulate(
        rig: &Rig<'_>,
        model: &ClosedParams,
        spool: &[[f64; 2]],
        (a, b): (usize, usize),
        local: &[f64],
        budget: u64,
        visit: &mut dyn FnMut(usize, &dyn Fn(usize) -> f64),
    ) -> WindowSimulation {
        let rec = rig.rec;
        let Some(mut sim) = Simulation::from_state(model, rig.supply, spool[a], local, rig.settings.rtol, rec.time[a]) else {
            return WindowSimulation { steps: 0, stopped: Some(Stopped::Failed) };
        };
        for k in a..b {
            if k > a {
                let failed = match rig.settings.hold.pieces(&rec.time, &rec.u, k - 1) {
                    None => sim.advance_to(rec.time[k]).is_err(),
                    Some(pieces) => pieces.into_iter().any(|(end, u)| {
                        sim.hold(u, rec.load.as_ref().map_or(0.0, |t| t[k - 1]));
                        sim.advance_to(end).is_err()
                    }),
                };
                let over = sim.steps() > budget;
                if failed || over {
                    return WindowSimulation { steps: sim.steps(), stopped: Some(if failed { Stopped::Failed } else { Stopped::OverBudget }) };
                }
            }
            visit(k, &|index| sim.measured(index));
            sim.hold(rec.u[k], rec.load.as_ref().map_or(0.0, |t| t[k]));
            if model.term.is_some() {
                sim.hold_context(closure::held_at(rec, k));
            }
        }
        WindowSimulation { steps: sim.steps(), stopped: None }
    }
}

/// The flow joint with a closure term (physics beyond the library, `closure.rs`) added to
/// its right-hand side: a torque on the vane, a flow into a chamber or the valve's metered
/// flow. Without a term it is the flow joint itself. `src/joints/` stays untouched: the term
/// wraps the assembly's rhs and Jacobian.
#[derive(Debug, Clone, PartialEq)]
pub struct Closed;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedParams {
    pub joint: Params,
    pub term: Option<Term>,
}

/// The joint's inputs and what a term reads besides the state (time, delayed command).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClosedInputs {
    pub joint: RotaryInputs,
    pub held: Held,
}

type State = [f64; FlowRotary::N];

/// What a dynamic term adds to the rates at state `y`.
fn added_rates(p: &ClosedParams, held: &Held, y: &State) -> State {
    let mut f = [0.0; FlowRotary::N];
    let Some(term) = &p.term else { return f };
    let (v_a, v_b) = p.joint.actuator.volumes(y[FlowRotary::THETA]);
    let into = |pressure: f64, volume: f64, q: f64| chamber::continuity(&p.joint.fluid, pressure, volume, q).rate;
    match term.equation {
        Equation::Torque => f[FlowRotary::OMEGA] = term.value(y, held) / p.joint.load.j,
        Equation::ChamberA => f[FlowRotary::P_A] = into(y[FlowRotary::P_A], v_a, term.value(y, held)),
        Equation::ChamberB => f[FlowRotary::P_B] = into(y[FlowRotary::P_B], v_b, term.value(y, held)),
        Equation::Valve => {
            let q = term.value(y, held);
            f[FlowRotary::P_A] = into(y[FlowRotary::P_A], v_a, q);
            f[FlowRotary::P_B] = into(y[FlowRotary::P_B], v_b, -q);
        }
        Equation::Sensor(_) => {}
    }
    f
}

/// Central-difference steps of the states a term reads (spool velocity: none).
const TERM_STEPS: [(usize, f64); 5] = [(FlowRotary::X_V, 1e-7), (FlowRotary::P_A, 10.0), (FlowRotary::P_B, 10.0), (FlowRotary::THETA, 1e-7), (FlowRotary::OMEGA, 1e-7)];

impl Assembly<{ FlowRotary::N }> for Closed {
    type Params = ClosedParams;
    type Inputs = ClosedInputs;
    type Initial = RotaryInitial;
    type Outputs = RotaryOutputs;
    const STATE_NAMES: [&'static str; FlowRotary::N] = FlowRotary::STATE_NAMES;
    const POSITION: usize = FlowRotary::POSITION;
    const VELOCITY: usize = FlowRotary::VELOCITY;
    const INITIAL_STEP: f64 = FlowRotary::INITIAL_STEP;

    fn validate(p: &ClosedParams, inputs: &ClosedInputs) -> Result<(), ParamError> {
        FlowRotary::validate(&p.joint, &inputs.joint)
    }
    fn initial_state(p: &ClosedParams, inputs: &ClosedInputs, init: &RotaryInitial) -> Result<State, ParamError> {
        FlowRotary::initial_state(&p.joint, &inputs.joint, init)
    }
    fn scales(p: &ClosedParams, inputs: &ClosedInputs) -> State {
        FlowRotary::scales(&p.joint, &inputs.joint)
    }
    type Prepared<'a> = (&'a ClosedParams, ClosedInputs);
    fn prepare<'a>(params: &'a ClosedParams, inputs: &ClosedInputs) -> Self::Prepared<'a> {
        (params, *inputs)
    }

    fn rhs_prepared(&(p, ref inputs): &Self::Prepared<'_>, y: &State) -> State {
        let mut f = FlowRotary::rhs(&p.joint, &inputs.joint, y);
        if p.term.is_some() {
            f.iter_mut().zip(added_rates(p, &inputs.held, y)).for_each(|(a, b)| *a += b);
        }
        f
    }
    /// The term's derivative by central differences: its features are products of smooth
    /// functions, cheap beside the assembly's own evaluation.
    fn rhs_and_jacobian_prepared(&(p, ref inputs): &Self::Prepared<'_>, y: &State) -> (State, [State; FlowRotary::N]) {
        let (mut f, mut jac) = FlowRotary::rhs_and_jacobian(&p.joint, &inputs.joint, y);
        if p.term.is_some() {
            f.iter_mut().zip(added_rates(p, &inputs.held, y)).for_each(|(a, b)| *a += b);
            for (j, h) in TERM_STEPS {
                let (mut up, mut down) = (*y, *y);
                up[j] += h;
                down[j] -= h;
                let (fu, fd) = (added_rates(p, &inputs.held, &up), added_rates(p, &inputs.held, &down));
                for i in 0..FlowRotary::N {
                    jac[i][j] += (fu[i] - fd[i]) / (2.0 * h);
                }
            }
        }
        (f, jac)
    }
    fn project(p: &ClosedParams, y: &mut State) {
        FlowRotary::project(&p.joint, y)
    }
    fn outputs(p: &ClosedParams, inputs: &ClosedInputs, y: &State) -> RotaryOutputs {
        FlowRotary::outputs(&p.joint, &inputs.joint, y)
    }
}

/// The joint simulated from a given state, with the recorded command held between samples.
pub struct Simulation(Joint<Closed, { FlowRotary::N }>);

impl Simulation {
    /// From spool position and velocity `spool` and `[theta, omega, p_A, p_B]`.
    pub fn from_state(params: &ClosedParams, supply: Supply, spool: [f64; 2], local: &[f64], rtol: f64, t0: f64) -> Option<Simulation> {
        let init = RotaryInitial { x_v: spool[0], p_a: Some(local[2]), p_b: Some(local[3]), theta: local[0], omega: local[1] };
        let inputs = ClosedInputs { joint: RotaryInputs::new(0.0, 0.0, supply), held: Held::default() };
        let mut joint = Joint::new(params.clone(), inputs, &init, rtol, t0).ok()?;
        joint.state.y[FlowRotary::V_V] = spool[1];
        Some(Simulation(joint))
    }

    /// At rest at `theta`, the spool centred and the chambers balanced.
    pub fn at_rest(params: ClosedParams, supply: Supply, theta: f64, rtol: f64) -> Result<Simulation, String> {
        let init = RotaryInitial { theta, ..Default::default() };
        let inputs = ClosedInputs { joint: RotaryInputs::new(0.0, 0.0, supply), held: Held::default() };
        Joint::new(params, inputs, &init, rtol, 0.0).map(Simulation).map_err(|e| e.to_string())
    }

    pub fn advance_to(&mut self, t: f64) -> Result<(), String> {
        self.0.advance_to(t).map_err(|e| e.to_string())
    }

    /// The integrator's steps so far, accepted and rejected: the simulation's work.
    pub fn steps(&self) -> u64 {
        self.0.stats.accepted + self.0.stats.rejected
    }

    /// The signal `index` (from `state_index`) of the current state.
    pub fn signal(&self, index: usize) -> f64 {
        self.0.state.y[index]
    }

    /// The signal `index` as its sensor reads it: with a sensor term on it, the term added.
    pub fn measured(&self, index: usize) -> f64 {
        let y = &self.0.state.y;
        match &self.0.params.term {
            Some(term) if term.equation == Equation::Sensor(index) => {
                y[index] + term.value(y, &Held { t: self.0.state.t, ..self.0.inputs.held })
            }
            _ => y[index],
        }
    }

    pub fn hold(&mut self, u: f64, tau_ext: f64) {
        self.0.inputs.joint.u = u;
        self.0.inputs.joint.tau_ext = tau_ext;
    }

    /// What a closure term reads besides the state, held until the next sample.
    pub fn hold_context(&mut self, held: Held) {
        self.0.inputs.held = held;
    }

    /// Flow the valve would draw from its P port at pressure `p_s` in the current state [m3/s].
    pub fn supply_flow(&self, p_s: f64) -> f64 {
        let y = &self.0.state.y;
        let f = metered_flows(&self.0.params.joint.valve, y[FlowRotary::X_V], p_s, self.0.inputs.joint.p_t, y[FlowRotary::P_A], y[FlowRotary::P_B]);
        f.q_pa + f.q_pb
    }

    /// Holds the pressure at the valve's P port (a generated rig's supply line).
    pub fn set_supply_pressure(&mut self, p_s: f64) {
        self.0.inputs.joint.p_s = p_s;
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
