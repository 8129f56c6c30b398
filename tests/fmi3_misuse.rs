//! The FMI 3.0 misuse table: every row is one call made in one state of the FMI 3.0 state
//! machine (Co-Simulation with and without Event Mode, Model Exchange), with the status it
//! must return and the message it must log; a refused call leaves the instance in Error.
//! The calls go through the exported `fmi3*` functions, as an importer makes them, on
//! both joints. `cargo test --release --test fmi3_misuse -- --nocapture` prints the table.

mod fmi3_support;

use fmi3_support::*;
use std::ffi::c_void;
use std::ptr::{null, null_mut};
use waterjoint::fmi::exports::fmi2DoStep;
use waterjoint::fmi::exports3::*;
use waterjoint::fmi::saved_state::Snapshot;
use waterjoint::fmi::state_machine::{Phase, Standard};
use waterjoint::fmi::types::Status;
use waterjoint::fmi::variables3::INDICATOR_VR_BASE;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;

/// Where a row starts.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Start {
    CsInstantiated,
    CsInit,
    /// Initialised and stepped once, 1 ms.
    CsStep,
    /// eventModeUsed, initialised: Event Mode.
    CsEvent,
    CsTerminated,
    /// An fmi3Error (h < 0) in Step Mode.
    CsError,
    MeInstantiated,
    MeEvent,
    MeContinuous,
}

fn reach(from: Start, joint: Joint) -> Fmu3 {
    use Start::*;
    let mut f = match from {
        MeInstantiated | MeEvent | MeContinuous => Fmu3::model_exchange(joint),
        CsEvent => Fmu3::co_simulation(joint, true, true),
        _ => Fmu3::co_simulation(joint, false, false),
    };
    match from {
        CsInstantiated | MeInstantiated => {}
        CsInit => assert_eq!(fmi3EnterInitializationMode(f.c, false, 0.0, 0.0, false, 0.0), Status::Ok),
        _ => f.initialise(),
    }
    match from {
        CsStep | CsTerminated | CsError => assert_eq!(f.step(0.0, 1e-3).0, Status::Ok),
        MeContinuous => {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
            assert_eq!(fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t), Status::Ok);
            assert_eq!(fmi3EnterContinuousTimeMode(f.c), Status::Ok);
        }
        _ => {}
    }
    match from {
        CsTerminated => assert_eq!(fmi3Terminate(f.c), Status::Ok),
        CsError => assert_eq!(f.step(1e-3, -1.0).0, Status::Error),
        _ => {}
    }
    f
}

struct Row {
    from: Start,
    call: &'static str,
    what: &'static str,
    expect: Status,
    says: &'static [&'static str],
    run: fn(&mut Fmu3) -> Status,
}

fn row(from: Start, call: &'static str, what: &'static str, expect: Status, says: &'static [&'static str], run: fn(&mut Fmu3) -> Status) -> Row {
    Row { from, call, what, expect, says, run }
}

fn n_states(f: &Fmu3) -> usize {
    let mut n = 0;
    assert_eq!(fmi3GetNumberOfContinuousStates(f.c, &mut n), Status::Ok);
    n
}

/// A serialized state of `f`.
fn state_bytes(f: &mut Fmu3) -> Vec<u8> {
    let mut state = null_mut();
    assert_eq!(fmi3GetFMUState(f.c, &mut state), Status::Ok);
    let mut size = 0;
    assert_eq!(fmi3SerializedFMUStateSize(f.c, state, &mut size), Status::Ok);
    let mut bytes = vec![0u8; size];
    assert_eq!(fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size), Status::Ok);
    assert_eq!(fmi3FreeFMUState(f.c, &mut state), Status::Ok);
    bytes
}

fn table() -> Vec<Row> {
    use Start::*;
    use Status::{Error, Ok as OK};
    vec![
        // ---- the state machine --------------------------------------------------------------
        row(CsInstantiated, "fmi3DoStep", "before initialisation", Error, &["illegal call sequence", "Instantiated"], |f| f.step(0.0, 1e-3).0),
        row(CsInit, "fmi3DoStep", "in Initialization Mode", Error, &["illegal call sequence", "InitializationMode"], |f| f.step(0.0, 1e-3).0),
        row(CsTerminated, "fmi3DoStep", "after fmi3Terminate", Error, &["illegal call sequence", "Terminated"], |f| f.step(1e-3, 1e-3).0),
        row(CsError, "fmi3DoStep", "in Error", Error, &["illegal call sequence", "Error"], |f| f.step(1e-3, 1e-3).0),
        row(CsError, "fmi3Reset", "in Error", OK, &[], |f| {
            let status = fmi3Reset(f.c);
            assert_eq!(f.phase(), Phase::Instantiated);
            status
        }),
        row(CsInstantiated, "fmi3EnterInitializationMode", "tolerance 2", Error, &["tolerance 2 must be in (0, 1)"], |f| fmi3EnterInitializationMode(f.c, true, 2.0, 0.0, false, 0.0)),
        row(CsInstantiated, "fmi3EnterInitializationMode", "stop before start", Error, &["stopTime"], |f| fmi3EnterInitializationMode(f.c, false, 0.0, 1.0, true, 0.5)),
        row(CsInstantiated, "fmi3ExitConfigurationMode", "never in Configuration Mode", Error, &["illegal call sequence"], |f| fmi3ExitConfigurationMode(f.c)),
        row(CsStep, "fmi3EnterConfigurationMode", "no structural parameters", Error, &["no structural parameters"], |f| fmi3EnterConfigurationMode(f.c)),
        row(CsStep, "fmi3UpdateDiscreteStates", "in Step Mode", Error, &["illegal call sequence", "StepComplete"], |f| {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (false, false, false, false, false, 0.0);
            fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t)
        }),
        row(CsStep, "fmi3EnterEventMode", "without eventModeUsed", Error, &["eventModeUsed = false"], |f| fmi3EnterEventMode(f.c)),
        row(CsStep, "fmi3EnterStepMode", "already in Step Mode", Error, &["illegal call sequence"], |f| fmi3EnterStepMode(f.c)),
        row(CsStep, "fmi2DoStep", "an FMI 2.0 call on an FMI 3.0 instance", Error, &["an instance of FMI 3.0 takes no FMI 2.0 calls"], |f| fmi2DoStep(f.c, 1e-3, 1e-3, 0)),
        row(CsEvent, "fmi3DoStep", "in Event Mode (eventModeUsed)", Error, &["illegal call sequence", "EventMode"], |f| f.step(0.0, 1e-3).0),
        row(CsEvent, "fmi3EnterContinuousTimeMode", "a Co-Simulation instance", Error, &["illegal call sequence"], |f| fmi3EnterContinuousTimeMode(f.c)),
        row(CsEvent, "fmi3EnterStepMode", "after fmi3UpdateDiscreteStates", OK, &[], |f| {
            let (mut a, mut b, mut c, mut d, mut e, mut t) = (true, true, true, true, true, 1.0);
            assert_eq!(fmi3UpdateDiscreteStates(f.c, &mut a, &mut b, &mut c, &mut d, &mut e, &mut t), Status::Ok);
            assert!(!(a || b || c || d || e), "nothing to update in Co-Simulation");
            fmi3EnterStepMode(f.c)
        }),
        row(CsStep, "fmi3SetContinuousStates", "a Co-Simulation instance", Error, &["illegal call sequence"], |f| fmi3SetContinuousStates(f.c, [0.0].as_ptr(), 1)),
        row(MeEvent, "fmi3DoStep", "a Model Exchange instance", Error, &["illegal call sequence", "EventMode"], |f| f.step(0.0, 1e-3).0),
        row(MeEvent, "fmi3SetContinuousStates", "in Event Mode", Error, &["illegal call sequence"], |f| {
            let x = vec![0.0; n_states(f)];
            fmi3SetContinuousStates(f.c, x.as_ptr(), x.len())
        }),
        row(MeEvent, "fmi3EnterStepMode", "a Model Exchange instance", Error, &["illegal call sequence"], |f| fmi3EnterStepMode(f.c)),
        // ---- arguments ------------------------------------------------------------------------
        row(CsStep, "fmi3DoStep", "h < 0", Error, &["communicationStepSize -1 must be finite and > 0"], |f| f.step(1e-3, -1.0).0),
        row(CsStep, "fmi3DoStep", "a current time not the FMU's", Error, &["differs from the FMU's time"], |f| f.step(0.5, 1e-3).0),
        row(CsStep, "fmi3DoStep", "NULL outputs", Error, &["is NULL"], |f| fmi3DoStep(f.c, 1e-3, 1e-3, false, null_mut(), null_mut(), null_mut(), null_mut())),
        row(CsStep, "fmi3GetFloat64", "nValues differs from nValueReferences", Error, &["nValues = 2 differs from nValueReferences = 1"], |f| {
            let mut out = [0.0; 2];
            fmi3GetFloat64(f.c, [vr(f.joint, "p_A")].as_ptr(), 1, out.as_mut_ptr(), 2)
        }),
        row(CsStep, "fmi3GetFloat64", "NULL values", Error, &["is NULL"], |f| fmi3GetFloat64(f.c, [vr(f.joint, "p_A")].as_ptr(), 1, null_mut(), 1)),
        row(CsStep, "fmi3GetFloat64", "the Enumeration coupling", Error, &["is not a Float64 variable (it is Enumeration 'coupling'): wrong type"], |f| {
            let mut out = 0.0;
            fmi3GetFloat64(f.c, &vr(f.joint, "coupling"), 1, &mut out, 1)
        }),
        row(CsStep, "fmi3GetFloat64", "an unknown value reference", Error, &["unknown value reference 999"], |f| {
            let mut out = 0.0;
            fmi3GetFloat64(f.c, &999, 1, &mut out, 1)
        }),
        row(CsStep, "fmi3GetFloat64", "time and an event indicator", OK, &[], |f| {
            let mut out = [f64::NAN; 2];
            let status = fmi3GetFloat64(f.c, [1300, INDICATOR_VR_BASE].as_ptr(), 2, out.as_mut_ptr(), 2);
            assert_eq!(out[0], 1e-3, "time after one step");
            assert!(out[1] > 0.0, "a chamber above its floor");
            status
        }),
        row(CsStep, "fmi3SetFloat64", "an output", Error, &["is an output and cannot be set"], |f| fmi3SetFloat64(f.c, &vr(f.joint, "p_A"), 1, &1e5, 1)),
        row(CsStep, "fmi3SetFloat64", "an input out of range", Error, &["u = 20 is out of range"], |f| fmi3SetFloat64(f.c, &vr(f.joint, "u"), 1, &20.0, 1)),
        row(CsStep, "fmi3SetFloat64", "time", Error, &["is not a settable Float64 variable (it is Float64 'time')"], |f| fmi3SetFloat64(f.c, &1300, 1, &1.0, 1)),
        row(CsStep, "fmi3GetInt64", "the Enumeration coupling", OK, &[], |f| {
            let mut out = -1i64;
            let status = fmi3GetInt64(f.c, &vr(f.joint, "coupling"), 1, &mut out, 1);
            assert_eq!(out, 0, "torque/force coupling");
            status
        }),
        row(CsStep, "fmi3SetInt64", "a fixed Enumeration after initialisation", Error, &["coupling is a fixed parameter"], |f| fmi3SetInt64(f.c, &vr(f.joint, "coupling"), 1, &1, 1)),
        row(CsInstantiated, "fmi3SetInt64", "an Enumeration outside its items", Error, &["coupling", "[0, 1]"], |f| fmi3SetInt64(f.c, &vr(f.joint, "coupling"), 1, &5, 1)),
        row(CsInstantiated, "fmi3SetInt64", "beyond Int32", Error, &["is not an item of its enumeration"], |f| fmi3SetInt64(f.c, &vr(f.joint, "coupling"), 1, &(1 << 40), 1)),
        row(CsStep, "fmi3GetInt32", "the Enumeration coupling", Error, &["is not a Int32 variable (it is Enumeration 'coupling')"], |f| {
            let mut out = 0;
            fmi3GetInt32(f.c, &vr(f.joint, "coupling"), 1, &mut out, 1)
        }),
        row(CsStep, "fmi3GetBoolean", "explicit_start_pressures", OK, &[], |f| {
            let mut out = 7u8;
            let status = fmi3GetBoolean(f.c, &vr(f.joint, "explicit_start_pressures"), 1, &mut out, 1);
            assert_eq!(out, 0);
            status
        }),
        row(CsInstantiated, "fmi3SetBoolean", "a byte other than 0 or 1 is true", OK, &[], |f| {
            let r = vr(f.joint, "explicit_start_pressures");
            let status = fmi3SetBoolean(f.c, &r, 1, &2, 1);
            let mut out = 0u8;
            assert_eq!(fmi3GetBoolean(f.c, &r, 1, &mut out, 1), Status::Ok);
            assert_eq!(out, 1);
            status
        }),
        row(CsStep, "fmi3GetFloat32", "a type without variables", Error, &["the model has no Float32 variables"], |f| {
            let mut out = 0.0f32;
            fmi3GetFloat32(f.c, &vr(f.joint, "p_A"), 1, &mut out, 1)
        }),
        row(CsStep, "fmi3GetString", "no value references", OK, &[], |f| fmi3GetString(f.c, null(), 0, null_mut(), 0)),
        row(CsStep, "fmi3GetClock", "no clocks", Error, &["the FMUs have no clocks"], |f| fmi3GetClock(f.c, null(), 0, null_mut())),
        row(CsStep, "fmi3GetOutputDerivatives", "order 0", Error, &["maxOutputDerivativeOrder is 0"], |f| fmi3GetOutputDerivatives(f.c, null(), 0, null(), null_mut(), 0)),
        row(CsStep, "fmi3GetDirectionalDerivative", "nSeed not nKnowns", Error, &["nSeed = 2 and nSensitivity = 1; expected 1 and 1"], |f| {
            let mut out = 0.0;
            fmi3GetDirectionalDerivative(f.c, &1100, 1, &1000, 1, [1.0, 1.0].as_ptr(), 2, &mut out, 1)
        }),
        row(CsStep, "fmi3GetAdjointDerivative", "NULL arrays", Error, &["is NULL"], |f| fmi3GetAdjointDerivative(f.c, null(), 1, null(), 1, null(), 1, null_mut(), 1)),
        row(CsStep, "fmi3GetAdjointDerivative", "a parameter as the known", Error, &["neither a continuous state nor an input"], |f| {
            let mut out = 0.0;
            fmi3GetAdjointDerivative(f.c, &1100, 1, &vr(f.joint, "x_v_0"), 1, &1.0, 1, &mut out, 1)
        }),
        // ---- FMU states -----------------------------------------------------------------------
        row(CsStep, "fmi3GetFMUState", "NULL pointer", Error, &["FMUstate pointer is NULL"], |f| fmi3GetFMUState(f.c, null_mut())),
        row(CsStep, "fmi3DeserializeFMUState", "a state of the FMI 2.0 FMU", Error, &["this is a state of the FMI 2.0 FMU; this FMU is FMI 3.0"], |f| {
            let bytes = state_bytes(f);
            let fmi2 = match f.joint {
                Joint::Rotary => Snapshot::<RotaryModel>::from_bytes_of(&bytes, Standard::Fmi3).unwrap().to_bytes(),
                Joint::Linear => Snapshot::<LinearModel>::from_bytes_of(&bytes, Standard::Fmi3).unwrap().to_bytes(),
            };
            let mut state: *mut c_void = null_mut();
            fmi3DeserializeFMUState(f.c, fmi2.as_ptr(), fmi2.len(), &mut state)
        }),
        row(CsStep, "fmi3DeserializeFMUState", "its own state", OK, &[], |f| {
            let bytes = state_bytes(f);
            let mut state: *mut c_void = null_mut();
            let status = fmi3DeserializeFMUState(f.c, bytes.as_ptr(), bytes.len(), &mut state);
            assert_eq!(fmi3SetFMUState(f.c, state), Status::Ok);
            assert_eq!(fmi3FreeFMUState(f.c, &mut state), Status::Ok);
            status
        }),
        row(CsStep, "fmi3SetFMUState", "a state of the other joint's FMU", Error, &["not a state of this FMU"], |f| {
            let other = reach(CsStep, if f.joint == Joint::Rotary { Joint::Linear } else { Joint::Rotary });
            let mut state = null_mut();
            assert_eq!(fmi3GetFMUState(other.c, &mut state), Status::Ok);
            let status = fmi3SetFMUState(f.c, state);
            assert_eq!(fmi3FreeFMUState(other.c, &mut state), Status::Ok);
            status
        }),
        row(MeEvent, "fmi3SetFMUState", "a Co-Simulation state", Error, &["other interface"], |f| {
            let other = reach(CsStep, f.joint);
            let mut state = null_mut();
            assert_eq!(fmi3GetFMUState(other.c, &mut state), Status::Ok);
            let status = fmi3SetFMUState(f.c, state);
            let mut state = state;
            assert_eq!(fmi3FreeFMUState(other.c, &mut state), Status::Ok);
            status
        }),
        // ---- Model Exchange -------------------------------------------------------------------
        row(MeInstantiated, "fmi3GetNumberOfEventIndicators", "before initialisation", OK, &[], |f| {
            let mut n = 0;
            let status = fmi3GetNumberOfEventIndicators(f.c, &mut n);
            assert_eq!(n, if f.joint == Joint::Rotary { 7 } else { 5 });
            status
        }),
        row(MeContinuous, "fmi3GetNumberOfContinuousStates", "NULL", Error, &["the count pointer is NULL"], |f| fmi3GetNumberOfContinuousStates(f.c, null_mut())),
        row(MeContinuous, "fmi3SetContinuousStates", "nx one short", Error, &["the model has"], |f| {
            let x = vec![0.0; n_states(f) - 1];
            fmi3SetContinuousStates(f.c, x.as_ptr(), x.len())
        }),
        row(MeContinuous, "fmi3SetContinuousStates", "a NaN", Error, &["is not finite"], |f| {
            let x = vec![f64::NAN; n_states(f)];
            fmi3SetContinuousStates(f.c, x.as_ptr(), x.len())
        }),
        row(MeContinuous, "fmi3GetContinuousStateDerivatives", "NULL with n > 0", Error, &["derivatives is NULL"], |f| fmi3GetContinuousStateDerivatives(f.c, null_mut(), 3)),
        row(MeContinuous, "fmi3CompletedIntegratorStep", "NULL outputs", Error, &["is NULL"], |f| fmi3CompletedIntegratorStep(f.c, false, null_mut(), null_mut())),
        row(MeContinuous, "fmi3SetFloat64", "a tunable parameter in Continuous-Time Mode", Error, &["only inputs can be set"], |f| fmi3SetFloat64(f.c, &vr(f.joint, "valve.u_0"), 1, &0.01, 1)),
        row(MeContinuous, "fmi3SetTime", "NaN", Error, &["is not finite"], |f| fmi3SetTime(f.c, f64::NAN)),
        row(MeContinuous, "fmi3EnterEventMode", "from Continuous-Time Mode", OK, &[], |f| fmi3EnterEventMode(f.c)),
    ]
}

#[test]
fn every_row_returns_its_status_and_says_why() {
    let mut failures = vec![];
    let mut printed = 0;
    for joint in [Joint::Rotary, Joint::Linear] {
        for r in table() {
            let mut f = reach(r.from, joint);
            let before = f.message_count();
            let status = (r.run)(&mut f);
            let messages = f.messages(before).join(" | ");
            let phase = f.phase();
            let mut problems = vec![];
            if status != r.expect {
                problems.push(format!("returned {status:?}, expected {:?}", r.expect));
            }
            if let Some(missing) = r.says.iter().find(|s| !messages.contains(*s)) {
                problems.push(format!("no message with {missing:?} (logged: {messages})"));
            }
            if r.expect == Status::Error && phase != Phase::Error {
                problems.push(format!("left in {phase:?}, not Error"));
            }
            if joint == Joint::Rotary {
                println!("{:<16} {:<34} {:<44} -> {status:?}", format!("{:?}", r.from), r.call, r.what);
                printed += 1;
            }
            if !problems.is_empty() {
                failures.push(format!("{joint:?} {:?} {} ({}): {}", r.from, r.call, r.what, problems.join("; ")));
            }
        }
    }
    assert!(printed > 40);
    assert!(failures.is_empty(), "{} rows fail:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn instantiation_refuses_what_it_cannot_serve() {
    let log = Box::new(Log::default());
    let env = &*log as *const Log as *mut c_void;
    unsafe extern "C" fn keep(env: *mut c_void, status: Status, _category: *const std::ffi::c_char, message: *const std::ffi::c_char) {
        let text = unsafe { std::ffi::CStr::from_ptr(message) }.to_string_lossy().into_owned();
        unsafe { &*(env as *const Log) }.0.lock().unwrap().push((status, String::new(), text));
    }
    let wrong = fmi3InstantiateCoSimulation(c"x".as_ptr(), c"{00000000-0000-0000-0000-000000000000}".as_ptr(), null(), false, false, false, false, null(), 0, env, Some(keep), null());
    assert!(wrong.is_null());
    let fmi2_guid = std::ffi::CString::new(waterjoint::fmi::guid_of::<RotaryModel>()).unwrap();
    let fmi2_token = fmi3InstantiateModelExchange(c"x".as_ptr(), fmi2_guid.as_ptr(), null(), false, false, env, Some(keep));
    assert!(fmi2_token.is_null(), "the FMI 2.0 FMU's GUID is not the FMI 3.0 FMU's token");
    let no_name = fmi3InstantiateModelExchange(null(), token(Joint::Rotary).as_ptr(), null(), false, false, env, Some(keep));
    assert!(no_name.is_null());
    let scheduled = fmi3InstantiateScheduledExecution(c"x".as_ptr(), token(Joint::Rotary).as_ptr(), null(), false, false, env, Some(keep), null(), null(), null());
    assert!(scheduled.is_null());
    let messages: Vec<String> = log.0.lock().unwrap().iter().map(|m| m.2.clone()).collect();
    for expected in ["does not match this FMU's", "instanceName is NULL or empty", "do not support Scheduled Execution"] {
        assert!(messages.iter().any(|m| m.contains(expected)), "no message with {expected:?}: {messages:?}");
    }
    // without a logger, refused silently, never a crash
    assert!(fmi3InstantiateCoSimulation(c"x".as_ptr(), null(), null(), false, false, false, false, null(), 0, null_mut(), None, null()).is_null());
    // a NULL instance: fmi3Error without any dereference
    assert_eq!(fmi3DoStep(null_mut(), 0.0, 1e-3, false, null_mut(), null_mut(), null_mut(), null_mut()), Status::Error);
    fmi3FreeInstance(null_mut());
}
