//! The library-level commands that the CLI and the Python binding (python/) both call:
//! one code path, so both give the same results and the same error messages.

use crate::diagnose::pipeline::Effect as _;
use crate::diagnose::joint_bench::{self, effect_by_id, effect_setting, BenchVisitor, JointBench, ScenarioRequest};
use crate::diagnose::recording_reader::{GainRecording, RecordingKind, ReadOptions};
use crate::diagnose::rig::generator::{Logger, RigTruth, SAMPLE_TIME_RANGE};
use crate::diagnose::sensors::Truth;
use crate::joints::registry::{self, JointVisitor};
use crate::joints::JointDescriptor;
use crate::diagnose::valve::{self, effects::ValveEffect, VALVE_PRESET};
use crate::physics::pressure_valve::PvParams;
use crate::physics::{BoundRow, ParamError};
use crate::joints::Running;
use crate::simulate::{self as sim, INPUT_REQUIRED};
use crate::table::{show, InputError, Table, TableReader, TableWriter};
use std::path::{Path, PathBuf};

/// Why a command did not complete: bad input (the caller's to fix; exit code 2) or a
/// failure of the work itself (exit code 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ApiError {
    BadInput(String),
    Failed(String),
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ApiError::BadInput(m) | ApiError::Failed(m) => f.write_str(m),
        }
    }
}

fn bad(message: impl std::fmt::Display) -> ApiError {
    ApiError::BadInput(message.to_string())
}

/// Splits `--set NAME=VALUE`.
fn setting(setting: &str) -> Result<(&str, f64), String> {
    let (name, value) = setting.split_once('=').ok_or_else(|| format!("--set '{setting}': expected NAME=VALUE"))?;
    let value: f64 = value.trim().parse().map_err(|_| format!("--set '{setting}': '{value}' is not a number"))?;
    Ok((name.trim(), value))
}

/// Joint `D`'s preset with `--set NAME=VALUE` applied: any variable of its FMU but an
/// output, by its FMU name, through the same rows and ranges.
pub fn configure<D: JointDescriptor>(preset: &str, settings: &[String]) -> Result<D, String> {
    let mut model = D::preset_named(preset)?;
    for text in settings {
        let (name, value) = setting(text)?;
        model.set(name, value).map_err(|e: ParamError| {
            let names: Vec<&str> = D::table().iter().map(|v| v.name.as_str()).collect();
            match (&e, crate::diagnose::recording_reader::likely_meant(name, &names)) {
                (ParamError::Unknown(_), Some(meant)) => format!("--set '{text}': {e}; did you mean {meant}?"),
                _ => format!("--set '{text}': {e}"),
            }
        })?;
    }
    model.validate().map_err(|e| e.to_string())?;
    Ok(model)
}

fn record_valve_table(effect: &str, params: &[String], seed: u64, duration: f64) -> Result<(Table, Concealed), ApiError> {
    let effect = effect_by_id(effect, ValveEffect::ALL)
        .map_err(|known| bad(format!("unknown effect '{effect}' for cea_pressure_valve; known: {known}")))?;
    let mut value = effect.map(|e| e.typical(&valve::bench_valve())[0]);
    for text in params {
        let (name, v) = effect_setting(text).map_err(bad)?;
        match effect.map(|e| (e, e.param())) {
            Some((_, p)) if p.name == name => value = Some(v),
            Some((e, p)) => return Err(bad(format!("--param '{text}': {} takes {}", e.id(), p.name))),
            None => return Err(bad(format!("--param '{text}': effect none takes no parameters"))),
        }
    }
    let (table, truth) = valve::generator::record_valve(effect.zip(value), seed, duration).map_err(bad)?;
    Ok((table, Concealed::Valve(truth)))
}

/// What `waterjoint record` is asked for.
#[derive(Debug, Clone)]
pub struct RecordRequest {
    /// The preset the diagnosis will be told (or cea_pressure_valve).
    pub preset: String,
    /// `--set NAME=VALUE` of the rig's nominal joint (the preset's values otherwise).
    pub settings: Vec<String>,
    pub effects: Vec<String>,
    pub physics: Vec<String>,
    pub setup: Vec<String>,
    /// `NAME=VALUE` of an effect's or physics' parameter.
    pub params: Vec<String>,
    pub seed: u64,
    pub duration: f64,
    pub sample_time: f64,
    /// The logger's departures from sampling in step with the controller.
    pub logger: Logger,
}

/// What a generated recording conceals (`--truth`).
#[derive(serde::Serialize)]
#[serde(untagged)]
pub enum Concealed {
    Rig(RigTruth),
    Valve(Truth),
}

/// A test-rig-like recording (`waterjoint record`) and what it conceals.
pub fn record_table(a: &RecordRequest) -> Result<(Table, Concealed), ApiError> {
    if !(a.duration.is_finite() && a.duration >= 1.0 && a.duration <= 3600.0) {
        return Err(bad(format!("--duration {}: must be between 1 and 3600 s", show(a.duration))));
    }
    let [lo, hi] = SAMPLE_TIME_RANGE;
    if !(a.sample_time >= lo && a.sample_time <= hi) {
        return Err(bad(format!("--sample-time {}: must be between {} and {} s", show(a.sample_time), show(lo), show(hi))));
    }
    if a.preset == VALVE_PRESET {
        if !a.physics.is_empty() || !a.setup.is_empty() || a.effects.len() > 1 || a.sample_time != 1e-3 || !a.settings.is_empty() || a.logger != Logger::default() {
            return Err(bad(format!("--preset {}: takes one --effect and its --param only", a.preset)));
        }
        let effect = a.effects.first().map_or("none", String::as_str);
        return record_valve_table(effect, &a.params, a.seed, a.duration);
    }
    struct Record<'a>(&'a RecordRequest);
    impl BenchVisitor for Record<'_> {
        type Answer = Result<(Table, Concealed), ApiError>;
        fn visit<D: JointBench>(&mut self) -> Option<Self::Answer> {
            let a = self.0;
            D::PRESETS.contains(&a.preset.as_str()).then(|| {
                let joint = configure::<D>(&a.preset, &a.settings).map_err(bad)?;
                let request = ScenarioRequest {
                    effects: &a.effects,
                    physics: &a.physics,
                    setup: &a.setup,
                    params: &a.params,
                    seed: a.seed,
                    duration: a.duration,
                    sample_time: a.sample_time,
                    logger: a.logger,
                };
                let (table, truth) = joint.record(&a.preset, a.settings.is_empty(), &request).map_err(bad)?;
                Ok((table, Concealed::Rig(truth)))
            })
        }
    }
    joint_bench::find(&mut Record(a)).unwrap_or_else(|| Err(bad(format!("{}, {VALVE_PRESET}", unknown_preset(&a.preset)))))
}

/// The bench valve with `--set pvalve.NAME=VALUE` (the FMU's names) or `bench.V_dead=VALUE` [m3].
fn configure_valve(settings: &[String]) -> Result<PvParams, String> {
    let mut valve = valve::bench_valve();
    let rows: Vec<BoundRow<PvParams>> = BoundRow::of_group(|p: &PvParams| p, |p| p).collect();
    for text in settings {
        let (name, value) = setting(text)?;
        match name {
            "bench.V_dead" => valve.v_dead = value,
            name => {
                let row = rows.iter().find(|r| r.name == name).ok_or_else(|| {
                    let names: Vec<&str> = rows.iter().map(|r| r.name.as_str()).collect();
                    format!("--set '{text}': unknown for a pressure valve; known: bench.V_dead, {}", names.join(", "))
                })?;
                row.set(&mut valve, value).map_err(|e| format!("--set '{text}': {e}"))?;
            }
        }
    }
    valve.validate()?;
    Ok(valve)
}

pub use crate::diagnose::joint_bench::Diagnosed;

/// Ambient pressures `--ambient` takes [Pa]: sea level to some 10 km altitude, and a
/// value in bar refused.
const AMBIENT_RANGE: [f64; 2] = [2e4, 1.2e5];

fn diagnose_valve(recording: &Path, options: &ReadOptions, preset: Option<&str>, settings: &[String]) -> Result<Diagnosed, ApiError> {
    if let Some(other) = preset.filter(|p| *p != VALVE_PRESET) {
        return Err(bad(format!(
            "{}: a blocked-port recording (columns i, p_1, p_2) is diagnosed against --preset {VALVE_PRESET}, not {other}",
            recording.display()
        )));
    }
    let valve = configure_valve(settings).map_err(bad)?;
    let rec = GainRecording::read_with(recording, options).map_err(bad)?;
    valve::diagnose_valve(&rec, &valve).map(Diagnosed::Valve).map_err(ApiError::Failed)
}

/// Diagnoses `recordings` (`waterjoint diagnose`): a joint rig recording against `preset`
/// (default: the joint whose recordings its header shows) with `settings`, a blocked-port
/// recording of the pressure servovalve, or the recordings of a bench that calibrates its rig
/// over them (several, or one with an earlier `calibration`'s JSON as its baseline).
pub fn diagnose(recordings: &[PathBuf], options: &ReadOptions, preset: Option<&str>, settings: &[String], calibration: Option<&Path>) -> Result<Diagnosed, ApiError> {
    let [lo, hi] = AMBIENT_RANGE;
    if !(options.ambient >= lo && options.ambient <= hi) {
        return Err(bad(format!("--ambient {}: must be between {} and {} Pa", show(options.ambient), show(lo), show(hi))));
    }
    // A bench whose recordings no header tells reads them under its own preset only.
    struct Headerless<'a> {
        preset: &'a str,
        recordings: &'a [PathBuf],
        options: &'a ReadOptions,
        settings: &'a [String],
        calibration: Option<&'a Path>,
    }
    impl BenchVisitor for Headerless<'_> {
        type Answer = Result<Diagnosed, ApiError>;
        fn visit<D: JointBench>(&mut self) -> Option<Self::Answer> {
            (D::RECORDING.is_none() && D::PRESETS.contains(&self.preset)).then_some(())?;
            Some(configure::<D>(self.preset, self.settings).map_err(bad).and_then(|joint| {
                joint.diagnose_recordings(self.recordings, self.options, self.calibration).map_err(bad)
            }))
        }
    }
    if let Some(preset) = preset {
        if let Some(answer) = joint_bench::find(&mut Headerless { preset, recordings, options, settings, calibration }) {
            return answer;
        }
    }
    let ([recording], None) = (recordings, calibration) else {
        return Err(bad(format!("several recordings and --calibration are for a rig calibrated over its recordings ({})", calibrating_presets().join(", "))));
    };
    let kind = RecordingKind::of_file(recording, options).map_err(bad)?;
    if kind == RecordingKind::ValveBench {
        return diagnose_valve(recording, options, preset, settings);
    }
    struct Diagnose<'a> {
        kind: RecordingKind,
        recording: &'a Path,
        options: &'a ReadOptions,
        preset: Option<&'a str>,
        settings: &'a [String],
    }
    impl BenchVisitor for Diagnose<'_> {
        type Answer = Result<Diagnosed, ApiError>;
        fn visit<D: JointBench>(&mut self) -> Option<Self::Answer> {
            let preset = match self.preset {
                Some(p) => D::PRESETS.contains(&p).then_some(p)?,
                None => (D::RECORDING == Some(self.kind)).then_some(D::PRESETS[0])?,
            };
            Some(configure::<D>(preset, self.settings).map_err(bad).and_then(|joint| joint.diagnose_recording(self.recording, self.options).map_err(bad)))
        }
    }
    // A header that is clearly another joint's recording is not read against this preset.
    // The first joint's kind is also what an unclear header falls to, so its recordings
    // go to the preset's own reader, whose column errors say what is missing.
    struct OwnerOf(RecordingKind);
    impl BenchVisitor for OwnerOf {
        type Answer = (&'static [&'static str], bool);
        fn visit<D: JointBench>(&mut self) -> Option<Self::Answer> {
            (D::RECORDING == Some(self.0)).then_some((D::PRESETS, D::RECORDING == Some(RecordingKind::TIE)))
        }
    }
    if let (Some(p), Some((presets, fallback))) = (preset, joint_bench::find(&mut OwnerOf(kind))) {
        if !fallback && !presets.contains(&p) && registry::all_presets().contains(&p) {
            return Err(bad(format!("{}: {} is diagnosed against --preset {}, not {p}", recording.display(), kind.called(), presets.join(" or "))));
        }
    }
    let unknown = || bad(format!("{}, {VALVE_PRESET}", unknown_preset(preset.unwrap_or_default())));
    joint_bench::find(&mut Diagnose { kind, recording, options, preset, settings }).unwrap_or_else(|| Err(unknown()))
}

/// Why a diagnosis under `preset` writes no report, if it does not.
pub fn no_report(preset: &str) -> Option<&'static str> {
    calibrating_presets().contains(&preset).then_some(joint_bench::NO_CALIBRATION_REPORT)
}

/// The presets of the benches whose recordings no header tells (they calibrate over several).
fn calibrating_presets() -> Vec<&'static str> {
    struct Presets(Vec<&'static str>);
    impl BenchVisitor for Presets {
        type Answer = std::convert::Infallible;
        fn visit<D: JointBench>(&mut self) -> Option<Self::Answer> {
            if D::RECORDING.is_none() {
                self.0.extend(D::PRESETS);
            }
            None
        }
    }
    let mut presets = Presets(vec![]);
    let _ = joint_bench::find(&mut presets);
    presets.0
}

/// [`diagnose`]'s machine-readable result, as JSON text.
pub fn diagnose_json(recordings: &[PathBuf], options: &ReadOptions, preset: Option<&str>, settings: &[String], calibration: Option<&Path>) -> Result<String, ApiError> {
    diagnose(recordings, options, preset, settings, calibration).map(|d| serde_json::to_string(&d).expect("serializable"))
}

/// Options of `waterjoint simulate` besides its files.
#[derive(Debug, Clone)]
pub struct SimulateOptions {
    pub preset: String,
    pub settings: Vec<String>,
    pub tolerance: f64,
    pub step: f64,
    pub max_rows: f64,
    pub max_time: f64,
}

/// What a completed simulation did.
#[derive(Debug, Clone, Copy)]
pub struct SimulationSummary {
    pub seconds: f64,
    pub rows: usize,
    pub accepted: u64,
    pub rejected: u64,
    pub rhs_evals: u64,
}

/// The command-line limits of `simulate`, checked before anything is read (written as
/// negated ranges so that NaN fails them too).
fn check_simulate_flags(o: &SimulateOptions) -> Result<(), String> {
    let [step_lo, step_hi] = sim::STEP_RANGE;
    if !(o.step >= step_lo && o.step <= step_hi) {
        return Err(format!("--step {}: must be between {} and {} s", show(o.step), show(step_lo), show(step_hi)));
    }
    let [tol_lo, tol_hi] = sim::TOLERANCE_RANGE;
    if !(o.tolerance >= tol_lo && o.tolerance <= tol_hi) {
        return Err(format!("--tolerance {}: must be between {} and {}", show(o.tolerance), show(tol_lo), show(tol_hi)));
    }
    if !(o.max_rows >= 1.0) {
        return Err(format!("--max-rows {}: must be at least 1", show(o.max_rows)));
    }
    if !(o.max_time > 0.0) {
        return Err(format!("--max-time {}: must be > 0 s", show(o.max_time)));
    }
    Ok(())
}

/// The input table of `simulate`, readable twice: a pipe or FIFO is copied into an
/// unnamed temporary file first.
fn open_input(path: &Path, optional: &[&str]) -> Result<TableReader, InputError> {
    let cannot = |e: std::io::Error| InputError { file: path.to_path_buf(), line: 0, column: 0, message: format!("cannot open: {e}") };
    let mut file = std::fs::File::open(path).map_err(cannot)?;
    let source: Box<dyn crate::table::Rewind> = if file.metadata().map_err(cannot)?.is_file() {
        Box::new(file)
    } else {
        let mut spool = tempfile::tempfile().map_err(cannot)?;
        std::io::copy(&mut file, &mut spool).map_err(cannot)?;
        std::io::Seek::rewind(&mut spool).map_err(cannot)?;
        Box::new(spool)
    };
    // the header's units as `diagnose` reads them (time[ms], p_S[bar], ...); absolute unless marked g
    let known = [INPUT_REQUIRED, optional].concat();
    let mut conversions = vec![];
    let names = |header: &[&str]| {
        let (names, c) = crate::diagnose::recording_units::resolve(header, &known, &ReadOptions::default())
            .map_err(|(column, message)| InputError { file: path.to_path_buf(), line: 1, column, message })?;
        conversions = names.iter().cloned().zip(c).collect::<Vec<_>>();
        Ok(names)
    };
    let reader = TableReader::from_source_renamed(path, source, INPUT_REQUIRED, optional, names)?;
    let per_column = reader.columns.iter().map(|c| conversions.iter().find(|(n, _)| n == c).map_or((1.0, 0.0), |(_, k)| (k.scale, k.offset))).collect();
    Ok(reader.converted(per_column))
}

fn cannot_write(path: &Path, e: impl std::fmt::Display) -> ApiError {
    ApiError::Failed(format!("cannot write {}: {e} ({} is left as it was)", path.display(), path.display()))
}

/// Simulates the input CSV at `input` with zero-order hold into the CSV `out`
/// (`waterjoint simulate`); `out` is replaced only by a complete result.
pub fn simulate(options: &SimulateOptions, input: &Path, out: &Path) -> Result<SimulationSummary, ApiError> {
    check_simulate_flags(options).map_err(bad)?;
    struct Simulate<'a> {
        options: &'a SimulateOptions,
        input: &'a Path,
        out: &'a Path,
    }
    impl JointVisitor for Simulate<'_> {
        type Answer = Result<SimulationSummary, ApiError>;
        fn visit<D: JointDescriptor>(&mut self) -> Option<Self::Answer> {
            let o = self.options;
            D::PRESETS.contains(&o.preset.as_str()).then(|| {
                let model = configure::<D>(&o.preset, &o.settings).map_err(bad)?;
                simulate_model(o, self.input, self.out, model)
            })
        }
    }
    registry::find(&mut Simulate { options, input, out }).unwrap_or_else(|| Err(bad(unknown_preset(&options.preset))))
}

/// The error of a preset no joint has.
fn unknown_preset(name: &str) -> String {
    format!("unknown preset '{name}'; known presets: {}", registry::all_presets().join(", "))
}

/// `simulate` on a configured model.
fn simulate_model<M: JointDescriptor>(options: &SimulateOptions, input: &Path, out: &Path, mut model: M) -> Result<SimulationSummary, ApiError> {
    let (command, why) = model.command_column();
    if crate::atomic_file::same_file(out, input) {
        return Err(bad(format!(
            "--out {} and --input {} are the same file: refusing to overwrite it; choose another --out",
            out.display(),
            input.display()
        )));
    }
    let mut reader = open_input(input, M::INPUT_COLUMNS).map_err(bad)?;
    if reader.column_index(command).is_none() {
        return Err(bad(format!("{}:1: missing required column '{command}'{why}", input.display())));
    }
    let span = sim::check_inputs(&mut reader, &model).map_err(bad)?;
    let columns = sim::output_columns::<M>();
    let rows = span.check_work(options.step, options.max_rows, options.max_time, columns.len()).map_err(|e| bad(format!("{}: {e}", input.display())))?;
    let mut joint = model.build(options.tolerance, span.t0).map_err(bad)?;
    let mut writer = TableWriter::create(out, &columns).map_err(|e| cannot_write(out, e))?;
    match sim::simulate_stream(&mut model, &mut joint, &mut reader, &span, options.step, rows, &mut writer) {
        Ok(()) => {}
        Err(sim::SimError::Input(e)) => return Err(bad(e)),
        Err(sim::SimError::Write(e)) => return Err(cannot_write(out, e)),
        Err(sim::SimError::Integration(m)) => {
            return Err(ApiError::Failed(format!("simulation failed: {m}\n({} is left as it was)", out.display())));
        }
    }
    writer.commit().map_err(|e| cannot_write(out, e))?;
    let stats = joint.stats();
    Ok(SimulationSummary { seconds: joint.time() - span.t0, rows, accepted: stats.accepted, rejected: stats.rejected, rhs_evals: stats.rhs_evals })
}

/// `waterjoint package --calibration RESULT.json`: the FMU of the joint whose preset the
/// result names, starting at its `calibrated_parameters` (resolved from the diagnosis: what
/// replaces a preset value and what adds to it); written to `out`, or next to the default
/// FMUs as `fmu/<identifier>_calibrated.fmu`. The path and size written.
pub fn package_calibrated(library: &Path, calibration: &Path, out: Option<&Path>) -> Result<(PathBuf, u64), ApiError> {
    let shown = calibration.display();
    let text = std::fs::read_to_string(calibration).map_err(|e| bad(format!("--calibration {shown}: {e}")))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(format!("--calibration {shown}: not JSON: {e}")))?;
    let preset = json.get("preset").and_then(|p| p.as_str()).ok_or_else(|| bad(format!("--calibration {shown}: no \"preset\": not a diagnosis's --json")))?;
    let values = json.get("calibrated_parameters").and_then(|v| v.as_object()).ok_or_else(|| bad(format!("--calibration {shown}: no \"calibrated_parameters\"")))?;
    let mut settings = vec![];
    for (name, value) in values {
        let value = value.as_f64().ok_or_else(|| bad(format!("--calibration {shown}: calibrated_parameters.{name} is not a number")))?;
        settings.push(format!("{name}={value:e}"));
    }
    struct Package<'a> {
        library: &'a Path,
        preset: &'a str,
        settings: &'a [String],
        out: Option<&'a Path>,
        name: String,
    }
    impl JointVisitor for Package<'_> {
        type Answer = Result<(PathBuf, u64), ApiError>;
        fn visit<D: JointDescriptor>(&mut self) -> Option<Self::Answer> {
            D::PRESETS.contains(&self.preset).then_some(())?;
            let out = self.out.map_or_else(|| PathBuf::from(format!("fmu/{}_calibrated.fmu", D::IDENTIFIER)), Path::to_path_buf);
            Some(configure::<D>(self.preset, self.settings).map_err(|e| bad(format!("calibrated_parameters: {e}"))).and_then(|model| {
                crate::package::write_calibrated_fmu::<D>(self.library, &out, &model, &self.name).map(|size| (out, size)).map_err(ApiError::Failed)
            }))
        }
    }
    let name = calibration.file_stem().map_or_else(|| "calibration".to_string(), |s| s.to_string_lossy().into_owned());
    registry::find(&mut Package { library, preset, settings: &settings, out, name }).unwrap_or_else(|| Err(bad(format!("--calibration {shown}: {}", unknown_preset(preset)))))
}
