//! The rotary joint on its test rig as a bench of the diagnosis pipeline: closed-loop
//! recordings of theta (and omega, p_A, p_B when present), multiple shooting over 0.4 s
//! windows, nuisance J and beta, six candidate effects, and mismatch windows attributed to
//! an equation and an operating regime.

pub mod effects;
pub mod equations;
pub mod generator;
pub mod model;
pub mod report;
pub mod shooting;

use super::evidence::Rule;
use super::pipeline::{self, measure, Bench, Effect as _, Outcome, Part, Plan, Signal, Traces, TRAIN_FRACTION, UNEXPLAINED};
use super::recording_reader::RigRecording;
use crate::least_squares::{Options, Solution, Stop};
use crate::joints::flow_rotary::FlowJointParams as Params;
use crate::joints::rotary::Supply;
use effects::Effect;
use serde::Serialize;
use shooting::{spool_states, Shooting};
use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

/// Settings of a diagnosis.
#[derive(Debug, Clone)]
pub struct Settings {
    /// Length of one shooting window, in samples.
    pub window: usize,
    /// Fraction of the recording (from its start) used for fitting; the rest is held out.
    pub train_fraction: f64,
    pub rtol: f64,
    pub max_iterations: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings { window: 400, train_fraction: TRAIN_FRACTION, rtol: 1e-6, max_iterations: 12 }
    }
}

/// One tested candidate, as the JSON output lists it.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    pub effect: &'static str,
    pub params: BTreeMap<String, f64>,
    pub ci95: BTreeMap<String, [f64; 2]>,
    pub delta_aic: f64,
    pub delta_bic: f64,
    pub heldout_nrmse_before: BTreeMap<String, f64>,
    pub heldout_nrmse_after: BTreeMap<String, f64>,
    #[serde(skip)]
    pub significant: bool,
    /// J and beta recalibrated together with this candidate.
    #[serde(skip)]
    pub nuisance: [f64; 2],
}

#[derive(Debug, Clone, Serialize)]
pub struct MismatchWindow {
    pub t_start: f64,
    pub t_end: f64,
    pub equation: String,
    pub regime: String,
}

/// The result of `waterjoint diagnose` on a rig recording.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    pub verdict: String,
    pub findings: Vec<Finding>,
    pub mismatch_windows: Vec<MismatchWindow>,
    pub noise: BTreeMap<String, f64>,
    /// What the user should check: a nuisance recalibrated to the end of its range.
    pub warnings: Vec<String>,
    #[serde(skip)]
    pub details: Details,
}

/// What the report needs beyond the JSON.
#[derive(Debug, Clone, Default)]
pub struct Details {
    /// J and beta recalibrated by the baseline fit: value and 95 % half-width.
    pub nuisance: BTreeMap<String, [f64; 2]>,
    pub baseline_chi2_per_sample: f64,
    /// Lag-1 autocorrelation of the standardized residuals, baseline and best candidate.
    pub whiteness_before: f64,
    pub whiteness_after: Option<f64>,
    pub split_time: f64,
    /// Sparse regression of the residual on physical features, when no candidate explains it.
    pub hint: Option<String>,
    pub summary: String,
    pub traces: Traces,
    /// Equation residuals in units of their noise: mechanics, chamber A, chamber B.
    pub equation_z: Option<[Vec<f64>; 3]>,
}

/// Baseline chi-square per sample above which a mismatch that no candidate explains is reported.
pub const UNEXPLAINED_CHI2: f64 = 1.5;

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Supply and tank pressure: constant during a test, so the mean of the recording.
pub fn recorded_supply(rec: &RigRecording, preset: Supply) -> Supply {
    Supply { p_s: rec.p_s.as_deref().map_or(preset.p_s, mean), p_t: rec.p_t.as_deref().map_or(preset.p_t, mean) }
}

/// Shooting windows of `len` samples over rows [from, to); the last absorbs the remainder.
fn windows(from: usize, to: usize, len: usize) -> Vec<(usize, usize)> {
    let n = ((to - from) / len).max(1);
    (0..n).map(|i| (from + i * len, if i + 1 == n { to } else { from + (i + 1) * len })).collect()
}

/// The rig with its recording.
pub struct Rig<'a> {
    pub rec: &'a RigRecording,
    pub base: Params,
    pub supply: Supply,
    pub settings: Settings,
    signals: Vec<Signal>,
    /// State index of each signal.
    states: Vec<usize>,
    split: usize,
    /// Shooting windows of the fitted and of the held-out part.
    parts: [Vec<(usize, usize)>; 2],
    /// Spool trajectory of the base parameters, shared by every parameter set with the same valve dynamics.
    base_spool: OnceLock<Arc<Vec<[f64; 2]>>>,
}

impl<'a> Rig<'a> {
    /// Stages 1 and 2: a recording read and checked (`RigRecording::read`), its noise.
    pub fn new(rec: &'a RigRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Rig<'a> {
        let mut signals = vec![measure("theta", &rec.theta, 0.0)];
        for (name, values) in [("omega", &rec.omega), ("p_A", &rec.p_a), ("p_B", &rec.p_b)] {
            if let Some(v) = values {
                signals.push(measure(name, v, 0.0));
            }
        }
        let n = rec.len();
        let split = ((n as f64) * settings.train_fraction) as usize;
        Rig {
            rec,
            base: base.clone(),
            supply: recorded_supply(rec, preset_supply),
            settings: settings.clone(),
            states: signals.iter().map(|s| model::state_index(s.name)).collect(),
            signals,
            split,
            parts: [windows(0, split, settings.window), windows(split, n, settings.window)],
            base_spool: OnceLock::new(),
        }
    }

    /// Spool trajectory for `params`, from the cache when the valve dynamics are the base's.
    pub fn spool(&self, params: &Params) -> Arc<Vec<[f64; 2]>> {
        if model::spool_dynamics(params) == model::spool_dynamics(&self.base) {
            self.base_spool.get_or_init(|| Arc::new(spool_states(self.rec, &self.base, self.settings.rtol))).clone()
        } else {
            Arc::new(spool_states(self.rec, params, self.settings.rtol))
        }
    }

    fn windows(&self, part: Part) -> &[(usize, usize)] {
        &self.parts[(part == Part::Heldout) as usize]
    }
}

impl Bench for Rig<'_> {
    type Effect = Effect;
    type Model<'b>
        = Shooting<'b>
    where
        Self: 'b;
    /// The candidate that lowers the held-out chi-square most, by at least 25 besides the
    /// shared thresholds.
    /// An effect is named only when the model with it leaves about nothing but noise: its
    /// chi-square per value below 1.5 on the fitted part and 2 on the held-out part (a right
    /// single effect leaves 0.96-1.01 on generated recordings; a second effect, physics outside
    /// the library or another rig than the preset leave 25 to 1e6).
    const RULE: Rule = Rule { min_heldout_drop: 25.0, explained: Some([1.5, 2.0]), ..Rule::DEFAULT };

    fn plan(&self) -> Plan {
        // A chi-square change of 0.02 is ~0.1 sigma of a parameter.
        let lm = Options { max_iterations: self.settings.max_iterations, lambda: 1e-3, lambda_down: 0.2, lambda_min: 1e-9, tries: 8, stop: Stop::Absolute(0.02) };
        // The windows run on all cores, so the candidates one after the other.
        Plan { lm, screening_iterations: 3, refined: 3, threads: 1, candidates_from_baseline: true }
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

    fn candidates(&self) -> &'static [Effect] {
        &Effect::ALL
    }

    fn nuisance_names(&self) -> &'static [&'static str] {
        model::NUISANCE
    }

    fn model(&self, effect: Option<Effect>, part: Part) -> Shooting<'_> {
        Shooting { rig: self, effect, windows: self.windows(part) }
    }

    /// The baseline from the preset; a candidate's nuisance from the nominal values too, not
    /// from the baseline's: the baseline may have pushed J and beta to their bounds to stand
    /// in for the missing physics.
    fn starts(&self, effect: Option<Effect>) -> Vec<Vec<f64>> {
        let nominal = Shooting::neutral_globals(self, None);
        match effect {
            None => vec![nominal],
            Some(e) => e.starts(&self.base).into_iter().map(|s| [nominal.clone(), s].concat()).collect(),
        }
    }

    fn guess_locals(&self, part: Part) -> Vec<Vec<f64>> {
        self.model(None, part).guess_locals()
    }

    fn predict(&self, model: &Shooting<'_>, solution: &Solution) -> Vec<Vec<f64>> {
        model.predictions(&solution.globals, &solution.locals)
    }

    /// RMSE over the standard deviation of the held-out signal, per signal.
    fn nrmse(&self, residuals: &[Vec<f64>]) -> BTreeMap<String, f64> {
        let ns = self.signals.len();
        let windows = self.windows(Part::Heldout);
        let mut sq = vec![0.0; ns];
        let mut all: Vec<Vec<f64>> = vec![vec![]; ns];
        for (r, &(a, b)) in residuals.iter().zip(windows) {
            for k in 0..(b - a) {
                for (s, signal) in self.signals.iter().enumerate() {
                    let e = r[k * ns + s] * signal.sigma;
                    sq[s] += e * e;
                    all[s].push(signal.values[a + k]);
                }
            }
        }
        let count = all[0].len() as f64;
        self.signals
            .iter()
            .enumerate()
            .map(|(s, signal)| {
                let m = mean(&all[s]);
                let sd = (all[s].iter().map(|x| (x - m).powi(2)).sum::<f64>() / count).sqrt();
                (signal.name.to_string(), (sq[s] / count).sqrt() / sd.max(1e-300))
            })
            .collect()
    }
}

/// Diagnoses a rig recording against `base` (the preset's model, with `preset_supply` where
/// the recording has no supply pressures).
pub fn diagnose(rec: &RigRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    let rig = Rig::new(rec, base, preset_supply, settings);
    let outcome = pipeline::run(&rig).expect("the rig's simulations report failure in their residuals");
    rig.conclude(outcome)
}

impl Rig<'_> {
    /// A warning for each nuisance (J, beta) that the fit pushed to the end of its range: the
    /// recalibration then stands in for something else, often another rig than the preset.
    fn nuisance_warnings(&self, fitted: &[f64]) -> Vec<String> {
        let base = model::nuisance(&self.base);
        let ranges = [("J", "kg.m2", shooting::NUISANCE_J), ("beta", "Pa", shooting::NUISANCE_BETA)];
        ranges
            .iter()
            .zip(base.iter().zip(fitted))
            .filter_map(|(&(name, unit, range), (&nominal, &value))| {
                let (lo, hi) = ((1.0 - range) * nominal, (1.0 + range) * nominal);
                let at_end = (value - lo).abs() <= 1e-6 * nominal || (hi - value).abs() <= 1e-6 * nominal;
                at_end.then(|| {
                    format!("{name} = {value:.5e} {unit} is at the end of its recalibration range [{lo:.5e}, {hi:.5e}] {unit}: is this the right preset?")
                })
            })
            .collect()
    }

    /// Stages 6 and 7: the mismatch windows with their equation and regime, and the result.
    fn conclude(&self, outcome: Outcome<Effect>) -> Diagnosis {
        let nuisance = model::NUISANCE.len();
        let baseline_model = self.model(None, Part::Train);
        let baseline_params = baseline_model.params_of(&outcome.baseline.train.globals);
        let shooting_z: Vec<Vec<f64>> = outcome
            .traces
            .signals
            .iter()
            .zip(&self.signals)
            .map(|(t, s)| t.measured.iter().zip(&t.baseline).map(|(m, p)| (p - m) / s.sigma).collect())
            .collect();
        let (mismatch_windows, equations) = equations::attributed_windows(self, &baseline_params, &shooting_z);
        let equation_z = equations.as_ref().map(|(eq, s)| {
            [
                eq.mechanics.iter().map(|r| r / s[0]).collect(),
                eq.chamber_a.iter().map(|r| r / s[1]).collect(),
                eq.chamber_b.iter().map(|r| r / s[2]).collect(),
            ]
        });
        let baseline = &outcome.baseline;
        let baseline_chi2_per_sample = baseline.train.chi2 / baseline.train.n_residuals() as f64;
        let best = outcome.best().map(|c| c.tested.whiteness.pooled_rho());
        // No candidate named, yet the baseline does not fit: never call that recording clean.
        let unexplained = best.is_none() && (baseline_chi2_per_sample > UNEXPLAINED_CHI2 || !mismatch_windows.is_empty());
        let hint = if unexplained { equations.as_ref().map(|(eq, s)| equations::sparse_hint(eq, s, &baseline_params)) } else { None };
        let covariance = baseline.train.information.covariance();
        let nuisance_ci = model::NUISANCE
            .iter()
            .enumerate()
            .map(|(i, name)| (name.to_string(), [baseline.train.globals[i], 1.96 * covariance[(i, i)].sqrt()]))
            .collect();
        let findings = outcome
            .candidates
            .iter()
            .map(|c| Finding {
                effect: c.effect.id(),
                params: c.params.clone(),
                ci95: c.ci95.clone(),
                delta_aic: c.evidence.delta_aic,
                delta_bic: c.evidence.delta_bic,
                heldout_nrmse_before: baseline.nrmse.clone(),
                heldout_nrmse_after: c.tested.nrmse.clone(),
                significant: c.evidence.significant,
                nuisance: c.nuisance(nuisance).try_into().expect("J and beta"),
            })
            .collect();
        let named_nuisance = outcome.best().map(|c| c.nuisance(nuisance).to_vec());
        let warnings = self.nuisance_warnings(named_nuisance.as_deref().unwrap_or(&baseline.train.globals[..nuisance]));
        let mut diagnosis = Diagnosis {
            verdict: if unexplained { UNEXPLAINED.to_string() } else { outcome.verdict_id() },
            warnings,
            findings,
            mismatch_windows,
            noise: outcome.noise,
            details: Details {
                nuisance: nuisance_ci,
                baseline_chi2_per_sample,
                whiteness_before: baseline.whiteness.pooled_rho(),
                whiteness_after: best,
                split_time: outcome.split_time,
                hint,
                summary: String::new(),
                traces: outcome.traces,
                equation_z,
            },
        };
        diagnosis.details.summary = report::in_words(&diagnosis);
        diagnosis
    }
}
