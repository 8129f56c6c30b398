//! The diagnosis pipeline, written once over the `Bench` trait: read and check, noise,
//! baseline fit, a search over combinations of candidate effects, evidence, locate, report.
//! A bench (the rotary joint on its rig, the pressure servovalve on blocked ports) supplies
//! its signals, its simulation of any set of effects as least-squares problems, its
//! candidate effects and its nuisance parameters.

use super::evidence::{interval, noise_bound, Chi2, Evidence, Rule, Whiteness};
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

/// One fitted parameter of a candidate effect on a model's parameter set `P`: its row, with
/// everything the search, the generator and the report take of it, bound to the model
/// parameter it sets (as `physics::ParamRow` binds an element's parameter to its field).
pub struct EffectParam<P: 'static> {
    /// Name in reports and in `waterjoint record --param`.
    pub name: &'static str,
    pub unit: &'static str,
    /// Finite-difference step, and the scale of the parameter.
    pub step: f64,
    pub lower: f64,
    pub upper: f64,
    /// The value that leaves the model as it is ("no effect").
    pub neutral: fn(&P) -> f64,
    /// Where the fits start it, one value per start from its neutral value: the effect's k-th
    /// start takes the k-th of each of its parameters (each has as many).
    pub starts: &'static [fn(f64, &P) -> f64],
    /// A typical size, for generated recordings (`waterjoint record` without `--param`).
    pub typical: fn(&P) -> f64,
    /// Puts the value into `out`, a parameter set built on `base`.
    pub apply: fn(&P, f64, &mut P),
}

/// One row of a bench's table of candidate effects on its model's parameters `P`.
pub struct EffectRow<E: 'static, P: 'static> {
    pub effect: E,
    /// Its id in results and in `waterjoint record --effect`.
    pub id: &'static str,
    /// What the effect is, in words for the report.
    pub describe: &'static str,
    pub params: &'static [EffectParam<P>],
}

/// Physics a bench's model may be missing: a parametrised extension, off by default,
/// declared by its row (`candidate_effects!`); everything about it is read from the row.
pub trait Effect: Copy + PartialEq + Send + Sync + 'static {
    /// The parameter set of the model the effect acts on.
    type Params: 'static;
    /// Every effect of the bench, in its table's order: the search's candidates.
    const ALL: &'static [Self];
    /// One row per effect.
    const TABLE: &'static [EffectRow<Self, Self::Params>];

    fn row(self) -> &'static EffectRow<Self, Self::Params> {
        Self::TABLE.iter().find(|r| r.effect == self).expect("every effect has its row")
    }
    fn id(self) -> &'static str {
        self.row().id
    }
    fn describe(self) -> &'static str {
        self.row().describe
    }
    fn params(self) -> &'static [EffectParam<Self::Params>] {
        self.row().params
    }
    fn from_id(id: &str) -> Option<Self> {
        Self::TABLE.iter().find(|r| r.id == id).map(|r| r.effect)
    }
    /// Values of its parameters that leave the model `base` as it is.
    fn neutral(self, base: &Self::Params) -> Vec<f64> {
        self.params().iter().map(|p| (p.neutral)(base)).collect()
    }
    /// Starting points of a fit on `base`: one vector of its parameters per start.
    fn starts(self, base: &Self::Params) -> Vec<Vec<f64>> {
        let params = self.params();
        (0..params[0].starts.len()).map(|k| params.iter().map(|p| (p.starts[k])((p.neutral)(base), base)).collect()).collect()
    }
    /// Typical values of its parameters on `base`, for generated recordings.
    fn typical(self, base: &Self::Params) -> Vec<f64> {
        self.params().iter().map(|p| (p.typical)(base)).collect()
    }
    /// Puts its parameters' `values` into `out`, a parameter set built on `base`.
    fn apply(self, base: &Self::Params, values: &[f64], out: &mut Self::Params) {
        for (p, &v) in self.params().iter().zip(values) {
            (p.apply)(base, v, out);
        }
    }
}

/// A bench's candidate effects, one row each: the enum, its `ALL` and its table of rows
/// (`pipeline::Effect`) from one list. A row is `Variant = "id", "words": [params]`, each
/// parameter an `EffectParam` on the parameter set named after `on`.
#[macro_export]
macro_rules! candidate_effects {
    (
        $(#[$attr:meta])*
        pub enum $name:ident on $params:ty {
            $($(#[$vattr:meta])* $variant:ident = $id:literal, $describe:literal: [$($param:expr),+ $(,)?];)+
        }
    ) => {
        $(#[$attr])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
        pub enum $name {
            $($(#[$vattr])* $variant,)+
        }

        impl $crate::diagnose::pipeline::Effect for $name {
            type Params = $params;
            const ALL: &'static [$name] = &[$($name::$variant),+];
            const TABLE: &'static [$crate::diagnose::pipeline::EffectRow<$name, $params>] =
                &[$($crate::diagnose::pipeline::EffectRow { effect: $name::$variant, id: $id, describe: $describe, params: &[$($param),+] }),+];
        }
    };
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
    /// Most effects the search puts into one model (0: only the table of candidates).
    pub max_effects: usize,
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
    /// Names of the nuisance parameters: the first globals of every model.
    fn nuisance_names(&self) -> Vec<&'static str>;
    /// The least-squares problem of the model with `effects` (none: the baseline) on `part`;
    /// its globals are the nuisance, then each effect's parameters in the order given.
    fn model(&self, effects: &[Self::Effect], part: Part) -> Self::Model<'_>;
    /// Nominal nuisance values: where every fit starts them (the baseline may push them to
    /// their bounds to stand in for missing physics, so no fit starts from its values).
    fn nominal(&self) -> Vec<f64>;
    /// The parameter set the effects act on: their neutral values and starts are read on it.
    fn base(&self) -> &<Self::Effect as Effect>::Params;
    /// Some nuisance value is at the end of its recalibration range.
    fn nuisance_at_bound(&self, nuisance: &[f64]) -> bool;
    /// Initial guesses of each block's locals on `part`.
    fn guess_locals(&self, part: Part) -> Vec<Vec<f64>>;
    /// Predictions of every signal at every sample (NaN where the model does not predict).
    fn predict(&self, model: &Self::Model<'_>, solution: &Solution) -> Vec<Vec<f64>>;
    /// Normalised RMS errors the report gives, from held-out residuals.
    fn nrmse(&self, heldout_residuals: &[Vec<f64>]) -> BTreeMap<String, f64>;
    /// The signals' noise estimates are as exact as `evidence::noise_bound` takes them (a
    /// remainder is then judged against its noise-only distribution).
    fn noise_is_exact(&self) -> bool {
        true
    }
}

/// A model fitted on the training part and evaluated on the held-out part (globals frozen,
/// locals fitted afresh).
#[derive(Debug, Clone)]
pub struct Tested {
    pub train: Solution,
    pub heldout: Solution,
    pub nrmse: BTreeMap<String, f64>,
    pub whiteness: Whiteness,
    /// Per signal, chi-square per value on the fitted and on the held-out part (noise: 1).
    pub per_signal: Vec<[f64; 2]>,
}

impl Tested {
    /// The `n` nuisance values fitted together with the effects: the first globals.
    pub fn nuisance(&self, n: usize) -> &[f64] {
        &self.train.globals[..n]
    }

    pub fn chi2(&self) -> Chi2 {
        Chi2 { train: self.train.chi2, n_train: self.train.n_residuals(), heldout: self.heldout.chi2, n_heldout: self.heldout.n_residuals() }
    }
}

/// Chi-square per value of each of `signals` interleaved signals in `blocks`.
pub fn chi2_per_signal(blocks: &[Vec<f64>], signals: usize) -> Vec<f64> {
    let (mut sum, mut count) = (vec![0.0; signals], vec![0usize; signals]);
    for r in blocks {
        for (k, v) in r.iter().enumerate() {
            sum[k % signals] += v * v;
            count[k % signals] += 1;
        }
    }
    sum.iter().zip(&count).map(|(s, &c)| s / c.max(1) as f64).collect()
}

/// A set of effects (in the order they joined the model), fitted and tested.
#[derive(Debug, Clone)]
pub struct Fitted<E> {
    pub effects: Vec<E>,
    pub tested: Tested,
    /// The fit stopped by converging, not by its iteration limit.
    pub converged: bool,
}

/// One effect's parameters in a fitted model, with their 95 % intervals.
#[derive(Debug, Clone)]
pub struct Estimate<E> {
    pub effect: E,
    pub params: BTreeMap<String, f64>,
    pub ci95: BTreeMap<String, [f64; 2]>,
    /// Some parameter's interval leaves out its "no effect" value.
    pub excludes_neutral: bool,
}

impl<E: Effect> Fitted<E> {
    /// The values of `effect`'s parameters among the globals, if it is in the model.
    fn values(&self, nuisance: usize, effect: E) -> Option<&[f64]> {
        let mut at = nuisance;
        for &e in &self.effects {
            let n = e.params().len();
            if e == effect {
                return Some(&self.tested.train.globals[at..at + n]);
            }
            at += n;
        }
        None
    }

    /// Each effect's estimate and interval: the wider of the model-based variance inflated by
    /// the residuals' whiteness and the cluster-robust variance.
    pub fn estimates<B: Bench<Effect = E>>(&self, bench: &B) -> Vec<Estimate<E>> {
        let train = &self.tested.train;
        let (covariance, robust) = (train.information.covariance(), train.information.robust_covariance());
        let inflation = self.tested.whiteness.inflation();
        let mut g = bench.nuisance_names().len();
        self.effects
            .iter()
            .map(|&effect| {
                let (mut params, mut ci95, mut excludes_neutral) = (BTreeMap::new(), BTreeMap::new(), false);
                for (p, neutral) in effect.params().iter().zip(effect.neutral(bench.base())) {
                    let value = train.globals[g];
                    let ci = interval(value, covariance[(g, g)], robust[(g, g)], inflation);
                    excludes_neutral |= !(ci[0] <= neutral && neutral <= ci[1]);
                    params.insert(p.name.to_string(), value);
                    ci95.insert(p.name.to_string(), ci);
                    g += 1;
                }
                Estimate { effect, params, ci95, excludes_neutral }
            })
            .collect()
    }

    fn ids(&self) -> String {
        self.effects.iter().map(|e| e.id()).collect::<Vec<_>>().join("+")
    }
}

/// A single candidate added to the baseline: the table of candidates.
#[derive(Debug, Clone)]
pub struct Candidate<E> {
    pub effect: E,
    pub tested: Tested,
    pub evidence: Evidence,
    pub params: BTreeMap<String, f64>,
    pub ci95: BTreeMap<String, [f64; 2]>,
    /// Signals whose held-out fit it makes worse beyond their noise.
    pub worse: Vec<String>,
    /// Significant by the rule, its interval leaves out "no effect", and no signal worse.
    pub significant: bool,
}

/// A measured signal next to the baseline's and the final model's predictions.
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

/// The verdict over the search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The baseline leaves nothing but noise, and no candidate is significant.
    Nothing,
    /// The final model's effects leave nothing but noise on every signal.
    Named,
    /// A mismatch remains that the final model (its effects, if any) does not remove.
    Unexplained,
}

/// One step of the model search, for the report: the model it tried, kept or dropped.
#[derive(Debug, Clone)]
pub struct Step {
    pub model: String,
    pub heldout_chi2_per_value: f64,
    pub kept: bool,
    pub note: String,
}

/// What the pipeline concludes before the bench locates and reports it.
pub struct Outcome<E> {
    pub baseline: Tested,
    /// Each candidate alone on the baseline, best first.
    pub candidates: Vec<Candidate<E>>,
    /// The final model of the search (no effects: the baseline).
    pub model: Fitted<E>,
    /// The final model's effects with their intervals, most important first.
    pub effects: Vec<Estimate<E>>,
    /// Per effect of `effects`: the final model without it (what it explains, and where).
    pub without: Vec<Tested>,
    pub verdict: Verdict,
    /// Other sets of effects that explain the recording as well as the final model.
    pub alternatives: Vec<String>,
    pub steps: Vec<Step>,
    pub traces: Traces,
    pub noise: BTreeMap<String, f64>,
    pub split_time: f64,
}

impl<E: Effect> Outcome<E> {
    /// The verdict in the results' words: "none", effect ids joined by "+", or "unexplained".
    pub fn verdict_id(&self) -> String {
        match self.verdict {
            Verdict::Nothing => "none".to_string(),
            Verdict::Named => self.effects.iter().map(|e| e.effect.id()).collect::<Vec<_>>().join("+"),
            Verdict::Unexplained => UNEXPLAINED.to_string(),
        }
    }

    /// Held-out chi-square per value of each signal after the final model.
    pub fn remaining(&self, signals: &[Signal]) -> BTreeMap<String, f64> {
        signals.iter().zip(&self.model.tested.per_signal).map(|(s, c)| (s.name.to_string(), c[1])).collect()
    }
}

/// Fraction of a recording, from its start, that is fitted; the rest is held out (a
/// blocked split in time).
pub const TRAIN_FRACTION: f64 = 2.0 / 3.0;

/// The verdict when a mismatch remains that no candidate removes.
pub const UNEXPLAINED: &str = "unexplained";

/// Most effects the search puts into one model, unless a bench's plan says fewer.
pub const MAX_EFFECTS: usize = 3;

/// A signal's held-out chi-square per value counts as worse when it grows by more than 5 %
/// and by more than 5 standard deviations of a chi-square per value of noise (sqrt(2/n)).
fn worse_signals<B: Bench>(bench: &B, after: &Tested, before: &Tested) -> Vec<String> {
    let ns = bench.signals().len();
    let per_signal_values = (after.heldout.n_residuals() / ns).max(1) as f64;
    let noise = 5.0 * (2.0 / per_signal_values).sqrt();
    bench
        .signals()
        .iter()
        .zip(after.per_signal.iter().zip(&before.per_signal))
        .filter(|(_, (a, b))| a[1] > 1.05 * b[1] + noise)
        .map(|(s, _)| s.name.to_string())
        .collect()
}

/// Held-out evaluation: globals frozen, locals fitted on the held-out part.
fn test<B: Bench>(bench: &B, effects: &[B::Effect], train: Solution) -> Result<Tested, String> {
    let plan = bench.plan();
    let model = bench.model(effects, Part::Heldout);
    let heldout = minimise(&model, train.globals.clone(), bench.guess_locals(Part::Heldout), false, &plan.lm)?;
    let nrmse = bench.nrmse(&heldout.residuals);
    let ns = bench.signals().len();
    let whiteness = Whiteness::of(&train.residuals, ns);
    let per_signal = chi2_per_signal(&train.residuals, ns).into_iter().zip(chi2_per_signal(&heldout.residuals, ns)).map(|(a, b)| [a, b]).collect();
    Ok(Tested { train, heldout, nrmse, whiteness, per_signal })
}

/// Starting globals of the model with `effects`: the nominal nuisance, each effect that `known`
/// holds at its values there, and every combination of the others' own starts.
fn starts<B: Bench>(bench: &B, effects: &[B::Effect], known: Option<&Fitted<B::Effect>>) -> Vec<Vec<f64>> {
    let nuisance = bench.nuisance_names().len();
    let mut out = vec![bench.nominal()];
    for &e in effects {
        let options = match known.and_then(|k| k.values(nuisance, e)) {
            Some(values) => vec![values.to_vec()],
            None => e.starts(bench.base()),
        };
        out = out.iter().flat_map(|head| options.iter().map(move |o| [head.clone(), o.clone()].concat())).collect();
    }
    out
}

/// The model with `effects` fitted on the training part (from the nominal nuisance and each
/// effect's starts) and tested on held-out data, outside any search: an identification.
pub fn fit<B: Bench>(bench: &B, effects: &[B::Effect]) -> Result<Fitted<B::Effect>, String> {
    let plan = bench.plan();
    let strict = plan.lm.strict();
    let train = fit_from_starts(bench, effects, None, &bench.guess_locals(Part::Train), &strict)?;
    let converged = train.iterations < strict.max_iterations;
    Ok(Fitted { effects: effects.to_vec(), tested: test(bench, effects, train)?, converged })
}

/// The model with `effects` fitted on the training part from each start, the best kept.
fn fit_from_starts<B: Bench>(bench: &B, effects: &[B::Effect], known: Option<&Fitted<B::Effect>>, locals: &[Vec<f64>], options: &Options) -> Result<Solution, String> {
    let model = bench.model(effects, Part::Train);
    let mut best: Option<Solution> = None;
    for start in starts(bench, effects, known) {
        let fit = minimise(&model, start, locals.to_vec(), true, options)?;
        if best.as_ref().is_none_or(|b| fit.chi2 < b.chi2) {
            best = Some(fit);
        }
    }
    Ok(best.expect("at least one start"))
}

/// Each of `models` fitted from the known values of `known` (screened from each start, the
/// `refined` most promising fitted to convergence) and tested; `locals` start every fit.
fn fit_all<B: Bench>(bench: &B, models: &[Vec<B::Effect>], known: Option<&Fitted<B::Effect>>, locals: &[Vec<f64>], refined: usize) -> Result<Vec<Fitted<B::Effect>>, String> {
    let plan = bench.plan();
    let screening = Options { max_iterations: plan.screening_iterations, ..plan.lm };
    let mut screened: Vec<Solution> =
        par_map(models.len(), plan.threads, |i| fit_from_starts(bench, &models[i], known, locals, &screening)).into_iter().collect::<Result<_, _>>()?;
    let mut by_chi2: Vec<usize> = (0..screened.len()).collect();
    by_chi2.sort_by(|&a, &b| screened[a].chi2.total_cmp(&screened[b].chi2));
    let mut converged: Vec<bool> = screened.iter().map(|f| f.iterations < plan.screening_iterations).collect();
    for &i in by_chi2.iter().take(refined) {
        let fit = &screened[i];
        if !converged[i] {
            let model = bench.model(&models[i], Part::Train);
            screened[i] = minimise(&model, fit.globals.clone(), fit.locals.clone(), true, &plan.lm)?;
            converged[i] = screened[i].iterations < plan.lm.max_iterations;
        }
    }
    let tested = par_map(models.len(), plan.threads, |i| test(bench, &models[i], screened[i].clone()));
    models.iter().zip(tested).zip(converged).map(|((effects, t), converged)| Ok(Fitted { effects: effects.clone(), tested: t?, converged })).collect()
}

/// The evidence that `bigger` (`smaller` and `added` more parameters) is needed: the rule's
/// significance, no signal worse on held-out data, and the new effect's interval leaving
/// out "no effect".
struct Judged {
    evidence: Evidence,
    worse: Vec<String>,
    /// Significant and its interval leaves out "no effect": enough to join the model in the
    /// forward search, where a signal may still get worse until the effect beside it joins.
    promising: bool,
    /// Promising and no signal worse: what each effect of the final model must be.
    accepted: bool,
}

fn judge<B: Bench>(bench: &B, bigger: &Fitted<B::Effect>, smaller: &Fitted<B::Effect>, misfit: f64) -> Judged {
    let new: Vec<B::Effect> = bigger.effects.iter().copied().filter(|e| !smaller.effects.contains(e)).collect();
    let k = new.iter().map(|e| e.params().len()).sum();
    let evidence = B::RULE.weigh(bigger.tested.chi2(), smaller.tested.chi2(), k, misfit);
    let worse = worse_signals(bench, &bigger.tested, &smaller.tested);
    let excludes = bigger.estimates(bench).iter().filter(|e| new.contains(&e.effect)).all(|e| e.excludes_neutral);
    // A smaller model that fits only with a nuisance at its bound (the nuisance standing in
    // for the missing effect: the bench's `nuisance_at_bound` says when) may predict the
    // held-out part as well as the right one: there the new effect counts when it is
    // significant on the fitted part and explains the recording with every nuisance inside its
    // range (and, as always, no held-out signal is worse).
    let n = bench.nuisance_names().len();
    let frees_nuisance = bench.nuisance_at_bound(smaller.tested.nuisance(n)) && !bench.nuisance_at_bound(bigger.tested.nuisance(n)) && explains(bench, &bigger.tested);
    let significant = evidence.significant || (frees_nuisance && evidence.delta_bic < B::RULE.max_delta_bic);
    let promising = significant && excludes;
    Judged { accepted: promising && worse.is_empty(), promising, evidence, worse }
}

/// The two lists hold the same effects, in any order.
fn same_set<E: PartialEq>(a: &[E], b: &[E]) -> bool {
    a.len() == b.len() && a.iter().all(|e| b.contains(e))
}

/// The misfit factor over a set of models: the best fitted chi-square per value among them.
fn misfit_of<'m, E: 'm>(models: impl Iterator<Item = &'m Fitted<E>>) -> f64 {
    models.map(|m| m.tested.train.chi2 / m.tested.train.n_residuals() as f64).fold(f64::INFINITY, f64::min)
}

/// The model leaves nothing but noise: chi-square per value below the rule's thresholds
/// overall and on every signal, on the fitted and the held-out part, and every signal's
/// held-out remainder within its noise-only bound (`noise_bounds`).
fn explains<B: Bench>(bench: &B, tested: &Tested) -> bool {
    B::RULE.explains(tested.chi2().per_value())
        && tested.per_signal.iter().all(|&c| B::RULE.explains(c))
        && tested.per_signal.iter().zip(noise_bounds(bench, tested)).all(|(c, bound)| c[1] < bound)
}

/// Per signal, the held-out chi-square per value that sensor noise alone stays below, by the
/// rule's `remainder_z` (infinite without one): for the signal's held-out count, with the
/// effective count from the held-out residuals' lag-1 autocorrelation, and the noise's sigma
/// estimated from every sample of the recording (`evidence::noise_bound`); infinite too where
/// the bench's noise estimates are not exact enough for it (`Bench::noise_is_exact`).
pub fn noise_bounds<B: Bench>(bench: &B, tested: &Tested) -> Vec<f64> {
    let ns = tested.per_signal.len();
    let Some(z) = B::RULE.remainder_z.filter(|_| bench.noise_is_exact()) else { return vec![f64::INFINITY; ns] };
    let values = tested.heldout.n_residuals() / ns.max(1);
    let recorded = (tested.train.n_residuals() + tested.heldout.n_residuals()) / ns.max(1);
    Whiteness::of(&tested.heldout.residuals, ns).rho.iter().map(|&rho| noise_bound(values, rho, recorded, z)).collect()
}

/// Stages 3 to 5 on a bench: the baseline and each candidate alone, then forward selection
/// with a joint refit of every retained effect, a backward check that each is still needed,
/// the final model polished, the verdict, and the traces the locate and report stages read.
pub fn run<B: Bench>(bench: &B) -> Result<Outcome<B::Effect>, String> {
    let mut search = Search::baseline_and_singles(bench)?;
    search.forward()?;
    search.backward()?;
    search.polish()?;
    Ok(search.conclude())
}

/// The state of the model search over sets of candidates, which every stage of `run` reads
/// and moves on. A model is a list of effects (in the order they joined it); the search
/// knows nothing of an effect but its row (`Effect`: id, parameters, starts, neutral values).
struct Search<'b, B: Bench> {
    bench: &'b B,
    plan: Plan,
    baseline: Fitted<B::Effect>,
    /// Each candidate alone against the baseline, best first (the candidates table).
    candidates: Vec<Candidate<B::Effect>>,
    /// The candidates in the table's order: the order extensions are tried in.
    pool: Vec<B::Effect>,
    /// The model the search holds: first the baseline, at the end the final model.
    current: Fitted<B::Effect>,
    /// The models fitted for the next forward step, judged against `current`: first the
    /// candidates alone, then the extensions of `current`.
    tried: Vec<Fitted<B::Effect>>,
    /// Every model fitted so far, in the order fitted: the backward check reuses those that
    /// converged.
    history: Vec<Fitted<B::Effect>>,
    /// Per effect of the checked final model, in its order: the final model without it.
    without: Vec<Tested>,
    /// Other sets of effects that explain the recording as well as `current`.
    alternatives: Vec<String>,
    steps: Vec<Step>,
}

impl<'b, B: Bench> Search<'b, B> {
    /// Stages "baseline" and "single candidates": the baseline, each candidate alone on it
    /// (from the baseline's locals, or fitted alongside it, as the plan says) and the
    /// candidates table, each judged against the baseline.
    fn baseline_and_singles(bench: &'b B) -> Result<Self, String> {
        let plan = bench.plan();
        let guess = bench.guess_locals(Part::Train);
        let singles_models: Vec<Vec<B::Effect>> = B::Effect::ALL.iter().map(|&e| vec![e]).collect();
        let (baseline, singles) = if plan.candidates_from_baseline {
            let fit = fit_from_starts(bench, &[], None, &guess, &plan.lm)?;
            let converged = fit.iterations < plan.lm.max_iterations;
            let baseline = Fitted { effects: vec![], tested: test(bench, &[], fit)?, converged };
            let singles = fit_all(bench, &singles_models, None, &baseline.tested.train.locals, plan.refined)?;
            (baseline, singles)
        } else {
            let mut all = fit_all(bench, &[vec![]].into_iter().chain(singles_models.iter().cloned()).collect::<Vec<_>>(), None, &guess, plan.refined)?;
            (all.remove(0), all)
        };
        let misfit = B::RULE.misfit(misfit_of(singles.iter().chain(std::iter::once(&baseline))));
        let mut candidates: Vec<Candidate<B::Effect>> = singles
            .iter()
            .map(|f| {
                let judged = judge(bench, f, &baseline, misfit);
                let estimate = f.estimates(bench).remove(0);
                Candidate {
                    effect: f.effects[0],
                    tested: f.tested.clone(),
                    evidence: judged.evidence,
                    params: estimate.params,
                    ci95: estimate.ci95,
                    worse: judged.worse,
                    significant: judged.accepted,
                }
            })
            .collect();
        candidates.sort_by(|a, b| B::RULE.rank_key(&a.evidence).total_cmp(&B::RULE.rank_key(&b.evidence)));
        Ok(Search {
            bench,
            plan,
            steps: vec![Step { model: "baseline".into(), heldout_chi2_per_value: baseline.tested.chi2().per_value()[1], kept: true, note: String::new() }],
            pool: candidates.iter().map(|c| c.effect).collect(),
            current: baseline.clone(),
            history: singles.clone(),
            tried: singles,
            baseline,
            candidates,
            without: vec![],
            alternatives: vec![],
        })
    }

    /// The model explains the recording with no nuisance at its bound: nothing left to add.
    fn settled(&self, model: &Fitted<B::Effect>) -> bool {
        explains(self.bench, &model.tested) && !self.bench.nuisance_at_bound(model.tested.nuisance(self.bench.nuisance_names().len()))
    }

    /// `model` with each candidate it does not hold added, in the pool's order.
    fn extensions(&self, model: &Fitted<B::Effect>) -> Vec<Vec<B::Effect>> {
        self.pool.iter().filter(|e| !model.effects.contains(e)).map(|&e| [model.effects.clone(), vec![e]].concat()).collect()
    }

    /// Stage "forward selection": from the baseline, the current model is extended by one
    /// effect a step until it is settled, nothing promising is left or it holds the plan's
    /// most effects. Every candidate is tried at every step (an effect that does harm alone
    /// may be needed next to another), and the forward steps do not ask that no signal gets
    /// worse: the backward check asks it of the final model.
    fn forward(&mut self) -> Result<(), String> {
        while self.current.effects.len() < self.plan.max_effects && !self.settled(&self.current) {
            if !self.current.effects.is_empty() {
                let extensions = self.extensions(&self.current);
                if extensions.is_empty() {
                    break;
                }
                // Only the most promising extension is fitted to convergence: the others need
                // only show they are not better.
                self.tried = fit_all(self.bench, &extensions, Some(&self.current), &self.current.tested.train.locals, 1)?;
                self.history.extend(self.tried.iter().cloned());
            }
            if !self.forward_step()? {
                break;
            }
        }
        Ok(())
    }

    /// One forward step over the models `tried` (and, from the baseline, the look-ahead's
    /// pairs): of the promising ones, the one with the lowest held-out chi-square becomes the
    /// current model. False when none is promising.
    fn forward_step(&mut self) -> Result<bool, String> {
        let bench = self.bench;
        let tried = std::mem::take(&mut self.tried);
        let misfit = B::RULE.misfit(misfit_of(tried.iter().chain(std::iter::once(&self.current))));
        let mut judged: Vec<(Fitted<B::Effect>, Judged)> = tried.into_iter().map(|f| {
            let j = judge(bench, &f, &self.current, misfit);
            (f, j)
        }).collect();
        if let Some(seed) = self.look_ahead_seed(&judged) {
            let pairs = fit_all(bench, &self.extensions(&seed), Some(&seed), &seed.tested.train.locals, 1)?;
            self.history.extend(pairs.iter().cloned());
            judged.extend(pairs.into_iter().map(|f| {
                let j = judge(bench, &f, &self.current, misfit);
                (f, j)
            }));
        }
        let mut accepted: Vec<(Fitted<B::Effect>, Judged)> = vec![];
        for (f, judged) in judged {
            self.steps.push(Step {
                model: f.ids(),
                heldout_chi2_per_value: f.tested.chi2().per_value()[1],
                kept: false,
                note: match (judged.promising, judged.worse.is_empty()) {
                    (true, true) => String::new(),
                    (true, false) => format!("makes {} worse on held-out data (on its own)", judged.worse.join(", ")),
                    (false, _) => "not significant, or its interval holds no effect".into(),
                },
            });
            if judged.promising {
                accepted.push((f, judged));
            }
        }
        accepted.sort_by(|a, b| a.0.tested.heldout.chi2.total_cmp(&b.0.tested.heldout.chi2));
        let Some((best, best_judged)) = accepted.first() else { return Ok(false) };
        self.alternatives = accepted[1..]
            .iter()
            .filter(|(f, j)| j.accepted && explains(self.bench, &f.tested) && B::RULE.ambiguous_within.is_none_or(|m| j.evidence.delta_bic - best_judged.evidence.delta_bic < m))
            .map(|(f, _)| f.ids())
            .collect();
        if let Some(s) = self.steps.iter_mut().rev().find(|s| s.model == best.ids()) {
            s.kept = true;
        }
        self.current = best.clone();
        Ok(true)
    }

    /// Look-ahead: two effects may each worsen the held-out fit alone and remove the mismatch
    /// together. When no model of the first step is promising, the one that fits the training
    /// part best (better than the baseline) is extended once more and its pairs judged
    /// against the baseline (later steps already hold an effect that helped).
    fn look_ahead_seed(&self, judged: &[(Fitted<B::Effect>, Judged)]) -> Option<Fitted<B::Effect>> {
        if !self.current.effects.is_empty() || judged.iter().any(|(_, j)| j.promising) {
            return None;
        }
        judged
            .iter()
            .map(|(f, _)| f)
            .filter(|f| f.tested.train.chi2 < self.current.tested.train.chi2)
            .min_by(|a, b| a.tested.train.chi2.total_cmp(&b.tested.train.chi2))
            .cloned()
    }

    /// Stage "backward check": each effect of the current model must still be accepted
    /// against the model without it (refitted, or taken from the search where it converged),
    /// with no held-out signal worse for it; one that is not is dropped and the check repeats.
    /// The models without each effect are kept: they say what each effect explains, and where.
    fn backward(&mut self) -> Result<(), String> {
        let bench = self.bench;
        self.history.push(self.baseline.clone());
        loop {
            self.without = vec![];
            if self.current.effects.is_empty() {
                return Ok(());
            }
            let current = &self.current;
            let reduced: Vec<Vec<B::Effect>> = (0..current.effects.len()).map(|i| current.effects.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, &e)| e).collect()).collect();
            let known: Vec<Option<Fitted<B::Effect>>> =
                reduced.iter().map(|r| self.history.iter().find(|h| (h.converged || h.effects.is_empty()) && same_set(&h.effects, r)).cloned()).collect();
            let missing: Vec<Vec<B::Effect>> = reduced.iter().zip(&known).filter(|(_, k)| k.is_none()).map(|(r, _)| r.clone()).collect();
            let mut fitted = fit_all(bench, &missing, Some(current), &current.tested.train.locals, missing.len())?.into_iter();
            self.history.extend(fitted.clone());
            let fits: Vec<Fitted<B::Effect>> = known.into_iter().map(|k| k.unwrap_or_else(|| fitted.next().expect("one fit per missing model"))).collect();
            let misfit = B::RULE.misfit(misfit_of(fits.iter().chain(std::iter::once(&self.current))));
            match fits.iter().position(|f| !judge(bench, &self.current, f, misfit).accepted) {
                Some(i) => {
                    self.steps.push(Step { model: fits[i].ids(), heldout_chi2_per_value: fits[i].tested.chi2().per_value()[1], kept: true, note: format!("{} no longer needed", self.current.effects[i].id()) });
                    self.current = fits[i].clone();
                    self.alternatives.clear();
                }
                None => {
                    self.without = fits.into_iter().map(|f| f.tested).collect();
                    return Ok(());
                }
            }
        }
    }

    /// Stage "polish": the search compares models by chi-squares its stopping rule knows well
    /// enough; the final model's values, intervals and nuisance are reported, so it is fitted
    /// on to the strict rule (a nuisance creeping towards its bound reaches it).
    fn polish(&mut self) -> Result<(), String> {
        let strict = self.plan.lm.strict();
        let current = &self.current;
        let polished = minimise(&self.bench.model(&current.effects, Part::Train), current.tested.train.globals.clone(), current.tested.train.locals.clone(), true, &strict)?;
        if polished.chi2 < current.tested.train.chi2 {
            let effects = current.effects.clone();
            self.current = Fitted { converged: polished.iterations < strict.max_iterations, tested: test(self.bench, &effects, polished)?, effects };
        }
        Ok(())
    }

    /// Stage "verdict": nothing only when the baseline explains the recording and no
    /// candidate is significant; the final model's effects when it explains it.
    fn verdict(&self) -> Verdict {
        if self.current.effects.is_empty() {
            if explains(self.bench, &self.baseline.tested) && !self.candidates.iter().any(|c| c.significant) { Verdict::Nothing } else { Verdict::Unexplained }
        } else if explains(self.bench, &self.current.tested) {
            Verdict::Named
        } else {
            Verdict::Unexplained
        }
    }

    /// The outcome: the verdict, the final model's effects most important first (the one
    /// whose removal costs the held-out fit most), and the traces.
    fn conclude(self) -> Outcome<B::Effect> {
        let (bench, current) = (self.bench, &self.current);
        let verdict = self.verdict();
        let mut order: Vec<usize> = (0..current.effects.len()).collect();
        order.sort_by(|&a, &b| self.without[b].heldout.chi2.total_cmp(&self.without[a].heldout.chi2));
        let all_estimates = current.estimates(bench);
        let effects = order.iter().map(|&i| all_estimates[i].clone()).collect();
        let without = order.iter().map(|&i| self.without[i].clone()).collect();
        let n = bench.time().len();
        let baseline_pred = predictions(bench, &[], &self.baseline.tested);
        let best_pred = if current.effects.is_empty() { vec![vec![f64::NAN; n]; bench.signals().len()] } else { predictions(bench, &current.effects, &current.tested) };
        let traces = Traces {
            time: bench.time().to_vec(),
            signals: bench
                .signals()
                .iter()
                .zip(baseline_pred.into_iter().zip(best_pred))
                .map(|(s, (baseline, best))| Trace { name: s.name.to_string(), measured: s.values.clone(), baseline, best })
                .collect(),
        };
        Outcome {
            noise: bench.signals().iter().map(|s| (s.name.to_string(), s.sigma)).collect(),
            split_time: bench.time()[bench.split()],
            baseline: self.baseline.tested,
            candidates: self.candidates,
            model: self.current,
            effects,
            without,
            verdict,
            alternatives: self.alternatives,
            steps: self.steps,
            traces,
        }
    }
}

/// Window-wise predictions of a tested model over both parts.
pub fn predictions<B: Bench>(bench: &B, effects: &[B::Effect], tested: &Tested) -> Vec<Vec<f64>> {
    let mut out = bench.predict(&bench.model(effects, Part::Train), &tested.train);
    let heldout = bench.predict(&bench.model(effects, Part::Heldout), &tested.heldout);
    for (o, h) in out.iter_mut().zip(heldout) {
        for (v, hv) in o.iter_mut().zip(h) {
            if hv.is_finite() {
                *v = hv;
            }
        }
    }
    out
}
