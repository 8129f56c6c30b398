//! Shared helpers of the integration tests: the spec's conformance vectors.
#![allow(dead_code)] // each test binary uses its own subset

use std::path::PathBuf;
use waterjoint::joint::Joint;
use waterjoint::physics::{InitialState, Params};
use waterjoint::table::Table;

pub fn shared_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared")
}

pub const VECTOR_COLUMNS: &[&str] = &["time", "u", "tau_ext", "x_v", "p_A", "p_B", "theta", "omega", "tau_hyd"];

pub fn load_vector(name: &str) -> Table {
    let path = shared_dir().join("conformance").join(format!("{name}.csv"));
    Table::read(&path, VECTOR_COLUMNS, &[]).expect("conformance vector readable")
}

/// Preset and settings of each conformance vector, as the spec's table gives them.
pub fn vector_joint(name: &str, rtol: f64) -> Joint {
    let (preset, settings): (&str, &[(&str, f64)]) = match name {
        "iha_valve_step" => ("iha_tapwater", &[("theta_0", -1.5)]),
        "maestro_sine_gravity" => ("maestro_water", &[]),
        "maestro_load_steps" => ("maestro_water", &[("load.M_x", 0.0), ("theta_0", 0.5)]),
        "maestro_position_loop" => ("maestro_water", &[]),
        _ => panic!("unknown vector {name}"),
    };
    let (mut params, supply) = Params::preset(preset).unwrap();
    let mut init = InitialState::default();
    for &(key, value) in settings {
        if key.ends_with("_0") {
            init.set(key, value).unwrap();
        } else {
            params.set(key, value).unwrap();
        }
    }
    Joint::new(params, supply, &init, rtol, 0.0).unwrap()
}

/// Position controller of `maestro_position_loop`.
pub fn position_loop_command(t: f64, theta: f64, omega: f64) -> f64 {
    let reference = if t < 0.2 - 1e-9 { 0.0 } else if t < 1.7 - 1e-9 { 2.0 } else { 1.0 };
    (2.0 * (reference - theta) - 0.05 * omega).clamp(-1.0, 1.0)
}

#[derive(Debug, Default, Clone, Copy)]
pub struct MaxErrors {
    pub theta: f64,
    pub omega: f64,
    pub p: f64,
}

/// Replays a vector at 1 ms steps (the position loop closed on the simulated
/// state) and returns the largest deviations from the reference.
pub fn replay(name: &str, rtol: f64) -> MaxErrors {
    let table = load_vector(name);
    let mut joint = vector_joint(name, rtol);
    let col = |c: &str| table.column_index(c).unwrap();
    let (iu, itau, ith, iom, ipa, ipb) = (col("u"), col("tau_ext"), col("theta"), col("omega"), col("p_A"), col("p_B"));
    let mut err = MaxErrors::default();
    for row in &table.rows {
        let t = row[0];
        joint.advance_to(t).expect("integration succeeds");
        let y = joint.outputs();
        err.theta = err.theta.max((y.theta - row[ith]).abs());
        err.omega = err.omega.max((y.omega - row[iom]).abs());
        err.p = err.p.max((y.p_a - row[ipa]).abs()).max((y.p_b - row[ipb]).abs());
        joint.inputs.u = if name == "maestro_position_loop" {
            position_loop_command(t, y.theta, y.omega)
        } else {
            row[iu]
        };
        joint.inputs.tau_ext = row[itau];
    }
    err
}
