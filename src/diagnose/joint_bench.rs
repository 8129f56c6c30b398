//! A joint's rig bench as the commands see it: which recordings it reads, how it diagnoses
//! one against a configured joint, and how it generates one (`waterjoint record`). Each
//! registered joint implements [`JointBench`] in its bench's module; `api` finds the bench of
//! a preset or of a recording through the registry ([`find`]) and names no joint.

use super::eha::EhaResult;
use super::pipeline::Effect;
use super::recording_reader::{ReadOptions, RecordingKind};
use super::rig::generator::{Logger, Physics, RigTruth, Scenario, SetupError};
use super::rig::Diagnosis;
use super::valve::ValveDiagnosis;
use crate::joints::JointDescriptor;
use crate::table::Table;
use crate::visit_each_joint;
use std::path::{Path, PathBuf};

/// What `waterjoint record` asks of a joint's rig, as given (ids and `NAME=VALUE` texts).
#[derive(Debug, Clone)]
pub struct ScenarioRequest<'a> {
    pub effects: &'a [String],
    pub physics: &'a [String],
    pub setup: &'a [String],
    pub params: &'a [String],
    pub seed: u64,
    pub duration: f64,
    pub sample_time: f64,
    pub logger: Logger,
}

/// A diagnosis of any bench's recordings; serialized, the machine-readable result
/// (`waterjoint diagnose --json`).
#[derive(serde::Serialize)]
#[serde(untagged)]
pub enum Diagnosed {
    Rig(Diagnosis),
    Valve(ValveDiagnosis),
    /// A rig calibrated over its recordings, or its recordings predicted with a calibration.
    Calibrated(EhaResult),
}

impl Diagnosed {
    pub fn verdict(&self) -> &str {
        match self {
            Diagnosed::Rig(d) => &d.verdict,
            Diagnosed::Valve(d) => &d.verdict,
            Diagnosed::Calibrated(d) => &d.verdict,
        }
    }

    pub fn summary(&self) -> std::borrow::Cow<'_, str> {
        match self {
            Diagnosed::Rig(d) => d.details.summary.as_str().into(),
            Diagnosed::Valve(d) => d.summary.as_str().into(),
            Diagnosed::Calibrated(d) => super::eha::summary(d).into(),
        }
    }

    /// Writes the report (index.html, report.md, SVG plots) into `dir`.
    pub fn write_report(&self, dir: &Path, recording_name: &str) -> Result<(), String> {
        match self {
            Diagnosed::Rig(d) => super::rig::report::write_report(dir, d, recording_name),
            Diagnosed::Valve(d) => super::valve::report::write_valve_report(dir, d, recording_name),
            Diagnosed::Calibrated(_) => Err(NO_CALIBRATION_REPORT.into()),
        }
    }
}

/// Why a calibration's result has no report.
pub const NO_CALIBRATION_REPORT: &str = "a calibration over recordings writes no HTML report yet: its findings are in the words and in --json";

/// A joint's rig bench.
pub trait JointBench: JointDescriptor {
    /// The kind of recording this joint's rig writes, when its header alone tells it; a
    /// joint without one is diagnosed only when one of its presets is named.
    const RECORDING: Option<RecordingKind>;
    /// Diagnoses the recording at `recording` against this configured joint.
    fn diagnose_recording(&self, recording: &Path, options: &ReadOptions) -> Result<Diagnosed, String>;
    /// Diagnoses several recordings at once, or with an earlier calibration (its JSON) as
    /// the baseline: for a bench that calibrates its rig over recordings; others take one.
    fn diagnose_recordings(&self, recordings: &[PathBuf], options: &ReadOptions, calibration: Option<&Path>) -> Result<Diagnosed, String> {
        match (recordings, calibration) {
            ([recording], None) => self.diagnose_recording(recording, options),
            _ => Err(format!("several recordings and --calibration are for a rig calibrated over its recordings, not --preset {}", Self::PRESETS.join(" or "))),
        }
    }
    /// A generated recording of this joint (`preset` configured as `self`; `nominal` when no
    /// `--set` changed it) and what it conceals.
    fn record(&self, preset: &str, nominal: bool, request: &ScenarioRequest) -> Result<(Table, RigTruth), String>;
}

/// Something done with each joint's bench in turn, until one gives an answer.
pub trait BenchVisitor {
    type Answer;
    fn visit<D: JointBench>(&mut self) -> Option<Self::Answer>;
}

/// The first answer of `visitor` over the registered joints' benches, in registry order.
pub fn find<V: BenchVisitor>(visitor: &mut V) -> Option<V::Answer> {
    crate::each_joint!(visit_each_joint!(visitor))
}

/// `NAME=VALUE` of `--param`.
pub fn effect_setting(setting: &str) -> Result<(&str, f64), String> {
    let (name, value) = setting.split_once('=').ok_or_else(|| format!("--param '{setting}': expected NAME=VALUE"))?;
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((name.trim(), v)),
        Ok(_) => Err(format!("--param '{setting}': not finite")),
        Err(_) => Err(format!("--param '{setting}': '{value}' is not a number")),
    }
}

/// The effect named `id` among `all`, or None for "none"; Err lists the known ids.
pub fn effect_by_id<E: Effect>(id: &str, all: &[E]) -> Result<Option<E>, String> {
    if id == "none" {
        return Ok(None);
    }
    all.iter().copied().find(|e| e.id() == id).map(Some).ok_or_else(|| {
        let ids: Vec<&str> = all.iter().map(|e| e.id()).collect();
        format!("none, {}", ids.join(", "))
    })
}

/// The rig scenario of a request among a joint's effects `all`: each effect and physics at
/// its `typical` magnitudes, then every `--param` by its name, which is one effect's or
/// physics' only.
pub fn scenario<E: Effect>(a: &ScenarioRequest, all: &[E], typical: impl Fn(E) -> Vec<f64>) -> Result<Scenario<E>, String> {
    let mut effects = vec![];
    for id in a.effects.iter().filter(|id| *id != "none") {
        let effect = effect_by_id(id, all).map_err(|known| format!("unknown effect '{id}'; known: {known}"))?;
        effects.extend(effect.map(|e| (e, typical(e))));
    }
    let mut physics = vec![];
    for id in a.physics {
        let kind = Physics::from_id(id).ok_or_else(|| {
            let ids: Vec<&str> = Physics::ALL.iter().map(|k| k.id()).collect();
            format!("unknown physics '{id}'; known: {}", ids.join(", "))
        })?;
        physics.push((kind, kind.typical()));
    }
    let mut setup = vec![];
    for id in a.setup {
        setup.push(SetupError::from_id(id).ok_or_else(|| {
            let ids: Vec<&str> = SetupError::ALL.iter().map(|k| k.id()).collect();
            format!("unknown set-up error '{id}'; known: {}", ids.join(", "))
        })?);
    }
    for text in a.params {
        let (name, value) = effect_setting(text)?;
        let slot = effects
            .iter_mut()
            .find_map(|(e, v)| e.params().iter().position(|p| p.name == name).map(|i| &mut v[i]))
            .or_else(|| physics.iter_mut().find_map(|(k, v)| k.params().iter().position(|p| p.name == name).map(|i| &mut v[i])));
        match slot {
            Some(slot) => *slot = value,
            None => {
                let names: Vec<&str> = effects
                    .iter()
                    .flat_map(|(e, _)| e.params().iter().map(|p| p.name))
                    .chain(physics.iter().flat_map(|(k, _)| k.params().iter().map(|p| p.name)))
                    .collect();
                let takes = if names.is_empty() { "nothing given takes parameters".to_string() } else { format!("the effects and physics given take {}", names.join(", ")) };
                return Err(format!("--param '{text}': {takes}"));
            }
        }
    }
    Ok(Scenario { effects, physics, setup, seed: a.seed, duration: a.duration, sample_time: a.sample_time, logger: a.logger })
}
