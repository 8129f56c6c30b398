//! The two couplings of the FMU, through the exported C functions.
//!
//! Torque coupling (coupling = 0, default): the FMU integrates the joint's mechanics.
//! Motion coupling (coupling = 1): the angle and speed come in as theta_in/omega_in, the
//! chambers and the valve evolve, and tau_hyd goes out. A torque-coupled trajectory fed
//! back as theta_in/omega_in must reproduce that run's pressures and tau_hyd.

mod fmi_support;

use fmi_support::*;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::state_machine::Phase;
use waterjoint::fmi::types::*;
use waterjoint::joints::rotary_model::{COUPLING_VR, RotaryCoupling};

const H: f64 = 1e-3;
const STEPS: usize = 2000;

fn set_int(f: &mut Fmu, vr: u32, value: i32) -> Status {
    fmi2SetInteger(f.c, &vr, 1, &value)
}

fn get_int(f: &mut Fmu, vr: u32) -> (Status, i32) {
    let mut v = -7;
    let s = fmi2GetInteger(f.c, &vr, 1, &mut v);
    (s, v)
}

/// Valve command: a slow sine with steps, so the joint accelerates, reverses and brakes.
fn command(k: usize) -> f64 {
    let t = k as f64 * H;
    0.5 * (2.0 * std::f64::consts::PI * 1.3 * t).sin() + if (k / 300) % 2 == 1 { 0.3 } else { -0.1 }
}

struct Trace {
    theta: Vec<f64>,
    omega: Vec<f64>,
    p_a: Vec<f64>,
    p_b: Vec<f64>,
    tau_hyd: Vec<f64>,
}

fn record(f: &mut Fmu, trace: &mut Trace) {
    trace.theta.push(f.get("theta"));
    trace.omega.push(f.get("omega"));
    trace.p_a.push(f.get("p_A"));
    trace.p_b.push(f.get("p_B"));
    trace.tau_hyd.push(f.get("tau_hyd"));
}

fn empty() -> Trace {
    Trace { theta: vec![], omega: vec![], p_a: vec![], p_b: vec![], tau_hyd: vec![] }
}

/// Runs STEPS steps of 1 ms from theta_0 = 0.2 at tolerance 1e-9, setting the
/// inputs of step k with `inputs(k)` before it, and records every communication point.
fn run(name: &str, motion: bool, inputs: impl Fn(usize) -> Vec<(u32, f64)>) -> Trace {
    let mut f = Fmu::new(name);
    assert_eq!(f.setup(Some(1e-9), 0.0), Status::Ok);
    if motion {
        assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok);
    }
    assert_eq!(f.set("theta_0", 0.2), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok, "{:?}", f.logs());
    let mut tr = empty();
    for k in 0..STEPS {
        record(&mut f, &mut tr);
        assert_eq!(f.set_real(&inputs(k)), Status::Ok);
        assert_eq!(f.step(k as f64 * H, H), Status::Ok, "{:?}", f.logs());
    }
    record(&mut f, &mut tr);
    tr
}

/// The reference: torque coupling, Maestro defaults with gravity.
fn torque_run() -> Trace {
    run("torque", false, |k| vec![(vr("u"), command(k))])
}

/// The same command in motion coupling, the reference's motion imposed. `mean_speed`:
/// omega_in = (theta_{k+1} - theta_k)/h (the step's displacement, as an arm model that
/// integrates its mechanics would hand over); otherwise the sampled omega_k.
fn motion_run(reference: &Trace, mean_speed: bool) -> Trace {
    run("motion", true, |k| {
        let omega = if mean_speed { (reference.theta[k + 1] - reference.theta[k]) / H } else { reference.omega[k] };
        vec![(vr("theta_in"), reference.theta[k]), (vr("omega_in"), omega), (vr("u"), command(k))]
    })
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn span(a: &[f64]) -> f64 {
    a.iter().cloned().fold(f64::MIN, f64::max) - a.iter().cloned().fold(f64::MAX, f64::min)
}

#[test]
fn motion_coupling_reproduces_the_torque_coupled_pressures_and_torque() {
    let reference = torque_run();
    // The reference moves enough to matter: over a radian, pressures over 50 bar apart.
    assert!(span(&reference.theta) > 0.5, "theta span {}", span(&reference.theta));
    assert!(span(&reference.tau_hyd) > 300.0, "tau_hyd span {}", span(&reference.tau_hyd));

    let exact = motion_run(&reference, true);
    let (dpa, dpb, dtau) = (
        max_abs_diff(&exact.p_a, &reference.p_a),
        max_abs_diff(&exact.p_b, &reference.p_b),
        max_abs_diff(&exact.tau_hyd, &reference.tau_hyd),
    );
    let dtheta = max_abs_diff(&exact.theta, &reference.theta);
    println!("motion coupling, omega_in = step displacement / h: max |dp_A| = {dpa:.3e} Pa, |dp_B| = {dpb:.3e} Pa, |dtau_hyd| = {dtau:.3e} N.m, |dtheta| = {dtheta:.3e} rad");
    // The imposed angle is the reference's at every communication point.
    assert!(dtheta < 1e-12, "theta differs by {dtheta}");
    // Within a step the volume follows a straight line instead of the true curve, so the
    // runs are not identical; measured 0.03 bar and 0.24 N.m of a swing of hundreds. Bounds:
    // 0.1 bar (the spec's default-tolerance bound, 1e4 Pa) and 1 N.m.
    assert!(dpa < 1e4 && dpb < 1e4, "pressures differ by {dpa} / {dpb} Pa");
    assert!(dtau < 1.0, "tau_hyd differs by {dtau} N.m");

    // Handing over the sampled speed omega_k instead displaces the vane by the wrong amount
    // in each step (a half-step lag): still close, but looser.
    let sampled = motion_run(&reference, false);
    let dtau_s = max_abs_diff(&sampled.tau_hyd, &reference.tau_hyd);
    println!("motion coupling, omega_in = omega_k: max |dtau_hyd| = {dtau_s:.3e} N.m");
    assert!(dtau_s < 0.05 * span(&reference.tau_hyd), "tau_hyd differs by {dtau_s} N.m with sampled omega");
}

#[test]
fn motion_coupling_ignores_tau_ext_and_moves_as_imposed() {
    let mut f = Fmu::new("imposed");
    assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok);
    f.initialize();
    assert_eq!(get_int(&mut f, COUPLING_VR), (Status::Ok, RotaryCoupling::Motion as i32));
    let mut t = 0.0;
    let mut runs = vec![];
    for tau_ext in [0.0, 5000.0] {
        let mut g = Fmu::new("imposed2");
        assert_eq!(set_int(&mut g, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok);
        g.initialize();
        assert_eq!(g.set_real(&[(vr("theta_in"), 0.3), (vr("omega_in"), 0.5), (vr("u"), 0.2), (vr("tau_ext"), tau_ext)]), Status::Ok);
        assert_eq!(g.step(0.0, 0.01), Status::Ok);
        runs.push(g.outputs());
    }
    assert_eq!(runs[0], runs[1], "tau_ext must not matter in motion coupling");
    // theta at the end of the step is theta_in + h omega_in; omega is omega_in.
    assert_eq!(f.set_real(&[(vr("theta_in"), 0.3), (vr("omega_in"), 0.5)]), Status::Ok);
    // Setting the inputs does not change the outputs until the step (no direct feedthrough).
    assert_eq!(f.get("theta"), 0.0);
    assert_eq!(f.step(t, 0.01), Status::Ok);
    t += 0.01;
    assert!((f.get("theta") - 0.305).abs() < 1e-12);
    assert_eq!(f.get("omega"), 0.5);
    let _ = t;
}

#[test]
fn coupling_defaults_to_torque_and_is_reset() {
    let mut f = Fmu::new("default");
    assert_eq!(get_int(&mut f, COUPLING_VR), (Status::Error, -7), "GetInteger is not allowed before initialisation mode");
    let mut f = Fmu::new("default");
    assert_eq!(f.setup(None, 0.0), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(get_int(&mut f, COUPLING_VR), (Status::Ok, RotaryCoupling::Torque as i32));
    assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok, "settable in initialisation mode");
    assert_eq!(get_int(&mut f, COUPLING_VR), (Status::Ok, RotaryCoupling::Motion as i32));
    assert_eq!(fmi2Reset(f.c), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(get_int(&mut f, COUPLING_VR), (Status::Ok, RotaryCoupling::Torque as i32), "reset restores the start value");
    // theta_in/omega_in do nothing in torque coupling.
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.set_real(&[(vr("theta_in"), 1.0), (vr("omega_in"), 3.0)]), Status::Ok);
    assert_eq!(f.step(0.0, 0.01), Status::Ok);
    assert!(f.get("theta").abs() < 1e-3);
}

#[test]
fn coupling_misuse() {
    // Out of range: fmi2Error, the value is not taken.
    let mut f = Fmu::new("range");
    assert_eq!(set_int(&mut f, COUPLING_VR, 2), Status::Error);
    assert!(f.find_log(&["coupling = 2", "out of range"]).is_some(), "{:?}", f.logs());
    assert_eq!(f.phase(), Some(Phase::Error));

    // A fixed parameter: not after initialisation.
    let mut f = Fmu::new("fixed");
    f.initialize();
    assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Error);
    assert!(f.find_log(&["coupling", "fixed parameter"]).is_some(), "{:?}", f.logs());

    // Unknown Integer reference, and a Real one asked as Integer.
    let mut f = Fmu::new("unknown");
    f.initialize();
    assert_eq!(get_int(&mut f, 77).0, Status::Error);
    assert!(f.find_log(&["unknown Integer value reference 77"]).is_some(), "{:?}", f.logs());
    let mut f = Fmu::new("wrong type");
    f.initialize();
    assert_eq!(get_int(&mut f, 10).0, Status::Error);
    assert!(f.find_log(&["value reference 10 is not an Integer variable", "Real 'theta'"]).is_some(), "{:?}", f.logs());

    // An imposed angle that would empty a chamber: fmi2Error, naming theta_in.
    let mut f = Fmu::new("stroke");
    assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok);
    f.initialize();
    assert_eq!(f.set("theta_in", 4.0), Status::Ok);
    assert_eq!(f.step(0.0, H), Status::Error);
    assert!(f.find_log(&["theta_in = 4", "chamber volume"]).is_some(), "{:?}", f.logs());

    // A non-finite motion input is refused like any input.
    let mut f = Fmu::new("nan");
    f.initialize();
    assert_eq!(f.set("omega_in", f64::NAN), Status::Error);
}

#[test]
fn motion_coupled_state_round_trips() {
    let mut f = Fmu::new("state");
    assert_eq!(set_int(&mut f, COUPLING_VR, RotaryCoupling::Motion as i32), Status::Ok);
    f.initialize();
    let step = |f: &mut Fmu, k: usize| {
        let t = k as f64 * H;
        assert_eq!(f.set_real(&[(vr("theta_in"), 0.4 * (3.0 * t).sin()), (vr("omega_in"), 1.2 * (3.0 * t).cos()), (vr("u"), command(k))]), Status::Ok);
        assert_eq!(f.step(t, H), Status::Ok);
        bits(&f.outputs())
    };
    for k in 0..100 {
        step(&mut f, k);
    }
    let state = f.get_state();
    let bytes = f.serialize(state);
    let ahead: Vec<_> = (100..200).map(|k| step(&mut f, k)).collect();
    let mut g = Fmu::new("restored");
    let (status, restored) = g.deserialize(&bytes);
    assert_eq!(status, Status::Ok, "{:?}", g.logs());
    assert_eq!(fmi2SetFMUstate(g.c, restored), Status::Ok);
    assert_eq!(get_int(&mut g, COUPLING_VR), (Status::Ok, RotaryCoupling::Motion as i32));
    let again: Vec<_> = (100..200).map(|k| step(&mut g, k)).collect();
    assert_eq!(ahead, again);
    g.free_state(restored);
    f.free_state(state);
}
