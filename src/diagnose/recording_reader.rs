//! Reading recordings: the checks every kind shares (samples, uniform time, absolute
//! pressures in Pa), then each kind's own: the rotary joint on its rig, and the pressure
//! servovalve on blocked ports.

use crate::table::{InputError, Table};
use std::path::Path;

const RIG_REQUIRED: &[&str] = &["time", "u", "theta"];
const RIG_OPTIONAL: &[&str] = &["omega", "p_A", "p_B", "p_S", "p_T", "tau_ext"];
const GAIN_REQUIRED: &[&str] = &["time", "i", "p_1", "p_2"];
const GAIN_OPTIONAL: &[&str] = &["p_S", "p_T"];

/// A test-rig recording of the rotary joint: SI units, absolute pressures.
#[derive(Debug, Clone)]
pub struct RigRecording {
    pub time: Vec<f64>,
    pub u: Vec<f64>,
    pub theta: Vec<f64>,
    pub omega: Option<Vec<f64>>,
    pub p_a: Option<Vec<f64>>,
    pub p_b: Option<Vec<f64>>,
    pub p_s: Option<Vec<f64>>,
    pub p_t: Option<Vec<f64>>,
    pub tau_ext: Option<Vec<f64>>,
}

impl RigRecording {
    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Sampling interval; the recording must be uniformly sampled.
    pub fn dt(&self) -> f64 {
        sample_interval(&self.time)
    }

    pub fn read(path: &Path) -> Result<RigRecording, InputError> {
        let table = read_checked(path, RIG_REQUIRED, RIG_OPTIONAL, &["p_A", "p_B", "p_S", "p_T"])?;
        let err = |row: usize, column: &str, message: String| located(path, &table, row, column, message);
        let theta = table.column("theta").expect("required");
        if let Some((i, v)) = theta.iter().copied().enumerate().find(|(_, v)| v.abs() > 2.0 * std::f64::consts::PI) {
            return Err(err(i, "theta", format!("theta = {v} exceeds a full turn: angles must be in rad (degrees?)")));
        }
        Ok(RigRecording {
            time: table.column("time").expect("required"),
            u: table.column("u").expect("required"),
            theta,
            omega: table.column("omega"),
            p_a: table.column("p_A"),
            p_b: table.column("p_B"),
            p_s: table.column("p_S"),
            p_t: table.column("p_T"),
            tau_ext: table.column("tau_ext"),
        })
    }
}

/// A blocked-port recording of the pressure servovalve: current [mA] and absolute outlet
/// pressures [Pa].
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
        let table = read_checked(path, GAIN_REQUIRED, GAIN_OPTIONAL, &["p_1", "p_2", "p_S", "p_T"])?;
        let current = table.column("i").expect("required");
        if let Some((k, v)) = current.iter().copied().enumerate().find(|(_, v)| v.abs() > 100.0) {
            return Err(located(path, &table, k, "i", format!("i = {v}: the current must be in mA (|i| <= 100)")));
        }
        Ok(GainRecording {
            time: table.column("time").expect("required"),
            current_ma: current,
            p_1: table.column("p_1").expect("required"),
            p_2: table.column("p_2").expect("required"),
            p_s: table.column("p_S"),
            p_t: table.column("p_T"),
        })
    }

    pub fn dt(&self) -> f64 {
        sample_interval(&self.time)
    }
}

/// Mean sampling interval of a uniformly sampled time column (at least two samples).
pub fn sample_interval(time: &[f64]) -> f64 {
    (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64
}

/// An error at data row `row` (0-based) and `column` of a recording table.
fn located(path: &Path, table: &Table, row: usize, column: &str, message: String) -> InputError {
    InputError {
        file: path.to_path_buf(),
        line: row as u64 + 2, // data row i is file line i + 2 (header is line 1)
        column: table.column_index(column).map_or(0, |c| c + 1),
        message,
    }
}

/// Reads a recording table and makes the checks every recording kind shares: enough
/// samples, uniform sampling, and the `pressures` columns present absolute and in Pa.
fn read_checked(path: &Path, required: &[&str], optional: &[&str], pressures: &[&str]) -> Result<Table, InputError> {
    let table = Table::read(path, required, optional)?;
    let err = |row: usize, column: &str, message: String| located(path, &table, row, column, message);
    if table.rows.len() < 1000 {
        return Err(InputError { file: path.to_path_buf(), line: 1, column: 0, message: format!("{} samples: a diagnosis needs at least 1000 (1 s at 1 kHz)", table.rows.len()) });
    }
    let time = table.column("time").expect("required");
    let dt = sample_interval(&time);
    for (i, pair) in time.windows(2).enumerate() {
        let step = pair[1] - pair[0];
        if (step - dt).abs() > 0.01 * dt {
            return Err(err(i + 1, "time", format!("sampling is not uniform: step {step} s where the mean step is {dt} s")));
        }
    }
    for &name in pressures {
        if let Some(values) = table.column(name) {
            let (imax, max) = values.iter().copied().enumerate().fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
            if max < 2000.0 {
                return Err(err(imax, name, format!("{name} peaks at {max}: pressures must be absolute, in Pa (this looks like bar)")));
            }
            // Readings a little below zero are sensor noise near the vapour pressure; far below is not absolute.
            if let Some((i, v)) = values.iter().copied().enumerate().find(|(_, v)| *v < -1e5) {
                return Err(err(i, name, format!("{name} = {v} Pa is below -1 bar: pressures must be absolute, in Pa")));
            }
            if let Some((i, v)) = values.iter().copied().enumerate().find(|(_, v)| *v > 1e9) {
                return Err(err(i, name, format!("{name} = {v} Pa is implausible (above 10 kbar)")));
            }
        }
    }
    Ok(table)
}
