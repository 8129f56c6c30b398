//! Mismatch diagnosis: locate where a recording and the model differ, name the
//! missing physics, fit it, and show the fit improve on held-out data.

pub mod effects;
pub mod noise;
pub mod record;
pub mod recording;
pub mod shooting;
pub mod locate;
pub mod report;
pub mod valve;

use effects::Effect;
use recording::Recording;
use serde::Serialize;
use shooting::{Fit, Problem, Signal};
use std::collections::BTreeMap;

use crate::joints::flow_rotary::FlowJointParams as Params;
use crate::joints::rotary::Supply;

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
        Settings { window: 400, train_fraction: 2.0 / 3.0, rtol: 1e-6, max_iterations: 12 }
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
    /// Held-out chi-square change (negative: better than the baseline).
    #[serde(skip)]
    pub heldout_delta_chi2: f64,
    #[serde(skip)]
    pub significant: bool,
    #[serde(skip)]
    pub whiteness_after: f64,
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

/// The result of `waterjoint diagnose`.
#[derive(Debug, Clone, Serialize)]
pub struct Diagnosis {
    pub verdict: String,
    pub findings: Vec<Finding>,
    pub mismatch_windows: Vec<MismatchWindow>,
    pub noise: BTreeMap<String, f64>,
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

/// Measured signals and the model's window-wise predictions, for plots.
#[derive(Debug, Clone, Default)]
pub struct Traces {
    pub time: Vec<f64>,
    /// (signal name, measured, baseline prediction, best candidate's prediction)
    pub signals: Vec<(String, Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// Supply and tank pressure: constant during a test, so the mean of the recording.
pub fn recorded_supply(rec: &Recording, preset: Supply) -> Supply {
    Supply {
        p_s: rec.p_s.as_deref().map_or(preset.p_s, mean),
        p_t: rec.p_t.as_deref().map_or(preset.p_t, mean),
    }
}

/// Shooting windows of `len` samples over rows [from, to); the last absorbs the remainder.
fn windows(from: usize, to: usize, len: usize) -> Vec<(usize, usize)> {
    let n = ((to - from) / len).max(1);
    (0..n).map(|i| (from + i * len, if i + 1 == n { to } else { from + (i + 1) * len })).collect()
}

/// Per signal: lag-1 autocorrelation and mean square of the standardized residuals.
struct Whiteness {
    rho: Vec<f64>,
    mean_square: Vec<f64>,
}

impl Whiteness {
    /// Lag-1 autocorrelation pooled over the signals (0 for white residuals).
    fn pooled_rho(&self) -> f64 {
        mean(&self.rho)
    }

    /// Factor on a covariance for residuals that are not white unit noise. The worst
    /// signal counts, because a parameter's information may come from that one alone.
    fn inflation(&self) -> f64 {
        let variance = self.mean_square.iter().fold(1.0f64, |a, &b| a.max(b));
        let correlation = self.rho.iter().fold(1.0f64, |a, &r| a.max((1.0 + r) / (1.0 - r).max(1e-3)));
        variance * correlation
    }
}

fn whiteness(problem: &Problem, fit: &Fit) -> Whiteness {
    let params = problem.params_of(&fit.globals);
    let spool = problem.spool(&params);
    let ns = problem.signals.len();
    let (mut num, mut den, mut sq, mut count) = (vec![0.0; ns], vec![0.0; ns], vec![0.0; ns], vec![0usize; ns]);
    for w in 0..problem.windows.len() {
        let mut r = vec![0.0; problem.window_len(w)];
        problem.window_residuals(&params, &spool, w, &fit.locals[w], &mut r);
        for s in 0..ns {
            let series: Vec<f64> = r.iter().skip(s).step_by(ns).copied().collect();
            let m = mean(&series);
            for k in 1..series.len() {
                num[s] += (series[k] - m) * (series[k - 1] - m);
            }
            den[s] += series.iter().map(|x| (x - m) * (x - m)).sum::<f64>();
            sq[s] += series.iter().map(|x| x * x).sum::<f64>();
            count[s] += series.len();
        }
    }
    Whiteness {
        rho: (0..ns).map(|s| if den[s] > 0.0 { num[s] / den[s] } else { 0.0 }).collect(),
        mean_square: (0..ns).map(|s| sq[s] / count[s].max(1) as f64).collect(),
    }
}

/// Held-out evaluation: globals frozen, window initial states fitted, NRMSE per signal.
struct Heldout {
    chi2: f64,
    nrmse: BTreeMap<String, f64>,
    fit: Fit,
}

fn heldout(problem: &Problem, globals: &[f64], settings: &Settings) -> Heldout {
    let fit = problem.fit(globals.to_vec(), problem.guess_locals(), false, settings.max_iterations);
    let params = problem.params_of(globals);
    let spool = problem.spool(&params);
    let ns = problem.signals.len();
    let mut sq = vec![0.0; ns];
    let mut count = 0usize;
    let mut all: Vec<Vec<f64>> = vec![vec![]; ns];
    for w in 0..problem.windows.len() {
        let mut r = vec![0.0; problem.window_len(w)];
        problem.window_residuals(&params, &spool, w, &fit.locals[w], &mut r);
        let (a, b) = problem.windows[w];
        for k in 0..(b - a) {
            for (s, signal) in problem.signals.iter().enumerate() {
                let e = r[k * ns + s] * signal.sigma;
                sq[s] += e * e;
                all[s].push(signal.values[a + k]);
            }
            count += 1;
        }
    }
    let nrmse = problem
        .signals
        .iter()
        .enumerate()
        .map(|(s, signal)| {
            let m = mean(&all[s]);
            let sd = (all[s].iter().map(|x| (x - m).powi(2)).sum::<f64>() / count as f64).sqrt();
            (signal.name.to_string(), (sq[s] / count as f64).sqrt() / sd.max(1e-300))
        })
        .collect();
    Heldout { chi2: fit.chi2, nrmse, fit }
}

/// LM iterations of the screening pass, and how many candidates are then fitted to convergence.
const SCREENING_ITERATIONS: usize = 3;
const REFINED: usize = 3;

/// Evidence a candidate needs to be reported as the missing physics.
const MIN_DELTA_BIC: f64 = -10.0;
/// ... and the least held-out chi-square improvement, in units of sigma^2.
const MIN_HELDOUT_DELTA: f64 = -25.0;
/// Baseline chi-square per sample above which a mismatch that no candidate explains is reported.
pub const UNEXPLAINED_CHI2: f64 = 1.5;
/// Held-out chi-square must fall by at least this fraction of the baseline's excess over noise.
const MIN_HELDOUT_GAIN: f64 = 0.2;

/// Window-wise predictions of every signal over the problem's windows (NaN where a simulation failed).
fn predictions(problem: &Problem, fit: &Fit, out: &mut [Vec<f64>]) {
    let params = problem.params_of(&fit.globals);
    let spool = problem.spool(&params);
    for (w, &(a, _)) in problem.windows.iter().enumerate() {
        for (k, y) in problem.window_prediction(&params, &spool, w, &fit.locals[w]).iter().enumerate() {
            for (s, signal) in problem.signals.iter().enumerate() {
                out[s][a + k] = y[signal.state];
            }
        }
    }
}

/// A candidate after fitting and held-out evaluation.
struct Tested {
    effect: Effect,
    fit: Fit,
    heldout: Heldout,
    finding: Finding,
}

pub fn diagnose(rec: &Recording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    let supply = recorded_supply(rec, preset_supply);
    let signals: Vec<Signal> = shooting::signals(rec, &noise::white_noise_sigma);
    let n = rec.len();
    let split = ((n as f64) * settings.train_fraction) as usize;
    let train = Problem {
        rec,
        base: base.clone(),
        supply,
        effect: None,
        signals: &signals,
        windows: windows(0, split, settings.window),
        rtol: settings.rtol,
        base_spool: Default::default(),
    };
    let test = Problem { windows: windows(split, n, settings.window), ..train.clone() };

    let baseline = train.fit(train.neutral_globals(), train.guess_locals(), true, settings.max_iterations);
    let whiteness_before = whiteness(&train, &baseline).pooled_rho();
    let baseline_heldout = heldout(&test, &baseline.globals, settings);
    let n_train = baseline.n_residuals as f64;

    // Screen every candidate with a few iterations from each start, then fit the most promising fully.
    let candidates: Vec<(Effect, Problem)> = Effect::ALL.iter().map(|&e| (e, Problem { effect: Some(e), ..train.clone() })).collect();
    let mut screened: Vec<Fit> = candidates
        .iter()
        .map(|(effect, problem)| {
            effect
                .starts(base)
                .into_iter()
                .map(|start| {
                    // Nuisance from the nominal values, not from the baseline's: the baseline may have
                    // pushed J and beta to their bounds to stand in for the missing physics.
                    let mut g = vec![base.load.j, base.fluid.beta];
                    g.extend(start);
                    problem.fit(g, baseline.locals.clone(), true, SCREENING_ITERATIONS)
                })
                .min_by(|a, b| a.chi2.total_cmp(&b.chi2))
                .expect("at least one start")
        })
        .collect();
    let mut by_chi2: Vec<usize> = (0..screened.len()).collect();
    by_chi2.sort_by(|&a, &b| screened[a].chi2.total_cmp(&screened[b].chi2));
    for &i in by_chi2.iter().take(REFINED) {
        let fit = &screened[i];
        if fit.iterations >= SCREENING_ITERATIONS {
            screened[i] = candidates[i].1.fit(fit.globals.clone(), fit.locals.clone(), true, settings.max_iterations);
        }
    }

    let mut tested: Vec<Tested> = candidates
        .iter()
        .zip(screened)
        .map(|((effect, candidate), fit)| {
            let effect = *effect;
            let k = effect.params().len() as f64;
            let delta_chi2 = fit.chi2 - baseline.chi2;
            let white = whiteness(candidate, &fit);
            let rho = white.pooled_rho();
            // Honest intervals: scaled by the residual variance and by residual correlation.
            let inflation = white.inflation();
            let test_c = Problem { effect: Some(effect), ..test.clone() };
            let ho = heldout(&test_c, &fit.globals, settings);
            let mut params = BTreeMap::new();
            let mut ci95 = BTreeMap::new();
            for (i, p) in effect.params().iter().enumerate() {
                let value = fit.globals[2 + i];
                // The wider of the inflated model-based and the cluster-robust interval.
                let sd = (fit.covariance[(2 + i, 2 + i)] * inflation).max(fit.robust_covariance[(2 + i, 2 + i)]).sqrt();
                params.insert(p.name.to_string(), value);
                ci95.insert(p.name.to_string(), [value - 1.96 * sd, value + 1.96 * sd]);
            }
            let excess = (baseline_heldout.chi2 - ho.fit.n_residuals as f64).max(0.0);
            let heldout_delta = ho.chi2 - baseline_heldout.chi2;
            let delta_bic = delta_chi2 + k * n_train.ln();
            let significant = delta_bic < MIN_DELTA_BIC && -heldout_delta > MIN_HELDOUT_GAIN * excess && heldout_delta < MIN_HELDOUT_DELTA;
            let finding = Finding {
                effect: effect.id(),
                params,
                ci95,
                delta_aic: delta_chi2 + 2.0 * k,
                delta_bic,
                heldout_nrmse_before: baseline_heldout.nrmse.clone(),
                heldout_nrmse_after: ho.nrmse.clone(),
                heldout_delta_chi2: heldout_delta,
                significant,
                whiteness_after: rho,
                nuisance: [fit.globals[0], fit.globals[1]],
            };
            Tested { effect, fit, heldout: ho, finding }
        })
        .collect();
    tested.sort_by(|a, b| a.finding.heldout_delta_chi2.total_cmp(&b.finding.heldout_delta_chi2));
    let best = tested.first().filter(|t| t.finding.significant);
    let verdict = best.map_or("none".to_string(), |t| t.effect.id().to_string());

    // Traces for the plots: baseline and best candidate, window by window.
    let ns = signals.len();
    let mut baseline_pred = vec![vec![f64::NAN; n]; ns];
    predictions(&train, &baseline, &mut baseline_pred);
    predictions(&test, &baseline_heldout.fit, &mut baseline_pred);
    let mut best_pred = vec![vec![f64::NAN; n]; ns];
    if let Some(t) = best {
        let problem = Problem { effect: Some(t.effect), ..train.clone() };
        predictions(&problem, &t.fit, &mut best_pred);
        let problem = Problem { effect: Some(t.effect), ..test.clone() };
        predictions(&problem, &t.heldout.fit, &mut best_pred);
    }
    let traces = Traces {
        time: rec.time.clone(),
        signals: signals
            .iter()
            .zip(baseline_pred.into_iter().zip(best_pred))
            .map(|(s, (b, a))| (s.name.to_string(), s.values.clone(), b, a))
            .collect(),
    };

    let whole = Problem { windows: windows(0, n, settings.window), ..train.clone() };
    let baseline_params = train.params_of(&baseline.globals);
    let shooting_z: Vec<Vec<f64>> = traces
        .signals
        .iter()
        .zip(&signals)
        .map(|((_, measured, predicted, _), s)| measured.iter().zip(predicted).map(|(m, p)| (p - m) / s.sigma).collect())
        .collect();
    let (mismatch_windows, equations) = locate::mismatch_windows(&whole, &baseline_params, &shooting_z);
    let equation_z = equations.as_ref().map(|(eq, s)| {
        [
            eq.mechanics.iter().map(|r| r / s[0]).collect(),
            eq.chamber_a.iter().map(|r| r / s[1]).collect(),
            eq.chamber_b.iter().map(|r| r / s[2]).collect(),
        ]
    });
    let baseline_chi2_per_sample = baseline.chi2 / n_train;
    let unexplained = best.is_none() && (baseline_chi2_per_sample > UNEXPLAINED_CHI2 || !mismatch_windows.is_empty());
    let hint = if unexplained { equations.as_ref().map(|(eq, s)| locate::sparse_hint(eq, s, &baseline_params)) } else { None };

    let mut noise_map = BTreeMap::new();
    for s in &signals {
        noise_map.insert(s.name.to_string(), s.sigma);
    }
    let mut nuisance = BTreeMap::new();
    for (i, name) in ["J", "beta"].iter().enumerate() {
        nuisance.insert(name.to_string(), [baseline.globals[i], 1.96 * baseline.covariance[(i, i)].sqrt()]);
    }
    let findings: Vec<Finding> = tested.iter().map(|t| t.finding.clone()).collect();
    let mut diagnosis = Diagnosis {
        verdict,
        findings,
        mismatch_windows,
        noise: noise_map,
        details: Details {
            nuisance,
            baseline_chi2_per_sample,
            whiteness_before,
            whiteness_after: best.map(|t| t.finding.whiteness_after),
            split_time: rec.time[split],
            hint,
            summary: String::new(),
            traces,
            equation_z,
        },
    };
    diagnosis.details.summary = report::summary(&diagnosis);
    diagnosis
}
