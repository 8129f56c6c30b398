//! Zero-order-hold simulation of an input table, as the CLI's `simulate` runs it.

use crate::integrator::IntegrationError;
use crate::joint::Joint;
use crate::physics::{Inputs, OUTPUT_NAMES};
use crate::table::Table;

pub const INPUT_REQUIRED: &[&str] = &["time", "u"];
pub const INPUT_OPTIONAL: &[&str] = &["tau_ext", "p_S", "p_T"];

/// Inputs of row `k` of `table`: missing columns keep the joint's current value.
fn inputs_at(table: &Table, columns: &[Option<usize>; 4], k: usize, current: Inputs) -> Inputs {
    let row = &table.rows[k];
    let pick = |c: Option<usize>, fallback: f64| c.map_or(fallback, |i| row[i]);
    Inputs {
        u: pick(columns[0], current.u),
        tau_ext: pick(columns[1], current.tau_ext),
        p_s: pick(columns[2], current.p_s),
        p_t: pick(columns[3], current.p_t),
    }
}

/// Simulates from the first to the last time of `table`, each row's inputs held
/// until the next row, reporting the outputs every `step` seconds. The joint
/// must start at the table's first time.
pub fn simulate_table(joint: &mut Joint, table: &Table, step: f64) -> Result<Table, IntegrationError> {
    let columns = ["u", "tau_ext", "p_S", "p_T"].map(|name| table.column_index(name));
    let t0 = table.rows[0][0];
    let t_last = table.rows[table.rows.len() - 1][0];
    // Times closer than this count as equal, so a 1 ms grid meets 1 ms input rows.
    let eps = 1e-9 * step;
    let n_steps = ((t_last - t0) / step + 1e-9).floor() as usize;

    let mut out = Table { columns: std::iter::once("time").chain(OUTPUT_NAMES).map(String::from).collect(), rows: vec![] };
    let mut next_row = 0;
    for k in 0..=n_steps {
        let t_report = t0 + k as f64 * step;
        // Apply every input row up to the report time, integrating between them.
        while next_row < table.rows.len() && table.rows[next_row][0] <= t_report + eps {
            joint.advance_to(table.rows[next_row][0].max(joint.time()))?;
            joint.inputs = inputs_at(table, &columns, next_row, joint.inputs);
            next_row += 1;
        }
        joint.advance_to(t_report.max(joint.time()))?;
        let mut row = vec![t_report];
        row.extend(joint.outputs().values());
        out.rows.push(row);
    }
    Ok(out)
}
