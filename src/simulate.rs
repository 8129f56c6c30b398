//! Zero-order-hold simulation of an input table, as the CLI's `simulate` runs it: a check
//! pass over the whole input (ranges, supply, the work it asks for), then the simulation,
//! streaming rows in and out in constant memory.

use crate::joints::JointModel;
use crate::joints::linear::{LinearInputs, LinearOutputs};
use crate::joints::linear_model::{self, LinearModel};
use crate::joints::rotary::{RotaryInputs, RotaryOutputs};
use crate::joints::rotary_model::{RotaryModel, OUTPUTS};
use crate::joints::Running;
use crate::table::{show, InputError, TableReader, TableWriter};
use crate::variables::Variable;
use std::fmt;

pub const INPUT_REQUIRED: &[&str] = &["time"];
/// The rotary joint's input columns; `u` (or `i` with valve_type = 1) is required too.
pub const INPUT_OPTIONAL: &[&str] = &["u", "i", "tau_ext", "p_S", "p_T"];
/// The linear joint's input columns; `u` is required too.
pub const LINEAR_INPUT_OPTIONAL: &[&str] = &["u", "F_ext", "p_S", "p_T"];

/// What `simulate` needs of a model: its input columns (the FMU's input names), their
/// values, and its outputs.
pub trait Simulated: Sized + 'static {
    type Inputs: Copy;
    type Outputs;
    /// The input columns besides time, in the order of [`Simulated::input_values`].
    const INPUT_COLUMNS: &'static [&'static str];
    fn inputs(&self) -> Self::Inputs;
    fn set_inputs(&mut self, inputs: Self::Inputs);
    /// The inputs of one row: each column's value, or `fallback`'s where the column is absent.
    fn inputs_of(row: &[f64], columns: &[Option<usize>], fallback: Self::Inputs) -> Self::Inputs;
    fn input_values(inputs: &Self::Inputs) -> Vec<f64>;
    fn input_variables() -> Vec<Variable<Self, Self::Outputs>>;
    /// (p_S, p_T) of the inputs, and the vapour pressure the tank must not go below.
    fn supply(inputs: &Self::Inputs) -> (f64, f64);
    fn p_vap(&self) -> f64;
    fn output_names() -> Vec<&'static str>;
    /// Writes the outputs into `out`, in the order of [`Simulated::output_names`].
    fn write_outputs(outputs: &Self::Outputs, out: &mut [f64]);
    /// The states, inputs and likely cause of a failed integration.
    fn explain(&self, joint: &dyn Running<Self, Self::Outputs>) -> String;
}

fn pick(row: &[f64], column: Option<usize>, value: f64) -> f64 {
    column.map_or(value, |i| row[i])
}

impl Simulated for RotaryModel {
    type Inputs = RotaryInputs;
    type Outputs = RotaryOutputs;
    const INPUT_COLUMNS: &'static [&'static str] = INPUT_OPTIONAL;
    fn inputs(&self) -> RotaryInputs {
        self.inputs
    }
    fn set_inputs(&mut self, inputs: RotaryInputs) {
        self.inputs = inputs;
    }
    fn inputs_of(row: &[f64], columns: &[Option<usize>], fallback: RotaryInputs) -> RotaryInputs {
        RotaryInputs {
            u: pick(row, columns[0], fallback.u),
            i_ma: pick(row, columns[1], fallback.i_ma),
            tau_ext: pick(row, columns[2], fallback.tau_ext),
            p_s: pick(row, columns[3], fallback.p_s),
            p_t: pick(row, columns[4], fallback.p_t),
        }
    }
    fn input_values(i: &RotaryInputs) -> Vec<f64> {
        vec![i.u, i.i_ma, i.tau_ext, i.p_s, i.p_t]
    }
    fn input_variables() -> Vec<Variable<Self, RotaryOutputs>> {
        RotaryModel::variables_named(INPUT_OPTIONAL)
    }
    fn supply(i: &RotaryInputs) -> (f64, f64) {
        (i.p_s, i.p_t)
    }
    fn p_vap(&self) -> f64 {
        self.params.fluid.p_vap
    }
    fn output_names() -> Vec<&'static str> {
        OUTPUTS.iter().map(|o| o.0).collect()
    }
    fn write_outputs(o: &RotaryOutputs, out: &mut [f64]) {
        for (slot, c) in out.iter_mut().zip(&OUTPUTS) {
            *slot = (c.4)(o);
        }
    }
    fn explain(&self, joint: &dyn Running<Self, RotaryOutputs>) -> String {
        self.explain_failure(joint, self.start.theta_0)
    }
}

impl Simulated for LinearModel {
    type Inputs = LinearInputs;
    type Outputs = LinearOutputs;
    const INPUT_COLUMNS: &'static [&'static str] = LINEAR_INPUT_OPTIONAL;
    fn inputs(&self) -> LinearInputs {
        self.inputs
    }
    fn set_inputs(&mut self, inputs: LinearInputs) {
        self.inputs = inputs;
    }
    fn inputs_of(row: &[f64], columns: &[Option<usize>], fallback: LinearInputs) -> LinearInputs {
        LinearInputs {
            u: pick(row, columns[0], fallback.u),
            f_ext: pick(row, columns[1], fallback.f_ext),
            p_s: pick(row, columns[2], fallback.p_s),
            p_t: pick(row, columns[3], fallback.p_t),
        }
    }
    fn input_values(i: &LinearInputs) -> Vec<f64> {
        vec![i.u, i.f_ext, i.p_s, i.p_t]
    }
    fn input_variables() -> Vec<Variable<Self, LinearOutputs>> {
        LinearModel::variables_named(LINEAR_INPUT_OPTIONAL)
    }
    fn supply(i: &LinearInputs) -> (f64, f64) {
        (i.p_s, i.p_t)
    }
    fn p_vap(&self) -> f64 {
        self.params.fluid.p_vap
    }
    fn output_names() -> Vec<&'static str> {
        linear_model::OUTPUTS.iter().map(|o| o.0).collect()
    }
    fn write_outputs(o: &LinearOutputs, out: &mut [f64]) {
        for (slot, c) in out.iter_mut().zip(&linear_model::OUTPUTS) {
            *slot = (c.4)(o);
        }
    }
    fn explain(&self, joint: &dyn Running<Self, LinearOutputs>) -> String {
        self.explain_failure(joint)
    }
}

/// Output rows and simulated seconds a run may take unless raised on the command line:
/// 1e7 rows are a CSV of some 3 GB; 1e5 s are 28 h of joint time.
pub const DEFAULT_MAX_ROWS: f64 = 1e7;
pub const DEFAULT_MAX_TIME: f64 = 1e5;
/// Bytes per output row, for the size quoted when a run is refused.
const BYTES_PER_ROW: f64 = (1 + OUTPUTS.len()) as f64 * 23.0;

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

    /// Refuses a run above `max_rows` output rows or `max_time` simulated seconds.
    pub fn check_work(&self, step: f64, max_rows: f64, max_time: f64) -> Result<usize, String> {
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
                show(rows * BYTES_PER_ROW * 1e-9),
                show(max_rows)
            ));
        }
        Ok(rows as usize)
    }
}

fn input_columns<M: Simulated>(reader: &TableReader) -> Vec<Option<usize>> {
    M::INPUT_COLUMNS.iter().map(|name| reader.column_index(name)).collect()
}

/// The check pass: every row's inputs within their declared ranges and a supply the model
/// takes (p_S > p_T >= fluid.p_vap, with `model`'s values standing in for absent columns).
/// Leaves the reader rewound.
pub fn check_inputs<M: Simulated>(reader: &mut TableReader, model: &M) -> Result<InputSpan, InputError> {
    let columns = input_columns::<M>(reader);
    let rows = M::input_variables();
    let p_vap = model.p_vap();
    let mut span: Option<InputSpan> = None;
    while let Some(row) = reader.next_row()? {
        let (time, inputs) = (row[0], M::inputs_of(row, &columns, model.inputs()));
        let line = reader.line();
        let at = |name: &str, message: String| {
            let column = reader.column_index(name).map_or(0, |i| i + 1);
            let mut e = reader.error(line, column, message);
            if column == 0 {
                e.message += &format!(" ({name} from the preset or --set)");
            }
            e
        };
        for (v, value) in rows.iter().zip(M::input_values(&inputs)) {
            if !v.admits(value) {
                return Err(at(&v.name, v.outside_range(value)));
            }
        }
        let (p_s, p_t) = M::supply(&inputs);
        if p_t < p_vap {
            return Err(at("p_T", format!("p_T = {} Pa is below the vapour pressure fluid.p_vap = {} Pa (pressures are absolute, in Pa)", show(p_t), show(p_vap))));
        }
        if p_s <= p_t {
            return Err(at("p_S", format!("p_S = {} Pa does not exceed p_T = {} Pa: the supply must be above the tank (pressures are absolute, in Pa)", show(p_s), show(p_t))));
        }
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
pub fn output_columns<M: Simulated>() -> Vec<&'static str> {
    std::iter::once("time").chain(M::output_names()).collect()
}

/// Simulates from the first to the last time of the (checked, rewound) input, each row's
/// inputs held until the next row, writing the outputs every `step` seconds: `rows` rows
/// (from [`InputSpan::check_work`]). The joint must start at the first input time.
pub fn simulate_stream<M: Simulated>(
    model: &mut M,
    joint: &mut dyn Running<M, M::Outputs>,
    reader: &mut TableReader,
    span: &InputSpan,
    step: f64,
    rows: usize,
    out: &mut TableWriter,
) -> Result<(), SimError> {
    let columns = input_columns::<M>(reader);
    let fallback = model.inputs();
    let mut next = || -> Result<Option<(f64, M::Inputs)>, SimError> {
        Ok(reader.next_row().map_err(SimError::Input)?.map(|row| (row[0], M::inputs_of(row, &columns, fallback))))
    };
    // Times closer than this count as equal, so a 1 ms grid meets 1 ms input rows.
    let eps = 1e-9 * step;
    let mut pending = next()?;
    let mut output = vec![0.0; 1 + M::output_names().len()];
    for k in 0..rows {
        let t_report = span.t0 + k as f64 * step;
        // Apply every input row up to the report time, integrating between them.
        while let Some((time, inputs)) = pending.filter(|(time, _)| *time <= t_report + eps) {
            advance(model, joint, time)?;
            model.set_inputs(inputs);
            joint.hold(model, false);
            pending = next()?;
        }
        advance(model, joint, t_report)?;
        output[0] = t_report;
        M::write_outputs(&joint.outputs(), &mut output[1..]);
        out.write_row(&output).map_err(SimError::Write)?;
    }
    Ok(())
}

fn advance<M: Simulated>(model: &M, joint: &mut dyn Running<M, M::Outputs>, t: f64) -> Result<(), SimError> {
    let t = t.max(joint.time());
    joint.advance_to(t).map_err(|e| SimError::Integration(format!("{e}\n{}", model.explain(joint))))
}
