//! The linear joint as a configurable model: every parameter, input, start value and
//! switch that its FMU and the CLI expose, one row each in [`LinearModel::variables`], and
//! the running joint it builds.

use super::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LinearOutputs, LinearParams, LINEAR_PRESETS};
use super::model::{self, JointModel, ModelAssembly, OutputRow, Rows, PARAM_VR_BASE};
use super::descriptor::JointDescriptor;
use super::{Assembly, Motion};
use crate::variables::VariableTable;
use crate::physics::param::{ParamError, Parameters};
use crate::variables::{Causality, Variable};
use serde::{Deserialize, Serialize};

crate::integer_switch! {
    /// The linear joint's `coupling`: the FMU integrates the section's motion (force) or the arm does (motion).
    pub enum LinearCoupling {
        Force = 0,
        Motion = 1,
    }
}

/// Start values as the FMU and `--set` name them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinearStart {
    pub x_v_0: f64,
    pub p_a_0: f64,
    pub p_b_0: f64,
    pub p_sv_0: f64,
    pub x_0: f64,
    pub v_0: f64,
}

/// A configured linear joint, before and while it runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearModel {
    pub params: LinearParams,
    pub inputs: LinearInputs,
    /// x_in, v_in: the imposed motion of motion coupling.
    pub motion_in: Motion,
    pub start: LinearStart,
    /// false: p_Sv at p_S, p_B at (p_S + p_T)/2, p_A holding the section at rest; true: p_A_0, p_B_0, p_Sv_0.
    pub explicit_start_pressures: bool,
    pub coupling: LinearCoupling,
}

pub type LinearVariable = Variable<LinearModel, LinearOutputs>;

impl ModelAssembly<{ LinearAssembly::N }> for LinearAssembly {
    type Model = LinearModel;
    fn params_of(model: &LinearModel) -> LinearParams {
        model.params.clone()
    }
    fn inputs_of(model: &LinearModel) -> LinearInputs {
        model.inputs
    }
    fn initial_of(model: &LinearModel) -> LinearInitial {
        model.initial()
    }
    fn motion_of(model: &LinearModel) -> Option<Motion> {
        model.motion()
    }
    fn check_physical(params: &LinearParams, y: &[f64; LinearAssembly::N]) -> Result<(), String> {
        model::check_physical(&Self::STATE_NAMES, y, params.fluid.p_vap, ("x", "m"), params.cylinder.volume_limits())
    }
}

impl Default for LinearModel {
    fn default() -> Self {
        let (params, supply) = LinearAssembly::preset(LINEAR_PRESETS[0]).expect("the default preset");
        LinearModel {
            params,
            inputs: LinearInputs { u: 0.0, f_ext: 0.0, p_s: supply.p_s, p_t: supply.p_t },
            motion_in: Motion { position: 0.0, velocity: 0.0 },
            start: LinearStart { x_v_0: 0.0, p_a_0: 0.0, p_b_0: 0.0, p_sv_0: 0.0, x_0: 0.0, v_0: 0.0 },
            explicit_start_pressures: false,
            coupling: LinearCoupling::Force,
        }
        .at_row_starts()
    }
}

impl LinearModel {
    /// The imposed motion the next step starts from: `Some` in motion coupling.
    pub fn motion(&self) -> Option<Motion> {
        (self.coupling == LinearCoupling::Motion).then_some(self.motion_in)
    }

    pub fn initial(&self) -> LinearInitial {
        let s = &self.start;
        let explicit = |v: f64| self.explicit_start_pressures.then_some(v);
        LinearInitial { x_v: s.x_v_0, p_a: explicit(s.p_a_0), p_b: explicit(s.p_b_0), p_sv: explicit(s.p_sv_0), x: s.x_0, v: s.v_0 }
    }
}

/// The linear joint: WaterLinearJoint.fmu.
impl JointDescriptor for LinearModel {
    type Running = LinearJoint;
    const IDENTIFIER: &'static str = "WaterLinearJoint";
    const DESCRIPTION: &'static str = "Water-hydraulic linear joint (seed 000 §5): a flow servovalve fed through a passive jack drives a single-rod primary jack moving the joint's section";
    const INSTANCE_MAGIC: u64 = 0x5741_5445_524c_494e; // "WATERLIN"
    const PRESETS: &'static [&'static str] = LINEAR_PRESETS;
    const INPUT_COLUMNS: &'static [&'static str] = &["u", "F_ext", "p_S", "p_T"];

    fn table() -> &'static VariableTable<Self> {
        static TABLE: VariableTable<LinearModel> = VariableTable::new();
        &TABLE
    }

    /// A preset (supply included); the start is mid-stroke at rest (x_0's default).
    fn preset(name: &str) -> Option<Self> {
        let (params, supply) = LinearAssembly::preset(name)?;
        let model = LinearModel::default();
        Some(LinearModel { params, inputs: model.inputs.with_supply(supply), ..model })
    }

    /// Ranges, geometry, supply, the start inside the stroke and above the vapour pressure.
    fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        self.params.check_geometry()?;
        self.inputs.supply().validate(self.params.fluid.p_vap)?;
        let stroke = self.params.cylinder.stroke;
        if !(self.start.x_0 >= 0.0 && self.start.x_0 <= stroke) {
            return Err(ParamError::OutOfRange { name: "x_0".into(), value: self.start.x_0, allowed: format!("inside the stroke [0, {stroke}] m") });
        }
        if self.explicit_start_pressures {
            let s = &self.start;
            model::check_start_pressures(&[("p_A_0", s.p_a_0), ("p_B_0", s.p_b_0), ("p_Sv_0", s.p_sv_0)], self.params.fluid.p_vap)?;
        }
        Ok(())
    }

    /// What a step of length `h` needs of the inputs held now: a supply above the tank, and
    /// in motion coupling an imposed extension that keeps both chamber volumes positive.
    fn check_step(&self, h: f64) -> Result<(), ParamError> {
        self.inputs.supply().validate(self.params.fluid.p_vap)?;
        model::check_motion(self.motion(), h, self.params.cylinder.volume_limits(), ["x_in", "v_in"], ["m", "m/s"])
    }

    fn build(&self, rtol: f64, t0: f64) -> Result<LinearJoint, ParamError> {
        self.validate()?;
        LinearAssembly::start(self, rtol, t0)
    }

    /// The causes looked for: a load beyond what the primary jack pushes, the section beyond its stroke.
    fn failure_causes(&self, names: &[&str], states: &[f64]) -> Vec<String> {
        let show = crate::table::show;
        let (p, i) = (&self.params, &self.inputs);
        let mut causes = vec![];
        let largest = p.cylinder.a_a * (i.p_s - i.p_t);
        if i.f_ext.abs() > 10.0 * largest {
            causes.push(format!(
                "F_ext = {} N is {:.0} times the largest force the primary jack pushes, A_A (p_S - p_T) = {} N: it slams the joint into an end stop",
                show(i.f_ext),
                i.f_ext.abs() / largest,
                show(largest)
            ));
        }
        let x = model::state_named(names, states, "x").unwrap_or(self.start.x_0);
        let stroke = p.cylinder.stroke;
        if x > stroke + 0.01 || x < -0.01 {
            causes.push(format!(
                "x = {} m is beyond the stroke [0, {}] m (the run started at x = {} m): check x_0, F_ext and stop.k = {} N/m",
                show(x),
                show(stroke),
                show(self.start.x_0),
                show(p.stop.k)
            ));
        }
        causes
    }

    /// The supply and every element parameter.
    fn in_preset_file(name: &str) -> bool {
        name.contains('.')
    }

    fn documentation(variable_rows: &str, preset_items: &str) -> String {
        super::linear_documentation::documentation(variable_rows, preset_items)
    }

    fn check_inputs(&self) -> Result<(), (&'static str, String)> {
        model::check_supply_inputs(self.inputs.p_s, self.inputs.p_t, self.params.fluid.p_vap)
    }
    fn command_column(&self) -> (&'static str, String) {
        ("u", String::new())
    }
}

// ---- the variables table ----

/// The outputs: (name, unit, nominal, description, field).
pub const OUTPUTS: [OutputRow<LinearOutputs>; 15] = [
    ("x", "m", 0.1, "Extension, 0 at full retraction", |o| o.x),
    ("v", "m/s", 0.1, "Velocity, positive extending", |o| o.v),
    ("p_A", "Pa", 1e7, "Pressure in the primary jack's cap chamber A (absolute)", |o| o.p_a),
    ("p_B", "Pa", 1e7, "Pressure in the primary jack's rod chamber B (absolute)", |o| o.p_b),
    ("p_Sv", "Pa", 1e7, "Supply pressure after the passive jack, at the servovalve (absolute)", |o| o.p_sv),
    ("x_v", "1", 1.0, "Spool position seen by the metering edges, clamped to +-1", |o| o.x_v),
    ("F_hyd", "N", 1e4, "Primary jack's force A_A p_A - A_B p_B, extending", |o| o.f_hyd),
    ("F_fric", "N", 1e3, "Friction of primary and passive jacks, resisting motion", |o| o.f_fric),
    ("Q_A", "m3/s", 1e-3, "Net valve flow into chamber A", |o| o.q_a),
    ("Q_B", "m3/s", 1e-3, "Net valve flow into chamber B", |o| o.q_b),
    ("Q_S", "m3/s", 1e-3, "Flow from the power pack into the supply line", |o| o.q_s),
    ("Q_P", "m3/s", 1e-3, "Flow the servovalve draws from the supply line", |o| o.q_p),
    ("Q_T", "m3/s", 1e-3, "Flow into the tank: valve return and relief, less the return jack's draw", |o| o.q_t),
    ("Q_L", "m3/s", 1e-5, "Cross-piston leakage flow from A to B", |o| o.q_l),
    ("Q_relief", "m3/s", 1e-4, "Relief flow from the supply line to the tank", |o| o.q_relief),
];

/// Integers and Booleans have their own value-reference spaces.
pub const COUPLING_VR: u32 = 0;
pub const EXPLICIT_START_PRESSURES_VR: u32 = 0;

const EXPLICIT: &str = "explicit_start_pressures";
const START_P_SV: [&str; 3] = ["p_S", "p_Sv_0", EXPLICIT];
const START_P_B: [&str; 4] = ["p_S", "p_T", "p_B_0", EXPLICIT];
/// p_A holds the section at rest against gravity, offset, the passive jacks' pressure force and F_ext.
const START_P_A: [&str; 12] =
    ["p_S", "p_T", "p_A_0", EXPLICIT, "F_ext", "cylinder.A_A", "cylinder.A_B", "load.m", "load.incline", "load.F_offset", "passive.A_S", "passive.A_R"];
const VALVE: [&str; 6] = ["x_v_0", "valve.Q_rated", "valve.dp_rated", "valve.x_leak", "valve.p_tr", "valve.x_d"];
const FRICTION: [&str; 8] = ["v_0", "friction.b_v", "friction.F_c", "friction.F_s", "friction.v_s", "friction.v_reg", "passive.b_v", "passive.F_c"];
const RELIEF: [&str; 3] = ["supply.p_relief", "supply.dp_relief", "supply.G_relief"];



impl JointModel for LinearModel {
    type Outputs = LinearOutputs;
    const OUTPUTS: &'static [OutputRow<LinearOutputs>] = &OUTPUTS;

    fn output_step_deps(name: &str) -> Vec<&'static str> {
        match name {
            "Q_A" | "Q_B" | "Q_T" => vec!["p_T"],
            "Q_S" => vec!["p_S"],
            _ => vec![],
        }
    }
    fn output_init_deps(name: &str) -> Vec<&'static str> {
        use model::concat as cat;
        match name {
            "x" => vec!["x_0"],
            "v" => vec!["v_0"],
            "p_A" => START_P_A.to_vec(),
            "p_B" => START_P_B.to_vec(),
            "p_Sv" => START_P_SV.to_vec(),
            "x_v" => vec!["x_v_0"],
            "F_hyd" => cat(&[&START_P_A, &START_P_B]),
            "F_fric" => FRICTION.to_vec(),
            "Q_A" => cat(&[&START_P_A, &START_P_SV, &VALVE]),
            "Q_B" => cat(&[&START_P_B, &START_P_SV, &VALVE]),
            "Q_P" => cat(&[&START_P_A, &START_P_B, &START_P_SV, &VALVE]),
            "Q_S" => cat(&[&START_P_SV, &["supply.Q_nom", "supply.dp_nom", "supply.p_crack"]]),
            "Q_T" => cat(&[&START_P_A, &START_P_B, &START_P_SV, &VALVE, &RELIEF, &["passive.A_R", "v_0"]]),
            "Q_L" => cat(&[&START_P_A, &START_P_B, &["cylinder.C_L"]]),
            // p_Sv starts at p_S, below the relief, unless explicit: p_S never opens it at the start
            "Q_relief" => cat(&[&["p_Sv_0", EXPLICIT], &RELIEF]),
            _ => unreachable!("no such output {name}"),
        }
    }

    fn rows() -> Rows<LinearModel, LinearOutputs> {
        use Causality::{Input, Parameter};
        const P_MAX: f64 = 1e9;
        let value = LinearVariable::value;
        // start values are the default preset's, which differs from the element defaults
        // where the linear joint has its own (the servovalve)
        let defaults = LinearParams::default();
        let params = LinearParams::rows().into_iter().map(|row| {
            let start = row.get(&defaults);
            Variable { start: Some(start), ..Variable::parameter(row.lift(|m: &LinearModel| &m.params, |m| &mut m.params)) }
        });
        Rows {
            inputs: vec![
                value(("u", "1", 0.0, [-10.0, 10.0], 1.0, "Servovalve command, normalised; saturates at +-1; positive extends"),
                    Input, |m| m.inputs.u, |m, v| m.inputs.u = v),
                value(("F_ext", "N", 0.0, [-1e7, 1e7], 1e3, "External force on the moving section, positive extending (1e7 N is some 240 times what the primary jack pushes)"),
                    Input, |m| m.inputs.f_ext, |m, v| m.inputs.f_ext = v),
                value(("p_S", "Pa", 211e5, [1e3, P_MAX], 1e7, "Supply pressure of the power pack (absolute); must exceed p_T"),
                    Input, |m| m.inputs.p_s, |m, v| m.inputs.p_s = v),
                value(("p_T", "Pa", 1e5, [1.0, P_MAX / 2.0], 1e5, "Tank pressure (absolute); at least fluid.p_vap, below p_S"),
                    Input, |m| m.inputs.p_t, |m, v| m.inputs.p_t = v),
            ],
            motion_inputs: vec![
                value(("x_in", "m", 0.0, [-100.0, 100.0], 0.1, "Imposed extension at the start of each step; used only when coupling = 1 (motion)"),
                    Input, |m| m.motion_in.position, |m, v| m.motion_in.position = v),
                value(("v_in", "m/s", 0.0, [-1e3, 1e3], 0.1, "Imposed velocity, held over each step; used only when coupling = 1 (motion)"),
                    Input, |m| m.motion_in.velocity, |m, v| m.motion_in.velocity = v),
            ],
            switches: vec![
                LinearVariable::flag(EXPLICIT, EXPLICIT_START_PRESSURES_VR, |m| m.explicit_start_pressures, |m, v| m.explicit_start_pressures = v,
                    "false: p_Sv starts at p_S, p_B at (p_S+p_T)/2 and p_A where it holds the section at rest; true: at p_A_0, p_B_0, p_Sv_0"),
                LinearVariable::switch("coupling", COUPLING_VR, LinearCoupling::WIRE_RANGE, LinearCoupling::Force as i32, |m| m.coupling as i32, |m, v| m.coupling = LinearCoupling::from_wire(v),
                    "0 = force coupling (the FMU integrates the section's motion; the arm supplies F_ext); \
                     1 = motion coupling (the arm integrates the motion and supplies x_in, v_in; the FMU returns F_hyd)").enumerated(LinearCoupling::ENUMERATION),
            ],
            start: vec![
                value(("x_v_0", "1", 0.0, [-1.0, 1.0], 1.0, "Initial spool position"), Parameter, |m| m.start.x_v_0, |m, v| m.start.x_v_0 = v),
                value(("p_A_0", "Pa", 106e5, [0.0, P_MAX], 1e7, "Initial pressure in chamber A, used when explicit_start_pressures is true"),
                    Parameter, |m| m.start.p_a_0, |m, v| m.start.p_a_0 = v),
                value(("p_B_0", "Pa", 106e5, [0.0, P_MAX], 1e7, "Initial pressure in chamber B, used when explicit_start_pressures is true"),
                    Parameter, |m| m.start.p_b_0, |m, v| m.start.p_b_0 = v),
                value(("p_Sv_0", "Pa", 211e5, [0.0, P_MAX], 1e7, "Initial supply pressure after the passive jack, used when explicit_start_pressures is true"),
                    Parameter, |m| m.start.p_sv_0, |m, v| m.start.p_sv_0 = v),
                value(("x_0", "m", 0.6, [-100.0, 100.0], 0.1, "Initial extension; must lie inside the stroke"), Parameter, |m| m.start.x_0, |m, v| m.start.x_0 = v),
                value(("v_0", "m/s", 0.0, [-1e3, 1e3], 0.1, "Initial velocity"), Parameter, |m| m.start.v_0, |m, v| m.start.v_0 = v),
            ],
            params: vec![(PARAM_VR_BASE, params.collect())],
        }
    }
}
