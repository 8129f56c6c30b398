//! The pump-controlled cylinder of the EHA bench (docs/real-recordings.md): a pump turned at
//! the measured motor speed feeds, through the closed-centre 4/3 on/off valve, two lines of
//! hose, each with a gas accumulator behind its on/off valve, into a single-rod cylinder
//! under a loading device. Six states: the lines (p_A cap side, p_B rod side, absolute; each
//! line's hoses, node and chamber lumped into one pressure: the 13 mm2 orifices and the hose
//! friction drop < 0.6 bar at these flows), the piston (x as the encoder reads it, v), the
//! accumulators' oil (V_fA, V_fB). The force balance takes gauge pressures: the rod side of
//! the piston's annulus is vented.

use super::continuous::{Continuous, Layout, MAX_INPUTS};
use super::{Assembly, Joint};
use crate::physics::chamber::{self, continuity_with_store, FluidParams};
use crate::physics::cylinder::CylinderParams;
use crate::physics::directional_valve::{DirectionalValveParams, ValvePosition};
use crate::physics::encoder::EncoderParams;
use crate::physics::end_stop::LinearEndStopParams;
use crate::physics::hose::HoseParams;
use crate::physics::line_accumulator::LineAccumulatorParams;
use crate::physics::linear_friction::LinearFrictionParams;
use crate::physics::loading_device::{LoadPhase, LoadingDeviceParams};
use crate::physics::param::{BoundRow, ParamError, Parameters};
use crate::physics::pump::PumpParams;
use serde::{Deserialize, Serialize};

/// The EHA bench's parameters, one group per element.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EhaParams {
    pub pump: PumpParams,
    pub valve: DirectionalValveParams,
    pub hose: HoseParams,
    pub accumulator: LineAccumulatorParams,
    pub cylinder: CylinderParams,
    pub friction: LinearFrictionParams,
    pub stop: LinearEndStopParams,
    pub load: LoadingDeviceParams,
    pub fluid: FluidParams,
    pub encoder: EncoderParams,
}

/// Names of the EHA bench's presets.
pub const EHA_PRESETS: &[&str] = &["eha_bench"];

impl Default for EhaParams {
    /// Preset `eha_bench`: the rig as its builder documents it (his Simscape model and
    /// firmware, ../shared/realdata/eha/README.md), value for value. Not documented and
    /// assumed: the fluid's bulk modulus (a phosphate ester), the accumulators' polytropic
    /// index and valve conductance, the stops, the damping of the rod, the encoder's zero.
    fn default() -> Self {
        EhaParams {
            pump: PumpParams::default(),
            valve: DirectionalValveParams::default(),
            hose: HoseParams::default(),
            accumulator: LineAccumulatorParams::default(),
            cylinder: CylinderParams { a_a: 19.635e-4, a_b: 16.49e-4, stroke: 0.075, v_0a: 1e-6, v_0b: 1e-6, c_l: 0.0 },
            friction: LinearFrictionParams { b_v: 0.0, f_c: 0.0, f_s: 0.0, ..LinearFrictionParams::default() },
            stop: LinearEndStopParams::default(),
            load: LoadingDeviceParams::default(),
            fluid: FluidParams { beta: 1.3e9, alpha_air: 0.001, ..FluidParams::default() },
            encoder: EncoderParams::default(),
        }
    }
}

impl Parameters for EhaParams {
    fn rows() -> Vec<BoundRow<Self>> {
        let mut rows: Vec<BoundRow<Self>> = BoundRow::of_group(|p: &Self| &p.pump, |p| &mut p.pump).collect();
        rows.extend(BoundRow::of_group(|p: &Self| &p.valve, |p| &mut p.valve));
        rows.extend(BoundRow::of_group(|p: &Self| &p.hose, |p| &mut p.hose));
        rows.extend(BoundRow::of_group(|p: &Self| &p.accumulator, |p| &mut p.accumulator));
        rows.extend(BoundRow::of_group(|p: &Self| &p.cylinder, |p| &mut p.cylinder));
        rows.extend(BoundRow::of_group(|p: &Self| &p.friction, |p| &mut p.friction));
        rows.extend(BoundRow::of_group(|p: &Self| &p.stop, |p| &mut p.stop));
        rows.extend(BoundRow::of_group(|p: &Self| &p.load, |p| &mut p.load));
        rows.extend(BoundRow::of_group(|p: &Self| &p.fluid, |p| &mut p.fluid));
        rows.extend(BoundRow::of_group(|p: &Self| &p.encoder, |p| &mut p.encoder));
        rows
    }
}

impl EhaParams {
    /// Every row in range and what the rows cannot check alone.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        let c = &self.cylinder;
        if c.a_b > c.a_a {
            return Err(ParamError::OutOfRange { name: "cylinder.A_B".into(), value: c.a_b, allowed: format!("<= cylinder.A_A = {} m2 (the rod side is the annulus)", c.a_a) });
        }
        Ok(())
    }

    /// Fluid volumes of lines A and B at encoder reading x.
    #[inline]
    pub fn line_volumes(&self, x: f64) -> (f64, f64) {
        let (v_a, v_b) = self.cylinder.volumes(self.encoder.extension(x));
        let hose = self.hose.volume();
        (hose + v_a, hose + v_b)
    }
}

/// Inputs of the EHA bench, held over an interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EhaInputs {
    /// Motor speed as logged [rpm] (unsigned: the pump turns one way).
    pub n: f64,
    pub valve: ValvePosition,
    pub load: LoadPhase,
    /// Ambient pressure [Pa]: the gauge pressures' zero, the vented rod side.
    pub p_amb: f64,
}

/// Start values; the accumulators start in equilibrium with their lines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EhaInitial {
    pub p_a: f64,
    pub p_b: f64,
    pub x: f64,
    pub v: f64,
}

/// Everything the EHA bench reports (pressures absolute).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EhaOutputs {
    pub x: f64,
    pub v: f64,
    pub p_a: f64,
    pub p_b: f64,
    /// Flow the pump delivers.
    pub q_pump: f64,
    /// Accumulator flows into lines A and B.
    pub q_acc_a: f64,
    pub q_acc_b: f64,
    /// Force of the loading device, resisting extension.
    pub f_load: f64,
    /// Friction and rod damping, resisting motion.
    pub f_fric: f64,
    pub v_fa: f64,
    pub v_fb: f64,
}

pub type EhaJoint = Joint<EhaAssembly, { EhaAssembly::N }>;

/// The assembly.
#[derive(Debug, Clone, PartialEq)]
pub struct EhaAssembly;

impl EhaAssembly {
    pub const N: usize = 6;
    pub const P_A: usize = 0;
    pub const P_B: usize = 1;
    pub const X: usize = 2;
    pub const V: usize = 3;
    pub const VF_A: usize = 4;
    pub const VF_B: usize = 5;

    /// A preset's parameters.
    pub fn preset(name: &str) -> Option<EhaParams> {
        (name == "eha_bench").then(EhaParams::default)
    }
}

type State = [f64; EhaAssembly::N];

/// Shared intermediate quantities of one evaluation (right-hand side, Jacobian, outputs).
struct Eval {
    line_a: chamber::Continuity,
    line_b: chamber::Continuity,
    /// Pump flow and d/d(p_A - p_B) of the flow into line A (the same whichever way it runs).
    pump: (f64, f64),
    acc_a: (f64, [f64; 3]),
    acc_b: (f64, [f64; 3]),
    acceleration: f64,
    /// d(acceleration)/d(p_A, p_B, x, v).
    d_acceleration: [f64; 4],
    f_load: f64,
    f_fric: f64,
}

#[inline(always)]
fn evaluate(p: &EhaParams, inp: &EhaInputs, y: &State) -> Eval {
    use EhaAssembly as S;
    let (p_a, p_b, x, v) = (y[S::P_A], y[S::P_B], y[S::X], y[S::V]);
    let c = &p.cylinder;
    let sign = inp.valve.sign();
    // the pump's rise is from the line it draws on to the line it feeds
    let (q, dq) = if sign == 0.0 { (0.0, 0.0) } else { p.pump.flow(inp.n, sign * (p_a - p_b)) };
    let (q_a, q_b) = inp.valve.line_flows(q);
    let acc_a = p.accumulator.flow(p_a, p_b, y[S::VF_A], inp.p_amb);
    let acc_b = p.accumulator.flow(p_b, p_a, y[S::VF_B], inp.p_amb);
    let (net_a, net_b) = c.chamber_inflows(q_a + acc_a.0, q_b + acc_b.0, p_a, p_b, v);
    let (v_a, v_b) = p.line_volumes(x);
    let store = (p.hose.compliance(), 0.0);

    let (f_f, df_f) = p.friction.force(v);
    let (f_load, df_load) = p.load.force(x, inp.load);
    let (f_stop, df_stop) = p.stop.force(p.encoder.extension(x), v, c.stroke);
    let force = c.force(p_a - inp.p_amb, p_b - inp.p_amb) - f_load - f_f - p.load.d_rod * v + f_stop;
    let m = p.load.m;
    Eval {
        line_a: continuity_with_store(&p.fluid, p_a, v_a, net_a, store),
        line_b: continuity_with_store(&p.fluid, p_b, v_b, net_b, store),
        pump: (q, dq),
        acc_a,
        acc_b,
        acceleration: force / m,
        d_acceleration: [c.a_a / m, -c.a_b / m, (df_stop[0] - df_load) / m, (df_stop[1] - df_f - p.load.d_rod) / m],
        f_load,
        f_fric: f_f + p.load.d_rod * v,
    }
}

fn rates(ev: &Eval, y: &State) -> State {
    [ev.line_a.rate, ev.line_b.rate, y[EhaAssembly::V], ev.acceleration, -ev.acc_a.0, -ev.acc_b.0]
}

impl Assembly<{ EhaAssembly::N }> for EhaAssembly {
    type Params = EhaParams;
    type Inputs = EhaInputs;
    type Initial = EhaInitial;
    type Outputs = EhaOutputs;
    const STATE_NAMES: [&'static str; EhaAssembly::N] = ["p_A", "p_B", "x", "v", "V_fA", "V_fB"];
    const POSITION: usize = EhaAssembly::X;
    const VELOCITY: usize = EhaAssembly::V;
    const INITIAL_STEP: f64 = 1e-5;

    fn validate(params: &EhaParams, inputs: &EhaInputs) -> Result<(), ParamError> {
        params.validate()?;
        if !(inputs.n.is_finite() && inputs.p_amb.is_finite() && inputs.p_amb > 0.0) {
            return Err(ParamError::Invalid(format!("motor speed {} rpm and ambient pressure {} Pa must be finite, the ambient positive", inputs.n, inputs.p_amb)));
        }
        Ok(())
    }

    fn initial_state(params: &EhaParams, inputs: &EhaInputs, init: &EhaInitial) -> Result<State, ParamError> {
        let acc = &params.accumulator;
        Ok([init.p_a, init.p_b, init.x, init.v, acc.fluid_at(init.p_a, inputs.p_amb), acc.fluid_at(init.p_b, inputs.p_amb)])
    }

    fn scales(_: &EhaParams, _: &EhaInputs) -> State {
        [1e5, 1e5, 1e-3, 1e-2, 1e-6, 1e-6]
    }

    // Nothing is worth deriving once per interval: the evaluations are cheap.
    type Prepared<'a> = (&'a EhaParams, EhaInputs);
    fn prepare<'a>(params: &'a EhaParams, inputs: &EhaInputs) -> Self::Prepared<'a> {
        (params, *inputs)
    }

    fn rhs_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> State {
        rates(&evaluate(p, inp, y), y)
    }

    fn rhs_and_jacobian_prepared(&(p, ref inp): &Self::Prepared<'_>, y: &State) -> (State, [State; EhaAssembly::N]) {
        use EhaAssembly as S;
        let ev = evaluate(p, inp, y);
        let c = &p.cylinder;
        let mut jac = [[0.0; S::N]; S::N];
        // d(net inflow)/d(p_A, p_B): pump (into A, out of B), accumulators, cross leakage
        let dq = ev.pump.1;
        let (qa, qb) = (&ev.acc_a.1, &ev.acc_b.1);
        let dnet_a = [dq + qa[0] - c.c_l, -dq + qa[1] + c.c_l];
        let dnet_b = [-dq + qb[1] + c.c_l, dq + qb[0] - c.c_l];
        let (la, lb) = (&ev.line_a, &ev.line_b);
        let row = &mut jac[S::P_A];
        row[S::P_A] = la.d_inflow * dnet_a[0] + la.d_pressure;
        row[S::P_B] = la.d_inflow * dnet_a[1];
        row[S::X] = la.d_volume * c.a_a;
        row[S::V] = -la.d_inflow * c.a_a;
        row[S::VF_A] = la.d_inflow * qa[2];
        let row = &mut jac[S::P_B];
        row[S::P_A] = lb.d_inflow * dnet_b[0];
        row[S::P_B] = lb.d_inflow * dnet_b[1] + lb.d_pressure;
        row[S::X] = -lb.d_volume * c.a_b;
        row[S::V] = lb.d_inflow * c.a_b;
        row[S::VF_B] = lb.d_inflow * qb[2];
        jac[S::X][S::V] = 1.0;
        let [da_pa, da_pb, da_x, da_v] = ev.d_acceleration;
        jac[S::V][S::P_A] = da_pa;
        jac[S::V][S::P_B] = da_pb;
        jac[S::V][S::X] = da_x;
        jac[S::V][S::V] = da_v;
        jac[S::VF_A][S::P_A] = -qa[0];
        jac[S::VF_A][S::P_B] = -qa[1];
        jac[S::VF_A][S::VF_A] = -qa[2];
        jac[S::VF_B][S::P_B] = -qb[0];
        jac[S::VF_B][S::P_A] = -qb[1];
        jac[S::VF_B][S::VF_B] = -qb[2];
        (rates(&ev, y), jac)
    }

    fn project(p: &EhaParams, y: &mut State) {
        for k in [Self::P_A, Self::P_B] {
            y[k] = chamber::floor(&p.fluid, y[k]);
        }
    }

    fn outputs(p: &EhaParams, inp: &EhaInputs, y: &State) -> EhaOutputs {
        let ev = evaluate(p, inp, y);
        EhaOutputs {
            x: y[Self::X],
            v: y[Self::V],
            p_a: y[Self::P_A],
            p_b: y[Self::P_B],
            q_pump: ev.pump.0,
            q_acc_a: ev.acc_a.0,
            q_acc_b: ev.acc_b.0,
            f_load: ev.f_load,
            f_fric: ev.f_fric,
            v_fa: y[Self::VF_A],
            v_fb: y[Self::VF_B],
        }
    }
}

/// The inputs the right-hand side reads (the command `u` acts through the valve's discrete
/// position, set when the inputs are held).
pub const CONTINUOUS_INPUTS: &[&str] = &["n", "p_amb"];

/// WaterEhaRig.fmu's continuous states: the assembly's, in its order.
pub static EHA_LAYOUT: Layout = Layout {
    states: &EhaAssembly::STATE_NAMES,
    variables: &[("state.p_A", "Pa"), ("state.p_B", "Pa"), ("state.x", "m"), ("state.v", "m/s"), ("state.V_fA", "m3"), ("state.V_fB", "m3")],
    floors: &[EhaAssembly::P_A, EhaAssembly::P_B],
};

impl Continuous<{ EhaAssembly::N }> for EhaAssembly {
    const LAYOUT: &'static Layout = &EHA_LAYOUT;
    const SLOTS: [usize; EhaAssembly::N] = [0, 1, 2, 3, 4, 5];
    const INPUTS: &'static [&'static str] = CONTINUOUS_INPUTS;
    const MOTION_INPUTS: usize = 0;
    const FLOORS: &'static [usize] = &[EhaAssembly::P_A, EhaAssembly::P_B];

    fn input_values(i: &EhaInputs) -> [f64; MAX_INPUTS] {
        [i.n, i.p_amb, 0.0, 0.0, 0.0]
    }
    fn with_input_values(i: &EhaInputs, &[n, p_amb, ..]: &[f64; MAX_INPUTS]) -> EhaInputs {
        EhaInputs { n, p_amb, ..*i }
    }
    /// Pressures about a tenth of the pump's rated pressure, the position about the stroke,
    /// the speed about the pump's flow at its rated speed over the cap side, the
    /// accumulators' oil about their volume.
    fn nominals(p: &EhaParams, _: &EhaInputs) -> State {
        let pressure = 0.1 * p.pump.dp_nom;
        let speed = p.pump.d * p.pump.speed_gain * p.pump.n_nom / 60.0 / p.cylinder.a_a;
        [pressure, pressure, p.cylinder.stroke, speed, p.accumulator.v_c, p.accumulator.v_c]
    }
    fn vapour_pressure(p: &EhaParams) -> f64 {
        p.fluid.p_vap
    }
    /// As the encoder reads them.
    fn stops(p: &EhaParams) -> (f64, f64) {
        (p.encoder.x_stop, p.encoder.x_stop + p.cylinder.stroke)
    }
    fn position_limits(p: &EhaParams) -> (f64, f64) {
        let (lo, hi) = p.cylinder.volume_limits();
        (lo + p.encoder.x_stop, hi + p.encoder.x_stop)
    }
}
