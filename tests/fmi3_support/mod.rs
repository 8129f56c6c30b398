//! An FMI 3.0 importer of the rlib's exported `fmi3*` functions for the misuse table and
//! the fuzzer: instances of either joint and interface, with a logger that keeps every
//! message.

#![allow(dead_code)] // each test uses its part

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;
use waterjoint::fmi::exports::phase_of;
use waterjoint::fmi::exports3::*;
use waterjoint::fmi::state_machine::Phase;
use waterjoint::fmi::types::Status;
use waterjoint::fmi::variables::instantiation_token_of;
use waterjoint::joints::linear_model::LinearModel;
use waterjoint::joints::rotary_model::RotaryModel;
use waterjoint::joints::JointDescriptor;

/// The messages an instance logged: (status, category, message).
#[derive(Default)]
pub struct Log(pub Mutex<Vec<(Status, String, String)>>);

unsafe extern "C" fn keep(env: *mut c_void, status: Status, category: *const c_char, message: *const c_char) {
    assert!(!env.is_null() && !category.is_null() && !message.is_null(), "logger got a NULL");
    let text = |p| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    unsafe { &*(env as *const Log) }.0.lock().unwrap().push((status, text(category), text(message)));
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Joint {
    Rotary,
    Linear,
}

pub fn token(joint: Joint) -> CString {
    CString::new(match joint {
        Joint::Rotary => instantiation_token_of::<RotaryModel>(),
        Joint::Linear => instantiation_token_of::<LinearModel>(),
    })
    .unwrap()
}

/// A variable's FMI 3.0 value reference by name.
pub fn vr(joint: Joint, name: &str) -> u32 {
    fn find<M: JointDescriptor>(name: &str) -> u32 {
        let v = M::table().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}"));
        waterjoint::fmi::variables3::vr3(v)
    }
    match joint {
        Joint::Rotary => find::<RotaryModel>(name),
        Joint::Linear => find::<LinearModel>(name),
    }
}

/// The FMI 3.0 value references of the outputs.
pub fn outputs(joint: Joint) -> Vec<u32> {
    fn of<M: JointDescriptor>() -> Vec<u32> {
        M::table().iter().filter(|v| v.causality == waterjoint::variables::Causality::Output).map(waterjoint::fmi::variables3::vr3).collect()
    }
    match joint {
        Joint::Rotary => of::<RotaryModel>(),
        Joint::Linear => of::<LinearModel>(),
    }
}

pub struct Fmu3 {
    pub c: *mut c_void,
    pub joint: Joint,
    pub model_exchange: bool,
    pub log: Box<Log>,
}

impl Fmu3 {
    pub fn co_simulation(joint: Joint, event_mode_used: bool, early_return_allowed: bool) -> Fmu3 {
        let log = Box::new(Log::default());
        let env = &*log as *const Log as *mut c_void;
        let c = fmi3InstantiateCoSimulation(c"cs".as_ptr(), token(joint).as_ptr(), c"/tmp/".as_ptr(), false, false, event_mode_used, early_return_allowed, std::ptr::null(), 0, env, Some(keep), std::ptr::null());
        assert!(!c.is_null(), "fmi3InstantiateCoSimulation with valid arguments");
        Fmu3 { c, joint, model_exchange: false, log }
    }

    pub fn model_exchange(joint: Joint) -> Fmu3 {
        let log = Box::new(Log::default());
        let env = &*log as *const Log as *mut c_void;
        let c = fmi3InstantiateModelExchange(c"me".as_ptr(), token(joint).as_ptr(), c"/tmp/".as_ptr(), false, false, env, Some(keep));
        assert!(!c.is_null(), "fmi3InstantiateModelExchange with valid arguments");
        Fmu3 { c, joint, model_exchange: true, log }
    }

    pub fn phase(&self) -> Phase {
        phase_of(self.c).expect("a live instance")
    }

    /// Initialised at t = 0 with tolerance 1e-6: Step Mode, or Event Mode (ME, eventModeUsed).
    pub fn initialise(&mut self) {
        assert_eq!(fmi3EnterInitializationMode(self.c, true, 1e-6, 0.0, false, 0.0), Status::Ok);
        assert_eq!(fmi3ExitInitializationMode(self.c), Status::Ok);
    }

    pub fn step(&mut self, t: f64, h: f64) -> (Status, bool, bool, f64) {
        let (mut event, mut stop, mut early, mut last) = (false, false, false, f64::NAN);
        let status = fmi3DoStep(self.c, t, h, false, &mut event, &mut stop, &mut early, &mut last);
        (status, event, early, last)
    }

    /// The messages logged since the `from`-th.
    pub fn messages(&self, from: usize) -> Vec<String> {
        self.log.0.lock().unwrap()[from..].iter().map(|(_, _, m)| m.clone()).collect()
    }

    pub fn message_count(&self) -> usize {
        self.log.0.lock().unwrap().len()
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        fmi3FreeInstance(self.c);
    }
}
