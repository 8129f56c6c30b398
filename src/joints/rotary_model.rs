//! The rotary joint as a configurable model: every parameter, input, start value and
//! switch that the FMU and the CLI expose, one row each in [`RotaryModel::variables`],
//! and the running joint of the chosen valve type it builds.

use super::flow_rotary::{FlowJoint, FlowJointParams, FlowRotary};
use super::pressure_rotary::{PressureJoint, PressureJointParams, PressureRotary, PressureRotaryReduced, ReducedPressureJoint};
use super::rotary::{RotaryInitial, RotaryInputs, RotaryOutputs, RotaryParams, PRESETS};
use super::model::{self, JointModel, ModelAssembly, OutputRow, Rows, PARAM_VR_BASE};
use super::descriptor::JointDescriptor;
use super::{Assembly, Joint, Motion, Running};
use crate::variables::VariableTable;
use crate::integrator::{IntegrationError, Stats};
use crate::physics::flow_valve::FlowValveParams;
use crate::physics::param::{BoundRow, ParamError, ParamGroup, Parameters};
use crate::physics::pressure_valve::PvParams;
use crate::variables::{Causality, Variable};
use serde::{Deserialize, Serialize};

crate::integer_switch! {
    /// `valve_type`: which servovalve drives the vane.
    pub enum ValveType {
        Flow = 0,
        Pressure = 1,
    }
}

crate::integer_switch! {
    /// The rotary joint's `coupling`: the FMU integrates the mechanics (torque) or the arm does (motion).
    pub enum RotaryCoupling {
        Torque = 0,
        Motion = 1,
    }
}

crate::integer_switch! {
    /// `pvalve.pilot_model`: the pressure servovalve's pilot stage in full (eqs. 2-13) or
    /// reduced (`physics::pressure_valve::reduced`).
    pub enum PilotModel {
        Full = 0,
        Reduced = 1,
    }
}

/// Start values as the FMU and `--set` name them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StartValues {
    pub x_v_0: f64,
    pub p_a_0: f64,
    pub p_b_0: f64,
    pub theta_0: f64,
    pub omega_0: f64,
}

/// A configured rotary joint, before and while it runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotaryModel {
    /// The flow servovalve (`valve.*`) and the vane actuator with its load.
    pub params: FlowJointParams,
    /// The pressure servovalve (`pvalve.*`).
    pub pvalve: PvParams,
    pub inputs: RotaryInputs,
    /// theta_in, omega_in: the imposed motion of motion coupling.
    pub motion_in: Motion,
    pub start: StartValues,
    /// false: both chambers start at the null-valve balance; true: at p_A_0 and p_B_0.
    pub explicit_start_pressures: bool,
    pub valve_type: ValveType,
    pub coupling: RotaryCoupling,
    /// `pvalve.pilot_model`; states saved before it existed ran the full pilot stage (0).
    #[serde(default = "full_pilot")]
    pub pilot_model: PilotModel,
}

pub type RotaryVariable = Variable<RotaryModel, RotaryOutputs>;

/// States saved before `pvalve.pilot_model` existed ran the full pilot stage.
fn full_pilot() -> PilotModel {
    PilotModel::Full
}

/// A running rotary joint of either valve type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RunningJoint {
    Flow(FlowJoint),
    Pressure(PressureJoint),
    ReducedPressure(ReducedPressureJoint),
}

/// A running rotary joint of any assembly.
pub type RunningRotary = dyn Running<RotaryModel, RotaryOutputs>;

pub use super::Checkpoint;

/// A rotary assembly: the valve it drives the vane with.
pub trait RotaryAssembly<const N: usize>:
    ModelAssembly<N, Model = RotaryModel, Params = RotaryParams<Self::Valve>, Inputs = RotaryInputs, Initial = RotaryInitial, Outputs = RotaryOutputs>
{
    type Valve: ParamGroup + Clone + PartialEq;
}

/// What the rotary assemblies take of the model alike; `$valve` and `$built_by` are theirs.
macro_rules! rotary_assembly {
    ($assembly:ty, $valve:ty, $params_of:expr, $built_by:expr) => {
        impl RotaryAssembly<{ <$assembly>::N }> for $assembly {
            type Valve = $valve;
        }
        impl ModelAssembly<{ <$assembly>::N }> for $assembly {
            type Model = RotaryModel;
            fn params_of(model: &RotaryModel) -> RotaryParams<$valve> {
                $params_of(model)
            }
            fn inputs_of(model: &RotaryModel) -> RotaryInputs {
                model.inputs
            }
            fn initial_of(model: &RotaryModel) -> RotaryInitial {
                model.initial()
            }
            fn motion_of(model: &RotaryModel) -> Option<Motion> {
                model.motion()
            }
            fn built_by(model: &RotaryModel) -> Result<(), String> {
                if $built_by(model) {
                    Ok(())
                } else {
                    Err("the running joint is not the one valve_type and pvalve.pilot_model build".into())
                }
            }
            fn check_physical(params: &RotaryParams<$valve>, y: &[f64; { <$assembly>::N }]) -> Result<(), String> {
                model::check_physical(&Self::STATE_NAMES, y, params.fluid.p_vap, ("theta", "rad"), params.actuator.volume_limits())
            }
        }
    };
}

rotary_assembly!(FlowRotary, FlowValveParams, |m: &RotaryModel| m.params.clone(), |m: &RotaryModel| m.valve_type == ValveType::Flow);
rotary_assembly!(PressureRotary, PvParams, pressure_params, |m: &RotaryModel| m.valve_type == ValveType::Pressure && m.pilot_model == PilotModel::Full);
rotary_assembly!(PressureRotaryReduced, PvParams, pressure_params, |m: &RotaryModel| m.valve_type == ValveType::Pressure
    && m.pilot_model == PilotModel::Reduced);

fn pressure_params(model: &RotaryModel) -> PressureJointParams {
    let p = &model.params;
    RotaryParams {
        valve: model.pvalve.clone(),
        actuator: p.actuator.clone(),
        fluid: p.fluid.clone(),
        load: p.load.clone(),
        friction: p.friction.clone(),
        stop: p.stop.clone(),
    }
}

/// The running joint of either valve type is itself a running rotary joint.
impl Running<RotaryModel, RotaryOutputs> for RunningJoint {
    fn time(&self) -> f64 {
        self.get().time()
    }
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        self.get_mut().advance_to(t_end)
    }
    fn outputs(&self) -> RotaryOutputs {
        self.get().outputs()
    }
    fn state_outputs(&self) -> RotaryOutputs {
        self.get().state_outputs()
    }
    fn hold(&mut self, model: &RotaryModel, parameters: bool) {
        self.get_mut().hold(model, parameters)
    }
    fn checkpoint(&self) -> Checkpoint {
        self.get().checkpoint()
    }
    fn rollback(&mut self, point: &Checkpoint) {
        self.get_mut().rollback(point)
    }
    fn stats(&self) -> Stats {
        self.get().stats()
    }
    fn check(&self, model: &RotaryModel, physical: bool) -> Result<(), String> {
        if self.valve_type() != model.valve_type {
            return Err("inconsistent (valve_type and running joint disagree)".into());
        }
        self.get().check(model, physical)
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.get().state_names()
    }
}

impl RunningJoint {
    pub fn get(&self) -> &RunningRotary {
        match self {
            RunningJoint::Flow(j) => j,
            RunningJoint::Pressure(j) => j,
            RunningJoint::ReducedPressure(j) => j,
        }
    }

    pub fn get_mut(&mut self) -> &mut RunningRotary {
        match self {
            RunningJoint::Flow(j) => j,
            RunningJoint::Pressure(j) => j,
            RunningJoint::ReducedPressure(j) => j,
        }
    }

    pub fn valve_type(&self) -> ValveType {
        match self {
            RunningJoint::Flow(_) => ValveType::Flow,
            RunningJoint::Pressure(_) | RunningJoint::ReducedPressure(_) => ValveType::Pressure,
        }
    }
}

impl Default for RotaryModel {
    fn default() -> Self {
        RotaryModel {
            params: FlowJointParams::default(),
            pvalve: PvParams::design(),
            inputs: RotaryInputs { u: 0.0, i_ma: 0.0, tau_ext: 0.0, p_s: 211e5, p_t: 1e5 },
            motion_in: Motion { position: 0.0, velocity: 0.0 },
            start: StartValues { x_v_0: 0.0, p_a_0: 106e5, p_b_0: 106e5, theta_0: 0.0, omega_0: 0.0 },
            explicit_start_pressures: false,
            valve_type: ValveType::Flow,
            coupling: RotaryCoupling::Torque,
            pilot_model: PilotModel::Reduced,
        }
        .at_row_starts()
    }
}

impl RotaryModel {
    /// The imposed motion the next step starts from: `Some` in motion coupling.
    pub fn motion(&self) -> Option<Motion> {
        (self.coupling == RotaryCoupling::Motion).then_some(self.motion_in)
    }

    pub fn initial(&self) -> RotaryInitial {
        let s = &self.start;
        let (p_a, p_b) = if self.explicit_start_pressures { (Some(s.p_a_0), Some(s.p_b_0)) } else { (None, None) };
        RotaryInitial { x_v: s.x_v_0, p_a, p_b, theta: s.theta_0, omega: s.omega_0 }
    }

    /// The flow joint alone (the CLI's simulate and the diagnosis).
    pub fn build_flow(&self, rtol: f64, t0: f64) -> Result<FlowJoint, ParamError> {
        self.validate()?;
        Joint::new(self.params.clone(), self.inputs, &self.initial(), rtol, t0)
    }
}

/// The rotary joint: WaterJoint.fmu.
impl JointDescriptor for RotaryModel {
    type Running = RunningJoint;
    const IDENTIFIER: &'static str = "WaterJoint";
    const DESCRIPTION: &'static str = "Water-hydraulic robot joint: a four-way flow servovalve (spec v1) or the CEA pressure servovalve (valve_type) driving a rotary vane actuator with its load";
    const INSTANCE_MAGIC: u64 = 0x5741_5445_524a_4f49; // "WATERJOI"
    const PRESETS: &'static [&'static str] = PRESETS;
    const INPUT_COLUMNS: &'static [&'static str] = &["u", "i", "tau_ext", "p_S", "p_T"];

    fn table() -> &'static VariableTable<Self> {
        static TABLE: VariableTable<RotaryModel> = VariableTable::new();
        &TABLE
    }

    /// A preset of the flow joint (supply included); the pressure servovalve keeps its design.
    fn preset(name: &str) -> Option<Self> {
        let (params, supply) = FlowRotary::preset(name)?;
        let model = RotaryModel::default();
        Some(RotaryModel { params, inputs: model.inputs.with_supply(supply), ..model })
    }

    fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        // what remains are the cross-checks
        self.params.check_stroke()?;
        self.inputs.supply().validate(self.params.fluid.p_vap)?;
        // the pressure valve's parameters are checked whichever valve runs, as the others are
        PvParams { p_s: self.inputs.p_s, p_t: self.inputs.p_t, ..self.pvalve.clone() }.validate().map_err(ParamError::Invalid)?;
        let a = &self.params.actuator;
        let theta_0 = self.start.theta_0;
        if !(theta_0 >= a.theta_min && theta_0 <= a.theta_max) {
            return Err(ParamError::OutOfRange {
                name: "theta_0".into(),
                value: theta_0,
                allowed: format!("inside the end stops [{}, {}] rad", a.theta_min, a.theta_max),
            });
        }
        if self.explicit_start_pressures {
            model::check_start_pressures(&[("p_A_0", self.start.p_a_0), ("p_B_0", self.start.p_b_0)], self.params.fluid.p_vap)?;
        }
        Ok(())
    }

    /// What a step of length `h` needs of the inputs held now: a supply above the tank, and
    /// in motion coupling an imposed angle that keeps both chamber volumes positive.
    fn check_step(&self, h: f64) -> Result<(), ParamError> {
        self.inputs.supply().validate(self.params.fluid.p_vap)?;
        model::check_motion(self.motion(), h, self.params.actuator.volume_limits(), ["theta_in", "omega_in"], ["rad", "rad/s"])
    }

    /// The causes looked for: a load beyond what the vane holds, the vane beyond an end stop
    /// (compared with theta_0, the angle the run started from).
    fn failure_causes(&self, names: &[&str], states: &[f64]) -> Vec<String> {
        let theta_start = self.start.theta_0;
        let show = crate::table::show;
        let (p, i) = (&self.params, &self.inputs);
        let theta = model::state_named(names, states, "theta").unwrap_or(theta_start);
        let mut causes = vec![];
        let hydraulic = p.actuator.d * (i.p_s - i.p_t);
        if i.tau_ext.abs() > 10.0 * hydraulic {
            causes.push(format!(
                "tau_ext = {} N.m is {:.0} times the largest torque the vane holds, D (p_S - p_T) = {} N.m: it slams the joint into an end stop",
                show(i.tau_ext),
                i.tau_ext.abs() / hydraulic,
                show(hydraulic)
            ));
        }
        let a = &p.actuator;
        if theta > a.theta_max + 0.01 || theta < a.theta_min - 0.01 {
            let (stop, chamber, stroke_left) = if theta > a.theta_max { (a.theta_max, "B", "theta_max - theta") } else { (a.theta_min, "A", "theta - theta_min") };
            let volume = a.v_0 - a.d * (theta - stop).abs();
            causes.push(format!(
                "theta = {} rad is {} rad beyond the end stop at {} rad (the run started at theta = {} rad): the stop spring stop.k = {} N.m/rad pushes with {} N.m and chamber {chamber}'s volume V_0 + D ({stroke_left}) is down to {} m3 of V_0 = {} m3; check theta_0 and the load",
                show(theta),
                show((theta - stop).abs()),
                show(stop),
                show(theta_start),
                show(p.stop.k),
                show(p.stop.k * (theta - stop).abs()),
                show(volume),
                show(a.v_0)
            ));
        }
        causes
    }

    /// Of the chosen valve type (and pilot model).
    fn build(&self, rtol: f64, t0: f64) -> Result<RunningJoint, ParamError> {
        self.validate()?;
        Ok(match self.valve_type {
            ValveType::Pressure if self.pilot_model == PilotModel::Reduced => RunningJoint::ReducedPressure(PressureRotaryReduced::start(self, rtol, t0)?),
            ValveType::Pressure => RunningJoint::Pressure(PressureRotary::start(self, rtol, t0)?),
            ValveType::Flow => RunningJoint::Flow(FlowRotary::start(self, rtol, t0)?),
        })
    }

    /// The supply and every element parameter of the flow joint (the pressure servovalve keeps its design).
    fn in_preset_file(name: &str) -> bool {
        name.contains('.') && !name.starts_with("pvalve.")
    }

    fn documentation(variable_rows: &str, preset_items: &str) -> String {
        super::rotary_documentation::documentation(variable_rows, preset_items)
    }

    fn check_inputs(&self) -> Result<(), (&'static str, String)> {
        model::check_supply_inputs(self.inputs.p_s, self.inputs.p_t, self.params.fluid.p_vap)
    }
    fn command_column(&self) -> (&'static str, String) {
        let command = if self.valve_type == ValveType::Pressure { "i" } else { "u" };
        (command, format!(" (the valve command of valve_type = {})", self.valve_type as i32))
    }
}

// ---- the variables table ----

/// The outputs: (name, unit, nominal, description, field).
pub const OUTPUTS: [OutputRow<RotaryOutputs>; 14] = [
    ("theta", "rad", 1.0, "Vane angle, 0 at mid stroke", |o| o.theta),
    ("omega", "rad/s", 1.0, "Angular velocity", |o| o.omega),
    ("p_A", "Pa", 1e7, "Pressure in chamber A (absolute)", |o| o.p_a),
    ("p_B", "Pa", 1e7, "Pressure in chamber B (absolute)", |o| o.p_b),
    ("x_v", "1", 1.0, "Flow servovalve: spool position seen by the metering edges, clamped to +-1 (0 when valve_type = 1)", |o| o.x_v),
    ("tau_hyd", "N.m", 100.0, "Hydraulic torque D*(p_A - p_B)", |o| o.tau_hyd),
    ("tau_fric", "N.m", 10.0, "Friction torque", |o| o.tau_fric),
    ("Q_A", "m3/s", 1e-4, "Net valve flow into chamber A", |o| o.q_a),
    ("Q_B", "m3/s", 1e-4, "Net valve flow into chamber B", |o| o.q_b),
    ("Q_S", "m3/s", 1e-4, "Flow drawn from supply", |o| o.q_s),
    ("Q_T", "m3/s", 1e-4, "Flow returned to tank", |o| o.q_t),
    ("Q_L", "m3/s", 1e-5, "Cross-vane leakage flow from A to B", |o| o.q_l),
    ("x_s", "m", 1e-5, "Pressure servovalve: spool displacement (0 when valve_type = 0)", |o| o.x_s),
    ("dp_pilot", "Pa", 1e7, "Pressure servovalve: pilot pressure difference P' - P'' (0 when valve_type = 0)", |o| o.dp_pilot),
];

/// The pressure servovalve's parameter block.
const PVALVE_VR_BASE: u32 = 300;
/// Integers and Booleans have their own value-reference spaces.
pub const COUPLING_VR: u32 = 0;
pub const VALVE_TYPE_VR: u32 = 1;
pub const PILOT_MODEL_VR: u32 = 2;
pub const EXPLICIT_START_PRESSURES_VR: u32 = 0;

const START_P_A: [&str; 4] = ["p_S", "p_T", "p_A_0", "explicit_start_pressures"];
const START_P_B: [&str; 4] = ["p_S", "p_T", "p_B_0", "explicit_start_pressures"];
const VALVE: [&str; 6] = ["x_v_0", "valve.Q_rated", "valve.dp_rated", "valve.x_leak", "valve.p_tr", "valve.x_d"];
/// What the pressure servovalve's flows depend on at the start (pilot stage at its balance).
const PRESSURE_VALVE: [&str; 4] = ["valve_type", "pvalve.pilot_model", "pvalve.c_fb", "pvalve.x_o"];
/// What the reduced pilot stage adds to the flows at the start: its flapper follows the
/// current at once, and its spool's force balance feels both chamber pressures.
const REDUCED_PILOT: [&str; 3] = ["i", "pvalve.i_0", "pvalve.k_g"];
const FRICTION: [&str; 6] = ["omega_0", "friction.b_v", "friction.b_c", "friction.b_s", "friction.omega_s", "friction.omega_reg"];



impl JointModel for RotaryModel {
    type Outputs = RotaryOutputs;
    const OUTPUTS: &'static [OutputRow<RotaryOutputs>] = &OUTPUTS;

    fn output_step_deps(name: &str) -> Vec<&'static str> {
        match name {
            "Q_A" | "Q_B" => vec!["p_S", "p_T"],
            "Q_S" => vec!["p_S"],
            "Q_T" => vec!["p_T"],
            _ => vec![],
        }
    }
    fn output_init_deps(name: &str) -> Vec<&'static str> {
        use model::concat as cat;
        match name {
            "theta" => vec!["theta_0"],
            "omega" => vec!["omega_0"],
            "p_A" => START_P_A.to_vec(),
            "p_B" => START_P_B.to_vec(),
            "x_v" => vec!["x_v_0", "valve_type"],
            // p_A - p_B is 0 at the balance and p_A_0 - p_B_0 otherwise: the supply never enters.
            "tau_hyd" => vec!["p_A_0", "p_B_0", "explicit_start_pressures", "actuator.D"],
            "tau_fric" => FRICTION.to_vec(),
            "Q_A" | "Q_B" | "Q_T" => cat(&[&START_P_A, &START_P_B, &VALVE, &PRESSURE_VALVE, &REDUCED_PILOT]),
            "Q_S" => cat(&[&START_P_A, &START_P_B, &VALVE, &PRESSURE_VALVE]),
            "Q_L" => vec!["p_A_0", "p_B_0", "explicit_start_pressures", "actuator.C_L"],
            // the spool starts centred; the pilot chambers at balances fed from the outlets
            "x_s" => vec![],
            "dp_pilot" => vec!["p_S", "p_T", "p_A_0", "p_B_0", "explicit_start_pressures", "valve_type", "pvalve.pilot_model", "pvalve.c_fb"],
            _ => unreachable!("no such output {name}"),
        }
    }

    fn rows() -> Rows<RotaryModel, RotaryOutputs> {
        use Causality::{Input, Parameter};
        const P_MAX: f64 = 1e9;
        let value = RotaryVariable::value;
        let switch = RotaryVariable::switch;
        let params = FlowJointParams::rows().into_iter().map(|row| Variable::parameter(row.lift(|m: &RotaryModel| &m.params, |m| &mut m.params)));
        let pvalve = BoundRow::of_group(|m: &RotaryModel| &m.pvalve, |m| &mut m.pvalve).map(Variable::parameter);
        Rows {
            inputs: vec![
                value(("u", "1", 0.0, [-10.0, 10.0], 1.0, "Flow servovalve command, normalised; saturates at +-1; used only when valve_type = 0"),
                    Input, |m| m.inputs.u, |m, v| m.inputs.u = v),
                value(("tau_ext", "N.m", 0.0, [-1e6, 1e6], 100.0, "External torque on the joint (1e6 N.m is some 800 times what the Maestro's vane holds)"),
                    Input, |m| m.inputs.tau_ext, |m, v| m.inputs.tau_ext = v),
                value(("p_S", "Pa", 211e5, [1e3, P_MAX], 1e7, "Supply pressure (absolute); must exceed p_T"),
                    Input, |m| m.inputs.p_s, |m, v| m.inputs.p_s = v),
                value(("p_T", "Pa", 1e5, [1.0, P_MAX / 2.0], 1e5, "Tank pressure (absolute); at least fluid.p_vap, below p_S"),
                    Input, |m| m.inputs.p_t, |m, v| m.inputs.p_t = v),
                value(("i", "mA", 0.0, [-1e3, 1e3], 10.0,
                    "Torque-motor current of the pressure servovalve (210 bar at 10 mA); used only when valve_type = 1"),
                    Input, |m| m.inputs.i_ma, |m, v| m.inputs.i_ma = v),
            ],
            motion_inputs: vec![
                value(("theta_in", "rad", 0.0, [-100.0, 100.0], 1.0, "Imposed vane angle at the start of each step; used only when coupling = 1 (motion)"),
                    Input, |m| m.motion_in.position, |m, v| m.motion_in.position = v),
                value(("omega_in", "rad/s", 0.0, [-1e4, 1e4], 1.0, "Imposed angular velocity, held over each step; used only when coupling = 1 (motion)"),
                    Input, |m| m.motion_in.velocity, |m, v| m.motion_in.velocity = v),
            ],
            switches: vec![
                RotaryVariable::flag("explicit_start_pressures", EXPLICIT_START_PRESSURES_VR, |m| m.explicit_start_pressures, |m, v| m.explicit_start_pressures = v,
                    "false: both chambers start at the null-valve balance (p_S+p_T)/2; true: at p_A_0 and p_B_0"),
                switch("valve_type", VALVE_TYPE_VR, ValveType::WIRE_RANGE, ValveType::Flow as i32, |m| m.valve_type as i32, |m, v| m.valve_type = ValveType::from_wire(v),
                    "0 = four-way flow servovalve (spec v1; command u); \
                     1 = CEA pressure-control servovalve (seed 000 4; command i in mA, parameters pvalve.*)").enumerated(ValveType::ENUMERATION),
                switch("coupling", COUPLING_VR, RotaryCoupling::WIRE_RANGE, RotaryCoupling::Torque as i32, |m| m.coupling as i32, |m, v| m.coupling = RotaryCoupling::from_wire(v),
                    "0 = torque coupling (the FMU integrates the joint mechanics; the arm supplies tau_ext); \
                     1 = motion coupling (the arm integrates the mechanics and supplies theta_in, omega_in; the FMU returns tau_hyd)").enumerated(RotaryCoupling::ENUMERATION),
                switch("pvalve.pilot_model", PILOT_MODEL_VR, PilotModel::WIRE_RANGE, PilotModel::Reduced as i32, |m| m.pilot_model as i32, |m, v| m.pilot_model = PilotModel::from_wire(v),
                    "Fidelity of the pressure servovalve's pilot stage: 0 = full (flapper, pilot chambers and spool dynamics, seed 000 eqs. 2-13); \
                     1 = reduced, the default (flapper, spool inertia and differential pilot pressure quasi-static: static figures unchanged, \
                     about twice as fast; see docs/pressure-valve.md); used only when valve_type = 1"),
            ],
            start: vec![
                value(("x_v_0", "1", 0.0, [-1.0, 1.0], 1.0, "Initial spool position"), Parameter, |m| m.start.x_v_0, |m, v| m.start.x_v_0 = v),
                value(("p_A_0", "Pa", 106e5, [0.0, P_MAX], 1e7, "Initial pressure in chamber A, used when explicit_start_pressures is true"),
                    Parameter, |m| m.start.p_a_0, |m, v| m.start.p_a_0 = v),
                value(("p_B_0", "Pa", 106e5, [0.0, P_MAX], 1e7, "Initial pressure in chamber B, used when explicit_start_pressures is true"),
                    Parameter, |m| m.start.p_b_0, |m, v| m.start.p_b_0 = v),
                value(("theta_0", "rad", 0.0, [-100.0, 100.0], 1.0, "Initial vane angle; must lie inside the end stops"),
                    Parameter, |m| m.start.theta_0, |m, v| m.start.theta_0 = v),
                value(("omega_0", "rad/s", 0.0, [-100.0, 100.0], 1.0, "Initial angular velocity (100 rad/s, some 40 times the Maestro's no-load speed, into an end stop is what the stop still takes: beyond, a solver fails)"), Parameter, |m| m.start.omega_0, |m, v| m.start.omega_0 = v),
            ],
            params: vec![(PARAM_VR_BASE, params.collect()), (PVALVE_VR_BASE, pvalve.collect())],
        }
    }
}
