//! FMU states, reset and integrator faults, through the exported C functions:
//! restore-then-step is bit-identical to the uninterrupted run (in this process and
//! in another one), reset equals a fresh instance, and a failing integration
//! returns fmi2Discard with the state at the last good point.

mod fmi_support;

use fmi_support::*;
use std::path::PathBuf;
use waterjoint::fmi::exports::*;
use waterjoint::fmi::saved_state::Snapshot;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::fmi::state_machine::Phase;
use waterjoint::joints::rotary_model::RunningJoint;
use waterjoint::fmi::types::*;

const H: f64 = 1e-3;

/// The command of the test scenarios at step k: a sine with a few jumps.
fn command(k: usize) -> f64 {
    let t = k as f64 * H;
    0.6 * (2.0 * std::f64::consts::PI * 3.0 * t).sin() + if k % 97 < 20 { 0.25 } else { 0.0 }
}

/// A configured, initialised instance (non-default parameters, tolerance and start time).
fn configured(name: &str) -> Fmu {
    let mut f = Fmu::new(name);
    assert_eq!(f.set("valve.f_n", 60.0), Status::Ok);
    assert_eq!(f.set("theta_0", 0.3), Status::Ok);
    assert_eq!(f.set("load.M_x", 180.0), Status::Ok);
    assert_eq!(f.setup(Some(1e-7), 0.5), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.set("tau_ext", 5.0), Status::Ok);
    assert_eq!(f.exit(), Status::Ok, "{:?}", f.logs());
    f
}

/// Steps `from..to` (step numbers, time 0.5 + k H), setting the command first;
/// returns the bits of all outputs after each step.
fn run(f: &mut Fmu, from: usize, to: usize) -> Vec<Vec<u64>> {
    let mut trace = Vec::new();
    for k in from..to {
        assert_eq!(f.set("u", command(k)), Status::Ok);
        let t = 0.5 + k as f64 * H;
        let (_, now) = f.last_successful_time();
        assert_eq!(f.step(now, H), Status::Ok, "step {k} at t = {t}: {:?}", f.logs());
        trace.push(bits(&f.outputs()));
    }
    trace
}

#[test]
fn restore_then_step_is_bit_identical() {
    let mut f = configured("a");
    run(&mut f, 0, 150);
    let state = f.get_state();
    let uninterrupted = run(&mut f, 150, 400);

    // Same instance, restored.
    assert_eq!(fmi2SetFMUstate(f.c, state), Status::Ok);
    assert_eq!(run(&mut f, 150, 400), uninterrupted, "restore in the same instance");

    // Serialized, freed, deserialized into another instance.
    let bytes = f.serialize(state);
    f.free_state(state);
    let mut g = Fmu::new("b");
    let (status, restored) = g.deserialize(&bytes);
    assert_eq!(status, Status::Ok, "{:?}", g.logs());
    assert_eq!(fmi2SetFMUstate(g.c, restored), Status::Ok);
    g.free_state(restored);
    assert_eq!(g.phase(), Some(Phase::StepComplete));
    assert_eq!(run(&mut g, 150, 400), uninterrupted, "restore in another instance");

    // A state serializes to the same bytes after a round trip.
    let again = g.get_state();
    let mut h = Fmu::new("c");
    let (_, s2) = h.deserialize(&g.serialize(again));
    assert_eq!(h.serialize(s2), g.serialize(again));
    g.free_state(again);
    h.free_state(s2);
}

#[test]
fn get_fmu_state_reuses_an_existing_state() {
    let mut f = configured("a");
    run(&mut f, 0, 10);
    let mut state = f.get_state();
    let before = f.serialize(state);
    run(&mut f, 10, 20);
    let same = state;
    assert_eq!(fmi2GetFMUstate(f.c, &mut state), Status::Ok);
    assert_eq!(state, same, "the existing state is overwritten in place");
    assert_ne!(f.serialize(state), before);
    // Deserializing into an existing state reuses it too (fmpy passes one for re-use).
    assert_eq!(fmi2DeSerializeFMUstate(f.c, before.as_ptr() as *const _, before.len(), &mut state), Status::Ok);
    assert_eq!(state, same);
    assert_eq!(f.serialize(state), before);
    f.free_state(state);
}

/// The serialized state of an instance at step 150, written by this process, restored
/// by a child process (this test binary again), which steps on and writes its outputs.
#[test]
fn state_serialized_in_one_process_restores_in_another() {
    let dir = std::env::temp_dir().join(format!("waterjoint-state-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (state_file, trace_file) = (dir.join("state.bin"), dir.join("trace.txt"));

    let mut f = configured("parent");
    run(&mut f, 0, 150);
    let state = f.get_state();
    std::fs::write(&state_file, f.serialize(state)).unwrap();
    f.free_state(state);
    let uninterrupted = run(&mut f, 150, 400);

    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_process_restores_state", "--nocapture", "--test-threads=1"])
        .env("WJ_STATE_IN", &state_file)
        .env("WJ_TRACE_OUT", &trace_file)
        .status()
        .expect("spawn the test binary");
    assert!(status.success(), "child process failed: {status}");
    let text = std::fs::read_to_string(&trace_file).expect("child wrote its trace");
    let child: Vec<Vec<u64>> = text.lines().map(|l| l.split(',').map(|w| w.parse().unwrap()).collect()).collect();
    assert_eq!(child.len(), uninterrupted.len());
    assert_eq!(child, uninterrupted, "the child process continues bit-identically");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The child half of the test above; does nothing unless started by it.
#[test]
fn child_process_restores_state() {
    let (Some(input), Some(output)) = (std::env::var_os("WJ_STATE_IN"), std::env::var_os("WJ_TRACE_OUT")) else {
        return;
    };
    let bytes = std::fs::read(PathBuf::from(input)).unwrap();
    let mut g = Fmu::new("child");
    let (status, state) = g.deserialize(&bytes);
    assert_eq!(status, Status::Ok, "{:?}", g.logs());
    assert_eq!(fmi2SetFMUstate(g.c, state), Status::Ok);
    g.free_state(state);
    let trace = run(&mut g, 150, 400);
    let text: Vec<String> = trace.iter().map(|row| row.iter().map(u64::to_string).collect::<Vec<_>>().join(",")).collect();
    std::fs::write(PathBuf::from(output), text.join("\n")).unwrap();
}

#[test]
fn reset_then_step_equals_a_fresh_instance() {
    let scenario = |f: &mut Fmu| {
        assert_eq!(f.set("valve.f_n", 60.0), Status::Ok);
        assert_eq!(f.set("theta_0", 0.3), Status::Ok);
        assert_eq!(f.setup(Some(1e-7), 0.5), Status::Ok);
        assert_eq!(f.enter(), Status::Ok);
        assert_eq!(f.exit(), Status::Ok);
        run(f, 0, 200)
    };
    let mut fresh = Fmu::new("fresh");
    let fresh_state = fresh.get_state();
    let fresh_bytes = fresh.serialize(fresh_state);
    fresh.free_state(fresh_state);
    let reference = scenario(&mut fresh);

    let mut f = Fmu::new("reused");
    // A first, different run that changes everything reset must restore.
    assert_eq!(f.set("load.J", 3.0), Status::Ok);
    assert_eq!(fmi2SetBoolean(f.c, &0, 1, &FMI2_TRUE), Status::Ok);
    assert_eq!(f.setup(Some(1e-4), 7.0), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.set("u", 0.9), Status::Ok);
    assert_eq!(f.step(7.0, 0.05), Status::Ok);
    assert_eq!(f.step(7.0, -1.0), Status::Error, "and end it in Error");
    assert_eq!(fmi2Reset(f.c), Status::Ok);
    assert_eq!(f.phase(), Some(Phase::Instantiated));
    let reset_state = f.get_state();
    assert_eq!(f.serialize(reset_state), fresh_bytes, "a reset instance is byte-for-byte a fresh one");
    f.free_state(reset_state);
    assert_eq!(scenario(&mut f), reference, "reset then step equals a fresh instance bit-for-bit");
    // And once more, from StepComplete.
    assert_eq!(fmi2Reset(f.c), Status::Ok);
    assert_eq!(scenario(&mut f), reference);
}

/// An absurd but admissible load makes the integrator's step size underflow part-way
/// through a step: fmi2Discard, the state at the last accepted point, reported by
/// fmi2LastSuccessfulTime, finite outputs; the master can restore and go on.
#[test]
fn integrator_failure_discards_at_the_last_good_point() {
    // long enough for tau_ext at the end of its range to drive the vane through its stop
    const SLAM: f64 = 0.2;
    let mut f = Fmu::new("discard");
    f.initialize();
    let mut t = 0.0;
    for k in 0..10 {
        assert_eq!(f.set("u", 0.3), Status::Ok);
        assert_eq!(f.step(t, H), Status::Ok);
        t = (k + 1) as f64 * H;
    }
    let saved = f.get_state();
    let before = f.outputs();
    assert_eq!(f.set("tau_ext", 1e6), Status::Ok);
    assert_eq!(f.step(t, SLAM), Status::Discard, "{:?}", f.logs());
    assert_eq!(f.phase(), Some(Phase::StepFailed));
    let (status, lst) = f.last_successful_time();
    assert_eq!(status, Status::Ok);
    assert!(lst > t && lst < t + SLAM, "the integrator got part of the way: {t} < {lst} < {}", t + SLAM);
    let msg = f.find_log(&["fmi2DoStep", "cannot reach", "last good point"]).expect("a discard message");
    assert_eq!(msg.status, Status::Discard as i32);
    assert_eq!(msg.category, "logStatusDiscard");
    let outputs = f.outputs();
    assert!(outputs.iter().all(|v| v.is_finite()), "{outputs:?}");
    assert_ne!(bits(&outputs), bits(&before));
    // The state is the integrator's at lst.
    let now = f.get_state();
    let snap = Snapshot::<RotaryModel>::from_bytes(&f.serialize(now)).unwrap();
    f.free_state(now);
    let Some(RunningJoint::Flow(joint)) = snap.state.joint.as_ref() else { panic!("a flow-valve joint") };
    assert_eq!(joint.state.t, lst);
    assert_eq!(f.get("theta"), joint.state.y[4]);
    // fmi2DoStep is not allowed in StepFailed; restoring the saved state recovers.
    assert_eq!(f.step(lst, H), Status::Error);
    assert_eq!(fmi2SetFMUstate(f.c, saved), Status::Ok);
    f.free_state(saved);
    assert_eq!(f.phase(), Some(Phase::StepComplete));
    assert_eq!(f.get("tau_ext"), 0.0);
    assert_eq!(f.step(t, H), Status::Ok);
}

/// A tolerance of 1e-300 is admissible ((0, 1)) but unreachable: the first step discards at
/// the start time with the initial state untouched.
#[test]
fn unreachable_tolerance_discards_at_the_start() {
    let mut f = Fmu::new("tiny-tolerance");
    assert_eq!(f.set("u", 0.5), Status::Ok);
    assert_eq!(f.setup(Some(1e-300), 0.25), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    assert_eq!(f.exit(), Status::Ok);
    let initial = f.outputs();
    assert_eq!(f.step(0.25, H), Status::Discard);
    assert_eq!(f.last_successful_time(), (Status::Ok, 0.25));
    assert_eq!(bits(&f.outputs()), bits(&initial));
    assert_eq!(fmi2Terminate(f.c), Status::Ok);
}

/// Restoring to before a noSetFMUStatePriorToCurrentPoint promise is honoured with a
/// warning: the master broke its promise, but the FMU can still do it.
#[test]
fn restore_before_the_promised_point_warns() {
    let mut f = Fmu::new("promise");
    f.initialize();
    let early = f.get_state();
    assert_eq!(fmi2DoStep(f.c, 0.0, H, FMI2_FALSE), Status::Ok);
    assert_eq!(fmi2SetFMUstate(f.c, early), Status::Ok, "no promise made yet");
    assert_eq!(fmi2DoStep(f.c, 0.0, H, FMI2_TRUE), Status::Ok);
    assert_eq!(fmi2DoStep(f.c, H, H, FMI2_TRUE), Status::Ok);
    assert_eq!(fmi2SetFMUstate(f.c, early), Status::Warning);
    assert!(f.find_log(&["noSetFMUStatePriorToCurrentPoint"]).is_some());
    f.free_state(early);
}
