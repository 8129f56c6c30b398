//! The diagnosis pipeline, written once over the `Bench` trait: read and check, noise,
//! baseline fit, candidates, evidence, locate, report. A bench (the rotary joint on its
//! rig, the pressure servovalve on blocked ports) supplies its signals, its simulation as
//! least-squares problems, its candidate effects and its nuisance parameters.

use super::evidence::{interval, Chi2, Evidence, Rule, Verdict, Whiteness};
use super::noise::white_noise_sigma;
use crate::least_squares::{minimise, par_map, LeastSquares, Options, Solution};
use std::collections::BTreeMap;

/// A measured signal the model is compared with, and its noise.
#[derive(Debug, Clone)]
pub struct Signal {
    pub name: &'static str,
    pub values: Vec<f64>,
    pub sigma: f64,
}

/// Stage 2, noise: the white-noise sigma of each signal from the data, at least `floor`.
pub fn measure(name: &'static str, values: &[f64], floor: f64) -> Signal {
    Signal { name, values: values.to_vec(), sigma: white_noise_sigma(values).max(floor) }
}

/// One fitted parameter of a candidate effect.
#[derive(Debug, Clone, Copy)]
pub struct EffectParam {
    /// Name in reports and in `waterjoint record --param`.
    pub name: &'static str,
    pub unit: &'static str,
    /// Finite-difference step, and the scale of the parameter.
    pub step: f64,
    pub lower: f64,
    pub upper: f64,
}

/// Physics a bench's model may be missing: a parametrised extension, off by default.
pub trait Effect: Copy + PartialEq + Send + Sync + 'static {
    fn id(self) -> &'static str;
    /// What the effect is, in words for the report.
    fn describe(self) -> &'static str;
    fn params(self) -> &'static [EffectParam];
}

/// The fitted part of a recording (its start) and the held-out rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Train,
    Heldout,
}

/// How a bench's models are fitted.
#[derive(Debug, Clone, Copy)]
pub struct Plan {
    pub lm: Options,
    /// LM iterations of the screening of a candidate from each of its starts; the `refined`
    /// candidates of lowest chi-square that had not converged are then fitted to `lm.max_iterations`.
    pub screening_iterations: usize,
    pub refined: usize,
    /// Candidates fitted at once (a bench whose models parallelise inside takes 1).
    pub threads: usize,
    /// Candidates start from the baseline's locals (the rig's window states: fewer
    /// iterations); otherwise the baseline is fitted alongside them.
    pub candidates_from_baseline: bool,
}

/// A test bench with its recording: what the pipeline diagnoses.
pub trait Bench: Sync {
    type Effect: Effect;
    type Model<'a>: LeastSquares
    where
        Self: 'a;
    /// Thresholds of the evidence rule, calibrated on this bench's generated recordings.
    const RULE: Rule;

    fn plan(&self) -> Plan;
    /// Measured signals with their noise; residuals interleave them sample by sample.
    fn signals(&self) -> &[Signal];
    /// Time of the samples the signals and predictions are given at.
    fn time(&self) -> &[f64];
    /// First held-out sample.
    fn split(&self) -> usize;
    fn candidates(&self) -> &'static [Self::Effect];
    /// Names of the nuisance parameters: the first globals of every model.
    fn nuisance_names(&self) -> &'static [&'static str];
    /// The least-squares problem of the model with `effect` (the baseline without) on `part`.
    fn model(&self, effect: Option<Self::Effect>, part: Part) -> Self::Model<'_>;
    /// Starting globals (nuisance, then the effect's): one per start.
    fn starts(&self, effect: Option<Self::Effect>) -> Vec<Vec<f64>>;
    /// Initial guesses of each block's locals on `part`.
    fn guess_locals(&self, part: Part) -> Vec<Vec<f64>>;
    /// Predictions of every signal at every sample (NaN where the model does not predict).
    fn predict(&self, model: &Self::Model<'_>, solution: &Solution) -> Vec<Vec<f64>>;
    /// Normalised RMS errors the report gives, from held-out residuals.
    fn nrmse(&self, heldout_residuals: &[Vec<f64>]) -> BTreeMap<String, f64>;
}

/// A model fitted on the training part and evaluated on the held-out part (globals frozen,
/// locals fitted afresh).
#[derive(Debug, Clone)]
pub struct Tested {
    pub train: Solution,
    pub heldout: Solution,
    pub nrmse: BTreeMap<String, f64>,
    pub whiteness: Whiteness,
}

impl Tested {
    fn chi2(&self) -> Chi2 {
        Chi2 { train: self.train.chi2, n_train: self.train.n_residuals(), heldout: self.heldout.chi2, n_heldout: self.heldout.n_residuals() }
    }
}

/// A candidate after the evidence stage.
#[derive(Debug, Clone)]
pub struct Candidate<E> {
    pub effect: E,
    pub tested: Tested,
    pub evidence: Evidence,
    pub params: BTreeMap<String, f64>,
    pub ci95: BTreeMap<String, [f64; 2]>,
}

impl<E> Candidate<E> {
    /// The nuisance values fitted together with the effect.
    pub fn nuisance(&self, n: usize) -> &[f64] {
        &self.tested.train.globals[..n]
    }
}

/// A measured signal next to the baseline's and the best candidate's predictions.
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub name: String,
    pub measured: Vec<f64>,
    pub baseline: Vec<f64>,
    pub best: Vec<f64>,
}

/// What the plots show.
#[derive(Debug, Clone, Default)]
pub struct Traces {
    pub time: Vec<f64>,
    pub signals: Vec<Trace>,
}

/// What the pipeline concludes before the bench locates and reports it.
pub struct Outcome<E> {
    pub baseline: Tested,
    /// Best first.
    pub candidates: Vec<Candidate<E>>,
    pub verdict: Verdict,
    pub traces: Traces,
    pub noise: BTreeMap<String, f64>,
    pub split_time: f64,
}

impl<E: Effect> Outcome<E> {
    /// The verdict in the results' words: an effect id, "A or B", "none" or "unexplained".
    pub fn verdict_id(&self) -> String {
        match self.verdict {
            Verdict::Nothing => "none".to_string(),
            Verdict::Named(i) => self.candidates[i].effect.id().to_string(),
            Verdict::Either(i, j) => format!("{} or {}", self.candidates[i].effect.id(), self.candidates[j].effect.id()),
            Verdict::Unexplained { .. } => UNEXPLAINED.to_string(),
        }
    }

    pub fn best(&self) -> Option<&Candidate<E>> {
        self.verdict.best().map(|i| &self.candidates[i])
    }
}

/// Fraction of a recording, from its start, that is fitted; the rest is held out (a
/// blocked split in time).
pub const TRAIN_FRACTION: f64 = 2.0 / 3.0;

/// The verdict when a mismatch remains that no candidate removes.
pub const UNEXPLAINED: &str = "unexplained";

/// Held-out evaluation: globals frozen, locals fitted on the held-out part.
fn test<B: Bench>(bench: &B, effect: Option<B::Effect>, train: Solution) -> Result<Tested, String> {
    let plan = bench.plan();
    let model = bench.model(effect, Part::Heldout);
    let heldout = minimise(&model, train.globals.clone(), bench.guess_locals(Part::Heldout), false, &plan.lm)?;
    let nrmse = bench.nrmse(&heldout.residuals);
    let whiteness = Whiteness::of(&train.residuals, bench.signals().len());
    Ok(Tested { train, heldout, nrmse, whiteness })
}

/// The model of `effect` fitted on the training part from each of its starts, the best kept.
fn fit_from_starts<B: Bench>(bench: &B, effect: Option<B::Effect>, locals: &[Vec<f64>], options: &Options) -> Result<Solution, String> {
    let model = bench.model(effect, Part::Train);
    let mut best: Option<Solution> = None;
    for start in bench.starts(effect) {
        let fit = minimise(&model, start, locals.to_vec(), true, options)?;
        if best.as_ref().is_none_or(|b| fit.chi2 < b.chi2) {
            best = Some(fit);
        }
    }
    Ok(best.expect("at least one start"))
}

/// Stages 3 and 4, baseline and candidates: the baseline with only its nuisance parameters
/// fitted; each candidate screened from each of its starts, the most promising refined.
fn fits<B: Bench>(bench: &B) -> Result<(Solution, Vec<Solution>), String> {
    let plan = bench.plan();
    let effects = bench.candidates();
    let screening = Options { max_iterations: plan.screening_iterations, ..plan.lm };
    let guess = bench.guess_locals(Part::Train);
    let (baseline, screened) = if plan.candidates_from_baseline {
        let baseline = fit_from_starts(bench, None, &guess, &plan.lm)?;
        let screened = par_map(effects.len(), plan.threads, |i| fit_from_starts(bench, Some(effects[i]), &baseline.locals, &screening));
        (baseline, screened)
    } else {
        let mut all = par_map(1 + effects.len(), plan.threads, |i| match i {
            0 => fit_from_starts(bench, None, &guess, &plan.lm),
            _ => fit_from_starts(bench, Some(effects[i - 1]), &guess, &screening),
        });
        let baseline = all.remove(0)?;
        (baseline, all)
    };
    let mut screened: Vec<Solution> = screened.into_iter().collect::<Result<_, _>>()?;
    let mut by_chi2: Vec<usize> = (0..screened.len()).collect();
    by_chi2.sort_by(|&a, &b| screened[a].chi2.total_cmp(&screened[b].chi2));
    for &i in by_chi2.iter().take(plan.refined) {
        let fit = &screened[i];
        if fit.iterations >= plan.screening_iterations {
            let model = bench.model(Some(effects[i]), Part::Train);
            screened[i] = minimise(&model, fit.globals.clone(), fit.locals.clone(), true, &plan.lm)?;
        }
    }
    Ok((baseline, screened))
}

/// The candidates best first, and the verdict over them.
type Ranked<E> = (Vec<Candidate<E>>, Verdict);

/// Stage 5, evidence: held-out test, intervals and the rule's verdict; candidates best first.
fn evidence<B: Bench>(bench: &B, baseline: &Tested, fits: Vec<Solution>) -> Result<Ranked<B::Effect>, String> {
    let effects = bench.candidates();
    let tested = par_map(effects.len(), bench.plan().threads, |i| test(bench, Some(effects[i]), fits[i].clone()));
    let tested: Vec<Tested> = tested.into_iter().collect::<Result<_, _>>()?;
    let best_chi2 = tested.iter().chain(std::iter::once(baseline)).map(|t| t.train.chi2).fold(f64::INFINITY, f64::min);
    let misfit = B::RULE.misfit(best_chi2 / baseline.train.n_residuals() as f64);
    let nuisance = bench.nuisance_names().len();
    let mut candidates: Vec<Candidate<B::Effect>> = effects
        .iter()
        .zip(tested)
        .map(|(&effect, tested)| {
            let evidence = B::RULE.weigh(tested.chi2(), baseline.chi2(), effect.params().len(), misfit);
            let (covariance, robust) = (tested.train.information.covariance(), tested.train.information.robust_covariance());
            let inflation = tested.whiteness.inflation();
            let mut params = BTreeMap::new();
            let mut ci95 = BTreeMap::new();
            for (i, p) in effect.params().iter().enumerate() {
                let g = nuisance + i;
                let value = tested.train.globals[g];
                params.insert(p.name.to_string(), value);
                ci95.insert(p.name.to_string(), interval(value, covariance[(g, g)], robust[(g, g)], inflation));
            }
            Candidate { effect, tested, evidence, params, ci95 }
        })
        .collect();
    candidates.sort_by(|a, b| B::RULE.rank_key(&a.evidence).total_cmp(&B::RULE.rank_key(&b.evidence)));
    let verdict = B::RULE.verdict(&candidates.iter().map(|c| c.evidence).collect::<Vec<_>>(), baseline.chi2());
    Ok((candidates, verdict))
}

/// Window-wise predictions of a tested model over both parts.
fn predictions<B: Bench>(bench: &B, effect: Option<B::Effect>, tested: &Tested) -> Vec<Vec<f64>> {
    let mut out = bench.predict(&bench.model(effect, Part::Train), &tested.train);
    let heldout = bench.predict(&bench.model(effect, Part::Heldout), &tested.heldout);
    for (o, h) in out.iter_mut().zip(heldout) {
        for (v, hv) in o.iter_mut().zip(h) {
            if hv.is_finite() {
                *v = hv;
            }
        }
    }
    out
}

/// Stages 3 to 5 on a bench, and the traces the locate and report stages read.
pub fn run<B: Bench>(bench: &B) -> Result<Outcome<B::Effect>, String> {
    let (baseline, fits) = fits(bench)?;
    let baseline = test(bench, None, baseline)?;
    let (candidates, verdict) = evidence(bench, &baseline, fits)?;
    let baseline_pred = predictions(bench, None, &baseline);
    let n = bench.time().len();
    let best_pred = match verdict.best() {
        Some(i) => predictions(bench, Some(candidates[i].effect), &candidates[i].tested),
        None => vec![vec![f64::NAN; n]; bench.signals().len()],
    };
    let traces = Traces {
        time: bench.time().to_vec(),
        signals: bench
            .signals()
            .iter()
            .zip(baseline_pred.into_iter().zip(best_pred))
            .map(|(s, (baseline, best))| Trace { name: s.name.to_string(), measured: s.values.clone(), baseline, best })
            .collect(),
    };
    Ok(Outcome {
        noise: bench.signals().iter().map(|s| (s.name.to_string(), s.sigma)).collect(),
        split_time: bench.time()[bench.split()],
        baseline,
        candidates,
        verdict,
        traces,
    })
}
