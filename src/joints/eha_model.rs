//! The EHA bench as a configurable model (WaterEhaRig.fmu): every parameter, input and
//! start value one row each, and the running rig it builds. Its inputs are what the rig's
//! logger records: the motor speed `n`, the valve command `u` and the ambient pressure. The
//! valve's position and the loading device's phase are the rig's discrete state, updated
//! whenever the inputs are held (at each communication point, as the diagnosis updates them
//! at each sample): the valve acts on the command of `valve.t_switch` ago, the device holds
//! from the valve's first extension and releases from its first switch to retract.

use super::continuous::AsContinuous;
use super::descriptor::JointDescriptor;
use super::eha::{EhaAssembly, EhaInitial, EhaInputs, EhaJoint, EhaOutputs, EhaParams, EHA_PRESETS};
use super::model::{self, JointModel, OutputRow, Rows, PARAM_VR_BASE};
use super::{Checkpoint, Running};
use crate::integrator::{IntegrationError, Stats};
use crate::physics::directional_valve::ValvePosition;
use crate::physics::loading_device::LoadPhase;
use crate::physics::param::{ParamError, Parameters};
use crate::variables::{Causality, Variable, VariableTable};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The rig's inputs as logged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EhaCommand {
    /// Motor speed as logged [rpm].
    pub n: f64,
    /// The valve command as the firmware reads it (its dead band is `valve.u_deadband`).
    pub u: f64,
    /// Ambient pressure [Pa]: the gauge pressures' zero, the vented rod side.
    pub p_amb: f64,
}

/// Start values as the FMU and `--set` name them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EhaStart {
    pub p_a_0: f64,
    pub p_b_0: f64,
    pub x_0: f64,
    pub v_0: f64,
}

/// A configured EHA bench, before and while it runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EhaModel {
    pub params: EhaParams,
    pub inputs: EhaCommand,
    pub start: EhaStart,
}

pub type EhaVariable = Variable<EhaModel, EhaOutputs>;

impl Default for EhaModel {
    fn default() -> Self {
        EhaModel {
            params: EhaParams::default(),
            inputs: EhaCommand { n: 0.0, u: 0.0, p_amb: 0.0 },
            start: EhaStart { p_a_0: 0.0, p_b_0: 0.0, x_0: 0.0, v_0: 0.0 },
        }
        .at_row_starts()
    }
}

impl EhaModel {
    pub fn initial(&self) -> EhaInitial {
        let s = &self.start;
        EhaInitial { p_a: s.p_a_0, p_b: s.p_b_0, x: s.x_0, v: s.v_0 }
    }
}

/// Commands kept for the valve's switching time: enough for 1 s at 10 kHz.
const MAX_COMMANDS: usize = 10_000;
/// Times closer than this count as one sample (a command logged at t meets t + t_switch).
const SAME_TIME: f64 = 1e-9;

/// The running rig: the assembly and the discrete state its inputs drive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EhaRunning {
    pub joint: EhaJoint,
    /// (time, u) of the commands held within the last `valve.t_switch`, and the one before.
    commands: VecDeque<(f64, f64)>,
    /// When the valve first went to retract since it last extended.
    released_at: Option<f64>,
}

impl EhaRunning {
    /// The command the valve acts on at time `t`: the last held at or before t - t_switch,
    /// or the first one held.
    fn delayed_command(&self, t: f64) -> f64 {
        let due = t - self.joint.params.valve.t_switch + SAME_TIME;
        self.commands.iter().rev().find(|(time, _)| *time <= due).or(self.commands.front()).map_or(0.0, |c| c.1)
    }

    /// Records the command held at the joint's time and updates the valve and the device.
    fn hold_command(&mut self, command: &EhaCommand) {
        let t = self.joint.state.t;
        match self.commands.back_mut() {
            Some(last) if (t - last.0).abs() <= SAME_TIME => last.1 = command.u,
            _ => self.commands.push_back((t, command.u)),
        }
        // the commands older than the one due now are never read again
        let due = t - self.joint.params.valve.t_switch + SAME_TIME;
        while self.commands.len() > MAX_COMMANDS || (self.commands.len() > 1 && self.commands[1].0 <= due) {
            self.commands.pop_front();
        }
        let valve = self.joint.params.valve.position(self.delayed_command(t));
        match valve {
            ValvePosition::Extend => self.released_at = None,
            ValvePosition::Retract if self.released_at.is_none() => self.released_at = Some(t),
            _ => {}
        }
        let load = match self.released_at {
            Some(t0) => LoadPhase::Released { t_released: t - t0 },
            None if valve == ValvePosition::Extend || self.joint.inputs.load == LoadPhase::Holding => LoadPhase::Holding,
            None => self.joint.inputs.load,
        };
        self.joint.inputs = EhaInputs { n: command.n, valve, load, p_amb: command.p_amb };
    }
}

impl Running<EhaModel, EhaOutputs> for EhaRunning {
    fn time(&self) -> f64 {
        self.joint.time()
    }
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        self.joint.advance_to(t_end)
    }
    fn outputs(&self) -> EhaOutputs {
        self.joint.outputs()
    }
    fn state_outputs(&self) -> EhaOutputs {
        use super::Assembly;
        EhaAssembly::state_outputs(&self.joint.params, &self.joint.inputs, &self.joint.state.y)
    }
    fn hold(&mut self, model: &EhaModel, parameters: bool) {
        if parameters {
            self.joint.params = model.params.clone();
        }
        self.hold_command(&model.inputs);
    }
    fn checkpoint(&self) -> Checkpoint {
        self.joint.checkpoint()
    }
    fn rollback(&mut self, point: &Checkpoint) {
        self.joint.rollback(point)
    }
    fn stats(&self) -> Stats {
        self.joint.stats
    }
    fn check(&self, model: &EhaModel, physical: bool) -> Result<(), String> {
        use super::Assembly;
        super::check_tolerance(self.joint.rtol).map_err(|e| e.to_string())?;
        EhaAssembly::validate(&self.joint.params, &self.joint.inputs).map_err(|e| e.to_string())?;
        let i = &self.joint.inputs;
        if self.joint.params != model.params || i.n != model.inputs.n || i.p_amb != model.inputs.p_amb || self.joint.motion.is_some() {
            return Err("the running rig's parameters or inputs differ from the model's".into());
        }
        let t = self.joint.state.t;
        if self.commands.is_empty() || self.commands.iter().any(|(time, u)| !(time.is_finite() && u.is_finite() && *time <= t + SAME_TIME)) {
            return Err("the valve's command history is empty, not finite or after the rig's time".into());
        }
        if self.released_at.is_some_and(|t0| !(t0.is_finite() && t0 <= t + SAME_TIME)) {
            return Err("the loading device's release time is not finite or after the rig's time".into());
        }
        self.joint.check_integrator_state()?;
        if !physical {
            return Ok(());
        }
        let p = &self.joint.params;
        let (lo, hi) = p.cylinder.volume_limits();
        model::check_physical(&EhaAssembly::STATE_NAMES, &self.joint.state.y, p.fluid.p_vap, ("x", "m"), (lo + p.encoder.x_stop, hi + p.encoder.x_stop))
    }
    fn state_names(&self) -> &'static [&'static str] {
        use super::Assembly;
        &EhaAssembly::STATE_NAMES
    }
}

impl AsContinuous for EhaRunning {
    const LAYOUT: &'static super::continuous::Layout = &super::eha::EHA_LAYOUT;
    const INPUTS: &'static [&'static str] = super::eha::CONTINUOUS_INPUTS;
    fn continuous(&self) -> &dyn super::continuous::ContinuousJoint {
        &self.joint
    }
    fn continuous_mut(&mut self) -> &mut dyn super::continuous::ContinuousJoint {
        &mut self.joint
    }
    fn configurations() -> Vec<Self> {
        vec![EhaModel::default().build(1e-6, 0.0).expect("the default model builds")]
    }
}

/// The EHA bench: WaterEhaRig.fmu.
impl JointDescriptor for EhaModel {
    type Running = EhaRunning;
    const IDENTIFIER: &'static str = "WaterEhaRig";
    const DESCRIPTION: &'static str = "Pump-controlled cylinder rig (the EHA bench of docs/real-recordings.md): a pump at the logged motor speed feeds through a closed-centre 4/3 on/off valve, hoses and line accumulators a single-rod cylinder under a loading device";
    const INSTANCE_MAGIC: u64 = 0x5741_5445_5245_4841; // "WATEREHA"
    const PRESETS: &'static [&'static str] = EHA_PRESETS;
    const INPUT_COLUMNS: &'static [&'static str] = &["n", "u", "p_amb"];

    fn table() -> &'static VariableTable<Self> {
        static TABLE: VariableTable<EhaModel> = VariableTable::new();
        &TABLE
    }

    fn preset(name: &str) -> Option<Self> {
        let params = EhaAssembly::preset(name)?;
        Some(EhaModel { params, ..EhaModel::default() })
    }

    /// Every element parameter: the bench has no supply of its own.
    fn in_preset_file(name: &str) -> bool {
        name.contains('.')
    }

    /// Ranges, the rows' cross-checks, the start inside the stroke and above the vapour pressure.
    fn validate(&self) -> Result<(), ParamError> {
        self.check_ranges()?;
        self.params.validate()?;
        let p = &self.params;
        let extension = p.encoder.extension(self.start.x_0);
        if !(0.0..=p.cylinder.stroke).contains(&extension) {
            return Err(ParamError::OutOfRange {
                name: "x_0".into(),
                value: self.start.x_0,
                allowed: format!("inside the stroke [{}, {}] m as the encoder reads it", p.encoder.x_stop, p.encoder.x_stop + p.cylinder.stroke),
            });
        }
        model::check_start_pressures(&[("p_A_0", self.start.p_a_0), ("p_B_0", self.start.p_b_0)], p.fluid.p_vap)
    }

    /// The inputs' ranges say all a step needs.
    fn check_step(&self, _h: f64) -> Result<(), ParamError> {
        Ok(())
    }

    fn build(&self, rtol: f64, t0: f64) -> Result<EhaRunning, ParamError> {
        self.validate()?;
        let c = &self.inputs;
        let inputs = EhaInputs { n: c.n, valve: ValvePosition::Centre, load: LoadPhase::Released { t_released: f64::MAX }, p_amb: c.p_amb };
        let mut running = EhaRunning { joint: EhaJoint::new(self.params.clone(), inputs, &self.initial(), rtol, t0)?, commands: VecDeque::new(), released_at: None };
        running.hold(self, true);
        Ok(running)
    }

    /// The causes looked for: the piston beyond its stroke, a line pressure beyond what the pump delivers.
    fn failure_causes(&self, names: &[&str], states: &[f64]) -> Vec<String> {
        let show = crate::table::show;
        let p = &self.params;
        let mut causes = vec![];
        let x = model::state_named(names, states, "x").unwrap_or(self.start.x_0);
        let (lo, hi) = (p.encoder.x_stop, p.encoder.x_stop + p.cylinder.stroke);
        if x > hi + 0.01 || x < lo - 0.01 {
            causes.push(format!("x = {} m is beyond the stroke [{}, {}] m: check x_0, encoder.x_stop and stop.k = {} N/m", show(x), show(lo), show(hi), show(p.stop.k)));
        }
        for line in ["p_A", "p_B"] {
            if let Some(pressure) = model::state_named(names, states, line).filter(|v| *v > 10.0 * p.pump.dp_nom) {
                causes.push(format!("{line} = {} Pa is over ten times the pump's rated pressure pump.dp_nom = {} Pa: check load.F and the valve command", show(pressure), show(p.pump.dp_nom)));
            }
        }
        causes
    }

    fn documentation(variable_rows: &str, preset_items: &str) -> String {
        super::eha_documentation::documentation(variable_rows, preset_items)
    }

    /// The ranges of the rows say it all: the rig has no supply to compare with a tank.
    fn check_inputs(&self) -> Result<(), (&'static str, String)> {
        Ok(())
    }

    fn command_column(&self) -> (&'static str, String) {
        ("u", String::new())
    }
}

// ---- the variables table ----

/// The outputs: (name, unit, nominal, description, field).
pub const OUTPUTS: [OutputRow<EhaOutputs>; 11] = [
    ("x", "m", 0.01, "Piston position as the encoder reads it (0 where the run starts), positive extending", |o| o.x),
    ("v", "m/s", 0.01, "Piston velocity, positive extending", |o| o.v),
    ("p_A", "Pa", 1e6, "Pressure of line A, the cap side (absolute)", |o| o.p_a),
    ("p_B", "Pa", 1e6, "Pressure of line B, the rod side (absolute)", |o| o.p_b),
    ("Q_pump", "m3/s", 1e-5, "Flow the pump delivers", |o| o.q_pump),
    ("Q_accA", "m3/s", 1e-5, "Flow from accumulator A into line A", |o| o.q_acc_a),
    ("Q_accB", "m3/s", 1e-5, "Flow from accumulator B into line B", |o| o.q_acc_b),
    ("F_load", "N", 1e3, "Force of the loading device, resisting extension", |o| o.f_load),
    ("F_fric", "N", 1e3, "Friction and rod damping, resisting motion", |o| o.f_fric),
    ("V_fA", "m3", 1e-4, "Oil in accumulator A", |o| o.v_fa),
    ("V_fB", "m3", 1e-4, "Oil in accumulator B", |o| o.v_fb),
];

const PUMP: [&str; 7] = ["n", "u", "pump.D", "pump.speed_gain", "pump.eta_v", "pump.n_nom", "pump.dp_nom"];
const ACCUMULATOR: [&str; 6] = ["p_amb", "accumulator.V_c", "accumulator.p_pre", "accumulator.kappa", "accumulator.G", "accumulator.dp_switch"];
const LOAD: [&str; 8] = ["u", "load.F", "load.x_free", "load.x_engage", "load.F_ret", "load.tau_release", "load.m", "x_0"];
const FRICTION: [&str; 7] = ["v_0", "friction.b_v", "friction.F_c", "friction.F_s", "friction.v_s", "friction.v_reg", "load.d_rod"];

impl JointModel for EhaModel {
    type Outputs = EhaOutputs;
    const OUTPUTS: &'static [OutputRow<EhaOutputs>] = &OUTPUTS;

    fn output_step_deps(name: &str) -> Vec<&'static str> {
        match name {
            "Q_pump" => vec!["n", "u"],
            "Q_accA" | "Q_accB" => vec!["p_amb"],
            "F_load" => vec!["u"],
            _ => vec![],
        }
    }
    fn output_init_deps(name: &str) -> Vec<&'static str> {
        use model::concat as cat;
        match name {
            "x" => vec!["x_0"],
            "v" => vec!["v_0"],
            "p_A" => vec!["p_A_0"],
            "p_B" => vec!["p_B_0"],
            "Q_pump" => cat(&[&PUMP, &["p_A_0", "p_B_0", "valve.u_deadband", "valve.t_switch"]]),
            "Q_accA" => cat(&[&ACCUMULATOR, &["p_A_0", "p_B_0"]]),
            "Q_accB" => cat(&[&ACCUMULATOR, &["p_A_0", "p_B_0"]]),
            "F_load" => cat(&[&LOAD, &["valve.u_deadband", "valve.t_switch"]]),
            "F_fric" => FRICTION.to_vec(),
            "V_fA" => cat(&[&ACCUMULATOR[..4], &["p_A_0"]]),
            "V_fB" => cat(&[&ACCUMULATOR[..4], &["p_B_0"]]),
            _ => unreachable!("no such output {name}"),
        }
    }

    fn rows() -> Rows<EhaModel, EhaOutputs> {
        use Causality::{Input, Parameter};
        let value = EhaVariable::value;
        let params = EhaParams::rows().into_iter().map(|row| Variable::parameter(row.lift(|m: &EhaModel| &m.params, |m| &mut m.params)));
        Rows {
            inputs: vec![
                value(("n", "rpm", 0.0, [-1e5, 1e5], 1000.0, "Motor speed as logged; the pump delivers pump.D pump.speed_gain n less its leakage"),
                    Input, |m| m.inputs.n, |m, v| m.inputs.n = v),
                value(("u", "1", 0.0, [-1e6, 1e6], 100.0, "Valve command as the firmware reads it: above valve.u_deadband P to A (extend), below its negative P to B, centred between"),
                    Input, |m| m.inputs.u, |m, v| m.inputs.u = v),
                value(("p_amb", "Pa", 101325.0, [2e4, 1.2e5], 1e5, "Ambient pressure (absolute): the zero of gauge pressures, the vented rod side"),
                    Input, |m| m.inputs.p_amb, |m, v| m.inputs.p_amb = v),
            ],
            motion_inputs: vec![],
            switches: vec![],
            start: vec![
                value(("p_A_0", "Pa", 101325.0, [0.0, 1e9], 1e6, "Initial pressure of line A (absolute)"), Parameter, |m| m.start.p_a_0, |m, v| m.start.p_a_0 = v),
                value(("p_B_0", "Pa", 101325.0, [0.0, 1e9], 1e6, "Initial pressure of line B (absolute)"), Parameter, |m| m.start.p_b_0, |m, v| m.start.p_b_0 = v),
                value(("x_0", "m", 0.0, [-1.0, 1.0], 0.01, "Initial encoder reading; must lie inside the stroke"), Parameter, |m| m.start.x_0, |m, v| m.start.x_0 = v),
                value(("v_0", "m/s", 0.0, [-10.0, 10.0], 0.01, "Initial piston velocity"), Parameter, |m| m.start.v_0, |m, v| m.start.v_0 = v),
            ],
            params: vec![(PARAM_VR_BASE, params.collect())],
        }
    }
}
