//! The FMI 2.0 Co-Simulation C entry points. Each checks its pointers, then
//! runs the instance's safe Rust code inside `catch_unwind`, so that no panic
//! ever crosses into the importer; a panic becomes fmi2Fatal with a log message.

#![allow(non_snake_case)] // the FMI function names are fixed by the standard
// The entry points are safe `extern "C"` functions called from C: each checks its
// pointers (NULL, magic) before it dereferences them, as far as a C ABI allows.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use super::instance::Instance;
use super::logging::log_raw;
use super::saved_state::STATE_FORMAT_VERSION;
use super::served::{calibration_in, instantiate, served};
use super::logging::Callback;
use super::state_machine::{Call, FmiCall, Phase, Standard};
use super::types::*;
use crate::joints::JointDescriptor;
use std::any::Any;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `$body` on the instance behind `$c` as the `Instance<M>` of the joint whose magic it
/// carries (`$serve::<M>($c, $call, |$instance| $body)`), or `$otherwise` for NULL or an
/// unknown magic: one arm per registered joint.
macro_rules! dispatch_by_magic {
    ($c:expr, $call:expr, $serve:ident, $otherwise:expr, |$instance:ident| $body:expr ; $($joint:ty),*) => {{
        let (c, call) = ($c, $call);
        // SAFETY: a non-NULL component is one returned by fmi2Instantiate and not yet freed (FMI contract).
        match unsafe { $crate::fmi::served::magic_of(c) } {
            $(Some(magic) if magic == <$joint as $crate::joints::JointDescriptor>::INSTANCE_MAGIC => $serve::<$joint>(c, call, |$instance| $body),)*
            _ => $otherwise,
        }
    }};
}

/// Runs `body` on the instance behind `c`, joint `M`'s, if the call is allowed in its state.
///
/// Every entry point comes here through [`on_instance!`]. The instance takes `call` as the
/// call it serves (its messages name it); a panic in `body` is caught and turned into
/// fmi2Fatal with a log message, so that it never unwinds into the importer.
pub(super) fn serve<M: JointDescriptor>(c: Fmi2Component, call: impl FmiCall, body: impl FnOnce(&mut Instance<M>) -> Status) -> Status {
    let instance = c as *mut Instance<M>;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the magic says this is a live Instance<M> (FMI contract: not yet freed).
        let instance = unsafe { &mut *instance };
        match instance.allowed(call) {
            Ok(()) => body(instance),
            Err(status) => status,
        }
    }));
    result.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".into());
        let instance = unsafe { &mut *instance };
        // Reporting must not unwind either: if it panics too, the instance is still marked Fatal.
        let reported = catch_unwind(AssertUnwindSafe(|| instance.fatal(format!("internal error (panic: {what}); the instance must be freed"))));
        if reported.is_err() {
            instance.force_fatal();
        }
        Status::Fatal
    })
}

/// `$body` on the instance behind `$c` (`|$instance|`: its joint's `Instance<M>`) through
/// [`serve`]; a NULL or unrecognised component gives fmi2Error without any dereference
/// beyond the magic check.
macro_rules! on_instance {
    ($c:expr, $call:expr, |$instance:ident| $body:expr) => {
        $crate::each_joint!(dispatch_by_magic!($c, $call, serve, Status::Error, |$instance| $body))
    };
}
pub(super) use {dispatch_by_magic, on_instance};

/// [`serve`] on any joint's instance with a body that needs no joint (tests inject a panic).
#[doc(hidden)]
pub fn with_instance(c: Fmi2Component, call: Call, body: impl FnOnce(Phase) -> Status) -> Status {
    on_instance!(c, call, |instance| body(instance.phase))
}

/// Borrows `n` elements at `ptr`; NULL is accepted only for n = 0.
pub(super) unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

pub(super) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

pub(super) unsafe fn string(ptr: Fmi2String) -> Option<String> {
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) }.to_string_lossy().into_owned())
}

const TYPES_PLATFORM: &CStr = c"default";
const VERSION: &CStr = c"2.0";

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    VERSION.as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Instantiate(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    const CALL: &str = "fmi2Instantiate";
    // Read before anything can panic, so that a panic can still be reported.
    // SAFETY: non-NULL, points to the importer's callback struct for the duration of the call.
    let (logger, env) = if functions.is_null() { (None, std::ptr::null_mut()) } else { unsafe { ((*functions).logger, (*functions).component_environment) } };
    let result = catch_unwind(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-NULL, points to the importer's callback struct for the duration of the call.
        let functions = unsafe { &*functions };
        let (logger, env) = (functions.logger, functions.component_environment);
        let name = unsafe { string(instance_name) }.unwrap_or_default();
        let refuse = |message: String| {
            log_raw(logger, env, &name, Status::Error, "logStatusError", &format!("{CALL}: {message}"));
            std::ptr::null_mut()
        };
        if logger.is_none() {
            return std::ptr::null_mut();
        }
        if name.is_empty() {
            return refuse("instanceName is NULL or empty".into());
        }
        if fmu_type != FMI2_CO_SIMULATION && fmu_type != FMI2_MODEL_EXCHANGE {
            return refuse(format!("fmuType {fmu_type} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
        }
        // the GUID names the model: one library serves both FMUs
        let Some(guid) = (unsafe { string(fmu_guid) }) else {
            return refuse(format!("fmuGUID is NULL; this library's models have the GUIDs {}", served(Standard::Fmi2)));
        };
        // resources/ holds the presets for the importer, and a calibrated FMU's start values
        let calibration = match unsafe { string(resource_location) }.map(|uri| calibration_in(&uri)) {
            Some(Err(e)) => return refuse(format!("fmuResourceLocation: {e}")),
            Some(Ok(values)) => values,
            None => None,
        };
        let c = instantiate(&guid, name.clone(), Callback::Fmi2(logger), env, logging_on != FMI2_FALSE, calibration.as_deref())
            .unwrap_or_else(|| refuse(format!("GUID {guid:?} does not match this FMU's (this library's models: {})", served(Standard::Fmi2))));
        if fmu_type == FMI2_MODEL_EXCHANGE && !c.is_null() {
            fn set_model_exchange<M: JointDescriptor>(c: Fmi2Component, _: (), _: impl FnOnce(())) {
                // SAFETY: just created by instantiate as this joint's instance.
                unsafe { &mut *(c as *mut Instance<M>) }.set_model_exchange();
            }
            crate::each_joint!(dispatch_by_magic!(c, (), set_model_exchange, (), |_unused| ()))
        }
        c
    });
    result.unwrap_or_else(|_| {
        let _ = catch_unwind(|| log_raw(logger, env, "", Status::Fatal, "logStatusFatal", &format!("{CALL}: internal error (panic)")));
        std::ptr::null_mut()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    // SAFETY: created by Box::into_raw in fmi2Instantiate as this joint's type; the importer frees it once.
    // The magic is cleared first so that a stale pointer is not taken for a live instance
    // while the memory has not been reused.
    fn free<M: JointDescriptor>(c: Fmi2Component, _: (), _: impl FnOnce(())) {
        let _ = catch_unwind(AssertUnwindSafe(|| {
            let mut boxed = unsafe { Box::from_raw(c as *mut Instance<M>) };
            boxed.invalidate();
            drop(boxed);
        }));
    }
    crate::each_joint!(dispatch_by_magic!(c, (), free, (), |_unused| ()))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(c: Fmi2Component, logging_on: Fmi2Boolean, n: usize, categories: *const Fmi2String) -> Status {
    on_instance!(c, Call::SetDebugLogging, |inst| {
        let Some(ptrs) = (unsafe { slice(categories, n) }) else {
            return inst.fail("categories is NULL with nCategories > 0");
        };
        let mut names = Vec::with_capacity(n);
        for &p in ptrs {
            match unsafe { string(p) } {
                Some(s) => names.push(s),
                None => return inst.fail("a category name is NULL"),
            }
        }
        inst.set_debug_logging(logging_on != FMI2_FALSE, &names)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Status {
    on_instance!(c, Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != FMI2_FALSE).then_some(tolerance),
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Status {
    on_instance!(c, Call::EnterInitializationMode, |inst| inst.enter_initialization_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Status {
    on_instance!(c, Call::ExitInitializationMode, |inst| inst.exit_initialization_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Status {
    on_instance!(c, Call::Terminate, |inst| inst.terminate())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Status {
    on_instance!(c, Call::Reset, |inst| inst.reset())
}

/// Shared shape of the typed get/set calls: check both arrays, then run `$body`.
macro_rules! values_call {
    ($c:expr, $call:expr, $vr:expr, $n:expr, $values:expr, |$inst:ident, $vrs:pat_param, $vals:pat_param| $body:expr) => {{
        let (vr, n, values) = ($vr, $n, $values);
        on_instance!($c, $call, |$inst| match unsafe { (slice(vr, n), slice_mut(values, n)) } {
            (Some($vrs), Some($vals)) => $body,
            _ => $inst.fail("vr or value array is NULL with nvr > 0"),
        })
    }};
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut f64) -> Status {
    values_call!(c, Call::GetReal, vr, n, values, |inst, vrs, vals| inst.get_real(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const f64) -> Status {
    values_call!(c, Call::SetReal, vr, n, values as *mut f64, |inst, vrs, vals| inst.set_real(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2Boolean) -> Status {
    values_call!(c, Call::GetBoolean, vr, n, values, |inst, vrs, vals| inst.get_boolean(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2Boolean) -> Status {
    values_call!(c, Call::SetBoolean, vr, n, values as *mut Fmi2Boolean, |inst, vrs, vals| inst.set_boolean(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2Integer) -> Status {
    values_call!(c, Call::GetInteger, vr, n, values, |inst, vrs, vals| inst.get_integer(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2Integer) -> Status {
    values_call!(c, Call::SetInteger, vr, n, values as *mut Fmi2Integer, |inst, vrs, vals| inst.set_integer(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2String) -> Status {
    values_call!(c, Call::GetString, vr, n, values, |inst, vrs, _| inst.no_such_variables(vrs))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2String) -> Status {
    values_call!(c, Call::SetString, vr, n, values as *mut Fmi2String, |inst, vrs, _| {
        inst.no_such_variables(vrs)
    })
}

/// An FMU state as handed to the importer: a checked box around a snapshot of the
/// instance's model (repr(C): the magic is the first 8 bytes, all that is read of a
/// foreign pointer).
#[repr(C)]
pub(super) struct StateBox {
    magic: u64,
    pub(super) snapshot: Box<dyn Any>,
}

/// The magic of a state box by standard, so that a state of one standard's calls is not
/// taken by the other's.
const fn state_box_magic(standard: Standard) -> u64 {
    match standard {
        Standard::Fmi2 => 0x574a_5354_4154_4531, // "WJSTATE1"
        Standard::Fmi3 => 0x574a_5354_4154_4533, // "WJSTATE3"
    }
}

/// The snapshot behind an FMU state of `standard`, if it is one of ours.
pub(super) unsafe fn state_ref<'a>(state: Fmi2FmuState, standard: Standard) -> Option<&'a mut StateBox> {
    if state.is_null() {
        return None;
    }
    let boxed = unsafe { &mut *(state as *mut StateBox) };
    (boxed.magic == state_box_magic(standard)).then_some(boxed)
}

pub(super) fn new_state(snapshot: Box<dyn Any>, standard: Standard) -> Fmi2FmuState {
    Box::into_raw(Box::new(StateBox { magic: state_box_magic(standard), snapshot })) as Fmi2FmuState
}

/// Frees a state box made by [`new_state`] (checked by [`state_ref`]).
pub(super) unsafe fn free_state(state: Fmi2FmuState) {
    let mut boxed = unsafe { Box::from_raw(state as *mut StateBox) };
    boxed.magic = 0;
    drop(boxed);
}

/// The FMU-state calls' bodies, shared by both standards (the instance's standard picks
/// the state box's magic and the serialized form's tag).
pub(super) mod fmu_state {
    use super::*;

    pub fn get<M: JointDescriptor>(inst: &mut Instance<M>, state: *mut Fmi2FmuState) -> Status {
        if state.is_null() {
            return inst.fail("FMUstate pointer is NULL");
        }
        let snapshot = inst.snapshot();
        let existing = unsafe { *state };
        if existing.is_null() {
            unsafe { *state = new_state(snapshot, inst.standard) };
        } else {
            match unsafe { state_ref(existing, inst.standard) } {
                Some(boxed) => boxed.snapshot = snapshot,
                None => return inst.fail("*FMUstate is not NULL and not a state of this FMU"),
            }
        }
        Status::Ok
    }

    pub fn set<M: JointDescriptor>(inst: &mut Instance<M>, state: Fmi2FmuState) -> Status {
        match unsafe { state_ref(state, inst.standard) }.and_then(|boxed| inst.restore(&*boxed.snapshot)) {
            Some(status) => status,
            None => inst.fail("FMUstate is NULL or not a state of this FMU"),
        }
    }

    pub fn free<M: JointDescriptor>(inst: &mut Instance<M>, state: *mut Fmi2FmuState) -> Status {
        if state.is_null() || unsafe { *state }.is_null() {
            return Status::Ok;
        }
        if unsafe { state_ref(*state, inst.standard) }.is_none() {
            return inst.fail("FMUstate is not a state of this FMU");
        }
        // SAFETY: checked above to be a StateBox made by new_state.
        unsafe { free_state(*state) };
        unsafe { *state = std::ptr::null_mut() };
        Status::Ok
    }

    pub fn size<M: JointDescriptor>(inst: &mut Instance<M>, state: Fmi2FmuState, size: *mut usize) -> Status {
        match unsafe { state_ref(state, inst.standard) }.and_then(|boxed| inst.state_bytes(&*boxed.snapshot)) {
            Some(_) if size.is_null() => inst.fail("size pointer is NULL"),
            Some(data) => {
                unsafe { *size = data.len() };
                Status::Ok
            }
            None => inst.fail("FMUstate is NULL or not a state of this FMU"),
        }
    }

    pub fn serialize<M: JointDescriptor>(inst: &mut Instance<M>, state: Fmi2FmuState, bytes: *mut u8, size: usize) -> Status {
        let Some(data) = unsafe { state_ref(state, inst.standard) }.and_then(|boxed| inst.state_bytes(&*boxed.snapshot)) else {
            return inst.fail("FMUstate is NULL or not a state of this FMU");
        };
        if size < data.len() {
            return inst.fail(format!("buffer of {size} bytes is smaller than the state's {} bytes", data.len()));
        }
        match unsafe { slice_mut(bytes, data.len()) } {
            Some(out) => {
                out.copy_from_slice(&data);
                Status::Ok
            }
            None => inst.fail("serializedState is NULL"),
        }
    }

    pub fn deserialize<M: JointDescriptor>(inst: &mut Instance<M>, bytes: *const u8, size: usize, state: *mut Fmi2FmuState) -> Status {
        if state.is_null() {
            return inst.fail("FMUstate pointer is NULL");
        }
        let Some(data) = (unsafe { slice(bytes, size) }) else {
            return inst.fail("serializedState is NULL");
        };
        match inst.state_from_bytes(data) {
            Ok(snapshot) => {
                // Like GetFMUstate, a non-NULL *FMUstate that is one of ours is reused (fmpy
                // passes one for re-use); anything else is replaced by a new allocation.
                match unsafe { state_ref(*state, inst.standard) } {
                    Some(boxed) => boxed.snapshot = snapshot,
                    None => unsafe { *state = new_state(snapshot, inst.standard) },
                }
                Status::Ok
            }
            Err(e) => inst.fail(format!("{e} (this FMU writes format version {STATE_FORMAT_VERSION})")),
        }
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    on_instance!(c, Call::GetFmuState, |inst| fmu_state::get(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Status {
    on_instance!(c, Call::SetFmuState, |inst| fmu_state::set(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    on_instance!(c, Call::FreeFmuState, |inst| fmu_state::free(inst, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Status {
    on_instance!(c, Call::SerializedFmuStateSize, |inst| fmu_state::size(inst, state, size))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(c: Fmi2Component, state: Fmi2FmuState, bytes: *mut Fmi2Byte, size: usize) -> Status {
    on_instance!(c, Call::SerializeFmuState, |inst| fmu_state::serialize(inst, state, bytes as *mut u8, size))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(c: Fmi2Component, bytes: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState) -> Status {
    on_instance!(c, Call::DeSerializeFmuState, |inst| fmu_state::deserialize(inst, bytes as *const u8, size, state))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    unknown: *const Fmi2ValueReference,
    n_unknown: usize,
    known: *const Fmi2ValueReference,
    n_known: usize,
    dv_known: *const f64,
    dv_unknown: *mut f64,
) -> Status {
    on_instance!(c, Call::GetDirectionalDerivative, |inst| {
        let (Some(unknown), Some(known), Some(dv_known), Some(dv_unknown)) =
            (unsafe { slice(unknown, n_unknown) }, unsafe { slice(known, n_known) }, unsafe { slice(dv_known, n_known) }, unsafe { slice_mut(dv_unknown, n_unknown) })
        else {
            return inst.fail("vUnknown_ref, vKnown_ref, dvKnown or dvUnknown is NULL with a count > 0");
        };
        inst.directional_derivative(unknown, known, dv_known, dv_unknown)
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _values: *const f64,
) -> Status {
    on_instance!(c, Call::SetRealInputDerivatives, |inst| {
        inst.unsupported("canInterpolateInputs is false; inputs are held over each step")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _n: usize,
    _order: *const Fmi2Integer,
    _values: *mut f64,
) -> Status {
    on_instance!(c, Call::GetRealOutputDerivatives, |inst| {
        inst.unsupported("maxOutputDerivativeOrder is 0")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(c: Fmi2Component, current: f64, h: f64, no_set_prior: Fmi2Boolean) -> Status {
    on_instance!(c, Call::DoStep, |inst| inst.do_step(current, h, no_set_prior != FMI2_FALSE))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Status {
    on_instance!(c, Call::CancelStep, |inst| inst.unsupported("steps are never asynchronous"))
}

/// Shared shape of the status queries: check the output pointer, then answer.
/// A status this FMU cannot give returns fmi2Discard (FMI 2.0, fmi2GetStatus) and
/// leaves the instance's state alone.
macro_rules! status_call {
    ($c:expr, $call:expr, $kind:expr, $out:expr, |$inst:pat_param, $k:pat_param| $answer:expr) => {{
        let (kind, out) = ($kind, $out);
        on_instance!($c, $call, |instance| {
            if out.is_null() {
                return instance.fail("value pointer is NULL");
            }
            let answer = |$inst: &Instance<_>, $k: c_int| $answer;
            match answer(instance, kind) {
                Some(value) => {
                    unsafe { *out = value };
                    Status::Ok
                }
                None => instance.status_unavailable(&format!("status kind {kind} is not available here: steps are never asynchronous")),
            }
        })
    }};
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, value: *mut Status) -> Status {
    status_call!(c, Call::GetStatus, kind, value, |_, _| None)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Status {
    status_call!(c, Call::GetRealStatus, kind, value, |inst, kind| {
        (kind == FMI2_LAST_SUCCESSFUL_TIME).then(|| inst.last_successful_time())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Integer) -> Status {
    status_call!(c, Call::GetIntegerStatus, kind, value, |_, _| None)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Status {
    // The FMU never asks the master to end the simulation.
    status_call!(c, Call::GetBooleanStatus, kind, value, |_, kind| (kind == FMI2_TERMINATED).then_some(FMI2_FALSE))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Status {
    status_call!(c, Call::GetStringStatus, kind, value, |_, _| None)
}

/// The state of the instance behind `c` (None for NULL or no instance), for tests.
pub fn phase_of(c: Fmi2Component) -> Option<Phase> {
    fn phase<M: JointDescriptor>(c: Fmi2Component, _: (), _: impl FnOnce(())) -> Option<Phase> {
        // SAFETY: the magic says this is a live Instance<M>.
        Some(unsafe { &*(c as *const Instance<M>) }.phase)
    }
    crate::each_joint!(dispatch_by_magic!(c, (), phase, None, |_unused| ()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::joints::rotary_model::RotaryModel;

    #[test]
    fn a_panic_inside_an_entry_point_becomes_fatal() {
        // Without a logger fmi2Instantiate refuses, so the instance is built directly.
        let instance = Box::into_raw(Box::new(Instance::<RotaryModel>::new("unit".into(), crate::fmi::logging::Callback::Fmi2(None), std::ptr::null_mut(), false, RotaryModel::default())));
        let c = instance as Fmi2Component;
        let status = with_instance(c, Call::FreeFmuState, |_| panic!("injected"));
        assert_eq!(status, Status::Fatal);
        assert_eq!(phase_of(c), Some(Phase::Fatal));
        assert_eq!(fmi2Reset(c), Status::Fatal, "only fmi2FreeInstance is left in Fatal");
        fmi2FreeInstance(c);
    }
}

// ---- Model Exchange ----

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Status {
    on_instance!(c, Call::EnterEventMode, |inst| inst.enter_event_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2NewDiscreteStates(c: Fmi2Component, info: *mut EventInfo) -> Status {
    on_instance!(c, Call::NewDiscreteStates, |inst| match unsafe { info.as_mut() } {
        Some(info) => inst.new_discrete_states(info),
        None => inst.fail("fmi2EventInfo is NULL"),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Status {
    on_instance!(c, Call::EnterContinuousTimeMode, |inst| inst.enter_continuous_time_mode())
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CompletedIntegratorStep(c: Fmi2Component, no_set_prior: Fmi2Boolean, enter_event_mode: *mut Fmi2Boolean, terminate: *mut Fmi2Boolean) -> Status {
    const CALL: Call = Call::CompletedIntegratorStep;
    on_instance!(c, CALL, |inst| {
        if enter_event_mode.is_null() || terminate.is_null() {
            return inst.fail("enterEventMode or terminateSimulation is NULL");
        }
        let (status, event, stop) = inst.completed_integrator_step(no_set_prior != FMI2_FALSE);
        // SAFETY: non-NULL, the importer's two fmi2Booleans.
        unsafe {
            *enter_event_mode = if event { FMI2_TRUE } else { FMI2_FALSE };
            *terminate = if stop { FMI2_TRUE } else { FMI2_FALSE };
        }
        status
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetTime(c: Fmi2Component, time: f64) -> Status {
    on_instance!(c, Call::SetTime, |inst| inst.set_time(time))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetContinuousStates(c: Fmi2Component, x: *const f64, nx: usize) -> Status {
    const CALL: Call = Call::SetContinuousStates;
    on_instance!(c, CALL, |inst| match unsafe { slice(x, nx) } {
        Some(x) => inst.set_continuous_states(x),
        None => inst.fail("x is NULL with nx > 0"),
    })
}

/// The ME inquiries that fill an array of n values.
macro_rules! me_array_getter {
    ($name:ident, $call:expr, $method:ident, $what:literal) => {
        #[unsafe(no_mangle)]
        pub extern "C" fn $name(c: Fmi2Component, out: *mut f64, n: usize) -> Status {
            on_instance!(c, $call, |inst| match unsafe { slice_mut(out, n) } {
                Some(out) => inst.$method(out),
                None => inst.fail(concat!($what, " is NULL with a count > 0")),
            })
        }
    };
}

me_array_getter!(fmi2GetDerivatives, Call::GetDerivatives, get_derivatives, "derivatives");
me_array_getter!(fmi2GetEventIndicators, Call::GetEventIndicators, get_event_indicators, "eventIndicators");
me_array_getter!(fmi2GetContinuousStates, Call::GetContinuousStates, get_continuous_states, "x");
me_array_getter!(fmi2GetNominalsOfContinuousStates, Call::GetNominalsOfContinuousStates, get_nominals, "x_nominal");
