//! Reading recordings: the checks every kind shares (samples, increasing time, sampling rate,
//! duration, absolute pressures in Pa, supply above tank), then each kind's own: the rotary
//! joint on its rig, and the pressure servovalve on blocked ports. Timestamps are taken as
//! the logger wrote them (jitter, lost rows, a rate that changes: `Sampling`), and columns
//! the diagnosis does not use are ignored and listed (`Reading`).

pub use super::recording_units::{Conversion, ReadOptions};
pub use super::sampling::Sampling;
use crate::joints::JointModel;
use crate::joints::linear_model::LinearModel;
use crate::joints::rotary_model::RotaryModel;
use crate::table::{show, InputError, Table};
use std::marker::PhantomData;
use std::path::Path;

const RIG_REQUIRED: &[&str] = &["time", "u", "theta"];
const RIG_OPTIONAL: &[&str] = &["omega", "p_A", "p_B", "p_S", "p_T", "tau_ext"];
const LINEAR_REQUIRED: &[&str] = &["time", "u", "x"];
const LINEAR_OPTIONAL: &[&str] = &["v", "p_A", "p_B", "p_S", "p_T", "F_ext"];
const GAIN_REQUIRED: &[&str] = &["time", "i", "p_1", "p_2"];
const GAIN_OPTIONAL: &[&str] = &["p_S", "p_T"];

/// What tells one joint's rig recordings from another's: the names of its position, velocity
/// and external load columns (the command, pressures and time are every joint's), and the
/// check of its command and load against the joint model's declared ranges.
pub struct JointColumns {
    pub required: &'static [&'static str],
    pub optional: &'static [&'static str],
    pub position: &'static str,
    pub velocity: &'static str,
    pub load: &'static str,
}

/// A joint whose rig recordings the diagnosis reads (`JointRecording`).
pub trait JointKind: Sized {
    const COLUMNS: JointColumns;
    /// The first command or load value outside the model's declared range: row, column, message.
    fn input_outside(table: &Table) -> Option<(usize, String, String)>;
}

/// The rotary joint: `time,u,theta[,omega][,p_A][,p_B][,p_S][,p_T][,tau_ext]`, angles in rad.
#[derive(Debug, Clone, Copy)]
pub enum Rotary {}

/// The linear joint: `time,u,x[,v][,p_A][,p_B][,p_S][,p_T][,F_ext]`, x in m (0 at full
/// retraction), v in m/s, F_ext in N, as the linear FMU names them.
#[derive(Debug, Clone, Copy)]
pub enum Linear {}

/// The first value of the columns of `variables` that its variable does not admit.
fn first_outside<M: 'static, O: 'static>(table: &Table, variables: Vec<crate::variables::Variable<M, O>>) -> Option<(usize, String, String)> {
    variables.into_iter().find_map(|v| {
        let (i, value) = table.column(&v.name)?.into_iter().enumerate().find(|(_, x)| !v.admits(*x))?;
        Some((i, v.name.clone(), v.outside_range(value)))
    })
}

impl JointKind for Rotary {
    const COLUMNS: JointColumns = JointColumns { required: RIG_REQUIRED, optional: RIG_OPTIONAL, position: "theta", velocity: "omega", load: "tau_ext" };
    fn input_outside(table: &Table) -> Option<(usize, String, String)> {
        first_outside(table, RotaryModel::variables_named(&["u", "tau_ext"]))
    }
}

impl JointKind for Linear {
    const COLUMNS: JointColumns = JointColumns { required: LINEAR_REQUIRED, optional: LINEAR_OPTIONAL, position: "x", velocity: "v", load: "F_ext" };
    fn input_outside(table: &Table) -> Option<(usize, String, String)> {
        first_outside(table, LinearModel::variables_named(&["u", "F_ext"]))
    }
}

/// A test-rig recording of a joint (`K`'s columns): SI units, absolute pressures.
#[derive(Debug, Clone)]
pub struct JointRecording<K> {
    pub time: Vec<f64>,
    pub u: Vec<f64>,
    /// theta [rad] or x [m].
    pub position: Vec<f64>,
    pub velocity: Option<Vec<f64>>,
    pub p_a: Option<Vec<f64>>,
    pub p_b: Option<Vec<f64>>,
    pub p_s: Option<Vec<f64>>,
    pub p_t: Option<Vec<f64>>,
    /// The external torque or force.
    pub load: Option<Vec<f64>>,
    pub reading: Reading,
    kind: PhantomData<K>,
}

/// What reading a recording found besides its values: how it was sampled, the columns it
/// has that the diagnosis does not use, and what the user should check (a column that looks
/// like a known one misspelt).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Reading {
    pub sampling: Sampling,
    /// The header's columns that are not read, as the header names them.
    pub ignored_columns: Vec<String>,
    /// How the file was read where it is not a plain CSV (a spreadsheet export).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub read_as: Option<String>,
    #[serde(skip)]
    pub warnings: Vec<String>,
}

impl Reading {
    /// The reading in words: a line on the sampling where it is not uniform, one on the
    /// ignored columns where there are any (nothing for a uniform file of known columns).
    pub fn in_words(&self) -> String {
        let mut s = self.sampling.in_words().map_or(String::new(), |line| line + "\n");
        if let Some(read_as) = &self.read_as {
            s += &format!("Read as {read_as}.\n");
        }
        if !self.ignored_columns.is_empty() {
            s += &format!("Ignored columns (not used by the diagnosis): {}.\n", self.ignored_columns.join(", "));
        }
        s
    }
}

pub type RigRecording = JointRecording<Rotary>;
pub type LinearRecording = JointRecording<Linear>;

impl<K: JointKind> JointRecording<K> {
    pub fn len(&self) -> usize {
        self.time.len()
    }

    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Mean sampling interval.
    pub fn dt(&self) -> f64 {
        sample_interval(&self.time)
    }

    /// Time from sample `a` to sample `a + k`: `k` mean steps on a uniform recording (as
    /// uniform recordings have always been read), the timestamps' difference otherwise.
    pub fn since(&self, a: usize, k: usize) -> f64 {
        if self.reading.sampling.uniform {
            k as f64 * self.dt()
        } else {
            self.time[a + k] - self.time[a]
        }
    }

    /// Reads a recording with header units, gauge pressures and a column map (`options`);
    /// `misread` says why a position value cannot be one (a unit slip), if it cannot.
    fn read_joint(path: &Path, options: &ReadOptions, misread: impl Fn(f64) -> Option<String>) -> Result<Self, InputError> {
        let c = K::COLUMNS;
        let checked = read_checked(path, c.required, c.optional, &["p_A", "p_B", "p_S", "p_T"], options)?;
        let table = &checked.table;
        if let Some((i, column, message)) = K::input_outside(table) {
            return Err(checked.located(path, i, &column, message));
        }
        let position = table.column(c.position).expect("required");
        if let Some((i, message)) = position.iter().enumerate().find_map(|(i, &v)| Some((i, misread(v)?))) {
            return Err(checked.located(path, i, c.position, message));
        }
        Ok(JointRecording {
            time: table.column("time").expect("required"),
            u: table.column("u").expect("required"),
            position,
            velocity: table.column(c.velocity),
            p_a: table.column("p_A"),
            p_b: table.column("p_B"),
            p_s: table.column("p_S"),
            p_t: table.column("p_T"),
            load: table.column(c.load),
            reading: checked.reading,
            kind: PhantomData,
        })
    }
}

impl RigRecording {
    /// Reads a recording in SI units, absolute pressures, named as expected.
    pub fn read(path: &Path) -> Result<RigRecording, InputError> {
        Self::read_with(path, &ReadOptions::default())
    }

    /// Reads a recording with header units, gauge pressures and a column map (`options`).
    pub fn read_with(path: &Path, options: &ReadOptions) -> Result<RigRecording, InputError> {
        Self::read_joint(path, options, |v| (v.abs() > 2.0 * std::f64::consts::PI).then(|| format!("theta = {v} exceeds a full turn: angles must be in rad (degrees?)")))
    }
}

impl LinearRecording {
    /// Reads a recording with header units, gauge pressures and a column map (`options`);
    /// `stroke` [m] bounds x (a position in mm is refused with its likely cause).
    pub fn read_with(path: &Path, options: &ReadOptions, stroke: f64) -> Result<LinearRecording, InputError> {
        // some slack beyond the heads for the sensor's noise and a stop's compression
        Self::read_joint(path, options, |v| {
            (!(-0.1..=stroke + 0.1).contains(&v)).then(|| format!("x = {v} m is outside the stroke 0..{stroke} m: x must be in m, 0 at full retraction (mm? another origin?)"))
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
    pub reading: Reading,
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

    /// Reads a recording in SI units (current in mA), absolute pressures, named as expected.
    pub fn read(path: &Path) -> Result<GainRecording, InputError> {
        Self::read_with(path, &ReadOptions::default())
    }

    /// Reads a recording with header units, gauge pressures and a column map (`options`).
    pub fn read_with(path: &Path, options: &ReadOptions) -> Result<GainRecording, InputError> {
        let checked = read_checked(path, GAIN_REQUIRED, GAIN_OPTIONAL, &["p_1", "p_2", "p_S", "p_T"], options)?;
        let table = &checked.table;
        let current = table.column("i").expect("required");
        if let Some((k, v)) = current.iter().copied().enumerate().find(|(_, v)| v.abs() > 100.0) {
            return Err(checked.located(path, k, "i", format!("i = {v}: the current must be in mA (|i| <= 100)")));
        }
        Ok(GainRecording {
            time: table.column("time").expect("required"),
            current_ma: current,
            p_1: table.column("p_1").expect("required"),
            p_2: table.column("p_2").expect("required"),
            p_s: table.column("p_S"),
            p_t: table.column("p_T"),
            reading: checked.reading,
        })
    }

    pub fn dt(&self) -> f64 {
        sample_interval(&self.time)
    }
}

/// Mean sampling interval of a time column (at least two samples).
pub fn sample_interval(time: &[f64]) -> f64 {
    (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64
}

/// A recording table that passed the shared checks, with what reading it found.
pub(super) struct Checked {
    pub table: Table,
    /// The 1-based file column of each of the table's columns (ignored ones are not in it).
    file_columns: Vec<usize>,
    pub reading: Reading,
}

impl Checked {
    /// An error at data row `row` (0-based) and `column` of the table.
    pub fn located(&self, path: &Path, row: usize, column: &str, message: String) -> InputError {
        InputError {
            file: path.to_path_buf(),
            line: row as u64 + 2, // data row i is file line i + 2 (header is line 1)
            column: self.table.column_index(column).map_or(0, |c| self.file_columns[c]),
            message,
        }
    }
}

/// The kinds of recording `diagnose` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordingKind {
    /// A joint on its rig: `time,u,theta[,omega][,p_A][,p_B][,p_S][,p_T][,tau_ext]`.
    Joint,
    /// The pressure servovalve on its blocked-port bench: `time,i,p_1,p_2[,p_S][,p_T]`.
    ValveBench,
    /// The linear joint on its rig: `time,u,x[,v][,p_A][,p_B][,p_S][,p_T][,F_ext]`.
    Linear,
}

impl RecordingKind {
    const ALL: [RecordingKind; 3] = [RecordingKind::Joint, RecordingKind::ValveBench, RecordingKind::Linear];
    /// What a header that names no kind's own columns more than another's is taken for.
    pub const TIE: RecordingKind = RecordingKind::Joint;

    /// The kind in a message, by the column that tells it.
    pub fn called(self) -> &'static str {
        match self {
            RecordingKind::Joint => "a joint rig recording (column theta)",
            RecordingKind::ValveBench => "a blocked-port recording (columns i, p_1, p_2)",
            RecordingKind::Linear => "a linear joint recording (column x)",
        }
    }

    fn columns(self) -> (&'static [&'static str], &'static [&'static str]) {
        match self {
            RecordingKind::Joint => (RIG_REQUIRED, RIG_OPTIONAL),
            RecordingKind::ValveBench => (GAIN_REQUIRED, GAIN_OPTIONAL),
            RecordingKind::Linear => (LINEAR_REQUIRED, LINEAR_OPTIONAL),
        }
    }

    fn describe(self) -> String {
        let (required, optional) = self.columns();
        let what = match self {
            RecordingKind::Joint => "a joint rig recording",
            RecordingKind::ValveBench => "a pressure-valve bench recording",
            RecordingKind::Linear => "a linear joint rig recording",
        };
        format!("{what} has the columns {}[,{}]", required.join(","), optional.join("][,"))
    }

    /// The kind whose own columns (those the other kind lacks) the header names most;
    /// a tie is a (rotary) joint recording, the usual kind. Column errors then name what that kind
    /// misses rather than what the other does not know.
    pub fn of_header(header: &[&str]) -> RecordingKind {
        let names = |kind: RecordingKind| {
            let (r, o) = kind.columns();
            [r, o].concat()
        };
        let own = |kind: RecordingKind| {
            let others: Vec<&str> = RecordingKind::ALL.into_iter().filter(|&k| k != kind).flat_map(names).collect();
            header.iter().filter(|c| names(kind).contains(c) && !others.contains(c)).count()
        };
        let most = RecordingKind::ALL.into_iter().map(own).max().expect("kinds");
        if own(RecordingKind::TIE) == most { RecordingKind::TIE } else { RecordingKind::ALL.into_iter().rev().max_by_key(|&k| own(k)).expect("kinds") }
    }

    /// The kind of the recording at `path`, from its header line read with `options`' column map.
    pub fn of_file(path: &Path, options: &ReadOptions) -> Result<RecordingKind, InputError> {
        let first = header_line(path)?;
        let header: Vec<&str> = first.split(',').map(str::trim).collect();
        let names = super::recording_units::expected_names(&header, options);
        Ok(RecordingKind::of_header(&names.iter().map(String::as_str).collect::<Vec<_>>()))
    }

    /// The columns of this kind that the recording at `path` gives in a unit of its own, with
    /// that unit and its conversion to SI (what its report plots them in).
    pub fn units_given(self, path: &Path, options: &ReadOptions) -> Result<Vec<(String, String, Conversion)>, InputError> {
        let first = header_line(path)?;
        let header: Vec<&str> = first.split(',').map(str::trim).collect();
        let (required, optional) = self.columns();
        super::recording_units::units_given(&header, &[required, optional].concat(), options)
            .map_err(|(column, message)| InputError { file: path.to_path_buf(), line: 1, column, message })
    }
}

fn header_line(path: &Path) -> Result<String, InputError> {
    use std::io::BufRead;
    let err = |message: String| InputError { file: path.to_path_buf(), line: 1, column: 0, message };
    let file = std::fs::File::open(path).map_err(|e| InputError { line: 0, ..err(format!("cannot open: {e}")) })?;
    let mut first = String::new();
    std::io::BufReader::new(file).read_line(&mut first).map_err(|e| err(format!("cannot read header: {e}")))?;
    Ok(first)
}

/// Sampling intervals the method is built for: the joint's and the valve's dynamics
/// (tens of Hz to kHz) need 0.1-10 ms.
pub const SAMPLE_INTERVAL_RANGE: [f64; 2] = [1e-4, 1e-2];
/// Longest recording diagnosed: the fits' work grows with it (some 0.3 s per recorded
/// second); 10 min at 1 kHz is already far beyond what the method needs.
pub const MAX_DURATION: f64 = 600.0;
pub const MAX_SAMPLES: usize = 1_000_000;
pub const MIN_SAMPLES: usize = 1000;
pub const MIN_DURATION: f64 = 1.0;

/// Refuses a sampling interval outside [`SAMPLE_INTERVAL_RANGE`], guessing the unit slip.
fn check_interval(dt: f64) -> Result<(), String> {
    let [dt_min, dt_max] = SAMPLE_INTERVAL_RANGE;
    if (dt_min..=dt_max).contains(&dt) {
        return Ok(());
    }
    let hint = if dt > dt_max { "is the time column in ms?" } else { "is the time column in s?" };
    Err(format!("sampling interval {} s: expected {}-{} ms; {hint}", show(dt), show(dt_min * 1e3), show(dt_max * 1e3)))
}

/// The known name a given one looks like misspelt, if any: the same letters but for case
/// and separators (`pA`, `Theta`, `theta_`, `load.j`), or, in a name of four letters or more,
/// one letter off or two swapped (`omgea`).
pub fn likely_meant<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    let letters = |s: &str| -> Vec<char> { s.chars().filter(char::is_ascii_alphanumeric).map(|c| c.to_ascii_lowercase()).collect() };
    let given = letters(name);
    let near = |k: &Vec<char>| k.len() >= 4 && given.len() >= 4 && edits_at_most_one(&given, k);
    let found = known.iter().find(|k| letters(k) == given).or_else(|| known.iter().find(|k| near(&letters(k))));
    found.copied()
}

/// True when `a` becomes `b` by at most one insertion, deletion, substitution or swap of
/// neighbours.
fn edits_at_most_one(a: &[char], b: &[char]) -> bool {
    let (short, long) = if a.len() <= b.len() { (a, b) } else { (b, a) };
    if long.len() - short.len() > 1 {
        return false;
    }
    let Some(i) = short.iter().zip(long).position(|(x, y)| x != y) else { return true };
    if short.len() == long.len() {
        short[i + 1..] == long[i + 1..] || (i + 1 < short.len() && short[i] == long[i + 1] && short[i + 1] == long[i] && short[i + 2..] == long[i + 2..])
    } else {
        short[i..] == long[i + 1..]
    }
}

/// Reads a recording table and makes the checks every recording kind shares:
/// enough samples, not too many, an interval the method handles, time increasing (the
/// sampling as found goes into the `Reading`), the `pressures` columns present absolute and
/// in Pa, and a supply above the tank. The header's units and `options` are applied first, so
/// the checks see SI, absolute values; columns the kind does not know are ignored and listed,
/// with a warning where one looks like a known column misspelt.
pub(super) fn read_checked(path: &Path, required: &[&str], optional: &[&str], pressures: &[&str], options: &ReadOptions) -> Result<Checked, InputError> {
    let kind = RecordingKind::ALL.into_iter().find(|k| k.columns() == (required, optional));
    let known = [required, optional].concat();
    let mut resolved: Vec<(String, Conversion)> = Vec::new();
    let mut header: Vec<String> = Vec::new();
    let names = |raw: &[&str]| {
        let (names, c) = super::recording_units::resolve(raw, &known, options)
            .map_err(|(column, message)| InputError { file: path.to_path_buf(), line: 1, column, message })?;
        header = raw.iter().map(|h| h.to_string()).collect();
        resolved = names.iter().cloned().zip(c).collect();
        Ok(names)
    };
    let opened = crate::table::TableReader::open_named(path, required, optional, names);
    // A column the header misses may be there under a misspelt name: say which.
    let hints = |resolved: &[(String, Conversion)], header: &[String]| -> Vec<(String, &str)> {
        let names: Vec<&str> = resolved.iter().map(|(n, _)| n.as_str()).collect();
        let absent: Vec<&str> = known.iter().copied().filter(|k| !names.contains(k)).collect();
        header.iter().zip(&names).filter(|(_, n)| !known.contains(n)).filter_map(|(h, _)| Some((h.clone(), likely_meant(h, &absent)?))).collect()
    };
    let mut reader = match opened {
        Ok(reader) => reader,
        Err(mut e) => {
            if e.line == 1 && (e.message.contains("missing required") || e.message.contains("first column")) {
                for (source, target) in hints(&resolved, &header) {
                    e.message += &format!(" (is '{source}' {target}? map it with --column {target}={source})");
                }
            }
            if let Some(kind) = kind.filter(|_| e.line == 1 && e.message.contains("column")) {
                e.message += &format!(" ({})", kind.describe());
            }
            return Err(e);
        }
    };
    let warnings = hints(&resolved, &header)
        .into_iter()
        .map(|(source, target)| format!("column '{source}' is not used: is it {target}? (map it with --column {target}={source})"))
        .collect();
    let conversions: Vec<Conversion> = reader.columns.iter().map(|c| resolved.iter().find(|(n, _)| n == c).expect("a column read is resolved").1).collect();
    let file_columns: Vec<usize> = reader.columns.iter().map(|c| reader.file_column(c)).collect();
    let ignored_columns = reader.ignored.clone();
    let read_as = reader.spreadsheet.then(|| "a spreadsheet export: ';' between the columns, ',' as the decimal mark".to_string());
    let mut rows: Vec<Vec<f64>> = Vec::new();
    while let Some(row) = reader.next_row()? {
        let row: Vec<f64> = row.iter().zip(&conversions).map(|(&raw, c)| c.apply(raw)).collect();
        let t = row[0];
        if rows.len() == MAX_SAMPLES {
            return Err(reader.error(reader.line(), 0, format!("more than {MAX_SAMPLES} samples: a diagnosis takes at most {MAX_SAMPLES} ({MAX_DURATION} s, and 1 kHz is enough)")));
        }
        if rows.len() == 1 {
            check_interval(t - rows[0][0]).map_err(|m| reader.error(reader.line(), 1, m))?;
        }
        if let Some(first) = rows.first() {
            if t - first[0] > MAX_DURATION {
                return Err(reader.error(reader.line(), 1, format!("time {t} s is more than {MAX_DURATION} s after the start ({} s): a diagnosis takes at most {MAX_DURATION} s (is the time column in s?)", first[0])));
            }
        }
        rows.push(row);
    }
    let checked = Checked { table: Table { columns: reader.columns, rows }, file_columns, reading: Reading { sampling: Sampling::default(), ignored_columns, read_as, warnings } };
    let table = &checked.table;
    let err = |row: usize, column: &str, message: String| checked.located(path, row, column, message);
    if table.rows.len() < MIN_SAMPLES {
        return Err(InputError { file: path.to_path_buf(), line: 1, column: 0, message: format!("{} samples: a diagnosis needs at least {MIN_SAMPLES} (1 s at 1 kHz)", table.rows.len()) });
    }
    let time = table.column("time").expect("required");
    let dt = sample_interval(&time);
    check_interval(dt).map_err(|m| err(1, "time", m))?;
    let duration = time[time.len() - 1] - time[0];
    if duration < MIN_DURATION {
        return Err(InputError { file: path.to_path_buf(), line: 0, column: 0, message: format!("the recording lasts {} s: a diagnosis needs at least {MIN_DURATION} s (the joint's slowest modes, a few Hz)", show(duration)) });
    }
    for &name in pressures {
        if let Some(values) = table.column(name) {
            let (imax, max) = values.iter().copied().enumerate().fold((0, f64::MIN), |a, b| if b.1 > a.1 { b } else { a });
            if max < 2000.0 {
                return Err(err(imax, name, format!("{name} peaks at {max}: pressures must be absolute, in Pa (this looks like bar: give the unit in the header, {name}[bar], or {name}[barg] for gauge readings)")));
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
    // The tank is at least at vacuum and the supply above it, sample by sample.
    if let Some((i, v)) = table.column("p_T").and_then(|p_t| p_t.into_iter().enumerate().find(|(_, v)| *v < 0.0)) {
        let hint = if options.gauge {
            String::new()
        } else {
            format!(" (gauge readings? pass --gauge to add the ambient {} Pa, or mark the unit gauge in the header: p_T[barg], p_T[Pa(g)])", show(options.ambient))
        };
        return Err(err(i, "p_T", format!("p_T = {} Pa is below 0: the tank pressure must be absolute, in Pa{hint}", show(v))));
    }
    if let Some(p_s) = table.column("p_S") {
        let p_t = table.column("p_T");
        for (i, &v) in p_s.iter().enumerate() {
            let tank = p_t.as_ref().map_or(0.0, |p| p[i]);
            if v <= tank {
                return Err(err(i, "p_S", format!("p_S = {} Pa does not exceed p_T = {} Pa: the supply must be above the tank", show(v), show(tank))));
            }
        }
    }
    let sampling = Sampling::of(&time);
    let mut checked = checked;
    checked.reading.sampling = sampling;
    Ok(checked)
}
