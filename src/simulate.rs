//! Zero-order-hold simulation of an input table, as the CLI's `simulate` runs it: a check
//! pass over the whole input (ranges, supply, the work it asks for), then the simulation,
//! streaming rows in and out in constant memory.

use crate::joints::{JointDescriptor, Running};
use crate::table::{show, InputError, TableReader, TableWriter};
use crate::variables::Variable;
use std::fmt;

pub const INPUT_REQUIRED: &[&str] = &["time"];

/// The joint's input rows that the table has a column for, with that column: a row's values
/// are set through them, so the inputs are never mapped by position; an absent column keeps
/// the preset's (or `--set`'s) value.
struct InputColumns<M: JointDescriptor>(Vec<(Variable<M, M::Outputs>, usize)>);

impl<M: JointDescriptor> InputColumns<M> {
    fn of(reader: &TableReader) -> Self {
        InputColumns(M::variables_named(M::INPUT_COLUMNS).into_iter().filter_map(|v| reader.column_index(&v.name).map(|i| (v, i))).collect())
    }

    /// Sets `model`'s inputs from a data row; the error names the column out of range.
    fn apply(&self, row: &[f64], model: &mut M) -> Result<(), (usize, String)> {
        for (v, column) in &self.0 {
            let value = row[*column];
            if !v.admits(value) {
                return Err((*column, v.outside_range(value)));
            }
            v.set_number(model, value).map_err(|e| (*column, e.to_string()))?;
        }
        Ok(())
    }
}

/// Output rows and simulated seconds a run may take unless raised on the command line:
/// 1e7 rows are a CSV of some 3 GB; 1e5 s are 28 h of joint time.
pub const DEFAULT_MAX_ROWS: f64 = 1e7;
pub const DEFAULT_MAX_TIME: f64 = 1e5;
/// Bytes per output column, for the size quoted when a run is refused.
const BYTES_PER_COLUMN: f64 = 23.0;

/// The output step range: below 1 ns or above 1e6 s it is a typo or wrong unit.
pub const STEP_RANGE: [f64; 2] = [1e-9, 1e6];
/// The relative tolerance range the integrator handles in double precision.
pub const TOLERANCE_RANGE: [f64; 2] = [1e-12, 1e-1];

/// What the check pass found: the time span and how many input rows.
#[derive(Debug, Clone, Copy)]
pub struct InputSpan {
    pub t0: f64,
    pub t_last: f64,
    pub rows: usize,
}

impl InputSpan {
    /// Output rows at `step` (the grid t0 + k step up to the last input time); a float, so
    /// that absurd spans stay comparable instead of overflowing.
    pub fn report_rows(&self, step: f64) -> f64 {
        ((self.t_last - self.t0) / step + 1e-9).floor() + 1.0
    }

    /// Refuses a run above `max_rows` output rows (of `columns` columns) or `max_time` simulated seconds.
    pub fn check_work(&self, step: f64, max_rows: f64, max_time: f64, columns: usize) -> Result<usize, String> {
        let duration = self.t_last - self.t0;
        if duration > max_time {
            return Err(format!(
                "the input spans {} s (time {} to {} s), above the limit of {} s of simulated time; raise it with --max-time if that is meant (is the time column in s?)",
                show(duration),
                show(self.t0),
                show(self.t_last),
                show(max_time)
            ));
        }
        let rows = self.report_rows(step);
        if rows > max_rows {
            return Err(format!(
                "one row every {} s over {} s is {} rows (about {} GB), above the limit of {} rows; raise --step, or --max-rows if that is meant",
                show(step),
                show(duration),
                show(rows),
                show(rows * columns as f64 * BYTES_PER_COLUMN * 1e-9),
                show(max_rows)
            ));
        }
        Ok(rows as usize)
    }
}

/// The check pass: every row's inputs within their declared ranges and what the joint needs
/// of them besides ([`JointDescriptor::check_inputs`], with `model`'s values standing in for
/// absent columns). Leaves the reader rewound.
pub fn check_inputs<M: JointDescriptor>(reader: &mut TableReader, model: &M) -> Result<InputSpan, InputError> {
    let columns = InputColumns::<M>::of(reader);
    let mut held = model.clone();
    let mut span: Option<InputSpan> = None;
    let (mut row, mut line) = (vec![], 0);
    while read_ahead(reader, &mut row, &mut line)? {
        let time = row[0];
        columns.apply(&row, &mut held).map_err(|(column, message)| reader.error(line, column + 1, message))?;
        held.check_inputs().map_err(|(name, message)| {
            let column = reader.column_index(name).map_or(0, |i| i + 1);
            let mut e = reader.error(line, column, message);
            if column == 0 {
                e.message += &format!(" ({name} from the preset or --set)");
            }
            e
        })?;
        let s = span.get_or_insert(InputSpan { t0: time, t_last: time, rows: 0 });
        s.t_last = time;
        s.rows += 1;
    }
    reader.rewind()?;
    Ok(span.expect("a table has data rows"))
}

/// Why a simulation stopped.
#[derive(Debug)]
pub enum SimError {
    Input(InputError),
    Write(std::io::Error),
    /// The integrator failed; the message holds the time, states, inputs and likely cause.
    Integration(String),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Input(e) => write!(f, "{e}"),
            SimError::Write(e) => write!(f, "{e}"),
            SimError::Integration(m) => write!(f, "{m}"),
        }
    }
}

/// The header of the output table.
pub fn output_columns<M: JointDescriptor>() -> Vec<&'static str> {
    std::iter::once("time").chain(M::OUTPUTS.iter().map(|o| o.0)).collect()
}

/// Simulates from the first to the last time of the (checked, rewound) input, each row's
/// inputs held until the next row, writing the outputs every `step` seconds: `rows` rows
/// (from [`InputSpan::check_work`]). The joint must start at the first input time.
pub fn simulate_stream<M: JointDescriptor>(
    model: &mut M,
    joint: &mut dyn Running<M, M::Outputs>,
    reader: &mut TableReader,
    span: &InputSpan,
    step: f64,
    rows: usize,
    out: &mut TableWriter,
) -> Result<(), SimError> {
    let columns = InputColumns::<M>::of(reader);
    // the row read ahead (time first) and its line, applied when the joint reaches its time
    let mut pending: Vec<f64> = vec![];
    let mut pending_line = 0;
    let mut more = read_ahead(reader, &mut pending, &mut pending_line).map_err(SimError::Input)?;
    // Times closer than this count as equal, so a 1 ms grid meets 1 ms input rows.
    let eps = 1e-9 * step;
    let mut output = vec![0.0; 1 + M::OUTPUTS.len()];
    for k in 0..rows {
        let t_report = span.t0 + k as f64 * step;
        // Apply every input row up to the report time, integrating between them.
        while more && pending[0] <= t_report + eps {
            advance(model, joint, pending[0])?;
            columns.apply(&pending, model).map_err(|(column, message)| SimError::Input(reader.error(pending_line, column + 1, message)))?;
            joint.hold(model, false);
            more = read_ahead(reader, &mut pending, &mut pending_line).map_err(SimError::Input)?;
        }
        advance(model, joint, t_report)?;
        output[0] = t_report;
        let outputs = joint.outputs();
        for (slot, column) in output[1..].iter_mut().zip(M::OUTPUTS) {
            *slot = (column.4)(&outputs);
        }
        out.write_row(&output).map_err(SimError::Write)?;
    }
    Ok(())
}

/// Reads the next data row into `row` and its file line into `line`; false at the end of the table.
fn read_ahead(reader: &mut TableReader, row: &mut Vec<f64>, line: &mut u64) -> Result<bool, InputError> {
    let Some(next) = reader.next_row()? else { return Ok(false) };
    row.clear();
    row.extend_from_slice(next);
    *line = reader.line();
    Ok(true)
}

fn advance<M: JointDescriptor>(model: &M, joint: &mut dyn Running<M, M::Outputs>, t: f64) -> Result<(), SimError> {
    let t = t.max(joint.time());
    joint.advance_to(t).map_err(|e| SimError::Integration(format!("{e}\n{}", model.explain_failure(joint))))
}
