//! Diagnosis of the pressure servovalve from blocked-port pressure-gain recordings: the
//! bench of seed 000 Fig. 11 (the valve on dead volumes, its current swept and stepped,
//! both outlet pressures recorded). Nothing in a recording names what is missing.
//!
//! Every model, the baseline included, fits the bench's compliance (dead volume over bulk
//! modulus, known to some 10 %) as a nuisance; each candidate adds one physical parameter.
//! Fits use the first 2/3 of the recording; the rest is held out.

use super::noise::white_noise_sigma;
use super::record::{quantise, Truth, PRESSURE_FULL_SCALE, PRESSURE_NOISE, PRESSURE_QUANTUM, SAMPLE_TIME};
use crate::integrator::{integrate_to, IntegratorState, OdeSystem, Stats, Tolerances};
use crate::pressure_valve::analysis::{null_state, steady_state};
use crate::physics::pressure_valve::{self as model, PvInputs, P_1, P_2};
use crate::physics::pressure_valve::{maestro_chamber_volume, PvParams};
use super::recording::{located, read_checked, sample_interval};
use crate::table::{InputError, Table};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The preset name that selects this diagnosis and its recordings on the command line.
pub const VALVE_PRESET: &str = "cea_pressure_valve";
pub const REQUIRED: &[&str] = &["time", "i", "p_1", "p_2"];
/// The verdict when the baseline misses and no candidate leaves only noise.
pub const UNEXPLAINED: &str = "unexplained";
pub const OPTIONAL: &[&str] = &["p_S", "p_T"];
/// Dead volume on each outlet of the bench: 75 % of a Maestro chamber (seed Fig. 12's largest).
pub const BENCH_DEAD_VOLUME_FRACTION: f64 = 0.75;
const TRAIN_FRACTION: f64 = 2.0 / 3.0;
/// Evidence needed to name an effect: delta BIC below this (after the misfit inflation).
const DELTA_BIC_THRESHOLD: f64 = -10.0;
/// Held-out chi-square must fall by at least this fraction.
const HELDOUT_GAIN: f64 = 0.2;
/// A model explains a recording when what it leaves is the sensor noise: chi-square per value
/// below these on the fitted and on the held-out part. With the right model the generated
/// recordings leave 0.97-1.02 and 1.0-1.2 (the noise estimate and the step transients).
const EXPLAINED_CHI2: [f64; 2] = [1.1, 1.5];

fn explains(chi2_per_value: [f64; 2]) -> bool {
    chi2_per_value[0] < EXPLAINED_CHI2[0] && chi2_per_value[1] < EXPLAINED_CHI2[1]
}

/// The design valve on the bench's dead volumes.
pub fn bench_valve() -> PvParams {
    PvParams { v_dead: BENCH_DEAD_VOLUME_FRACTION * maestro_chamber_volume(), ..PvParams::design() }
}

/// A blocked-port recording: current [mA] and absolute outlet pressures [Pa].
#[derive(Debug, Clone)]
pub struct GainRecording {
    pub time: Vec<f64>,
    pub current_ma: Vec<f64>,
    pub p_1: Vec<f64>,
    pub p_2: Vec<f64>,
    pub p_s: Option<Vec<f64>>,
    pub p_t: Option<Vec<f64>>,
}

impl GainRecording {
    /// True when the CSV's header names a blocked-port recording (`i`, `p_1`, `p_2`).
    pub fn is_gain_recording(path: &Path) -> bool {
        use std::io::BufRead;
        let Ok(file) = std::fs::File::open(path) else { return false };
        let mut first = String::new();
        if std::io::BufReader::new(file).read_line(&mut first).is_err() {
            return false;
        }
        let header: Vec<&str> = first.split(',').map(str::trim).collect();
        ["i", "p_1", "p_2"].iter().all(|c| header.contains(c))
    }

    pub fn read(path: &Path) -> Result<GainRecording, InputError> {
        let table = read_checked(path, REQUIRED, OPTIONAL, &["p_1", "p_2", "p_S", "p_T"])?;
        let current = table.column("i").expect("required");
        if let Some((k, v)) = current.iter().copied().enumerate().find(|(_, v)| v.abs() > 100.0) {
            return Err(located(path, &table, k, "i", format!("i = {v}: the current must be in mA (|i| <= 100)")));
        }
        let time = table.column("time").expect("required");
        Ok(GainRecording {
            time,
            current_ma: current,
            p_1: table.column("p_1").expect("required"),
            p_2: table.column("p_2").expect("required"),
            p_s: table.column("p_S"),
            p_t: table.column("p_T"),
        })
    }

    fn dt(&self) -> f64 {
        sample_interval(&self.time)
    }
}

/// Physics the baseline valve model may be missing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValveEffect {
    /// Leakage from the outlets toward the pilot chambers along the feedback pistons.
    PilotLeakage,
    /// A null bias of the torque motor.
    CurrentOffset,
    /// A weaker (or stronger) torque motor than designed.
    MotorGain,
}

/// The one parameter of an effect: name, unit and bounds (the design's value is at a bound or inside).
pub struct EffectParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub lo: f64,
    pub hi: f64,
    /// A typical magnitude, for generated recordings.
    pub typical: f64,
    /// Starting points of the fit.
    pub starts: &'static [f64],
}

impl ValveEffect {
    pub const ALL: [ValveEffect; 3] = [ValveEffect::PilotLeakage, ValveEffect::CurrentOffset, ValveEffect::MotorGain];

    pub fn id(self) -> &'static str {
        match self {
            ValveEffect::PilotLeakage => "pilot_leakage",
            ValveEffect::CurrentOffset => "current_offset",
            ValveEffect::MotorGain => "torque_motor_gain",
        }
    }

    pub fn from_id(id: &str) -> Option<ValveEffect> {
        Self::ALL.into_iter().find(|e| e.id() == id)
    }

    pub fn describe(self) -> &'static str {
        match self {
            ValveEffect::PilotLeakage => "leakage from the outlets toward the pilot chambers along the feedback pistons (clearance c_fb)",
            ValveEffect::CurrentOffset => "null bias of the torque motor, a current i_0 added to the command",
            ValveEffect::MotorGain => "torque-motor force per current differs from the design (ratio k_g / k_g,design)",
        }
    }

    pub fn param(self) -> EffectParam {
        match self {
            ValveEffect::PilotLeakage => EffectParam { name: "c_fb", unit: "m", lo: 2e-6, hi: 15e-6, typical: 6.5e-6, starts: &[5e-6] },
            ValveEffect::CurrentOffset => EffectParam { name: "i_0", unit: "mA", lo: -3.0, hi: 3.0, typical: 0.5, starts: &[0.0] },
            ValveEffect::MotorGain => EffectParam { name: "k_g_ratio", unit: "1", lo: 0.3, hi: 1.5, typical: 0.8, starts: &[0.9] },
        }
    }

    /// `base` with this effect at `value`.
    pub fn apply(self, base: &PvParams, value: f64) -> PvParams {
        let mut p = base.clone();
        match self {
            ValveEffect::PilotLeakage => p.c_fb = value,
            ValveEffect::CurrentOffset => p.i_0 = value * 1e-3,
            ValveEffect::MotorGain => p.k_g *= value,
        }
        p
    }
}

/// Bounds of the compliance nuisance: dead volume over bulk modulus, relative to nominal.
const COMPLIANCE_BOUNDS: [f64; 2] = [0.8, 1.25];

fn with_compliance(p: &PvParams, scale: f64) -> PvParams {
    PvParams { v_dead: p.v_dead * scale, ..p.clone() }
}

/// Residuals and predictions are taken every STRIDE-th sample: 250 Hz still resolves the
/// bench's 47 Hz pressure mode, and the integrator need not stop at every sample.
pub const STRIDE: usize = 4;
/// Integration tolerance of the fits; the rig is simulated tighter.
const FIT_RTOL: f64 = 1e-5;
const RIG_RTOL: f64 = 1e-8;

/// The bench as an autonomous ODE: the valve's eight states and time, the recorded current
/// interpolated linearly between samples (the rig's command is continuous; a step is a
/// jump within one sample).
struct Bench<'a> {
    valve: &'a PvParams,
    t0: f64,
    dt: f64,
    current_ma: &'a [f64],
}

impl Bench<'_> {
    fn current(&self, t: f64) -> f64 {
        let x = ((t - self.t0) / self.dt).max(0.0);
        let k = (x.floor() as usize).min(self.current_ma.len() - 1);
        let next = self.current_ma[(k + 1).min(self.current_ma.len() - 1)];
        let frac = (x - k as f64).clamp(0.0, 1.0);
        (self.current_ma[k] + frac * (next - self.current_ma[k])) * 1e-3
    }

    fn scales(&self) -> [f64; model::N + 1] {
        let s = model::state_scales(self.valve);
        let mut out = [self.dt; model::N + 1];
        out[..model::N].copy_from_slice(&s);
        out
    }
}

impl OdeSystem<{ model::N + 1 }> for Bench<'_> {
    fn rhs(&self, y: &[f64; model::N + 1]) -> [f64; model::N + 1] {
        let valve_state: model::State = y[..model::N].try_into().expect("valve states");
        let f = model::rhs(self.valve, &PvInputs { current: self.current(y[model::N]), f_ext: 0.0 }, &valve_state);
        let mut out = [1.0; model::N + 1];
        out[..model::N].copy_from_slice(&f);
        out
    }
    fn jacobian(&self, y: &[f64; model::N + 1]) -> [[f64; model::N + 1]; model::N + 1] {
        model::fd_jacobian(|y| self.rhs(y), y, &self.scales(), None)
    }
    fn project(&self, y: &mut [f64; model::N + 1]) {
        for i in [model::P_R, model::P_L, P_1, P_2] {
            y[i] = y[i].max(1e3);
        }
    }
}

/// Predicted outlet pressures at every `stride`-th sample of the recorded current, from the
/// valve's steady state at the first sample's current.
pub fn predict(valve: &PvParams, rec: &GainRecording, stride: usize, rtol: f64) -> Result<[Vec<f64>; 2], String> {
    let y0 = steady_state(valve, PvInputs { current: rec.current_ma[0] * 1e-3, f_ext: 0.0 }, null_state(valve)?, 0.1)?;
    let bench = Bench { valve, t0: rec.time[0], dt: rec.dt(), current_ma: &rec.current_ma };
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

/// A fitted model: its parameters (compliance scale, then the effect's), residual chi-squares.
#[derive(Debug, Clone)]
struct ModelFit {
    theta: Vec<f64>,
    chi2_train: f64,
    chi2_heldout: f64,
    covariance: DMatrix<f64>,
    prediction: [Vec<f64>; 2],
    /// Residual lag-1 autocorrelation on the fitted part (for the interval's inflation).
    rho: f64,
}

struct Problem<'a> {
    rec: &'a GainRecording,
    base: PvParams,
    sigma: [f64; 2],
    /// The measured outlet pressures at every STRIDE-th sample.
    measured: [Vec<f64>; 2],
    /// Index (into the strided samples) of the first held-out one.
    split: usize,
}

impl Problem<'_> {
    fn valve(&self, effect: Option<ValveEffect>, theta: &[f64]) -> PvParams {
        let p = with_compliance(&self.base, theta[0]);
        match effect {
            Some(e) => e.apply(&p, theta[1]),
            None => p,
        }
    }

    fn bounds(effect: Option<ValveEffect>) -> Vec<[f64; 2]> {
        let mut b = vec![COMPLIANCE_BOUNDS];
        if let Some(e) = effect {
            let p = e.param();
            b.push([p.lo, p.hi]);
        }
        b
    }

    /// Normalised residuals of the fitted part, and the prediction.
    fn residuals(&self, effect: Option<ValveEffect>, theta: &[f64]) -> Result<(Vec<f64>, [Vec<f64>; 2]), String> {
        let pred = predict(&self.valve(effect, theta), self.rec, STRIDE, FIT_RTOL)?;
        let measured = &self.measured;
        let mut r = Vec::with_capacity(2 * self.split);
        for s in 0..2 {
            r.extend((0..self.split).map(|k| (pred[s][k] - measured[s][k]) / self.sigma[s]));
        }
        Ok((r, pred))
    }

    fn chi2_range(&self, pred: &[Vec<f64>; 2], range: std::ops::Range<usize>) -> f64 {
        let measured = &self.measured;
        (0..2).map(|s| range.clone().map(|k| ((pred[s][k] - measured[s][k]) / self.sigma[s]).powi(2)).sum::<f64>()).sum()
    }

    /// Levenberg-Marquardt from each start, forward-difference Jacobian, bounds by clamping.
    fn fit(&self, effect: Option<ValveEffect>) -> Result<ModelFit, String> {
        let bounds = Self::bounds(effect);
        let starts: Vec<Vec<f64>> = match effect {
            None => vec![vec![1.0]],
            Some(e) => e.param().starts.iter().map(|&s| vec![1.0, s]).collect(),
        };
        let mut best: Option<(Vec<f64>, f64)> = None;
        for start in starts {
            let (theta, chi2) = self.levenberg_marquardt(effect, start, &bounds)?;
            if best.as_ref().is_none_or(|b| chi2 < b.1) {
                best = Some((theta, chi2));
            }
        }
        let (theta, chi2_train) = best.expect("at least one start");
        let (r, prediction) = self.residuals(effect, &theta)?;
        let jac = self.jacobian(effect, &theta, &r, &bounds)?;
        let jtj = jac.transpose() * &jac;
        let covariance = jtj.clone().try_inverse().unwrap_or_else(|| DMatrix::from_element(theta.len(), theta.len(), f64::INFINITY));
        let chi2_heldout = self.chi2_range(&prediction, self.split..self.measured[0].len());
        let rho = {
            let num: f64 = r.windows(2).map(|w| w[0] * w[1]).sum();
            let den: f64 = r.iter().map(|v| v * v).sum();
            (num / den).clamp(0.0, 0.99)
        };
        Ok(ModelFit { theta, chi2_train, chi2_heldout, covariance, prediction, rho })
    }

    fn jacobian(&self, effect: Option<ValveEffect>, theta: &[f64], r0: &[f64], bounds: &[[f64; 2]]) -> Result<DMatrix<f64>, String> {
        let mut jac = DMatrix::zeros(r0.len(), theta.len());
        for j in 0..theta.len() {
            let span = bounds[j][1] - bounds[j][0];
            let mut h = 1e-4 * span;
            if theta[j] + h > bounds[j][1] {
                h = -h;
            }
            let mut t = theta.to_vec();
            t[j] += h;
            let (r, _) = self.residuals(effect, &t)?;
            for i in 0..r0.len() {
                jac[(i, j)] = (r[i] - r0[i]) / h;
            }
        }
        Ok(jac)
    }

    fn levenberg_marquardt(&self, effect: Option<ValveEffect>, mut theta: Vec<f64>, bounds: &[[f64; 2]]) -> Result<(Vec<f64>, f64), String> {
        let (mut r, _) = self.residuals(effect, &theta)?;
        let mut chi2: f64 = r.iter().map(|v| v * v).sum();
        let mut lambda = 1e-3;
        for _ in 0..12 {
            let jac = self.jacobian(effect, &theta, &r, bounds)?;
            let jtj = jac.transpose() * &jac;
            let g = jac.transpose() * DVector::from_column_slice(&r);
            let mut improved = false;
            for _ in 0..6 {
                let mut a = jtj.clone();
                for d in 0..theta.len() {
                    a[(d, d)] *= 1.0 + lambda;
                    a[(d, d)] += 1e-12;
                }
                let Some(step) = a.lu().solve(&(-&g)) else { break };
                let trial: Vec<f64> = theta.iter().zip(step.iter()).zip(bounds).map(|((t, s), b)| (t + s).clamp(b[0], b[1])).collect();
                let (r_trial, _) = self.residuals(effect, &trial)?;
                let chi2_trial: f64 = r_trial.iter().map(|v| v * v).sum();
                if chi2_trial < chi2 {
                    let gain = (chi2 - chi2_trial) / chi2;
                    (theta, r, chi2) = (trial, r_trial, chi2_trial);
                    lambda = (lambda * 0.3).max(1e-7);
                    improved = gain > 1e-7;
                    break;
                }
                lambda *= 10.0;
            }
            if !improved {
                break;
            }
        }
        Ok((theta, chi2))
    }
}

/// One candidate as the result lists it.
#[derive(Debug, Clone, Serialize)]
pub struct ValveFinding {
    pub effect: &'static str,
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
    /// The missing physics, "none", "A or B" when the evidence hardly separates two, or
    /// "unexplained" when a mismatch remains that no candidate removes.
    pub verdict: String,
    /// The runner-up of an "A or B" verdict.
    pub ambiguous_with: Option<String>,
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
}

/// What the report plots.
#[derive(Debug, Clone, Default)]
pub struct Traces {
    pub time: Vec<f64>,
    pub current_ma: Vec<f64>,
    pub measured_dp: Vec<f64>,
    pub baseline_dp: Vec<f64>,
    pub fitted_dp: Vec<f64>,
}

fn dp(pred: &[Vec<f64>; 2]) -> Vec<f64> {
    pred[0].iter().zip(&pred[1]).map(|(a, b)| a - b).collect()
}

fn nrmse(pred: &[f64], measured: &[f64]) -> f64 {
    let (lo, hi) = measured.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| (l.min(v), h.max(v)));
    let rms = (pred.iter().zip(measured).map(|(p, m)| (p - m).powi(2)).sum::<f64>() / pred.len() as f64).sqrt();
    rms / (hi - lo).max(1e-9)
}

/// Windows (merged, at least 20 ms) where the smoothed |error of dp| exceeds 3 noise sigmas.
fn mismatch_windows(time: &[f64], error: &[f64], sigma_dp: f64) -> Vec<[f64; 2]> {
    const HALF: usize = 3;
    let n = error.len();
    let mut flagged = vec![false; n];
    for (k, flag) in flagged.iter_mut().enumerate() {
        let (a, b) = (k.saturating_sub(HALF), (k + HALF + 1).min(n));
        let mean = error[a..b].iter().sum::<f64>() / (b - a) as f64;
        *flag = mean.abs() > 3.0 * sigma_dp / ((b - a) as f64).sqrt();
    }
    let mut windows: Vec<[f64; 2]> = vec![];
    let mut k = 0;
    while k < n {
        if !flagged[k] {
            k += 1;
            continue;
        }
        let start = k;
        while k < n && flagged[k] {
            k += 1;
        }
        let (t0, t1) = (time[start], time[k - 1]);
        match windows.last_mut() {
            Some(last) if t0 - last[1] < 0.05 => last[1] = t1,
            _ => windows.push([t0, t1]),
        }
    }
    windows.retain(|w| w[1] - w[0] >= 0.02);
    windows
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
    let mut base = base.clone();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    if let Some(p_s) = &rec.p_s {
        base.p_s = mean(p_s);
    }
    if let Some(p_t) = &rec.p_t {
        base.p_t = mean(p_t);
    }
    base.validate()?;
    let sigma = [white_noise_sigma(&rec.p_1).max(1.0), white_noise_sigma(&rec.p_2).max(1.0)];
    let strided = |v: &[f64]| v.iter().step_by(STRIDE).copied().collect::<Vec<f64>>();
    let measured = [strided(&rec.p_1), strided(&rec.p_2)];
    let time = strided(&rec.time);
    let current = strided(&rec.current_ma);
    let n = time.len();
    let split = (n as f64 * TRAIN_FRACTION) as usize;
    let problem = Problem { rec, base, sigma, measured: measured.clone(), split };

    // the baseline and the candidates are independent fits: two at a time
    let candidates: Vec<Option<ValveEffect>> = std::iter::once(None).chain(ValveEffect::ALL.map(Some)).collect();
    let fits: Vec<Result<ModelFit, String>> = std::thread::scope(|s| {
        let handles: Vec<_> = candidates.chunks(2).map(|pair| s.spawn(|| pair.iter().map(|&e| problem.fit(e)).collect::<Vec<_>>())).collect();
        handles.into_iter().flat_map(|h| h.join().expect("fit thread")).collect()
    });
    let fits: Vec<ModelFit> = fits.into_iter().collect::<Result<_, _>>()?;
    let baseline = &fits[0];
    let n_fit = (2 * split) as f64;
    let sigma_dp = (sigma[0].powi(2) + sigma[1].powi(2)).sqrt();
    let measured_dp: Vec<f64> = measured[0].iter().zip(&measured[1]).map(|(a, b)| a - b).collect();
    let baseline_dp = dp(&baseline.prediction);
    let error: Vec<f64> = baseline_dp.iter().zip(&measured_dp).map(|(p, m)| p - m).collect();

    // Misfit inflation: residual structure no candidate explains weakens all evidence alike.
    let best_chi2 = fits.iter().map(|f| f.chi2_train).fold(f64::INFINITY, f64::min);
    let inflation = (best_chi2 / n_fit).max(1.0);
    let held = split..n;
    let n_heldout = (2 * (n - split)) as f64;
    let mut findings: Vec<ValveFinding> = ValveEffect::ALL
        .iter()
        .zip(&fits[1..])
        .map(|(&effect, fit)| {
            let p = effect.param();
            let variance_scale = inflation * (1.0 + fit.rho) / (1.0 - fit.rho);
            let sd = (fit.covariance[(1, 1)] * variance_scale).sqrt();
            let fitted_dp = dp(&fit.prediction);
            ValveFinding {
                effect: effect.id(),
                param: p.name,
                unit: p.unit,
                value: fit.theta[1],
                ci95: [fit.theta[1] - 1.96 * sd, fit.theta[1] + 1.96 * sd],
                compliance_scale: fit.theta[0],
                delta_bic: (fit.chi2_train - baseline.chi2_train) / inflation + n_fit.ln(),
                heldout_chi2_ratio: fit.chi2_heldout / baseline.chi2_heldout,
                chi2_per_value: [fit.chi2_train / n_fit, fit.chi2_heldout / n_heldout],
                heldout_nrmse_before: nrmse(&baseline_dp[held.clone()], &measured_dp[held.clone()]),
                heldout_nrmse_after: nrmse(&fitted_dp[held.clone()], &measured_dp[held.clone()]),
            }
        })
        .collect();
    findings.sort_by(|a, b| a.delta_bic.total_cmp(&b.delta_bic));
    let significant = |f: &ValveFinding| f.delta_bic < DELTA_BIC_THRESHOLD && f.heldout_chi2_ratio < 1.0 - HELDOUT_GAIN;
    let baseline_chi2 = [baseline.chi2_train / n_fit, baseline.chi2_heldout / n_heldout];
    // An effect is named only if it leaves the noise; when the runner-up explains the data
    // almost as well, the verdict names both. What no candidate explains is "unexplained".
    let (verdict, ambiguous_with, best) = match findings.first().filter(|f| significant(f)) {
        Some(best) if !explains(best.chi2_per_value) => (UNEXPLAINED.to_string(), None, Some(best.effect)),
        Some(best) => match findings.get(1).filter(|r| significant(r) && explains(r.chi2_per_value) && r.delta_bic - best.delta_bic < -DELTA_BIC_THRESHOLD) {
            Some(runner) => (format!("{} or {}", best.effect, runner.effect), Some(runner.effect.to_string()), Some(best.effect)),
            None => (best.effect.to_string(), None, Some(best.effect)),
        },
        None if explains(baseline_chi2) => ("none".to_string(), None, None),
        None => (UNEXPLAINED.to_string(), None, None),
    };
    let fitted = best.and_then(ValveEffect::from_id).map(|e| {
        let i = 1 + ValveEffect::ALL.iter().position(|&x| x == e).expect("listed");
        dp(&fits[i].prediction)
    });
    let mut diagnosis = ValveDiagnosis {
        verdict,
        ambiguous_with,
        findings,
        mismatch_windows: mismatch_windows(&time, &error, sigma_dp),
        regimes: regimes(&current, &error, sigma_dp),
        noise_pa: sigma,
        baseline_chi2_per_value: baseline_chi2,
        split_time: time[split],
        summary: String::new(),
        traces: Traces {
            time,
            current_ma: current,
            measured_dp,
            fitted_dp: fitted.unwrap_or_else(|| baseline_dp.clone()),
            baseline_dp,
        },
    };
    diagnosis.summary = summary(&diagnosis);
    Ok(diagnosis)
}

/// The diagnosis in words.
pub fn summary(d: &ValveDiagnosis) -> String {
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
    let best = d.findings.first();
    if d.verdict == UNEXPLAINED {
        s += "Something is missing that no candidate explains";
        match best.filter(|f| f.delta_bic < DELTA_BIC_THRESHOLD) {
            Some(f) => {
                s += &format!(
                    ": the best, {} ({} = {:.4e} {}), still leaves chi2 per value {:.2} fitted and {:.2} held out (noise alone: about 1). Do not read it as the cause.\n",
                    f.effect, f.param, f.value, f.unit, f.chi2_per_value[0], f.chi2_per_value[1]
                )
            }
            None => s += ": no candidate improves on the baseline.\n",
        }
        return s;
    }
    match best.filter(|_| d.verdict != "none") {
        Some(f) => {
            let e = ValveEffect::from_id(f.effect).expect("known effect");
            s += &format!("Missing physics: {} ({}).\n", f.effect, e.describe());
            s += &format!(
                "Size (95 % interval): {} = {:.4e} [{:.4e}, {:.4e}] {}; bench compliance x{:.3}.\n",
                f.param, f.value, f.ci95[0], f.ci95[1], f.unit, f.compliance_scale
            );
            s += &format!(
                "Evidence: delta BIC {:.1} on the fitted part; held-out chi2 x{:.3}, NRMSE of p_1 - p_2 {:.4} -> {:.4}; what is left is noise (chi2 per value {:.2} fitted, {:.2} held out).\n",
                f.delta_bic, f.heldout_chi2_ratio, f.heldout_nrmse_before, f.heldout_nrmse_after, f.chi2_per_value[0], f.chi2_per_value[1]
            );
            if let Some(other) = &d.ambiguous_with {
                s += &format!(
                    "Ambiguous: {other} explains the data almost as well; this recording cannot tell them apart (their effects on a blocked-port gain curve are alike when small).\n"
                );
            }
        }
        None => s += "Nothing is missing: no candidate improves the fitted part and the held-out part beyond the noise.\n",
    }
    s
}

/// Current command of the bench: rest, a slow sweep up and down to +-imax, then steps.
fn bench_current(rng: &mut ChaCha8Rng, duration: f64) -> Vec<f64> {
    let n = (duration / SAMPLE_TIME).round() as usize + 1;
    let imax: f64 = rng.random_range(11.0..13.0);
    let sweep = 0.35 * duration;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * SAMPLE_TIME;
        let phase = (t - 0.05 * duration) / sweep;
        let value = if phase < 0.0 || phase >= 2.0 {
            0.0
        } else {
            // one triangle period: 0 -> +imax -> 0 -> -imax -> 0
            let tri = 4.0 * phase / 2.0;
            imax * if tri < 1.0 { tri } else if tri < 3.0 { 2.0 - tri } else { tri - 4.0 }
        };
        out.push(value);
    }
    // steps over the last quarter-plus, mixed into the held-out part as well
    let steps_from = ((0.05 * duration + 2.0 * sweep) / SAMPLE_TIME) as usize;
    let mut k = steps_from.min(n);
    while k < n {
        let level: f64 = rng.random_range(-9.0..9.0);
        let hold = (rng.random_range(0.25..0.45) / SAMPLE_TIME) as usize;
        for v in out.iter_mut().skip(k).take(hold) {
            *v = (level * 10.0).round() / 10.0;
        }
        k += hold;
    }
    out
}

/// A blocked-port recording of the bench with `effect` at `value` concealed (or none):
/// sensor noise and quantisation, and the bench compliance off its nominal by up to 10 %.
pub fn record_valve(effect: Option<(ValveEffect, f64)>, seed: u64, duration: f64) -> Result<(Table, Truth), String> {
    if !(duration.is_finite() && duration >= 3.0) {
        return Err(format!("duration {duration} s: a bench recording needs at least 3 s"));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let compliance = rng.random_range(0.9..1.1);
    let mut valve = with_compliance(&bench_valve(), compliance);
    valve.p_s = rng.random_range(205e5..212e5);
    let mut truth = Truth { effect: "none".into(), effect_params: BTreeMap::new(), nuisance: BTreeMap::new(), seed };
    if let Some((e, value)) = effect {
        let p = e.param();
        if !(value >= p.lo && value <= p.hi) {
            return Err(format!("{} = {value} is outside [{}, {}] {}", p.name, p.lo, p.hi, p.unit));
        }
        valve = e.apply(&valve, value);
        truth.effect = e.id().into();
        truth.effect_params.insert(p.name.into(), value);
    }
    valve.validate()?;
    truth.nuisance.insert("compliance_scale".into(), compliance);
    truth.nuisance.insert("p_S".into(), valve.p_s);
    let current = bench_current(&mut rng, duration);
    let time: Vec<f64> = (0..current.len()).map(|k| k as f64 * SAMPLE_TIME).collect();
    let rec = GainRecording { time: time.clone(), current_ma: current.clone(), p_1: vec![], p_2: vec![], p_s: None, p_t: None };
    let [p_1, p_2] = predict(&valve, &rec, 1, RIG_RTOL)?;
    let transducer = Normal::new(0.0, PRESSURE_NOISE).expect("valid sigma");
    let mut sensor = |p: f64| quantise((p + transducer.sample(&mut rng)).min(PRESSURE_FULL_SCALE), PRESSURE_QUANTUM);
    let rows = (0..time.len()).map(|k| vec![time[k], current[k], sensor(p_1[k]), sensor(p_2[k]), sensor(valve.p_s), sensor(valve.p_t)]).collect();
    let columns = ["time", "i", "p_1", "p_2", "p_S", "p_T"].iter().map(|c| c.to_string()).collect();
    Ok((Table { columns, rows }, truth))
}
