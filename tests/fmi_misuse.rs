//! The misuse table: every row is one FMI call made in one state of the FMI 2.0
//! Co-Simulation state machine, with the status it must return, the message it must
//! log and the state it must leave the instance in. The calls go through the
//! exported `extern "C"` functions of the rlib, exactly as an importer makes them.
//!
//! The table runs on both FMUs (WaterJoint and WaterLinearJoint, one library): rows of
//! the rotary joint's own physics or switches are marked `rotary()`, the linear joint's
//! `linear()`; names and logged messages of the others follow `fmi_support::name`.
//!
//! `cargo test --release --test fmi_misuse -- --nocapture` prints the table.

mod fmi_support;

use fmi_support::*;
use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};
use waterjoint::fmi::exports::*;
use waterjoint::fmi::saved_state::{Snapshot, STATE_FORMAT_VERSION};
use waterjoint::fmi::state_machine::{Call, Phase};
use waterjoint::joints::linear::LinearAssembly;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::{RotaryModel, RunningJoint};
use waterjoint::fmi::types::*;

/// The state a row starts from.
#[derive(Debug, Clone, Copy, PartialEq)]
enum St {
    /// No instance (NULL component, or fmi2Instantiate itself).
    NoInstance,
    Instantiated,
    Init,
    /// Initialised and stepped once, to T1.
    StepComplete,
    /// A step from T1 returned fmi2Discard.
    StepFailed,
    Terminated,
    /// An fmi2Error (h < 0) after StepComplete.
    InError,
    /// A panic inside an entry point.
    InFatal,
}

impl St {
    fn phase(self) -> Option<Phase> {
        Some(match self {
            St::NoInstance => return None,
            St::Instantiated => Phase::Instantiated,
            St::Init => Phase::InitializationMode,
            St::StepComplete => Phase::StepComplete,
            St::StepFailed => Phase::StepFailed,
            St::Terminated => Phase::Terminated,
            St::InError => Phase::Error,
            St::InFatal => Phase::Fatal,
        })
    }
}

/// Time of the StepComplete fixture.
const T1: f64 = 1e-3;
/// A step long enough for tau_ext at the end of its range to drive the vane through its stop.
const SLAM: f64 = 0.2;

/// The end of the external force's range: it drives the joint through its stop.
fn slam_force() -> f64 {
    if model() == Model::Linear { 1e7 } else { 1e6 }
}
/// The command every fixture sets before initialisation.
const U0: f64 = 0.2;

/// Silences the default panic message of the injected panics only.
fn quiet_injected_panics() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let injected = info.payload().downcast_ref::<&str>().is_some_and(|s| s.starts_with("injected"));
            if !injected {
                default(info)
            }
        }));
    });
}

/// An instance in state `st`.
fn fixture(st: St) -> Fmu {
    let mut f = Fmu::new("misuse");
    if st == St::NoInstance {
        return f;
    }
    assert_eq!(f.set("u", U0), Status::Ok);
    if st == St::Instantiated {
        return f;
    }
    assert_eq!(f.setup(None, 0.0), Status::Ok);
    assert_eq!(f.enter(), Status::Ok);
    if st == St::Init {
        return f;
    }
    assert_eq!(f.exit(), Status::Ok);
    assert_eq!(f.step(0.0, T1), Status::Ok);
    match st {
        St::StepComplete => {}
        St::StepFailed => {
            // An absurd but admissible torque (at the end of tau_ext's range) drives the vane
            // through its stop until a chamber vanishes: the step cannot be completed.
            assert_eq!(f.set("tau_ext", slam_force()), Status::Ok);
            assert_eq!(f.step(T1, SLAM), Status::Discard, "{:?}", f.logs());
        }
        St::Terminated => assert_eq!(fmi2Terminate(f.c), Status::Ok),
        St::InError => assert_eq!(f.step(T1, -1.0), Status::Error),
        St::InFatal => {
            quiet_injected_panics();
            assert_eq!(with_instance(f.c, Call::FreeFmuState, |_| panic!("injected panic")), Status::Fatal);
        }
        _ => unreachable!(),
    }
    assert_eq!(f.phase(), st.phase(), "fixture {st:?}");
    f.clear_logs();
    f
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    S(Status),
    /// fmi2Instantiate returned NULL.
    Null,
    /// fmi2Instantiate returned an instance.
    Instance,
}
use Outcome::*;

struct Case {
    state: St,
    call: &'static str,
    what: &'static str,
    expect: Outcome,
    /// Substrings that one logged message must all contain.
    log: Vec<String>,
    /// State after the call; None: Error -> Error, Fatal -> Fatal, otherwise unchanged.
    after: Option<Phase>,
    run: fn(&mut Fmu) -> Outcome,
    check: Option<fn(&mut Fmu)>,
    /// The one model the row is about; None: both.
    only: Option<Model>,
}

fn case(state: St, call: &'static str, what: &'static str, expect: Outcome, log: &[&str], run: fn(&mut Fmu) -> Outcome) -> Case {
    Case { state, call, what, expect, log: log.iter().map(|s| s.to_string()).collect(), after: None, run, check: None, only: None }
}

/// A call not allowed in `state`: fmi2Error (fmi2Fatal in Fatal), logging
/// "illegal call sequence" with the call and the state.
fn illegal(state: St, call: &'static str, run: fn(&mut Fmu) -> Outcome) -> Case {
    let expect = if state == St::InFatal { S(Status::Fatal) } else { S(Status::Error) };
    let state_name = format!("{:?}", state.phase().expect("an instance"));
    let mut c = case(state, call, "illegal call sequence", expect, &[], run);
    c.log = vec!["illegal call sequence".into(), call.into(), format!("state {state_name}")];
    c
}

impl Case {
    fn after(mut self, phase: Phase) -> Self {
        self.after = Some(phase);
        self
    }
    fn check(mut self, check: fn(&mut Fmu)) -> Self {
        self.check = Some(check);
        self
    }
    /// A row about the rotary joint's own physics or switches.
    fn rotary(mut self) -> Self {
        self.only = Some(Model::Rotary);
        self
    }
    /// A row about the linear joint's own physics.
    fn linear(mut self) -> Self {
        self.only = Some(Model::Linear);
        self
    }
}

use Status::{Discard, Error, Fatal, Ok as OK, Warning};

const NULL_C: Fmi2Component = null_mut();

fn s(status: Status) -> Outcome {
    S(status)
}

fn get1(f: &mut Fmu, vr: u32) -> Status {
    let mut v = 0.0;
    fmi2GetReal(f.c, &vr, 1, &mut v)
}

fn set1(f: &mut Fmu, vr: u32, value: f64) -> Status {
    fmi2SetReal(f.c, &vr, 1, &value)
}

fn set_bool(f: &mut Fmu, vr: u32, value: Fmi2Boolean) -> Status {
    fmi2SetBoolean(f.c, &vr, 1, &value)
}

/// Sets a value during initialisation and leaves initialisation mode.
fn exit_with(f: &mut Fmu, settings: &[(&str, f64)]) -> Status {
    for &(name, value) in settings {
        assert_eq!(f.set(name, value), OK, "{name}");
    }
    f.exit()
}

fn instantiate(f: &mut Fmu, name: Option<&str>, fmu_type: i32, guid: Option<&str>, resources: Option<&str>, logger: bool) -> Outcome {
    let mut functions = callbacks(&f.sink);
    if !logger {
        functions.logger = None;
    }
    let cstr = |s: Option<&str>| s.map(|s| CString::new(s).unwrap());
    let (name, guid, resources) = (cstr(name), cstr(guid), cstr(resources));
    let ptr = |s: &Option<CString>| s.as_ref().map_or(null(), |s| s.as_ptr());
    let c = fmi2Instantiate(ptr(&name), fmu_type, ptr(&guid), ptr(&resources), &functions, 0, 0);
    if c.is_null() {
        Null
    } else {
        fmi2FreeInstance(c);
        Instance
    }
}

fn instantiate_null_callbacks() -> Outcome {
    let guid = CString::new(guid()).unwrap();
    let c = fmi2Instantiate(c"x".as_ptr(), FMI2_CO_SIMULATION, guid.as_ptr(), null(), null(), 0, 0);
    if c.is_null() { Null } else { Instance }
}

/// Valid serialized bytes of a state of a fresh, stepped instance.
fn valid_state_bytes() -> Vec<u8> {
    let mut g = fixture(St::StepComplete);
    let state = g.get_state();
    let bytes = g.serialize(state);
    g.free_state(state);
    bytes
}

/// Valid serialized bytes of the other FMU's model.
fn other_model_state_bytes() -> Vec<u8> {
    let this = model();
    use_model(if this == Model::Rotary { Model::Linear } else { Model::Rotary });
    let bytes = valid_state_bytes();
    use_model(this);
    bytes
}

fn deserialize_expect(f: &mut Fmu, bytes: &[u8]) -> Outcome {
    let (status, state) = f.deserialize(bytes);
    if !state.is_null() {
        let mut state = state;
        fmi2FreeFMUstate(f.c, &mut state);
    }
    S(status)
}

/// Restores a state saved at T1 into an instance in any state.
fn restore_saved(f: &mut Fmu) -> Outcome {
    let mut g = fixture(St::StepComplete);
    let bytes = {
        let state = g.get_state();
        let bytes = g.serialize(state);
        g.free_state(state);
        bytes
    };
    drop(g);
    // Deserializing is allowed in every state but Fatal; the fixtures' own instance does it.
    let (status, mut state) = f.deserialize(&bytes);
    assert_eq!(status, OK, "{:?}", f.logs());
    let restored = fmi2SetFMUstate(f.c, state);
    fmi2FreeFMUstate(f.c, &mut state);
    S(restored)
}

fn check_u_untouched(f: &mut Fmu) {
    assert_eq!(f.get("u"), U0, "a rejected SetReal must leave u as it was");
}

fn check_outputs_finite(f: &mut Fmu) {
    assert!(f.outputs().iter().all(|v| v.is_finite()));
}

fn cases() -> Vec<Case> {
    use St::*;
    vec![
        // ---- illegal call sequences -------------------------------------------------
        illegal(Init, "fmi2SetupExperiment", |f| s(f.setup(None, 0.0))),
        illegal(StepComplete, "fmi2SetupExperiment", |f| s(f.setup(None, 0.0))),
        illegal(Terminated, "fmi2SetupExperiment", |f| s(f.setup(None, 0.0))),
        illegal(Init, "fmi2EnterInitializationMode", |f| s(f.enter())),
        illegal(StepComplete, "fmi2EnterInitializationMode", |f| s(f.enter())),
        illegal(InError, "fmi2EnterInitializationMode", |f| s(f.enter())),
        illegal(Instantiated, "fmi2ExitInitializationMode", |f| s(f.exit())),
        illegal(StepComplete, "fmi2ExitInitializationMode", |f| s(f.exit())),
        illegal(Instantiated, "fmi2DoStep", |f| s(f.step(0.0, 1e-3))),
        illegal(Init, "fmi2DoStep", |f| s(f.step(0.0, 1e-3))),
        illegal(StepFailed, "fmi2DoStep", |f| s(f.step(T1, 1e-3))),
        illegal(Terminated, "fmi2DoStep", |f| s(f.step(T1, 1e-3))),
        illegal(InError, "fmi2DoStep", |f| s(f.step(T1, 1e-3))),
        illegal(Instantiated, "fmi2Terminate", |f| s(fmi2Terminate(f.c))),
        illegal(Init, "fmi2Terminate", |f| s(fmi2Terminate(f.c))),
        illegal(Terminated, "fmi2Terminate", |f| s(fmi2Terminate(f.c))),
        illegal(InError, "fmi2Terminate", |f| s(fmi2Terminate(f.c))),
        illegal(Instantiated, "fmi2GetReal", |f| s(get1(f, vr("theta")))),
        illegal(Instantiated, "fmi2GetBoolean", |f| {
            let mut b = 0;
            s(fmi2GetBoolean(f.c, &0, 1, &mut b))
        }),
        illegal(StepFailed, "fmi2SetReal", |f| s(set1(f, vr("u"), 0.5))),
        illegal(Terminated, "fmi2SetReal", |f| s(set1(f, vr("u"), 0.5))),
        illegal(InError, "fmi2SetReal", |f| s(set1(f, vr("u"), 0.5))),
        illegal(Terminated, "fmi2SetBoolean", |f| s(set_bool(f, 0, 1))),
        illegal(InError, "fmi2GetFMUstate", |f| {
            let mut st = null_mut();
            s(fmi2GetFMUstate(f.c, &mut st))
        }),
        illegal(Instantiated, "fmi2GetRealStatus", |f| s(f.last_successful_time().0)),
        illegal(Init, "fmi2GetRealStatus", |f| s(f.last_successful_time().0)),
        illegal(InError, "fmi2GetStatus", |f| {
            let mut st = OK;
            s(fmi2GetStatus(f.c, FMI2_DO_STEP_STATUS, &mut st))
        }),
        illegal(StepComplete, "fmi2CancelStep", |f| s(fmi2CancelStep(f.c))),
        illegal(Instantiated, "fmi2GetDirectionalDerivative", |f| {
            s(fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()))
        }),
        illegal(StepFailed, "fmi2SetRealInputDerivatives", |f| s(fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()))),
        illegal(Instantiated, "fmi2GetRealOutputDerivatives", |f| {
            s(fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut()))
        }),
        // In Fatal, everything but freeing memory returns fmi2Fatal.
        illegal(InFatal, "fmi2Reset", |f| s(fmi2Reset(f.c))),
        illegal(InFatal, "fmi2GetReal", |f| s(get1(f, vr("theta")))),
        illegal(InFatal, "fmi2DoStep", |f| s(f.step(T1, 1e-3))),
        illegal(InFatal, "fmi2SetDebugLogging", |f| s(fmi2SetDebugLogging(f.c, 1, 0, null()))),
        illegal(InFatal, "fmi2SetFMUstate", |f| s(fmi2SetFMUstate(f.c, null_mut()))),
        case(InFatal, "fmi2FreeFMUstate", "releasing memory is allowed in Fatal", s(OK), &[], |f| {
            let mut st: Fmi2FmuState = null_mut();
            s(fmi2FreeFMUstate(f.c, &mut st))
        }),
        // ---- NULL instance ----------------------------------------------------------
        case(NoInstance, "fmi2GetReal", "NULL instance", s(Error), &[], |_| {
            let mut v = 0.0;
            s(fmi2GetReal(NULL_C, &10, 1, &mut v))
        }),
        case(NoInstance, "fmi2SetReal", "NULL instance", s(Error), &[], |_| s(fmi2SetReal(NULL_C, &0, 1, &0.5))),
        case(NoInstance, "fmi2DoStep", "NULL instance", s(Error), &[], |_| s(fmi2DoStep(NULL_C, 0.0, 1e-3, 0))),
        case(NoInstance, "fmi2SetupExperiment", "NULL instance", s(Error), &[], |_| s(fmi2SetupExperiment(NULL_C, 0, 0.0, 0.0, 0, 0.0))),
        case(NoInstance, "fmi2Reset", "NULL instance", s(Error), &[], |_| s(fmi2Reset(NULL_C))),
        case(NoInstance, "fmi2GetFMUstate", "NULL instance", s(Error), &[], |_| {
            let mut st = null_mut();
            s(fmi2GetFMUstate(NULL_C, &mut st))
        }),
        case(NoInstance, "fmi2GetRealStatus", "NULL instance", s(Error), &[], |_| {
            let mut t = 0.0;
            s(fmi2GetRealStatus(NULL_C, FMI2_LAST_SUCCESSFUL_TIME, &mut t))
        }),
        case(NoInstance, "fmi2FreeInstance", "NULL instance is ignored", s(OK), &[], |_| {
            fmi2FreeInstance(NULL_C);
            s(OK)
        }),
        case(NoInstance, "fmi2GetVersion", "needs no instance", s(OK), &[], |_| {
            let v = unsafe { std::ffi::CStr::from_ptr(fmi2GetVersion()) };
            let p = unsafe { std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()) };
            s(if v == c"2.0" && p == c"default" { OK } else { Error })
        }),
        // ---- NULL arrays with nvr > 0 -----------------------------------------------
        case(StepComplete, "fmi2GetReal", "vr NULL, nvr = 1", s(Error), &["NULL"], |f| {
            let mut v = 0.0;
            s(fmi2GetReal(f.c, null(), 1, &mut v))
        }),
        case(StepComplete, "fmi2GetReal", "value NULL, nvr = 1", s(Error), &["NULL"], |f| s(fmi2GetReal(f.c, &10, 1, null_mut()))),
        case(StepComplete, "fmi2SetReal", "vr NULL, nvr = 2", s(Error), &["NULL"], |f| s(fmi2SetReal(f.c, null(), 2, [0.1, 0.2].as_ptr()))),
        case(StepComplete, "fmi2SetReal", "value NULL, nvr = 1", s(Error), &["NULL"], |f| s(fmi2SetReal(f.c, &0, 1, null()))),
        case(StepComplete, "fmi2GetBoolean", "NULL arrays, nvr = 1", s(Error), &["NULL"], |f| s(fmi2GetBoolean(f.c, null(), 1, null_mut()))),
        case(Instantiated, "fmi2SetBoolean", "value NULL, nvr = 1", s(Error), &["NULL"], |f| s(fmi2SetBoolean(f.c, &0, 1, null()))),
        case(StepComplete, "fmi2GetInteger", "NULL arrays, nvr = 1", s(Error), &["NULL"], |f| s(fmi2GetInteger(f.c, null(), 1, null_mut()))),
        case(StepComplete, "fmi2SetInteger", "NULL arrays, nvr = 1", s(Error), &["NULL"], |f| s(fmi2SetInteger(f.c, null(), 1, null()))),
        case(StepComplete, "fmi2GetString", "NULL arrays, nvr = 1", s(Error), &["NULL"], |f| s(fmi2GetString(f.c, null(), 1, null_mut()))),
        case(StepComplete, "fmi2SetString", "NULL arrays, nvr = 1", s(Error), &["NULL"], |f| s(fmi2SetString(f.c, null(), 1, null()))),
        case(StepComplete, "fmi2SetDebugLogging", "categories NULL, n = 1", s(Error), &["NULL"], |f| s(fmi2SetDebugLogging(f.c, 1, 1, null()))),
        case(StepComplete, "fmi2SetDebugLogging", "a category name NULL", s(Error), &["NULL"], |f| {
            let names = [null()];
            s(fmi2SetDebugLogging(f.c, 1, 1, names.as_ptr()))
        }),
        // ---- nvr = 0 is a no-op, whatever the pointers -------------------------------
        case(StepComplete, "fmi2GetReal", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2GetReal(f.c, null(), 0, null_mut()))),
        case(StepComplete, "fmi2SetReal", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2SetReal(f.c, null(), 0, null()))),
        case(StepComplete, "fmi2GetBoolean", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2GetBoolean(f.c, null(), 0, null_mut()))),
        case(Instantiated, "fmi2SetBoolean", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2SetBoolean(f.c, null(), 0, null()))),
        case(StepComplete, "fmi2GetInteger", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2GetInteger(f.c, null(), 0, null_mut()))),
        case(StepComplete, "fmi2SetInteger", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2SetInteger(f.c, null(), 0, null()))),
        case(StepComplete, "fmi2GetString", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2GetString(f.c, null(), 0, null_mut()))),
        case(StepComplete, "fmi2SetString", "nvr = 0, NULL arrays", s(OK), &[], |f| s(fmi2SetString(f.c, null(), 0, null()))),
        case(StepComplete, "fmi2SetDebugLogging", "n = 0, NULL categories: all", s(OK), &[], |f| s(fmi2SetDebugLogging(f.c, 1, 0, null()))),
        // ---- unknown value references and wrong types --------------------------------
        case(StepComplete, "fmi2GetReal", "unknown vr 9999", s(Error), &["unknown Real value reference 9999"], |f| s(get1(f, 9999))),
        case(StepComplete, "fmi2SetReal", "unknown vr 5 (gap)", s(Error), &["unknown Real value reference 5"], |f| s(set1(f, 5, 1.0))),
        case(StepComplete, "fmi2GetReal", "valid then unknown vr", s(Error), &["value reference 4242"], |f| {
            let vrs = [vr("theta"), 4242];
            let mut v = [0.0; 2];
            s(fmi2GetReal(f.c, vrs.as_ptr(), 2, v.as_mut_ptr()))
        }),
        case(StepComplete, "fmi2GetBoolean", "vr 10 is Real theta", s(Error), &["10", "'theta'", "wrong type"], |f| {
            let mut b = 0;
            s(fmi2GetBoolean(f.c, &10, 1, &mut b))
        }),
        case(Instantiated, "fmi2SetBoolean", "vr 102 is Real valve.f_n", s(Error), &["'valve.f_n'", "wrong type"], |f| s(set_bool(f, 102, 1))),
        case(StepComplete, "fmi2GetInteger", "vr 10 is Real theta", s(Error), &["value reference 10 is not an Integer variable", "Real 'theta'", "wrong type"], |f| {
            let mut i = 0;
            s(fmi2GetInteger(f.c, &10, 1, &mut i))
        }),
        case(Instantiated, "fmi2SetInteger", "coupling = 2 out of range", s(Error), &["coupling = 2", "out of range"], |f| {
            s(fmi2SetInteger(f.c, &0, 1, &2))
        }),
        case(Instantiated, "fmi2SetInteger", "valve_type = -1 out of range", s(Error), &["valve_type = -1", "in [0, 1]"], |f| {
            s(fmi2SetInteger(f.c, &1, 1, &-1))
        }).rotary(),
        case(Instantiated, "fmi2SetInteger", "both Integers, one bad: none set", s(Error), &["valve_type = 7"], |f| {
            s(fmi2SetInteger(f.c, [0, 1].as_ptr(), 2, [1, 7].as_ptr()))
        })
        .check(|f| {
            let mut values = [9, 9];
            assert_eq!(fmi2GetInteger(f.c, [0, 1].as_ptr(), 2, values.as_mut_ptr()), OK);
            assert_eq!(values, [0, 0], "a refused fmi2SetInteger changed a value");
        }).rotary(),
        case(StepComplete, "fmi2SetString", "no String variables", s(Error), &["value reference 11 is not a String variable", "Real 'omega'"], |f| {
            let v = [c"x".as_ptr()];
            s(fmi2SetString(f.c, &11, 1, v.as_ptr()))
        }),
        case(StepComplete, "fmi2SetDebugLogging", "unknown category", s(Error), &["logBogus", "logEvents"], |f| {
            let names = [c"logBogus".as_ptr()];
            s(fmi2SetDebugLogging(f.c, 1, 1, names.as_ptr()))
        }),
        case(StepComplete, "fmi2SetDebugLogging", "known category", s(OK), &[], |f| {
            let names = [c"logEvents".as_ptr(), c"logAll".as_ptr()];
            s(fmi2SetDebugLogging(f.c, 1, 2, names.as_ptr()))
        }),
        // ---- what may be set when ----------------------------------------------------
        case(StepComplete, "fmi2SetReal", "an output", s(Error), &["theta", "output"], |f| s(set1(f, vr("theta"), 0.0))),
        case(StepComplete, "fmi2SetReal", "fixed parameter after init", s(Error), &["valve.f_n", "fixed parameter"], |f| {
            s(set1(f, vr("valve.f_n"), 60.0))
        })
        .check(|f| assert_eq!(f.get("valve.f_n"), start("valve.f_n"))),
        case(StepComplete, "fmi2SetReal", "fixed start value after init", s(Error), &["theta_0", "fixed parameter"], |f| {
            s(set1(f, vr("theta_0"), 0.5))
        }),
        case(StepComplete, "fmi2SetBoolean", "fixed Boolean after init", s(Error), &["explicit_start_pressures", "fixed parameter"], |f| {
            s(set_bool(f, 0, 1))
        }),
        case(StepComplete, "fmi2SetReal", "tunable parameter after init", s(OK), &[], |f| s(set1(f, vr("load.M_x"), 100.0)))
            .check(|f| assert_eq!(f.get("load.M_x"), 100.0)),
        case(StepComplete, "fmi2SetReal", "input after init", s(OK), &[], |f| s(set1(f, vr("u"), -0.4)))
            .check(|f| assert_eq!(f.get("u"), -0.4)),
        case(Instantiated, "fmi2SetReal", "fixed parameter before init", s(OK), &[], |f| s(set1(f, vr("valve.f_n"), 60.0))),
        case(Init, "fmi2SetReal", "start value in init mode", s(OK), &[], |f| s(set1(f, vr("theta_0"), 0.5)))
            .check(|f| assert_eq!(f.get("theta"), 0.5, "outputs in init mode follow the start values")),
        case(Init, "fmi2SetBoolean", "fixed Boolean in init mode", s(OK), &[], |f| s(set_bool(f, 0, 1))),
        case(StepComplete, "fmi2SetInteger", "fixed Integer after init", s(Error), &["coupling", "fixed parameter"], |f| {
            s(fmi2SetInteger(f.c, &0, 1, &1))
        }),
        case(Init, "fmi2SetInteger", "fixed Integer in init mode", s(OK), &[], |f| s(fmi2SetInteger(f.c, &0, 1, &1))),
        // ---- NaN / Inf: fmi2Error, nothing changed -----------------------------------
        case(StepComplete, "fmi2SetReal", "input u = NaN", s(Error), &["u = NaN", "not finite"], |f| s(set1(f, vr("u"), f64::NAN)))
            .check(check_u_untouched),
        case(StepComplete, "fmi2SetReal", "input u = +Inf", s(Error), &["u = inf", "not finite"], |f| s(set1(f, vr("u"), f64::INFINITY)))
            .check(check_u_untouched),
        case(StepComplete, "fmi2SetReal", "input tau_ext = -Inf", s(Error), &["tau_ext", "not finite"], |f| {
            s(set1(f, vr("tau_ext"), f64::NEG_INFINITY))
        })
        .check(|f| assert_eq!(f.get("tau_ext"), 0.0)),
        case(StepComplete, "fmi2SetReal", "tunable load.M_x = NaN", s(Error), &["load.M_x", "not finite"], |f| {
            s(set1(f, vr("load.M_x"), f64::NAN))
        })
        .check(|f| assert_eq!(f.get("load.M_x"), start("load.M_x"))),
        case(Instantiated, "fmi2SetReal", "parameter valve.f_n = NaN", s(Error), &["valve.f_n", "not finite"], |f| {
            s(set1(f, vr("valve.f_n"), f64::NAN))
        })
        .check(|f| assert_eq!(f.get("valve.f_n"), start("valve.f_n"))),
        case(Init, "fmi2SetReal", "input p_S = +Inf", s(Error), &["p_S", "not finite"], |f| s(set1(f, vr("p_S"), f64::INFINITY)))
            .check(|f| assert_eq!(f.get("p_S"), 211e5)),
        case(StepComplete, "fmi2SetReal", "u = 0.5 with tau_ext = NaN: all or nothing", s(Error), &["tau_ext"], |f| {
            let vrs = [vr("u"), vr("tau_ext")];
            s(fmi2SetReal(f.c, vrs.as_ptr(), 2, [0.5, f64::NAN].as_ptr()))
        })
        .check(check_u_untouched),
        case(StepComplete, "fmi2SetReal", "input p_S = -1 below its min 0", s(Error), &["p_S = -1", "in [1000, 1000000000] Pa"], |f| s(set1(f, vr("p_S"), -1.0)))
            .check(|f| assert_eq!(f.get("p_S"), 211e5)),
        // ---- out-of-range parameters: error at fmi2ExitInitializationMode -----------
        case(Init, "fmi2ExitInitializationMode", "valve.f_n = -1", s(Error), &["valve.f_n = -1", "out of range", "in [0.01, 100000] Hz"], |f| {
            s(exit_with(f, &[("valve.f_n", -1.0)]))
        }),
        case(Init, "fmi2ExitInitializationMode", "fluid.beta = 0", s(Error), &["fluid.beta = 0", "in [100000, "], |f| s(exit_with(f, &[("fluid.beta", 0.0)]))),
        case(Init, "fmi2ExitInitializationMode", "friction.b_v = -5", s(Error), &["friction.b_v = -5", "in [0, "], |f| {
            s(exit_with(f, &[("friction.b_v", -5.0)]))
        }),
        case(Init, "fmi2ExitInitializationMode", "theta_min >= theta_max", s(Error), &["actuator.theta_min", "< actuator.theta_max"], |f| {
            s(exit_with(f, &[("actuator.theta_min", 0.0), ("actuator.theta_max", 0.0)]))
        }).rotary(),
        case(Init, "fmi2ExitInitializationMode", "p_T below fluid.p_vap", s(Error), &["p_T = 1000", "fluid.p_vap"], |f| s(exit_with(f, &[("p_T", 1000.0)]))),
        case(Init, "fmi2ExitInitializationMode", "theta_0 = 10 rad, beyond the end stops", s(Error), &["theta_0 = 10", "end stops [-2.35619449, 2.35619449]"], |f| {
            s(exit_with(f, &[("theta_0", 10.0)]))
        }).rotary(),
        case(Init, "fmi2ExitInitializationMode", "p_S not above p_T", s(Error), &["p_S", "> p_T"], |f| s(exit_with(f, &[("p_S", 1e5)]))),
        case(Init, "fmi2ExitInitializationMode", "p_A_0 below fluid.p_vap (explicit)", s(Error), &["p_A_0 = 100", "fluid.p_vap"], |f| {
            assert_eq!(set_bool(f, 0, 1), OK);
            s(exit_with(f, &[("p_A_0", 100.0)]))
        }),
        case(Init, "fmi2ExitInitializationMode", "x_0 = 2 m, beyond the stroke", s(Error), &["x_0 = 2", "inside the stroke [0, 1.2] m"], |f| {
            s(exit_with(f, &[("x_0", 2.0)]))
        }).linear(),
        case(Init, "fmi2ExitInitializationMode", "rod-side area above the piston's", s(Error), &["cylinder.A_B", "<= cylinder.A_A"], |f| {
            s(exit_with(f, &[("cylinder.A_B", 3e-3)]))
        }).linear(),
        case(Init, "fmi2ExitInitializationMode", "load.m = 0", s(Error), &["load.m = 0", "in [0.000001, "], |f| s(exit_with(f, &[("load.m", 0.0)]))).linear(),
        case(Init, "fmi2ExitInitializationMode", "p_Sv_0 below fluid.p_vap (explicit)", s(Error), &["p_Sv_0 = 100", "fluid.p_vap"], |f| {
            assert_eq!(set_bool(f, 0, 1), OK);
            s(exit_with(f, &[("p_Sv_0", 100.0)]))
        }).linear(),
        case(Init, "fmi2DoStep", "motion coupling: x_in leaves the stroke within the step", s(Error), &["x_in = 1.29", "chamber volume would vanish"], |f| {
            assert_eq!(fmi2SetInteger(f.c, &0, 1, &1), OK);
            assert_eq!(f.exit(), OK);
            assert_eq!(f.set("theta_in", 1.29), OK);
            assert_eq!(f.set("omega_in", 1.0), OK);
            s(f.step(0.0, 1e-3))
        }).linear(),
        case(Init, "fmi2ExitInitializationMode", "pvalve.c_fb = -1e-6 (pressure valve)", s(Error), &["c_fb = -0.000001", "in [0, 0.001] m"], |f| {
            assert_eq!(fmi2SetInteger(f.c, &1, 1, &1), OK);
            s(exit_with(f, &[("pvalve.c_fb", -1e-6)]))
        }).rotary(),
        case(Init, "fmi2ExitInitializationMode", "pvalve.k_g = 0 (flow valve: checked too)", s(Error), &["k_g = 0", "in [0.001, "], |f| {
            s(exit_with(f, &[("pvalve.k_g", 0.0)]))
        }).rotary(),
        case(Init, "fmi2ExitInitializationMode", "p_B_0 below its min 0", s(Error), &["p_B_0 = -1", "in [0, "], |f| s(exit_with(f, &[("p_B_0", -1.0)]))),
        case(Init, "fmi2ExitInitializationMode", "admissible values", s(OK), &[], |f| {
            s(exit_with(f, &[("valve.f_n", 60.0), ("theta_0", -0.3), ("load.J", 2.0)]))
        })
        .after(Phase::StepComplete)
        .check(|f| assert_eq!(f.get("theta"), -0.3))
        .rotary(),
        case(Init, "fmi2ExitInitializationMode", "admissible values", s(OK), &[], |f| {
            s(exit_with(f, &[("valve.f_n", 60.0), ("x_0", 0.3), ("load.m", 20.0)]))
        })
        .after(Phase::StepComplete)
        .check(|f| assert_eq!(f.get("theta"), 0.3))
        .linear(),
        // ---- fmi2SetupExperiment -----------------------------------------------------
        case(Instantiated, "fmi2SetupExperiment", "tolerance 0", s(Error), &["tolerance 0"], |f| s(f.setup(Some(0.0), 0.0))),
        case(Instantiated, "fmi2SetupExperiment", "tolerance 1.5", s(Error), &["tolerance 1.5"], |f| s(f.setup(Some(1.5), 0.0))),
        case(Instantiated, "fmi2SetupExperiment", "tolerance NaN", s(Error), &["tolerance NaN"], |f| s(f.setup(Some(f64::NAN), 0.0))),
        case(Instantiated, "fmi2SetupExperiment", "tolerance NaN but undefined", s(OK), &[], |f| {
            s(fmi2SetupExperiment(f.c, 0, f64::NAN, 0.0, 0, f64::NAN))
        }),
        case(Instantiated, "fmi2SetupExperiment", "startTime NaN", s(Error), &["startTime NaN"], |f| s(f.setup(None, f64::NAN))),
        case(Instantiated, "fmi2SetupExperiment", "stopTime < startTime", s(Error), &["stopTime 1"], |f| {
            s(fmi2SetupExperiment(f.c, 0, 0.0, 2.0, 1, 1.0))
        }),
        case(Instantiated, "fmi2SetupExperiment", "tolerance 1e-8, start 2 s", s(OK), &[], |f| s(f.setup(Some(1e-8), 2.0))),
        // ---- fmi2DoStep ---------------------------------------------------------------
        case(StepComplete, "fmi2DoStep", "h = 0", s(Error), &["communicationStepSize 0"], |f| s(f.step(T1, 0.0))),
        case(StepComplete, "fmi2DoStep", "h < 0", s(Error), &["communicationStepSize -0.001"], |f| s(f.step(T1, -1e-3))),
        case(StepComplete, "fmi2DoStep", "h = NaN", s(Error), &["communicationStepSize NaN"], |f| s(f.step(T1, f64::NAN))),
        case(StepComplete, "fmi2DoStep", "h = +Inf", s(Error), &["communicationStepSize inf"], |f| s(f.step(T1, f64::INFINITY))),
        case(StepComplete, "fmi2DoStep", "current 0, FMU at T1", s(Error), &["currentCommunicationPoint 0", "0.001"], |f| s(f.step(0.0, 1e-3))),
        case(StepComplete, "fmi2DoStep", "current ahead of the FMU", s(Error), &["currentCommunicationPoint 0.002"], |f| s(f.step(2e-3, 1e-3))),
        case(StepComplete, "fmi2DoStep", "current NaN", s(Error), &["currentCommunicationPoint NaN"], |f| s(f.step(f64::NAN, 1e-3))),
        case(StepComplete, "fmi2DoStep", "p_T set below fluid.p_vap", s(Error), &["p_T", "fluid.p_vap"], |f| {
            assert_eq!(f.set("p_T", 1000.0), OK);
            s(f.step(T1, 1e-3))
        }),
        case(StepComplete, "fmi2DoStep", "a regular step", s(OK), &[], |f| s(f.step(T1, 1e-3)))
            .check(|f| assert_eq!(f.last_successful_time(), (OK, 2e-3))),
        case(StepComplete, "fmi2DoStep", "integrator failure: discard", s(Discard), &["cannot reach t = 0.201", "last good point", "likely cause: tau_ext"], |f| {
            assert_eq!(f.set("tau_ext", slam_force()), OK);
            s(f.step(T1, SLAM))
        })
        .after(Phase::StepFailed)
        .check(|f| {
            let (status, reached) = f.last_successful_time();
            assert!(status == OK && (T1..T1 + SLAM).contains(&reached), "the last good point lies inside the failed step: {reached}");
            check_outputs_finite(f);
        }),
        // ---- status inquiries ---------------------------------------------------------
        case(StepComplete, "fmi2GetRealStatus", "fmi2LastSuccessfulTime", s(OK), &[], |f| s(f.last_successful_time().0))
            .check(|f| assert_eq!(f.last_successful_time(), (OK, T1))),
        case(StepFailed, "fmi2GetRealStatus", "fmi2LastSuccessfulTime after discard", s(OK), &[], |f| s(f.last_successful_time().0))
            .check(|f| assert!((T1..T1 + SLAM).contains(&f.last_successful_time().1), "inside the failed step")),
        case(StepComplete, "fmi2GetRealStatus", "value NULL", s(Error), &["NULL"], |f| {
            s(fmi2GetRealStatus(f.c, FMI2_LAST_SUCCESSFUL_TIME, null_mut()))
        }),
        case(StepComplete, "fmi2GetRealStatus", "kind not available", s(Discard), &["status kind 0"], |f| {
            let mut t = 0.0;
            s(fmi2GetRealStatus(f.c, FMI2_DO_STEP_STATUS, &mut t))
        }),
        case(StepComplete, "fmi2GetStatus", "fmi2DoStepStatus not available", s(Discard), &["not available"], |f| {
            let mut st = OK;
            s(fmi2GetStatus(f.c, FMI2_DO_STEP_STATUS, &mut st))
        }),
        case(StepFailed, "fmi2GetIntegerStatus", "not available", s(Discard), &["not available"], |f| {
            let mut i = 0;
            s(fmi2GetIntegerStatus(f.c, FMI2_LAST_SUCCESSFUL_TIME, &mut i))
        }),
        case(Terminated, "fmi2GetStringStatus", "not available", s(Discard), &["not available"], |f| {
            let mut p: Fmi2String = null();
            s(fmi2GetStringStatus(f.c, FMI2_PENDING_STATUS, &mut p))
        }),
        case(StepComplete, "fmi2GetBooleanStatus", "fmi2Terminated", s(OK), &[], |f| {
            let mut b = 7;
            let st = fmi2GetBooleanStatus(f.c, FMI2_TERMINATED, &mut b);
            s(if b == FMI2_FALSE { st } else { Error })
        }),
        // ---- FMU states ---------------------------------------------------------------
        case(StepComplete, "fmi2GetFMUstate", "FMUstate pointer NULL", s(Error), &["NULL"], |f| s(fmi2GetFMUstate(f.c, null_mut()))),
        case(StepComplete, "fmi2SetFMUstate", "FMUstate NULL", s(Error), &["NULL or not a state"], |f| s(fmi2SetFMUstate(f.c, null_mut()))),
        case(StepComplete, "fmi2SetFMUstate", "not a state of this FMU", s(Error), &["not a state"], |f| {
            let mut foreign = vec![0u64; 512];
            s(fmi2SetFMUstate(f.c, foreign.as_mut_ptr() as Fmi2FmuState))
        }),
        case(StepComplete, "fmi2FreeFMUstate", "pointer NULL", s(OK), &[], |f| s(fmi2FreeFMUstate(f.c, null_mut()))),
        case(StepComplete, "fmi2FreeFMUstate", "*FMUstate NULL", s(OK), &[], |f| {
            let mut st: Fmi2FmuState = null_mut();
            s(fmi2FreeFMUstate(f.c, &mut st))
        }),
        case(StepComplete, "fmi2SerializedFMUstateSize", "size NULL", s(Error), &["size pointer is NULL"], |f| {
            let mut st = f.get_state();
            let r = fmi2SerializedFMUstateSize(f.c, st, null_mut());
            fmi2FreeFMUstate(f.c, &mut st);
            s(r)
        }),
        case(StepComplete, "fmi2SerializedFMUstateSize", "FMUstate NULL", s(Error), &["NULL or not a state"], |f| {
            let mut n = 0;
            s(fmi2SerializedFMUstateSize(f.c, null_mut(), &mut n))
        }),
        case(StepComplete, "fmi2SerializeFMUstate", "buffer too small", s(Error), &["smaller than"], |f| {
            let mut st = f.get_state();
            let mut buf = [0 as c_char; 16];
            let r = fmi2SerializeFMUstate(f.c, st, buf.as_mut_ptr(), buf.len());
            fmi2FreeFMUstate(f.c, &mut st);
            s(r)
        }),
        case(StepComplete, "fmi2SerializeFMUstate", "buffer NULL", s(Error), &["NULL"], |f| {
            let mut st = f.get_state();
            let r = fmi2SerializeFMUstate(f.c, st, null_mut(), 1 << 20);
            fmi2FreeFMUstate(f.c, &mut st);
            s(r)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "bytes NULL, size 100", s(Error), &["NULL"], |f| {
            let mut st = null_mut();
            s(fmi2DeSerializeFMUstate(f.c, null(), 100, &mut st))
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "FMUstate pointer NULL", s(Error), &["NULL"], |f| {
            let bytes = valid_state_bytes();
            s(fmi2DeSerializeFMUstate(f.c, bytes.as_ptr() as *const c_char, bytes.len(), null_mut()))
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "size 0", s(Error), &["too short"], |f| deserialize_expect(f, &[])),
        case(StepComplete, "fmi2DeSerializeFMUstate", "truncated", s(Error), &["truncated"], |f| {
            let bytes = valid_state_bytes();
            deserialize_expect(f, &bytes[..bytes.len() - 9])
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "one payload byte flipped", s(Error), &["corrupted"], |f| {
            let mut bytes = valid_state_bytes();
            bytes[40] ^= 0x20;
            deserialize_expect(f, &bytes)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "other format version", s(Error), &["format version 4", "version 3"], |f| {
            let mut bytes = valid_state_bytes();
            bytes[8..12].copy_from_slice(&(STATE_FORMAT_VERSION + 1).to_le_bytes());
            deserialize_expect(f, &bytes)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "a state of the previous format (2, before the element groups)", s(Error), &["format version 2", "reads version 3"], |f| {
            let mut bytes = valid_state_bytes();
            bytes[8..12].copy_from_slice(&2u32.to_le_bytes());
            deserialize_expect(f, &bytes)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "bad magic", s(Error), &["bad magic"], |f| {
            let mut bytes = valid_state_bytes();
            bytes[0] = b'X';
            deserialize_expect(f, &bytes)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "well-formed but invalid content", s(Error), &["valve.f_n", "out of range"], |f| {
            let mut snap = Snapshot::<RotaryModel>::from_bytes(&valid_state_bytes()).unwrap();
            let Some(RunningJoint::Flow(joint)) = snap.state.joint.as_mut() else { panic!("a flow joint") };
            joint.params.valve.f_n = -1.0;
            deserialize_expect(f, &snap.to_bytes())
        }).rotary(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: theta 10 rad, beyond the stops", s(Error), &["theta = 10", "chamber volume"], |f| {
            let mut snap = Snapshot::<RotaryModel>::from_bytes(&valid_state_bytes()).unwrap();
            let Some(RunningJoint::Flow(joint)) = snap.state.joint.as_mut() else { panic!("a flow joint") };
            joint.state.y[4] = 10.0;
            deserialize_expect(f, &snap.to_bytes())
        }).rotary(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: p_A 1e12 Pa", s(Error), &["p_A = 1000000000000", "outside"], |f| {
            let mut snap = Snapshot::<RotaryModel>::from_bytes(&valid_state_bytes()).unwrap();
            let Some(RunningJoint::Flow(joint)) = snap.state.joint.as_mut() else { panic!("a flow joint") };
            joint.state.y[2] = 1e12;
            deserialize_expect(f, &snap.to_bytes())
        }).rotary(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: p_S below p_T", s(Error), &["p_S = 50000", "> p_T"], |f| {
            let mut snap = Snapshot::<RotaryModel>::from_bytes(&valid_state_bytes()).unwrap();
            snap.state.model.inputs.p_s = 5e4;
            let Some(RunningJoint::Flow(joint)) = snap.state.joint.as_mut() else { panic!("a flow joint") };
            joint.inputs.p_s = 5e4;
            deserialize_expect(f, &snap.to_bytes())
        }).rotary(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "well-formed but invalid content", s(Error), &["valve.f_n", "out of range"], |f| {
            let mut snap = Snapshot::<LinearModel>::from_bytes(&valid_state_bytes()).unwrap();
            snap.state.joint.as_mut().expect("a running joint").params.valve.f_n = -1.0;
            deserialize_expect(f, &snap.to_bytes())
        }).linear(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: x 10 m, beyond the stroke", s(Error), &["x = 10", "chamber volume"], |f| {
            let mut snap = Snapshot::<LinearModel>::from_bytes(&valid_state_bytes()).unwrap();
            snap.state.joint.as_mut().expect("a running joint").state.y[LinearAssembly::X] = 10.0;
            deserialize_expect(f, &snap.to_bytes())
        }).linear(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: p_Sv 1e12 Pa", s(Error), &["p_Sv = 1000000000000", "outside"], |f| {
            let mut snap = Snapshot::<LinearModel>::from_bytes(&valid_state_bytes()).unwrap();
            snap.state.joint.as_mut().expect("a running joint").state.y[LinearAssembly::P_SV] = 1e12;
            deserialize_expect(f, &snap.to_bytes())
        }).linear(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "forged: p_S below p_T", s(Error), &["p_S = 50000", "> p_T"], |f| {
            let mut snap = Snapshot::<LinearModel>::from_bytes(&valid_state_bytes()).unwrap();
            snap.state.model.inputs.p_s = 5e4;
            snap.state.joint.as_mut().expect("a running joint").inputs.p_s = 5e4;
            deserialize_expect(f, &snap.to_bytes())
        }).linear(),
        case(StepComplete, "fmi2DeSerializeFMUstate", "a state of the other FMU's model", s(Error), &["unreadable"], |f| {
            deserialize_expect(f, &other_model_state_bytes())
        }),
        case(StepComplete, "fmi2SetFMUstate", "an FMU state of the other FMU's instance", s(Error), &["not a state of this FMU"], |f| {
            let other = model();
            use_model(if other == Model::Rotary { Model::Linear } else { Model::Rotary });
            let mut g = fixture(St::StepComplete);
            let mut state = g.get_state();
            use_model(other);
            let status = fmi2SetFMUstate(f.c, state);
            assert_eq!(fmi2FreeFMUstate(g.c, &mut state), OK);
            s(status)
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "checksummed garbage payload", s(Error), &["unreadable"], |f| {
            deserialize_expect(f, &waterjoint::fmi::saved_state::frame_state(STATE_FORMAT_VERSION, b"{\"phase\": 17, \"model\": [}"))
        }),
        case(StepComplete, "fmi2DeSerializeFMUstate", "valid bytes", s(OK), &[], |f| deserialize_expect(f, &valid_state_bytes())),
        case(Instantiated, "fmi2GetFMUstate", "of an instantiated FMU", s(OK), &[], |f| {
            let st = f.get_state();
            f.free_state(st);
            s(OK)
        }),
        case(Terminated, "fmi2GetFMUstate", "of a terminated FMU", s(OK), &[], |f| {
            let st = f.get_state();
            f.free_state(st);
            s(OK)
        }),
        case(InError, "fmi2SetFMUstate", "restore a state saved before the error", s(OK), &[], restore_saved)
            .after(Phase::StepComplete)
            .check(|f| assert_eq!(f.step(T1, 1e-3), OK, "stepping resumes after the restore")),
        case(StepFailed, "fmi2SetFMUstate", "restore after a discard", s(OK), &[], restore_saved).after(Phase::StepComplete),
        case(Terminated, "fmi2SetFMUstate", "restore after terminate", s(OK), &[], restore_saved).after(Phase::StepComplete),
        case(InError, "fmi2DeSerializeFMUstate", "allowed in Error", s(OK), &[], |f| deserialize_expect(f, &valid_state_bytes())),
        case(StepComplete, "fmi2SetFMUstate", "before a noSetFMUStatePriorToCurrentPoint promise", s(Warning), &["noSetFMUStatePriorToCurrentPoint"], |f| {
            let mut early = f.get_state();
            assert_eq!(fmi2DoStep(f.c, T1, 1e-3, FMI2_TRUE), OK);
            assert_eq!(fmi2DoStep(f.c, 2e-3, 1e-3, FMI2_TRUE), OK);
            let r = fmi2SetFMUstate(f.c, early);
            fmi2FreeFMUstate(f.c, &mut early);
            s(r)
        })
        .check(|f| assert_eq!(f.last_successful_time(), (OK, T1), "the state is restored all the same")),
        // ---- calls that are legal in the later states -----------------------------------
        case(InError, "fmi2Reset", "reset after an error", s(OK), &[], |f| s(fmi2Reset(f.c))).after(Phase::Instantiated),
        case(StepFailed, "fmi2Reset", "reset after a discard", s(OK), &[], |f| s(fmi2Reset(f.c))).after(Phase::Instantiated),
        case(Terminated, "fmi2Reset", "reset after terminate", s(OK), &[], |f| s(fmi2Reset(f.c))).after(Phase::Instantiated),
        case(StepComplete, "fmi2Reset", "reset mid-run", s(OK), &[], |f| s(fmi2Reset(f.c))).after(Phase::Instantiated),
        case(Init, "fmi2Reset", "reset in init mode", s(OK), &[], |f| s(fmi2Reset(f.c))).after(Phase::Instantiated),
        case(StepFailed, "fmi2Terminate", "terminate after a discard", s(OK), &[], |f| s(fmi2Terminate(f.c))).after(Phase::Terminated),
        case(StepComplete, "fmi2Terminate", "terminate", s(OK), &[], |f| s(fmi2Terminate(f.c))).after(Phase::Terminated),
        case(InError, "fmi2GetReal", "inquire values in Error", s(OK), &[], |f| s(get1(f, vr("theta")))),
        case(StepFailed, "fmi2GetReal", "outputs after a discard", s(OK), &[], |f| s(get1(f, vr("p_A")))).check(check_outputs_finite),
        case(Terminated, "fmi2GetReal", "outputs after terminate", s(OK), &[], |f| s(get1(f, vr("omega")))),
        case(Init, "fmi2GetReal", "outputs in init mode", s(OK), &[], |f| s(get1(f, vr("Q_S")))).check(check_outputs_finite),
        case(InError, "fmi2SetDebugLogging", "allowed in Error", s(OK), &[], |f| s(fmi2SetDebugLogging(f.c, 0, 0, null()))),
        // ---- capabilities the FMU does not have ------------------------------------------
        case(StepComplete, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative=false", s(Error), &["not supported"], |f| {
            s(fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut()))
        }),
        case(StepComplete, "fmi2SetRealInputDerivatives", "canInterpolateInputs=false", s(Error), &["not supported"], |f| {
            s(fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null()))
        }),
        case(StepComplete, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder=0", s(Error), &["not supported"], |f| {
            s(fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut()))
        }),
        // ---- fmi2Instantiate ----------------------------------------------------------------
        case(NoInstance, "fmi2Instantiate", "wrong GUID", Null, &["GUID", "{00000000"], |f| {
            instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some("{00000000-0000-0000-0000-000000000000}"), None, true)
        }),
        case(NoInstance, "fmi2Instantiate", "GUID NULL", Null, &["GUID is NULL"], |f| instantiate(f, Some("x"), FMI2_CO_SIMULATION, None, None, true)),
        case(NoInstance, "fmi2Instantiate", "ModelExchange", Null, &["ModelExchange is not supported"], |f| {
            instantiate(f, Some("x"), FMI2_MODEL_EXCHANGE, Some(guid()), None, true)
        }),
        case(NoInstance, "fmi2Instantiate", "fmuType 7", Null, &["type 7"], |f| instantiate(f, Some("x"), 7, Some(guid()), None, true)),
        case(NoInstance, "fmi2Instantiate", "empty instance name", Null, &["instanceName"], |f| {
            instantiate(f, Some(""), FMI2_CO_SIMULATION, Some(guid()), None, true)
        }),
        case(NoInstance, "fmi2Instantiate", "instance name NULL", Null, &["instanceName"], |f| instantiate(f, None, FMI2_CO_SIMULATION, Some(guid()), None, true)),
        case(NoInstance, "fmi2Instantiate", "callbacks NULL", Null, &[], |_| instantiate_null_callbacks()),
        case(NoInstance, "fmi2Instantiate", "logger NULL", Null, &[], |f| instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), None, false)),
        case(NoInstance, "fmi2Instantiate", "resources file:///", Instance, &[], |f| {
            instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), Some("file:///tmp/wj/resources"), true)
        }),
        case(NoInstance, "fmi2Instantiate", "resources file:/", Instance, &[], |f| {
            instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), Some("file:/tmp/wj/resources"), true)
        }),
        case(NoInstance, "fmi2Instantiate", "resources percent-encoded", Instance, &[], |f| {
            instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), Some("file:///tmp/my%20fmus/Water%4AJoint/resources"), true)
        }),
        case(NoInstance, "fmi2Instantiate", "resources not a file URI: not needed, accepted", Instance, &[], |f| {
            instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), Some("http://example.com/resources"), true)
        }),
        case(NoInstance, "fmi2Instantiate", "resources NULL", Instance, &[], |f| instantiate(f, Some("x"), FMI2_CO_SIMULATION, Some(guid()), None, true)),
    ]
}

fn status_name(o: Outcome) -> String {
    match o {
        S(s) => format!("fmi2{s:?}"),
        Null => "NULL".into(),
        Instance => "instance".into(),
    }
}

/// Runs one row; returns a description of what went wrong, if anything.
fn run_case(c: &Case) -> Result<(), String> {
    let mut f = fixture(c.state);
    let got = (c.run)(&mut f);
    let logs = f.logs();
    let mut problems = Vec::new();
    if got != c.expect {
        problems.push(format!("returned {} instead of {}", status_name(got), status_name(c.expect)));
    }
    let log: Vec<String> = c.log.iter().map(|p| localize(p)).collect();
    if !log.is_empty() && !logs.iter().any(|m| log.iter().all(|p| m.text.contains(p.as_str()))) {
        problems.push(format!("no logged message contains all of {log:?}"));
    }
    // Every non-OK status of a live instance comes with a message of that status.
    if let (S(st), Some(_)) = (c.expect, c.state.phase()) {
        if st != OK && !logs.iter().any(|m| m.status == st as i32) {
            problems.push(format!("no message with status {st:?} was logged"));
        }
    }
    if c.state != St::NoInstance {
        let expected_phase = c.after.or(match c.expect {
            S(Error) if c.state != St::InFatal => Some(Phase::Error),
            S(Fatal) => Some(Phase::Fatal),
            _ => c.state.phase(),
        });
        if f.phase() != expected_phase {
            problems.push(format!("left the instance in {:?} instead of {expected_phase:?}", f.phase()));
        }
    }
    if problems.is_empty() {
        if let Some(check) = c.check {
            let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| check(&mut f)));
            if let Err(e) = result {
                let what = e.downcast_ref::<String>().cloned().or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()));
                problems.push(format!("follow-up check failed: {}", what.unwrap_or_default()));
            }
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(format!("{}; log: {:?}", problems.join("; "), logs.iter().map(|m| &m.text).collect::<Vec<_>>()))
    }
}

/// The table on one model: its rows and those of both.
fn run_table(m: Model) {
    use_model(m);
    let cases: Vec<Case> = cases().into_iter().filter(|c| c.only.is_none_or(|only| only == m)).collect();
    let mut failures = Vec::new();
    println!("| # | call | state | case | expected | ({m:?})");
    println!("|---|---|---|---|---|");
    for (i, c) in cases.iter().enumerate() {
        println!("| {} | {} | {:?} | {} | {} |", i + 1, c.call, c.state, c.what, status_name(c.expect));
        if let Err(e) = run_case(c) {
            failures.push(format!("#{} {} in {:?} ({}): {e}", i + 1, c.call, c.state, c.what));
        }
    }
    let illegal = cases.iter().filter(|c| c.what == "illegal call sequence").count();
    println!("misuse table ({m:?}): {} cases ({illegal} illegal call sequences), {} failed", cases.len(), failures.len());
    assert!(cases.len() >= 60);
    assert!(failures.is_empty(), "{m:?}: {} of {} cases failed:\n{}", failures.len(), cases.len(), failures.join("\n"));
}

#[test]
fn misuse_table() {
    run_table(Model::Rotary);
}

#[test]
fn misuse_table_of_the_linear_joint() {
    run_table(Model::Linear);
}

/// Every exported function, in every state of the state machine: never a crash,
/// and an allowed/illegal answer that matches the masks. (Complements the table.)
#[test]
fn every_call_in_every_state_is_answered() {
    for m in [Model::Rotary, Model::Linear] {
        use_model(m);
        every_call_in_every_state(m);
    }
}

fn every_call_in_every_state(m: Model) {
    quiet_injected_panics();
    let states = [St::Instantiated, St::Init, St::StepComplete, St::StepFailed, St::Terminated, St::InError, St::InFatal];
    let mut answered = 0;
    for st in states {
        for (name, call) in harmless_calls() {
            let mut f = fixture(st);
            let status = call(&mut f);
            let illegal = f.find_log(&["illegal call sequence", name]).is_some();
            if st == St::InFatal && name != "fmi2FreeFMUstate" {
                assert_eq!(status, Fatal, "{name} in Fatal");
            }
            if illegal {
                assert!(matches!(status, Error | Fatal), "{name} in {st:?}: illegal but {status:?}");
            }
            answered += 1;
        }
    }
    println!("{m:?}: {answered} (call, state) pairs answered without a crash");
}

/// One call of each exported function with harmless arguments.
fn harmless_calls() -> Vec<(&'static str, fn(&mut Fmu) -> Status)> {
    vec![
        ("fmi2SetDebugLogging", |f| fmi2SetDebugLogging(f.c, 0, 0, null())),
        ("fmi2SetupExperiment", |f| f.setup(None, 0.0)),
        ("fmi2EnterInitializationMode", |f| f.enter()),
        ("fmi2ExitInitializationMode", |f| f.exit()),
        ("fmi2Terminate", |f| fmi2Terminate(f.c)),
        ("fmi2Reset", |f| fmi2Reset(f.c)),
        ("fmi2GetReal", |f| get1(f, 10)),
        ("fmi2SetReal", |f| set1(f, 0, 0.1)),
        ("fmi2GetBoolean", |f| {
            let mut b = 0;
            fmi2GetBoolean(f.c, &0, 1, &mut b)
        }),
        ("fmi2SetBoolean", |f| set_bool(f, 0, 0)),
        ("fmi2GetInteger", |f| fmi2GetInteger(f.c, null(), 0, null_mut())),
        ("fmi2SetInteger", |f| fmi2SetInteger(f.c, null(), 0, null())),
        ("fmi2GetString", |f| fmi2GetString(f.c, null(), 0, null_mut())),
        ("fmi2SetString", |f| fmi2SetString(f.c, null(), 0, null())),
        ("fmi2GetFMUstate", |f| {
            let mut st = null_mut();
            let r = fmi2GetFMUstate(f.c, &mut st);
            fmi2FreeFMUstate(f.c, &mut st);
            r
        }),
        ("fmi2SetFMUstate", |f| fmi2SetFMUstate(f.c, null_mut())),
        ("fmi2FreeFMUstate", |f| fmi2FreeFMUstate(f.c, null_mut())),
        ("fmi2SerializedFMUstateSize", |f| {
            let mut n = 0;
            fmi2SerializedFMUstateSize(f.c, null_mut(), &mut n)
        }),
        ("fmi2SerializeFMUstate", |f| fmi2SerializeFMUstate(f.c, null_mut(), null_mut(), 0)),
        ("fmi2DeSerializeFMUstate", |f| {
            let mut st = null_mut();
            fmi2DeSerializeFMUstate(f.c, null(), 0, &mut st)
        }),
        ("fmi2GetDirectionalDerivative", |f| fmi2GetDirectionalDerivative(f.c, null(), 0, null(), 0, null(), null_mut())),
        ("fmi2SetRealInputDerivatives", |f| fmi2SetRealInputDerivatives(f.c, null(), 0, null(), null())),
        ("fmi2GetRealOutputDerivatives", |f| fmi2GetRealOutputDerivatives(f.c, null(), 0, null(), null_mut())),
        ("fmi2DoStep", |f| {
            let (_, t) = f.last_successful_time();
            f.step(if t.is_finite() { t } else { 0.0 }, 1e-4)
        }),
        ("fmi2CancelStep", |f| fmi2CancelStep(f.c)),
        ("fmi2GetStatus", |f| {
            let mut st = OK;
            fmi2GetStatus(f.c, FMI2_DO_STEP_STATUS, &mut st)
        }),
        ("fmi2GetRealStatus", |f| f.last_successful_time().0),
        ("fmi2GetIntegerStatus", |f| {
            let mut i = 0;
            fmi2GetIntegerStatus(f.c, 0, &mut i)
        }),
        ("fmi2GetBooleanStatus", |f| {
            let mut b = 0;
            fmi2GetBooleanStatus(f.c, FMI2_TERMINATED, &mut b)
        }),
        ("fmi2GetStringStatus", |f| {
            let mut p = null();
            fmi2GetStringStatus(f.c, 0, &mut p)
        }),
    ]
}

/// An injected panic inside an entry point: fmi2Fatal, a log message naming the
/// call and the panic, and the instance is Fatal until it is freed.
#[test]
fn injected_panic_becomes_fatal_with_a_message() {
    quiet_injected_panics();
    let f = fixture(St::StepComplete);
    let status = with_instance(f.c, Call::DoStep, |_| panic!("injected: index out of bounds"));
    assert_eq!(status, Fatal);
    assert_eq!(f.phase(), Some(Phase::Fatal));
    let msg = f.find_log(&["fmi2DoStep", "panic", "injected: index out of bounds"]).expect("a log message about the panic");
    assert_eq!(msg.status, Fatal as i32);
    assert_eq!(msg.category, "logStatusFatal");
    // A panic with a String payload, and one with another payload type.
    let g = fixture(St::Init);
    assert_eq!(with_instance(g.c, Call::GetReal, |_| std::panic::panic_any(format!("injected {}", 42))), Fatal);
    assert!(g.find_log(&["injected 42"]).is_some());
    let h = fixture(St::Instantiated);
    assert_eq!(with_instance(h.c, Call::SetReal, |_| std::panic::panic_any(7u8)), Fatal);
    assert!(h.find_log(&["unknown panic"]).is_some());
}

/// Errors and warnings reach the logger with the right category and instance name.
#[test]
fn messages_carry_category_and_instance_name() {
    let mut f = fixture(St::StepComplete);
    assert_eq!(f.step(T1, 0.0), Error);
    let m = f.find_log(&["fmi2DoStep"]).unwrap();
    assert_eq!((m.status, m.category.as_str(), m.instance.as_str()), (Error as i32, "logStatusError", "misuse"));
    // A '%' in a message is never read as a format.
    let mut g = fixture(St::StepComplete);
    let names = [c"log%s%n%d".as_ptr()];
    assert_eq!(fmi2SetDebugLogging(g.c, 1, 1, names.as_ptr()), Error);
    assert!(g.find_log(&["log%s%n%d"]).is_some());
    let _ = g.set("u", 0.0);
}
