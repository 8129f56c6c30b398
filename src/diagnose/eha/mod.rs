//! The EHA bench (a pump-controlled cylinder rig, docs/real-recordings.md) as a bench of the
//! diagnosis: its recordings simulated open loop from the measured motor speed and the valve
//! state of `u`, the rig's parameters calibrated jointly over several recordings with each
//! recording's conditions as nuisances (fitted on its first move), and every recording
//! predicted on its held-out second move against the documented model.

pub mod effects;
pub mod recording;

use crate::joints::eha::{EhaAssembly as E, EhaParams};
use crate::joints::eha_model::{EhaCommand, EhaModel, EhaStart};
use crate::joints::{JointDescriptor, Running};
use crate::physics::Parameters;
use crate::least_squares::{self, Block, LeastSquares, Options, Stop};
use effects::{FreeParam, BASELINE_CONDITIONS, CONDITIONS};
use nalgebra::DMatrix;
use recording::{EhaRecording, Parts};
use serde::Serialize;
use std::collections::BTreeMap;

/// Tolerance of the open-loop simulations: far below the transducers' resolution.
const RTOL: f64 = 1e-5;
/// Residuals are means over this many samples (20 ms at 1 kHz): the pressures' noise averaged.
const BLOCK: usize = 20;
pub const SIGNALS: [&str; 3] = ["x", "p_A", "p_B"];

/// A simulated run: x, p_A, p_B at every sample up to its end.
pub struct Trace {
    pub signals: [Vec<f64>; 3],
}

/// How long the piston's start pressures are averaged: the first 200 ms, at rest.
const START_AVERAGE: f64 = 0.2;

/// Simulates `rec` open loop to sample `end` (exclusive) with `p`, as WaterEhaRig.fmu runs
/// it stepped at the samples: the logged motor speed and valve command held per sample (the
/// valve and the loading device follow the command, `joints::eha_model`).
pub fn simulate(p: &EhaParams, rec: &EhaRecording, end: usize) -> Result<Trace, String> {
    let settle = ((START_AVERAGE / rec.dt()) as usize).clamp(1, rec.time.len());
    let mean = |v: &[f64]| v[..settle].iter().sum::<f64>() / settle as f64;
    let mut model = EhaModel {
        params: p.clone(),
        inputs: EhaCommand { n: rec.n[0], u: rec.u[0], p_amb: rec.p_amb },
        start: EhaStart { p_a_0: mean(&rec.p_a), p_b_0: mean(&rec.p_b), x_0: rec.x[0], v_0: 0.0 },
    };
    let mut rig = model.build(RTOL, rec.time[0]).map_err(|e| format!("{}: {e}", rec.name))?;
    let mut signals = [Vec::with_capacity(end), Vec::with_capacity(end), Vec::with_capacity(end)];
    for k in 0..end {
        if k > 0 {
            rig.advance_to(rec.time[k]).map_err(|e| format!("{}: the simulation failed at t = {} s: {e}", rec.name, rec.time[k]))?;
        }
        let y = &rig.joint.state.y;
        signals[0].push(y[E::X]);
        signals[1].push(y[E::P_A]);
        signals[2].push(y[E::P_B]);
        model.inputs = EhaCommand { n: rec.n[k], u: rec.u[k], p_amb: rec.p_amb };
        rig.hold(&model, false);
    }
    Ok(Trace { signals })
}

fn measured(rec: &EhaRecording) -> [&[f64]; 3] {
    [&rec.x, &rec.p_a, &rec.p_b]
}

fn range(v: &[f64]) -> f64 {
    let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| (lo.min(x), hi.max(x)));
    (hi - lo).max(1e-12)
}

/// NRMSE per signal over samples [a, b): RMS of the error over the measured range there.
pub fn nrmse(rec: &EhaRecording, trace: &Trace, (a, b): (usize, usize)) -> BTreeMap<String, f64> {
    SIGNALS
        .iter()
        .zip(measured(rec))
        .zip(&trace.signals)
        .map(|((name, meas), sim)| {
            let sq: f64 = (a..b).map(|k| (sim[k] - meas[k]).powi(2)).sum();
            (name.to_string(), (sq / (b - a) as f64).sqrt() / range(&meas[a..b]))
        })
        .collect()
}

/// Residuals of the fitted part: 20 ms means of each signal's error over its range there,
/// weighted so that their sum of squares is the sum of the signals' squared NRMSE.
fn residuals_of(rec: &EhaRecording, trace: &Trace, (a, b): (usize, usize)) -> Vec<f64> {
    let blocks = (b - a) / BLOCK;
    let mut r = Vec::with_capacity(3 * blocks);
    for (meas, sim) in measured(rec).into_iter().zip(&trace.signals) {
        let scale = range(&meas[a..b]) * (blocks as f64).sqrt();
        for j in 0..blocks {
            let s = a + j * BLOCK;
            let err: f64 = (s..s + BLOCK).map(|k| sim[k] - meas[k]).sum::<f64>() / BLOCK as f64;
            r.push(err / scale);
        }
    }
    r
}

/// A recording with its parts.
pub struct Run {
    pub rec: EhaRecording,
    pub parts: Parts,
}

impl Run {
    pub fn new(rec: EhaRecording) -> Result<Run, String> {
        let parts = rec.parts()?;
        Ok(Run { rec, parts })
    }
}

/// The joint fit: globals (rig parameters) shared by every run, locals (its conditions) per run,
/// both in units of their scale.
struct Calibration<'a> {
    runs: &'a [Run],
    base: &'a EhaParams,
    globals: &'a [FreeParam],
    locals: &'a [FreeParam],
}

/// Residual of a run whose simulation fails: large enough that no step goes there.
const FAILED: f64 = 1e3;

impl Calibration<'_> {
    fn params(&self, g: &[f64], l: &[f64]) -> Result<EhaParams, String> {
        let mut p = self.base.clone();
        for (row, v) in self.globals.iter().zip(g).chain(self.locals.iter().zip(l)) {
            effects::set(&mut p, row.name, (v * row.scale).clamp(row.lower, row.upper))?;
        }
        Ok(p)
    }

    fn run_residuals(&self, i: usize, g: &[f64], l: &[f64]) -> Vec<f64> {
        let run = &self.runs[i];
        let n = 3 * ((run.parts.first.1 - run.parts.first.0) / BLOCK);
        match self.params(g, l).and_then(|p| simulate(&p, &run.rec, run.parts.first.1)) {
            Ok(trace) => residuals_of(&run.rec, &trace, run.parts.first),
            Err(_) => vec![FAILED; n],
        }
    }
}

/// Relative finite-difference step, in units of a parameter's scale.
const STEP: f64 = 3e-3;

impl LeastSquares for Calibration<'_> {
    fn residuals(&self, g: &[f64], l: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, String> {
        Ok(least_squares::par_map(self.runs.len(), least_squares::cores(), |i| self.run_residuals(i, g, &l[i])))
    }

    fn linearise(&self, g: &[f64], l: &[Vec<f64>], r: &[Vec<f64>], free_globals: bool) -> Result<Vec<Block>, String> {
        let ng = if free_globals { g.len() } else { 0 };
        let nl = self.locals.len();
        // one task per (run, unknown): the 2 cores stay busy however few runs there are
        let tasks: Vec<(usize, usize)> = (0..self.runs.len()).flat_map(|i| (0..ng + nl).map(move |j| (i, j))).collect();
        let columns = least_squares::par_map(tasks.len(), least_squares::cores(), |t| {
            let (i, j) = tasks[t];
            let (mut gp, mut lp) = (g.to_vec(), l[i].clone());
            if j < ng { gp[j] += STEP } else { lp[j - ng] += STEP }
            self.run_residuals(i, &gp, &lp).iter().zip(&r[i]).map(|(a, b)| (a - b) / STEP).collect::<Vec<f64>>()
        });
        let mut blocks = Vec::with_capacity(self.runs.len());
        for (i, ri) in r.iter().enumerate() {
            let column = |j: usize| &columns[i * (ng + nl) + j];
            let jg = DMatrix::from_fn(ri.len(), ng, |row, j| column(j)[row]);
            let jl = DMatrix::from_fn(ri.len(), nl, |row, j| column(ng + j)[row]);
            blocks.push(Block { r: ri.clone(), jl, jg });
        }
        Ok(blocks)
    }

    fn bound(&self, g: &mut [f64]) {
        for (v, row) in g.iter_mut().zip(self.globals) {
            *v = v.clamp(row.lower / row.scale, row.upper / row.scale);
        }
    }
}

const OPTIONS: Options = Options { max_iterations: 25, lambda: 1e-2, lambda_down: 0.3, lambda_min: 1e-9, tries: 8, stop: Stop::Relative(1e-4) };

/// A fitted value with its 95 % interval.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Value(pub f64, pub f64, pub f64);

/// 95 % intervals from the fit's covariance, scaled by its residual variance and by the
/// residuals' correlation along the run (an effective number of independent residuals from
/// their lag-1 autocorrelation): the 20 ms means of a misfit are far from independent.
fn intervals(solution: &least_squares::Solution, n_unknowns: usize) -> f64 {
    let n = solution.n_residuals() as f64;
    let s2 = solution.chi2 / (n - n_unknowns as f64).max(1.0);
    let (mut num, mut den) = (0.0, 0.0);
    for r in &solution.residuals {
        for w in r.windows(2) {
            num += w[0] * w[1];
        }
        den += r.iter().map(|v| v * v).sum::<f64>();
    }
    let rho = (num / den.max(1e-300)).clamp(0.0, 0.99);
    s2 * (1.0 + rho) / (1.0 - rho)
}

fn value(row: &FreeParam, v: f64, variance: f64) -> Value {
    let half = 1.96 * variance.max(0.0).sqrt() * row.scale;
    let v = (v * row.scale).clamp(row.lower, row.upper);
    Value(v, (v - half).max(row.lower), (v + half).min(row.upper))
}

/// The conditions of one run, fitted on its first move with the rig's parameters held.
fn fit_conditions(run: &Run, base: &EhaParams, locals: &[FreeParam]) -> Result<(EhaParams, BTreeMap<String, Value>), String> {
    let runs = std::slice::from_ref(run);
    let problem = Calibration { runs, base, globals: &[], locals };
    let start: Vec<f64> = locals.iter().map(|row| row.start / row.scale).collect();
    let solution = least_squares::minimise(&problem, vec![], vec![start], false, &OPTIONS)?;
    let blocks = problem.linearise(&[], &solution.locals, &solution.residuals, false)?;
    let a = &blocks[0].jl;
    let cov = (a.transpose() * a).try_inverse().unwrap_or_else(|| DMatrix::from_element(locals.len(), locals.len(), f64::INFINITY));
    let scale = intervals(&solution, locals.len());
    let l = &solution.locals[0];
    let conditions = locals.iter().enumerate().map(|(j, row)| (row.name.to_string(), value(row, l[j], cov[(j, j)] * scale))).collect();
    Ok((problem.params(&[], l)?, conditions))
}

/// One recording's result: its conditions, the held-out NRMSE of the documented model and
/// of the final one.
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    pub recording: String,
    /// Fitted first move and held-out second move [s].
    pub fitted: [f64; 2],
    pub held_out: [f64; 2],
    pub conditions: BTreeMap<String, Value>,
    /// The documented model's load force: the documented one of the recording's level
    /// (`documented`), or fitted on the first move where the name gives no level.
    pub baseline_load: BaselineLoad,
    pub nrmse: Nrmse,
    /// NRMSE of the transducers' noise on the held-out part (the signal less its 25 ms
    /// running mean): what a perfect model scores.
    pub noise_nrmse: BTreeMap<String, f64>,
    /// Where the documented model misses beyond the noise: per phase of the run and signal,
    /// the equation that decides it there.
    pub mismatch_windows: Vec<MismatchWindow>,
    /// The documented model with its load force fitted on the first move, for comparison:
    /// how much of the documented model's miss a fitted load level hides.
    pub nrmse_documented_fitted_load: BTreeMap<String, f64>,
}

#[derive(Debug, Clone, Serialize)]
pub struct BaselineLoad {
    pub documented: Option<f64>,
    pub fitted: Value,
}

#[derive(Debug, Clone, Serialize)]
pub struct Nrmse {
    pub baseline: BTreeMap<String, f64>,
    #[serde(rename = "final")]
    pub final_: BTreeMap<String, f64>,
}

/// A run of the bench on its recordings: calibrated (the rig's parameters fitted over every
/// recording) or predicted with a given calibration (conditions only).
#[derive(Debug, Clone, Serialize)]
pub struct EhaResult {
    pub preset: &'static str,
    /// `calibration` (fitted here) or `prediction` (the rig's values from a calibration file).
    pub mode: &'static str,
    pub effects: Vec<&'static str>,
    /// Every rig parameter fitted, by its row name: [value, lo95, hi95].
    pub final_params: BTreeMap<String, Value>,
    /// The final rig as values under WaterEhaRig.fmu's variable names: every parameter the
    /// fit changed from the baseline (a fitted Coulomb friction sets its static peak too),
    /// for `waterjoint package --calibration`.
    pub calibrated_parameters: BTreeMap<String, f64>,
    /// The documented values of those rows.
    pub documented: BTreeMap<String, f64>,
    pub recordings: Vec<RunResult>,
    pub iterations: usize,
    /// Per effect freed: whether its documented value lies outside its 95 % interval.
    pub evidence: Vec<Evidence>,
    /// The supported effects joined by `+`, `none`, or `unexplained` when the final model
    /// still misses a held-out signal by more than [`UNEXPLAINED`] times its noise and more
    /// than [`VISIBLE`] of its range.
    pub verdict: String,
    /// Per signal, the worst held-out NRMSE of the final model and the noise's.
    pub remaining: BTreeMap<String, [f64; 2]>,
    /// Fitted values that sit at a bound of their row: the fit may work only by pushing them there.
    pub warnings: Vec<String>,
}

/// An effect's evidence: the documented values of its parameters outside their intervals.
#[derive(Debug, Clone, Serialize)]
pub struct Evidence {
    pub effect: &'static str,
    pub describe: &'static str,
    pub supported: bool,
}

/// A held-out NRMSE this many times the noise's is a miss the model leaves unexplained.
pub const UNEXPLAINED: f64 = 4.0;
/// ... and a held-out NRMSE above this is a miss one sees on the plot (the encoder's noise is
/// some micrometres: beside it any model of these runs misses).
pub const VISIBLE: f64 = 0.1;

/// Each run predicted with rig `rig`: conditions refitted on its first move, both the
/// documented model (`base`, its load level alone) and `rig` on the second move.
fn predict(runs: &[Run], base: &EhaParams, rig: &EhaParams) -> Result<Vec<RunResult>, String> {
    let mut out = Vec::with_capacity(runs.len());
    for run in runs {
        let (base_fit, baseline_conditions) = fit_conditions(run, base, BASELINE_CONDITIONS)?;
        let (final_fit, conditions) = fit_conditions(run, rig, CONDITIONS)?;
        let end = run.parts.held_out.1;
        let documented = effects::documented_load(&run.rec.name);
        let fitted_load = nrmse(&run.rec, &simulate(&base_fit, &run.rec, end)?, run.parts.held_out);
        let baseline = match documented {
            Some(f) => {
                let mut p = base.clone();
                p.load.f = f;
                nrmse(&run.rec, &simulate(&p, &run.rec, end)?, run.parts.held_out)
            }
            None => fitted_load.clone(),
        };
        let base_trace = {
            let mut p = base.clone();
            p.load.f = documented.unwrap_or(p.load.f);
            simulate(if documented.is_some() { &p } else { &base_fit }, &run.rec, run.rec.time.len())?
        };
        let final_trace = simulate(&final_fit, &run.rec, run.rec.time.len())?;
        let final_ = nrmse(&run.rec, &final_trace, run.parts.held_out);
        let noise = noise_of(&run.rec);
        let noise_nrmse = SIGNALS.iter().zip(measured(&run.rec)).zip(&noise).map(|((s, m), n)| (s.to_string(), n / range(&m[run.parts.held_out.0..run.parts.held_out.1]))).collect();
        let mismatch_windows = mismatch_windows(&run.rec, &base_trace, &final_trace, &noise);
        let t = |k: usize| run.rec.time[k.min(run.rec.time.len() - 1)];
        out.push(RunResult {
            recording: run.rec.name.clone(),
            fitted: [t(run.parts.first.0), t(run.parts.first.1)],
            held_out: [t(run.parts.held_out.0), t(run.parts.held_out.1 - 1)],
            conditions,
            baseline_load: BaselineLoad { documented, fitted: baseline_conditions["load.F"] },
            nrmse: Nrmse { baseline, final_ },
            noise_nrmse,
            mismatch_windows,
            nrmse_documented_fitted_load: fitted_load,
        });
    }
    Ok(out)
}

/// Calibrates the rig on `runs` with the effects `ids` freed, from the documented `base`.
pub fn calibrate(runs: &[Run], base: &EhaParams, ids: &[&'static str]) -> Result<EhaResult, String> {
    let globals: Vec<FreeParam> = ids.iter().map(|id| effects::effect(id).ok_or_else(|| format!("unknown effect '{id}'"))).collect::<Result<Vec<_>, _>>()?.iter().flat_map(|e| e.params.iter().copied()).collect();
    let problem = Calibration { runs, base, globals: &globals, locals: CONDITIONS };
    let start: Vec<f64> = globals.iter().map(|row| row.start / row.scale).collect();
    let locals: Vec<Vec<f64>> = runs.iter().map(|_| CONDITIONS.iter().map(|row| row.start / row.scale).collect()).collect();
    let solution = least_squares::minimise(&problem, start, locals, true, &OPTIONS)?;
    let cov = solution.information.covariance();
    let scale = intervals(&solution, globals.len() + runs.len() * CONDITIONS.len());
    let final_params: BTreeMap<String, Value> = globals.iter().enumerate().map(|(j, row)| (row.name.to_string(), value(row, solution.globals[j], cov[(j, j)] * scale))).collect();
    let rig = problem.params(&solution.globals, &[])?;
    let documented = globals.iter().map(|row| (row.name.to_string(), effects::get(base, row.name))).collect();
    Ok(concluded(base, ids.to_vec(), final_params, documented, predict(runs, base, &rig)?, "calibration", solution.iterations))
}

/// The result with its evidence, verdict and what remains.
fn concluded(base: &EhaParams, ids: Vec<&'static str>, final_params: BTreeMap<String, Value>, documented: BTreeMap<String, f64>, recordings: Vec<RunResult>, mode: &'static str, iterations: usize) -> EhaResult {
    let evidence: Vec<Evidence> = ids
        .iter()
        .filter_map(|id| effects::effect(id))
        .map(|e| Evidence {
            effect: e.id,
            describe: e.describe,
            supported: e.params.iter().any(|p| final_params.get(p.name).is_some_and(|Value(_, lo, hi)| !(lo..=hi).contains(&&documented[p.name]))),
        })
        .collect();
    let mut remaining = BTreeMap::new();
    for s in SIGNALS {
        let worst = recordings.iter().map(|r| [r.nrmse.final_[s], r.noise_nrmse[s]]).fold([0.0, 0.0], |a: [f64; 2], b| if b[0] > a[0] { b } else { a });
        remaining.insert(s.to_string(), worst);
    }
    let supported: Vec<&str> = evidence.iter().filter(|e| e.supported).map(|e| e.effect).collect();
    let verdict = if remaining.values().any(|[f, n]| *f > UNEXPLAINED * n && *f > VISIBLE) {
        "unexplained".to_string()
    } else if supported.is_empty() {
        "none".to_string()
    } else {
        supported.join("+")
    };
    let calibrated_parameters = calibrated_parameters(base, &final_params);
    let warnings = at_bounds(&final_params);
    EhaResult { preset: "eha_bench", mode, effects: ids, final_params, calibrated_parameters, documented, recordings, iterations, evidence, verdict, remaining, warnings }
}

/// Noise of each signal: RMS of the signal less its 25 ms running mean, over the whole run.
fn noise_of(rec: &EhaRecording) -> [f64; 3] {
    let half = ((0.0125 / rec.dt()).round() as usize).max(1);
    measured(rec).map(|v| {
        let n = v.len();
        let mut prefix = vec![0.0; n + 1];
        for k in 0..n {
            prefix[k + 1] = prefix[k] + v[k];
        }
        let sq: f64 = (0..n)
            .map(|k| {
                let (a, b) = (k.saturating_sub(half), (k + half + 1).min(n));
                (v[k] - (prefix[b] - prefix[a]) / (b - a) as f64).powi(2)
            })
            .sum();
        (sq / n as f64).sqrt()
    })
}

/// A phase of the run where the documented model misses a signal beyond the noise.
#[derive(Debug, Clone, Serialize)]
pub struct MismatchWindow {
    pub phase: &'static str,
    pub t_start: f64,
    pub t_end: f64,
    pub signal: &'static str,
    pub equation: &'static str,
    /// RMS error of the documented and of the final model there, and the noise (SI).
    pub rms_documented: f64,
    pub rms_final: f64,
    pub noise: f64,
}

/// The run's phases from its reference moves: (name, start, end, motion).
fn phases(rec: &EhaRecording) -> Vec<(&'static str, usize, usize, i8)> {
    let runs = rec.reference_runs();
    let n = rec.time.len();
    if runs.len() != 4 {
        return vec![("run", 0, n, 0)];
    }
    vec![
        ("rest before ramp 1", 0, runs[0].0, 0),
        ("ramp 1", runs[0].0, runs[0].1, 1),
        ("hold 1", runs[0].1, runs[1].0, 0),
        ("return 1", runs[1].0, runs[1].1, -1),
        ("rest", runs[1].1, runs[2].0, 0),
        ("ramp 2", runs[2].0, runs[2].1, 1),
        ("hold 2", runs[2].1, runs[3].0, 0),
        ("return 2", runs[3].0, runs[3].1, -1),
        ("rest after return 2", runs[3].1, n, 0),
    ]
}

/// Which equation decides a signal in a phase of motion `motion` (+1 extending, -1 retracting, 0 at rest).
fn equation(signal: &str, motion: i8) -> &'static str {
    match (signal, motion) {
        ("x", 1) => "continuity of line A: pump flow D n against A_A v",
        ("x", -1) => "continuity of line B: pump flow D n against A_B v",
        ("x", _) => "the piston at rest: stick against leakage",
        (_, 0) => "continuity of the locked lines at rest: leakage and compliance",
        _ => "force balance: A_A p_A - A_B p_B = load + friction",
    }
}

fn mismatch_windows(rec: &EhaRecording, documented: &Trace, calibrated: &Trace, noise: &[f64; 3]) -> Vec<MismatchWindow> {
    let mut out = vec![];
    for (phase, a, b, motion) in phases(rec) {
        if b <= a {
            continue;
        }
        for (i, signal) in SIGNALS.iter().enumerate() {
            let meas = measured(rec)[i];
            let rms = |t: &Trace| ((a..b).map(|k| (t.signals[i][k] - meas[k]).powi(2)).sum::<f64>() / (b - a) as f64).sqrt();
            let (doc, fin) = (rms(documented), rms(calibrated));
            if doc > UNEXPLAINED * noise[i] {
                out.push(MismatchWindow { phase, t_start: rec.time[a], t_end: rec.time[b - 1], signal, equation: equation(signal, motion), rms_documented: doc, rms_final: fin, noise: noise[i] });
            }
        }
    }
    out
}

/// Predicts `runs` with the rig of a calibration's `final_params` (conditions refitted).
pub fn predict_with(runs: &[Run], base: &EhaParams, calibration: &EhaResult) -> Result<EhaResult, String> {
    let mut rig = base.clone();
    for (name, v) in &calibration.final_params {
        effects::set(&mut rig, name, v.0)?;
    }
    let c = calibration.clone();
    Ok(concluded(base, c.effects, c.final_params, c.documented, predict(runs, base, &rig)?, "prediction", 0))
}

/// Reads the recordings and calibrates over them, or predicts them with the rig of
/// `calibration` (the JSON of an earlier calibration).
pub fn diagnose(paths: &[std::path::PathBuf], p_amb: f64, base: &EhaParams, calibration: Option<&std::path::Path>) -> Result<EhaResult, String> {
    let runs: Vec<Run> = paths.iter().map(|path| EhaRecording::read(path, p_amb).and_then(Run::new)).collect::<Result<_, _>>()?;
    match calibration {
        None => calibrate(&runs, base, effects::CALIBRATED),
        Some(file) => predict_with(&runs, base, &read_calibration(file, base)?),
    }
}

/// The EHA bench: its recordings read by their own columns (no header kind tells them),
/// calibrated jointly or predicted with a calibration; it generates none.
impl crate::diagnose::joint_bench::JointBench for EhaModel {
    const RECORDING: Option<crate::diagnose::recording_reader::RecordingKind> = None;

    fn diagnose_recording(&self, recording: &std::path::Path, options: &crate::diagnose::recording_reader::ReadOptions) -> Result<crate::diagnose::joint_bench::Diagnosed, String> {
        self.diagnose_recordings(&[recording.to_path_buf()], options, None)
    }

    fn diagnose_recordings(
        &self,
        recordings: &[std::path::PathBuf],
        options: &crate::diagnose::recording_reader::ReadOptions,
        calibration: Option<&std::path::Path>,
    ) -> Result<crate::diagnose::joint_bench::Diagnosed, String> {
        diagnose(recordings, options.ambient, &self.params, calibration).map(crate::diagnose::joint_bench::Diagnosed::Calibrated)
    }

    fn record(&self, preset: &str, _nominal: bool, _request: &crate::diagnose::joint_bench::ScenarioRequest) -> Result<(crate::table::Table, crate::diagnose::rig::generator::RigTruth), String> {
        Err(format!("--preset {preset} is a bench of measured recordings: it has no generator"))
    }
}

/// A warning for each fitted value at a bound of its candidate row.
fn at_bounds(final_params: &BTreeMap<String, Value>) -> Vec<String> {
    let rows = effects::EFFECTS.iter().flat_map(|e| e.params.iter());
    rows.filter_map(|row| {
        let Value(v, ..) = final_params.get(row.name)?;
        let bound = [row.lower, row.upper].into_iter().find(|b| (v - b).abs() <= 1e-6 * row.scale)?;
        Some(format!("{} = {v:.4e} {} sits at its bound {bound:e}: the fit may work only by pushing it there, and its interval is cut there", row.name, row.unit))
    })
    .collect()
}

/// The parameters of `base` with `final_params` applied that differ from `base`, by row name.
fn calibrated_parameters(base: &EhaParams, final_params: &BTreeMap<String, Value>) -> BTreeMap<String, f64> {
    let mut fitted = base.clone();
    for (name, Value(v, _, _)) in final_params {
        effects::set(&mut fitted, name, *v).expect("fitted rows are the bench's, inside their bounds");
    }
    EhaParams::rows().into_iter().filter(|row| row.get(&fitted) != row.get(base)).map(|row| (row.name.clone(), row.get(&fitted))).collect()
}

/// The rig of a calibration JSON: its fitted rows.
fn read_calibration(file: &std::path::Path, base: &EhaParams) -> Result<EhaResult, String> {
    let shown = file.display();
    let text = std::fs::read_to_string(file).map_err(|e| format!("--calibration {shown}: {e}"))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("--calibration {shown}: not JSON: {e}"))?;
    let rows = json.get("final_params").and_then(|v| v.as_object()).ok_or_else(|| format!("--calibration {shown}: no final_params"))?;
    let mut final_params = BTreeMap::new();
    let mut documented = BTreeMap::new();
    for (name, v) in rows {
        let triple: Vec<f64> = v.as_array().map(|a| a.iter().filter_map(|x| x.as_f64()).collect()).unwrap_or_default();
        let [value, lo, hi] = triple[..] else {
            return Err(format!("--calibration {shown}: final_params.{name} is not [value, lo95, hi95]"));
        };
        let mut check = base.clone();
        effects::set(&mut check, name, value).map_err(|e| format!("--calibration {shown}: {e}"))?;
        final_params.insert(name.clone(), Value(value, lo, hi));
        documented.insert(name.clone(), effects::get(base, name));
    }
    let effects = effects::EFFECTS.iter().filter(|e| e.params.iter().any(|p| final_params.contains_key(p.name))).map(|e| e.id).collect();
    Ok(concluded(base, effects, final_params, documented, vec![], "calibration", 0))
}

/// The result in words: the rig's values against the documented ones, and per recording the
/// held-out NRMSE of both models.
pub fn summary(r: &EhaResult) -> String {
    let mut out = format!("eha_bench {} over {} recording(s); effects freed: {}\n", r.mode, r.recordings.len(), r.effects.join("+"));
    for e in &r.evidence {
        out += &format!("  {} ({}): {}\n", e.effect, e.describe, if e.supported { "supported (documented value outside its 95 % interval)" } else { "not supported" });
    }
    for (name, Value(v, lo, hi)) in &r.final_params {
        out += &format!("  {name} = {v:.4e} [{lo:.4e}, {hi:.4e}] (documented {:.4e})\n", r.documented[name]);
    }
    out += "held-out NRMSE (second move), documented -> final:\n";
    for run in &r.recordings {
        let cells: Vec<String> = SIGNALS.iter().map(|s| format!("{s} {:.3} -> {:.3}", run.nrmse.baseline[*s], run.nrmse.final_[*s])).collect();
        out += &format!("  {}: {}\n", run.recording, cells.join(", "));
    }
    for run in r.recordings.iter().take(1) {
        out += &format!("where the documented model misses in {} (beyond {UNEXPLAINED} x noise):\n", run.recording);
        for w in &run.mismatch_windows {
            out += &format!("  {} {:.2}-{:.2} s, {}: {} (rms {:.3e} documented, {:.3e} final, noise {:.1e})\n", w.phase, w.t_start, w.t_end, w.signal, w.equation, w.rms_documented, w.rms_final, w.noise);
        }
    }
    let remaining: Vec<String> = r.remaining.iter().map(|(s, [f, n])| format!("{s} {f:.3} (noise {n:.3})")).collect();
    out += &format!("remaining (worst held-out NRMSE of the final model): {}\n", remaining.join(", "));
    for w in &r.warnings {
        out += &format!("warning: {w}\n");
    }
    out
}
