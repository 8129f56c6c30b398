//! The integration methods side by side on the spec's four conformance vectors at
//! rtol 1e-6 and 1e-8: largest deviation from the reference, work per 1 ms step and
//! wall time per 1 ms step (median and range of interleaved repetitions, in this process).
//! `cargo bench --bench methods`; the figures feed docs/integrator.md.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;
use waterjoint::integrator::{Method, Stats};

const VECTORS: [&str; 4] = ["iha_valve_step", "maestro_sine_gravity", "maestro_load_steps", "maestro_position_loop"];
const REPEATS: usize = 9;

struct Run {
    err: common::MaxErrors,
    stats: Stats,
    steps: usize,
    wall: f64,
}

/// Replays a vector as `common::replay` does, with `method`.
fn replay(name: &str, table: &waterjoint::table::Table, method: Method, rtol: f64) -> Run {
    let col = |c: &str| table.column_index(c).unwrap();
    let (iu, itau, ith, iom, ipa, ipb) = (col("u"), col("tau_ext"), col("theta"), col("omega"), col("p_A"), col("p_B"));
    let mut joint = common::vector_joint(name, rtol);
    let mut err = common::MaxErrors::default();
    let start = Instant::now();
    for row in &table.rows {
        joint.advance_with(method, row[0]).expect("integration succeeds");
        let y = joint.outputs();
        err.theta = err.theta.max((y.theta - row[ith]).abs());
        err.omega = err.omega.max((y.omega - row[iom]).abs());
        err.p = err.p.max((y.p_a - row[ipa]).abs()).max((y.p_b - row[ipb]).abs());
        joint.inputs.u = if name == "maestro_position_loop" { common::position_loop_command(row[0], y.theta, y.omega) } else { row[iu] };
        joint.inputs.tau_ext = row[itau];
    }
    Run { err, stats: joint.stats, steps: table.rows.len() - 1, wall: start.elapsed().as_secs_f64() }
}

fn median_range(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}

fn main() {
    println!(
        "{:<22} {:>5} {:<9} {:>9} {:>9} {:>9} {:>6} {:>6} {:>6} {:>6} {:>20}",
        "vector", "rtol", "method", "dtheta", "domega", "dp [Pa]", "acc", "rej", "rhs", "solves", "ns/step med [range]"
    );
    for name in VECTORS {
        let table = common::load_vector(name);
        for rtol in [1e-6, 1e-7, 1e-8] {
            // The automatic choice through this harness is exactly what the joint does.
            let auto = replay(name, &table, Method::for_tolerance(rtol), rtol);
            let joint = common::replay(name, rtol);
            assert_eq!((auto.err.theta, auto.err.p), (joint.theta, joint.p), "{name}: harness differs from Joint");

            let mut walls = vec![Vec::new(); Method::ALL.len()];
            let mut runs: Vec<Option<Run>> = Method::ALL.iter().map(|_| None).collect();
            for _ in 0..REPEATS {
                for (k, &method) in Method::ALL.iter().enumerate() {
                    let r = replay(name, &table, method, rtol);
                    walls[k].push(r.wall / r.steps as f64 * 1e9);
                    runs[k] = Some(r);
                }
            }
            for (k, &method) in Method::ALL.iter().enumerate() {
                let r = runs[k].as_ref().unwrap();
                let per = |x: u64| x as f64 / r.steps as f64;
                let (med, lo, hi) = median_range(walls[k].clone());
                let mark = if method == Method::for_tolerance(rtol) { "*" } else { "" };
                println!(
                    "{name:<22} {rtol:>5.0e} {:<9} {:>9.2e} {:>9.2e} {:>9.2e} {:>6.2} {:>6.3} {:>6.2} {:>6.2} {:>8.0} [{:.0}-{:.0}]",
                    format!("{}{mark}", method.name()),
                    r.err.theta, r.err.omega, r.err.p,
                    per(r.stats.accepted), per(r.stats.rejected), per(r.stats.rhs_evals), per(r.stats.solves), med, lo, hi
                );
            }
        }
    }
    println!("* = the automatic choice (Method::for_tolerance); counts and times per 1 ms step");
}
