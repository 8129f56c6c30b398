//! Diagnosis of the pressure servovalve from blocked-port pressure-gain recordings: the
//! bench of seed 000 Fig. 11 (the valve on dead volumes, its current swept and stepped,
//! both outlet pressures recorded), as a bench of the diagnosis pipeline. Nothing in a
//! recording names what is missing.
//!
//! Every model, the baseline included, fits the bench's compliance (dead volume over bulk
//! modulus, known to some 10 %) as a nuisance; each candidate adds one physical parameter.
//! A model is one simulation of the whole recording from the valve's steady state: one
//! block of residuals without locals.

pub mod effects;
pub mod generator;
pub mod report;

use super::evidence::{Rank, Reference, Rule};
use super::locate::spans;
use super::pipeline::{self, measure, Bench, Effect as _, Outcome, Part, Plan, Signal, Traces, MAX_EFFECTS, TRAIN_FRACTION, UNEXPLAINED};
use super::recording_reader::GainRecording;
use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::joints::blocked_ports::{self, BlockedPorts, HeldBench};
use crate::joints::Assembly;
use crate::least_squares::{Block, LeastSquares, Options, Solution, Stop};
use crate::valve_study::analysis::{null_state, steady_state};
use crate::physics::pressure_valve::{self as model, PvInputs, P_1, P_2};
use crate::physics::pressure_valve::{maestro_chamber_volume, PvParams};
use effects::ValveEffect;
use nalgebra::DMatrix;
use serde::Serialize;
use std::collections::BTreeMap;

/// The preset name that selects this diagnosis and its recordings on the command line.
pub const VALVE_PRESET: &str = "cea_pressure_valve";
/// Dead volume on each outlet of the bench: 75 % of a Maestro chamber (seed Fig. 12's largest).
pub const BENCH_DEAD_VOLUME_FRACTION: f64 = 0.75;
/// The one NRMSE the results give: of p_1 - p_2, over the range of the measured one.
const DP: &str = "p_1 - p_2";

/// The design valve on the bench's dead volumes.
pub fn bench_valve() -> PvParams {
    PvParams { v_dead: BENCH_DEAD_VOLUME_FRACTION * maestro_chamber_volume(), ..PvParams::design() }
}

/// Bounds of the compliance nuisance: dead volume over bulk modulus, relative to nominal.
const COMPLIANCE_BOUNDS: [f64; 2] = [0.8, 1.25];

pub(super) fn with_compliance(p: &PvParams, scale: f64) -> PvParams {
    PvParams { v_dead: p.v_dead * scale, ..p.clone() }
}

/// Residuals and predictions are taken every STRIDE-th sample: 250 Hz still resolves the
/// bench's 47 Hz pressure mode, and the integrator need not stop at every sample.
pub const STRIDE: usize = 4;
/// Integration tolerance of the fits; the rig is simulated tighter.
const FIT_RTOL: f64 = 1e-5;
pub(super) const RIG_RTOL: f64 = 1e-8;

/// The bench run on a recording, as an autonomous ODE: the valve's eight states and time,
/// the recorded current interpolated linearly between samples (the rig's command is
/// continuous; a step is a jump within one sample).
struct RecordedCurrent<'a> {
    bench: HeldBench<'a>,
    t0: f64,
    dt: f64,
    current_ma: &'a [f64],
}

impl RecordedCurrent<'_> {
    /// The current [A] at `t` and its rate [A/s].
    fn current(&self, t: f64) -> (f64, f64) {
        let x = ((t - self.t0) / self.dt).max(0.0);
        let k = (x.floor() as usize).min(self.current_ma.len() - 1);
        let next = self.current_ma[(k + 1).min(self.current_ma.len() - 1)];
        let frac = (x - k as f64).clamp(0.0, 1.0);
        ((self.current_ma[k] + frac * (next - self.current_ma[k])) * 1e-3, (next - self.current_ma[k]) / self.dt * 1e-3)
    }

    fn held(&self, t: f64) -> HeldBench<'_> {
        self.bench.holding(PvInputs { current: self.current(t).0, f_ext: 0.0 })
    }

    fn scales(&self) -> [f64; model::N + 1] {
        let s = model::state_scales(self.bench.params());
        let mut out = [self.dt; model::N + 1];
        out[..model::N].copy_from_slice(&s);
        out
    }
}

fn valve_states(y: &[f64; model::N + 1]) -> model::State {
    y[..model::N].try_into().expect("valve states")
}

impl OdeSystem<{ model::N + 1 }> for RecordedCurrent<'_> {
    fn rhs(&self, y: &[f64; model::N + 1]) -> [f64; model::N + 1] {
        let f = BlockedPorts::rhs_prepared(&self.held(y[model::N]), &valve_states(y));
        let mut out = [1.0; model::N + 1];
        out[..model::N].copy_from_slice(&f);
        out
    }
    /// The bench's analytic Jacobian; time drives the current, which enters the flapper alone.
    fn jacobian(&self, y: &[f64; model::N + 1]) -> [[f64; model::N + 1]; model::N + 1] {
        let valve = blocked_ports::jacobian(&self.bench, &valve_states(y));
        let mut jac = [[0.0; model::N + 1]; model::N + 1];
        for (row, valve_row) in jac.iter_mut().zip(valve) {
            row[..model::N].copy_from_slice(&valve_row);
        }
        let input = model::input_column(self.bench.params());
        let rate = self.current(y[model::N]).1;
        for (row, b) in jac.iter_mut().zip(input) {
            row[model::N] = b * rate;
        }
        jac
    }
    fn project(&self, y: &mut [f64; model::N + 1]) {
        let mut valve = valve_states(y);
        self.bench.project(&mut valve);
        y[..model::N].copy_from_slice(&valve);
    }
}

/// Predicted outlet pressures at every `stride`-th sample of the recorded current, from the
/// valve's steady state at the first sample's current.
pub fn simulate_outlets(valve: &PvParams, rec: &GainRecording, stride: usize, rtol: f64) -> Result<[Vec<f64>; 2], String> {
    let y0 = steady_state(valve, PvInputs { current: rec.current_ma[0] * 1e-3, f_ext: 0.0 }, null_state(valve)?, 0.1)?;
    let bench = RecordedCurrent { bench: HeldBench::new(valve, PvInputs::default()), t0: rec.time[0], dt: rec.dt(), current_ma: &rec.current_ma };
    let mut y = [rec.time[0]; model::N + 1];
    y[..model::N].copy_from_slice(&y0);
    let atol = bench.scales().map(|v| v * rtol * 0.1);
    let tol = Tolerances { rtol, atol };
    let mut state = IntegratorState { t: rec.time[0], y, h: 1e-5 };
    let mut stats = Stats::default();
    let mut out = [vec![], vec![]];
    for k in (0..rec.time.len()).step_by(stride) {
        integrate_to(&bench, &mut state, rec.time[k], &tol, &mut stats).map_err(|e| format!("bench simulation: {e}"))?;
        out[0].push(state.y[P_1]);
        out[1].push(state.y[P_2]);
    }
    Ok(out)
}

/// The bench with its recording, at every STRIDE-th sample.
pub struct ValveBench<'a> {
    rec: &'a GainRecording,
    base: PvParams,
    signals: Vec<Signal>,
    time: Vec<f64>,
    current: Vec<f64>,
    split: usize,
}

/// A model of the bench: the baseline with a set of candidates, compared on one part.
pub struct ValveModel<'a> {
    bench: &'a ValveBench<'a>,
    effects: Vec<ValveEffect>,
    part: Part,
}

impl ValveModel<'_> {
    fn valve(&self, g: &[f64]) -> PvParams {
        let p = with_compliance(&self.bench.base, g[0]);
        self.effects.iter().zip(&g[1..]).fold(p, |p, (e, &value)| e.applied(&p, value))
    }

    fn bounds(&self) -> Vec<[f64; 2]> {
        let mut b = vec![COMPLIANCE_BOUNDS];
        b.extend(self.effects.iter().map(|e| [e.param().lower, e.param().upper]));
        b
    }

    fn range(&self) -> std::ops::Range<usize> {
        match self.part {
            Part::Train => 0..self.bench.split,
            Part::Heldout => self.bench.split..self.bench.time.len(),
        }
    }

    fn prediction(&self, g: &[f64]) -> Result<[Vec<f64>; 2], String> {
        simulate_outlets(&self.valve(g), self.bench.rec, STRIDE, FIT_RTOL)
    }
}

impl LeastSquares for ValveModel<'_> {
    /// Both outlet pressures over their noise, sample by sample, on the model's part.
    fn residuals(&self, g: &[f64], _: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        let pred = self.prediction(g)?;
        let signals = &self.bench.signals;
        Ok(vec![self.range().flat_map(|k| (0..2).map(|s| (pred[s][k] - signals[s].values[k]) / signals[s].sigma).collect::<Vec<f64>>()).collect()])
    }

    /// Forward differences of 1e-4 of each bound span, backwards at the upper bound.
    fn linearise(&self, g: &[f64], l: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let n = r[0].len();
        let bounds = self.bounds();
        let columns = if free_globals { g.len() } else { 0 };
        let mut jg = DMatrix::zeros(n, columns);
        for j in 0..columns {
            let mut h = 1e-4 * (bounds[j][1] - bounds[j][0]);
            if g[j] + h > bounds[j][1] {
                h = -h;
            }
            let mut t = g.to_vec();
            t[j] += h;
            let rt = self.residuals(&t, l)?;
            for i in 0..n {
                jg[(i, j)] = (rt[0][i] - r[0][i]) / h;
            }
        }
        Ok(vec![Block { r: r[0].clone(), jl: DMatrix::zeros(n, 0), jg }])
    }

    fn bound(&self, g: &mut [f64]) {
        for (v, b) in g.iter_mut().zip(self.bounds()) {
            *v = v.clamp(b[0], b[1]);
        }
    }
}

impl<'a> ValveBench<'a> {
    /// Stages 1 and 2: a recording read and checked (`GainRecording::read`) on `base` with the
    /// recorded supply, its noise (from every sample).
    pub fn new(rec: &'a GainRecording, base: &PvParams) -> Result<ValveBench<'a>, String> {
        let mut base = base.clone();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        if let Some(p_s) = &rec.p_s {
            base.p_s = mean(p_s);
        }
        if let Some(p_t) = &rec.p_t {
            base.p_t = mean(p_t);
        }
        base.validate()?;
        let strided = |v: &[f64]| v.iter().step_by(STRIDE).copied().collect::<Vec<f64>>();
        let signal = |name, values: &[f64]| Signal { values: strided(values), ..measure(name, values, 1.0) };
        let time = strided(&rec.time);
        let split = (time.len() as f64 * TRAIN_FRACTION) as usize;
        Ok(ValveBench { rec, base, signals: vec![signal("p_1", &rec.p_1), signal("p_2", &rec.p_2)], current: strided(&rec.current_ma), time, split })
    }

    /// Sensor noise of p_1 - p_2.
    fn sigma_dp(&self) -> f64 {
        (self.signals[0].sigma.powi(2) + self.signals[1].sigma.powi(2)).sqrt()
    }
}

impl Bench for ValveBench<'_> {
    type Effect = ValveEffect;
    type Model<'b>
        = ValveModel<'b>
    where
        Self: 'b;
    /// A model explains a recording when what it leaves is the sensor noise: with the right
    /// model the generated recordings leave chi-square per value 0.97-1.02 fitted and 1.0-1.2
    /// held out (the noise estimate and the step transients).
    const RULE: Rule = Rule {
        reference: Reference::Total,
        misfit_inflation: true,
        explained: Some([1.1, 1.5]),
        ambiguous_within: Some(10.0),
        rank: Rank::DeltaBic,
        ..Rule::DEFAULT
    };

    /// Every model fitted to convergence from each start, two at a time.
    fn plan(&self) -> Plan {
        let lm = Options { max_iterations: 12, lambda: 1e-3, lambda_down: 0.3, lambda_min: 1e-7, tries: 6, stop: Stop::Relative(1e-7) };
        Plan { lm, screening_iterations: lm.max_iterations, refined: 0, threads: 2, candidates_from_baseline: false, max_effects: MAX_EFFECTS }
    }

    fn signals(&self) -> &[Signal] {
        &self.signals
    }

    fn time(&self) -> &[f64] {
        &self.time
    }

    fn split(&self) -> usize {
        self.split
    }

    fn nuisance_names(&self) -> Vec<&'static str> {
        vec!["compliance_scale"]
    }

    fn model(&self, effects: &[ValveEffect], part: Part) -> ValveModel<'_> {
        ValveModel { bench: self, effects: effects.to_vec(), part }
    }

    fn nominal(&self) -> Vec<f64> {
        vec![1.0]
    }

    fn base(&self) -> &PvParams {
        &self.base
    }

    fn nuisance_at_bound(&self, nuisance: &[f64]) -> bool {
        COMPLIANCE_BOUNDS.iter().any(|b| (nuisance[0] - b).abs() <= 1e-6)
    }

    fn guess_locals(&self, _: Part) -> Vec<Vec<f64>> {
        vec![vec![]]
    }

    fn predict(&self, model: &ValveModel<'_>, solution: &Solution) -> Vec<Vec<f64>> {
        let mut out = vec![vec![f64::NAN; self.time.len()]; 2];
        if let Ok(pred) = model.prediction(&solution.globals) {
            for k in model.range() {
                for s in 0..2 {
                    out[s][k] = pred[s][k];
                }
            }
        }
        out
    }

    /// Of p_1 - p_2 over the range of the measured one on the held-out part.
    fn nrmse(&self, residuals: &[Vec<f64>]) -> BTreeMap<String, f64> {
        let [s1, s2] = [self.signals[0].sigma, self.signals[1].sigma];
        let error: Vec<f64> = residuals[0].chunks(2).map(|r| r[0] * s1 - r[1] * s2).collect();
        let measured = &dp(&self.signals[0].values, &self.signals[1].values)[self.split..];
        let (lo, hi) = measured.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
        let rms = (error.iter().map(|e| e * e).sum::<f64>() / error.len() as f64).sqrt();
        BTreeMap::from([(DP.to_string(), rms / (hi - lo).max(1e-9))])
    }
}

fn dp(p_1: &[f64], p_2: &[f64]) -> Vec<f64> {
    p_1.iter().zip(p_2).map(|(a, b)| a - b).collect()
}

/// Samples where the baseline's p_1 - p_2 error, averaged over 7 samples (28 ms), exceeds 3
/// noise sigmas of that average.
fn missed(error: &[f64], sigma_dp: f64) -> Vec<bool> {
    const HALF: usize = 3;
    let n = error.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(HALF), (k + HALF + 1).min(n));
            let mean = error[a..b].iter().sum::<f64>() / (b - a) as f64;
            mean.abs() > 3.0 * sigma_dp / ((b - a) as f64).sqrt()
        })
        .collect()
}

/// One candidate as the result lists it: an effect of the final model (values from the joint
/// fit, evidence against the model without it) or a candidate alone on the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct ValveFinding {
    pub effect: &'static str,
    pub in_model: bool,
    pub significant: bool,
    pub param: &'static str,
    pub unit: &'static str,
    pub value: f64,
    pub ci95: [f64; 2],
    pub compliance_scale: f64,
    pub delta_bic: f64,
    pub heldout_chi2_ratio: f64,
    /// Chi-square per value after the fit, on the fitted and on the held-out part (noise: 1).
    pub chi2_per_value: [f64; 2],
    pub heldout_nrmse_before: f64,
    pub heldout_nrmse_after: f64,
}

/// RMS prediction error of the baseline in one operating regime.
#[derive(Debug, Clone, Serialize)]
pub struct RegimeError {
    pub regime: &'static str,
    pub samples: usize,
    /// RMS error of p_1 - p_2 over the sensor noise of p_1 - p_2.
    pub rms_over_noise: f64,
}

#[derive(Debug, Clone, Serialize)]
pub struct ValveDiagnosis {
    /// The missing physics (ids joined by "+"), "none", or "unexplained" when a mismatch
    /// remains that no set of candidates removes.
    pub verdict: String,
    /// The effects of the final model, most important first (named or not).
    pub effects: Vec<&'static str>,
    /// Held-out chi-square per value of p_1 and p_2 after the final model (noise: 1).
    pub remaining: BTreeMap<String, f64>,
    pub warnings: Vec<String>,
    /// Other sets of effects that explain the recording about as well (delta BIC within 10).
    pub alternatives: Vec<String>,
    pub findings: Vec<ValveFinding>,
    /// [start, end] of the time windows where the baseline misses by more than 3 noise sigmas.
    pub mismatch_windows: Vec<[f64; 2]>,
    pub regimes: Vec<RegimeError>,
    pub noise_pa: [f64; 2],
    /// Chi-square per value of the baseline on the fitted and the held-out part (noise: 1).
    pub baseline_chi2_per_value: [f64; 2],
    pub split_time: f64,
    #[serde(skip)]
    pub summary: String,
    #[serde(skip)]
    pub traces: Traces,
    /// The current at the traces' samples [mA].
    #[serde(skip)]
    pub current_ma: Vec<f64>,
}

/// `current` and `error` at every STRIDE-th sample.
fn regimes(current: &[f64], error: &[f64], sigma_dp: f64) -> Vec<RegimeError> {
    let n = error.len();
    let after_step = 50 / STRIDE;
    let step_near = |k: usize| (k.saturating_sub(after_step)..k.min(n - 1)).any(|j| (current[j + 1] - current[j]).abs() > 0.5);
    let classes: [(&'static str, Box<dyn Fn(usize) -> bool>); 4] = [
        ("transient (50 ms after a current step)", Box::new(|k| step_near(k))),
        ("near null (|i| < 1 mA)", Box::new(|k| !step_near(k) && current[k].abs() < 1.0)),
        ("mid range (1 <= |i| < 8 mA)", Box::new(|k| !step_near(k) && (1.0..8.0).contains(&current[k].abs()))),
        ("high current (|i| >= 8 mA)", Box::new(|k| !step_near(k) && current[k].abs() >= 8.0)),
    ];
    classes
        .iter()
        .map(|(name, member)| {
            let idx: Vec<usize> = (0..n).filter(|&k| member(k)).collect();
            let ms = if idx.is_empty() { 0.0 } else { idx.iter().map(|&k| error[k] * error[k]).sum::<f64>() / idx.len() as f64 };
            RegimeError { regime: name, samples: idx.len(), rms_over_noise: ms.sqrt() / sigma_dp }
        })
        .collect()
}

/// Diagnoses a blocked-port recording against `base` (the bench valve unless told otherwise).
pub fn diagnose_valve(rec: &GainRecording, base: &PvParams) -> Result<ValveDiagnosis, String> {
    let bench = ValveBench::new(rec, base)?;
    let outcome = pipeline::run(&bench)?;
    Ok(bench.conclude(outcome))
}

impl ValveBench<'_> {
    /// Stages 6 and 7: where the baseline misses (windows of at least 20 ms, merged across
    /// 50 ms), its error by regime, and the result.
    fn conclude(&self, outcome: Outcome<ValveEffect>) -> ValveDiagnosis {
        let traces = &outcome.traces;
        let measured_dp = dp(&traces.signals[0].measured, &traces.signals[1].measured);
        let error: Vec<f64> = dp(&traces.signals[0].baseline, &traces.signals[1].baseline).iter().zip(&measured_dp).map(|(p, m)| p - m).collect();
        let sigma_dp = self.sigma_dp();
        let mismatch_windows = spans(&self.time, &missed(&error, sigma_dp), 0.05, 0.02).into_iter().map(|(a, b)| [self.time[a], self.time[b - 1]]).collect();
        let baseline = &outcome.baseline;
        let model = &outcome.model;
        let mut findings: Vec<ValveFinding> = outcome
            .effects
            .iter()
            .zip(&outcome.without)
            .map(|(estimate, without)| {
                let p = estimate.effect.param();
                let evidence = Self::RULE.weigh(model.tested.chi2(), without.chi2(), 1, 1.0);
                ValveFinding {
                    effect: estimate.effect.id(),
                    in_model: true,
                    significant: true,
                    param: p.name,
                    unit: p.unit,
                    value: estimate.params[p.name],
                    ci95: estimate.ci95[p.name],
                    compliance_scale: model.tested.nuisance(1)[0],
                    delta_bic: evidence.delta_bic,
                    heldout_chi2_ratio: evidence.heldout_ratio,
                    chi2_per_value: evidence.chi2_per_value,
                    heldout_nrmse_before: without.nrmse[DP],
                    heldout_nrmse_after: model.tested.nrmse[DP],
                }
            })
            .collect();
        findings.extend(outcome.candidates.iter().filter(|c| !model.effects.contains(&c.effect)).map(|c| {
            let p = c.effect.param();
            ValveFinding {
                effect: c.effect.id(),
                in_model: false,
                significant: c.significant,
                param: p.name,
                unit: p.unit,
                value: c.params[p.name],
                ci95: c.ci95[p.name],
                compliance_scale: c.tested.nuisance(1)[0],
                delta_bic: c.evidence.delta_bic,
                heldout_chi2_ratio: c.evidence.heldout_ratio,
                chi2_per_value: c.evidence.chi2_per_value,
                heldout_nrmse_before: baseline.nrmse[DP],
                heldout_nrmse_after: c.tested.nrmse[DP],
            }
        }));
        let compliance = model.tested.nuisance(1)[0];
        let at_bound = self.nuisance_at_bound(&[compliance]);
        let warnings: Vec<String> = at_bound
            .then(|| format!("the bench compliance scale x{compliance:.3} is at the end of its range [{}, {}]: is the dead volume (bench.V_dead) right?", COMPLIANCE_BOUNDS[0], COMPLIANCE_BOUNDS[1]))
            .into_iter()
            .collect();
        let verdict = if at_bound { UNEXPLAINED.to_string() } else { outcome.verdict_id() };
        let n_train = baseline.train.n_residuals() as f64;
        let n_heldout = baseline.heldout.n_residuals() as f64;
        let mut diagnosis = ValveDiagnosis {
            alternatives: if verdict == UNEXPLAINED { vec![] } else { outcome.alternatives.clone() },
            effects: outcome.effects.iter().map(|e| e.effect.id()).collect(),
            remaining: outcome.remaining(&self.signals),
            warnings,
            verdict,
            findings,
            mismatch_windows,
            regimes: regimes(&self.current, &error, sigma_dp),
            noise_pa: [self.signals[0].sigma, self.signals[1].sigma],
            baseline_chi2_per_value: [baseline.train.chi2 / n_train, baseline.heldout.chi2 / n_heldout],
            split_time: outcome.split_time,
            summary: String::new(),
            traces: outcome.traces,
            current_ma: self.current.clone(),
        };
        diagnosis.summary = in_words(&diagnosis);
        diagnosis
    }
}

/// The diagnosis in words.
pub fn in_words(d: &ValveDiagnosis) -> String {
    let mut s = String::new();
    let windows: f64 = d.mismatch_windows.iter().map(|w| w[1] - w[0]).sum();
    s += &format!(
        "Where: {} window(s), {windows:.1} s in all, where the baseline's p_1 - p_2 misses by more than 3 noise sigmas; baseline chi2 per value {:.2} fitted, {:.2} held out (noise alone: 1).\n",
        d.mismatch_windows.len(),
        d.baseline_chi2_per_value[0],
        d.baseline_chi2_per_value[1]
    );
    s += "Baseline error of p_1 - p_2 by regime (RMS / noise):";
    for r in &d.regimes {
        s += &format!(" {} {:.1} ({} samples);", r.regime, r.rms_over_noise, r.samples);
    }
    s += "\n";
    for w in &d.warnings {
        s += &format!("Warning: {w}\n");
    }
    let in_model: Vec<&ValveFinding> = d.findings.iter().filter(|f| f.in_model).collect();
    if d.verdict == UNEXPLAINED {
        s += "Something is missing that no set of candidates explains";
        match in_model.first() {
            Some(_) => {
                let f = in_model.last().expect("an effect");
                let names: Vec<String> = in_model.iter().map(|f| format!("{} ({} = {:.4e} {})", f.effect, f.param, f.value, f.unit)).collect();
                s += &format!(
                    ": the best model, with {}, still leaves chi2 per value {:.2} fitted and {:.2} held out (noise alone: about 1). Do not read it as the cause.\n",
                    names.join(" and "),
                    f.chi2_per_value[0],
                    f.chi2_per_value[1]
                )
            }
            None => s += ": no candidate improves on the baseline.\n",
        }
        return s;
    }
    if in_model.is_empty() {
        s += "Nothing is missing: no candidate improves the fitted part and the held-out part beyond the noise.\n";
        return s;
    }
    for f in &in_model {
        let e = ValveEffect::ALL.into_iter().find(|e| e.id() == f.effect).expect("known effect");
        s += &format!("Missing physics: {} ({}).\n", f.effect, e.describe());
        s += &format!(
            "Size (95 % interval): {} = {:.4e} [{:.4e}, {:.4e}] {}; bench compliance x{:.3}.\n",
            f.param, f.value, f.ci95[0], f.ci95[1], f.unit, f.compliance_scale
        );
        s += &format!(
            "Evidence: delta BIC {:.1} on the fitted part; held-out chi2 x{:.3}, NRMSE of p_1 - p_2 {:.4} -> {:.4}; what is left is noise (chi2 per value {:.2} fitted, {:.2} held out).\n",
            f.delta_bic, f.heldout_chi2_ratio, f.heldout_nrmse_before, f.heldout_nrmse_after, f.chi2_per_value[0], f.chi2_per_value[1]
        );
    }
    for other in &d.alternatives {
        s += &format!(
            "Ambiguous: {other} explains the data almost as well as {}; this recording cannot tell them apart (their effects on a blocked-port gain curve are alike when small).\n",
            d.verdict
        );
    }
    s
}
