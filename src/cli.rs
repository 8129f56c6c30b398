//! The `waterjoint` command line, kept thin: parse, call the library, report.

use crate::joint::{Joint, DEFAULT_TOLERANCE};
use crate::physics::{InitialState, ParamError, Params, PRESETS};
use crate::simulate::{simulate_table, INPUT_OPTIONAL, INPUT_REQUIRED};
use crate::table::Table;
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "waterjoint", version, about = "Water-hydraulic robot joint: simulation, FMU packaging, mismatch diagnosis")]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate an input CSV (time,u[,tau_ext][,p_S][,p_T]) with zero-order hold.
    Simulate {
        #[arg(long, default_value = "maestro_water")]
        preset: String,
        #[arg(long)]
        input: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Parameter or initial value, NAME=VALUE (e.g. load.M_x=0, theta_0=0.5).
        #[arg(long = "set", value_name = "NAME=VALUE")]
        settings: Vec<String>,
        #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
        tolerance: f64,
        /// Output step in seconds.
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
    },
    /// Diagnose a test-rig recording: where it differs from the model, which physics is missing, fitted.
    Diagnose {
        /// Recording CSV: time,u,theta[,omega][,p_A][,p_B][,p_S][,p_T][,tau_ext], SI units; or a
        /// pressure servovalve's blocked-port recording: time,i,p_1,p_2[,p_S][,p_T] (i in mA).
        recording: PathBuf,
        /// Joint preset (default maestro_water); blocked-port recordings use cea_pressure_valve.
        #[arg(long)]
        preset: Option<String>,
        #[arg(long = "set", value_name = "NAME=VALUE")]
        settings: Vec<String>,
        /// Directory for the report (index.html, report.md, SVG plots).
        #[arg(long)]
        report: Option<PathBuf>,
        /// File for the machine-readable result.
        #[arg(long)]
        json: Option<PathBuf>,
    },
    /// Write a test-rig-like recording with one concealed effect (or none).
    Record {
        /// Joint preset, or cea_pressure_valve for a blocked-port recording of the pressure servovalve.
        #[arg(long, default_value = "maestro_water")]
        preset: String,
        /// Effect id (coulomb_friction, internal_leakage, valve_offset, valve_overlap, entrained_air, gravity_load;
        /// for cea_pressure_valve: pilot_leakage, current_offset, torque_motor_gain) or none.
        #[arg(long, default_value = "none")]
        effect: String,
        /// Effect parameter, NAME=VALUE (defaults: typical magnitudes).
        #[arg(long = "param", value_name = "NAME=VALUE")]
        params: Vec<String>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long)]
        out: PathBuf,
        /// Also write what was concealed (effect, parameters, nuisance) to this JSON file.
        #[arg(long)]
        truth: Option<PathBuf>,
        #[arg(long, default_value_t = 12.0)]
        duration: f64,
    },
    /// The CEA pressure-control servovalve (seed 000 §4): gain curve, Bode plots, eq. 30 fit.
    PressureValve {
        #[arg(long, default_value = "out/pressure_valve")]
        out: PathBuf,
    },
    /// Package the FMI 2.0 Co-Simulation FMU (after cargo build --release).
    Package {
        #[arg(long, default_value = "fmu/WaterJoint.fmu")]
        out: PathBuf,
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

/// Preset parameters with `--set NAME=VALUE` applied.
pub fn configure(preset: &str, settings: &[String]) -> Result<(Params, crate::physics::Supply, InitialState), String> {
    let (mut params, mut supply) = Params::preset(preset)
        .ok_or_else(|| format!("unknown preset '{preset}'; known presets: {}", PRESETS.join(", ")))?;
    let mut init = InitialState::default();
    for setting in settings {
        let (name, value) =
            setting.split_once('=').ok_or_else(|| format!("--set '{setting}': expected NAME=VALUE"))?;
        let value: f64 =
            value.trim().parse().map_err(|_| format!("--set '{setting}': '{value}' is not a number"))?;
        let name = name.trim();
        let result = match name {
            "p_S" => Ok(supply.p_s = value),
            "p_T" => Ok(supply.p_t = value),
            _ if name.ends_with("_0") => init.set(name, value),
            _ => params.set(name, value),
        };
        result.map_err(|e: ParamError| format!("--set '{setting}': {e}"))?;
    }
    Ok((params, supply, init))
}

fn write_file(path: &std::path::Path, content: &str) -> Result<(), ExitCode> {
    std::fs::write(path, content).map_err(|e| {
        eprintln!("error: cannot write {}: {e}", path.display());
        ExitCode::from(EXIT_FAILED)
    })
}

/// Writes a generated recording and, if asked, what it conceals.
fn write_recording(table: &Table, concealed: &crate::diagnose::sensors::Truth, out: &std::path::Path, truth: Option<&std::path::Path>) -> ExitCode {
    if let Err(e) = table.write(out) {
        eprintln!("error: cannot write {}: {e}", out.display());
        return ExitCode::from(EXIT_FAILED);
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

fn record_valve(effect: &str, params: &[String], seed: u64, out: &std::path::Path, truth: Option<&std::path::Path>, duration: f64) -> ExitCode {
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

fn record(preset: &str, effect: &str, params: &[String], seed: u64, out: &std::path::Path, truth: Option<&std::path::Path>, duration: f64) -> ExitCode {
    use crate::diagnose::pipeline::Effect as _;
    use crate::diagnose::rig::effects::Effect;
    if !(duration.is_finite() && duration >= 1.0 && duration <= 3600.0) {
        return bad_input(format!("--duration {duration}: must be between 1 and 3600 s"));
    }
    if preset == crate::diagnose::valve::VALVE_PRESET {
        return record_valve(effect, params, seed, out, truth, duration);
    }
    let Some((base, _)) = Params::preset(preset) else {
        return bad_input(format!("unknown preset '{preset}'; known presets: {}, {}", PRESETS.join(", "), crate::diagnose::valve::VALVE_PRESET));
    };
    let effect = match effect_by_id(effect, &Effect::ALL, |e| e.id()) {
        Ok(e) => e,
        Err(known) => return bad_input(format!("unknown effect '{effect}'; known: {known}")),
    };
    let mut values = effect.map(|e| e.typical()).unwrap_or_default();
    for setting in params {
        let (name, value) = match effect_setting(setting) {
            Ok(p) => p,
            Err(e) => return bad_input(e),
        };
        let Some(e) = effect else {
            return bad_input(format!("--param '{setting}': effect none takes no parameters"));
        };
        match e.params().iter().position(|p| p.name == name) {
            Some(i) => values[i] = value,
            None => {
                let names: Vec<&str> = e.params().iter().map(|p| p.name).collect();
                return bad_input(format!("--param '{setting}': {} takes {}", e.id(), names.join(", ")));
            }
        }
    }
    match crate::diagnose::rig::generator::record(&base, effect.map(|e| (e, values.as_slice())), seed, duration) {
        Ok((table, concealed)) => write_recording(&table, &concealed, out, truth),
        Err(e) => bad_input(e),
    }
}

/// Writes the JSON result and the report of a diagnosis, if asked.
fn write_outputs(
    recording: &std::path::Path,
    result: &impl serde::Serialize,
    json: Option<&std::path::Path>,
    report: Option<&std::path::Path>,
    write_report: impl Fn(&std::path::Path, &str) -> Result<(), String>,
) -> ExitCode {
    if let Some(path) = json {
        if let Err(code) = write_file(path, &serde_json::to_string_pretty(result).expect("serializable")) {
            return code;
        }
    }
    if let Some(dir) = report {
        let name = recording.file_name().map_or_else(|| recording.display().to_string(), |n| n.to_string_lossy().into_owned());
        if let Err(e) = write_report(dir, &name) {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_FAILED);
        }
        println!("report: {}", dir.join("index.html").display());
    }
    ExitCode::SUCCESS
}

/// The bench valve with `--set pvalve.NAME=VALUE` (the FMU's names) or `bench.V_dead=VALUE` [m3].
fn configure_valve(settings: &[String]) -> Result<crate::pressure_valve::PvParams, String> {
    use crate::fmi::var_table::PRESSURE_VALVE_PARAMS;
    let mut valve = crate::diagnose::valve::bench_valve();
    for setting in settings {
        let (name, value) = setting.split_once('=').ok_or_else(|| format!("--set '{setting}': expected NAME=VALUE"))?;
        let value: f64 = value.trim().parse().map_err(|_| format!("--set '{setting}': '{value}' is not a number"))?;
        match name.trim() {
            "bench.V_dead" => valve.v_dead = value,
            name => {
                let index = PRESSURE_VALVE_PARAMS.iter().position(|p| p.0 == name).ok_or_else(|| {
                    let names: Vec<&str> = PRESSURE_VALVE_PARAMS.iter().map(|p| p.0).collect();
                    format!("--set '{setting}': unknown for a pressure valve; known: bench.V_dead, {}", names.join(", "))
                })?;
                valve.fmu_set(index, value);
            }
        }
    }
    valve.validate()?;
    Ok(valve)
}

fn diagnose_valve(recording: &std::path::Path, preset: Option<&str>, settings: &[String], report: Option<&std::path::Path>, json: Option<&std::path::Path>) -> ExitCode {
    use crate::diagnose::recording_reader::GainRecording;
    use crate::diagnose::valve::{diagnose_valve, report::write_valve_report, VALVE_PRESET};
    if let Some(other) = preset.filter(|p| *p != VALVE_PRESET) {
        return bad_input(format!("{}: a blocked-port recording (columns i, p_1, p_2) is diagnosed against --preset {VALVE_PRESET}, not {other}", recording.display()));
    }
    let valve = match configure_valve(settings) {
        Ok(v) => v,
        Err(e) => return bad_input(e),
    };
    let rec = match GainRecording::read(recording) {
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

fn diagnose(recording: &std::path::Path, preset: Option<&str>, settings: &[String], report: Option<&std::path::Path>, json: Option<&std::path::Path>) -> ExitCode {
    use crate::diagnose::recording_reader::{GainRecording, RigRecording};
    use crate::diagnose::rig::{diagnose, report::write_report, Settings};
    if GainRecording::is_gain_recording(recording) {
        return diagnose_valve(recording, preset, settings, report, json);
    }
    let (params, supply, _) = match configure(preset.unwrap_or("maestro_water"), settings) {
        Ok(c) => c,
        Err(e) => return bad_input(e),
    };
    if let Err(e) = params.validate() {
        return bad_input(e);
    }
    let rec = match RigRecording::read(recording) {
        Ok(r) => r,
        Err(e) => return bad_input(e),
    };
    let result = diagnose(&rec, &params, supply, &Settings::default());
    println!("verdict: {}\n{}", result.verdict, result.details.summary);
    write_outputs(recording, &result, json, report, |dir, name| write_report(dir, &result, name))
}

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::PressureValve { out } => match crate::pressure_valve::run_scenarios(&out) {
            Ok(_) => {
                println!("{}", std::fs::read_to_string(out.join("README.md")).unwrap_or_default());
                println!("written to {}", out.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_FAILED)
            }
        },
        Command::Diagnose { recording, preset, settings, report, json } => {
            diagnose(&recording, preset.as_deref(), &settings, report.as_deref(), json.as_deref())
        }
        Command::Record { preset, effect, params, seed, out, truth, duration } => {
            record(&preset, &effect, &params, seed, &out, truth.as_deref(), duration)
        }
        Command::Package { out, library } => {
            let Some(library) = library.or_else(crate::package::default_library) else {
                return bad_input("cannot locate libwaterjoint.so; pass --library");
            };
            match crate::package::write_fmu(&library, &out) {
                Ok(size) => {
                    eprintln!("wrote {} ({size} bytes)", out.display());
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::from(EXIT_FAILED)
                }
            }
        }
        Command::Simulate { preset, input, out, settings, tolerance, step } => {
            if !(step.is_finite() && step > 0.0) {
                return bad_input(format!("--step {step}: must be finite and > 0"));
            }
            let (params, supply, init) = match configure(&preset, &settings) {
                Ok(c) => c,
                Err(e) => return bad_input(e),
            };
            let table = match Table::read(&input, INPUT_REQUIRED, INPUT_OPTIONAL) {
                Ok(t) => t,
                Err(e) => return bad_input(e),
            };
            let mut joint = match Joint::new(params, supply, &init, tolerance, table.rows[0][0]) {
                Ok(j) => j,
                Err(e) => return bad_input(e),
            };
            match simulate_table(&mut joint, &table, step) {
                Ok(result) => {
                    if let Err(e) = result.write(&out) {
                        eprintln!("error: cannot write {}: {e}", out.display());
                        return ExitCode::from(EXIT_FAILED);
                    }
                    eprintln!(
                        "simulated {:.3} s: {} rows -> {} ({} steps, {} rejected, {} RHS evaluations)",
                        joint.time() - table.rows[0][0],
                        result.rows.len(),
                        out.display(),
                        joint.stats.accepted,
                        joint.stats.rejected,
                        joint.stats.rhs_evals
                    );
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: simulation failed: {e}");
                    ExitCode::from(EXIT_FAILED)
                }
            }
        }
    }
}
