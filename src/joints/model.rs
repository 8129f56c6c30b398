//! What every joint's configurable model shares, whatever the joint: its interface as
//! groups of rows (one per variable) laid out in the value references both FMUs use, what
//! follows from the rows alone (lookup by name, `--set`, the range checks, the defaults),
//! and the running joint of an assembly the model builds. A joint adds its rows
//! ([`JointModel::rows`], [`JointModel::OUTPUTS`]), its cross-checks and its assemblies.

use super::{Assembly, Checkpoint, Joint, Motion, Running};
use crate::integrator::{IntegrationError, Stats};
use crate::physics::param::ParamError;
use crate::variables::Variable;

/// An output row: (name, unit, nominal, description, field).
pub type OutputRow<O> = (&'static str, &'static str, f64, &'static str, fn(&O) -> f64);

/// The first Real value reference of each group; Integers and Booleans have their own
/// spaces and their rows give their references themselves.
const INPUT_VR_BASE: u32 = 0;
const OUTPUT_VR_BASE: u32 = 10;
const START_VR_BASE: u32 = 30;
const MOTION_INPUT_VR_BASE: u32 = 50;
/// The first parameter block's; a model with several blocks gives each its own base.
pub const PARAM_VR_BASE: u32 = 100;

/// Upper bound of a pressure state in a saved state: far beyond any rig (an integrator
/// failing on an absurd input gets to about 4e10 Pa before it gives up), below forgeries.
pub const MAX_PRESSURE: f64 = 1e11;

/// A model's rows by group, in modelDescription order; each Real group is numbered from
/// its block's first value reference, in order.
pub struct Rows<M: 'static, O: 'static> {
    pub inputs: Vec<Variable<M, O>>,
    /// The imposed position and velocity of motion coupling (none for a joint without it).
    pub motion_inputs: Vec<Variable<M, O>>,
    /// Integer and Boolean parameters, with their own value references.
    pub switches: Vec<Variable<M, O>>,
    pub start: Vec<Variable<M, O>>,
    /// Parameter blocks: (first value reference, rows).
    pub params: Vec<(u32, Vec<Variable<M, O>>)>,
}

fn numbered<M, O>(base: u32, rows: impl IntoIterator<Item = Variable<M, O>>) -> impl Iterator<Item = Variable<M, O>> {
    rows.into_iter().enumerate().map(move |(k, mut v)| {
        v.vr = base + k as u32;
        v
    })
}

/// A configurable joint, one row per variable.
pub trait JointModel: Sized + 'static {
    type Outputs: 'static;
    /// The outputs, in value-reference order.
    const OUTPUTS: &'static [OutputRow<Self::Outputs>];

    /// Every row but the outputs'.
    fn rows() -> Rows<Self, Self::Outputs>;
    /// Inputs an output depends on directly at communication points.
    fn output_step_deps(name: &str) -> Vec<&'static str>;
    /// Knowns an output depends on at initialisation (inputs, parameters, start values).
    fn output_init_deps(name: &str) -> Vec<&'static str>;

    /// Every variable, in modelDescription order, with its value reference.
    fn variables() -> Vec<Variable<Self, Self::Outputs>> {
        let Rows { inputs, motion_inputs, switches, start, params } = Self::rows();
        let outputs = Self::OUTPUTS.iter().map(|&(name, unit, nominal, description, get)| {
            Variable::output(name, unit, nominal, description, get, Self::output_step_deps(name), Self::output_init_deps(name))
        });
        let mut vars: Vec<_> = numbered(INPUT_VR_BASE, inputs).collect();
        vars.extend(numbered(MOTION_INPUT_VR_BASE, motion_inputs));
        vars.extend(numbered(OUTPUT_VR_BASE, outputs));
        vars.extend(switches);
        vars.extend(numbered(START_VR_BASE, start));
        for (base, block) in params {
            vars.extend(numbered(base, block));
        }
        vars
    }

    /// The variables of these names, in this order (each must exist).
    fn variables_named(names: &[&str]) -> Vec<Variable<Self, Self::Outputs>> {
        let mut all = Self::variables();
        names.iter().map(|name| all.iter().position(|v| v.name == *name).map(|i| all.swap_remove(i)).expect("a variable of the model")).collect()
    }

    /// Sets a variable by name from a number (`--set NAME=VALUE`), range-checked.
    fn set(&mut self, name: &str, value: f64) -> Result<(), ParamError> {
        let variables = Self::variables();
        let v = variables.iter().find(|v| v.name == name).ok_or_else(|| ParamError::Unknown(name.to_string()))?;
        v.set_number(self, value)
    }

    /// Every variable inside its declared range (the part of a model's validation the rows hold).
    fn check_ranges(&self) -> Result<(), ParamError> {
        for v in Self::variables() {
            if let Some(value) = v.number(self) {
                if !v.admits(value) {
                    return Err(v.out_of_range(value));
                }
            }
        }
        Ok(())
    }

    /// This model with every variable at its row's start value: the rows are the defaults' one source.
    fn at_row_starts(mut self) -> Self {
        for v in Self::variables() {
            if let Some(start) = v.start {
                v.set_number(&mut self, start).expect("start values are inside their ranges");
            }
        }
        self
    }

    /// The first output that is not finite, with its value.
    fn first_non_finite(outputs: &Self::Outputs) -> Option<(&'static str, f64)> {
        Self::OUTPUTS.iter().map(|o| (o.0, (o.4)(outputs))).find(|(_, v)| !v.is_finite())
    }
}

/// A supply the joint takes, in the words of a file check (for [`super::JointDescriptor::check_inputs`]).
pub fn check_supply_inputs(p_s: f64, p_t: f64, p_vap: f64) -> Result<(), (&'static str, String)> {
    let show = crate::table::show;
    if p_t < p_vap {
        return Err(("p_T", format!("p_T = {} Pa is below the vapour pressure fluid.p_vap = {} Pa (pressures are absolute, in Pa)", show(p_t), show(p_vap))));
    }
    if p_s <= p_t {
        return Err(("p_S", format!("p_S = {} Pa does not exceed p_T = {} Pa: the supply must be above the tank (pressures are absolute, in Pa)", show(p_s), show(p_t))));
    }
    Ok(())
}

/// Dependency lists joined, for [`JointModel::output_init_deps`].
pub fn concat(parts: &[&[&'static str]]) -> Vec<&'static str> {
    parts.concat()
}

/// Where a failed integration stopped and what most likely made the model unsolvable, as
/// the CLI and the FMU's fmi2Discard give it: the states, the inputs (`inputs`, in words),
/// and the causes found: a state no longer finite, then the joint's own `causes`.
pub fn failure_context(names: &[&str], states: &[f64], inputs: &str, causes: Vec<String>) -> String {
    let show = crate::table::show;
    let listed: Vec<String> = names.iter().zip(states).map(|(n, v)| format!("{n} = {}", show(*v))).collect();
    let mut found = vec![];
    if states.iter().any(|v| !v.is_finite()) {
        found.push("a state is no longer finite: check the parameters".to_string());
    }
    found.extend(causes);
    if found.is_empty() {
        found.push("none found in the states and inputs: try a tighter tolerance, or check the parameters".to_string());
    }
    format!("  states: {}\n  inputs: {inputs}\n  likely cause: {}", listed.join(", "), found.join("; "))
}

/// Motion coupling's imposed position over a step of length `h` keeps both chamber
/// volumes positive (inside the open interval `limits`); `names` and `units` are the motion
/// inputs' (position, velocity).
pub fn check_motion(motion: Option<Motion>, h: f64, (lo, hi): (f64, f64), names: [&str; 2], units: [&str; 2]) -> Result<(), ParamError> {
    let Some(motion) = motion else { return Ok(()) };
    let end = motion.position + h * motion.velocity;
    if motion.position > lo && motion.position < hi && end > lo && end < hi {
        return Ok(());
    }
    let ([position, velocity], [length, speed]) = (names, units);
    Err(ParamError::Invalid(format!(
        "motion coupling: {position} = {} {length} with {velocity} = {} {speed} leaves ({lo}, {hi}) {length} within the step, where a chamber volume would vanish",
        motion.position, motion.velocity
    )))
}

/// Explicit start pressures (name, value) at or above the vapour pressure.
pub fn check_start_pressures(pressures: &[(&str, f64)], p_vap: f64) -> Result<(), ParamError> {
    match pressures.iter().find(|(_, value)| *value < p_vap) {
        Some(&(name, value)) => Err(ParamError::OutOfRange {
            name: name.into(),
            value,
            allowed: format!(">= fluid.p_vap = {p_vap} Pa (explicit_start_pressures is true)"),
        }),
        None => Ok(()),
    }
}

/// The states of a restored state inside their physical ranges: each pressure (by its
/// name's first letter) in [p_vap, MAX_PRESSURE], and the position state `position` (in
/// `unit`) inside the open interval `limits` where both chamber volumes are positive.
pub fn check_physical(names: &[&str], y: &[f64], p_vap: f64, (position, unit): (&str, &str), (lo, hi): (f64, f64)) -> Result<(), String> {
    for (name, &value) in names.iter().zip(y) {
        let is_pressure = name.starts_with('p') || name.starts_with('P');
        if is_pressure && !(value >= p_vap * (1.0 - 1e-12) && value <= MAX_PRESSURE) {
            return Err(format!("state {name} = {value} Pa is outside [{p_vap}, {MAX_PRESSURE:e}] Pa"));
        }
        if *name == position && !(value > lo && value < hi) {
            return Err(format!("state {name} = {value} {unit} is outside ({lo}, {hi}) {unit}, where a chamber volume vanishes"));
        }
    }
    Ok(())
}

/// An assembly that a joint model builds and runs: what it takes of the model, and what
/// a restored state of it must satisfy beyond being finite.
pub trait ModelAssembly<const N: usize>: Assembly<N> {
    type Model: JointModel<Outputs = Self::Outputs>;
    fn params_of(model: &Self::Model) -> Self::Params;
    fn inputs_of(model: &Self::Model) -> Self::Inputs;
    fn initial_of(model: &Self::Model) -> Self::Initial;
    /// The imposed motion the next step starts from: `Some` in motion coupling.
    fn motion_of(model: &Self::Model) -> Option<Motion>;
    /// Whether `model` (its switches) builds this assembly.
    fn built_by(_model: &Self::Model) -> Result<(), String> {
        Ok(())
    }
    /// The states inside their physical ranges.
    fn check_physical(params: &Self::Params, y: &[f64; N]) -> Result<(), String>;

    /// This assembly running `model` from its start at `t0`, holding its inputs.
    fn start(model: &Self::Model, rtol: f64, t0: f64) -> Result<Joint<Self, N>, ParamError>
    where
        Self: Sized,
    {
        let mut joint = Joint::new(Self::params_of(model), Self::inputs_of(model), &Self::initial_of(model), rtol, t0)?;
        joint.hold(model, true);
        Ok(joint)
    }
}

/// The state `name` among `names` = `states`, if the assembly has it.
pub fn state_named(names: &[&str], states: &[f64], name: &str) -> Option<f64> {
    names.iter().position(|n| *n == name).map(|k| states[k])
}

impl<A: ModelAssembly<N>, const N: usize> Running<A::Model, A::Outputs> for Joint<A, N> {
    fn time(&self) -> f64 {
        self.state.t
    }
    fn advance_to(&mut self, t_end: f64) -> Result<(), IntegrationError> {
        Joint::advance_to(self, t_end)
    }
    fn outputs(&self) -> A::Outputs {
        Joint::outputs(self)
    }
    fn state_outputs(&self) -> A::Outputs {
        A::state_outputs(&self.params, &self.inputs, &self.state.y)
    }
    fn hold(&mut self, model: &A::Model, parameters: bool) {
        self.inputs = A::inputs_of(model);
        self.motion = A::motion_of(model);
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
    fn check(&self, model: &A::Model, physical: bool) -> Result<(), String> {
        super::check_tolerance(self.rtol).map_err(|e| e.to_string())?;
        A::built_by(model)?;
        A::validate(&self.params, &self.inputs).map_err(|e| e.to_string())?;
        if self.params != A::params_of(model) || self.inputs != A::inputs_of(model) || self.motion != A::motion_of(model) {
            return Err("the running joint's parameters, inputs or motion differ from the model's".into());
        }
        self.check_integrator_state()?;
        if physical { A::check_physical(&self.params, &self.state.y) } else { Ok(()) }
    }
    fn state_names(&self) -> &'static [&'static str] {
        &A::STATE_NAMES
    }
}
