//! The FMI 2.0 Co-Simulation C entry points. Each checks its pointers, then
//! runs the instance's safe Rust code inside `catch_unwind`, so that no panic
//! ever crosses into the importer; a panic becomes fmi2Fatal with a log message.

#![allow(non_snake_case)] // the FMI function names are fixed by the standard
// The entry points are safe `extern "C"` functions called from C: each checks its
// pointers (NULL, magic) before it dereferences them, as far as a C ABI allows.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use super::instance::{log_raw, mask, Instance, Phase, Snapshot, STATE_FORMAT_VERSION};
use super::types::*;
use super::GUID;
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// Runs `body` on the instance behind `c` if the call is allowed in its state.
///
/// Every entry point goes through here. A NULL (or unrecognised) component gives
/// fmi2Error without any dereference beyond the magic check; a panic in `body`
/// is caught and turned into fmi2Fatal with a log message, so that it never
/// unwinds into the importer. Public (hidden) only so that tests can inject a panic.
#[doc(hidden)]
pub fn with_instance(c: Fmi2Component, call: &str, allowed: u32, body: impl FnOnce(&mut Instance) -> Status) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    let instance = c as *mut Instance;
    // SAFETY: a non-NULL component is one returned by fmi2Instantiate and not yet freed (FMI contract).
    if !unsafe { &*instance }.is_valid() {
        return Status::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| {
        let instance = unsafe { &mut *instance };
        match instance.allowed(call, allowed) {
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
        let reported = catch_unwind(AssertUnwindSafe(|| {
            instance.fatal(call, format!("internal error (panic: {what}); the instance must be freed"))
        }));
        if reported.is_err() {
            instance.phase = Phase::Fatal;
        }
        Status::Fatal
    })
}

/// Borrows `n` elements at `ptr`; NULL is accepted only for n = 0.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

unsafe fn string(ptr: Fmi2String) -> Option<String> {
    (!ptr.is_null()).then(|| unsafe { CStr::from_ptr(ptr) }.to_string_lossy().into_owned())
}

/// The local path of a `file:` URI (`file:///p`, `file:/p`, `file://localhost/p`), percent-decoded.
/// Anything else (another scheme or host, a relative path, a malformed escape) gives None.
pub fn resource_path(uri: &str) -> Option<PathBuf> {
    // The scheme is case-insensitive (RFC 3986).
    let rest = uri.get(..5).filter(|scheme| scheme.eq_ignore_ascii_case("file:")).and(uri.get(5..))?;
    let path = if let Some(after) = rest.strip_prefix("//") {
        let slash = after.find('/')?;
        let host = &after[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return None;
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return None;
    }
    let bytes = path.as_bytes();
    let mut decoded = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            // Exactly two hex digits (u8::from_str_radix alone would also take "+1").
            let hex = bytes.get(i + 1..i + 3)?;
            let digit = |b: u8| (b as char).to_digit(16);
            decoded.push((digit(hex[0])? * 16 + digit(hex[1])?) as u8);
            i += 3;
        } else {
            decoded.push(bytes[i]);
            i += 1;
        }
    }
    if decoded.contains(&0) {
        return None;
    }
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        Some(PathBuf::from(std::ffi::OsString::from_vec(decoded)))
    }
    #[cfg(not(unix))]
    {
        Some(PathBuf::from(String::from_utf8(decoded).ok()?))
    }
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
    guid: Fmi2String,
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
        if fmu_type != FMI2_CO_SIMULATION {
            let kind = if fmu_type == FMI2_MODEL_EXCHANGE { "ModelExchange".to_string() } else { format!("type {fmu_type}") };
            return refuse(format!("{kind} is not supported; WaterJoint is a Co-Simulation FMU"));
        }
        match unsafe { string(guid) } {
            Some(g) if g == GUID => {}
            Some(g) => return refuse(format!("GUID {g:?} does not match this FMU's {GUID}")),
            None => return refuse(format!("fmuGUID is NULL; this FMU's GUID is {GUID}")),
        }
        let resources = unsafe { string(resource_location) };
        let resource_dir = resources.as_deref().and_then(resource_path);
        let instance = Instance::new(name.clone(), logger, env, logging_on != FMI2_FALSE, resource_dir.clone());
        if resources.is_some() && resource_dir.is_none() {
            instance.log(Status::Warning, 1, &format!("{CALL}: resource location {:?} is not a local file URI; presets in resources/ are not available", resources.unwrap_or_default()));
        }
        Box::into_raw(Box::new(instance)) as Fmi2Component
    });
    result.unwrap_or_else(|_| {
        let _ = catch_unwind(|| log_raw(logger, env, "", Status::Fatal, "logStatusFatal", &format!("{CALL}: internal error (panic)")));
        std::ptr::null_mut()
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let instance = c as *mut Instance;
    if !unsafe { &*instance }.is_valid() {
        return;
    }
    // SAFETY: created by Box::into_raw in fmi2Instantiate; the importer frees it once.
    // The magic is cleared first so that a stale pointer is not taken for a live instance
    // while the memory has not been reused.
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let mut boxed = unsafe { Box::from_raw(instance) };
        boxed.invalidate();
        drop(boxed);
    }));
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetDebugLogging(c: Fmi2Component, logging_on: Fmi2Boolean, n: usize, categories: *const Fmi2String) -> Status {
    with_instance(c, "fmi2SetDebugLogging", mask::ANY_BUT_FATAL, |inst| {
        let Some(ptrs) = (unsafe { slice(categories, n) }) else {
            return inst.fail("fmi2SetDebugLogging", "categories is NULL with nCategories > 0");
        };
        let mut names = Vec::with_capacity(n);
        for &p in ptrs {
            match unsafe { string(p) } {
                Some(s) => names.push(s),
                None => return inst.fail("fmi2SetDebugLogging", "a category name is NULL"),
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
    with_instance(c, "fmi2SetupExperiment", mask::SETUP, |inst| {
        inst.setup_experiment(
            (tolerance_defined != FMI2_FALSE).then_some(tolerance),
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Status {
    with_instance(c, "fmi2EnterInitializationMode", mask::ENTER_INIT, Instance::enter_initialization_mode)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Status {
    with_instance(c, "fmi2ExitInitializationMode", mask::EXIT_INIT, Instance::exit_initialization_mode)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Terminate(c: Fmi2Component) -> Status {
    with_instance(c, "fmi2Terminate", mask::TERMINATE, Instance::terminate)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2Reset(c: Fmi2Component) -> Status {
    with_instance(c, "fmi2Reset", mask::RESET, Instance::reset)
}

/// Shared shape of the typed get/set calls: check both arrays, then run.
fn values_call<T>(
    c: Fmi2Component,
    call: &'static str,
    allowed: u32,
    vr: *const Fmi2ValueReference,
    n: usize,
    values: *mut T,
    body: impl FnOnce(&mut Instance, &[u32], &mut [T]) -> Status,
) -> Status {
    with_instance(c, call, allowed, |inst| match unsafe { (slice(vr, n), slice_mut(values, n)) } {
        (Some(vrs), Some(vals)) => body(inst, vrs, vals),
        _ => inst.fail(call, "vr or value array is NULL with nvr > 0"),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut f64) -> Status {
    values_call(c, "fmi2GetReal", mask::GET, vr, n, values, |inst, vrs, vals| inst.get_real(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetReal(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const f64) -> Status {
    values_call(c, "fmi2SetReal", mask::SET, vr, n, values as *mut f64, |inst, vrs, vals| inst.set_real(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2Boolean) -> Status {
    values_call(c, "fmi2GetBoolean", mask::GET, vr, n, values, |inst, vrs, vals| inst.get_boolean(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetBoolean(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2Boolean) -> Status {
    values_call(c, "fmi2SetBoolean", mask::SET, vr, n, values as *mut Fmi2Boolean, |inst, vrs, vals| inst.set_boolean(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2Integer) -> Status {
    values_call(c, "fmi2GetInteger", mask::GET, vr, n, values, |inst, vrs, vals| inst.get_integer(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetInteger(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2Integer) -> Status {
    values_call(c, "fmi2SetInteger", mask::SET, vr, n, values as *mut Fmi2Integer, |inst, vrs, vals| inst.set_integer(vrs, vals))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetString(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *mut Fmi2String) -> Status {
    values_call(c, "fmi2GetString", mask::GET, vr, n, values, |inst, vrs, _| inst.no_such_variables("fmi2GetString", "String", vrs))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetString(c: Fmi2Component, vr: *const Fmi2ValueReference, n: usize, values: *const Fmi2String) -> Status {
    values_call(c, "fmi2SetString", mask::SET, vr, n, values as *mut Fmi2String, |inst, vrs, _| {
        inst.no_such_variables("fmi2SetString", "String", vrs)
    })
}

/// An FMU state as handed to the importer: a checked box around a snapshot
/// (repr(C): the magic is the first 8 bytes, all that is read of a foreign pointer).
#[repr(C)]
struct StateBox {
    magic: u64,
    snapshot: Snapshot,
}

const STATE_BOX_MAGIC: u64 = 0x574a_5354_4154_4531; // "WJSTATE1"

/// The snapshot behind an fmi2FMUstate, if it is one of ours.
unsafe fn state_ref<'a>(state: Fmi2FmuState) -> Option<&'a mut StateBox> {
    if state.is_null() {
        return None;
    }
    let boxed = unsafe { &mut *(state as *mut StateBox) };
    (boxed.magic == STATE_BOX_MAGIC).then_some(boxed)
}

fn new_state(snapshot: Snapshot) -> Fmi2FmuState {
    Box::into_raw(Box::new(StateBox { magic: STATE_BOX_MAGIC, snapshot })) as Fmi2FmuState
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    with_instance(c, "fmi2GetFMUstate", mask::GET_FMU_STATE, |inst| {
        if state.is_null() {
            return inst.fail("fmi2GetFMUstate", "FMUstate pointer is NULL");
        }
        let snapshot = inst.snapshot();
        let existing = unsafe { *state };
        if existing.is_null() {
            unsafe { *state = new_state(snapshot) };
        } else {
            match unsafe { state_ref(existing) } {
                Some(boxed) => boxed.snapshot = snapshot,
                None => return inst.fail("fmi2GetFMUstate", "*FMUstate is not NULL and not a state of this FMU"),
            }
        }
        Status::Ok
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Status {
    with_instance(c, "fmi2SetFMUstate", mask::FMU_STATE, |inst| match unsafe { state_ref(state) } {
        Some(boxed) => inst.restore(&boxed.snapshot),
        None => inst.fail("fmi2SetFMUstate", "FMUstate is NULL or not a state of this FMU"),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2FreeFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Status {
    with_instance(c, "fmi2FreeFMUstate", mask::FREE_FMU_STATE, |inst| {
        if state.is_null() || unsafe { *state }.is_null() {
            return Status::Ok;
        }
        if unsafe { state_ref(*state) }.is_none() {
            return inst.fail("fmi2FreeFMUstate", "FMUstate is not a state of this FMU");
        }
        // SAFETY: checked above to be a StateBox made by new_state.
        let mut boxed = unsafe { Box::from_raw(*state as *mut StateBox) };
        boxed.magic = 0;
        drop(boxed);
        unsafe { *state = std::ptr::null_mut() };
        Status::Ok
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializedFMUstateSize(c: Fmi2Component, state: Fmi2FmuState, size: *mut usize) -> Status {
    with_instance(c, "fmi2SerializedFMUstateSize", mask::FMU_STATE, |inst| match unsafe { state_ref(state) } {
        Some(_) if size.is_null() => inst.fail("fmi2SerializedFMUstateSize", "size pointer is NULL"),
        Some(boxed) => {
            unsafe { *size = boxed.snapshot.to_bytes().len() };
            Status::Ok
        }
        None => inst.fail("fmi2SerializedFMUstateSize", "FMUstate is NULL or not a state of this FMU"),
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2SerializeFMUstate(c: Fmi2Component, state: Fmi2FmuState, bytes: *mut Fmi2Byte, size: usize) -> Status {
    const CALL: &str = "fmi2SerializeFMUstate";
    with_instance(c, CALL, mask::FMU_STATE, |inst| {
        let Some(boxed) = (unsafe { state_ref(state) }) else {
            return inst.fail(CALL, "FMUstate is NULL or not a state of this FMU");
        };
        let data = boxed.snapshot.to_bytes();
        if size < data.len() {
            return inst.fail(CALL, format!("buffer of {size} bytes is smaller than the state's {} bytes", data.len()));
        }
        match unsafe { slice_mut(bytes as *mut u8, data.len()) } {
            Some(out) => {
                out.copy_from_slice(&data);
                Status::Ok
            }
            None => inst.fail(CALL, "serializedState is NULL"),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DeSerializeFMUstate(c: Fmi2Component, bytes: *const Fmi2Byte, size: usize, state: *mut Fmi2FmuState) -> Status {
    const CALL: &str = "fmi2DeSerializeFMUstate";
    with_instance(c, CALL, mask::FMU_STATE, |inst| {
        if state.is_null() {
            return inst.fail(CALL, "FMUstate pointer is NULL");
        }
        let Some(data) = (unsafe { slice(bytes as *const u8, size) }) else {
            return inst.fail(CALL, "serializedState is NULL");
        };
        match Snapshot::from_bytes(data) {
            Ok(snapshot) => {
                // Like fmi2GetFMUstate, a non-NULL *FMUstate that is one of ours is reused (fmpy
                // passes one for re-use); anything else is replaced by a new allocation.
                match unsafe { state_ref(*state) } {
                    Some(boxed) => boxed.snapshot = snapshot,
                    None => unsafe { *state = new_state(snapshot) },
                }
                Status::Ok
            }
            Err(e) => inst.fail(CALL, format!("{e} (this FMU writes format version {STATE_FORMAT_VERSION})")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Status {
    with_instance(c, "fmi2GetDirectionalDerivative", mask::DIRECTIONAL, |inst| {
        inst.unsupported("fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false")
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
    with_instance(c, "fmi2SetRealInputDerivatives", mask::INPUT_DERIVATIVES, |inst| {
        inst.unsupported("fmi2SetRealInputDerivatives", "canInterpolateInputs is false; inputs are held over each step")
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
    with_instance(c, "fmi2GetRealOutputDerivatives", mask::OUTPUT_DERIVATIVES, |inst| {
        inst.unsupported("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0")
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2DoStep(c: Fmi2Component, current: f64, h: f64, no_set_prior: Fmi2Boolean) -> Status {
    with_instance(c, "fmi2DoStep", mask::DO_STEP, |inst| inst.do_step(current, h, no_set_prior != FMI2_FALSE))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Status {
    with_instance(c, "fmi2CancelStep", mask::CANCEL_STEP, |inst| inst.unsupported("fmi2CancelStep", "steps are never asynchronous"))
}

/// Shared shape of the status queries: check the output pointer, then answer.
/// A status this FMU cannot give returns fmi2Discard (FMI 2.0, fmi2GetStatus) and
/// leaves the instance's state alone.
fn status_call<T>(c: Fmi2Component, call: &'static str, kind: c_int, out: *mut T, answer: impl FnOnce(&Instance, c_int) -> Option<T>) -> Status {
    with_instance(c, call, mask::STATUS, |inst| {
        if out.is_null() {
            return inst.fail(call, "value pointer is NULL");
        }
        match answer(inst, kind) {
            Some(value) => {
                unsafe { *out = value };
                Status::Ok
            }
            None => inst.status_unavailable(call, &format!("status kind {kind} is not available here: steps are never asynchronous")),
        }
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStatus(c: Fmi2Component, kind: c_int, value: *mut Status) -> Status {
    status_call(c, "fmi2GetStatus", kind, value, |_, _| None)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetRealStatus(c: Fmi2Component, kind: c_int, value: *mut f64) -> Status {
    status_call(c, "fmi2GetRealStatus", kind, value, |inst, kind| {
        (kind == FMI2_LAST_SUCCESSFUL_TIME).then(|| inst.last_successful_time())
    })
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetIntegerStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Integer) -> Status {
    status_call(c, "fmi2GetIntegerStatus", kind, value, |_, _| None)
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetBooleanStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2Boolean) -> Status {
    // The FMU never asks the master to end the simulation.
    status_call(c, "fmi2GetBooleanStatus", kind, value, |_, kind| (kind == FMI2_TERMINATED).then_some(FMI2_FALSE))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetStringStatus(c: Fmi2Component, kind: c_int, value: *mut Fmi2String) -> Status {
    status_call(c, "fmi2GetStringStatus", kind, value, |_, _| None)
}

/// Phase names, for tests and messages outside this module.
pub fn phase_of(c: Fmi2Component) -> Option<Phase> {
    let instance = c as *const Instance;
    (!instance.is_null() && unsafe { &*instance }.is_valid()).then(|| unsafe { &*instance }.phase)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resource_path_accepts_the_file_uri_forms() {
        let p = |s: &str| resource_path(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(p("file:///tmp/wj/resources").as_deref(), Some("/tmp/wj/resources"));
        assert_eq!(p("file:/tmp/wj/resources").as_deref(), Some("/tmp/wj/resources"));
        assert_eq!(p("file://localhost/tmp/wj").as_deref(), Some("/tmp/wj"));
        assert_eq!(p("file://LOCALHOST/tmp/wj").as_deref(), Some("/tmp/wj"));
        assert_eq!(p("file:///tmp/my%20dir/res%2Fx").as_deref(), Some("/tmp/my dir/res/x"));
        assert_eq!(p("file:///tmp/%C3%A9t%C3%A9/").as_deref(), Some("/tmp/été/"));
        assert_eq!(p("file:///tmp/a%2fb%2Cc").as_deref(), Some("/tmp/a/b,c"));
        assert_eq!(p("file:///").as_deref(), Some("/"));
        assert_eq!(p("FILE:///tmp/x").as_deref(), Some("/tmp/x"), "the scheme is case-insensitive");
    }

    #[test]
    fn resource_path_rejects_what_is_not_a_local_file_uri() {
        for bad in [
            "",
            "/tmp/plain/path",
            "http://example.com/resources",
            "file://otherhost/tmp/x",
            "file:relative/path",
            "file://",
            "file:///tmp/bad%2",
            "file:///tmp/bad%zz",
            "file:///tmp/bad%+1",
            "file:///tmp/bad%",
            "file:///tmp/nul%00byte",
        ] {
            assert_eq!(resource_path(bad), None, "{bad:?} must be refused");
        }
    }

    #[cfg(unix)]
    #[test]
    fn resource_path_keeps_non_utf8_bytes() {
        use std::os::unix::ffi::OsStrExt;
        let path = resource_path("file:///tmp/%FF%FE").expect("any bytes are a unix path");
        assert_eq!(path.as_os_str().as_bytes(), b"/tmp/\xff\xfe");
    }

    #[test]
    fn a_panic_inside_an_entry_point_becomes_fatal() {
        // Without a logger fmi2Instantiate refuses, so the instance is built directly.
        let instance = Box::into_raw(Box::new(Instance::new("unit".into(), None, std::ptr::null_mut(), false, None)));
        let c = instance as Fmi2Component;
        let status = with_instance(c, "fmi2DoStep", mask::ANY, |_| panic!("injected"));
        assert_eq!(status, Status::Fatal);
        assert_eq!(phase_of(c), Some(Phase::Fatal));
        assert_eq!(fmi2Reset(c), Status::Fatal, "only fmi2FreeInstance is left in Fatal");
        fmi2FreeInstance(c);
    }
}
