//! Physics beyond the library, modelled: when the library's effects leave a mismatch, a sparse
//! data-driven term (a "closure") entering one named equation of the model — the torque
//! balance, a chamber's continuity, the valve's metered flow, or a sensor — selected on the
//! final model's equation residuals and prediction errors, then fitted inside the model by
//! the same multiple shooting with the nuisance and the retained effects, with intervals,
//! and validated on the held-out part.

use super::effects::RotaryEffect;
use super::equations;
use super::model;
use super::shooting::Shooting;
use crate::diagnose::recording_reader::Rotary;
use super::Rig;
use crate::diagnose::evidence::{interval, Whiteness};
use crate::diagnose::pipeline::{self, chi2_per_signal, Bench, Fitted, Part};
use crate::diagnose::recording_reader::RigRecording;
use crate::joints::flow_rotary::FlowRotary;
use crate::joints::Assembly;
use crate::least_squares::{minimise, Options, Solution};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Delays of the command a term may read, in seconds (dead time of the valve or its drive).
const DELAYS: [f64; 2] = [0.005, 0.02];

/// What a term reads besides the state: the sample time and the command's change over the
/// delays, u(t - tau) - u(t).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Held {
    pub t: f64,
    pub du: [f64; 2],
}

/// The context of sample `k` of a recording.
pub fn held_at(rec: &RigRecording, k: usize) -> Held {
    held_after(rec.time[k], &rec.u[..=k], rec.dt())
}

/// The context at time `t` of the last of `commands`, sampled every `dt`.
pub fn held_after(t: f64, commands: &[f64], dt: f64) -> Held {
    let k = commands.len() - 1;
    Held { t, du: DELAYS.map(|d| commands[k.saturating_sub((d / dt).round() as usize)] - commands[k]) }
}

/// The equation a closure term enters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Equation {
    /// A torque on the vane [N.m].
    Torque,
    /// A flow into chamber A or B [m3/s].
    ChamberA,
    ChamberB,
    /// The valve's metered flow: into A and out of B [m3/s].
    Valve,
    /// A sensor's reading beyond the state of this index (measured = model + term).
    Sensor(usize),
}

impl Equation {
    pub(super) fn name(self) -> String {
        match self {
            Equation::Torque => "torque balance".into(),
            Equation::ChamberA => "chamber A continuity".into(),
            Equation::ChamberB => "chamber B continuity".into(),
            Equation::Valve => "valve metered flow".into(),
            Equation::Sensor(i) => format!("{} sensor", signal_name(i)),
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Equation::Torque => "N.m",
            Equation::ChamberA | Equation::ChamberB | Equation::Valve => "m3/s",
            Equation::Sensor(i) if i == FlowRotary::THETA => "rad",
            Equation::Sensor(_) => "Pa",
        }
    }

    /// The features that are physically meaningful in this equation.
    fn features(self) -> &'static [Feature] {
        use Feature::*;
        match self {
            Equation::Torque => &[
                One, Omega, TanhOmega, OmegaPlus, OmegaMinus, DeltaP, AbsDeltaPTanh, OmegaAbsDeltaP, Theta, SinTheta, CosTheta, Sin2Theta,
                Cos2Theta, SinThetaTanh, CosThetaTanh, Time,
            ],
            Equation::ChamberA => &[One, PA, DeltaP, Omega, Opening, MeterPA, MeterAT, DelayShort, DelayLong, Time],
            Equation::ChamberB => &[One, PB, DeltaP, Omega, Opening, MeterBT, MeterPB, DelayShort, DelayLong, Time],
            Equation::Valve => &[One, Opening, SignOpening, MeterPA, MeterAT, DelayShort, DelayLong],
            Equation::Sensor(i) if i == FlowRotary::THETA => &[One, Theta, SinTheta, CosTheta, Time],
            Equation::Sensor(i) if i == FlowRotary::P_A => &[One, PA, Time],
            Equation::Sensor(_) => &[One, PB, Time],
        }
    }
}

fn signal_name(index: usize) -> &'static str {
    <FlowRotary as Assembly<{ FlowRotary::N }>>::STATE_NAMES[index]
}

/// A physically meaningful function of the state and the held context.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Feature {
    One,
    Omega,
    TanhOmega,
    OmegaPlus,
    OmegaMinus,
    PA,
    PB,
    DeltaP,
    AbsDeltaPTanh,
    OmegaAbsDeltaP,
    Opening,
    SignOpening,
    /// Opening times the square root of the pressure drop across a metering edge.
    MeterPA,
    MeterAT,
    MeterPB,
    MeterBT,
    Theta,
    SinTheta,
    CosTheta,
    Sin2Theta,
    Cos2Theta,
    SinThetaTanh,
    CosThetaTanh,
    Time,
    DelayShort,
    DelayLong,
}

/// Pressure drop below which an edge's square-root law turns linear (keeps the term smooth).
const EDGE_TRANSITION: f64 = 1e5;
/// Opening below which the sign of the opening turns linear.
const SIGN_TRANSITION: f64 = 0.01;

fn root(dp: f64) -> f64 {
    dp / (dp.abs() + EDGE_TRANSITION).sqrt()
}

impl Feature {
    pub fn name(self) -> &'static str {
        match self {
            Feature::One => "1",
            Feature::Omega => "omega",
            Feature::TanhOmega => "tanh(omega/omega_reg)",
            Feature::OmegaPlus => "max(omega, 0)",
            Feature::OmegaMinus => "min(omega, 0)",
            Feature::PA => "p_A",
            Feature::PB => "p_B",
            Feature::DeltaP => "p_A - p_B",
            Feature::AbsDeltaPTanh => "|p_A - p_B|*tanh(omega/omega_reg)",
            Feature::OmegaAbsDeltaP => "omega*|p_A - p_B|",
            Feature::Opening => "x",
            Feature::SignOpening => "sign(x)",
            Feature::MeterPA => "max(x, 0)*sqrt(p_S - p_A)",
            Feature::MeterAT => "min(x, 0)*sqrt(p_A - p_T)",
            Feature::MeterPB => "min(x, 0)*sqrt(p_S - p_B)",
            Feature::MeterBT => "max(x, 0)*sqrt(p_B - p_T)",
            Feature::Theta => "theta",
            Feature::SinTheta => "sin(theta)",
            Feature::CosTheta => "cos(theta)",
            Feature::Sin2Theta => "sin(2 theta)",
            Feature::Cos2Theta => "cos(2 theta)",
            Feature::SinThetaTanh => "sin(theta)*tanh(omega/omega_reg)",
            Feature::CosThetaTanh => "cos(theta)*tanh(omega/omega_reg)",
            Feature::Time => "t",
            Feature::DelayShort => "u(t - 5 ms) - u(t)",
            Feature::DelayLong => "u(t - 20 ms) - u(t)",
        }
    }

    pub fn value(self, y: &[f64; FlowRotary::N], held: &Held, env: &Env) -> f64 {
        use FlowRotary as S;
        let (p_a, p_b, theta, omega) = (y[S::P_A], y[S::P_B], y[S::THETA], y[S::OMEGA]);
        let x = y[S::X_V].clamp(-1.0, 1.0);
        let tanh = (omega / env.omega_reg).tanh();
        match self {
            Feature::One => 1.0,
            Feature::Omega => omega,
            Feature::TanhOmega => tanh,
            Feature::OmegaPlus => omega.max(0.0),
            Feature::OmegaMinus => omega.min(0.0),
            Feature::PA => p_a,
            Feature::PB => p_b,
            Feature::DeltaP => p_a - p_b,
            Feature::AbsDeltaPTanh => (p_a - p_b).abs() * tanh,
            Feature::OmegaAbsDeltaP => omega * (p_a - p_b).abs(),
            Feature::Opening => x,
            Feature::SignOpening => (x / SIGN_TRANSITION).tanh(),
            Feature::MeterPA => x.max(0.0) * root(env.p_s - p_a),
            Feature::MeterAT => x.min(0.0) * root(p_a - env.p_t),
            Feature::MeterPB => x.min(0.0) * root(env.p_s - p_b),
            Feature::MeterBT => x.max(0.0) * root(p_b - env.p_t),
            Feature::Theta => theta,
            Feature::SinTheta => theta.sin(),
            Feature::CosTheta => theta.cos(),
            Feature::Sin2Theta => (2.0 * theta).sin(),
            Feature::Cos2Theta => (2.0 * theta).cos(),
            Feature::SinThetaTanh => theta.sin() * tanh,
            Feature::CosThetaTanh => theta.cos() * tanh,
            Feature::Time => held.t,
            Feature::DelayShort => held.du[0],
            Feature::DelayLong => held.du[1],
        }
    }

    fn from_name(name: &str) -> Option<Feature> {
        ALL_FEATURES.iter().copied().find(|f| f.name() == name)
    }
}

const ALL_FEATURES: [Feature; 26] = {
    use Feature::*;
    [
        One, Omega, TanhOmega, OmegaPlus, OmegaMinus, PA, PB, DeltaP, AbsDeltaPTanh, OmegaAbsDeltaP, Opening, SignOpening, MeterPA, MeterAT, MeterPB,
        MeterBT, Theta, SinTheta, CosTheta, Sin2Theta, Cos2Theta, SinThetaTanh, CosThetaTanh, Time, DelayShort, DelayLong,
    ]
};

/// Constants the features read: the friction's regularising speed and the supply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Env {
    pub omega_reg: f64,
    pub p_s: f64,
    pub p_t: f64,
}

/// A closure term: sum of coefs[i] * features[i] / scales[i] in the equation's unit. The
/// scales (each feature's RMS on the recording) make every coefficient the term's size.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Term {
    pub equation: Equation,
    pub features: Vec<Feature>,
    pub scales: Vec<f64>,
    pub coefs: Vec<f64>,
    pub env: Env,
    /// Finite-difference step of a coefficient.
    pub step: f64,
}

impl Term {
    pub fn value(&self, y: &[f64; FlowRotary::N], held: &Held) -> f64 {
        self.features.iter().zip(&self.scales).zip(&self.coefs).map(|((f, s), c)| c * f.value(y, held, &self.env) / s).sum()
    }
}

/// One term of a closure as the JSON gives it: the coefficient of the feature in physical
/// units (equation unit per feature unit) and its 95 % interval.
#[derive(Debug, Clone, Serialize)]
pub struct ClosureTerm {
    pub feature: &'static str,
    pub coef: f64,
    pub ci95: [f64; 2],
}

/// The closure of a mismatch that the library leaves, fitted and validated.
#[derive(Debug, Clone, Serialize)]
pub struct Closure {
    pub equation: String,
    pub terms: Vec<ClosureTerm>,
    pub heldout_nrmse_before: BTreeMap<String, f64>,
    pub heldout_nrmse_after: BTreeMap<String, f64>,
    /// Per signal, held-out chi-square per value before and after the closure (noise: 1).
    pub heldout_chi2_before: BTreeMap<String, f64>,
    pub heldout_chi2_after: BTreeMap<String, f64>,
    pub reading: String,
    /// Window-wise predictions of every signal with the closure, for the report's plot.
    #[serde(skip)]
    pub predictions: Vec<Vec<f64>>,
}

/// Least fraction of a residual's square sum a sparse term must explain to be fitted.
const MIN_EXPLAINED: f64 = 0.1;
/// Most features in one term, and the least share of the remaining residual a feature must remove.
const MAX_TERMS: usize = 3;
const MIN_GAIN: f64 = 0.05;
/// Every this many samples enter the regression (neighbouring samples add little).
const ROW_STRIDE: usize = 4;

/// A sparse term proposed on the residuals, before its fit inside the model.
struct Proposal {
    term: Term,
    explained: f64,
}

/// Least squares of `target` on `columns` over `rows`: the coefficients and the fraction of
/// the target's square sum they explain.
fn least_squares(columns: &[&[f64]], target: &[f64], rows: &[usize]) -> Option<(Vec<f64>, f64)> {
    let a = nalgebra::DMatrix::from_fn(rows.len(), columns.len(), |r, c| columns[c][rows[r]]);
    let b = nalgebra::DVector::from_iterator(rows.len(), rows.iter().map(|&k| target[k]));
    let x = a.clone().svd(true, true).solve(&b, 1e-12).ok()?;
    let total = b.norm_squared();
    Some((x.iter().copied().collect(), 1.0 - (a * &x - &b).norm_squared() / total.max(1e-300)))
}

/// Forward selection of a sparse term: the feature that explains most joins, while it
/// removes at least `MIN_GAIN` of what the others leave (not of the whole: a constant part,
/// as a sensor offset, would otherwise hide the rest). Sparser and steadier than thresholding
/// a fit of all features when features are nearly collinear (p_A, p_A - p_B, sqrt edges).
fn forward(columns: &[&[f64]], target: &[f64], rows: &[usize]) -> (Vec<usize>, Vec<f64>, f64) {
    let (mut chosen, mut coefs, mut share) = (vec![], vec![], 0.0);
    while chosen.len() < MAX_TERMS {
        let best = (0..columns.len())
            .filter(|c| !chosen.contains(c))
            .filter_map(|c| {
                let with: Vec<&[f64]> = chosen.iter().chain(std::iter::once(&c)).map(|&i| columns[i]).collect();
                least_squares(&with, target, rows).map(|(x, e)| (c, x, e))
            })
            .max_by(|a, b| a.2.total_cmp(&b.2));
        match best {
            Some((c, x, e)) if e - share >= MIN_GAIN * (1.0 - share) => {
                chosen.push(c);
                coefs = x;
                share = e;
            }
            _ => break,
        }
    }
    (chosen, coefs, share)
}

/// The sparse regression of `target` (finite where it counts) on `equation`'s features of
/// `states` (per sample), scaled to unit RMS.
fn propose(equation: Equation, states: &[[f64; FlowRotary::N]], held: &[Held], env: Env, target: &[f64]) -> Option<Proposal> {
    let rows: Vec<usize> = (0..target.len()).filter(|&k| target[k].is_finite() && states[k].iter().all(|v| v.is_finite())).step_by(ROW_STRIDE).collect();
    if rows.len() < 100 {
        return None;
    }
    let mut columns = vec![];
    for &f in equation.features() {
        let raw: Vec<f64> = (0..target.len()).map(|k| f.value(&states[k], &held[k], &env)).collect();
        let rms = (rows.iter().map(|&k| raw[k] * raw[k]).sum::<f64>() / rows.len() as f64).sqrt();
        if rms > 0.0 && rms.is_finite() {
            columns.push((f, rms, raw.iter().map(|v| v / rms).collect::<Vec<f64>>()));
        }
    }
    let views: Vec<&[f64]> = columns.iter().map(|c| c.2.as_slice()).collect();
    // A sensor's few features all enter: the shooting windows' states absorb part of a sensor
    // error, so its prediction errors show the term only in part (a gain as an offset); the
    // fit inside the model and the pruning of its intervals decide.
    let (chosen, coefs, share) = if matches!(equation, Equation::Sensor(_)) {
        let all: Vec<usize> = (0..views.len()).collect();
        let (x, e) = least_squares(&views, target, &rows)?;
        (all, x, e)
    } else {
        forward(&views, target, &rows)
    };
    if chosen.is_empty() {
        return None;
    }
    let spread = (rows.iter().map(|&k| target[k] * target[k]).sum::<f64>() / rows.len() as f64).sqrt();
    Some(Proposal {
        term: Term {
            equation,
            features: chosen.iter().map(|&c| columns[c].0).collect(),
            scales: chosen.iter().map(|&c| columns[c].1).collect(),
            coefs,
            env,
            step: 1e-3 * spread,
        },
        explained: share,
    })
}

/// A closure term fitted on the training part.
struct Trained {
    term: Term,
    train: Solution,
}

impl Rig<'_> {
    fn closed_model(&self, effects: &[RotaryEffect], part: Part, term: &Term) -> Shooting<'_, Rotary> {
        Shooting { rig: self, effects: effects.to_vec(), part, closure: Some(term.clone()) }
    }
}

/// Fits `term` (its coefficients the last globals) together with the nuisance and `effects`,
/// from `globals` (theirs) and the term's coefficients.
fn train(rig: &Rig, effects: &[RotaryEffect], term: &Term, globals: &[f64], locals: &[Vec<f64>], options: &Options) -> Option<Trained> {
    let start = [globals, &term.coefs].concat();
    let train = minimise(&rig.closed_model(effects, Part::Train, term), start, locals.to_vec(), true, options).ok()?;
    let n = term.coefs.len();
    Some(Trained { term: Term { coefs: train.globals[train.globals.len() - n..].to_vec(), ..term.clone() }, train })
}

/// The held-out test, as the pipeline's: globals frozen, the windows' states fitted.
fn test(rig: &Rig, effects: &[RotaryEffect], trained: &Trained) -> Option<Solution> {
    let model = rig.closed_model(effects, Part::Heldout, &trained.term);
    minimise(&model, trained.train.globals.clone(), rig.guess_locals(Part::Heldout), false, &rig.plan().lm).ok()
}

/// The 95 % intervals of the term's coefficients, as the effects' (`Fitted::estimates`).
fn intervals(rig: &Rig, trained: &Trained) -> Vec<[f64; 2]> {
    let train = &trained.train;
    let (covariance, robust) = (train.information.covariance(), train.information.robust_covariance());
    let inflation = Whiteness::of(&train.residuals, rig.signals.len()).inflation();
    let first = train.globals.len() - trained.term.coefs.len();
    (first..train.globals.len()).map(|g| interval(train.globals[g], covariance[(g, g)], robust[(g, g)], inflation)).collect()
}

/// The candidate terms on the final model's equation residuals and prediction errors, on the
/// training part, best explained first.
fn proposals(rig: &Rig, final_model: &Fitted<RotaryEffect>) -> Vec<Proposal> {
    let rec = rig.rec;
    let params = rig.model(&final_model.effects, Part::Train).params_of(&final_model.tested.train.globals);
    let env = Env { omega_reg: model::scales(&params).omega_reg, p_s: rig.supply.p_s, p_t: rig.supply.p_t };
    let n = rec.len();
    let held: Vec<Held> = (0..n).map(|k| held_at(rec, k)).collect();
    let train = |v: Vec<f64>| -> Vec<f64> { v.into_iter().enumerate().map(|(k, x)| if k < rig.split { x } else { f64::NAN }).collect() };
    let mut out = vec![];

    if let Some((eq, _)) = equations::equation_residuals(rig, &params) {
        let states: Vec<[f64; FlowRotary::N]> = (0..n).map(|k| [eq.x[k], 0.0, eq.p_a[k], eq.p_b[k], eq.position[k], eq.velocity[k]]).collect();
        let valve: Vec<f64> = (0..n).map(|k| 0.5 * (eq.chamber_a[k] - eq.chamber_b[k])).collect();
        for (equation, target) in [(Equation::Torque, eq.mechanics.clone()), (Equation::ChamberA, eq.chamber_a.clone()), (Equation::ChamberB, eq.chamber_b.clone()), (Equation::Valve, valve)] {
            out.extend(propose(equation, &states, &held, env, &train(target)));
        }
    }

    // Sensors: measured = model + term, on the final model's window-wise predictions.
    let predicted = pipeline::predictions(rig, &final_model.effects, &final_model.tested);
    let mut states = vec![[0.0; FlowRotary::N]; n];
    for (s, &index) in rig.states.iter().enumerate() {
        for k in 0..n {
            states[k][index] = predicted[s][k];
        }
    }
    for (s, &index) in rig.states.iter().enumerate() {
        if index == FlowRotary::OMEGA {
            continue;
        }
        let target: Vec<f64> = (0..n).map(|k| rig.signals[s].values[k] - predicted[s][k]).collect();
        out.extend(propose(Equation::Sensor(index), &states, &held, env, &train(target)));
    }
    out.retain(|p| p.explained >= MIN_EXPLAINED);
    out.sort_by(|a, b| b.explained.total_cmp(&a.explained));
    out
}

/// A closure of what the final model leaves: the best of the sparse terms proposed on its
/// residuals, fitted inside the model, pruned to the terms whose interval leaves out 0, and
/// kept only if it lowers the held-out chi-square (by the rig rule's least drop).
pub fn close(rig: &Rig, final_model: &Fitted<RotaryEffect>) -> Option<Closure> {
    let before = &final_model.tested;
    let effects = &final_model.effects;
    let plan = rig.plan();
    let all = proposals(rig, final_model);
    // The shares explained are not comparable between a smoothed equation residual and a
    // prediction error, so the best of each kind is screened inside the model (as the
    // pipeline screens candidates) and the lower chi-square goes on.
    let sensor = |p: &Proposal| matches!(p.term.equation, Equation::Sensor(_));
    let screening = Options { max_iterations: plan.screening_iterations, ..plan.lm };
    let mut tried = all
        .iter()
        .filter(|p| !sensor(p))
        .take(1)
        .chain(all.iter().filter(|p| sensor(p)).take(1))
        .filter_map(|p| train(rig, effects, &p.term, &before.train.globals, &before.train.locals, &screening))
        .min_by(|a, b| a.train.chi2.total_cmp(&b.train.chi2))?;
    let others = |t: &Trained| t.train.globals[..t.train.globals.len() - t.term.coefs.len()].to_vec();
    if tried.train.iterations >= plan.screening_iterations {
        tried = train(rig, effects, &tried.term, &others(&tried), &tried.train.locals, &plan.lm)?;
    }
    // Backward elimination: the term least distinct from 0 goes while its interval contains 0.
    loop {
        let ci = intervals(rig, &tried);
        let distinctness = |i: usize| tried.term.coefs[i].abs() / (0.5 * (ci[i][1] - ci[i][0])).max(1e-300);
        let weakest = (0..ci.len()).min_by(|&a, &b| distinctness(a).total_cmp(&distinctness(b))).expect("a term");
        if distinctness(weakest) > 1.0 {
            break;
        }
        if ci.len() == 1 {
            return None;
        }
        let term = &tried.term;
        let keep: Vec<usize> = (0..ci.len()).filter(|&i| i != weakest).collect();
        let pruned = Term {
            features: keep.iter().map(|&i| term.features[i]).collect(),
            scales: keep.iter().map(|&i| term.scales[i]).collect(),
            coefs: keep.iter().map(|&i| term.coefs[i]).collect(),
            ..term.clone()
        };
        tried = train(rig, effects, &pruned, &others(&tried), &tried.train.locals, &plan.lm)?;
    }
    let heldout = test(rig, effects, &tried)?;
    if heldout.chi2 > before.heldout.chi2 - Rig::RULE.min_heldout_drop {
        return None;
    }
    let ci = intervals(rig, &tried);
    let term = &tried.term;
    // Largest first: a coefficient is its term's RMS size.
    let mut order: Vec<usize> = (0..ci.len()).collect();
    order.sort_by(|&a, &b| term.coefs[b].abs().total_cmp(&term.coefs[a].abs()));
    let terms: Vec<ClosureTerm> = order
        .iter()
        .map(|&i| {
            let s = term.scales[i];
            ClosureTerm { feature: term.features[i].name(), coef: term.coefs[i] / s, ci95: [ci[i][0] / s, ci[i][1] / s] }
        })
        .collect();
    let names = || rig.signals.iter().map(|s| s.name.to_string());
    let ns = rig.signals.len();
    let model = rig.closed_model(&final_model.effects, Part::Train, term);
    let mut predictions = rig.predict(&model, &tried.train);
    let heldout_predictions = rig.predict(&rig.closed_model(&final_model.effects, Part::Heldout, term), &heldout);
    for (o, h) in predictions.iter_mut().zip(heldout_predictions) {
        for (v, hv) in o.iter_mut().zip(h) {
            if hv.is_finite() {
                *v = hv;
            }
        }
    }
    Some(Closure {
        equation: equation_text(term.equation, &terms),
        reading: reading(term.equation, &terms),
        heldout_nrmse_before: before.nrmse.clone(),
        heldout_nrmse_after: rig.nrmse(&heldout.residuals),
        heldout_chi2_before: names().zip(before.per_signal.iter().map(|c| c[1])).collect(),
        heldout_chi2_after: names().zip(chi2_per_signal(&heldout.residuals, ns)).collect(),
        terms,
        predictions,
    })
}

fn sum_text(terms: &[ClosureTerm]) -> String {
    terms.iter().map(|t| format!("{:+.4e}*{}", t.coef, t.feature)).collect::<Vec<_>>().join(" ")
}

/// The closed equation as a hydraulics engineer writes it.
fn equation_text(equation: Equation, terms: &[ClosureTerm]) -> String {
    let sum = sum_text(terms);
    match equation {
        Equation::Torque => format!("J*domega/dt = tau_hyd - tau_friction - tau_gravity + tau_ext + tau_c, tau_c = {sum} [N.m]"),
        Equation::ChamberA => format!("V_A/beta_eff*dp_A/dt = q_A - D*omega - q_leak + q_c, q_c = {sum} [m3/s]"),
        Equation::ChamberB => format!("V_B/beta_eff*dp_B/dt = q_B + D*omega + q_leak + q_c, q_c = {sum} [m3/s]"),
        Equation::Valve => format!("q_A = q_A,valve + q_c, q_B = q_B,valve - q_c, q_c = {sum} [m3/s]"),
        Equation::Sensor(i) => {
            let name = signal_name(i);
            format!("{name},measured = {name} + ({sum}) [{}]", equation.unit())
        }
    }
}

/// What a feature in an equation most plausibly is, for the engineer.
fn meaning(equation: Equation, t: &ClosureTerm) -> String {
    use Feature::*;
    let feature = Feature::from_name(t.feature).expect("a known feature");
    let against = t.coef < 0.0;
    let motion = if against { "against the motion" } else { "with the motion" };
    match (equation, feature) {
        (Equation::Sensor(i), One) => format!("an offset of the {} sensor", signal_name(i)),
        (Equation::Sensor(i), PA | PB | Theta) => format!("a gain error of the {} sensor ({:+.2} %)", signal_name(i), 100.0 * t.coef),
        (Equation::Sensor(i), Time) => format!("a drift of the {} sensor", signal_name(i)),
        (Equation::Sensor(_), SinTheta | CosTheta) => "a once-per-turn error of the resolver (eccentric mounting)".into(),
        (Equation::Torque, AbsDeltaPTanh | OmegaAbsDeltaP) => format!("a torque proportional to |p_A - p_B| {motion}: friction growing with load, the nearest physical reading pressure-loaded seals"),
        (Equation::Torque, Omega) => format!("a torque proportional to the speed {motion}: viscous friction {} than the preset's", if against { "higher" } else { "lower" }),
        (Equation::Torque, OmegaPlus | OmegaMinus) => format!("a torque proportional to the speed in one direction only ({motion}): direction-dependent viscous friction"),
        (Equation::Torque, TanhOmega) => format!("a torque of constant size {motion}: Coulomb friction"),
        (Equation::Torque, SinThetaTanh | CosThetaTanh) => format!("a torque {motion} whose size varies with position: position-dependent friction (seal wear, misalignment)"),
        (Equation::Torque, SinTheta | CosTheta | Sin2Theta | Cos2Theta | Theta) => "a torque varying with position: an unmodelled load (spring, cable, offset mass)".into(),
        (Equation::Torque, One) => "a constant torque: an unmodelled load offset".into(),
        (Equation::Torque, DeltaP) => "a torque proportional to p_A - p_B: a displacement different from the preset's".into(),
        (_, Time) => "a slow drift (temperature, supply)".into(),
        (_, DelayShort | DelayLong) => "flow reacting to the command late: a dead time of the valve or its drive".into(),
        (_, MeterPA | MeterAT | MeterPB | MeterBT) => format!(
            "metered flow {} across one edge: flow-gain asymmetry, or a supply line resistance where the supply edge loses flow",
            if against { "lower" } else { "higher" }
        ),
        (_, Opening | SignOpening) => "flow proportional to the opening: a flow-gain error".into(),
        (_, PA | PB | DeltaP) => "flow proportional to a pressure: a leakage (external or across the vane)".into(),
        (_, One) => "a constant flow: a null bias of the valve or an external leak".into(),
        (_, Omega) => "flow proportional to the speed: a displacement error".into(),
        _ => "no standard reading".into(),
    }
}

/// The closure in words: the largest term first, its coefficient and interval, its reading.
fn reading(equation: Equation, terms: &[ClosureTerm]) -> String {
    let described: Vec<String> = terms
        .iter()
        .map(|t| format!("{} (coefficient {:.4e} [{:.4e}, {:.4e}] for {})", meaning(equation, t), t.coef, t.ci95[0], t.ci95[1], t.feature))
        .collect();
    format!("in the {}: {}", equation.name(), described.join("; "))
}
