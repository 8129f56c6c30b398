//! Speed of the four conformance scenarios: simulated seconds per wall second
//! and right-hand-side evaluations per simulated second, at the default
//! tolerance and at 1e-8, with the method the tolerance selects. Medians of
//! repeated runs, all in this one process.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

const VECTORS: [&str; 4] = ["iha_valve_step", "maestro_sine_gravity", "maestro_load_steps", "maestro_position_loop"];
const REPEATS: usize = 21;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One replay at 1 ms communication steps; returns (wall seconds, simulated seconds, RHS evaluations).
fn run(name: &str, table: &waterjoint::table::Table, rtol: f64) -> (f64, f64, u64) {
    let mut joint = common::vector_joint(name, rtol);
    let start = Instant::now();
    for row in &table.rows {
        joint.advance_to(row[0]).unwrap();
        joint.inputs.u = if name == "maestro_position_loop" {
            let y = joint.outputs();
            common::position_loop_command(row[0], y.theta, y.omega)
        } else {
            row[1]
        };
        joint.inputs.tau_ext = row[2];
    }
    let wall = start.elapsed().as_secs_f64();
    (wall, joint.time(), joint.stats.rhs_evals)
}

use waterjoint::joints::rotary_model::PilotModel;

/// The pressure servovalve driving the Maestro joint (valve_type 1 in the FMU) with the
/// pilot stage `pilot_model`: 10 s of a current sine with steps at 1 ms communication
/// steps; returns simulated seconds per wall second.
fn pressure_joint_speed(pilot_model: PilotModel) -> f64 {
    use waterjoint::joints::rotary_model::{RotaryModel, ValveType};
    use waterjoint::joints::JointDescriptor;
    let model = RotaryModel { valve_type: ValveType::Pressure, pilot_model, ..RotaryModel::default() };
    let runs = (0..5).map(|_| {
        let mut running = model.build(waterjoint::joints::DEFAULT_TOLERANCE, 0.0).unwrap();
        let start = Instant::now();
        for k in 1..=10_000 {
            let t = k as f64 * 1e-3;
            model_input(&mut running, 4.0 * (2.0 * std::f64::consts::PI * 0.5 * t).sin() + if (k / 1500) % 2 == 1 { 2.0 } else { 0.0 });
            running.get_mut().advance_to(t).unwrap();
        }
        start.elapsed().as_secs_f64()
    });
    10.0 / median(runs.collect())
}

/// Holds the current `i_ma` in a running pressure-valve joint.
fn model_input(running: &mut waterjoint::joints::rotary_model::RunningJoint, i_ma: f64) {
    use waterjoint::joints::rotary_model::RunningJoint;
    match running {
        RunningJoint::Pressure(j) => j.inputs.i_ma = i_ma,
        RunningJoint::ReducedPressure(j) => j.inputs.i_ma = i_ma,
        RunningJoint::Flow(_) => unreachable!("valve_type 1"),
    }
}

fn main() {
    println!("{:<24} {:>8} {:>8} {:>16} {:>18} {:>12}", "scenario", "rtol", "method", "x real time", "RHS evals/sim s", "median ms");
    let mut worst = [f64::INFINITY; 2];
    for name in VECTORS {
        let table = common::load_vector(name);
        for (slot, rtol) in [(0, waterjoint::joints::DEFAULT_TOLERANCE), (1, 1e-8)] {
            let runs: Vec<(f64, f64, u64)> = (0..REPEATS).map(|_| run(name, &table, rtol)).collect();
            let wall = median(runs.iter().map(|r| r.0).collect());
            let (_, sim, rhs) = runs[0];
            let speed = sim / wall;
            worst[slot] = worst[slot].min(speed);
            let method = waterjoint::integrator::Method::for_tolerance(rtol).name();
            println!("{name:<24} {rtol:>8.0e} {method:>8} {speed:>16.0} {:>18.0} {:>12.3}", rhs as f64 / sim, wall * 1e3);
        }
    }
    println!(
        "slowest: {:.0}x real time at default tolerance (target 1000x), {:.0}x at 1e-8 (target 100x)",
        worst[0], worst[1]
    );
    for (pilot_model, name) in [(PilotModel::Full, "full"), (PilotModel::Reduced, "reduced")] {
        println!("pressure servovalve joint, {name} pilot stage (10 s, default tolerance): {:.0}x real time", pressure_joint_speed(pilot_model));
    }
}
