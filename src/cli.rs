//! The `waterjoint` command line, kept thin: parse, call the library, report.

use crate::api;
use crate::atomic_file::{self, is_within, same_file, AtomicDir};
use crate::diagnose::recording_reader::ReadOptions;
use crate::diagnose::recording_units::DEFAULT_AMBIENT;
use crate::diagnose::rig::generator::Logger;
use crate::joints::{registry, DEFAULT_TOLERANCE};
use crate::fmi::state_machine::Standard;
use crate::simulate as sim;
use crate::table::Table;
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
    /// Simulate an input CSV (time and the preset's joint's inputs, the FMU's names: time,u[,i][,tau_ext][,p_S][,p_T] or time,u[,F_ext][,p_S][,p_T]) with zero-order hold.
    Simulate {
        #[arg(long, default_value_t = registry::all_presets()[0].to_string(), help = preset_help())]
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
        /// pressure servovalve's blocked-port recording: time,i,p_1,p_2[,p_S][,p_T] (i in mA); or the
        /// linear joint's: time,u,x[,v][,p_A][,p_B][,p_S][,p_T][,F_ext] (x in m, 0 at full retraction).
        /// A header column may give its unit in brackets: time[ms], theta[deg], x[mm], p_A[bar], p_B[barg].
        /// With the preset of a rig calibrated over its recordings: one or more of them, calibrated jointly.
        #[arg(required = true, num_args = 1..)]
        recordings: Vec<PathBuf>,
        /// For a rig calibrated over its recordings: the JSON of an earlier calibration, whose rig
        /// is the model (each recording's conditions refitted).
        #[arg(long)]
        calibration: Option<PathBuf>,
        /// The pressure columns are gauge (the ambient pressure is added), unless their unit says `a`.
        #[arg(long)]
        gauge: bool,
        /// Ambient pressure [Pa] added to gauge readings.
        #[arg(long, default_value_t = DEFAULT_AMBIENT, allow_negative_numbers = true)]
        ambient: f64,
        /// The header's column SOURCE is the recording's TARGET (e.g. theta=Angle or theta=Angle[deg]).
        #[arg(long = "column", value_name = "TARGET=SOURCE")]
        columns: Vec<String>,
        /// Joint preset (default maestro_water; cea_linear_with_passive for a linear recording);
        /// blocked-port recordings use cea_pressure_valve.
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
        /// Joint preset (the one the diagnosis will be told; cea_linear_with_passive or cea_linear_without_passive
        /// for the linear joint), or cea_pressure_valve for a blocked-port recording of the pressure servovalve.
        #[arg(long, default_value = "maestro_water")]
        preset: String,
        /// Library effect id, repeatable for several at once (coulomb_friction, internal_leakage, valve_offset,
        /// valve_overlap, entrained_air, gravity_load; for the linear joint also viscous_friction, force_offset;
        /// for cea_pressure_valve one of pilot_leakage, current_offset, torque_motor_gain) or none.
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
        /// The logger's jitter: each sample up to this fraction of the step off its instant (0 to 0.3).
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        jitter: f64,
        /// The share of rows the logger loses at random (0 to 0.2).
        #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
        lost: f64,
        /// The logger's sample time from half-way on, in seconds (the rate changes there).
        #[arg(long, allow_negative_numbers = true)]
        second_step: Option<f64>,
        /// The controller's period in seconds, where the logger samples slower than the loop runs (e.g. 0.001 with --sample-time 0.01).
        #[arg(long, allow_negative_numbers = true)]
        loop_time: Option<f64>,
    },
    /// The CEA pressure-control servovalve (seed 000 §4): gain curve, Bode plots, eq. 30 fit.
    PressureValve {
        #[arg(long, default_value = "out/pressure_valve")]
        out: PathBuf,
    },
    /// Package every joint's FMI 2.0 FMU (Co-Simulation and Model Exchange; after cargo build --release),
    /// or with --calibration the calibrated twin of one.
    Package {
        /// The default joint's FMU; every other joint's goes next to it as <modelIdentifier>.fmu.
        /// With --calibration: the calibrated FMU [default: fmu/<modelIdentifier>_calibrated.fmu].
        #[arg(long)]
        out: Option<PathBuf>,
        /// The shared library to ship; default: libwaterjoint.so next to this executable.
        #[arg(long)]
        library: Option<PathBuf>,
        /// A diagnosis's --json: writes its joint's FMU starting at its calibrated_parameters.
        #[arg(long)]
        calibration: Option<PathBuf>,
    },
}

/// The presets of every registered joint, for `simulate --preset`'s help.
fn preset_help() -> String {
    format!("Joint preset: {}", registry::all_presets().join(", "))
}

/// Exit code for bad input (files, arguments, parameters), as clap uses for usage errors.
const EXIT_BAD_INPUT: u8 = 2;
const EXIT_FAILED: u8 = 1;

fn bad_input(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(EXIT_BAD_INPUT)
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

/// Reports a command's error with its exit code.
fn failed(e: api::ApiError) -> ExitCode {
    match e {
        api::ApiError::BadInput(m) => bad_input(m),
        api::ApiError::Failed(m) => {
            eprintln!("error: {m}");
            ExitCode::from(EXIT_FAILED)
        }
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

fn record(request: &api::RecordRequest, out: &Path, truth: Option<&Path>) -> ExitCode {
    if let Some(Err(code)) = truth.map(|truth| distinct(("--truth", truth), ("--out", out))) {
        return code;
    }
    match api::record_table(request) {
        Ok((table, concealed)) => write_recording(&table, &concealed, out, truth),
        Err(e) => failed(e),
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

fn diagnose(recordings: &[PathBuf], options: &ReadOptions, preset: Option<&str>, settings: &[String], calibration: Option<&Path>, report: Option<&Path>, json: Option<&Path>) -> ExitCode {
    for recording in recordings.iter().map(PathBuf::as_path).chain(calibration) {
        if let Err(code) = check_diagnose_outputs(recording, report, json) {
            return code;
        }
    }
    if let (Some(dir), Some(why)) = (report, preset.and_then(api::no_report)) {
        return bad_input(format!("--report {}: {why}", dir.display()));
    }
    let result = match api::diagnose(recordings, options, preset, settings, calibration) {
        Ok(r) => r,
        Err(e) => return failed(e),
    };
    println!("verdict: {}\n{}", result.verdict(), result.summary());
    write_outputs(&recordings[0], &result, json, report, |dir, name| result.write_report(dir, name))
}

fn package_calibrated(library: &Path, calibration: &Path, out: Option<&Path>) -> ExitCode {
    if let Some(out) = out {
        for (what, path) in [("--library", library), ("--calibration", calibration)] {
            if let Err(code) = distinct(("--out", out), (what, path)) {
                return code;
            }
        }
    }
    match api::package_calibrated(library, calibration, out) {
        Ok((path, size)) => {
            eprintln!("wrote {} ({size} bytes)", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => failed(e),
    }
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
    let summary = match crate::valve_study::run_scenarios(built.path()) {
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

fn simulate(options: &api::SimulateOptions, input: &Path, out: &Path) -> ExitCode {
    match api::simulate(options, input, out) {
        Ok(done) => {
            eprintln!(
                "simulated {:.3} s: {} rows -> {} ({} steps, {} rejected, {} RHS evaluations)",
                done.seconds,
                done.rows,
                out.display(),
                done.accepted,
                done.rejected,
                done.rhs_evals
            );
            ExitCode::SUCCESS
        }
        Err(e) => failed(e),
    }
}

pub fn run(cli: Cli) -> ExitCode {
    atomic_file::remove_on_interrupt();
    match cli.command {
        Command::PressureValve { out } => pressure_valve(&out),
        Command::Diagnose { recordings, calibration, gauge, ambient, columns, preset, settings, report, json } => {
            let options = ReadOptions { gauge, ambient, columns };
            diagnose(&recordings, &options, preset.as_deref(), &settings, calibration.as_deref(), report.as_deref(), json.as_deref())
        }
        Command::Record { preset, effects, physics, setup, params, seed, out, truth, duration, sample_time, jitter, lost, second_step, loop_time } => {
            let logger = Logger { jitter, lost, second_step, loop_time };
            let request = api::RecordRequest { preset, settings: vec![], effects, physics, setup, params, seed, duration, sample_time, logger };
            record(&request, &out, truth.as_deref())
        }
        Command::Package { out, library, calibration } => {
            let Some(library) = library.or_else(crate::package::default_library) else {
                return bad_input("cannot locate libwaterjoint.so; pass --library");
            };
            if let Some(calibration) = calibration {
                return package_calibrated(&library, &calibration, out.as_deref());
            }
            let out = out.unwrap_or_else(|| PathBuf::from("fmu/WaterJoint.fmu"));
            // the default joint's FMU at --out, every other one's next to it
            let identifiers = crate::package::identifiers();
            // and each FMI 3.0 FMU beside its FMI 2.0 one, a 3 after its name (fmu/WaterJoint3.fmu)
            let fmi2_of = |identifier: &str| if identifier == identifiers[0] { out.clone() } else { out.with_file_name(format!("{identifier}.fmu")) };
            let out_of = |identifier: &str, standard: Standard| {
                let fmi2 = fmi2_of(identifier);
                match standard {
                    Standard::Fmi2 => fmi2,
                    Standard::Fmi3 => fmi2.with_file_name(format!("{}3.fmu", fmi2.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default())),
                }
            };
            let outs: Vec<PathBuf> = identifiers.iter().flat_map(|id| [out_of(id, Standard::Fmi2), out_of(id, Standard::Fmi3)]).collect();
            for (k, path) in outs.iter().enumerate() {
                if let Err(code) = distinct(("--out", path), ("--library", &library)) {
                    return code;
                }
                if let Some(other) = outs[..k].iter().find(|other| same_file(path, other)) {
                    return bad_input(format!("--out {} is where the FMU {} goes: choose another --out", out.display(), other.display()));
                }
            }
            match crate::package::write_all(&library, out_of) {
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
            simulate(&api::SimulateOptions { preset, settings, tolerance, step, max_rows, max_time }, &input, &out)
        }
    }
}
