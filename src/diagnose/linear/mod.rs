//! The linear joint of seed 000 §5 on its rig as a bench of the diagnosis pipeline: closed-loop
//! recordings of x (the cable potentiometer) and p_A, p_B (and v when recorded), multiple
//! shooting over 0.4 s windows, nuisance beta, eight candidate effects (the rotary
//! rig's ids where the physics is the same, and Table 4's viscous friction and constant
//! force). The diagnosis, its set-up checks, equation windows, result, words and report are
//! the rotary rig's (`rig::diagnose_joint`, `rig::Diagnosis`) over the joint's physics
//! (`impl RigJoint for Linear`, `shooting.rs`).

pub mod effects;
pub mod generator;
pub mod shooting;

use super::pipeline;
use super::joint_bench::{self, Diagnosed, JointBench, ScenarioRequest};
use super::pipeline::Effect as _;
use super::recording_reader::{Linear, LinearRecording, ReadOptions, RecordingKind};
use super::report::PlotUnit;
use super::rig::generator::{RigTruth, SetupError};
use crate::joints::linear_model::LinearModel;
use crate::table::Table;
use std::path::Path;
use super::rig::{self, Diagnosis, JointRig, Settings};
use crate::joints::linear::LinearParams as Params;
use crate::joints::rotary::Supply;
use effects::LinearEffect;

/// The linear joint's rig with its recording.
pub type LinearRig<'a> = JointRig<'a, Linear>;

/// Diagnoses a linear rig recording against `base` (the preset's model, with
/// `preset_supply` where the recording has no supply pressures): the rig benches' one
/// diagnosis (`rig::diagnose_joint`), its set-up checks, equation windows and result.
pub fn diagnose(rec: &LinearRecording, base: &Params, preset_supply: Supply, settings: &Settings) -> Diagnosis {
    rig::diagnose_joint(rec, base, preset_supply, settings)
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

    fn record(&self, preset: &str, nominal: bool, request: &ScenarioRequest) -> Result<(Table, RigTruth), String> {
        let scenario = joint_bench::scenario(request, LinearEffect::ALL, |e| e.typical(&self.params))?;
        if nominal {
            generator::record_linear_preset(preset, &scenario)
        } else if scenario.setup.contains(&SetupError::OtherRig) {
            Err("--set changes the preset's rig; set-up error other_rig records another rig's: give one of them".into())
        } else {
            let (table, truth) = generator::record_linear(&self.params, &scenario)?;
            Ok((table, RigTruth { preset: Some(preset.to_string()), ..truth }))
        }
    }
}
