//! Zero-order-hold simulation of an input table, as the CLI's `simulate` runs it: a check
//! pass over the whole input (ranges, supply, the work it asks for), then the simulation,
//! streaming rows in and out in constant memory.

use crate::integrator::IntegrationError;
use crate::joint::Joint;
use crate::physics::{Inputs, Params, Supply, OUTPUT_NAMES, STATE_NAMES};
use crate::table::{show, InputError, TableReader, TableWriter};
use std::fmt;

pub const INPUT_REQUIRED: &[&str] = &["time", "u"];
pub const INPUT_OPTIONAL: &[&str] = &["tau_ext", "p_S", "p_T"];
const INPUT_COLUMNS: [&str; 4] = ["u", "tau_ext", "p_S", "p_T"];

/// Largest magnitude accepted per input column, with the unit: beyond it a value is a unit
/// or file error (u is normalised and saturates at +-1; 1e6 N.m is some 300 times the
/// Maestro's hydraulic torque; 1e9 Pa is 10 kbar).
pub const INPUT_LIMITS: [(&str, f64, &str); 4] = [("u", 10.0, ""), ("tau_ext", 1e6, " N.m"), ("p_S", 1e9, " Pa"), ("p_T", 1e9, " Pa")];

/// Output rows and simulated seconds a run may take unless raised on the command line:
/// 1e7 rows are a CSV of some 3 GB; 1e5 s are 28 h of joint time.
pub const DEFAULT_MAX_ROWS: f64 = 1e7;
pub const DEFAULT_MAX_TIME: f64 = 1e5;
/// Bytes per output row, for the size quoted when a run is refused.
const BYTES_PER_ROW: f64 = 13.0 * 23.0;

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

/// The inputs of one row; columns the table lacks keep `fallback`'s values.
fn inputs_of(row: &[f64], columns: &[Option<usize>; 4], fallback: Inputs) -> Inputs {
    let pick = |c: Option<usize>, value: f64| c.map_or(value, |i| row[i]);
    Inputs {
        u: pick(columns[0], fallback.u),
        tau_ext: pick(columns[1], fallback.tau_ext),
        p_s: pick(columns[2], fallback.p_s),
        p_t: pick(columns[3], fallback.p_t),
    }
}

fn input_columns(reader: &TableReader) -> [Option<usize>; 4] {
    INPUT_COLUMNS.map(|name| reader.column_index(name))
}

/// The check pass: every row's inputs within [`INPUT_LIMITS`] and a supply the model takes
/// (p_S > p_T >= fluid.p_vap, with `supply` standing in for absent columns). Leaves the
/// reader rewound.
pub fn check_inputs(reader: &mut TableReader, params: &Params, supply: Supply) -> Result<InputSpan, InputError> {
    let columns = input_columns(reader);
    let fallback = Inputs::new(0.0, 0.0, supply);
    let mut span: Option<InputSpan> = None;
    while let Some(row) = reader.next_row()? {
        let (time, inputs) = (row[0], inputs_of(row, &columns, fallback));
        let line = reader.line();
        let at = |name: &str, message: String| {
            let column = reader.column_index(name).map_or(0, |i| i + 1);
            let mut e = reader.error(line, column, message);
            if column == 0 {
                e.message += &format!(" ({name} from the preset or --set)");
            }
            e
        };
        let values = [inputs.u, inputs.tau_ext, inputs.p_s, inputs.p_t];
        for ((name, limit, unit), value) in INPUT_LIMITS.iter().zip(values) {
            if value.abs() > *limit {
                return Err(at(name, format!("{name} = {}{unit} is outside its range -{}..{}{unit}", show(value), show(*limit), show(*limit))));
            }
        }
        if inputs.p_t < params.p_vap {
            return Err(at("p_T", format!("p_T = {} Pa is below the vapour pressure fluid.p_vap = {} Pa (pressures are absolute, in Pa)", show(inputs.p_t), show(params.p_vap))));
        }
        if inputs.p_s <= inputs.p_t {
            return Err(at("p_S", format!("p_S = {} Pa does not exceed p_T = {} Pa: the supply must be above the tank (pressures are absolute, in Pa)", show(inputs.p_s), show(inputs.p_t))));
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

/// The integrator's error with where it stopped: states, inputs, and what in them most
/// likely made the model unsolvable. `theta_start` is the angle the run started from.
fn failure(joint: &Joint, error: &IntegrationError, theta_start: f64) -> String {
    let (p, y, i) = (&joint.params, &joint.state.y, &joint.inputs);
    let states: Vec<String> = STATE_NAMES.iter().zip(y).map(|(n, v)| format!("{n} = {}", show(*v))).collect();
    let theta = y[crate::physics::THETA];
    let mut causes = vec![];
    if y.iter().any(|v| !v.is_finite()) {
        causes.push("a state is no longer finite: check the parameters set with --set".to_string());
    }
    let hydraulic = p.d * (i.p_s - i.p_t);
    if i.tau_ext.abs() > 10.0 * hydraulic {
        causes.push(format!(
            "tau_ext = {} N.m is {:.0} times the largest torque the vane holds, D (p_S - p_T) = {} N.m: it slams the joint into an end stop",
            show(i.tau_ext),
            i.tau_ext.abs() / hydraulic,
            show(hydraulic)
        ));
    }
    if theta > p.theta_max + 0.01 || theta < p.theta_min - 0.01 {
        let (stop, chamber, stroke_left) = if theta > p.theta_max { (p.theta_max, "B", "theta_max - theta") } else { (p.theta_min, "A", "theta - theta_min") };
        let volume = p.v_0 - p.d * (theta - stop).abs();
        causes.push(format!(
            "theta = {} rad is {} rad beyond the end stop at {} rad (the run started at theta = {} rad): the stop spring stop.k = {} N.m/rad pushes with {} N.m and chamber {chamber}'s volume V_0 + D ({stroke_left}) is down to {} m3 of V_0 = {} m3; check theta_0 and the load",
            show(theta),
            show((theta - stop).abs()),
            show(stop),
            show(theta_start),
            show(p.k_stop),
            show(p.k_stop * (theta - stop).abs()),
            show(volume),
            show(p.v_0)
        ));
    }
    if causes.is_empty() {
        causes.push("none found in the states and inputs: try a tighter --tolerance, or check the parameters set with --set".to_string());
    }
    format!(
        "{error}\n  states: {}\n  inputs: u = {}, tau_ext = {} N.m, p_S = {} Pa, p_T = {} Pa\n  likely cause: {}",
        states.join(", "),
        show(i.u),
        show(i.tau_ext),
        show(i.p_s),
        show(i.p_t),
        causes.join("; ")
    )
}

/// The header of the output table.
pub fn output_columns() -> Vec<&'static str> {
    std::iter::once("time").chain(OUTPUT_NAMES).collect()
}

/// Simulates from the first to the last time of the (checked, rewound) input, each row's
/// inputs held until the next row, writing the outputs every `step` seconds: `rows` rows
/// (from [`InputSpan::check_work`]). The joint must start at the first input time.
pub fn simulate_stream(joint: &mut Joint, reader: &mut TableReader, span: &InputSpan, step: f64, rows: usize, out: &mut TableWriter) -> Result<(), SimError> {
    let columns = input_columns(reader);
    let fallback = joint.inputs;
    let mut next = || -> Result<Option<(f64, Inputs)>, SimError> {
        Ok(reader.next_row().map_err(SimError::Input)?.map(|row| (row[0], inputs_of(row, &columns, fallback))))
    };
    // Times closer than this count as equal, so a 1 ms grid meets 1 ms input rows.
    let eps = 1e-9 * step;
    let theta_start = joint.state.y[crate::physics::THETA];
    let mut pending = next()?;
    let mut output = [0.0; 1 + OUTPUT_NAMES.len()];
    for k in 0..rows {
        let t_report = span.t0 + k as f64 * step;
        // Apply every input row up to the report time, integrating between them.
        while let Some((time, inputs)) = pending.filter(|(time, _)| *time <= t_report + eps) {
            advance(joint, time, theta_start)?;
            joint.inputs = inputs;
            pending = next()?;
        }
        advance(joint, t_report, theta_start)?;
        output[0] = t_report;
        output[1..].copy_from_slice(&joint.outputs().values());
        out.write_row(&output).map_err(SimError::Write)?;
    }
    Ok(())
}

fn advance(joint: &mut Joint, t: f64, theta_start: f64) -> Result<(), SimError> {
    joint.advance_to(t.max(joint.time())).map_err(|e| SimError::Integration(failure(joint, &e, theta_start)))
}
