//! The linear joint's speed at 1 ms communication steps and the default tolerance (1e-6),
//! against real time: a position loop (0.5 m/s-class moves over 1 m, then a full-speed
//! move) on both presets, through `Joint` directly and through the FMU's C entry points
//! (in-process); beside them the rotary joint (maestro_water) on the same loop in angle, as
//! the machine's yardstick (the ratio holds on a loaded machine). Median and range of
//! interleaved repetitions. Target: >= 1000x real time.
//! `cargo bench --bench linear_joint`.

use std::time::Instant;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::guid_of;
use waterjoint::fmi::types::*;
use waterjoint::joints::linear::{LinearAssembly, LinearInitial, LinearInputs, LinearJoint, LINEAR_PRESETS};
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::flow_rotary::{FlowJoint, FlowRotary};
use waterjoint::joints::rotary::{RotaryInitial, RotaryInputs};
use waterjoint::joints::{Joint, JointModel, DEFAULT_TOLERANCE};

const STEP: f64 = 1e-3;
const DURATION: f64 = 10.0;
const REPEATS: usize = 9;

/// Reference of the position loop: 0.1 -> 1.1 -> 0.1 m, then a step across the stroke.
fn reference(t: f64) -> f64 {
    match t {
        t if t < 2.5 => 0.1,
        t if t < 5.0 => 1.1,
        t if t < 7.5 => 0.1,
        _ => 1.1,
    }
}

fn command(t: f64, x: f64) -> f64 {
    (8.0 * (reference(t) - x)).clamp(-1.0, 1.0)
}

fn run_joint(preset: &str) -> (f64, u64) {
    let (p, s) = LinearAssembly::preset(preset).unwrap();
    let inputs = LinearInputs { u: 0.0, f_ext: 0.0, p_s: s.p_s, p_t: s.p_t };
    let mut joint: LinearJoint = Joint::new(p, inputs, &LinearInitial { x: 0.1, ..Default::default() }, DEFAULT_TOLERANCE, 0.0).unwrap();
    let steps = (DURATION / STEP).round() as usize;
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * STEP;
        joint.inputs.u = command(t, joint.state.y[LinearAssembly::X]);
        joint.advance_to(t + STEP).expect("the loop runs");
    }
    (start.elapsed().as_secs_f64(), joint.stats.accepted)
}

/// The rotary joint on the same loop (reference in rad instead of m, from -0.5 rad).
fn run_rotary() -> f64 {
    let (p, s) = FlowRotary::preset("maestro_water").unwrap();
    let mut joint: FlowJoint = Joint::new(p, RotaryInputs::new(0.0, 0.0, s), &RotaryInitial { theta: 0.1, ..Default::default() }, DEFAULT_TOLERANCE, 0.0).unwrap();
    let steps = (DURATION / STEP).round() as usize;
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * STEP;
        joint.inputs.u = command(t, joint.state.y[FlowRotary::THETA]);
        joint.advance_to(t + STEP).expect("the loop runs");
    }
    start.elapsed().as_secs_f64()
}

unsafe extern "C" fn quiet(_: Fmi2ComponentEnvironment, _: Fmi2String, _: i32, _: Fmi2String, _: Fmi2String) {}

fn run_fmu() -> f64 {
    type Plain = unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, i32, Fmi2String, Fmi2String);
    // SAFETY: the FMU calls the logger with one variadic argument, which `quiet` ignores.
    let logger = Some(unsafe { std::mem::transmute::<Plain, unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2String, i32, Fmi2String, Fmi2String, ...)>(quiet) });
    let functions = CallbackFunctions { logger, allocate_memory: None, free_memory: None, step_finished: None, component_environment: std::ptr::null_mut() };
    let guid = std::ffi::CString::new(guid_of::<LinearModel>()).unwrap();
    let c = fmi2Instantiate(c"bench".as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), std::ptr::null(), &functions, 0, 0);
    assert!(!c.is_null());
    let vr = |name: &str| LinearModel::variables().iter().find(|v| v.name == name).unwrap().vr;
    let (u, x, x_0) = (vr("u"), vr("x"), vr("x_0"));
    assert_eq!(fmi2SetReal(c, &x_0, 1, &0.1), Status::Ok);
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
    assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
    assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
    let steps = (DURATION / STEP).round() as usize;
    let mut position = 0.1;
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * STEP;
        let cmd = command(t, position);
        assert_eq!(fmi2SetReal(c, &u, 1, &cmd), Status::Ok);
        assert_eq!(fmi2DoStep(c, t, STEP, 1), Status::Ok);
        assert_eq!(fmi2GetReal(c, &x, 1, &mut position), Status::Ok);
    }
    let wall = start.elapsed().as_secs_f64();
    fmi2FreeInstance(c);
    wall
}

fn median_range(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[0], v[v.len() - 1])
}

fn main() {
    println!("linear joint, position loop over {DURATION} s at {} ms steps, rtol {DEFAULT_TOLERANCE:e}, {REPEATS} interleaved repetitions", STEP * 1e3);
    let mut walls = vec![Vec::new(); LINEAR_PRESETS.len() + 2];
    let mut accepted = vec![0; LINEAR_PRESETS.len()];
    for _ in 0..REPEATS {
        for (k, preset) in LINEAR_PRESETS.iter().enumerate() {
            let (wall, acc) = run_joint(preset);
            walls[k].push(wall);
            accepted[k] = acc;
        }
        walls[LINEAR_PRESETS.len()].push(run_fmu());
        walls[LINEAR_PRESETS.len() + 1].push(run_rotary());
    }
    let rotary = median_range(walls.pop().expect("the rotary's")).0;
    let mut worst: f64 = f64::INFINITY;
    for (k, w) in walls.into_iter().enumerate() {
        let label = LINEAR_PRESETS.get(k).map_or("FMU C ABI, cea_linear_with_passive".to_string(), |p| format!("Joint, {p}"));
        let (med, lo, hi) = median_range(w);
        let factor = DURATION / med;
        worst = worst.min(DURATION / hi);
        let steps = accepted.get(k).map_or(String::new(), |a| format!(", {a} accepted integrator steps"));
        println!("{label:<40} {:>8.1} ms [{:.1}, {:.1}]  {factor:>7.0}x real time (median), {:.2}x the rotary's time{steps}", med * 1e3, lo * 1e3, hi * 1e3, med / rotary);
    }
    println!("{:<40} {:>8.1} ms (median)  {:>7.0}x real time", "rotary joint, maestro_water (yardstick)", rotary * 1e3, DURATION / rotary);
    println!("slowest repetition: {worst:.0}x real time (target >= 1000x)");
}
