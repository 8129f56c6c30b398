//! Zero-order-hold simulation of an input table, as the CLI's `simulate` runs it.

use crate::integrator::IntegrationError;
use crate::joints::rotary_model::{RotaryModel, Running, OUTPUTS};
use crate::table::Table;

pub const INPUT_REQUIRED: &[&str] = &["time"];
/// The input columns and the model's input each sets; `u` or `i` is required too.
pub const INPUT_OPTIONAL: &[&str] = &["u", "i", "tau_ext", "p_S", "p_T"];

/// Holds the inputs of row `k` of `table` in `model`: missing columns keep their value.
fn hold_row(model: &mut RotaryModel, table: &Table, columns: &[Option<usize>; 5], k: usize) {
    let row = &table.rows[k];
    let inputs = &mut model.inputs;
    let slots = [&mut inputs.u, &mut inputs.i_ma, &mut inputs.tau_ext, &mut inputs.p_s, &mut inputs.p_t];
    for (slot, column) in slots.into_iter().zip(columns) {
        if let Some(c) = column {
            *slot = row[*c];
        }
    }
}

/// Simulates from the first to the last time of `table`, each row's inputs held
/// until the next row, reporting the outputs every `step` seconds. The joint
/// must start at the table's first time.
pub fn simulate_table(model: &mut RotaryModel, joint: &mut dyn Running, table: &Table, step: f64) -> Result<Table, IntegrationError> {
    let columns = ["u", "i", "tau_ext", "p_S", "p_T"].map(|name| table.column_index(name));
    let t0 = table.rows[0][0];
    let t_last = table.rows[table.rows.len() - 1][0];
    // Times closer than this count as equal, so a 1 ms grid meets 1 ms input rows.
    let eps = 1e-9 * step;
    let n_steps = ((t_last - t0) / step + 1e-9).floor() as usize;

    let names = std::iter::once("time").chain(OUTPUTS.iter().map(|o| o.0));
    let mut out = Table { columns: names.map(String::from).collect(), rows: vec![] };
    let mut next_row = 0;
    for k in 0..=n_steps {
        let t_report = t0 + k as f64 * step;
        // Apply every input row up to the report time, integrating between them.
        while next_row < table.rows.len() && table.rows[next_row][0] <= t_report + eps {
            joint.advance_to(table.rows[next_row][0].max(joint.time()))?;
            hold_row(model, table, &columns, next_row);
            joint.hold(model, false);
            next_row += 1;
        }
        joint.advance_to(t_report.max(joint.time()))?;
        let outputs = joint.outputs();
        out.rows.push(std::iter::once(t_report).chain(OUTPUTS.iter().map(|o| (o.4)(&outputs))).collect());
    }
    Ok(out)
}
