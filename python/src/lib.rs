//! `waterjoint._native`: the Rust library's commands for Python, through `waterjoint::api`
//! (the CLI's own code path). The GIL is released while Rust works, so Dask's threads
//! run diagnoses side by side; errors become `InputError` (what the CLI exits 2 for) or
//! `WaterJointError` (exit 1), with the CLI's messages.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use waterjoint::api::{self, ApiError, RecordRequest, SimulateOptions};
use waterjoint::diagnose::recording_reader::ReadOptions;
use waterjoint::diagnose::recording_units::DEFAULT_AMBIENT;

create_exception!(_native, WaterJointError, PyRuntimeError, "A command of the Rust library failed.");
create_exception!(_native, InputError, PyValueError, "Bad input: a file, an argument or a parameter.");

fn to_py(e: ApiError) -> PyErr {
    match e {
        ApiError::BadInput(m) => InputError::new_err(m),
        ApiError::Failed(m) => WaterJointError::new_err(m),
    }
}

/// The diagnosis of the recording CSV at `path` as JSON text (`waterjoint diagnose --json`).
#[pyfunction]
#[pyo3(signature = (path, preset=None, settings=vec![], gauge=false, ambient=DEFAULT_AMBIENT, columns=vec![]))]
fn diagnose_json(
    py: Python<'_>,
    path: PathBuf,
    preset: Option<String>,
    settings: Vec<String>,
    gauge: bool,
    ambient: f64,
    columns: Vec<String>,
) -> PyResult<String> {
    let options = ReadOptions { gauge, ambient, columns };
    py.detach(|| api::diagnose_json(std::slice::from_ref(&path), &options, preset.as_deref(), &settings, None)).map_err(to_py)
}

/// A test-rig-like recording (`waterjoint record`): its column names, its columns, and the
/// JSON of what it conceals. With `out`, also written there as `waterjoint record --out` does.
#[pyfunction]
#[pyo3(signature = (preset="maestro_water".to_string(), effects=vec![], params=vec![], seed=1, duration=12.0, settings=vec![], physics=vec![], setup=vec![], sample_time=1e-3, out=None))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn record(
    py: Python<'_>,
    preset: String,
    effects: Vec<String>,
    params: Vec<String>,
    seed: u64,
    duration: f64,
    settings: Vec<String>,
    physics: Vec<String>,
    setup: Vec<String>,
    sample_time: f64,
    out: Option<PathBuf>,
) -> PyResult<(Vec<String>, Vec<Vec<f64>>, String)> {
    let request = RecordRequest { preset, settings, effects, physics, setup, params, seed, duration, sample_time, logger: Default::default() };
    py.detach(|| {
        let (table, truth) = api::record_table(&request)?;
        if let Some(path) = &out {
            table.write(path).map_err(|e| ApiError::Failed(format!("cannot write {}: {e} ({} is left as it was)", path.display(), path.display())))?;
        }
        let columns = (0..table.columns.len()).map(|c| table.rows.iter().map(|r| r[c]).collect()).collect();
        Ok((table.columns, columns, serde_json::to_string(&truth).expect("serializable")))
    })
    .map_err(to_py)
}

/// Simulates the input CSV `input` into the CSV `out` (`waterjoint simulate`); returns
/// (simulated seconds, rows, accepted steps, rejected steps, RHS evaluations).
#[pyfunction]
#[pyo3(signature = (input, out, preset="maestro_water".to_string(), settings=vec![], tolerance=waterjoint::joints::DEFAULT_TOLERANCE, step=1e-3, max_rows=waterjoint::simulate::DEFAULT_MAX_ROWS, max_time=waterjoint::simulate::DEFAULT_MAX_TIME))]
#[allow(clippy::too_many_arguments)]
fn simulate(
    py: Python<'_>,
    input: PathBuf,
    out: PathBuf,
    preset: String,
    settings: Vec<String>,
    tolerance: f64,
    step: f64,
    max_rows: f64,
    max_time: f64,
) -> PyResult<(f64, usize, u64, u64, u64)> {
    let options = SimulateOptions { preset, settings, tolerance, step, max_rows, max_time };
    let done = py.detach(|| api::simulate(&options, &input, &out)).map_err(to_py)?;
    Ok((done.seconds, done.rows, done.accepted, done.rejected, done.rhs_evals))
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(diagnose_json, m)?)?;
    m.add_function(wrap_pyfunction!(record, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add("WaterJointError", m.py().get_type::<WaterJointError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
