//! The linear joint of seed 000 §5: a flow servovalve fed through the supply passive jack
//! drives a single-rod primary jack that moves the joint's section, with the passive jacks'
//! volumes, pressure force and friction on it. Seven states: spool (x_v, v_v), chambers
//! (p_A cap side, p_B rod side), the supply node after the passive jack (p_Sv), the
//! section (x, v). x = 0 at full retraction; positive u extends.

use super::rotary::Supply;
use super::continuous::{AsContinuous, Continuous, ContinuousJoint, Layout, MAX_INPUTS};
use super::{Assembly, Joint};
use crate::physics::chamber::{self, continuity, continuity_with_store, FluidParams};
use crate::physics::cylinder::CylinderParams;
use crate::physics::end_stop::LinearEndStopParams;
use crate::physics::flow_valve::{metered_flows, FlowValveParams, MeteredFlows};
use crate::physics::linear_friction::LinearFrictionParams;
use crate::physics::linear_load::LinearLoadParams;
use crate::physics::param::{BoundRow, ParamError, Parameters};
use crate::physics::passive_jack::PassiveJackParams;
use crate::physics::supply_line::SupplyLineParams;
use serde::{Deserialize, Serialize};

/// The linear joint's parameters, one group per element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearParams {
    pub valve: FlowValveParams,
    pub cylinder: CylinderParams,
    pub passive: PassiveJackParams,
    pub supply: SupplyLineParams,
    pub fluid: FluidParams,
    pub load: LinearLoadParams,
    pub friction: LinearFrictionParams,
    pub stop: LinearEndStopParams,
}

impl Default for LinearParams {
    /// Preset `cea_linear_with_passive`: the element defaults but the valve's.
    fn default() -> Self {
        LinearParams {
            valve: linear_valve(),
            cylinder: CylinderParams::default(),
            passive: PassiveJackParams::default(),
            supply: SupplyLineParams::default(),
            fluid: FluidParams::default(),
            load: LinearLoadParams::default(),
            friction: LinearFrictionParams::default(),
            stop: LinearEndStopParams::default(),
        }
    }
}

/// The servovalve of the linear joint (docs/linear-joint.md): rated flow sized so that the
/// extension saturates near 0.8 m/s at 210 bar against Table 4's friction.
pub fn linear_valve() -> FlowValveParams {
    FlowValveParams { q_rated: 68.0e-3 / 60.0, f_n: 50.0, x_leak: 0.005, ..FlowValveParams::default() }
}

impl Parameters for LinearParams {
    fn rows() -> Vec<BoundRow<Self>> {
        let mut rows: Vec<BoundRow<Self>> = BoundRow::of_group(|p: &Self| &p.valve, |p| &mut p.valve).collect();
        rows.extend(BoundRow::of_group(|p: &Self| &p.cylinder, |p| &mut p.cylinder));
        rows.extend(BoundRow::of_group(|p: &Self| &p.passive, |p| &mut p.passive));
        rows.extend(BoundRow::of_group(|p: &Self| &p.supply, |p| &mut p.supply));
        rows.extend(BoundRow::of_group(|p: &Self| &p.fluid, |p| &mut p.fluid));
        rows.extend(BoundRow::of_group(|p: &Self| &p.load, |p| &mut p.load));
        rows.extend(BoundRow::of_group(|p: &Self| &p.friction, |p| &mut p.friction));
        rows.extend(BoundRow::of_group(|p: &Self| &p.stop, |p| &mut p.stop));
        rows
    }
}

impl LinearParams {
    /// Every row in range and the cross-checks the rows cannot make.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        self.check_geometry()
    }

    /// A rod makes the annulus no larger than the piston.
    pub fn check_geometry(&self) -> Result<(), ParamError> {
        let c = &self.cylinder;
        if c.a_b > c.a_a {
            return Err(ParamError::OutOfRange { name: "cylinder.A_B".into(), value: c.a_b, allowed: format!("<= cylinder.A_A = {} m2 (the rod side is the annulus)", c.a_a) });
        }
        Ok(())
    }

    /// Fluid volume of the supply node at extension x (line and supply passive jack).
    pub fn supply_volume(&self, x: f64) -> f64 {
        self.supply.v_line + self.passive.supply_volume(x)
    }

    /// Constant forces on the section at rest, resisting extension: gravity and offset
    /// less the passive jacks' pressure force at p_Sv, p_T.
    pub fn resisting_force_at_rest(&self, p_sv: f64, p_t: f64) -> f64 {
        self.load.gravity() + self.load.f_offset - self.passive.force(p_sv, p_t).0
    }
}

/// Inputs of the linear joint, held over an interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearInputs {
    pub u: f64,
    pub f_ext: f64,
    pub p_s: f64,
    pub p_t: f64,
}

impl LinearInputs {
    pub fn supply(&self) -> Supply {
        Supply { p_s: self.p_s, p_t: self.p_t }
    }

    pub fn with_supply(self, supply: Supply) -> Self {
        LinearInputs { p_s: supply.p_s, p_t: supply.p_t, ..self }
    }
}

/// Start values; `None` pressures mean the balance at rest ([`LinearInitial::pressures`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LinearInitial {
    pub x_v: f64,
    pub p_a: Option<f64>,
    pub p_b: Option<f64>,
    pub p_sv: Option<f64>,
    pub x: f64,
    pub v: f64,
}

impl LinearInitial {
    /// Start pressures: p_Sv at the supply; p_B at (p_S + p_T)/2 and p_A holding the
    /// section at rest against the constant forces (a differential cylinder with both
    /// chambers at one pressure would push). Clamped to the supply range.
    pub fn pressures(&self, p: &LinearParams, inputs: &LinearInputs) -> (f64, f64, f64) {
        let p_sv = self.p_sv.unwrap_or(inputs.p_s);
        let p_b = self.p_b.unwrap_or(0.5 * (inputs.p_s + inputs.p_t));
        let c = &p.cylinder;
        let resisting = p.resisting_force_at_rest(p_sv, inputs.p_t) - inputs.f_ext;
        let p_a = self.p_a.unwrap_or_else(|| ((resisting + c.a_b * p_b) / c.a_a).clamp(inputs.p_t, inputs.p_s));
        (p_a, p_b, p_sv)
    }
}

/// Everything the linear joint reports.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LinearOutputs {
    pub x: f64,
    pub v: f64,
    pub p_a: f64,
    pub p_b: f64,
    pub p_sv: f64,
    /// Spool position seen by the metering edges.
    pub x_v: f64,
    /// Primary jack's force A_A p_A - A_B p_B, extending.
    pub f_hyd: f64,
    /// Friction of primary jack and passive jacks, resisting motion.
    pub f_fric: f64,
    /// Net valve flows into chambers A and B.
    pub q_a: f64,
    pub q_b: f64,
    /// Flow from the power pack into the supply node.
    pub q_s: f64,
    /// Flow the valve draws from the supply node.
    pub q_p: f64,
    /// Flow into the tank: valve return and relief, less the return jack's draw.
    pub q_t: f64,
    /// Cross-piston leakage A -> B.
    pub q_l: f64,
    /// Relief flow from the supply node to the tank.
    pub q_relief: f64,
}

pub type LinearJoint = Joint<LinearAssembly, { LinearAssembly::N }>;

/// The assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearAssembly;

/// Names of the linear joint's presets, the default first.
pub const LINEAR_PRESETS: &[&str] = &["cea_linear_with_passive", "cea_linear_without_passive"];

/// Supply of both presets: the power pack's 210 bar gauge.
pub const LINEAR_SUPPLY: Supply = Supply { p_s: 211e5, p_t: 1e5 };

impl LinearAssembly {
    pub const N: usize = 7;
    pub const X_V: usize = 0;
    pub const V_V: usize = 1;
    pub const P_A: usize = 2;
    pub const P_B: usize = 3;
    pub const P_SV: usize = 4;
    pub const X: usize = 5;
    pub const V: usize = 6;

    /// A preset's parameters and supply (docs/linear-joint.md).
    pub fn preset(name: &str) -> Option<(LinearParams, Supply)> {
        let mut params = LinearParams::default();
        match name {
            "cea_linear_with_passive" => {}
            "cea_linear_without_passive" => {
                // the supply straight to the valve: no passive-jack volume, force or friction,
                // nothing to compensate
                params.passive = PassiveJackParams { a_s: 0.0, a_r: 0.0, v_0: 0.0, b_v: 0.0, f_c: 0.0 };
                params.supply.v_acc = 0.0;
                params.load.f_offset = -378.0;
            }
            _ => return None,
        }
        Some((params, LINEAR_SUPPLY))
    }
}

type State = [f64; LinearAssembly::N];

/// Shared intermediate quantities of one evaluation (right-hand side, Jacobian, outputs).
struct Eval {
    flows: MeteredFlows,
    chamber_a: chamber::Continuity,
    chamber_b: chamber::Continuity,
    node: chamber::Continuity,
    /// Pump inflow and its d/dp_Sv; relief flow and its d/dp_Sv.
    inflow: (f64, f64),
    relief: (f64, f64),
    acceleration: f64,
    /// d(acceleration)/d(p_A, p_B, p_Sv, x, v).
    d_acceleration: [f64; 5],
    f_fric: f64,
}

#[inline(always)]
fn evaluate(p: &LinearParams, inp: &LinearInputs, y: &State) -> Eval {
    use LinearAssembly as S;
    let (p_a, p_b, p_sv, x, v) = (y[S::P_A], y[S::P_B], y[S::P_SV], y[S::X], y[S::V]);
    let c = &p.cylinder;
    let flows = metered_flows(&p.valve, y[S::X_V], p_sv, inp.p_t, p_a, p_b);
    let (q_a, q_b) = flows.net();
    let (net_a, net_b) = c.chamber_inflows(q_a, q_b, p_a, p_b, v);
    let (v_a, v_b) = c.volumes(x);

    let (q_in, _, dq_in) = p.supply.inflow(inp.p_s, p_sv);
    let relief = p.supply.relief(p_sv);
    let net_s = q_in - (flows.q_pa + flows.q_pb) - relief.0 - p.passive.a_s * v;
    let node = continuity_with_store(&p.fluid, p_sv, p.supply_volume(x), net_s, p.supply.accumulator_compliance(p_sv));

    let (f_f, df_f) = p.friction.force(v);
    let (f_pf, df_pf) = p.passive.friction(v, p.friction.v_reg);
    let (f_pj, df_pj) = p.passive.force(p_sv, inp.p_t);
    let (f_stop, df_stop) = p.stop.force(x, v, c.stroke);
    let force = c.force(p_a, p_b) + f_pj - f_f - f_pf - p.load.gravity() - p.load.f_offset + inp.f_ext + f_stop;
    let m = p.load.m;
    Eval {
        flows,
        chamber_a: continuity(&p.fluid, p_a, v_a, net_a),
        chamber_b: continuity(&p.fluid, p_b, v_b, net_b),
        node,
        inflow: (q_in, dq_in),
        relief,
        acceleration: force / m,
        d_acceleration: [c.a_a / m, -c.a_b / m, df_pj / m, df_stop[0] / m, (-df_f - df_pf + df_stop[1]) / m],
        f_fric: f_f + f_pf,
    }
}

impl Assembly<{ LinearAssembly::N }> for LinearAssembly {
    type Params = LinearParams;
    type Inputs = LinearInputs;
    type Initial = LinearInitial;
    type Outputs = LinearOutputs;
    const STATE_NAMES: [&'static str; LinearAssembly::N] = ["x_v", "v_v", "p_A", "p_B", "p_Sv", "x", "v"];
    const POSITION: usize = LinearAssembly::X;
    const VELOCITY: usize = LinearAssembly::V;
    const INITIAL_STEP: f64 = 1e-5;

    fn validate(params: &LinearParams, inputs: &LinearInputs) -> Result<(), ParamError> {
        params.validate()?;
        inputs.supply().validate(params.fluid.p_vap)
    }

    fn initial_state(params: &LinearParams, inputs: &LinearInputs, init: &LinearInitial) -> Result<State, ParamError> {
        let (p_a, p_b, p_sv) = init.pressures(params, inputs);
        Ok([init.x_v, 0.0, p_a, p_b, p_sv, init.x, init.v])
    }

    fn scales(params: &LinearParams, _: &LinearInputs) -> State {
        [1.0, params.valve.omega_n(), 1e5, 1e5, 1e5, 0.1, 0.1]
    }

    // Nothing of the linear joint is worth deriving once per interval: its evaluations are cheap.
    type Prepared<'a> = (&'a LinearParams, LinearInputs);
    fn prepare<'a>(params: &'a LinearParams, inputs: &LinearInputs) -> Self::Prepared<'a> {
        (params, *inputs)
    }

    fn rhs_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> State {
        let ev = evaluate(p, inp, y);
        let [dx, dv] = p.valve.spool_rates(inp.u, y[Self::X_V], y[Self::V_V]);
        [dx, dv, ev.chamber_a.rate, ev.chamber_b.rate, ev.node.rate, y[Self::V], ev.acceleration]
    }

    fn rhs_and_jacobian_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> (State, [State; LinearAssembly::N]) {
        use LinearAssembly as S;
        let ev = evaluate(p, inp, y);
        let [dx, dv] = p.valve.spool_rates(inp.u, y[S::X_V], y[S::V_V]);
        let f = [dx, dv, ev.chamber_a.rate, ev.chamber_b.rate, ev.node.rate, y[S::V], ev.acceleration];

        let mut jac = [[0.0; S::N]; S::N];
        let spool = p.valve.spool_jacobian();
        jac[S::X_V][S::X_V..=S::V_V].copy_from_slice(&spool[0]);
        jac[S::V_V][S::X_V..=S::V_V].copy_from_slice(&spool[1]);

        // chamber rows: d(inflow) from the valve (through p_Sv too), the leakage and the
        // displacement; the volume through x
        let c = &p.cylinder;
        let fl = &ev.flows;
        let (ca, cb, cs) = (&ev.chamber_a, &ev.chamber_b, &ev.node);
        let row = &mut jac[S::P_A];
        row[S::X_V] = ca.d_inflow * fl.dq_a[0];
        row[S::P_A] = ca.d_inflow * (fl.dq_a[1] - c.c_l) + ca.d_pressure;
        row[S::P_B] = ca.d_inflow * c.c_l;
        row[S::P_SV] = ca.d_inflow * fl.dq_a_dps;
        row[S::X] = ca.d_volume * c.a_a;
        row[S::V] = -ca.d_inflow * c.a_a;
        let row = &mut jac[S::P_B];
        row[S::X_V] = cb.d_inflow * fl.dq_b[0];
        row[S::P_A] = cb.d_inflow * c.c_l;
        row[S::P_B] = cb.d_inflow * (fl.dq_b[1] - c.c_l) + cb.d_pressure;
        row[S::P_SV] = cb.d_inflow * fl.dq_b_dps;
        row[S::X] = -cb.d_volume * c.a_b;
        row[S::V] = cb.d_inflow * c.a_b;
        // supply node: pump inflow, valve draw, relief, the passive jack's volume
        let row = &mut jac[S::P_SV];
        row[S::X_V] = -cs.d_inflow * fl.dq_s[0];
        row[S::P_A] = -cs.d_inflow * fl.dq_s[2];
        row[S::P_B] = -cs.d_inflow * fl.dq_s[3];
        row[S::P_SV] = cs.d_inflow * (ev.inflow.1 - fl.dq_s[1] - ev.relief.1) + cs.d_pressure;
        row[S::X] = cs.d_volume * p.passive.a_s;
        row[S::V] = -cs.d_inflow * p.passive.a_s;

        jac[S::X][S::V] = 1.0;
        let [da_pa, da_pb, da_psv, da_x, da_v] = ev.d_acceleration;
        let row = &mut jac[S::V];
        row[S::P_A] = da_pa;
        row[S::P_B] = da_pb;
        row[S::P_SV] = da_psv;
        row[S::X] = da_x;
        row[S::V] = da_v;
        (f, jac)
    }

    fn project(p: &LinearParams, y: &mut State) {
        for k in [Self::P_A, Self::P_B, Self::P_SV] {
            y[k] = chamber::floor(&p.fluid, y[k]);
        }
    }

    fn state_outputs(_: &Self::Params, _: &Self::Inputs, y: &State) -> LinearOutputs {
        let nan = f64::NAN;
        LinearOutputs {
            x: y[Self::X],
            v: y[Self::V],
            p_a: y[Self::P_A],
            p_b: y[Self::P_B],
            p_sv: y[Self::P_SV],
            x_v: nan,
            f_hyd: nan,
            f_fric: nan,
            q_a: nan,
            q_b: nan,
            q_s: nan,
            q_p: nan,
            q_t: nan,
            q_l: nan,
            q_relief: nan,
        }
    }

    fn outputs(p: &LinearParams, inp: &LinearInputs, y: &State) -> LinearOutputs {
        let ev = evaluate(p, inp, y);
        let f = &ev.flows;
        let (q_a, q_b) = f.net();
        LinearOutputs {
            x_v: f.x,
            f_hyd: p.cylinder.force(y[Self::P_A], y[Self::P_B]),
            f_fric: ev.f_fric,
            q_a,
            q_b,
            q_s: ev.inflow.0,
            q_p: f.q_pa + f.q_pb,
            q_t: f.q_at + f.q_bt + ev.relief.0 - p.passive.return_draw(y[Self::V]),
            q_l: p.cylinder.leakage(y[Self::P_A], y[Self::P_B]),
            q_relief: ev.relief.0,
            ..Self::state_outputs(p, inp, y)
        }
    }
}

/// The linear FMU's continuous states: the assembly's own.
pub const LINEAR_LAYOUT: Layout = Layout {
    states: &LinearAssembly::STATE_NAMES,
    variables: &[
        ("state.x_v", "1"),
        ("state.v_v", "1/s"),
        ("state.p_A", "Pa"),
        ("state.p_B", "Pa"),
        ("state.p_Sv", "Pa"),
        ("state.x", "m"),
        ("state.v", "m/s"),
    ],
    floors: &[LinearAssembly::P_A, LinearAssembly::P_B, LinearAssembly::P_SV],
};

impl AsContinuous for LinearJoint {
    const LAYOUT: &'static Layout = &LINEAR_LAYOUT;
    const INPUTS: &'static [&'static str] = &["u", "F_ext", "p_S", "p_T", "x_in", "v_in"];
    fn continuous(&self) -> &dyn ContinuousJoint {
        self
    }
    fn continuous_mut(&mut self) -> &mut dyn ContinuousJoint {
        self
    }
    fn configurations() -> Vec<Self> {
        use crate::joints::linear_model::{LinearCoupling, LinearModel};
        use crate::joints::JointDescriptor;
        [LinearCoupling::Force, LinearCoupling::Motion]
            .map(|coupling| JointDescriptor::build(&LinearModel { coupling, ..LinearModel::default() }, 1e-6, 0.0).expect("the default model builds"))
            .into()
    }
}

impl Continuous<{ LinearAssembly::N }> for LinearAssembly {
    const LAYOUT: &'static Layout = &LINEAR_LAYOUT;
    const SLOTS: [usize; LinearAssembly::N] = [0, 1, 2, 3, 4, 5, 6];
    const INPUTS: &'static [&'static str] = &["u", "F_ext", "p_S", "p_T"];
    const FLOORS: &'static [usize] = &[LinearAssembly::P_A, LinearAssembly::P_B, LinearAssembly::P_SV];

    fn input_values(i: &LinearInputs) -> [f64; MAX_INPUTS] {
        [i.u, i.f_ext, i.p_s, i.p_t, 0.0]
    }
    fn with_input_values(_: &LinearInputs, &[u, f_ext, p_s, p_t, _]: &[f64; MAX_INPUTS]) -> LinearInputs {
        LinearInputs { u, f_ext, p_s, p_t }
    }
    /// Pressures about p_S, the extension about the stroke, the speed about the valve's
    /// no-load speed on the cap side.
    fn nominals(p: &LinearParams, i: &LinearInputs) -> State {
        let speed = p.valve.no_load_flow(i.p_s, i.p_t) / p.cylinder.a_a;
        [1.0, p.valve.omega_n(), i.p_s, i.p_s, i.p_s, p.cylinder.stroke, speed]
    }
    fn vapour_pressure(p: &LinearParams) -> f64 {
        p.fluid.p_vap
    }
    fn stops(p: &LinearParams) -> (f64, f64) {
        (0.0, p.cylinder.stroke)
    }
    fn position_limits(p: &LinearParams) -> (f64, f64) {
        p.cylinder.volume_limits()
    }

    /// Analytic: the command through the spool, the supply through the check valve, the
    /// tank through the lands and the return jack, the external force through the section.
    fn input_jacobian(p: &LinearParams, inp: &LinearInputs, y: &State) -> [[f64; MAX_INPUTS]; LinearAssembly::N] {
        use LinearAssembly as S;
        // columns, in Continuous::INPUTS order
        let (u, f_ext, p_s, p_t) = (0, 1, 2, 3);
        let ev = evaluate(p, inp, y);
        let mut jac = [[0.0; MAX_INPUTS]; S::N];
        jac[S::V_V][u] = p.valve.spool_command_gain(inp.u);
        let q_in_dps = p.supply.inflow(inp.p_s, y[S::P_SV]).1;
        jac[S::P_SV][p_s] = ev.node.d_inflow * q_in_dps;
        jac[S::P_A][p_t] = ev.chamber_a.d_inflow * ev.flows.dq_a_dpt;
        jac[S::P_B][p_t] = ev.chamber_b.d_inflow * ev.flows.dq_b_dpt;
        let m = p.load.m;
        jac[S::V][p_t] = p.passive.a_r / m;
        jac[S::V][f_ext] = 1.0 / m;
        jac
    }
}

#[cfg(test)]
mod continuous_tests {
    use super::*;
    use crate::joints::continuous::tests::jacobian_error;
    use crate::joints::Motion;
    use rand::{Rng, SeedableRng};

    #[test]
    fn jacobian_matches_central_differences() {
        for (preset, seed, motion) in [("cea_linear_with_passive", 7, false), ("cea_linear_without_passive", 8, false), ("cea_linear_with_passive", 9, true)] {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let (params, supply) = LinearAssembly::preset(preset).unwrap();
            let inputs = LinearInputs { u: rng.random_range(-1.2..1.2), f_ext: rng.random_range(-5e3..5e3), p_s: supply.p_s, p_t: supply.p_t };
            let mut j = LinearJoint::new(params, inputs, &LinearInitial { x: 0.6, ..LinearInitial::default() }, 1e-6, 0.0).unwrap();
            j.motion = motion.then(|| Motion { position: rng.random_range(0.0..1.2), velocity: rng.random_range(-0.5..0.5) });
            let error = jacobian_error(&j, 1000, seed, |rng, x| {
                x[LinearAssembly::X_V] = rng.random_range(-1.3..1.3);
                x[LinearAssembly::V_V] = rng.random_range(-300.0..300.0);
                x[LinearAssembly::P_A] = rng.random_range(1e4..3e7);
                x[LinearAssembly::P_B] = rng.random_range(1e4..3e7);
                x[LinearAssembly::P_SV] = rng.random_range(1e6..2.6e7);
                x[LinearAssembly::X] = rng.random_range(-0.01..1.21);
                x[LinearAssembly::V] = rng.random_range(-1.0..1.0);
            });
            assert!(error < 1e-5, "{preset}, motion {motion}: relative error {error:e}");
        }
    }
}
