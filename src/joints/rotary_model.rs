//! The rotary joint as a configurable model: every parameter, input, start value and
//! switch that the FMU and the CLI expose, one row each in [`RotaryModel::variables`],
//! and the running joint of the chosen valve type it builds.

use super::flow_rotary::{FlowJoint, FlowJointParams, FlowRotary};
use super::pressure_rotary::{PressureJoint, PressureJointParams, PressureRotary, PressureRotaryReduced, ReducedPressureJoint};
use super::rotary::{RotaryInitial, RotaryInputs, RotaryOutputs, RotaryParams, Supply, PRESETS};
use super::{Assembly, Joint, Motion};
use crate::integrator::{IntegrationError, Stats};
use crate::physics::flow_valve::FlowValveParams;
use crate::physics::param::{BoundRow, ParamError, ParamGroup, Parameters};
use crate::physics::pressure_valve::PvParams;
use crate::variables::{Access, Causality, Variability, Variable};
use serde::{Deserialize, Serialize};

/// Values of `valve_type`.
pub const VALVE_FLOW: i32 = 0;
pub const VALVE_PRESSURE: i32 = 1;
/// Values of `coupling`.
pub const COUPLING_TORQUE: i32 = 0;
pub const COUPLING_MOTION: i32 = 1;
/// Values of `pvalve.pilot_model`: the pressure servovalve's pilot stage in full (eqs. 2-13)
/// or reduced (`physics::pressure_valve::reduced`).
pub const PILOT_FULL: i32 = 0;
pub const PILOT_REDUCED: i32 = 1;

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
    pub valve_type: i32,
    pub coupling: i32,
    /// `pvalve.pilot_model`; states saved before it existed ran the full pilot stage (0).
    #[serde(default)]
    pub pilot_model: i32,
}

pub type RotaryVariable = Variable<RotaryModel, RotaryOutputs>;

/// A running rotary joint of either valve type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum RunningJoint {
    Flow(FlowJoint),
    Pressure(PressureJoint),
    ReducedPressure(ReducedPressureJoint),
}

/// What the FMU and the CLI need of a running rotary joint.
pub trait Running: super::Running<RotaryModel, RotaryOutputs> {
    fn outputs_finite(&self) -> bool {
        first_non_finite(&self.outputs()).is_none()
    }
}

impl<T: super::Running<RotaryModel, RotaryOutputs> + ?Sized> Running for T {}

/// The first output that is not finite, with its value.
pub fn first_non_finite(outputs: &RotaryOutputs) -> Option<(&'static str, f64)> {
    OUTPUTS.iter().map(|o| (o.0, (o.4)(outputs))).find(|(_, v)| !v.is_finite())
}

pub use super::Checkpoint;

/// A rotary assembly: builds its parameters from the model.
pub trait RotaryAssembly<const N: usize>:
    Assembly<N, Params = RotaryParams<Self::Valve>, Inputs = RotaryInputs, Initial = RotaryInitial, Outputs = RotaryOutputs>
{
    type Valve: ParamGroup + Clone + PartialEq;
    fn params_of(model: &RotaryModel) -> Self::Params;
    /// Whether `model` (its valve type and pilot model) builds this assembly.
    fn built_by(model: &RotaryModel) -> bool;
}

impl RotaryAssembly<{ FlowRotary::N }> for FlowRotary {
    type Valve = FlowValveParams;
    fn params_of(model: &RotaryModel) -> FlowJointParams {
        model.params.clone()
    }
    fn built_by(model: &RotaryModel) -> bool {
        model.valve_type == VALVE_FLOW
    }
}

impl RotaryAssembly<{ PressureRotary::N }> for PressureRotary {
    type Valve = PvParams;
    fn params_of(model: &RotaryModel) -> PressureJointParams {
        pressure_params(model)
    }
    fn built_by(model: &RotaryModel) -> bool {
        model.valve_type == VALVE_PRESSURE && model.pilot_model == PILOT_FULL
    }
}

impl RotaryAssembly<{ PressureRotaryReduced::N }> for PressureRotaryReduced {
    type Valve = PvParams;
    fn params_of(model: &RotaryModel) -> PressureJointParams {
        pressure_params(model)
    }
    fn built_by(model: &RotaryModel) -> bool {
        model.valve_type == VALVE_PRESSURE && model.pilot_model == PILOT_REDUCED
    }
}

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

impl<A: RotaryAssembly<N>, const N: usize> super::Running<RotaryModel, RotaryOutputs> for Joint<A, N> {
    fn time(&self) -> f64 {
        self.state.t
    }
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        Joint::advance_to(self, t_end)
    }
    fn outputs(&self) -> RotaryOutputs {
        Joint::outputs(self)
    }
    fn hold(&mut self, model: &RotaryModel, parameters: bool) {
        self.inputs = model.inputs;
        self.motion = model.motion();
        if parameters {
            self.params = A::params_of(model);
        }
    }
    fn checkpoint(&self) -> Checkpoint {
        Joint::checkpoint(self)
    }
    fn rollback(&mut self, point: &Checkpoint) {
        Joint::rollback(self, point)
    }
    fn stats(&self) -> Stats {
        self.stats
    }
    fn check(&self, model: &RotaryModel) -> Result<(), String> {
        super::check_tolerance(self.rtol).map_err(|e| e.to_string())?;
        if !A::built_by(model) {
            return Err("the running joint is not the one valve_type and pvalve.pilot_model build".into());
        }
        A::validate(&self.params, &self.inputs).map_err(|e| e.to_string())?;
        if self.params != A::params_of(model) || self.inputs != model.inputs || self.motion != model.motion() {
            return Err("the running joint's parameters, inputs or motion differ from the model's".into());
        }
        self.check_integrator_state()?;
        check_physical(&self.params, &A::STATE_NAMES, &self.state.y)
    }
    fn state_names(&self) -> &'static [&'static str] {
        &A::STATE_NAMES
    }
}

/// Upper bound of a pressure state in a saved state: far beyond any rig (an integrator
/// failing on an absurd input gets to about 4e10 Pa before it gives up), below forgeries.
pub const MAX_PRESSURE: f64 = 1e11;

fn check_physical<V>(params: &RotaryParams<V>, names: &[&str], y: &[f64]) -> Result<(), String> {
    let (limits, p_vap) = (params.actuator.volume_limits(), params.fluid.p_vap);
    for (name, &value) in names.iter().zip(y) {
        let is_pressure = name.starts_with('p') || name.starts_with('P');
        if is_pressure && !(value >= p_vap * (1.0 - 1e-12) && value <= MAX_PRESSURE) {
            return Err(format!("state {name} = {value} Pa is outside [{}, {MAX_PRESSURE:e}] Pa", p_vap));
        }
        if *name == "theta" && !(value > limits.0 && value < limits.1) {
            return Err(format!("state theta = {value} rad is outside ({}, {}) rad, where a chamber volume vanishes", limits.0, limits.1));
        }
    }
    Ok(())
}

/// The running joint of either valve type is itself a running rotary joint.
impl super::Running<RotaryModel, RotaryOutputs> for RunningJoint {
    fn time(&self) -> f64 {
        self.get().time()
    }
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        self.get_mut().advance_to(t_end)
    }
    fn outputs(&self) -> RotaryOutputs {
        self.get().outputs()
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
    fn check(&self, model: &RotaryModel) -> Result<(), String> {
        if self.valve_type() != model.valve_type {
            return Err("inconsistent (valve_type and running joint disagree)".into());
        }
        self.get().check(model)
    }
    fn state_names(&self) -> &'static [&'static str] {
        self.get().state_names()
    }
}

impl RunningJoint {
    pub fn get(&self) -> &dyn Running {
        match self {
            RunningJoint::Flow(j) => j,
            RunningJoint::Pressure(j) => j,
            RunningJoint::ReducedPressure(j) => j,
        }
    }

    pub fn get_mut(&mut self) -> &mut dyn Running {
        match self {
            RunningJoint::Flow(j) => j,
            RunningJoint::Pressure(j) => j,
            RunningJoint::ReducedPressure(j) => j,
        }
    }

    pub fn valve_type(&self) -> i32 {
        match self {
            RunningJoint::Flow(_) => VALVE_FLOW,
            RunningJoint::Pressure(_) | RunningJoint::ReducedPressure(_) => VALVE_PRESSURE,
        }
    }
}

impl Default for RotaryModel {
    fn default() -> Self {
        let mut model = RotaryModel {
            params: FlowJointParams::default(),
            pvalve: PvParams::design(),
            inputs: RotaryInputs { u: 0.0, i_ma: 0.0, tau_ext: 0.0, p_s: 211e5, p_t: 1e5 },
            motion_in: Motion { position: 0.0, velocity: 0.0 },
            start: StartValues { x_v_0: 0.0, p_a_0: 106e5, p_b_0: 106e5, theta_0: 0.0, omega_0: 0.0 },
            explicit_start_pressures: false,
            valve_type: VALVE_FLOW,
            coupling: COUPLING_TORQUE,
            pilot_model: PILOT_REDUCED,
        };
        // the rows' start values are the defaults: one source
        for v in RotaryModel::variables() {
            if let Some(start) = v.start {
                v.set_number(&mut model, start).expect("start values are inside their ranges");
            }
        }
        model
    }
}

impl RotaryModel {
    /// A preset of the flow joint (supply included); the pressure servovalve keeps its design.
    pub fn preset(name: &str) -> Result<Self, String> {
        let (params, supply) =
            FlowRotary::preset(name).ok_or_else(|| format!("unknown preset '{name}'; known presets: {}", PRESETS.join(", ")))?;
        let mut model = RotaryModel { params, ..RotaryModel::default() };
        model.inputs.p_s = supply.p_s;
        model.inputs.p_t = supply.p_t;
        Ok(model)
    }

    pub fn supply(&self) -> Supply {
        self.inputs.supply()
    }

    /// The imposed motion the next step starts from: `Some` in motion coupling.
    pub fn motion(&self) -> Option<Motion> {
        (self.coupling == COUPLING_MOTION).then_some(self.motion_in)
    }

    pub fn initial(&self) -> RotaryInitial {
        let s = &self.start;
        let (p_a, p_b) = if self.explicit_start_pressures { (Some(s.p_a_0), Some(s.p_b_0)) } else { (None, None) };
        RotaryInitial { x_v: s.x_v_0, p_a, p_b, theta: s.theta_0, omega: s.omega_0 }
    }

    /// Sets a variable by name from a number (`--set NAME=VALUE`), range-checked.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let variables = RotaryModel::variables();
        let v = variables.iter().find(|v| v.name == name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        v.set_number(self, value)
    }

    /// Every check of a model before it runs, shared by the FMU, the CLI and the diagnosis.
    pub fn validate(&self) -> Result<(), ParamError> {
        for v in RotaryModel::variables() {
            if let Some(value) = v.number(self) {
                if !v.admits(value) {
                    return Err(v.out_of_range(value));
                }
            }
        }
        // the ranges were checked through the rows above: what remains are the cross-checks
        self.params.check_stroke()?;
        self.supply().validate(self.params.fluid.p_vap)?;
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
            for (name, value) in [("p_A_0", self.start.p_a_0), ("p_B_0", self.start.p_b_0)] {
                if value < self.params.fluid.p_vap {
                    return Err(ParamError::OutOfRange {
                        name: name.into(),
                        value,
                        allowed: format!(">= fluid.p_vap = {} Pa (explicit_start_pressures is true)", self.params.fluid.p_vap),
                    });
                }
            }
        }
        Ok(())
    }

    /// What a step of length `h` needs of the inputs held now: a supply above the tank, and
    /// in motion coupling an imposed angle that keeps both chamber volumes positive.
    pub fn check_step(&self, h: f64) -> Result<(), ParamError> {
        self.supply().validate(self.params.fluid.p_vap)?;
        if let Some(motion) = self.motion() {
            let (lo, hi) = self.params.actuator.volume_limits();
            let end = motion.position + h * motion.velocity;
            if !(motion.position > lo && motion.position < hi && end > lo && end < hi) {
                return Err(ParamError::Invalid(format!(
                    "motion coupling: theta_in = {} rad with omega_in = {} rad/s leaves ({lo}, {hi}) rad within the step, where a chamber volume would vanish",
                    motion.position, motion.velocity
                )));
            }
        }
        Ok(())
    }

    /// Where a failed integration stopped and what most likely made the model unsolvable:
    /// the states, the inputs and the causes found in them (`theta_start`: the angle the run
    /// started from). The CLI and the FMU's fmi2Discard give the same context.
    pub fn explain_failure(&self, joint: &dyn super::Running<RotaryModel, RotaryOutputs>, theta_start: f64) -> String {
        let show = crate::table::show;
        let (p, i) = (&self.params, &self.inputs);
        let point = joint.checkpoint();
        let names = joint.state_names();
        let states: Vec<String> = names.iter().zip(point.states()).map(|(n, v)| format!("{n} = {}", show(*v))).collect();
        let theta = names.iter().position(|n| *n == "theta").map_or(theta_start, |k| point.y[k]);
        let mut causes = vec![];
        if point.states().iter().any(|v| !v.is_finite()) {
            causes.push("a state is no longer finite: check the parameters".to_string());
        }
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
        if causes.is_empty() {
            causes.push("none found in the states and inputs: try a tighter tolerance, or check the parameters".to_string());
        }
        format!(
            "  states: {}\n  inputs: u = {}, i = {} mA, tau_ext = {} N.m, p_S = {} Pa, p_T = {} Pa\n  likely cause: {}",
            states.join(", "),
            show(i.u),
            show(i.i_ma),
            show(i.tau_ext),
            show(i.p_s),
            show(i.p_t),
            causes.join("; ")
        )
    }

    /// The running joint of the chosen valve type, in its initial state at `t0`.
    pub fn build(&self, rtol: f64, t0: f64) -> Result<RunningJoint, ParamError> {
        self.validate()?;
        let mut joint = match self.valve_type {
            VALVE_PRESSURE if self.pilot_model == PILOT_REDUCED => {
                RunningJoint::ReducedPressure(Joint::new(PressureRotaryReduced::params_of(self), self.inputs, &self.initial(), rtol, t0)?)
            }
            VALVE_PRESSURE => RunningJoint::Pressure(Joint::new(PressureRotary::params_of(self), self.inputs, &self.initial(), rtol, t0)?),
            _ => RunningJoint::Flow(Joint::new(FlowRotary::params_of(self), self.inputs, &self.initial(), rtol, t0)?),
        };
        joint.get_mut().hold(self, true);
        Ok(joint)
    }

    /// The flow joint alone (the CLI's simulate and the diagnosis).
    pub fn build_flow(&self, rtol: f64, t0: f64) -> Result<FlowJoint, ParamError> {
        self.validate()?;
        Joint::new(self.params.clone(), self.inputs, &self.initial(), rtol, t0)
    }
}

// ---- the variables table ----

/// The outputs: (name, unit, nominal, description, field).
pub const OUTPUTS: [(&str, &str, f64, &str, fn(&RotaryOutputs) -> f64); 14] = [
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


const INPUT_VR_BASE: u32 = 0;
const OUTPUT_VR_BASE: u32 = 10;
const INITIAL_VR_BASE: u32 = 30;
const MOTION_INPUT_VR_BASE: u32 = 50;
const PARAM_VR_BASE: u32 = 100;
const PVALVE_VR_BASE: u32 = 300;
/// Integers and Booleans have their own value-reference spaces.
pub const COUPLING_VR: u32 = 0;
pub const VALVE_TYPE_VR: u32 = 1;
pub const PILOT_MODEL_VR: u32 = 2;
pub const EXPLICIT_START_PRESSURES_VR: u32 = 0;

type Getter = fn(&RotaryModel) -> f64;
type Setter = fn(&mut RotaryModel, f64);

fn real(name: &str, vr: u32, causality: Causality, variability: Variability, get: Getter, set: Setter) -> RotaryVariable {
    Variable::real(name, vr, causality, variability, get, set)
}

/// An input or start value: (name, vr, unit, start, [min, max], nominal, description, field).
fn value(spec: (&str, u32, &'static str, f64, [f64; 2], f64, &str), causality: Causality, get: Getter, set: Setter) -> RotaryVariable {
    Variable::value(spec, causality, get, set)
}

/// An Integer switch: a fixed parameter, its values `first..=last`, starting at `start`.
fn switch(name: &str, vr: u32, range: [i32; 2], start: i32, get: fn(&RotaryModel) -> i32, set: fn(&mut RotaryModel, i32), description: &str) -> RotaryVariable {
    Variable::switch(name, vr, range, start, get, set, description)
}

fn output(name: &str, vr: u32, unit: &'static str, nominal: f64, description: &str, get: fn(&RotaryOutputs) -> f64) -> RotaryVariable {
    Variable::output(name, vr, unit, nominal, description, get, output_step_deps(name), output_init_deps(name))
}

const START_P_A: [&str; 4] = ["p_S", "p_T", "p_A_0", "explicit_start_pressures"];
const START_P_B: [&str; 4] = ["p_S", "p_T", "p_B_0", "explicit_start_pressures"];
const VALVE: [&str; 6] = ["x_v_0", "valve.Q_rated", "valve.dp_rated", "valve.x_leak", "valve.p_tr", "valve.x_d"];
/// What the pressure servovalve's flows depend on at the start (pilot stage at its balance).
const PRESSURE_VALVE: [&str; 4] = ["valve_type", "pvalve.pilot_model", "pvalve.c_fb", "pvalve.x_o"];
/// What the reduced pilot stage adds to the flows at the start: its flapper follows the
/// current at once, and its spool's force balance feels both chamber pressures.
const REDUCED_PILOT: [&str; 3] = ["i", "pvalve.i_0", "pvalve.k_g"];
const FRICTION: [&str; 6] = ["omega_0", "friction.b_v", "friction.b_c", "friction.b_s", "friction.omega_s", "friction.omega_reg"];

/// Knowns each output depends on at initialisation (inputs, parameters, start values).
fn output_init_deps(name: &str) -> Vec<&'static str> {
    let cat = |parts: &[&[&'static str]]| parts.iter().flat_map(|p| p.iter().copied()).collect::<Vec<_>>();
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

/// Inputs each output depends on directly at communication points.
fn output_step_deps(name: &str) -> Vec<&'static str> {
    match name {
        "Q_A" | "Q_B" => vec!["p_S", "p_T"],
        "Q_S" => vec!["p_S"],
        "Q_T" => vec!["p_T"],
        _ => vec![],
    }
}

impl RotaryModel {
    /// The variables of these names, in this order (each must exist).
    pub fn variables_named(names: &[&str]) -> Vec<RotaryVariable> {
        let mut all = RotaryModel::variables();
        names.iter().map(|name| all.iter().position(|v| v.name == *name).map(|i| all.swap_remove(i)).expect("a variable of the model")).collect()
    }

    /// Every variable, in modelDescription order: one row each, bound to its field.
    pub fn variables() -> Vec<RotaryVariable> {
        use Causality::{Input, Parameter};
        const P_MAX: f64 = 1e9;
        let mut vars = vec![
            value(("u", INPUT_VR_BASE, "1", 0.0, [-10.0, 10.0], 1.0,
                "Flow servovalve command, normalised; saturates at +-1; used only when valve_type = 0"),
                Input, |m| m.inputs.u, |m, v| m.inputs.u = v),
            value(("tau_ext", INPUT_VR_BASE + 1, "N.m", 0.0, [-1e6, 1e6], 100.0, "External torque on the joint (1e6 N.m is some 800 times what the Maestro's vane holds)"),
                Input, |m| m.inputs.tau_ext, |m, v| m.inputs.tau_ext = v),
            value(("p_S", INPUT_VR_BASE + 2, "Pa", 211e5, [1e3, P_MAX], 1e7, "Supply pressure (absolute); must exceed p_T"),
                Input, |m| m.inputs.p_s, |m, v| m.inputs.p_s = v),
            value(("p_T", INPUT_VR_BASE + 3, "Pa", 1e5, [1.0, P_MAX / 2.0], 1e5, "Tank pressure (absolute); at least fluid.p_vap, below p_S"),
                Input, |m| m.inputs.p_t, |m, v| m.inputs.p_t = v),
            value(("i", INPUT_VR_BASE + 4, "mA", 0.0, [-1e3, 1e3], 10.0,
                "Torque-motor current of the pressure servovalve (210 bar at 10 mA); used only when valve_type = 1"),
                Input, |m| m.inputs.i_ma, |m, v| m.inputs.i_ma = v),
            value(("theta_in", MOTION_INPUT_VR_BASE, "rad", 0.0, [-100.0, 100.0], 1.0,
                "Imposed vane angle at the start of each step; used only when coupling = 1 (motion)"),
                Input, |m| m.motion_in.position, |m, v| m.motion_in.position = v),
            value(("omega_in", MOTION_INPUT_VR_BASE + 1, "rad/s", 0.0, [-1e4, 1e4], 1.0,
                "Imposed angular velocity, held over each step; used only when coupling = 1 (motion)"),
                Input, |m| m.motion_in.velocity, |m, v| m.motion_in.velocity = v),
        ];
        for (k, &(name, unit, nominal, description, get)) in OUTPUTS.iter().enumerate() {
            vars.push(output(name, OUTPUT_VR_BASE + k as u32, unit, nominal, description, get));
        }
        vars.push(Variable {
            access: Access::Boolean { get: |m| m.explicit_start_pressures, set: |m, v| m.explicit_start_pressures = v },
            start: Some(0.0),
            description: "false: both chambers start at the null-valve balance (p_S+p_T)/2; true: at p_A_0 and p_B_0".into(),
            ..real("explicit_start_pressures", EXPLICIT_START_PRESSURES_VR, Parameter, Variability::Fixed, |_| 0.0, |_, _| {})
        });
        vars.push(switch("valve_type", VALVE_TYPE_VR, [VALVE_FLOW, VALVE_PRESSURE], VALVE_FLOW, |m| m.valve_type, |m, v| m.valve_type = v,
            "0 = four-way flow servovalve (spec v1; command u); \
             1 = CEA pressure-control servovalve (seed 000 4; command i in mA, parameters pvalve.*)"));
        vars.push(switch("coupling", COUPLING_VR, [COUPLING_TORQUE, COUPLING_MOTION], COUPLING_TORQUE, |m| m.coupling, |m, v| m.coupling = v,
            "0 = torque coupling (the FMU integrates the joint mechanics; the arm supplies tau_ext); \
             1 = motion coupling (the arm integrates the mechanics and supplies theta_in, omega_in; the FMU returns tau_hyd)"));
        vars.push(switch("pvalve.pilot_model", PILOT_MODEL_VR, [PILOT_FULL, PILOT_REDUCED], PILOT_REDUCED, |m| m.pilot_model, |m, v| m.pilot_model = v,
            "Fidelity of the pressure servovalve's pilot stage: 0 = full (flapper, pilot chambers and spool dynamics, seed 000 eqs. 2-13); \
             1 = reduced, the default (flapper, spool inertia and differential pilot pressure quasi-static: static figures unchanged, \
             about twice as fast; see docs/pressure-valve.md); used only when valve_type = 1"));
        vars.extend([
            value(("x_v_0", INITIAL_VR_BASE, "1", 0.0, [-1.0, 1.0], 1.0, "Initial spool position"),
                Parameter, |m| m.start.x_v_0, |m, v| m.start.x_v_0 = v),
            value(("p_A_0", INITIAL_VR_BASE + 1, "Pa", 106e5, [0.0, P_MAX], 1e7,
                "Initial pressure in chamber A, used when explicit_start_pressures is true"),
                Parameter, |m| m.start.p_a_0, |m, v| m.start.p_a_0 = v),
            value(("p_B_0", INITIAL_VR_BASE + 2, "Pa", 106e5, [0.0, P_MAX], 1e7,
                "Initial pressure in chamber B, used when explicit_start_pressures is true"),
                Parameter, |m| m.start.p_b_0, |m, v| m.start.p_b_0 = v),
            value(("theta_0", INITIAL_VR_BASE + 3, "rad", 0.0, [-100.0, 100.0], 1.0,
                "Initial vane angle; must lie inside the end stops"),
                Parameter, |m| m.start.theta_0, |m, v| m.start.theta_0 = v),
            value(("omega_0", INITIAL_VR_BASE + 4, "rad/s", 0.0, [-1e4, 1e4], 1.0, "Initial angular velocity"),
                Parameter, |m| m.start.omega_0, |m, v| m.start.omega_0 = v),
        ]);
        let params = FlowJointParams::rows().into_iter().map(|row| row.lift(|m: &RotaryModel| &m.params, |m| &mut m.params));
        vars.extend(params.enumerate().map(|(k, row)| Variable::parameter(row, PARAM_VR_BASE + k as u32)));
        let pvalve = BoundRow::of_group(|m: &RotaryModel| &m.pvalve, |m| &mut m.pvalve);
        vars.extend(pvalve.enumerate().map(|(k, row)| Variable::parameter(row, PVALVE_VR_BASE + k as u32)));
        vars
    }
}
