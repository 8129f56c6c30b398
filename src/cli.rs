//! The `waterjoint` command line, kept thin: parse, call the library, report.

use crate::atomic_file::{self, is_within, same_file, AtomicDir};
use crate::diagnose::recording_reader::ReadOptions;
use crate::diagnose::recording_units::DEFAULT_AMBIENT;
use crate::joints::flow_rotary::FlowRotary;
use crate::joints::rotary::PRESETS;
use crate::joints::rotary_model::{RotaryModel, VALVE_PRESSURE};
use crate::joints::linear::LINEAR_PRESETS;
use crate::joints::linear_model::LinearModel;
use crate::joints::{Running, DEFAULT_TOLERANCE};
use crate::physics::pressure_valve::PvParams;
use crate::physics::{BoundRow, ParamError};
use crate::simulate::{self as sim, INPUT_REQUIRED};
use crate::table::{show, InputError, Table, TableReader, TableWriter};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "waterjoint", version, about = "Water-hydraulic robot joint: simulation, FMU packaging, mismatch diagnosis")]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate an input CSV (time,u[,i][,tau_ext][,p_S][,p_T]; the linear joint's presets: time,u[,F_ext][,p_S][,p_T]) with zero-order hold.
    Simulate {
        /// maestro_water, iha_tapwater, or the linear joint's cea_linear_with_passive, cea_linear_without_passive.
        #[arg(long, default_value = "maestro_water")]
        preset: String,
        #[arg(long)]
        input: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Any FMU variable but an output, by its FMU name, inside its declared range (e.g. load.M_x=0, theta_0=0.5, valve_type=1).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        settings: Vec<String>,
        #[arg(long, default_value_t = DEFAULT_TOLERANCE, allow_negative_numbers = true)]
        tolerance: f64,
        /// Output step in seconds.
        #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
        step: f64,
        /// Most output rows a run may write (refused before it starts).
        #[arg(long, default_value_t = sim::DEFAULT_MAX_ROWS, allow_negative_numbers = true)]
        max_rows: f64,
        /// Most simulated seconds a run may take (refused before it starts).
        #[arg(long, default_value_t = sim::DEFAULT_MAX_TIME, allow_negative_numbers = true)]
        max_time: f64,
    },
    /// Diagnose a test-rig recording: where it differs from the model, which physics is missing, fitted.
    Diagnose {
        /// Recording CSV: time,u,theta[,omega][,p_A][,p_B][,p_S][,p_T][,tau_ext], SI units; or a
        /// pressure servovalve's blocked-port recording: time,i,p_1,p_2[,p_S][,p_T] (i in mA).
        /// A header column may give its unit in brackets: time[ms], theta[deg], p_A[bar], p_B[barg].
        recording: PathBuf,
        /// The pressure columns are gauge (the ambient pressure is added), unless their unit says `a`.
        #[arg(long)]
        gauge: bool,
        /// Ambient pressure [Pa] added to gauge readings.
        #[arg(long, default_value_t = DEFAULT_AMBIENT, allow_negative_numbers = true)]
        ambient: f64,
        /// The header's column SOURCE is the recording's TARGET (e.g. theta=Angle or theta=Angle[deg]).
        #[arg(long = "column", value_name = "TARGET=SOURCE")]
        columns: Vec<String>,
        /// Joint preset (default maestro_water); blocked-port recordings use cea_pressure_valve.
        #[arg(long)]
        preset: Option<String>,
        /// A parameter of the preset, NAME=VALUE (as for simulate; for a blocked-port recording pvalve.* or bench.V_dead).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        settings: Vec<String>,
        /// Directory for the report (index.html, report.md, SVG plots).
        #[arg(long)]
        report: Option<PathBuf>,
        /// File for the machine-readable result.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Write a test-rig-like recording with concealed effects (or none), physics outside the library and set-up errors.
    Record {
        /// Joint preset (the one the diagnosis will be told), or cea_pressure_valve for a blocked-port recording of the pressure servovalve.
        #[arg(long, default_value = "maestro_water")]
        preset: String,
        /// Library effect id, repeatable for several at once (coulomb_friction, internal_leakage, valve_offset,
        /// valve_overlap, entrained_air, gravity_load; for cea_pressure_valve one of pilot_leakage, current_offset,
        /// torque_motor_gain) or none.
        #[arg(long = "effect", value_name = "ID")]
        effects: Vec<String>,
        /// Physics outside the candidate library, repeatable (pressure_gain, pressure_offset, pressure_drift,
        /// supply_resistance, gain_asymmetry, dead_time, position_friction, seal_friction).
        #[arg(long = "physics", value_name = "ID")]
        physics: Vec<String>,
        /// A set-up error of the recording, repeatable (command_sign, theta_sign, swapped_chambers, other_rig).
        #[arg(long = "setup", value_name = "ID")]
        setup: Vec<String>,
        /// Parameter of an effect or physics, NAME=VALUE (defaults: typical magnitudes; names are distinct across all).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        params: Vec<String>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
        /// Also write what was concealed (effects, parameters, note, nuisance) to this JSON file.
        #[arg(long)]
        truth: Option<PathBuf>,
        #[arg(long, default_value_t = 12.0, allow_negative_numbers = true)]
        duration: f64,
        /// The recorder's sample time in seconds (0.0005 to 0.01; the controller runs at 1 kHz, or at the recorder's rate if slower).
        #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
        sample_time: f64,
    },
    /// The CEA pressure-control servovalve (seed 000 §4): gain curve, Bode plots, eq. 30 fit.
    PressureValve {
        #[arg(long, default_value = "out/pressure_valve")]
        out: PathBuf,
    },
    /// Package the FMI 2.0 Co-Simulation FMUs, the rotary and the linear joint (after cargo build --release).
    Package {
        #[arg(long, default_value = "fmu/WaterJoint.fmu")]
        out: PathBuf,
        /// The linear joint's FMU; default: WaterLinearJoint.fmu next to --out.
        #[arg(long)]
        linear_out: Option<PathBuf>,
        /// The shared library to ship; default: libwaterjoint.so next to this executable.
        #[arg(long)]
        library: Option<PathBuf>,
    },
}

/// Exit code for bad input (files, arguments, parameters), as clap uses for usage errors.
const EXIT_BAD_INPUT: u8 = 2;
const EXIT_FAILED: u8 = 1;

fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(EXIT_BAD_INPUT)
}

/// Splits `--set NAME=VALUE`.
fn setting(setting: &str) -> Result<(&str, f64), String> {
    let (name, value) = setting.split_once('=').ok_or_else(|| format!("--set '{setting}': expected NAME=VALUE"))?;
    let value: f64 = value.trim().parse().map_err(|_| format!("--set '{setting}': '{value}' is not a number"))?;
    Ok((name.trim(), value))
}

/// A preset with `--set NAME=VALUE` applied: any variable of the FMU but an output, by
/// its FMU name, through the same rows and ranges.
pub fn configure(preset: &str, settings: &[String]) -> Result<RotaryModel, String> {
    let mut model = RotaryModel::preset(preset)?;
    for text in settings {
        let (name, value) = setting(text)?;
        model.set(name, value).map_err(|e: ParamError| format!("--set '{text}': {e}"))?;
    }
    model.validate().map_err(|e| e.to_string())?;
    Ok(model)
}

fn write_file(path: &Path, content: &str) -> Result<(), ExitCode> {
    atomic_file::write(path, content).map_err(|e| cannot_write(path, e))
}

fn cannot_write(path: &Path, e: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: cannot write {}: {e} ({} is left as it was)", path.display(), path.display());
    ExitCode::from(EXIT_FAILED)
}

/// Refuses an output that is also an input (it would be destroyed while being read, or
/// replaced by the other output), naming both; checked before any work.
fn distinct(output: (&str, &Path), other: (&str, &Path)) -> Result<(), ExitCode> {
    if same_file(output.1, other.1) {
        return Err(bad_input(format!(
            "{} {} and {} {} are the same file: refusing to overwrite it; choose another {}",
            output.0,
            output.1.display(),
            other.0,
            other.1.display(),
            output.0
        )));
    }
    Ok(())
}

/// Refuses a report directory that holds `input` (replacing the directory would delete
/// it), is a file, or holds files no report writes (they would go with the old report).
fn replaceable_dir(flag: &str, dir: &Path, inputs: &[(&str, &Path)], known: &[&str]) -> Result<(), ExitCode> {
    for (what, path) in inputs {
        if is_within(path, dir) {
            return Err(bad_input(format!(
                "{flag} {} contains {what} {}: the directory is replaced as a whole; choose another {flag}",
                dir.display(),
                path.display()
            )));
        }
    }
    if dir.exists() && !dir.is_dir() {
        return Err(bad_input(format!("{flag} {}: is not a directory", dir.display())));
    }
    match atomic_file::foreign_entries(dir, known) {
        Ok(foreign) if foreign.is_empty() => Ok(()),
        Ok(foreign) => Err(bad_input(format!(
            "{flag} {} holds files it does not write ({}): it is replaced as a whole; choose a new or empty directory",
            dir.display(),
            foreign.join(", ")
        ))),
        Err(e) => Err(bad_input(format!("{flag} {}: {e}", dir.display()))),
    }
}

/// Writes a generated recording and, if asked, what it conceals.
fn write_recording(table: &Table, concealed: &impl serde::Serialize, out: &Path, truth: Option<&Path>) -> ExitCode {
    if let Err(e) = table.write(out) {
        return cannot_write(out, e);
    }
    if let Some(path) = truth {
        if let Err(code) = write_file(path, &serde_json::to_string_pretty(concealed).expect("serializable")) {
            return code;
        }
    }
    eprintln!("wrote {} ({} samples)", out.display(), table.rows.len());
    ExitCode::SUCCESS
}

/// `NAME=VALUE` of an effect parameter.
fn effect_setting(setting: &str) -> Result<(&str, f64), String> {
    let (name, value) = setting.split_once('=').ok_or_else(|| format!("--param '{setting}': expected NAME=VALUE"))?;
    match value.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((name.trim(), v)),
        Ok(_) => Err(format!("--param '{setting}': not finite")),
        Err(_) => Err(format!("--param '{setting}': '{value}' is not a number")),
    }
}

/// The effect named `id` among `all`, or None for "none"; Err lists the known ids.
fn effect_by_id<E: Copy>(id: &str, all: &[E], id_of: impl Fn(E) -> &'static str) -> Result<Option<E>, String> {
    if id == "none" {
        return Ok(None);
    }
    all.iter().copied().find(|&e| id_of(e) == id).map(Some).ok_or_else(|| {
        let ids: Vec<&str> = all.iter().map(|&e| id_of(e)).collect();
        format!("none, {}", ids.join(", "))
    })
}

fn record_valve(effect: &str, params: &[String], seed: u64, out: &Path, truth: Option<&Path>, duration: f64) -> ExitCode {
    use crate::diagnose::pipeline::Effect as _;
    use crate::diagnose::valve::{effects::ValveEffect, generator::record_valve};
    let effect = match effect_by_id(effect, &ValveEffect::ALL, |e| e.id()) {
        Ok(e) => e,
        Err(known) => return bad_input(format!("unknown effect '{effect}' for cea_pressure_valve; known: {known}")),
    };
    let mut value = effect.map(|e| e.typical());
    for setting in params {
        let (name, v) = match effect_setting(setting) {
            Ok(p) => p,
            Err(e) => return bad_input(e),
        };
        match effect.map(|e| (e, e.param())) {
            Some((_, p)) if p.name == name => value = Some(v),
            Some((e, p)) => return bad_input(format!("--param '{setting}': {} takes {}", e.id(), p.name)),
            None => return bad_input(format!("--param '{setting}': effect none takes no parameters")),
        }
    }
    match record_valve(effect.zip(value), seed, duration) {
        Ok((table, concealed)) => write_recording(&table, &concealed, out, truth),
        Err(e) => bad_input(e),
    }
}

/// What `waterjoint record` was asked for.
struct RecordArgs {
    preset: String,
    effects: Vec<String>,
    physics: Vec<String>,
    setup: Vec<String>,
    params: Vec<String>,
    seed: u64,
    out: PathBuf,
    truth: Option<PathBuf>,
    duration: f64,
    sample_time: f64,
}

/// The rig scenario of `waterjoint record`: each effect and physics at its typical
/// magnitudes, then every `--param` by its name, which is one effect's or physics' only.
fn rig_scenario(a: &RecordArgs) -> Result<crate::diagnose::rig::generator::Scenario, String> {
    use crate::diagnose::pipeline::Effect as _;
    use crate::diagnose::rig::effects::Effect;
    use crate::diagnose::rig::generator::{Physics, Scenario, SetupError};
    let mut effects = vec![];
    for id in a.effects.iter().filter(|id| *id != "none") {
        let effect = effect_by_id(id, &Effect::ALL, |e| e.id()).map_err(|known| format!("unknown effect '{id}'; known: {known}"))?;
        effects.extend(effect.map(|e| (e, e.typical())));
    }
    let mut physics = vec![];
    for id in &a.physics {
        let kind = Physics::from_id(id).ok_or_else(|| {
            let ids: Vec<&str> = Physics::ALL.iter().map(|k| k.id()).collect();
            format!("unknown physics '{id}'; known: {}", ids.join(", "))
        })?;
        physics.push((kind, kind.typical()));
    }
    let mut setup = vec![];
    for id in &a.setup {
        setup.push(SetupError::from_id(id).ok_or_else(|| {
            let ids: Vec<&str> = SetupError::ALL.iter().map(|k| k.id()).collect();
            format!("unknown set-up error '{id}'; known: {}", ids.join(", "))
        })?);
    }
    for text in &a.params {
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
    Ok(Scenario { effects, physics, setup, seed: a.seed, duration: a.duration, sample_time: a.sample_time })
}

fn record(a: &RecordArgs) -> ExitCode {
    use crate::diagnose::rig::generator::{record_preset, SAMPLE_TIME_RANGE};
    if let Some(Err(code)) = a.truth.as_deref().map(|truth| distinct(("--truth", truth), ("--out", &a.out))) {
        return code;
    }
    if !(a.duration.is_finite() && a.duration >= 1.0 && a.duration <= 3600.0) {
        return bad_input(format!("--duration {}: must be between 1 and 3600 s", show(a.duration)));
    }
    let [lo, hi] = SAMPLE_TIME_RANGE;
    if !(a.sample_time >= lo && a.sample_time <= hi) {
        return bad_input(format!("--sample-time {}: must be between {} and {} s", show(a.sample_time), show(lo), show(hi)));
    }
    if a.preset == crate::diagnose::valve::VALVE_PRESET {
        if !a.physics.is_empty() || !a.setup.is_empty() || a.effects.len() > 1 || a.sample_time != 1e-3 {
            return bad_input(format!("--preset {}: takes one --effect and its --param only", a.preset));
        }
        let effect = a.effects.first().map_or("none", String::as_str);
        return record_valve(effect, &a.params, a.seed, &a.out, a.truth.as_deref(), a.duration);
    }
    if FlowRotary::preset(&a.preset).is_none() {
        return bad_input(format!("unknown preset '{}'; known presets: {}, {}", a.preset, PRESETS.join(", "), crate::diagnose::valve::VALVE_PRESET));
    }
    let scenario = match rig_scenario(a) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    match record_preset(&a.preset, &scenario) {
        Ok((table, concealed)) => write_recording(&table, &concealed, &a.out, a.truth.as_deref()),
        Err(e) => bad_input(e),
    }
}

/// Writes the JSON result and the report of a diagnosis, if asked: the report is built
/// beside `report` and swapped in, so no file of an earlier report stays.
fn write_outputs(
    recording: &Path,
    result: &impl serde::Serialize,
    json: Option<&Path>,
    report: Option<&Path>,
    write_report: impl Fn(&Path, &str) -> Result<(), String>,
) -> ExitCode {
    if let Some(path) = json {
        if let Err(code) = write_file(path, &serde_json::to_string_pretty(result).expect("serializable")) {
            return code;
        }
    }
    if let Some(dir) = report {
        let name = recording.file_name().map_or_else(|| recording.display().to_string(), |n| n.to_string_lossy().into_owned());
        let built = match AtomicDir::create(dir) {
            Ok(b) => b,
            Err(e) => return cannot_write(dir, e),
        };
        if let Err(e) = write_report(built.path(), &name) {
            eprintln!("error: {e} ({} is left as it was)", dir.display());
            return ExitCode::from(EXIT_FAILED);
        }
        if let Err(e) = built.commit() {
            return cannot_write(dir, e);
        }
        println!("report: {}", dir.join("index.html").display());
    }
    ExitCode::SUCCESS
}

/// The bench valve with `--set pvalve.NAME=VALUE` (the FMU's names) or `bench.V_dead=VALUE` [m3].
fn configure_valve(settings: &[String]) -> Result<PvParams, String> {
    let mut valve = crate::diagnose::valve::bench_valve();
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

fn diagnose_valve(recording: &Path, options: &ReadOptions, preset: Option<&str>, settings: &[String], report: Option<&Path>, json: Option<&Path>) -> ExitCode {
    use crate::diagnose::recording_reader::GainRecording;
    use crate::diagnose::valve::{diagnose_valve, report::write_valve_report, VALVE_PRESET};
    if let Some(other) = preset.filter(|p| *p != VALVE_PRESET) {
        return bad_input(format!("{}: a blocked-port recording (columns i, p_1, p_2) is diagnosed against --preset {VALVE_PRESET}, not {other}", recording.display()));
    }
    let valve = match configure_valve(settings) {
        Ok(v) => v,
        Err(e) => return bad_input(e),
    };
    let rec = match GainRecording::read_with(recording, options) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let result = match diagnose_valve(&rec, &valve) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_FAILED);
        }
    };
    println!("verdict: {}\n{}", result.verdict, result.summary);
    write_outputs(recording, &result, json, report, |dir, name| write_valve_report(dir, &result, name))
}

/// Refuses outputs that would overwrite the recording or each other, before any work.
fn check_diagnose_outputs(recording: &Path, report: Option<&Path>, json: Option<&Path>) -> Result<(), ExitCode> {
    if let Some(json) = json {
        distinct(("--json", json), ("the recording", recording))?;
    }
    if let Some(dir) = report {
        let mut inputs = vec![("the recording", recording)];
        inputs.extend(json.map(|j| ("--json", j)));
        replaceable_dir("--report", dir, &inputs, crate::diagnose::report::REPORT_FILES)?;
    }
    Ok(())
}

/// Ambient pressures `--ambient` takes [Pa]: sea level to some 10 km altitude, and a
/// value in bar refused.
const AMBIENT_RANGE: [f64; 2] = [2e4, 1.2e5];

fn diagnose(recording: &Path, options: &ReadOptions, preset: Option<&str>, settings: &[String], report: Option<&Path>, json: Option<&Path>) -> ExitCode {
    use crate::diagnose::recording_reader::{Kind, RigRecording};
    use crate::diagnose::rig::{diagnose, report::write_report, Settings};
    if let Err(code) = check_diagnose_outputs(recording, report, json) {
        return code;
    }
    let [lo, hi] = AMBIENT_RANGE;
    if !(options.ambient >= lo && options.ambient <= hi) {
        return bad_input(format!("--ambient {}: must be between {} and {} Pa", show(options.ambient), show(lo), show(hi)));
    }
    match Kind::of_file(recording, options) {
        Ok(Kind::ValveBench) => return diagnose_valve(recording, options, preset, settings, report, json),
        Ok(Kind::Joint) => {}
        Err(e) => return bad_input(e),
    }
    let model = match configure(preset.unwrap_or("maestro_water"), settings) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    let (params, supply) = (model.params.clone(), model.supply());
    let rec = match RigRecording::read_with(recording, options) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let result = diagnose(&rec, &params, supply, &Settings::default());
    println!("verdict: {}\n{}", result.verdict, result.details.summary);
    write_outputs(recording, &result, json, report, |dir, name| write_report(dir, &result, name))
}

/// The pressure servovalve's figures, built beside `out` and swapped in.
fn pressure_valve(out: &Path) -> ExitCode {
    if out.exists() && !out.is_dir() {
        return bad_input(format!("--out {}: is not a directory", out.display()));
    }
    let built = match AtomicDir::create(out) {
        Ok(b) => b,
        Err(e) => return cannot_write(out, e),
    };
    let summary = match crate::pressure_valve::run_scenarios(built.path()) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e} ({} is left as it was)", out.display());
            return ExitCode::from(EXIT_FAILED);
        }
    };
    let names: Vec<&str> = summary.files.iter().filter_map(|f| f.file_name()?.to_str()).collect();
    // Only files an earlier run wrote may go with the old directory.
    match atomic_file::foreign_entries(out, &names) {
        Ok(foreign) if foreign.is_empty() => {}
        Ok(foreign) => {
            return bad_input(format!("--out {} holds files it does not write ({}): it is replaced as a whole; choose a new or empty directory", out.display(), foreign.join(", ")));
        }
        Err(e) => return cannot_write(out, e),
    }
    if let Err(e) = final_file_names(&built.path().join("summary.json"), built.path(), out) {
        return cannot_write(out, e);
    }
    if let Err(e) = built.commit() {
        return cannot_write(out, e);
    }
    println!("{}", std::fs::read_to_string(out.join("README.md")).unwrap_or_default());
    println!("written to {}", out.display());
    ExitCode::SUCCESS
}

/// summary.json names its files under the directory they were written in, here the
/// temporary `built`: name them under `out`, where they end up (the temporary's name is
/// random, so replacing it as text touches nothing else).
fn final_file_names(summary: &Path, built: &Path, out: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(summary).map_err(|e| e.to_string())?;
    let json_text = |p: &Path| {
        let quoted = serde_json::to_string(&p.display().to_string()).expect("serializable");
        quoted[1..quoted.len() - 1].to_string()
    };
    std::fs::write(summary, text.replace(&json_text(built), &json_text(out))).map_err(|e| e.to_string())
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
    TableReader::from_source(path, source, INPUT_REQUIRED, optional)
}

/// The command-line limits of `simulate`, checked before anything is read (written as
/// negated ranges so that NaN fails them too).
fn check_simulate_flags(tolerance: f64, step: f64, max_rows: f64, max_time: f64) -> Result<(), String> {
    let [step_lo, step_hi] = sim::STEP_RANGE;
    if !(step >= step_lo && step <= step_hi) {
        return Err(format!("--step {}: must be between {} and {} s", show(step), show(step_lo), show(step_hi)));
    }
    let [tol_lo, tol_hi] = sim::TOLERANCE_RANGE;
    if !(tolerance >= tol_lo && tolerance <= tol_hi) {
        return Err(format!("--tolerance {}: must be between {} and {}", show(tolerance), show(tol_lo), show(tol_hi)));
    }
    if !(max_rows >= 1.0) {
        return Err(format!("--max-rows {}: must be at least 1", show(max_rows)));
    }
    if !(max_time > 0.0) {
        return Err(format!("--max-time {}: must be > 0 s", show(max_time)));
    }
    Ok(())
}

struct SimulateArgs {
    preset: String,
    input: PathBuf,
    out: PathBuf,
    settings: Vec<String>,
    tolerance: f64,
    step: f64,
    max_rows: f64,
    max_time: f64,
}

fn simulate(a: SimulateArgs) -> ExitCode {
    if let Err(e) = check_simulate_flags(a.tolerance, a.step, a.max_rows, a.max_time) {
        return bad_input(e);
    }
    if LINEAR_PRESETS.contains(&a.preset.as_str()) {
        return match configure_linear(&a.preset, &a.settings) {
            Ok(model) => simulate_model(&a, model, "u", String::new(), |m, rtol, t0| m.build(rtol, t0)),
            Err(e) => bad_input(e),
        };
    }
    match configure(&a.preset, &a.settings) {
        Ok(model) => {
            let command = if model.valve_type == VALVE_PRESSURE { "i" } else { "u" };
            let why = format!(" (the valve command of valve_type = {})", model.valve_type);
            simulate_model(&a, model, command, why, |m, rtol, t0| m.build(rtol, t0))
        }
        Err(e) => bad_input(e),
    }
}

/// The linear joint's preset with `--set NAME=VALUE` applied, as [`configure`] does.
fn configure_linear(preset: &str, settings: &[String]) -> Result<LinearModel, String> {
    let mut model = LinearModel::preset(preset)?;
    for text in settings {
        let (name, value) = setting(text)?;
        model.set(name, value).map_err(|e: ParamError| format!("--set '{text}': {e}"))?;
    }
    model.validate().map_err(|e| e.to_string())?;
    Ok(model)
}

/// `simulate` on a configured model; `command` is the required command column, `why` says why.
fn simulate_model<M: sim::Simulated, J: Running<M, M::Outputs>>(
    a: &SimulateArgs,
    mut model: M,
    command: &str,
    why: String,
    build: impl FnOnce(&M, f64, f64) -> Result<J, ParamError>,
) -> ExitCode {
    if let Err(code) = distinct(("--out", &a.out), ("--input", &a.input)) {
        return code;
    }
    let mut reader = match open_input(&a.input, M::INPUT_COLUMNS) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    if reader.column_index(command).is_none() {
        return bad_input(format!("{}:1: missing required column '{command}'{why}", a.input.display()));
    }
    let span = match sim::check_inputs(&mut reader, &model) {
        Ok(s) => s,
        Err(e) => return bad_input(e),
    };
    let rows = match span.check_work(a.step, a.max_rows, a.max_time) {
        Ok(r) => r,
        Err(e) => return bad_input(format!("{}: {e}", a.input.display())),
    };
    let mut joint = match build(&model, a.tolerance, span.t0) {
        Ok(j) => j,
        Err(e) => return bad_input(e),
    };
    let mut writer = match TableWriter::create(&a.out, &sim::output_columns::<M>()) {
        Ok(w) => w,
        Err(e) => return cannot_write(&a.out, e),
    };
    match sim::simulate_stream(&mut model, &mut joint, &mut reader, &span, a.step, rows, &mut writer) {
        Ok(()) => {}
        Err(sim::SimError::Input(e)) => return bad_input(e),
        Err(sim::SimError::Write(e)) => return cannot_write(&a.out, e),
        Err(sim::SimError::Integration(m)) => {
            eprintln!("error: simulation failed: {m}\n({} is left as it was)", a.out.display());
            return ExitCode::from(EXIT_FAILED);
        }
    }
    if let Err(e) = writer.commit() {
        return cannot_write(&a.out, e);
    }
    eprintln!(
        "simulated {:.3} s: {rows} rows -> {} ({} steps, {} rejected, {} RHS evaluations)",
        joint.time() - span.t0,
        a.out.display(),
        joint.stats().accepted,
        joint.stats().rejected,
        joint.stats().rhs_evals
    );
    ExitCode::SUCCESS
}

pub fn run(cli: Cli) -> ExitCode {
    atomic_file::remove_on_interrupt();
    match cli.command {
        Command::PressureValve { out } => pressure_valve(&out),
        Command::Diagnose { recording, gauge, ambient, columns, preset, settings, report, json } => {
            let options = ReadOptions { gauge, ambient, columns };
            diagnose(&recording, &options, preset.as_deref(), &settings, report.as_deref(), json.as_deref())
        }
        Command::Record { preset, effects, physics, setup, params, seed, out, truth, duration, sample_time } => {
            record(&RecordArgs { preset, effects, physics, setup, params, seed, out, truth, duration, sample_time })
        }
        Command::Package { out, linear_out, library } => {
            let Some(library) = library.or_else(crate::package::default_library) else {
                return bad_input("cannot locate libwaterjoint.so; pass --library");
            };
            let linear_out = linear_out.unwrap_or_else(|| out.with_file_name("WaterLinearJoint.fmu"));
            let (out_p, linear_p, library_p) = (out.as_path(), linear_out.as_path(), library.as_path());
            for pair in [(("--out", out_p), ("--library", library_p)), (("--linear-out", linear_p), ("--library", library_p)), (("--out", out_p), ("--linear-out", linear_p))] {
                if let Err(code) = distinct(pair.0, pair.1) {
                    return code;
                }
            }
            let written = crate::package::write_fmu(&library, &out)
                .map(|size| (out.as_path(), size))
                .and_then(|rotary| crate::package::write_linear_fmu(&library, &linear_out).map(|size| [rotary, (linear_out.as_path(), size)]));
            match written {
                Ok(fmus) => {
                    for (path, size) in fmus {
                        eprintln!("wrote {} ({size} bytes)", path.display());
                    }
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(EXIT_FAILED)
                }
            }
        }
        Command::Simulate { preset, input, out, settings, tolerance, step, max_rows, max_time } => {
            simulate(SimulateArgs { preset, input, out, settings, tolerance, step, max_rows, max_time })
        }
    }
}
