//! The rotary joint on its test rig as a bench of the diagnosis pipeline: closed-loop
//! recordings of theta (and omega, p_A, p_B when present), multiple shooting over 0.4 s
//! windows, nuisance J and beta, six candidate effects, and mismatch windows attributed to
//! an equation and an operating regime.

pub mod closure;
pub mod effects;
pub mod equations;
pub mod generator;
pub mod model;
pub mod report;
pub mod setup;
pub mod shooting;

use super::evidence::Rule;
use super::joint_bench::{self, Diagnosed, JointBench, ScenarioRequest};
use super::noise::white_noise_sigma_at;
use super::pipeline::{self, predictions, Bench, Effect as _, Outcome, Part, Plan, Signal, Step, Traces, Verdict, MAX_EFFECTS, TRAIN_FRACTION, UNEXPLAINED};
use super::recording_reader::{JointKind, JointRecording, ReadOptions, Reading, RecordingKind, RigRecording, Rotary};
use super::report::PlotUnit;
use super::sampling::CommandHold;
use crate::joints::flow_rotary::FlowRotary;
use crate::joints::rotary_model::RotaryModel;
use crate::table::Table;
use generator::RigTruth;
use std::path::Path;
use crate::least_squares::{Options, Solution, Stop};
use crate::joints::rotary::Supply;
use effects::RotaryEffect;
use crate::joints::flow_rotary::FlowJointParams as Params;
use serde::Serialize;
use shooting::{spool_states, Shooting};
use std::collections::BTreeMap;
use crate::least_squares::{cores, par_map};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

/// Settings of a diagnosis.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Length of one shooting window, in samples.
    pub window: usize,
    /// Fraction of the recording (from its start) used for fitting; the rest is held out.
    pub train_fraction: f64,
    pub rtol: f64,
    pub max_iterations: usize,
    /// How the recorded command is held between samples.
    pub hold: CommandHold,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { window: 400, train_fraction: TRAIN_FRACTION, rtol: 1e-6, max_iterations: 12, hold: CommandHold::ZeroOrder }
    }
}

/// A span of time.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Window {
    pub t_start: f64,
    pub t_end: f64,
}

/// One candidate, as the JSON output lists it: an effect of the final model with its values
/// from the joint fit of all of them (evidence against the model without it), or a candidate
/// alone on the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    pub effect: &'static str,
    pub params: BTreeMap<String, f64>,
    pub ci95: BTreeMap<String, [f64; 2]>,
    pub delta_aic: f64,
    pub delta_bic: f64,
    pub heldout_nrmse_before: BTreeMap<String, f64>,
    pub heldout_nrmse_after: BTreeMap<String, f64>,
    /// Significant on the fitted part, better on held-out data with no signal worse beyond
    /// its noise, and its interval leaves out "no effect".
    pub significant: bool,
    /// In the final model of the search.
    pub in_model: bool,
    /// Where adding it removes the mismatch (in-model effects only).
    pub windows: Vec<Window>,
    /// The nuisance values (`Details::nuisance`'s names) recalibrated together with it.
    #[serde(skip)]
    pub nuisance: Vec<f64>,
    /// What the effect is, in words.
    #[serde(skip)]
    pub description: &'static str,
}

#[derive(Debug, Clone, Serialize)]
pub struct MismatchWindow {
    pub t_start: f64,
    pub t_end: f64,
    pub equation: String,
    pub regime: String,
}

/// The result of `waterjoint diagnose` on a joint's rig recording (the rotary joint's or the
/// linear joint's: the same result, words and report).
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    /// "none", the final model's effect ids joined by "+" (most important first), or "unexplained".
    pub verdict: String,
    /// The effects of the final model, most important first (named or not).
    pub effects: Vec<&'static str>,
    /// Per signal, the held-out chi-square per value left after the final model (noise: 1).
    pub remaining: BTreeMap<String, f64>,
    /// Per signal, the held-out chi-square per value that sensor noise alone stays below
    /// (`pipeline::noise_bounds`): a `remaining` above it is a significant remainder.
    pub remaining_bound: BTreeMap<String, f64>,
    /// When the verdict is "unexplained" (and the set-up is sound): a data-driven term fitted
    /// inside the model that closes the mismatch on held-out data; null otherwise.
    pub closure: Option<closure::Closure>,
    /// What the user should check: set-up errors, a nuisance at the end of its range.
    pub warnings: Vec<String>,
    /// Other sets of effects that explain the recording as well as the verdict's.
    pub alternatives: Vec<String>,
    pub findings: Vec<Finding>,
    /// Where the baseline misses.
    pub mismatch_windows: Vec<MismatchWindow>,
    /// Where the final model still misses, and in which equation.
    pub remaining_windows: Vec<MismatchWindow>,
    pub noise: BTreeMap<String, f64>,
    /// The recording's sampling and the columns it has that were not used.
    #[serde(flatten)]
    pub reading: Reading,
    #[serde(skip)]
    pub details: Details,
}

/// What the report needs beyond the JSON.
#[derive(Debug, Clone, Default)]
pub struct Details {
    /// The nuisance recalibrated by the baseline fit, in the bench's order: name, unit,
    /// value and 95 % half-width.
    pub nuisance: Vec<(&'static str, &'static str, [f64; 2])>,
    pub baseline_chi2_per_sample: f64,
    /// Lag-1 autocorrelation of the standardized residuals, baseline and final model.
    pub whiteness_before: f64,
    pub whiteness_after: Option<f64>,
    pub split_time: f64,
    /// Sparse regression of the residual on physical features, when no candidate explains it.
    pub hint: Option<String>,
    pub summary: String,
    pub traces: Traces,
    /// Equation residuals in units of their noise: mechanics, chamber A, chamber B.
    pub equation_z: Option<[Vec<f64>; 3]>,
    /// The model search, step by step.
    pub steps: Vec<Step>,
    /// The units the recording gives its signals in, for the plots (set by the caller
    /// that read the recording; a signal without one is plotted in SI, pressures in bar).
    pub plot_units: Vec<crate::diagnose::report::PlotUnit>,
    /// The integrator steps of the window simulations of every model fitted and tested: the
    /// diagnosis's work.
    pub simulation_steps: u64,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Supply and tank pressure, constant during a test: the mean of the recorded supply and tank
/// pressures, the preset's where not recorded.
pub fn supply_of(p_s: Option<&[f64]>, p_t: Option<&[f64]>, preset: Supply) -> Supply {
    Supply { p_s: p_s.map_or(preset.p_s, mean), p_t: p_t.map_or(preset.p_t, mean) }
}

/// Shooting windows of `len` samples over rows [from, to); the last absorbs the remainder.
pub fn windows(from: usize, to: usize, len: usize) -> Vec<(usize, usize)> {
    let n = ((to - from) / len).max(1);
    (0..n).map(|i| (from + i * len, if i + 1 == n { to } else { from + (i + 1) * len })).collect()
}

/// Fewest samples a shooting window between two long gaps has: fewer leave a window's initial
/// state barely determined, and such a piece is left out.
const MIN_WINDOW: usize = 50;

/// Shooting windows of `len` samples over rows [from, to) of a recording sampled at `time`,
/// cut at every gap longer than a window (`len` mean steps): no window spans one.
pub fn windows_across_gaps(time: &[f64], from: usize, to: usize, len: usize) -> Vec<(usize, usize)> {
    let longest = len as f64 * (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64;
    let cuts: Vec<usize> = (from + 1..to).filter(|&k| time[k] - time[k - 1] > longest).collect();
    if cuts.is_empty() {
        return windows(from, to, len);
    }
    let mut out = vec![];
    let mut start = from;
    for end in cuts.into_iter().chain([to]) {
        if end - start >= MIN_WINDOW {
            out.extend(windows(start, end, len));
        }
        start = end;
    }
    // Pieces all too short: one window per part, as without the gaps.
    if out.is_empty() {
        return windows(from, to, len);
    }
    out
}

/// The valve's natural frequency (rad/s) times the sample step above which it moves
/// appreciably within one sample (a quarter of a command step for the flow servovalve's
/// damping): only then does it matter whether the command changed between samples.
const VALVE_MOVES_WITHIN_A_SAMPLE: f64 = 1.0;

/// The share of the zero-order hold's baseline chi-square below which the first-order hold's
/// is decisive.
const FIRST_ORDER_BY: f64 = 0.5;

/// `settings` with the command hold of `rec`, and the baseline's chi-square per value with
/// each hold where it was fitted. A log slower than the loop is suspected where the command
/// changes at most samples (it is not held between steps of a test) and the valve moves within
/// one sample: the baseline is then fitted on the training part with the zero-order and the
/// first-order hold, and the first-order hold is kept where it leaves less than half the
/// zero-order hold's chi-square.
pub fn with_command_hold<J: RigJoint>(rec: &JointRecording<J>, base: &J::Params, preset_supply: Supply, settings: &Settings) -> (Settings, Option<[f64; 2]>) {
    let omega_n = 2.0 * std::f64::consts::PI * J::spool_dynamics(base)[0];
    let changing = rec.u.windows(2).filter(|w| w[1] != w[0]).count() as f64 / (rec.len() - 1) as f64;
    if omega_n * rec.dt() <= VALVE_MOVES_WITHIN_A_SAMPLE || changing <= 0.5 {
        return (settings.clone(), None);
    }
    let fitted = [CommandHold::ZeroOrder, CommandHold::FirstOrder].map(|hold| {
        let with = Settings { hold, ..settings.clone() };
        let rig = JointRig::new(rec, base, preset_supply, &with);
        let model = Shooting::new(&rig, &[], Part::Train);
        let plan = rig.plan();
        let fit = crate::least_squares::minimise(&model, J::nuisance(base), model.guess_locals(), true, &plan.lm);
        fit.map_or(f64::INFINITY, |f| f.chi2 / f.n_residuals() as f64)
    });
    // Only a decisive fit changes the hold: with an effect the baseline misses by far more
    // than either hold does, and its chi-square cannot tell them apart.
    let hold = if fitted[1] < FIRST_ORDER_BY * fitted[0] { CommandHold::FirstOrder } else { CommandHold::ZeroOrder };
    (Settings { hold, ..settings.clone() }, Some(fitted))
}

/// The baseline's chi-square per value on the training part of `rec` against `base` (the
/// nuisance recalibrated from nominal): how well the model, as it is, fits a recording.
pub fn baseline_fit<J: RigJoint>(rec: &JointRecording<J>, base: &J::Params, supply: Supply, settings: &Settings) -> f64 {
    let rig = JointRig::new(rec, base, supply, settings);
    let model = Shooting::new(&rig, &[], Part::Train);
    let fit = crate::least_squares::minimise(&model, J::nuisance(base), model.guess_locals(), true, &rig.plan().lm);
    fit.map_or(f64::INFINITY, |f| f.chi2 / f.n_residuals() as f64)
}

/// A nuisance parameter of a joint's rig bench: recalibrated in every fit, within a band.
pub struct Nuisance {
    pub name: &'static str,
    pub unit: &'static str,
    /// Relative band of its recalibration around the preset's value.
    pub band: f64,
    /// The scale below which its finite-difference step does not shrink.
    pub scale: f64,
}

/// What a joint's rig bench has of its own: the joint's physics, its parameters and candidate
/// effects. The bench (`JointRig`), its windows and their multiple shooting
/// (`shooting::Shooting`) are written once over it.
pub trait RigJoint: JointKind + Clone + Sync + 'static {
    type Params: Clone + PartialEq + Send + Sync;
    type Effect: pipeline::Effect<Params = Self::Params>;
    /// What a window is simulated with: the parameters and what the bench adds to them.
    type Model: Send + Sync;
    /// What a model may carry beyond effects, its coefficients the last globals (the rotary
    /// rig's closure term; the linear rig has none yet).
    type Closure: Clone + Default + Send + Sync;
    const NUISANCE: &'static [Nuisance];

    fn nuisance(p: &Self::Params) -> Vec<f64>;
    fn set_nuisance(p: &mut Self::Params, values: &[f64]);
    /// The spool's dynamics: natural frequency [Hz], damping ratio and null bias of the command.
    fn spool_dynamics(p: &Self::Params) -> [f64; 3];
    /// Index into the state vector of a measured signal.
    fn state_index(signal: &str) -> usize;
    /// Finite-difference steps of the closure's coefficients.
    fn closure_steps(closure: &Self::Closure) -> Vec<f64>;
    /// The model of `params` with `closure`, its coefficients the last of the globals `g`.
    fn model(params: Self::Params, closure: &Self::Closure, g: &[f64]) -> Self::Model;
    fn params(model: &Self::Model) -> &Self::Params;
    /// The closure a model carries, in words (None: none).
    fn closure_name(closure: &Self::Closure) -> Option<String>;
    /// Simulates samples [a, b) of `rig`'s recording from the window state `local` (position,
    /// velocity, p_A, p_B), the recorded command held between samples, handing each sample's
    /// index and a reader of its measured signals (by state index) to `visit`, and stops
    /// once the integrator has taken more than `budget` steps (accepted and rejected).
    fn simulate(
        rig: &JointRig<'_, Self>,
        model: &Self::Model,
        spool: &[[f64; 2]],
        window: (usize, usize),
        local: &[f64],
        budget: u64,
        visit: &mut dyn FnMut(usize, &dyn Fn(usize) -> f64),
    ) -> WindowSimulation;

    /// The momentum equation's name in the mismatch windows (the torque or force balance).
    const MECHANICS: &'static str;
    /// The motion in words: in the positive direction, in the negative one, at rest.
    const MOTION: [&'static str; 3];
    /// The position sensor in words, and what to check of its direction.
    const POSITION_SENSOR: [&'static str; 2];
    /// The model's rates of the velocity, p_A and p_B at a measured state (position,
    /// velocity, p_A, p_B) with the command `u`, the external `load` and the spool's state
    /// (the equation residuals' right-hand sides).
    fn rates(p: &Self::Params, supply: Supply, u: f64, load: f64, spool: [f64; 2], measured: [f64; 4]) -> [f64; 3];
    /// The moving part's inertia: the momentum residual is inertia times the acceleration missed.
    fn inertia(p: &Self::Params) -> f64;
    fn vapour_pressure(p: &Self::Params) -> f64;
    /// Continuity of chambers A and B as residuals [m3/s] from measured pressures and their
    /// rates at `position`, against the model's rates.
    fn continuity_residuals(p: &Self::Params, position: f64, pressures: [f64; 2], measured_rates: [f64; 2], model_rates: [f64; 2]) -> [f64; 2];
    /// Regime words of the joint's own over samples `span` (a head, the supply node).
    fn regime_words(p: &Self::Params, eq: &equations::EquationResiduals, span: std::ops::Range<usize>) -> Vec<&'static str>;
    /// The ways the position sensor may be wired otherwise than the model reads it.
    fn position_wirings(p: &Self::Params) -> Vec<setup::Wiring<Self>>;
    /// Set-up warnings of the joint's own before the search (the rig of another preset).
    fn preset_warnings(rig: &JointRig<'_, Self>) -> Vec<String>;
    /// A data-driven term closing what the final model leaves, when the verdict is
    /// "unexplained" on a sound set-up (None: none found, or the joint has none yet).
    fn close(rig: &JointRig<'_, Self>, final_model: &pipeline::Fitted<Self::Effect>) -> Option<closure::Closure>;
    /// A sparse regression of the equation residuals on physical features, as a hint.
    fn hint(eq: &equations::EquationResiduals, sigmas: &[f64; 3], p: &Self::Params) -> Option<String>;
}

/// A window's simulation: the integrator's steps (accepted and rejected), and why it stopped
/// short of the window's end, if it did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WindowSimulation {
    pub steps: u64,
    pub stopped: Option<Stopped>,
}

/// Why a window's simulation stopped short of its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopped {
    /// The joint could not start from the window's state, or the integrator failed.
    Failed,
    /// The integrator took more steps than the window's budget.
    OverBudget,
}

/// A window's simulation may take this many times the integrator steps (accepted and
/// rejected) that the baseline takes on it at the nominal nuisance from the window states
/// guessed from the data, and at least `BUDGET_FLOOR` a sample. A model that needs far more
/// (stiff windows of a model far from the recording, e.g. the wrong preset) is judged as not
/// fitting there instead of running the integrator for minutes: a model that fits needs about
/// the baseline's work.
pub const BUDGET_MULTIPLE: u64 = 20;
pub const BUDGET_FLOOR: u64 = 10;

/// A joint's rig with its recording: the bench of the rotary (`Rig`) and the linear joint.
pub struct JointRig<'a, J: RigJoint> {
    pub rec: &'a JointRecording<J>,
    pub base: J::Params,
    pub supply: Supply,
    pub settings: Settings,
    pub(crate) signals: Vec<Signal>,
    /// State index of each signal.
    pub(crate) states: Vec<usize>,
    pub(crate) split: usize,
    /// Shooting windows of the fitted and of the held-out part.
    parts: [Vec<(usize, usize)>; 2],
    /// Spool trajectory of the base parameters, shared by every parameter set with the same valve dynamics.
    base_spool: OnceLock<Arc<Vec<[f64; 2]>>>,
    /// Most effects the model search puts into one model (0 on a set-up error).
    max_effects: usize,
    /// Each window's step budget, on the fitted and on the held-out part.
    budgets: [OnceLock<Vec<u64>>; 2],
    /// The models that exceeded a window's budget, with how many window simulations did.
    over_budget: Mutex<BTreeMap<String, usize>>,
    /// The integrator steps of every window simulation of the models fitted and tested.
    steps: AtomicU64,
    /// The baseline's chi-square per value with the zero-order and the first-order hold, where
    /// the hold was fitted (`with_command_hold`).
    pub hold_fit: Option<[f64; 2]>,
}

/// The rotary joint's rig.
pub type Rig<'a> = JointRig<'a, Rotary>;

/// How a rig bench (rotary or linear) fits its multiple-shooting models.
pub fn shooting_plan(max_iterations: usize, max_effects: usize) -> Plan {
    // A chi-square change of 0.02 is ~0.1 sigma of a parameter; a model that misses by far
    // more than the noise stops once a step gains less than 0.2 % of its excess (its
    // comparisons with the other models are decided by far more).
    let lm = Options { max_iterations, lambda: 1e-3, lambda_down: 0.2, lambda_min: 1e-9, tries: 8, stop: Stop::Excess { absolute: 0.02, of_excess: 2e-3 } };
    // The windows run on all cores, so the candidates one after the other.
    Plan { lm, screening_iterations: 3, refined: 3, threads: 1, candidates_from_baseline: true, max_effects }
}

impl<'a, J: RigJoint> JointRig<'a, J> {
    /// Stages 1 and 2: a recording read and checked (`JointRecording`'s readers), its noise.
    pub fn new(rec: &'a JointRecording<J>, base: &J::Params, preset_supply: Supply, settings: &Settings) -> JointRig<'a, J> {
        let c = J::COLUMNS;
        let uniform = rec.reading.sampling.uniform;
        let measure = |name, values: &[f64]| Signal { name, values: values.to_vec(), sigma: white_noise_sigma_at(&rec.time, values, uniform) };
        let mut signals = vec![measure(c.position, &rec.position)];
        for (name, values) in [(c.velocity, &rec.velocity), ("p_A", &rec.p_a), ("p_B", &rec.p_b)] {
            if let Some(v) = values {
                signals.push(measure(name, v));
            }
        }
        let n = rec.len();
        let split = ((n as f64) * settings.train_fraction) as usize;
        JointRig {
            rec,
            base: base.clone(),
            supply: supply_of(rec.p_s.as_deref(), rec.p_t.as_deref(), preset_supply),
            settings: settings.clone(),
            states: signals.iter().map(|s| J::state_index(s.name)).collect(),
            signals,
            split,
            parts: [windows_across_gaps(&rec.time, 0, split, settings.window), windows_across_gaps(&rec.time, split, n, settings.window)],
            base_spool: OnceLock::new(),
            max_effects: MAX_EFFECTS,
            budgets: [OnceLock::new(), OnceLock::new()],
            over_budget: Mutex::new(BTreeMap::new()),
            steps: AtomicU64::new(0),
            hold_fit: None,
        }
    }

    /// What reading the recording found, with the command hold the bench simulates.
    pub(crate) fn reading(&self) -> Reading {
        let mut reading = self.rec.reading.clone();
        reading.sampling.command_hold = self.settings.hold;
        reading.sampling.command_hold_fit = self.hold_fit;
        reading
    }

    /// The step budget of each window of `part` (`BUDGET_MULTIPLE`).
    pub(crate) fn budgets(&self, part: Part) -> &[u64] {
        self.budgets[(part == Part::Heldout) as usize].get_or_init(|| {
            let baseline = Shooting::new(self, &[], part);
            let (model, spool) = baseline.model_of(&J::nuisance(&self.base));
            let locals = baseline.guess_locals();
            let windows = self.windows(part);
            par_map(windows.len(), cores(), |w| {
                let (a, b) = windows[w];
                let steps = J::simulate(self, &model, &spool, (a, b), &locals[w], u64::MAX, &mut |_, _| {}).steps;
                (BUDGET_MULTIPLE * steps).max(BUDGET_FLOOR * (b - a) as u64)
            })
        })
    }

    /// Counts the integrator steps of a window simulation of a model fitted or tested.
    pub(crate) fn note_steps(&self, steps: u64) {
        self.steps.fetch_add(steps, Ordering::Relaxed);
    }

    /// The integrator steps of the window simulations so far (`note_steps`).
    pub fn simulation_steps(&self) -> u64 {
        self.steps.load(Ordering::Relaxed)
    }

    /// Notes that a window simulation of the model `name` exceeded its budget.
    pub(crate) fn note_over_budget(&self, name: String) {
        *self.over_budget.lock().expect("no panic holding it").entry(name).or_default() += 1;
    }

    /// A warning for each model that exceeded a window's step budget, and so was judged as not
    /// fitting there.
    pub(crate) fn budget_warnings(&self) -> Vec<String> {
        let over = self.over_budget.lock().expect("no panic holding it");
        over.iter()
            .map(|(model, n)| {
                format!(
                    "the {model} exceeded its integrator step budget in {n} window simulations ({BUDGET_MULTIPLE} times the baseline's steps on the window, at least {BUDGET_FLOOR} a sample) and was judged as not fitting there: it is far from this recording (is this the right preset?)"
                )
            })
            .collect()
    }

    /// Spool trajectory for `params`, from the cache when the valve dynamics are the base's.
    pub fn spool(&self, params: &J::Params) -> Arc<Vec<[f64; 2]>> {
        let dynamics = J::spool_dynamics(params);
        if dynamics == J::spool_dynamics(&self.base) {
            self.base_spool.get_or_init(|| Arc::new(spool_states(&self.rec.time, &self.rec.u, self.settings.hold, dynamics, self.settings.rtol))).clone()
        } else {
            Arc::new(spool_states(&self.rec.time, &self.rec.u, self.settings.hold, dynamics, self.settings.rtol))
        }
    }

    pub(crate) fn windows(&self, part: Part) -> &[(usize, usize)] {
        &self.parts[(part == Part::Heldout) as usize]
    }

    /// A warning for each nuisance that the fit pushed to the end of its range: the
    /// recalibration then stands in for something else, often another rig than the preset.
    pub(crate) fn nuisance_warnings(&self, fitted: &[f64]) -> Vec<String> {
        let ranges: Vec<(&str, &str, f64)> = J::NUISANCE.iter().map(|n| (n.name, n.unit, n.band)).collect();
        nuisance_warnings(&ranges, &J::nuisance(&self.base), fitted)
    }

    /// The nuisance parameters' names and units, in the bench's order.
    pub(crate) fn nuisance_units() -> Vec<(&'static str, &'static str)> {
        J::NUISANCE.iter().map(|n| (n.name, n.unit)).collect()
    }
}

impl<J: RigJoint> Bench for JointRig<'_, J> {
    type Effect = J::Effect;
    type Model<'b>
        = Shooting<'b, J>
    where
        Self: 'b;
    /// The candidate that lowers the held-out chi-square most, by at least 25 besides the
    /// shared thresholds.
    /// An effect is named only when the model with it leaves about nothing but noise: its
    /// chi-square per value below 1.5 on the fitted part and 2 on the held-out part (a right
    /// single effect leaves 0.96-1.01 on generated recordings; a second effect, physics outside
    /// the library or another rig than the preset leave 25 to 1e6). Chi-squares are in units
    /// of the measured noise, and a right model leaves 0.92-1.03 per value on generated linear
    /// recordings too.
    /// Besides, every signal's held-out remainder must lie within 3 standard deviations of its
    /// noise-only distribution (`pipeline::noise_bounds`): about 1.09 per value at 4000 held-out
    /// samples, where the fixed bound of 2 let a remainder many deviations above noise count as
    /// explained. Right models of both joints left at most 2.5 deviations on the evaluation's
    /// generated recordings; a pressure-loaded seal friction of 2 sigma RMS in p_A left 3.5.
    const RULE: Rule = Rule { min_heldout_drop: 25.0, explained: Some([1.5, 2.0]), remainder_z: Some(REMAINDER_Z), ..Rule::DEFAULT };

    fn plan(&self) -> Plan {
        shooting_plan(self.settings.max_iterations, self.max_effects)
    }

    fn signals(&self) -> &[Signal] {
        &self.signals
    }

    fn time(&self) -> &[f64] {
        &self.rec.time
    }

    fn split(&self) -> usize {
        self.split
    }

    fn nuisance_names(&self) -> Vec<&'static str> {
        J::NUISANCE.iter().map(|n| n.name).collect()
    }

    fn model(&self, effects: &[J::Effect], part: Part) -> Shooting<'_, J> {
        Shooting::new(self, effects, part)
    }

    fn nominal(&self) -> Vec<f64> {
        J::nuisance(&self.base)
    }

    fn base(&self) -> &J::Params {
        &self.base
    }

    fn nuisance_at_bound(&self, nuisance: &[f64]) -> bool {
        !self.nuisance_warnings(nuisance).is_empty()
    }

    fn guess_locals(&self, part: Part) -> Vec<Vec<f64>> {
        self.model(&[], part).guess_locals()
    }

    fn predict(&self, model: &Shooting<'_, J>, solution: &Solution) -> Vec<Vec<f64>> {
        model.predictions(&solution.globals, &solution.locals)
    }

    fn nrmse(&self, residuals: &[Vec<f64>]) -> BTreeMap<String, f64> {
        nrmse(&self.signals, self.windows(Part::Heldout), residuals)
    }

    /// Only where the sampling is uniform: the noise of irregular samples (each against the
    /// line through its neighbours) is biased on a quantised signal, and a right model of a
    /// jittered recording leaves 1.3 per value on the resolver's theta.
    fn noise_is_exact(&self) -> bool {
        self.rec.reading.sampling.uniform
    }
}

/// Standard deviations of its noise-only distribution a signal's held-out remainder may lie
/// above 1 and still count as noise (the rig benches' rule).
pub const REMAINDER_Z: f64 = 3.0;

/// RMSE over the standard deviation of the held-out signal, per signal, from the held-out
/// residuals of shooting `windows` (signals interleaved sample by sample).
pub fn nrmse(signals: &[Signal], windows: &[(usize, usize)], residuals: &[Vec<f64>]) -> BTreeMap<String, f64> {
    let ns = signals.len();
    let mut sq = vec![0.0; ns];
    let mut all: Vec<Vec<f64>> = vec![vec![]; ns];
    for (r, &(a, b)) in residuals.iter().zip(windows) {
        for k in 0..(b - a) {
            for (s, signal) in signals.iter().enumerate() {
                let e = r[k * ns + s] * signal.sigma;
                sq[s] += e * e;
                all[s].push(signal.values[a + k]);
            }
        }
    }
    let count = all[0].len() as f64;
    signals
        .iter()
        .enumerate()
        .map(|(s, signal)| {
            let m = mean(&all[s]);
            let sd = (all[s].iter().map(|x| (x - m).powi(2)).sum::<f64>() / count).sqrt();
            (signal.name.to_string(), (sq[s] / count).sqrt() / sd.max(1e-300))
        })
        .collect()
}

/// Diagnoses a rig recording against `base` (the preset's model, with `preset_supply` where
/// the recording has no supply pressures).
pub fn diagnose(rec: &RigRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    diagnose_joint(rec, base, preset_supply, settings)
}

/// Diagnoses a joint's rig recording against `base`: the set-up checks, the search (none on
/// a set-up warning), then where each mismatch lies, the verdict and the result.
pub fn diagnose_joint<J: RigJoint>(rec: &JointRecording<J>, base: &J::Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    let (settings, hold_fit) = &with_command_hold(rec, base, preset_supply, settings);
    let mut rig = JointRig::new(rec, base, preset_supply, settings);
    rig.hold_fit = *hold_fit;
    let mut setup = setup::check(rec, base, rig.supply, settings);
    if setup.is_empty() {
        setup = J::preset_warnings(&rig);
    }
    // A recording wired otherwise than the model reads it has no missing physics to search
    // for; the candidates table still shows what each effect would absorb.
    if !setup.is_empty() {
        rig.max_effects = 0;
    }
    let outcome = pipeline::run(&rig).expect("the rig's simulations report failure in their residuals");
    rig.conclude(outcome, setup)
}

impl<J: RigJoint> JointRig<'_, J> {
    /// Stages 6 and 7: where the baseline misses, where each effect acts and where the final
    /// model still misses (each with its equation and regime), the verdict and the result.
    fn conclude(&self, outcome: Outcome<J::Effect>, setup_warnings: Vec<String>) -> Diagnosis {
        let nuisance = J::NUISANCE.len();
        let baseline_params = self.model(&[], Part::Train).params_of(&outcome.baseline.train.globals);
        let baseline_pred: Vec<Vec<f64>> = outcome.traces.signals.iter().map(|t| t.baseline.clone()).collect();
        let baseline_z = shooting_z(&self.signals, &baseline_pred);
        let (mismatch_windows, equations) = equations::attributed_windows(self, &baseline_params, &baseline_z);
        let equation_z = equations.as_ref().map(|(eq, s)| {
            [
                eq.mechanics.iter().map(|r| r / s[0]).collect(),
                eq.chamber_a.iter().map(|r| r / s[1]).collect(),
                eq.chamber_b.iter().map(|r| r / s[2]).collect(),
            ]
        });
        let final_model = &outcome.model;
        let final_params = self.model(&final_model.effects, Part::Train).params_of(&final_model.tested.train.globals);
        let remaining_windows = if final_model.effects.is_empty() {
            mismatch_windows.clone()
        } else {
            let final_z = shooting_z(&self.signals, &outcome.traces.signals.iter().map(|t| t.best.clone()).collect::<Vec<_>>());
            equations::attributed_windows(self, &final_params, &final_z).0
        };
        let nuisance_warnings = self.nuisance_warnings(final_model.tested.nuisance(nuisance));
        let verdict = settled_verdict(&outcome, &setup_warnings, &nuisance_warnings, &mismatch_windows);
        let hint = if verdict == Verdict::Unexplained { equations.as_ref().and_then(|(eq, s)| J::hint(eq, s, &final_params)) } else { None };
        let closure = (verdict == Verdict::Unexplained && setup_warnings.is_empty()).then(|| J::close(self, final_model)).flatten();
        let concluded = Concluded {
            verdict,
            warnings: [setup_warnings, nuisance_warnings, self.budget_warnings()].concat(),
            mismatch_windows,
            remaining_windows,
            closure,
            hint,
            equation_z,
            nuisance_units: Self::nuisance_units(),
            simulation_steps: self.simulation_steps(),
            reading: self.reading(),
        };
        joint_diagnosis(self, outcome, concluded)
    }
}

/// Prediction error over noise of each signal, from window-wise predictions.
pub fn shooting_z(signals: &[Signal], predicted: &[Vec<f64>]) -> Vec<Vec<f64>> {
    predicted.iter().zip(signals).map(|(p, s)| p.iter().zip(&s.values).map(|(p, m)| (p - m) / s.sigma).collect()).collect()
}

/// A warning for each nuisance `(name, unit, relative range)` whose `fitted` value is at the
/// end of its recalibration range around `nominal`.
pub fn nuisance_warnings(ranges: &[(&str, &str, f64)], nominal: &[f64], fitted: &[f64]) -> Vec<String> {
    ranges
        .iter()
        .zip(nominal.iter().zip(fitted))
        .filter_map(|(&(name, unit, range), (&nominal, &value))| {
            let (lo, hi) = ((1.0 - range) * nominal, (1.0 + range) * nominal);
            let at_end = (value - lo).abs() <= 1e-6 * nominal || (hi - value).abs() <= 1e-6 * nominal;
            at_end.then(|| format!("{name} = {value:.5e} {unit} is at the end of its recalibration range [{lo:.5e}, {hi:.5e}] {unit}: is this the right preset?"))
        })
        .collect()
}

/// The pipeline's verdict, unless the recording is wired otherwise than the model reads it,
/// fits only with a nuisance at its bound, or "none" where the baseline misses: then
/// "unexplained".
pub fn settled_verdict<E: pipeline::Effect>(outcome: &Outcome<E>, setup_warnings: &[String], nuisance_warnings: &[String], mismatch_windows: &[MismatchWindow]) -> Verdict {
    let verdict = outcome.verdict;
    if !setup_warnings.is_empty() || !nuisance_warnings.is_empty() || (verdict == Verdict::Nothing && !mismatch_windows.is_empty()) {
        Verdict::Unexplained
    } else {
        verdict
    }
}

/// What a joint bench concludes of its own (stages 6 and 7) besides the pipeline's outcome.
pub struct Concluded {
    pub verdict: Verdict,
    pub warnings: Vec<String>,
    pub mismatch_windows: Vec<MismatchWindow>,
    pub remaining_windows: Vec<MismatchWindow>,
    pub closure: Option<closure::Closure>,
    pub hint: Option<String>,
    pub equation_z: Option<[Vec<f64>; 3]>,
    /// The nuisance parameters' names and units, in the bench's order.
    pub nuisance_units: Vec<(&'static str, &'static str)>,
    /// The bench's integrator steps (`JointRig::simulation_steps`).
    pub simulation_steps: u64,
    /// What reading the recording found (its warnings come first).
    pub reading: Reading,
}

/// The findings of a joint bench: the final model's effects (values from their joint fit,
/// evidence against the model without each, where each removes the mismatch), then every
/// other candidate alone on the baseline.
pub fn findings<B: Bench>(bench: &B, outcome: &Outcome<B::Effect>) -> Vec<Finding> {
    let nuisance = bench.nuisance_names().len();
    let final_model = &outcome.model;
    let time = bench.time();
    let still_missed = equations::missed(&shooting_z(bench.signals(), &outcome.traces.signals.iter().map(|t| if final_model.effects.is_empty() { t.baseline.clone() } else { t.best.clone() }).collect::<Vec<_>>()));
    let mut findings: Vec<Finding> = outcome
        .effects
        .iter()
        .zip(&outcome.without)
        .map(|(estimate, without)| {
            let others: Vec<B::Effect> = final_model.effects.iter().copied().filter(|&e| e != estimate.effect).collect();
            let missed_without = equations::missed(&shooting_z(bench.signals(), &predictions(bench, &others, without)));
            let removed: Vec<bool> = missed_without.iter().zip(&still_missed).map(|(&w, &f)| w && !f).collect();
            let windows = equations::flagged_spans(time, &removed).into_iter().map(|(a, b)| Window { t_start: time[a], t_end: time[b - 1] }).collect();
            let evidence = B::RULE.weigh(final_model.tested.chi2(), without.chi2(), estimate.effect.params().len(), 1.0);
            Finding {
                effect: estimate.effect.id(),
                params: estimate.params.clone(),
                ci95: estimate.ci95.clone(),
                delta_aic: evidence.delta_aic,
                delta_bic: evidence.delta_bic,
                heldout_nrmse_before: without.nrmse.clone(),
                heldout_nrmse_after: final_model.tested.nrmse.clone(),
                significant: true,
                in_model: true,
                windows,
                nuisance: final_model.tested.nuisance(nuisance).to_vec(),
                description: estimate.effect.describe(),
            }
        })
        .collect();
    findings.extend(outcome.candidates.iter().filter(|c| !final_model.effects.contains(&c.effect)).map(|c| Finding {
        effect: c.effect.id(),
        params: c.params.clone(),
        ci95: c.ci95.clone(),
        delta_aic: c.evidence.delta_aic,
        delta_bic: c.evidence.delta_bic,
        heldout_nrmse_before: outcome.baseline.nrmse.clone(),
        heldout_nrmse_after: c.tested.nrmse.clone(),
        significant: c.significant,
        in_model: false,
        windows: vec![],
        nuisance: c.tested.nuisance(nuisance).to_vec(),
        description: c.effect.describe(),
    }));
    findings
}

/// A joint bench's result from the pipeline's outcome and what the bench concluded.
pub fn joint_diagnosis<B: Bench>(bench: &B, outcome: Outcome<B::Effect>, c: Concluded) -> Diagnosis {
    let findings = findings(bench, &outcome);
    let verdict_id = match c.verdict {
        Verdict::Unexplained => UNEXPLAINED.to_string(),
        _ => outcome.verdict_id(),
    };
    let baseline = &outcome.baseline;
    let final_model = &outcome.model;
    let covariance = baseline.train.information.covariance();
    let nuisance = c.nuisance_units.iter().enumerate().map(|(i, &(name, unit))| (name, unit, [baseline.train.globals[i], 1.96 * covariance[(i, i)].sqrt()])).collect();
    let mut diagnosis = Diagnosis {
        verdict: verdict_id,
        effects: outcome.effects.iter().map(|e| e.effect.id()).collect(),
        remaining: outcome.remaining(bench.signals()),
        remaining_bound: bench.signals().iter().map(|s| s.name.to_string()).zip(pipeline::noise_bounds(bench, &outcome.model.tested)).collect(),
        closure: c.closure,
        warnings: [c.reading.warnings.clone(), c.warnings].concat(),
        alternatives: if c.verdict == Verdict::Named { outcome.alternatives.clone() } else { vec![] },
        findings,
        mismatch_windows: c.mismatch_windows,
        remaining_windows: c.remaining_windows,
        noise: outcome.noise,
        reading: c.reading,
        details: Details {
            nuisance,
            baseline_chi2_per_sample: baseline.train.chi2 / baseline.train.n_residuals() as f64,
            whiteness_before: baseline.whiteness.pooled_rho(),
            whiteness_after: (!final_model.effects.is_empty()).then(|| final_model.tested.whiteness.pooled_rho()),
            split_time: outcome.split_time,
            hint: c.hint,
            summary: String::new(),
            traces: outcome.traces,
            equation_z: c.equation_z,
            steps: outcome.steps,
            plot_units: vec![],
            simulation_steps: c.simulation_steps,
        },
    };
    diagnosis.details.summary = report::in_words(&diagnosis, B::RULE);
    diagnosis
}

impl JointBench for RotaryModel {
    const RECORDING: Option<RecordingKind> = Some(RecordingKind::Joint);

    fn diagnose_recording(&self, recording: &Path, options: &ReadOptions) -> Result<Diagnosed, String> {
        let rec = RigRecording::read_with(recording, options).map_err(|e| e.to_string())?;
        let mut d = diagnose(&rec, &self.params, self.inputs.supply(), &Settings::default());
        d.details.plot_units = PlotUnit::of_recording(RecordingKind::Joint, recording, options).map_err(|e| e.to_string())?;
        Ok(Diagnosed::Rig(d))
    }

    fn record(&self, preset: &str, nominal: bool, request: &ScenarioRequest) -> Result<(Table, RigTruth), String> {
        // Effects take their typical sizes from the preset's rig, whatever --set changed.
        let (preset_rig, _) = FlowRotary::preset(preset).ok_or_else(|| format!("unknown preset '{preset}'"))?;
        let scenario = joint_bench::scenario(request, RotaryEffect::ALL, |e| e.typical(&preset_rig))?;
        if nominal {
            generator::record_preset(preset, &scenario)
        } else if scenario.setup.contains(&generator::SetupError::OtherRig) {
            Err("--set changes the preset's rig; set-up error other_rig records another rig's: give one of them".into())
        } else {
            let (table, truth) = generator::record_rig(&self.params, &scenario)?;
            Ok((table, RigTruth { preset: Some(preset.to_string()), ..truth }))
        }
    }
}
