//! The linear joint of seed 000 §5 on its rig as a bench of the diagnosis pipeline: closed-loop
//! recordings of x (the cable potentiometer) and p_A, p_B (and v when recorded), multiple
//! shooting over 0.4 s windows, nuisance beta, eight candidate effects (the rotary
//! rig's ids where the physics is the same, and Table 4's viscous friction and constant
//! force). The result, its words and its report are the rotary rig's (`rig::Diagnosis`).

pub mod effects;
pub mod generator;
pub mod shooting;

use super::pipeline;
use super::joint_bench::{self, Diagnosed, JointBench, ScenarioRequest};
use super::pipeline::Effect as _;
use super::recording_reader::{Linear, LinearRecording, ReadOptions, RecordingKind};
use super::report::PlotUnit;
use super::rig::generator::RigTruth;
use crate::joints::linear_model::LinearModel;
use crate::table::Table;
use std::path::Path;
use super::rig::equations::{flagged_spans, missed};
use super::rig::{self, Concluded, Diagnosis, JointRig, MismatchWindow, RigJoint, Settings};
use crate::joints::linear::LinearParams as Params;
use crate::joints::rotary::Supply;
use effects::LinearEffect;

/// The linear joint's rig with its recording.
pub type LinearRig<'a> = JointRig<'a, Linear>;

impl LinearRig<'_> {
    /// Where a model's window-wise predictions err beyond the noise (the rotary rig's test,
    /// `equations::missed`), cut as the rotary rig's into 100 ms pieces each attributed to the
    /// signal that errs most there (the linear bench has no equation residuals yet) and to the
    /// motion from the measured x (extending, retracting, holding); like pieces merged.
    fn missed_windows(&self, predicted: &[Vec<f64>]) -> Vec<MismatchWindow> {
        let z = rig::shooting_z(&self.signals, predicted);
        let time = &self.rec.time;
        let piece = (0.1 / self.rec.dt()).round().max(1.0) as usize;
        let mut windows: Vec<MismatchWindow> = vec![];
        for (a, b) in flagged_spans(time, &missed(&z)) {
            let mut start = a;
            while start < b {
                let end = if b - start < 2 * piece { b } else { start + piece };
                let window = self.window(&z, start, end);
                match windows.last_mut() {
                    Some(last) if last.equation == window.equation && last.regime == window.regime && last.t_end >= time[start - 1] => last.t_end = window.t_end,
                    _ => windows.push(window),
                }
                start = end;
            }
        }
        windows
    }

    /// Samples [a, b) as a mismatch window: the signal that errs most, the motion.
    fn window(&self, z: &[Vec<f64>], a: usize, b: usize) -> MismatchWindow {
        let time = &self.rec.time;
        let sum_sq = |zs: &[f64]| zs[a..b].iter().filter(|v| v.is_finite()).map(|v| v * v).sum::<f64>();
        let worst = (0..z.len()).max_by(|&i, &j| sum_sq(&z[i]).total_cmp(&sum_sq(&z[j]))).expect("a signal");
        let speed = (self.rec.position[b - 1] - self.rec.position[a]) / (time[b - 1] - time[a]).max(1e-9);
        let regime = match speed {
            s if s > HOLDING => "extending",
            s if s < -HOLDING => "retracting",
            _ => "holding",
        };
        MismatchWindow { t_start: time[a], t_end: time[b - 1], equation: format!("prediction of {}", self.signals[worst].name), regime: regime.into() }
    }
}

/// Mean speed [m/s] below which a window holds its position: some potentiometer quanta per 100 ms.
const HOLDING: f64 = 0.02;

/// Diagnoses a linear rig recording against `base` (the preset's model, with
/// `preset_supply` where the recording has no supply pressures).
pub fn diagnose(rec: &LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    let (settings, hold_fit) = &rig::with_command_hold(rec, base, preset_supply, settings);
    let mut bench = LinearRig::new(rec, base, preset_supply, settings);
    bench.hold_fit = *hold_fit;
    let bench = bench;
    let outcome = pipeline::run(&bench).expect("the linear rig's simulations report failure in their residuals");
    let baseline_pred: Vec<Vec<f64>> = outcome.traces.signals.iter().map(|t| t.baseline.clone()).collect();
    let mismatch_windows = bench.missed_windows(&baseline_pred);
    let remaining_windows = if outcome.model.effects.is_empty() {
        mismatch_windows.clone()
    } else {
        bench.missed_windows(&outcome.traces.signals.iter().map(|t| t.best.clone()).collect::<Vec<_>>())
    };
    let nuisance_warnings = bench.nuisance_warnings(outcome.model.tested.nuisance(Linear::NUISANCE.len()));
    let verdict = rig::settled_verdict(&outcome, &[], &nuisance_warnings, &mismatch_windows);
    let concluded = Concluded { verdict, warnings: [nuisance_warnings, bench.budget_warnings()].concat(), mismatch_windows, remaining_windows, closure: None, hint: None, equation_z: None, nuisance_units: LinearRig::nuisance_units(), simulation_steps: bench.simulation_steps(), reading: bench.reading() };
    rig::joint_diagnosis(&bench, outcome, concluded)
}

/// Table 4 by identification: viscous friction, dry friction and the constant force of a
/// recording, fitted jointly (with the nuisance) on a model of the rig without any friction
/// or constant force, as the seed identified them from the chamber pressures. Each value
/// with its 95 % interval, by the pipeline's fit and intervals.
pub fn identify_table4(rec: &LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Result<Vec<pipeline::Estimate<LinearEffect>>, String> {
    let mut bare = base.clone();
    bare.friction.b_v = 0.0;
    bare.friction.f_s = (bare.friction.f_s - bare.friction.f_c).max(0.0);
    bare.friction.f_c = 0.0;
    bare.passive.b_v = 0.0;
    bare.passive.f_c = 0.0;
    // Table 4's offset is the constant force the chamber pressures see: the model keeps the
    // passive jacks' pressure force, so the offset identified is the seed's
    bare.load.f_offset = base.load.f_offset - table4_offset(base);
    let bench = LinearRig::new(rec, &bare, preset_supply, settings);
    let fitted = pipeline::fit(&bench, &[LinearEffect::ViscousFriction, LinearEffect::CoulombFriction, LinearEffect::ForceOffset])?;
    if !fitted.converged {
        return Err(format!("the identification did not converge in {} iterations", settings.max_iterations));
    }
    Ok(fitted.estimates(&bench))
}

/// Table 4's offset of a parameter set: the constant force resisting extension that the
/// primary jack's chamber pressures see at rest at the nominal supply, gravity excluded.
pub fn table4_offset(p: &Params) -> f64 {
    let s = crate::joints::linear::LINEAR_SUPPLY;
    p.resisting_force_at_rest(s.p_s, s.p_t) - p.load.gravity()
}

impl JointBench for LinearModel {
    const RECORDING: Option<RecordingKind> = Some(RecordingKind::Linear);

    fn diagnose_recording(&self, recording: &Path, options: &ReadOptions) -> Result<Diagnosed, String> {
        let rec = LinearRecording::read_with(recording, options, self.params.cylinder.stroke).map_err(|e| e.to_string())?;
        let mut d = diagnose(&rec, &self.params, self.inputs.supply(), &Settings::default());
        d.details.plot_units = PlotUnit::of_recording(RecordingKind::Linear, recording, options).map_err(|e| e.to_string())?;
        Ok(Diagnosed::Rig(d))
    }

    fn record(&self, preset: &str, _nominal: bool, request: &ScenarioRequest) -> Result<(Table, RigTruth), String> {
        let scenario = joint_bench::scenario(request, LinearEffect::ALL, |e| e.typical(&self.params))?;
        let (table, truth) = generator::record_linear(&self.params, &scenario)?;
        Ok((table, RigTruth { preset: Some(preset.to_string()), ..truth }))
    }
}
