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

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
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
